"""Drawing straight into palette indices: the recorded frames' canvas.

A recorded frame (:mod:`secplan.robot.frames`) is flat colours - the camera image of the
kinematic cell, the caption bar, name tags, the legend - plus anti-aliased text. Drawing it in
RGB and then reducing it to a palette ("quantize") cost more than drawing it; here it is drawn
as a ``uint8`` array of palette indices from the start, so a frame is ready for the PNG and
GIF encoders as soon as it is drawn, and every frame of a run shares one palette (the GIF gets
one colour table, and consecutive frames can be compared index by index).

* :class:`Inks` is a run's palette: up to 256 colours, each at one index for the whole run
  (indices are handed out in order, so an image drawn early stays right when later frames
  add colours). Past 256 a new colour gets the nearest existing one.
* Text is rendered once per (text, size, colour, background) by FreeType into a coverage mask
  and mapped to :data:`LEVELS` shades between its colour and its background - the same
  anti-aliasing an RGB drawing has, at 8 steps (the former 64-colour quantization kept about
  as many); the results are cached, as text repeats from frame to frame.
* A camera image with few colours (the kinematic cell draws flat boxes) is indexed exactly;
  one with many (the pybullet cell's shaded renders) is reduced to :data:`CAMERA_COLOURS`
  colours of its own, as every frame was before, which join the palette unless it holds one
  within :data:`NEAR` already (then that one is used; past 256 colours, the nearest).

Rectangles follow Pillow's convention (both corners inclusive), so the drawing code reads as
it did when it used ``ImageDraw``.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence

import numpy as np

from secplan.palette import RGB

#: Shades of anti-aliased text, its background and its colour included.
LEVELS = 8
#: Palette entries given to a photo-like camera image (many colours: the pybullet renders).
CAMERA_COLOURS = 64
#: Beyond this many distinct colours a camera image is treated as a photo.
FLAT_LIMIT = 96
#: A photo's colour within this much (per channel) of one in the palette is drawn with that one.
NEAR = 6


@functools.lru_cache(maxsize=8)
def font(size: int):
    """Pillow's default scalable font at ``size`` pixels (loaded once per size)."""
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


class Inks:
    """One run's palette, and the text and sprites drawn with it (cached)."""

    def __init__(self) -> None:
        self.colours: list[RGB] = []
        self._at: dict[RGB, int] = {}
        self._ramps: dict[tuple[RGB, RGB], np.ndarray] = {}
        self._texts: dict[tuple, tuple[np.ndarray, np.ndarray, int]] = {}
        self.sprites: dict[tuple, np.ndarray] = {}  # frames.py's cached tags, legends
        self._palette: tuple[list, bytes] | None = None

    def __call__(self, colour: Sequence[int]) -> int:
        """The index of ``colour`` (added if new and there is room)."""
        if type(colour) is tuple:  # the common case: a palette colour seen before
            k = self._at.get(colour)  # type: ignore[arg-type]
            if k is not None:
                return k
        c: RGB = (int(colour[0]), int(colour[1]), int(colour[2]))
        k = self._at.get(c)
        if k is None:
            if len(self.colours) < 256:
                k = len(self.colours)
                self.colours.append(c)
            else:  # full: the nearest colour there is
                d = np.abs(np.asarray(self.colours, int) - np.asarray(c)).sum(axis=1)
                k = int(d.argmin())
            self._at[c] = k
        return k

    def palette(self) -> bytes:
        """The palette as Pillow's ``putpalette`` wants it (768 bytes)."""
        if self._palette is None or len(self._palette[0]) != len(self.colours):
            flat = bytes(v for c in self.colours for v in c)
            self._palette = (list(self.colours), flat + bytes(768 - len(flat)))
        return self._palette[1]

    def rgb(self) -> np.ndarray:
        """The palette as a 256 x 3 array (index -> RGB)."""
        out = np.zeros((256, 3), np.uint8)
        out[:len(self.colours)] = self.colours
        return out

    def ramp(self, fg: RGB, bg: RGB) -> np.ndarray:
        """Coverage (0-255) -> index of the shade between ``bg`` (0) and ``fg`` (255)."""
        key = (tuple(fg), tuple(bg))
        lut = self._ramps.get(key)
        if lut is None:
            steps = [self(tuple(round(b + (f - b) * s / (LEVELS - 1)) for f, b in zip(fg, bg)))
                     for s in range(LEVELS)]
            level = (np.arange(256) * (LEVELS - 1) + 127) // 255
            lut = np.asarray(steps, np.uint8)[level]
            self._ramps[key] = lut  # type: ignore[index]
        return lut

    def text(self, s: str, size: int, fg: RGB, bg: RGB) -> tuple[np.ndarray, np.ndarray, int]:
        """``s`` as (indices, mask of the inked pixels, x offset of the block from the pen's
        start), placed as ``ImageDraw.text`` places it."""
        key = (s, size, fg, bg)
        hit = self._texts.get(key)
        if hit is None:
            cover, dx = coverage(s, size)
            hit = (self.ramp(fg, bg)[cover], cover > 0, dx)
            if len(self._texts) > 512:  # captions carry the time: don't keep them all
                self._texts.clear()
            self._texts[key] = hit
        return hit

    def camera(self, image: np.ndarray) -> np.ndarray:
        """An RGB camera image (H x W x 3) as indices (H x W)."""
        rgb = np.ascontiguousarray(image[:, :, :3], np.uint8)
        packed = rgb[..., 0].astype(np.uint32).ravel()  # 0xRRGGBB, in place
        packed <<= 8
        packed |= rgb[..., 1].ravel()
        packed <<= 8
        packed |= rgb[..., 2].ravel()
        # flat pictures are long runs of one colour: index the runs, not the pixels
        bounds = np.flatnonzero(packed[1:] != packed[:-1]) + 1
        if 4 * len(bounds) < packed.size:
            bounds = np.concatenate(([0], bounds, [packed.size]))
            runs = packed[bounds[:-1]]
            colours = np.sort(runs)  # np.unique would import numpy.ma (15 ms) on first use
            colours = colours[np.concatenate(([True], colours[1:] != colours[:-1]))]
            if len(colours) <= FLAT_LIMIT:
                lut = np.asarray([self(((int(v) >> 16) & 255, (int(v) >> 8) & 255, int(v) & 255))
                                  for v in colours], np.uint8)
                return np.repeat(lut[np.searchsorted(colours, runs)],
                                 bounds[1:] - bounds[:-1]).reshape(rgb.shape[:2])
        return self._photo(rgb)

    def _photo(self, rgb: np.ndarray) -> np.ndarray:
        """A photo-like image: reduced to :data:`CAMERA_COLOURS` colours of its own (as each
        frame was before there was one palette), each of them the palette's colour within
        :data:`NEAR` where there is one, else a new entry (the nearest once the palette is full)."""
        from PIL import Image

        q = Image.fromarray(rgb).quantize(CAMERA_COLOURS, method=Image.Quantize.FASTOCTREE)
        idx = np.asarray(q)
        pal = np.asarray(q.getpalette() or [0, 0, 0], int).reshape(-1, 3)[:int(idx.max()) + 1]
        lut = np.zeros(256, np.uint8)
        for k, c in enumerate(pal):
            if self.colours:
                d = np.abs(np.asarray(self.colours, int) - c).max(axis=1)
                best = int(d.argmin())
                if d[best] <= NEAR:
                    lut[k] = best
                    continue
            lut[k] = self(tuple(int(v) for v in c))
        return lut[idx]


# ------------------------------------------------------------------ drawing on index arrays
def fill(a: np.ndarray, x0: int, y0: int, x1: int, y1: int, k: int) -> None:
    """Fill the rectangle with corners (x0, y0) and (x1, y1), both inclusive, clipped."""
    a[max(y0, 0):max(y1 + 1, 0), max(x0, 0):max(x1 + 1, 0)] = k


def outline(a: np.ndarray, x0: int, y0: int, x1: int, y1: int, k: int) -> None:
    """The one-pixel outline of that rectangle."""
    fill(a, x0, y0, x1, y0, k)
    fill(a, x0, y1, x1, y1, k)
    fill(a, x0, y0, x0, y1, k)
    fill(a, x1, y0, x1, y1, k)


def line(a: np.ndarray, x0: int, y0: int, x1: int, y1: int, k: int) -> None:
    """A one-pixel line from (x0, y0) to (x1, y1), clipped."""
    n = max(abs(x1 - x0), abs(y1 - y0))
    t = np.arange(n + 1)
    xs = x0 + ((x1 - x0) * t * 2 + n) // (2 * n) if n else t + x0  # rounded, in integers
    ys = y0 + ((y1 - y0) * t * 2 + n) // (2 * n) if n else t + y0
    ok = (xs >= 0) & (xs < a.shape[1]) & (ys >= 0) & (ys < a.shape[0])
    a[ys[ok], xs[ok]] = k


def blit(a: np.ndarray, block: np.ndarray, x: int, y: int, mask: np.ndarray | None = None) -> None:
    """Copy ``block`` (indices) with its top left at (x, y), only where ``mask``, clipped."""
    h, w = block.shape
    x0, y0 = max(x, 0), max(y, 0)
    x1, y1 = min(x + w, a.shape[1]), min(y + h, a.shape[0])
    if x1 <= x0 or y1 <= y0:
        return
    src = block[y0 - y:y1 - y, x0 - x:x1 - x]
    if mask is None:
        a[y0:y1, x0:x1] = src
    else:
        np.copyto(a[y0:y1, x0:x1], src, where=mask[y0 - y:y1 - y, x0 - x:x1 - x])


#: Text is drawn in pieces cached on their own: runs of non-digits, and digits one by one
#: (captions repeat from frame to frame except for their numbers: the run time, step k/n).
_PIECE = re.compile(r"\d|\D+")


def text(a: np.ndarray, inks: Inks, xy: tuple[int, int], s: str, size: int, fg: RGB, bg: RGB) -> None:
    """Draw ``s`` at ``xy`` (top left, as ``ImageDraw.text``) on a background of colour ``bg``."""
    x = xy[0]
    for piece in _PIECE.findall(s):
        block, mask, dx = inks.text(piece, size, fg, bg)
        blit(a, block, x + dx, xy[1], mask)
        x += text_width(piece, size)


@functools.lru_cache(maxsize=1024)
def _glyph(ch: str, size: int) -> tuple[np.ndarray, int, int]:
    """One character as FreeType renders it at the pen's origin: (coverage 0-255, how far
    left of the origin the mask starts, the advance in pixels)."""
    from PIL import Image, ImageDraw

    f = font(size)
    left, _top, right, bottom = f.getbbox(ch)
    pad = max(0, -int(left))
    im = Image.new("L", (max(int(right) + pad, 1), max(int(bottom), 1)), 0)
    ImageDraw.Draw(im).text((pad, 0), ch, fill=255, font=f)
    return np.asarray(im), pad, int(round(f.getlength(ch)))


def coverage(s: str, size: int) -> tuple[np.ndarray, int]:
    """The coverage mask of ``s`` and its x offset from the pen's start, made of its glyphs.

    Pillow's default font is laid out without kerning and with whole-pixel advances (the
    "basic" layout of a hinted font), so a string is its glyphs side by side, each at the sum of
    the advances before it: what ``ImageDraw.text`` draws, glyph by glyph. Each glyph is
    rendered once per size; FreeType costs a fraction of a millisecond per string, and every
    frame's caption is a new string."""
    placed, x = [], 0
    for ch in s:
        g, pad, adv = _glyph(ch, size)
        placed.append((g, x - pad))
        x += adv
    x0 = min((at for _g, at in placed), default=0)
    width = max((at + g.shape[1] for g, at in placed), default=1) - x0
    out = np.zeros((max((g.shape[0] for g, _at in placed), default=1), max(width, 1)), np.uint8)
    for g, at in placed:
        region = out[:g.shape[0], at - x0:at - x0 + g.shape[1]]
        np.maximum(region, g, out=region)
    return out, x0


def text_width(s: str, size: int) -> int:
    """The advance width of ``s`` in pixels (as ``ImageDraw.textlength``: no kerning)."""
    return sum(_glyph(ch, size)[2] for ch in s)


def enlarge_into(a: np.ndarray, top: int, idx: np.ndarray, scale: int) -> None:
    """``idx`` enlarged ``scale`` times (nearest neighbour) into rows ``top``... of ``a``
    (whose width must be ``scale`` times ``idx``'s)."""
    h, w = idx.shape
    rows = a[top:top + h * scale]
    wide = _WIDE.get(scale)
    if wide is None:
        big = np.repeat(idx, scale, axis=1)
    else:  # each index repeated by one multiplication: 2 -> one uint16 holding it twice
        big = (idx.astype(wide) * _REPEAT[scale]).view(np.uint8).reshape(h, w * scale)
    for k in range(scale):
        rows[k::scale] = big


_WIDE = {2: np.uint16, 4: np.uint32}
_REPEAT = {2: 0x0101, 4: 0x01010101}


def to_image(a: np.ndarray, inks: Inks):
    """The index array as a Pillow "P" image with the run's palette (so far)."""
    from PIL import Image

    im = Image.frombuffer("P", (a.shape[1], a.shape[0]), np.ascontiguousarray(a).tobytes(),
                          "raw", "P", 0, 1)
    im.putpalette(inks.palette())
    return im
