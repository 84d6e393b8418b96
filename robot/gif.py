"""An animated GIF built one frame at a time, while the run goes on (``run.gif`` of ``--record``).

Pillow writes an animated GIF in one call, after the last frame; encoding 27 frames then took
as long as drawing them. Here each frame is encoded as soon as it is drawn, on the recorder's
worker thread, and :meth:`GifFrames.gif` only strings the encoded frames together:

* every frame is drawn in the run's one palette (:class:`secplan.robot.canvas.Inks`), which
  only grows, so a frame's indices mean the same under the final palette: the GIF has one
  global colour table and no frame carries its own;
* a frame stores only the rectangle that changed since the frame before, and a frame that is
  the same as the one before lengthens that one instead (what Pillow's own writer does);
* the LZW data of each rectangle comes from Pillow (a one-frame GIF, written to a real file so
  that the encoder lets go of the GIL) and is cut out of it by the GIF89a block structure.
"""

from __future__ import annotations

import struct

import numpy as np

#: Disposal method 1 ("do not dispose"): each rectangle is drawn over the frame before.
_DISPOSAL = 1


class GifFrames:
    """The frames of one animation, encoded as they come (all frames one size, "P" indices)."""

    def __init__(self) -> None:
        self.size: tuple[int, int] | None = None  # (width, height)
        self._prev: np.ndarray | None = None
        self._frames: list[list] = []  # [delay in 1/100 s, image descriptor + LZW data]
        self._tmp = None

    def add(self, a: np.ndarray, seconds: float) -> None:
        """Append the frame ``a`` (H x W palette indices) shown for ``seconds``."""
        delay = max(1, round(seconds * 100))
        h, w = a.shape
        if self._prev is None:
            self.size = (w, h)
            box = (0, 0, w, h)
        else:
            if a.shape != self._prev.shape:
                raise ValueError(f"GIF frame of {w} x {h} pixels after {self.size}")
            changed = a != self._prev
            rows = np.flatnonzero(changed.any(axis=1))
            if not rows.size:  # the same picture: show the one before longer
                self._frames[-1][0] += delay
                return
            cols = np.flatnonzero(changed[rows[0]:rows[-1] + 1].any(axis=0))
            box = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        self._prev = a
        self._frames.append([delay, self._encode(a[box[1]:box[3], box[0]:box[2]], box[:2])])

    def _encode(self, part: np.ndarray, at: tuple[int, int]) -> bytes:
        """``part`` as a GIF image block (descriptor at ``at``, no colour table, LZW data)."""
        import tempfile

        from PIL import Image

        h, w = part.shape
        im = Image.frombuffer("P", (w, h), np.ascontiguousarray(part).tobytes(), "raw", "P", 0, 1)
        im.putpalette(bytes(768))  # 256 entries: 8-bit codes, as the global table has
        if self._tmp is None:
            self._tmp = tempfile.TemporaryFile()
        tmp = self._tmp
        tmp.seek(0)
        tmp.truncate()
        im.save(tmp, format="GIF", optimize=False, interlace=False)
        tmp.flush()
        tmp.seek(0)
        return _image_block(tmp.read(), at)

    def gif(self, palette: bytes, loop: bool = True) -> bytes:
        """The animation with ``palette`` (768 bytes, the run's final one) as its colour table."""
        if self.size is None:
            raise ValueError("GIF: no frames")
        w, h = self.size
        out = [b"GIF89a", struct.pack("<HHBBB", w, h, 0xF7, 0, 0), palette[:768].ljust(768, b"\0")]
        if loop:
            out.append(b"\x21\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00")
        for delay, block in self._frames:
            out += [b"\x21\xf9\x04", struct.pack("<BHBB", _DISPOSAL << 2, delay, 0, 0), block]
        out.append(b"\x3b")
        return b"".join(out)

    def close(self) -> None:
        if self._tmp is not None:
            self._tmp.close()
            self._tmp = None


def _image_block(data: bytes, at: tuple[int, int]) -> bytes:
    """The first image of the GIF ``data``: its descriptor (moved to ``at``, any local colour
    table dropped) and its LZW data, up to and with the block terminator."""
    if data[:3] != b"GIF":
        raise ValueError("not a GIF")
    pos = 13
    flags = data[10]
    if flags & 0x80:
        pos += 3 << ((flags & 7) + 1)
    while data[pos] == 0x21:  # extensions: label, then sub-blocks up to an empty one
        pos += 2
        while data[pos]:
            pos += data[pos] + 1
        pos += 1
    if data[pos] != 0x2C:
        raise ValueError("GIF: no image descriptor")
    _sep, _x, _y, w, h, flags = struct.unpack("<BHHHHB", data[pos:pos + 10])
    pos += 10
    if flags & 0x80:  # a local colour table: not needed, the global one is the palette
        pos += 3 << ((flags & 7) + 1)
    start = pos
    pos += 1  # LZW minimum code size
    while data[pos]:
        pos += data[pos] + 1
    pos += 1
    head = struct.pack("<BHHHHB", 0x2C, at[0], at[1], w, h, flags & 0x40)
    return head + data[start:pos]
