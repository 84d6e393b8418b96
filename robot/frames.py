"""Recorded frames a person can follow without the log (``secplan run --record DIR``).

A camera image alone says nothing about what the robot is doing. Every frame this module makes
is the backend's image enlarged, framed by

* a **caption bar**: ``step k/n``, the action with its objects, the movement primitive, the
  run time and which plan (1 = the first, 2 = after the first replan) is being executed;
* **name tags** beside each object, in the object's palette colour (:mod:`secplan.palette`),
  drawn at the pixel the backend reports for it (:meth:`Labelled.snapshot_labels`);
* a **legend** (every object shown, its colour and name);
* for a failed check, a **red border** and the relations that differ, expected against
  observed, in place of the usual footer.

A replan gets a **title card** of its own (the reason and the new plan), so the moment the plan
changes is a frame one can point at. :func:`contact_sheet` tiles the frames into one picture,
:func:`png_bytes` encodes a frame, :mod:`secplan.robot.gif` builds the animated GIF and
:func:`mp4_via_ffmpeg` an MP4 where ffmpeg exists.

Frames are drawn straight into palette indices (:mod:`secplan.robot.canvas`), one palette for
the whole run, and returned as Pillow "P" images; Pillow's FreeType renders the glyphs.
"""

from __future__ import annotations

import shutil
import struct
import subprocess
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from secplan.palette import RGB, Palette, ink
from secplan.robot.canvas import (Inks, blit, enlarge_into, fill, font, line, outline, text,
                                  text_width, to_image)

#: Enlargement of the backend's image (nearest neighbour: flat regions stay flat).
SCALE = 2
CAPTION_H = 46
FOOTER_H = 74
BORDER = 6
FAIL_RED = (220, 20, 30)
BACKGROUND = (255, 255, 255)
BAR = (40, 44, 52)
EVENT = (255, 190, 70)
CARD = (250, 240, 200)
WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
PALE = (200, 210, 220)      # the caption's second line
DARK = (20, 20, 20)         # text on white
GREY_TEXT = (80, 80, 80)
TAG_LINE = (30, 30, 30)
SWATCH_LINE = (60, 60, 60)
POINTER = (40, 40, 40)      # the line from a tag to its object


@dataclass
class Caption:
    """What a frame says about the moment it shows."""

    step: int = 0            # 1-based; 0 = before the first action
    steps: int = 0
    action: str = ""         # e.g. "put_on_top(red_apple, table)"
    primitive: str = ""      # e.g. "grasp"
    time_s: float = 0.0
    plan: int = 1
    event: str = ""          # something that went wrong in the world (a fault, a slip)

    def lines(self) -> tuple[str, str]:
        head = (f"step {self.step}/{self.steps}  {self.action}" if self.step
                else (self.action or "start"))
        tail = "  ".join(x for x in (f"primitive: {self.primitive}" if self.primitive else "",
                                     f"t = {self.time_s:.2f} s", f"plan {self.plan}") if x)
        return head, tail


@dataclass
class Failure:
    """A failed check shown on its frame: the reason and the differing relations."""

    reason: str
    expected: Sequence[str] = field(default_factory=list)
    observed: Sequence[str] = field(default_factory=list)


def tag_size(name: str) -> tuple[int, int]:
    """Width and height in pixels of ``name``'s tag (the name on its colour, outlined)."""
    return text_width(name, 12) + 9, 17


def _tag(inks: Inks, name: str, colour: RGB) -> np.ndarray:
    """One name tag as indices; cached per run, name and colour."""
    key = ("tag", name, colour)
    tag = inks.sprites.get(key)
    if tag is None:
        w, h = tag_size(name)
        tag = np.full((h, w), inks(colour), np.uint8)
        outline(tag, 0, 0, w - 1, h - 1, inks(TAG_LINE))
        text(tag, inks, (4, 1), name, 12, ink(colour), colour)
        inks.sprites[key] = tag
    return tag


def _legend(inks: Inks, entries: tuple[tuple[str, RGB], ...], width: int) -> np.ndarray:
    """The legend block (swatch + name per object, wrapped to ``width``); cached per run, since
    it is the same on every frame."""
    key = ("legend", entries, width)
    block = inks.sprites.get(key)
    if block is None:
        block = np.full((FOOTER_H - 8, width), inks(BACKGROUND), np.uint8)
        x, y = 0, 0
        for name, colour in entries:
            w = text_width(name, 12) + 22
            if x + w > width and x > 0:
                x, y = 0, y + 18
            fill(block, x, y + 2, x + 12, y + 14, inks(colour))
            outline(block, x, y + 2, x + 12, y + 14, inks(SWATCH_LINE))
            text(block, inks, (x + 16, y), name, 12, DARK, BACKGROUND)
            x += w + 8
        inks.sprites[key] = block
    return block


def _tags(a: np.ndarray, inks: Inks, labels: Mapping[str, tuple[float, float]], palette: Palette,
          top: int, width: int, height: int) -> None:
    """Name tags at each object's pixel, pushed down where two would overlap."""
    placed: list[tuple[int, int, int, int]] = []
    pointer = inks(POINTER)
    for name, (px, py) in sorted(labels.items(), key=lambda kv: (kv[1][1], kv[1][0])):
        x, y = int(px * SCALE), int(py * SCALE) + top
        tag = _tag(inks, name, palette[name])
        tw = tag.shape[1] - 1
        bx = min(max(x - tw // 2, 2), width - tw - 2)
        by = max(y - 22, top + 2)
        while any(bx < r and bx + tw > lft and by < b and by + 16 > t for lft, t, r, b in placed):
            by += 17
        by = min(by, top + height - 18)
        line(a, x, y, bx + tw // 2, by + 16, pointer)
        blit(a, tag, bx, by)
        placed.append((bx, by, bx + tw, by + 16))


def frame(image: np.ndarray, palette: Palette, caption: Caption,
          labels: Mapping[str, tuple[float, float]] | None = None,
          failure: Failure | None = None, inks: Inks | None = None):
    """The annotated frame for one camera ``image`` (H x W x 3 uint8): a Pillow "P" image
    drawn with ``inks`` (a run's palette, :class:`~secplan.robot.canvas.Inks`; a fresh one if
    not given)."""
    inks = inks if inks is not None else Inks()
    h, w = image.shape[:2]
    W, H = w * SCALE, h * SCALE
    a = np.full((CAPTION_H + H + FOOTER_H, W), inks(BACKGROUND), np.uint8)
    enlarge_into(a, CAPTION_H, inks.camera(image), SCALE)
    fill(a, 0, 0, W, CAPTION_H - 1, inks(BAR))
    head, tail = caption.lines()
    text(a, inks, (8, 4), head, 15, WHITE, BAR)
    text(a, inks, (8, 25), tail, 12, PALE, BAR)
    names = sorted(labels) if labels else []
    if labels:
        _tags(a, inks, labels, palette, CAPTION_H, W, H)
    if caption.event:
        fill(a, 0, CAPTION_H, W, CAPTION_H + 20, inks(EVENT))
        text(a, inks, (8, CAPTION_H + 3), _fit(f"! {caption.event}", W - 16, 12), 12,
             BLACK, EVENT)
    foot = CAPTION_H + H
    if failure is None:
        blit(a, _legend(inks, tuple((n, palette[n]) for n in names), W - 16), 8, foot + 6)
    else:
        text(a, inks, (8, foot + 4), _fit(f"check failed: {failure.reason}", W - 16, 12), 12,
             FAIL_RED, BACKGROUND)
        for dy, head, rows in ((22, "expected: ", failure.expected),
                               (40, "observed: ", failure.observed)):
            text(a, inks, (8, foot + dy), _fit(head + ", ".join(rows), W - 16, 12), 12, DARK,
                 BACKGROUND)
        red = inks(FAIL_RED)
        for k in range(BORDER):
            outline(a, k, k, a.shape[1] - 1 - k, a.shape[0] - 1 - k, red)
    return to_image(a, inks)


def _fit(s: str, width: int, size: int) -> str:
    """``s`` cut with an ellipsis to fit ``width`` pixels."""
    if text_width(s, size) <= width:
        return s
    while s and text_width(s + "...", size) > width:
        s = s[:-1]
    return s + "..."


def _wrap(s: str, width: int, size: int) -> list[str]:
    """``s`` broken at spaces into lines of at most ``width`` pixels."""
    out: list[str] = []
    row = ""
    for word in s.split(" "):
        cand = f"{row} {word}" if row else word
        if row and text_width(cand, size) > width:
            out.append(row)
            row = "    " + word
        else:
            row = cand
    out.append(row)
    return [_fit(x, width, size) for x in out]


def title_card(size: tuple[int, int], title: str, lines: Sequence[str],
               caption: Caption | None = None, inks: Inks | None = None):
    """A full frame of text (``size`` = (height, width); a Pillow "P" image drawn with
    ``inks``): used when the plan changes."""
    inks = inks if inks is not None else Inks()
    h, w = size
    a = np.full((h, w), inks(CARD), np.uint8)
    fill(a, 0, 0, w, CAPTION_H - 1, inks(BAR))
    text(a, inks, (8, 10), title, 18, WHITE, BAR)
    y = CAPTION_H + 14
    for row in lines:
        for part in _wrap(row, w - 32, 14):
            if y > h - 50:
                break
            text(a, inks, (16, y), part, 14, DARK, CARD)
            y += 20
        y += 4
    if caption is not None:
        text(a, inks, (16, h - 26), f"t = {caption.time_s:.2f} s", 12, GREY_TEXT, CARD)
    return to_image(a, inks)


def thumbnail(image, shrink: int = 3):
    """``image`` (a Pillow image) at ``1/shrink`` of its size, each pixel the mean of a
    ``shrink`` x ``shrink`` block: an RGB image for :func:`contact_sheet`."""
    w, h = image.size
    tw, th = w // shrink, h // shrink
    return image.convert("RGB").reduce(shrink, (0, 0, tw * shrink, th * shrink))


def contact_sheet(thumbs: Sequence, columns: int = 6):
    """The frames' thumbnails (:func:`thumbnail`, all one size) as one numbered grid (RGB)."""
    from PIL import Image, ImageDraw

    if not thumbs:
        raise ValueError("contact_sheet: no frames")
    tw, th = thumbs[0].size
    rows = -(-len(thumbs) // columns)
    sheet = Image.new("RGB", (columns * (tw + 4) + 4, rows * (th + 4) + 4), (230, 230, 230))
    draw = ImageDraw.Draw(sheet)
    small = font(12)
    for k, t in enumerate(thumbs):
        r, c = divmod(k, columns)
        x, y = 4 + c * (tw + 4), 4 + r * (th + 4)
        sheet.paste(t, (x, y))
        draw.rectangle([x, y + th - 16, x + 26, y + th], fill=(0, 0, 0))
        draw.text((x + 3, y + th - 15), f"{k + 1}", fill=(255, 255, 255), font=small)
    return sheet


def png_bytes(image, level: int = 1) -> bytes:
    """PNG encoding of a Pillow "P" or "RGB" image: rows unfiltered, then zlib at ``level``
    (1 is fast and, on flat indexed frames, within a few per cent of the smallest).

    Written here rather than by Pillow's PNG plugin, whose adaptive row filters cost more
    than they save on flat pictures and which holds the GIL while it compresses; zlib lets
    go of it, so frames are encoded on a thread while the run goes on."""
    import zlib

    a = np.asarray(image)
    if image.mode == "P":
        colour_type, used = 3, int(a.max()) + 1
        plte = bytes(image.getpalette()[:3 * used])  # type: ignore[index]
    elif image.mode == "RGB":
        colour_type, plte = 2, b""
    else:
        raise ValueError(f"png_bytes: mode {image.mode} (P or RGB)")
    h, w = a.shape[:2]
    rows = np.zeros((h, 1 + a[0].size), np.uint8)  # each row: filter type 0, then its pixels
    rows[:, 1:] = a.reshape(h, -1)
    chunks = [(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, colour_type, 0, 0, 0))]
    if plte:
        chunks.append((b"PLTE", plte))
    chunks += [(b"IDAT", zlib.compress(rows.data, level)), (b"IEND", b"")]
    out = [b"\x89PNG\r\n\x1a\n"]
    for kind, data in chunks:
        out += [struct.pack(">I", len(data)), kind, data,
                struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)]
    return b"".join(out)


def mp4_via_ffmpeg(frames: Sequence, seconds: Sequence[float], path: Path,
                   ffmpeg: str | None = None) -> bool:
    """Write an MP4 to ``path`` through the ``ffmpeg`` program if it is installed; returns
    whether it was written. The video goes to a temporary file in the same folder first and
    is renamed into place, like every secplan write."""
    exe = ffmpeg or shutil.which("ffmpeg")
    if exe is None or not frames:
        return False
    w, h = frames[0].size
    fps = 10
    with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".mp4", delete=False) as tmp:
        tmp_path = Path(tmp.name)
    try:
        try:
            proc = subprocess.run(
                [exe, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                 "-s", f"{w}x{h}", "-r", str(fps), "-i", "-",
                 "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", str(tmp_path)],
                input=b"".join(f.convert("RGB").tobytes() * max(1, round(s * fps))
                               for f, s in zip(frames, seconds)),
                capture_output=True, timeout=120, check=False)
        except (OSError, subprocess.TimeoutExpired):
            return False
        if proc.returncode != 0:
            return False
        tmp_path.replace(path)
        return True
    finally:
        tmp_path.unlink(missing_ok=True)
