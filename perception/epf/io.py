"""Reading and writing what ``secplan epf`` filters: images, ``.npy`` arrays, ``.csv`` signals.

Every reader turns a problem into one :class:`~secplan.errors.InputError` line naming the
file; every writer goes through :mod:`secplan.atomic`, so an interrupted run never leaves a
half-written output. Images keep OpenCV's channel order (BGR): the filter's Euclidean
colour distance does not depend on the order of the channels.
"""

from __future__ import annotations

import csv
import io
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.lib import format as npy

from secplan import readers
from secplan.atomic import write_bytes, write_text
from secplan.errors import InputError

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp")
ARRAY_SUFFIXES = (".npy",)
TABLE_SUFFIXES = (".csv",)
SUFFIXES = IMAGE_SUFFIXES + ARRAY_SUFFIXES + TABLE_SUFFIXES


@dataclass
class Loaded:
    """Data read from one file and what is needed to write the result back alike.

    ``kind`` is ``"image"``, ``"array"`` or ``"table"``; ``header`` holds a CSV header
    row (or None).
    """

    data: np.ndarray
    kind: str
    header: list[str] | None = field(default=None)


def kind_of(path: str | Path) -> str:
    """``"image"``, ``"array"`` or ``"table"`` from the file name, or InputError."""
    suffix = Path(path).suffix.lower()
    if suffix in IMAGE_SUFFIXES:
        return "image"
    if suffix in ARRAY_SUFFIXES:
        return "array"
    if suffix in TABLE_SUFFIXES:
        return "table"
    raise InputError(
        f"unsupported file type {suffix or '(none)'!r}; expected one of {', '.join(SUFFIXES)}",
        where=str(path),
    )


def read(path: str | Path) -> Loaded:
    """Read an image, ``.npy`` array or ``.csv`` table."""
    path = Path(path)
    kind = kind_of(path)
    if not path.is_file():
        raise readers.why_not(path, "an image, .npy or .csv file")
    if kind == "image":
        return Loaded(read_image(path), kind)
    if kind == "array":
        return Loaded(read_npy(path), kind)
    data, header = read_csv(path)
    return Loaded(data, kind, header)


def write(path: str | Path, data: np.ndarray, like: Loaded) -> None:
    """Write ``data`` in the format of ``path``'s suffix (atomically)."""
    path = Path(path)
    kind = kind_of(path)
    if kind == "image":
        write_image(path, data)
    elif kind == "array":
        write_npy(path, data)
    else:
        write_csv(path, data, like.header)


def read_image(path: Path) -> np.ndarray:
    """Read an image unchanged (8 or 16 bit, gray, colour or colour with alpha).

    Its width x height is read from the header and held to the ``image`` limit before
    anything is decoded (:func:`secplan.readers.read_image_bytes`)."""
    readers.quiet_opencv()
    import cv2

    raw = np.frombuffer(readers.read_image_bytes(path), dtype=np.uint8)
    image = cv2.imdecode(raw, cv2.IMREAD_UNCHANGED) if raw.size else None
    if image is None:
        raise InputError("cannot decode this file as an image", where=str(path))
    return image


def write_image(path: Path, image: np.ndarray) -> None:
    readers.quiet_opencv()
    import cv2

    try:
        ok, encoded = cv2.imencode(path.suffix.lower(), image)
    except cv2.error as exc:
        first = str(exc).strip().splitlines()[-1] if str(exc).strip() else "encoder error"
        raise InputError(
            f"cannot encode a {image.dtype} image with {_channels(image)} channel(s) as "
            f"{path.suffix} ({first})",
            where=str(path),
        ) from None
    if not ok:
        raise InputError(f"cannot encode the image as {path.suffix}", where=str(path))
    write_bytes(path, encoded.tobytes())


def _channels(image: np.ndarray) -> int:
    return 1 if image.ndim == 2 else image.shape[-1]


def read_npy(path: Path) -> np.ndarray:
    """An ``.npy`` array whose header's promise (shape x item size) is the bytes the file
    holds and within the ``text`` byte limit, checked before numpy allocates anything."""
    readers.regular(path, what="an .npy file")
    try:
        with open(path, "rb") as fh:
            version = npy.read_magic(fh)
            if version not in ((1, 0), (2, 0), (3, 0)):
                raise ValueError(f"unknown .npy format version {version}")
            shape, _, dtype = (npy.read_array_header_1_0(fh) if version == (1, 0)
                               else npy.read_array_header_2_0(fh))
            promised = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
            holds = os.fstat(fh.fileno()).st_size - fh.tell()
    except (ValueError, OSError, EOFError, SyntaxError, TypeError) as exc:
        raise InputError(f"not a readable .npy array ({' '.join(str(exc).split())[:160]})",
                         where=str(path)) from None
    if dtype.hasobject:
        raise InputError("an object array (pickled Python objects) is not loaded", where=str(path))
    if promised != holds:
        raise InputError(f"the header promises {promised} bytes of data {tuple(shape)}, the file "
                         f"holds {holds} (a truncated or corrupt file)", where=str(path))
    if promised > readers.limit("text"):
        raise readers.too_large("text", promised, str(path))
    try:
        return np.load(path, allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"not a readable .npy array ({exc})", where=str(path)) from None


def write_npy(path: Path, data: np.ndarray) -> None:
    buffer = io.BytesIO()
    np.save(buffer, data, allow_pickle=False)
    write_bytes(path, buffer.getvalue())


def read_csv(path: Path) -> tuple[np.ndarray, list[str] | None]:
    """Read a table of numbers: one row per sample, one column per signal.

    A first row with any non-numeric cell is a header. Returns a float64 array of shape
    ``(rows, columns)`` and the header (or None).
    """
    text = readers.read_text(path, "text", what="a CSV table", encoding="utf-8-sig")
    rows = [(n, row) for n, row in enumerate(csv.reader(io.StringIO(text)), 1) if row]
    if not rows:
        raise InputError("is empty (no rows)", where=str(path))
    header = None
    if not all(_is_number(cell) for cell in rows[0][1]):
        header = [cell.strip() for cell in rows[0][1]]
        rows = rows[1:]
        if not rows:
            raise InputError("has a header but no data rows", where=str(path))
    width = len(header) if header is not None else len(rows[0][1])
    values = np.empty((len(rows), width), dtype=np.float64)
    for r, (line, row) in enumerate(rows):
        if len(row) != width:
            raise InputError(f"has {len(row)} columns, expected {width}", where=f"{path}:{line}")
        for c, cell in enumerate(row):
            try:
                values[r, c] = float(cell)
            except ValueError:
                raise InputError(
                    f"column {c + 1}: {cell.strip()!r} is not a number", where=f"{path}:{line}"
                ) from None
    return values, header


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def write_csv(path: Path, data: np.ndarray, header: list[str] | None) -> None:
    table = np.asarray(data, dtype=np.float64)
    if table.ndim == 1:
        table = table[:, None]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    if header is not None:
        writer.writerow(header)
    for row in table:
        writer.writerow([_format(v) for v in row])
    write_text(path, out.getvalue())


def _format(value: float) -> str:
    if math.isfinite(value) and value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))
