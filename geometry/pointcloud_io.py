"""Reading, checking and writing the point clouds that perception hands to the geometry.

Accepted inputs:

* ``NAME.ply`` / ``NAME.pcd`` - one object's points (read with open3d);
* ``NAME.npy`` - an ``(N, 3)`` float array;
* ``SCENE.npz`` - one labelled cloud: ``points`` ``(N, 3)`` and ``labels`` ``(N,)``
  (integers or strings), optionally ``names`` (one name per integer label, indexed by the
  label). Points whose label is negative or the empty string are unlabelled background.

Every cloud goes through :func:`validate_points`, which turns the ways a cloud can be
unusable (empty, NaN/inf, one point, all points equal or on one line) into an
:class:`~secplan.errors.InputError` naming the file. Coplanar clouds are *accepted*: a
table top or a plate seen from above is a plane, and the reasoning handles it.
"""

from __future__ import annotations

import os
import tokenize
from pathlib import Path
from typing import Literal

import numpy as np

from secplan import readers
from secplan.atomic import write_bytes
from secplan.errors import InputError

CLOUD_SUFFIXES = (".ply", ".pcd", ".npy")
LABELLED_SUFFIXES = (".npz",)
MIN_POINTS = 3


def validate_points(
    points, *, where: str = "points", min_points: int = MIN_POINTS, dedupe: bool = True
) -> np.ndarray:
    """Return ``points`` as a clean ``(N, 3)`` float64 array, or raise :class:`InputError`.

    Exact duplicate points are dropped (they carry no information and break the local
    fits) unless ``dedupe`` is false (a cheaper check for clouds about to be downsampled). What is left must hold at least ``min_points`` distinct points that do not all
    lie on one line.

    >>> validate_points([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]]).shape
    (3, 3)
    """
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"not a numeric array ({exc})", where=where) from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise InputError(f"expected an (N, 3) array of points, got shape {arr.shape}", where=where)
    if len(arr) == 0:
        raise InputError("the point cloud is empty", where=where)
    bad = ~np.all(np.isfinite(arr), axis=1)
    if bad.any():
        first = int(np.argmax(bad))
        raise InputError(
            f"{int(bad.sum())} point(s) with NaN or inf coordinates (first at index {first})",
            where=where,
        )
    distinct = np.unique(arr, axis=0) if dedupe or len(arr) < 10 * min_points else arr
    if dedupe:
        arr = distinct
    if len(distinct) < min_points:
        raise InputError(
            f"need at least {min_points} distinct points, got {len(distinct)}", where=where
        )
    # the squared singular values are the eigenvalues of the 3 x 3 scatter matrix, which
    # is cheap; only when it leaves the answer in doubt (second eigenvalue under 1e-6 of
    # the first, far above its rounding error) is the exact SVD of the whole cloud taken.
    # Overflow raises (errstate) instead of printing a RuntimeWarning beside the message.
    try:
        with np.errstate(over="raise", invalid="raise"):
            centred = arr - arr.mean(axis=0)
            ev = np.linalg.eigvalsh(centred.T @ centred)
            if not (ev[2] > 1e-20 and ev[1] > 1e-6 * ev[2]):
                sv = np.linalg.svd(centred, compute_uv=False)
                if sv[0] <= 1e-12 or sv[1] <= 1e-9 * max(sv[0], 1e-12):
                    raise InputError("all points lie on one line; a surface is needed",
                                     where=where)
    except (np.linalg.LinAlgError, FloatingPointError):  # the scatter overflows
        raise InputError("the coordinates are out of range (too large to fit a surface)",
                         where=where) from None
    return np.ascontiguousarray(arr)


def box_mask(points: np.ndarray, lo, hi) -> np.ndarray:
    """Which rows of ``points`` lie in the axis-aligned box ``[lo, hi]`` (bounds included).

    Column by column: several times faster than comparing whole ``(N, 3)`` arrays.
    """
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    return ((x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1])
            & (z >= lo[2]) & (z <= hi[2]))


def read_cloud(path: str | os.PathLike[str]) -> np.ndarray:
    """Read one object's cloud (``.ply``, ``.pcd`` or ``.npy``) and validate it."""
    p = Path(path)
    where = str(p)
    suffix = p.suffix.lower()
    if suffix not in CLOUD_SUFFIXES:
        raise InputError(
            f"unknown point cloud type {p.suffix or '(none)'!r}; expected one of "
            f"{', '.join(CLOUD_SUFFIXES)}",
            where=where,
        )
    readers.regular(p, what="a point cloud file")
    if suffix == ".npy":
        try:
            with open(p, "rb") as fh:
                data = _npy_array(fh, p.stat().st_size, "", where)
        except InputError:
            raise
        except _ARCHIVE_ERRORS as exc:
            text = " ".join(str(exc).split())[:160] or type(exc).__name__
            raise InputError(f"cannot read as .npy ({text})", where=where) from None
        if data.dtype.kind not in "biuf":
            raise InputError(f"expected numbers, got dtype {data.dtype}", where=where)
        return validate_points(data, where=where)
    if p.stat().st_size == 0:
        raise InputError("the file is empty", where=where)
    expected = check_cloud_header(p)
    import open3d as o3d

    with _quiet_open3d(o3d):
        pcd = o3d.io.read_point_cloud(str(p), format="auto")
    pts = np.asarray(pcd.points, dtype=float)
    if len(pts) == 0:
        raise InputError("no points could be read (corrupt file or no vertices)", where=where)
    if len(pts) != expected:
        raise InputError(f"the header promises {expected} points but {len(pts)} could be read "
                         "(a truncated or corrupt file)", where=where)
    return validate_points(pts, where=where)


#: bytes of each PLY scalar type
_PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2,
              "int16": 2, "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4,
              "float": 4, "float32": 4, "double": 8, "float64": 8}
MAX_HEADER = 64 * 1024


def check_cloud_header(path: Path) -> int:
    """Check a PLY or PCD header against the file's size; return the number of points promised.

    open3d trusts the header: a count of 10^9 allocates gigabytes, and a file cut short is
    read as a smaller cloud (with only a library message on stderr). This reads the header
    (at most :data:`MAX_HEADER` bytes) and refuses, as an :class:`InputError` naming the
    file, a header that is not one, a count that the rest of the file cannot hold (binary:
    the exact byte size of fixed-size rows; ASCII: one line per row), and files cut short.
    """
    size = readers.regular(path, what="a point cloud file").st_size
    with open(path, "rb") as fh:
        head = fh.read(MAX_HEADER)
    check = _check_ply if path.suffix.lower() == ".ply" else _check_pcd
    return check(head, size, path)


def _check_points(points: int, where: str) -> None:
    """The ``cloud`` read limit on a header's point count: checked before any of the body
    is read (an ASCII body is read to check its rows)."""
    readers.check_count("cloud", points, where, noun=f"{points:,} points")


def _header_lines(head: bytes, end: bytes, where: str, kind: str) -> tuple[list[str], int]:
    """The header's lines up to the one starting with ``end`` (None: the DATA line) and the
    byte offset where the data begins."""
    lines: list[str] = []
    pos = 0
    while True:
        nl = head.find(b"\n", pos)
        if nl < 0:
            raise InputError(f"not a {kind} file: no complete header in the first "
                             f"{MAX_HEADER // 1024} KiB", where=where)
        try:
            line = head[pos:nl].decode("ascii").strip()
        except UnicodeDecodeError:
            raise InputError(f"not a {kind} file: the header is not ASCII text", where=where) from None
        pos = nl + 1
        lines.append(line)
        if line.split(" ")[0] == end.decode():
            return lines, pos


def _count(text: str, what: str, where: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"header: {what} {text!r} is not a whole number", where=where) from None
    if n < 0:
        raise InputError(f"header: {what} {n} is negative", where=where)
    return n


def _check_ply(head: bytes, size: int, p: Path) -> int:
    where = str(p)
    if not head.startswith(b"ply"):
        raise InputError("not a PLY file (it does not start with 'ply')", where=where)
    lines, start = _header_lines(head, b"end_header", where, "PLY")
    fmt = None
    elements: list[list] = []  # [name, count, fixed row bytes, has list property, n properties]
    for line in lines[1:-1]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "format" and len(words) >= 2:
            fmt = words[1]
        elif words[0] == "element" and len(words) == 3:
            elements.append([words[1], _count(words[2], f"element {words[1]} count", where), 0, False, 0])
        elif words[0] == "property" and elements:
            el = elements[-1]
            el[4] += 1
            if len(words) == 5 and words[1] == "list":
                if words[2] not in _PLY_SIZES or words[3] not in _PLY_SIZES:
                    raise InputError(f"header: unknown property type in {line!r}", where=where)
                el[2] += _PLY_SIZES[words[2]]
                el[3] = True
            elif len(words) == 3 and words[1] in _PLY_SIZES:
                el[2] += _PLY_SIZES[words[1]]
            else:
                raise InputError(f"header: cannot read {line!r}", where=where)
        else:
            raise InputError(f"header: cannot read {line!r}", where=where)
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise InputError(f"header: unknown format {fmt!r}", where=where)
    vertex = next((e for e in elements if e[0] == "vertex"), None)
    if vertex is None:
        raise InputError("header: no 'element vertex' (no points)", where=where)
    data = size - start
    if fmt == "ascii":
        rows = sum(e[1] for e in elements)
        if 2 * rows > data:  # every row is at least one character and a line end
            raise InputError(f"the header promises {rows} rows but the file holds only {data} "
                             "bytes after it (truncated?)", where=where)
        _check_points(vertex[1], where)
        _check_ascii_rows(p, start, [(e[1], 0 if e[3] else e[4]) for e in elements], where, size)
    else:
        need = sum(e[1] * e[2] for e in elements)
        if need > data:
            raise InputError(f"truncated: the header promises {vertex[1]} points ({need} bytes) "
                             f"but {data} bytes follow it", where=where)
    _check_points(vertex[1], where)
    return vertex[1]


#: bytes an ASCII row may take per value (``-1.2345678901234567e+308`` is 24), and a row
#: of a list property (a face) in all; the body may hold :data:`ASCII_SLACK` more (comments,
#: blank lines, trailing spaces)
ASCII_VALUE_BYTES = 40
ASCII_LIST_ROW_BYTES = 4096
ASCII_SLACK = 64 * 1024


def _check_ascii_rows(p: Path, start: int, blocks: list[tuple[int, int]], where: str,
                      size: int) -> None:
    """An ASCII body must hold, for each ``(rows, width)`` block in order, ``rows`` non-empty
    lines of exactly ``width`` values each (width 0: not checked, as for list properties).

    A row with a value missing or one too many would shift every later value (open3d reads
    the body as one stream of numbers), giving a wrong cloud without an error. The body is
    capped before it is read - at most :data:`ASCII_VALUE_BYTES` a value (a few hundred
    bytes for a small declared count, however large the file) - and read a line at a
    time, each line bounded too, so a padded or garbled file is refused at once and in
    little memory. Truncation is reported before a garbled row, as a whole-body check would.
    """
    rows = sum(n for n, _ in blocks)
    cap = ASCII_SLACK + sum(n * (w * ASCII_VALUE_BYTES if w else ASCII_LIST_ROW_BYTES)
                            for n, w in blocks)
    body = size - start
    if body > cap:
        raise InputError(f"the ASCII body holds {body:,} bytes, more than its {rows:,} rows "
                         f"can take ({cap:,} bytes at most {ASCII_VALUE_BYTES} a value); a "
                         "padded or garbled file", where=where)
    line_cap = max(max((w for _, w in blocks), default=0) * ASCII_VALUE_BYTES,
                   ASCII_LIST_ROW_BYTES) + ASCII_SLACK
    widths = ((w, n) for n, w in blocks)
    width, left = 0, 0
    seen = 0  # non-empty lines read
    bad: InputError | None = None  # the first garbled row (reported if none is missing)
    with open(p, "rb") as fh:
        fh.seek(start)
        while seen < rows:
            line = fh.readline(line_cap + 1)
            if not line:
                break
            if len(line) > line_cap:
                raise InputError(f"row {seen + 1} after the header is longer than "
                                 f"{line_cap:,} bytes (a garbled file)", where=where)
            if not line.strip():
                continue
            while left == 0:
                width, left = next(widths)
            left -= 1
            seen += 1
            if width and bad is None:
                got = len(line.split())
                if got != width:
                    bad = InputError(f"row {seen} after the header holds {got} values, "
                                     f"expected {width} (a truncated or garbled file)", where=where)
    if seen < rows:
        raise InputError(f"truncated: the header promises {rows} rows, the file holds "
                         f"{seen}", where=where)
    if bad is not None:
        raise bad


def _check_pcd(head: bytes, size: int, p: Path) -> int:
    where = str(p)
    lines, start = _header_lines(head, b"DATA", where, "PCD")
    fields: dict[str, list[str]] = {}
    for line in lines:
        words = line.split()
        if words and not words[0].startswith("#"):
            fields[words[0].upper()] = words[1:]
    for key in ("FIELDS", "SIZE", "POINTS", "DATA"):
        if key not in fields or not fields[key]:
            raise InputError(f"header: no {key} line", where=where)
    names = fields["FIELDS"]
    if not {"x", "y", "z"} <= set(names):
        raise InputError(f"header: FIELDS {' '.join(names)} lack x, y or z", where=where)
    sizes = [_count(t, "SIZE", where) for t in fields["SIZE"]]
    counts = [_count(t, "COUNT", where) for t in fields.get("COUNT", ["1"] * len(sizes))]
    if len(sizes) != len(names) or len(counts) != len(names):
        raise InputError("header: FIELDS, SIZE and COUNT have different lengths", where=where)
    n = _count(fields["POINTS"][0], "POINTS", where)
    row = sum(s * c for s, c in zip(sizes, counts))
    data = size - start
    kind = fields["DATA"][0].lower()
    if kind == "ascii":
        if 2 * n > data:
            raise InputError(f"the header promises {n} points but the file holds only {data} "
                             "bytes after it (truncated?)", where=where)
        _check_points(n, where)
        _check_ascii_rows(p, start, [(n, sum(counts))], where, size)
    elif kind == "binary":
        if n * row > data:
            raise InputError(f"truncated: the header promises {n} points ({n * row} bytes) "
                             f"but {data} bytes follow it", where=where)
    elif kind == "binary_compressed":
        import struct

        with open(p, "rb") as fh:
            fh.seek(start)
            sizes8 = fh.read(8)
        if len(sizes8) < 8:
            raise InputError("truncated: no compressed block after the header", where=where)
        packed, unpacked = struct.unpack("<II", sizes8)
        if packed > data - 8 or unpacked != n * row:
            raise InputError(f"truncated or corrupt: the compressed block does not hold {n} points",
                             where=where)
    else:
        raise InputError(f"header: unknown DATA {kind!r}", where=where)
    _check_points(n, where)
    return n


def read_labelled(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read a labelled ``.npz`` cloud; return ``{name: points}`` (background under ``""``).

    Objects are named by ``names[label]`` when ``names`` is present, by the label itself
    when labels are strings, and ``obj<label>`` otherwise.
    """
    p = Path(path)
    where = str(p)
    if p.suffix.lower() not in LABELLED_SUFFIXES:
        raise InputError(f"unknown labelled cloud type {p.suffix!r}; expected .npz", where=where)
    readers.regular(p, what="a labelled cloud (.npz)")
    arrays = _read_npz(p, where, required=("points", "labels"), optional=("names",))
    points, labels, names = arrays["points"], arrays["labels"], arrays.get("names")
    if points.dtype.kind not in "biuf":
        raise InputError(f"points: expected numbers, got dtype {points.dtype}", where=where)
    if points.ndim != 2 or points.shape[1] != 3:
        raise InputError(f"points: expected shape (N, 3), got {points.shape}", where=where)
    if labels.ndim != 1 or len(labels) != len(points):
        raise InputError(
            f"labels: expected one label per point ({len(points)}), got shape {labels.shape}",
            where=where,
        )
    groups: dict[str, np.ndarray] = {}
    if labels.dtype.kind in "US":
        keys = labels.astype(str)
        for name in np.unique(keys):
            groups[str(name)] = points[keys == name]
    elif labels.dtype.kind in "iu":
        for lab in np.unique(labels):
            lab = int(lab)
            if lab < 0:
                name = ""
            elif names is not None:
                if lab >= len(names):
                    raise InputError(
                        f"labels: label {lab} has no entry in names (length {len(names)})",
                        where=where,
                    )
                name = str(names[lab])
            else:
                name = f"obj{lab}"
            groups[name] = np.concatenate([groups[name], points[labels == lab]]) if name in groups else points[labels == lab]
    else:
        raise InputError(f"labels: expected integers or strings, got dtype {labels.dtype}", where=where)
    out: dict[str, np.ndarray] = {}
    for name, pts in groups.items():
        label_where = f"{where}: label {name!r}" if name else f"{where}: background"
        out[name] = validate_points(pts, where=label_where)
    return out


#: the most bytes the arrays of one .npz may hold once decompressed (a compressed member
#: can claim a thousand times its size: a zip bomb must be refused, not allocated)
MAX_NPZ_BYTES = 1 << 30
#: what a corrupt or mutated archive or array header makes zipfile, zlib and numpy raise
#: (numpy parses an old-style header with ``tokenize``: ``TokenError``, ``SyntaxError``)
_ARCHIVE_ERRORS = (ValueError, OSError, EOFError, KeyError, NotImplementedError, RuntimeError,
                   OverflowError, UnicodeError, SyntaxError, TypeError, MemoryError,
                   tokenize.TokenError)


def _npy_array(fh, size: int, label: str, where: str) -> np.ndarray:
    """Read one ``.npy`` stream of ``size`` bytes, its header checked before its data.

    The header's promise (rows times item size) must be exactly the bytes after it: a header
    claiming 10^9 points in a small file is refused, not allocated (``np.load`` allocates
    first). Object arrays are refused (no pickles).
    """
    from numpy.lib import format as npy

    version = npy.read_magic(fh)
    header = {(1, 0): npy.read_array_header_1_0, (2, 0): npy.read_array_header_2_0}.get(version)
    if header is None:
        raise InputError(f"{label}cannot read as .npy: unknown format version {version} (a "
                         "corrupt file? numpy writes 1.0)", where=where)
    shape, fortran, dtype = header(fh)
    if dtype.hasobject:
        raise InputError(f"{label}an object array (pickled Python objects) is not loaded; save "
                         "numbers or strings", where=where)
    promised = int(np.prod(shape, dtype=np.int64)) * dtype.itemsize
    holds = size - fh.tell()
    if promised != holds:
        raise InputError(f"{label}the header promises {promised} bytes of data {tuple(shape)}, "
                         f"the file holds {holds} (a truncated or corrupt file)", where=where)
    rows = int(shape[0]) if shape else 1
    readers.check_count("cloud", rows, where, noun=f"{label}{rows:,} rows")
    data = fh.read(holds)
    if len(data) != holds:
        raise InputError(f"{label}truncated: {len(data)} of {holds} bytes", where=where)
    return np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def _read_npz(path: Path, where: str, *, required: tuple[str, ...],
              optional: tuple[str, ...] = ()) -> dict[str, np.ndarray]:
    """The named arrays of an ``.npz`` archive, each checked before it is read.

    ``np.load`` trusts the archive: a damaged zip raises ``BadZipFile``/``zlib.error`` (not
    ``ValueError``), and an ``.npy`` header claiming 10^9 rows allocates them before the short
    data is noticed. Here every member's header is read first and its promise - rows times
    item size - must be exactly what the archive's directory says the member holds (and all
    of them together at most :data:`MAX_NPZ_BYTES`); object arrays are refused (no pickles).
    Any other way the archive cannot be read is an :class:`InputError` naming the file.
    """
    import zipfile
    import zlib

    try:
        with zipfile.ZipFile(path) as zf:
            members = {i.filename.removesuffix(".npy"): i for i in zf.infolist()}
            missing = [k for k in required if k not in members]
            if missing:
                raise InputError(f"missing array(s) {', '.join(missing)} (has "
                                 f"{', '.join(sorted(members)) or 'none'})", where=where)
            wanted = [k for k in (*required, *optional) if k in members]
            total = sum(members[k].file_size for k in wanted)
            if total > MAX_NPZ_BYTES:
                raise InputError(f"the arrays would take {total} bytes decompressed, more than "
                                 f"{MAX_NPZ_BYTES} (a corrupt file or a zip bomb?)", where=where)
            out: dict[str, np.ndarray] = {}
            for k in wanted:
                info = members[k]
                with zf.open(info) as fh:
                    out[k] = _npy_array(fh, info.file_size, f"{k}: ", where)
            return out
    except InputError:
        raise
    except (zipfile.BadZipFile, zlib.error) as exc:
        raise InputError(f"cannot read as .npz (a corrupt archive: {exc})", where=where) from None
    except _ARCHIVE_ERRORS as exc:
        text = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise InputError(f"cannot read as .npz ({text})", where=where) from None


def write_ply(path: str | os.PathLike[str], points: np.ndarray, *,
              encoding: Literal["binary", "ascii"] = "binary", decimals: int = 4) -> None:
    """Write ``points`` ``(N, 3)`` as a PLY file of float x, y, z vertices, atomically.

    ``encoding="binary"`` (the default) writes little-endian float32; ``"ascii"`` writes one
    line ``x y z`` per point with ``decimals`` digits after the point (the EVO map cloud).

    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "two.ply"
    >>> write_ply(path, [[0, 0, 0], [1, 2, 3]], encoding="ascii", decimals=1)
    >>> print(path.read_text().splitlines()[-1])
    1.0 2.0 3.0
    """
    if encoding not in ("binary", "ascii"):
        raise ValueError(f"encoding: expected 'binary' or 'ascii', got {encoding!r}")
    dtype = "<f4" if encoding == "binary" else np.float64
    pts = np.ascontiguousarray(np.asarray(points, dtype=dtype).reshape(-1, 3))
    header = (
        f"ply\nformat {'binary_little_endian' if encoding == 'binary' else 'ascii'} 1.0\n"
        f"element vertex {len(pts)}\n"
        "property float x\nproperty float y\nproperty float z\nend_header\n"
    ).encode("ascii")
    if encoding == "binary":
        body = pts.tobytes()
    else:
        body = "".join(f"{x:.{decimals}f} {y:.{decimals}f} {z:.{decimals}f}\n"
                       for x, y, z in pts.tolist()).encode("ascii")
    write_bytes(path, header + body)


class _quiet_open3d:
    """Silence open3d and the C readers under it (RPly writes to file descriptor 2 itself)
    while reading: we report every problem ourselves, as one line."""

    def __init__(self, o3d) -> None:
        self._o3d = o3d
        self._saved: int | None = None

    def __enter__(self):
        import sys

        u = self._o3d.utility
        u.set_verbosity_level(u.VerbosityLevel.Error)
        try:
            sys.stderr.flush()
            self._saved = os.dup(2)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 2)
            os.close(devnull)
        except OSError:  # no real descriptor 2 (embedded use): only the verbosity drops
            self._saved = None
        return self

    def __exit__(self, *exc) -> None:
        if self._saved is not None:
            os.dup2(self._saved, 2)
            os.close(self._saved)
            self._saved = None
        u = self._o3d.utility
        u.set_verbosity_level(u.VerbosityLevel.Warning)


def voxel_downsample(points: np.ndarray, voxel: float) -> np.ndarray:
    """Average the points in each cube of side ``voxel`` metres (open3d); 0 keeps all."""
    if voxel is None or voxel == 0:
        return points
    if not (np.isfinite(voxel) and voxel > 0):
        raise InputError(f"voxel: must be a non-negative number of metres, got {voxel}")
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(points, dtype=float)))
    return np.asarray(pcd.voxel_down_sample(float(voxel)).points)
