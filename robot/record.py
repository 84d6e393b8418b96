"""``secplan run --record DIR``: what the run looked like, for a person and for a script.

The folder gets

* ``NNN_<what>.png`` - one annotated frame per camera image (:func:`secplan.robot.frames.frame`:
  caption, name tags, legend; a failed check framed in red with the relations that differ)
  and a title card each time a plan starts (the first plan and every replan, with the reason);
* ``run.gif`` - the frames as an animation (cards and failures held longer), ``run.mp4`` as
  well where the ``ffmpeg`` program is installed, and ``contact_sheet.png`` - all frames on one
  page;
* ``plan_K.json``, ``sec_NNN_<action>.json`` (the observed SEC of each step) and ``log.txt``.

The recorder is told what is happening by the loop (:mod:`secplan.robot.loop`): :meth:`plan`,
:meth:`step`, :meth:`image`, :meth:`failed`; it owns the caption and draws nothing itself
(:mod:`secplan.robot.frames` does). Object colours come from one :class:`~secplan.palette.Palette`
built from the first perceived scene, so an object keeps its colour for the whole run.

Drawing happens on the calling thread, in the run's one palette (:class:`~secplan.robot.canvas.Inks`);
everything after it - the frame's PNG, its GIF frame (:mod:`secplan.robot.gif`), its
contact-sheet thumbnail - goes to one worker thread as soon as the frame is drawn, in order, so
encoding (zlib and LZW, which let go of the GIL) overlaps the run instead of following it.
:meth:`close` waits for the worker, writes the GIF from the encoded frames and the contact sheet.
A frame the worker cannot write raises at the next frame or at :meth:`close`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any


from secplan.palette import Palette

#: How long the GIF shows each kind of frame (seconds).
HOLD = {"frame": 0.35, "card": 2.0, "failed": 2.0, "end": 2.0}

_WORDS = {"T": "touches", "N": "apart from", "A": "absent with"}


def relation_words(a: str, b: str, symbol: str) -> str:
    """``("hand", "red_apple", "T")`` -> ``"hand touches red_apple"``."""
    return f"{a} {_WORDS.get(symbol, symbol)} {b}"


def relation_diff(expected: Mapping[str, Any], observed: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """The relation lines of two scene descriptions (:func:`secplan.sec.scene.describe`) that
    differ: (only expected, only observed)."""
    def lines(d: Mapping[str, Any]) -> set[str]:
        out: set[str] = set()
        for key, value in d.items():
            for item in value if isinstance(value, list | tuple | set) else [value]:
                out.add(f"{key}: {item}" if key not in ("relations",) else str(item))
        return out

    e, o = lines(expected), lines(observed)
    return sorted(e - o), sorted(o - e)


class Recorder:
    """Collects a run's frames and writes the ``--record`` folder (``None``: records nothing)."""

    def __init__(self, folder: str | Path | None) -> None:
        from secplan.robot.canvas import Inks
        from secplan.robot.frames import Caption

        self.dir = Path(folder) if folder else None
        if self.dir is not None:  # a bad --record DIR fails now, before the run
            from secplan.atomic import prepare_dir

            prepare_dir(self.dir)
        self.lines: list[str] = []
        self.n = 0
        self.frames: list = []  # Pillow "P" images, for the GIF and the contact sheet
        self.inks = Inks()  # the run's one palette: every frame is drawn in it
        self.hold: list[float] = []
        self.caption = Caption()
        self.palette: Palette | None = None
        self.t0 = time.perf_counter()
        self.seconds = 0.0  # run time the recording took (drawing, waiting for the worker)
        self.worker_seconds = 0.0  # CPU time of the worker's jobs (encoding, writing)
        self._pending_card: tuple | None = None
        self._log_seen = 0  # lines of the cell's own log already looked at for events
        self._thumbs: list = []  # each frame's contact-sheet thumbnail, made on the worker
        self._worker = None  # a thread that encodes and writes while the run goes on
        self._gif = None  # run.gif, encoded frame by frame on the worker
        self._jobs: list = []

    @property
    def on(self) -> bool:
        return self.dir is not None

    def log(self, line: str) -> None:
        self.lines.append(line)

    # -------------------------------------------------------------- what the loop says
    def plan(self, number: int, labels: Sequence[str], why: str = "") -> None:
        """Plan ``number`` starts (1 = the first): a title card with its actions."""
        self.caption.plan, self.caption.steps, self.caption.step = number, len(labels), 0
        self.caption.action, self.caption.primitive, self.caption.event = "", "", ""
        if not self.on or not self.frames:
            self._pending_card = (number, list(labels), why)
            return
        self._card(number, labels, why)

    def step(self, k: int, label: str) -> None:
        """Step ``k`` (1-based) of the current plan, ``label`` = ``action(objects)``."""
        self.caption.step, self.caption.action, self.caption.primitive = k, label, ""

    def image(self, cell, tag: str, primitive: str = "") -> None:
        """A frame of the cell's camera now; ``primitive`` names the one just executed."""
        if not self.on:
            return
        t = time.perf_counter()
        self.caption.primitive = primitive
        if tag == "start":
            self.caption.action = "start"
        elif tag == "end":
            self.caption.step, self.caption.action, self.caption.primitive = 0, "end", ""
        self._add(cell, tag, None, HOLD["end"] if tag == "end" else HOLD["frame"])
        self.seconds += time.perf_counter() - t
        if self._pending_card is not None and tag == "start":
            pending, self._pending_card = self._pending_card, None
            self._card(*pending)

    def failed(self, cell, reason: str, expected: Sequence[str], observed: Sequence[str]) -> None:
        """A frame marked as a failed check (red border, the relations that differ)."""
        if not self.on:
            return
        from secplan.robot.frames import Failure

        t = time.perf_counter()
        self._add(cell, "failed", Failure(reason, list(expected), list(observed)), HOLD["failed"])
        self.seconds += time.perf_counter() - t

    def json(self, name: str, data: Any) -> None:
        if self.dir is None:
            return
        from secplan.atomic import write_bytes

        write_bytes(self.dir / name, (json.dumps(data, indent=1) + "\n").encode(), sync=False)

    def close(self) -> None:
        """Write ``log.txt``, ``run.gif``, ``contact_sheet.png`` (and ``run.mp4``)."""
        if self.dir is None:
            return
        from secplan.atomic import write_bytes
        from secplan.robot import frames as fr

        t = time.perf_counter()
        try:
            if self.frames:
                sheet = self._background(self._write_sheet)
                self._finish_jobs()
                palette = self.inks.palette()  # the last frame's: it holds every earlier one's
                write_bytes(self.dir / "run.gif", self._gif.gif(palette), sync=False)
                sheet.result()
                for img in self.frames:
                    img.putpalette(palette)
                if fr.mp4_via_ffmpeg(self.frames, self.hold, self.dir / "run.mp4"):
                    self.lines.append("wrote run.mp4")
        finally:
            if self._worker is not None:
                self._worker.shutdown(wait=True, cancel_futures=True)
                self._worker = None
            if self._gif is not None:
                self._gif.close()
        self.seconds += time.perf_counter() - t
        write_bytes(self.dir / "log.txt", ("\n".join(self.lines) + "\n").encode(), sync=False)

    # -------------------------------------------------------------- drawing
    def _card(self, number: int, labels: Sequence[str], why: str) -> None:
        from secplan.robot.frames import title_card

        t = time.perf_counter()
        size = self.frames[-1].size[::-1]
        title = "plan 1" if number == 1 else f"replan: plan {number}"
        lines = ([f"why: {why}"] if why else []) + [f"{k}. {s}" for k, s in enumerate(labels, 1)]
        self.caption.time_s = self._clock()
        self._write(title_card(size, title, lines, self.caption, self.inks), f"plan{number}",
                    HOLD["card"])
        self.seconds += time.perf_counter() - t

    def _clock(self) -> float:
        """Run time so far, without the time spent recording."""
        return time.perf_counter() - self.t0 - self.seconds

    def _add(self, cell, tag: str, failure, hold: float) -> None:
        from secplan.robot.frames import frame

        image = cell.snapshot()
        log = getattr(cell, "log", None)
        if isinstance(log, list):  # the cell's faults ("fault: red_apple slipped ...") as events
            for line in log[self._log_seen:]:
                if isinstance(line, str) and line.startswith("fault: "):
                    self.caption.event = line[len("fault: "):]
            self._log_seen = len(log)
        get = getattr(cell, "snapshot_labels", None)
        labels = get() if get is not None else None
        if self.palette is None:  # the cell's own palette, so its bodies and tags agree
            own = getattr(cell, "palette", None)
            self.palette = own if isinstance(own, Palette) else Palette(
                labels or (), supports=getattr(cell, "supports", ()))
        self.caption.time_s = self._clock()
        self._write(frame(image, self.palette, self.caption, labels, failure, self.inks), tag, hold)

    def _write(self, img, tag: str, hold: float) -> None:
        self.n += 1
        self.frames.append(img)
        self.hold.append(hold)
        self._thumbs.append(None)
        self._background(self._write_frame, self.n, tag, img, hold)

    # -------------------------------------------------------------- the worker thread
    def _background(self, job, *args):
        """Run ``job(*args)`` on the worker thread (started with the first frame); a job that
        failed (a frame that cannot be written) raises here, at the next frame."""
        if self._worker is None:
            from concurrent.futures import ThreadPoolExecutor

            self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="secplan-record")
        while self._jobs and self._jobs[0].done():
            self._jobs.pop(0).result()
        future = self._worker.submit(self._timed, job, *args)
        self._jobs.append(future)
        return future

    def _timed(self, job, *args) -> None:
        t = time.thread_time()
        try:
            job(*args)
        finally:
            self.worker_seconds += time.thread_time() - t

    def _finish_jobs(self) -> None:
        while self._jobs:
            self._jobs.pop(0).result()

    def _write_frame(self, n: int, tag: str, img, hold: float) -> None:
        """The frame's PNG, its GIF frame and its contact-sheet thumbnail (on the worker)."""
        import numpy as np

        from secplan.atomic import write_bytes
        from secplan.robot.frames import png_bytes, thumbnail
        from secplan.robot.gif import GifFrames

        # the recording is made again by rerunning: its files are written atomically but not
        # fsynced (docs/recordings.md, "Cost")
        write_bytes(self.dir / f"{n:03d}_{tag}.png", png_bytes(img), sync=False)
        if self._gif is None:
            self._gif = GifFrames()
        self._gif.add(np.asarray(img), hold)
        self._thumbs[n - 1] = thumbnail(img)

    def _write_sheet(self) -> None:
        from secplan.atomic import write_bytes
        from secplan.robot.frames import contact_sheet, png_bytes

        write_bytes(self.dir / "contact_sheet.png", png_bytes(contact_sheet(self._thumbs), level=3),
                    sync=False)
