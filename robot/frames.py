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
:func:`gif_bytes` makes the animated GIF and :func:`mp4_via_ffmpeg` an MP4 where ffmpeg exists.

Drawing uses Pillow (already needed by matplotlib) and imageio for the GIF.
"""

from __future__ import annotations

import functools
import io
import shutil
import subprocess
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from secplan.palette import Palette, ink

#: Enlargement of the backend's image (nearest neighbour: flat regions stay flat).
SCALE = 2
CAPTION_H = 46
FOOTER_H = 74
BORDER = 6
FAIL_RED = (220, 20, 30)
BACKGROUND = (255, 255, 255)
BAR = (40, 44, 52)
EVENT = (255, 190, 70)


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


@functools.lru_cache(maxsize=8)
def _font(size: int):
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


@functools.lru_cache(maxsize=64)
def _legend_image(entries: tuple[tuple[str, tuple[int, int, int]], ...], width: int):
    """The legend block (swatch + name per object, wrapped to ``width``); cached, since it is
    the same on every frame of a run."""
    from PIL import Image, ImageDraw

    font = _font(12)
    img = Image.new("RGB", (width, FOOTER_H - 8), BACKGROUND)
    draw = ImageDraw.Draw(img)
    x, y = 0, 0
    for name, colour in entries:
        w = int(draw.textlength(name, font=font)) + 22
        if x + w > width and x > 0:
            x, y = 0, y + 18
        draw.rectangle([x, y + 2, x + 12, y + 14], fill=colour, outline=(60, 60, 60))
        draw.text((x + 16, y), name, fill=(20, 20, 20), font=font)
        x += w + 8
    return img


@functools.lru_cache(maxsize=256)
def _tag_image(name: str, colour: tuple[int, int, int]):
    """One name tag (the name on its colour, outlined); cached per name and colour."""
    from PIL import Image, ImageDraw

    font = _font(12)
    tw = int(font.getlength(name)) + 8
    img = Image.new("RGB", (tw + 1, 17), colour)
    draw = ImageDraw.Draw(img)
    draw.rectangle([0, 0, tw, 16], outline=(30, 30, 30))
    draw.text((4, 1), name, fill=ink(colour), font=font)
    return img


def _tags(canvas, draw, labels: Mapping[str, tuple[float, float]], palette: Palette, top: int,
          width: int, height: int) -> None:
    """Name tags at each object's pixel, pushed down where two would overlap."""
    placed: list[tuple[int, int, int, int]] = []
    for name, (px, py) in sorted(labels.items(), key=lambda kv: (kv[1][1], kv[1][0])):
        x, y = int(px * SCALE), int(py * SCALE) + top
        tag = _tag_image(name, palette[name])
        tw = tag.width - 1
        bx = min(max(x - tw // 2, 2), width - tw - 2)
        by = max(y - 22, top + 2)
        while any(bx < r and bx + tw > lft and by < b and by + 16 > t for lft, t, r, b in placed):
            by += 17
        by = min(by, top + height - 18)
        draw.line([x, y, bx + tw // 2, by + 16], fill=(40, 40, 40), width=1)
        canvas.paste(tag, (bx, by))
        placed.append((bx, by, bx + tw, by + 16))


def frame(image: np.ndarray, palette: Palette, caption: Caption,
          labels: Mapping[str, tuple[float, float]] | None = None,
          failure: Failure | None = None):
    """The annotated frame (a Pillow RGB image) for one camera ``image`` (H x W x 3 uint8)."""
    from PIL import Image, ImageDraw

    h, w = image.shape[:2]
    W, H = w * SCALE, h * SCALE
    canvas = Image.new("RGB", (W, CAPTION_H + H + FOOTER_H), BACKGROUND)
    big = np.repeat(np.repeat(np.ascontiguousarray(image[:, :, :3], np.uint8), SCALE, 0), SCALE, 1)
    canvas.paste(Image.fromarray(big), (0, CAPTION_H))
    draw = ImageDraw.Draw(canvas)
    small, normal = _font(12), _font(15)
    draw.rectangle([0, 0, W, CAPTION_H - 1], fill=BAR)
    head, tail = caption.lines()
    draw.text((8, 4), head, fill=(255, 255, 255), font=normal)
    draw.text((8, 25), tail, fill=(200, 210, 220), font=small)
    names = sorted(labels) if labels else []
    if labels:
        _tags(canvas, draw, labels, palette, CAPTION_H, W, H)
    if caption.event:
        draw.rectangle([0, CAPTION_H, W, CAPTION_H + 20], fill=EVENT)
        draw.text((8, CAPTION_H + 3), _fit(draw, f"! {caption.event}", W - 16, small),
                  fill=(0, 0, 0), font=small)
    foot = CAPTION_H + H
    if failure is None:
        canvas.paste(_legend_image(tuple((n, palette[n]) for n in names), W - 16), (8, foot + 6))
    else:
        draw.text((8, foot + 4), _fit(draw, f"check failed: {failure.reason}", W - 16, small),
                  fill=FAIL_RED, font=small)
        draw.text((8, foot + 22), _fit(draw, "expected: " + ", ".join(failure.expected), W - 16,
                                       small), fill=(20, 20, 20), font=small)
        draw.text((8, foot + 40), _fit(draw, "observed: " + ", ".join(failure.observed), W - 16,
                                       small), fill=(20, 20, 20), font=small)
        for k in range(BORDER):
            draw.rectangle([k, k, canvas.width - 1 - k, canvas.height - 1 - k], outline=FAIL_RED)
    return canvas


def _fit(draw, text: str, width: int, font) -> str:
    """``text`` cut with an ellipsis to fit ``width`` pixels."""
    if draw.textlength(text, font=font) <= width:
        return text
    while text and draw.textlength(text + "...", font=font) > width:
        text = text[:-1]
    return text + "..."


def _wrap(draw, text: str, width: int, font) -> list[str]:
    """``text`` broken at spaces into lines of at most ``width`` pixels."""
    out: list[str] = []
    line = ""
    for word in text.split(" "):
        cand = f"{line} {word}" if line else word
        if line and draw.textlength(cand, font=font) > width:
            out.append(line)
            line = "    " + word
        else:
            line = cand
    out.append(line)
    return [_fit(draw, x, width, font) for x in out]


def title_card(size: tuple[int, int], title: str, lines: Sequence[str],
               caption: Caption | None = None):
    """A full frame of text (``size`` = (height, width), a Pillow image): used when the plan
    changes."""
    from PIL import Image, ImageDraw

    h, w = size
    canvas = Image.new("RGB", (w, h), (250, 240, 200))
    draw = ImageDraw.Draw(canvas)
    draw.rectangle([0, 0, w, CAPTION_H - 1], fill=BAR)
    draw.text((8, 10), title, fill=(255, 255, 255), font=_font(18))
    font = _font(14)
    y = CAPTION_H + 14
    for line in lines:
        for part in _wrap(draw, line, w - 32, font):
            if y > h - 50:
                break
            draw.text((16, y), part, fill=(20, 20, 20), font=font)
            y += 20
        y += 4
    if caption is not None:
        draw.text((16, h - 26), f"t = {caption.time_s:.2f} s", fill=(80, 80, 80), font=_font(12))
    return canvas


def contact_sheet(frames: Sequence, columns: int = 6, shrink: int = 3):
    """All frames (Pillow images) as one grid of thumbnails (each ``1/shrink`` of its size),
    numbered."""
    from PIL import Image, ImageDraw

    if not frames:
        raise ValueError("contact_sheet: no frames")
    w, h = frames[0].size
    th, tw = h // shrink, w // shrink
    rows = -(-len(frames) // columns)
    sheet = Image.new("RGB", (columns * (tw + 4) + 4, rows * (th + 4) + 4), (230, 230, 230))
    draw = ImageDraw.Draw(sheet)
    font = _font(12)
    for k, f in enumerate(frames):
        r, c = divmod(k, columns)
        x, y = 4 + c * (tw + 4), 4 + r * (th + 4)
        sheet.paste(f.convert("RGB").resize((tw, th), Image.Resampling.BOX), (x, y))
        draw.rectangle([x, y + th - 16, x + 26, y + th], fill=(0, 0, 0))
        draw.text((x + 3, y + th - 15), f"{k + 1}", fill=(255, 255, 255), font=font)
    return sheet


def indexed(image):
    """``image`` with at most 64 colours (Pillow "P" mode): frames are flat colours plus
    anti-aliased text, so nothing visible is lost, and the PNG and GIF encoders get a quarter
    of the data."""
    from PIL import Image

    return image.quantize(colors=64, method=Image.Quantize.FASTOCTREE)


def gif_bytes(frames: Sequence, seconds: Sequence[float]) -> bytes:
    """An animated GIF (looping) of indexed frames (:func:`indexed`), frame ``k`` shown for
    ``seconds[k]``."""
    buf = io.BytesIO()
    frames[0].save(buf, format="GIF", save_all=True, append_images=list(frames[1:]), loop=0,
                   duration=[int(s * 1000) for s in seconds], optimize=False, disposal=1)
    return buf.getvalue()


def png_bytes(image, level: int = 1) -> bytes:
    """PNG encoding of a Pillow image (``level``: zlib effort; 1 is fast and, on flat indexed
    frames, within a few per cent of the smallest)."""
    buf = io.BytesIO()
    image.save(buf, format="PNG", compress_level=level)
    return buf.getvalue()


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
