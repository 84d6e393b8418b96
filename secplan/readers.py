"""Bounded reads: the one place that decides whether a file may be read, and how much of it.

Every command reads its input files through this module (docs/reliability.md, "Read
limits"), so one rule holds everywhere:

* **regular files only.** A folder, ``/dev/zero``, a FIFO, a socket or a terminal is
  refused from its ``stat`` - before it is opened, so a FIFO cannot block and a device
  cannot be read forever - unless the caller says a pipe is meant (``allow_pipe``).
* **a maximum per kind** (:data:`LIMITS`): bytes for text kinds (YAML, results JSONL, plan
  and table files), decoded pixels for images (read from the PNG/JPEG/... header *before*
  decoding), declared points for clouds (PLY/PCD header, ``.npy`` shape). A file above its
  limit is refused unread; a file that grows while it is read is cut at the limit and
  refused too (``/proc`` files report size 0).
* **overridable**: each limit has an environment variable (``SECPLAN_MAX_YAML_BYTES=20M``)
  read when it is asked for, and the CLI's global ``--limit yaml=20M`` sets the same
  variable for one command (:func:`limits_set`), so a test or a user with a big scene can
  raise it without a code change. Values are whole numbers with an optional ``K``/``M``/``G`` suffix (powers
  of 1024 for bytes, of 1000 for counts).

Every refusal is an :class:`~secplan.errors.InputError` naming the file and the limit (and
the variable that raises it), so the CLI prints one line and exits 2.
"""

from __future__ import annotations

import contextlib
import os
import stat
import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from secplan.errors import InputError


@dataclass(frozen=True)
class Limit:
    """One read limit: its default, unit and the environment variable that overrides it."""

    kind: str
    default: int
    unit: str  # "bytes", "pixels" or "points"
    env: str
    what: str  # the files it applies to, for docs and messages

    def value(self) -> int:
        """The limit in force: the environment variable when set (and valid), else the default."""
        raw = os.environ.get(self.env, "").strip()
        if not raw:
            return self.default
        return parse_size(raw, binary=self.unit == "bytes", name=self.env)


_MiB = 1024 * 1024

#: every read limit by kind (docs/reliability.md lists them with their variables)
LIMITS: dict[str, Limit] = {lim.kind: lim for lim in (
    Limit("yaml", 5 * _MiB, "bytes", "SECPLAN_MAX_YAML_BYTES",
          "scene, ontology, knowledge, recipe and suite YAML files"),
    Limit("results", 1024 * _MiB, "bytes", "SECPLAN_MAX_RESULTS_BYTES",
          "results files (JSON Lines) read by report and --resume"),
    Limit("line", 16 * _MiB, "bytes", "SECPLAN_MAX_LINE_BYTES",
          "one line of a results file"),
    Limit("text", 64 * _MiB, "bytes", "SECPLAN_MAX_TEXT_BYTES",
          "plan files, PDDL/IPC problems, CSV tables, dataset lists"),
    Limit("image", 64_000_000, "pixels", "SECPLAN_MAX_IMAGE_PIXELS",
          "images (decoded width x height, from the header)"),
    Limit("cloud", 20_000_000, "points", "SECPLAN_MAX_CLOUD_POINTS",
          "point clouds (PLY/PCD vertex count, .npy/.npz rows)"),
)}


def limit(kind: str) -> int:
    """The limit in force for ``kind`` (:data:`LIMITS`)."""
    return LIMITS[kind].value()


def parse_size(text: str, *, binary: bool = True, name: str = "size") -> int:
    """``"5M"`` -> 5 MiB (``binary``) or 5,000,000; an InputError naming ``name`` otherwise.

    >>> parse_size("5M"), parse_size("2k", binary=False), parse_size("123")
    (5242880, 2000, 123)
    """
    t = text.strip().upper().removesuffix("B").removesuffix("I")
    base = 1024 if binary else 1000
    scale = 1
    if t and t[-1] in "KMG":
        scale = base ** ("KMG".index(t[-1]) + 1)
        t = t[:-1]
    try:
        number = int(t)
    except ValueError:
        raise InputError(f"{name}: expected a whole number with an optional K, M or G suffix, "
                         f"got {text!r}") from None
    if number <= 0:
        raise InputError(f"{name}: must be positive, got {text!r}")
    return number * scale


def _human(n: int, unit: str) -> str:
    """``5 MiB``, ``6.2 MiB``, ``812 bytes``, ``64,000,000 pixels``."""
    if unit == "bytes":
        for size, word in ((1 << 30, "GiB"), (_MiB, "MiB"), (1024, "KiB")):
            if n >= size:
                return f"{n // size} {word}" if n % size == 0 else f"{n / size:.1f} {word}"
        return f"{n} bytes"
    return f"{n:,} {unit}"


def too_large(kind: str, amount: int, where: str, *, noun: str | None = None) -> InputError:
    """The one refusal of an input above its limit: names the amount, limit and variable."""
    lim = LIMITS[kind]
    got = _human(amount, lim.unit) if noun is None else noun
    return InputError(f"{got} is larger than the limit of {_human(lim.value(), lim.unit)} for "
                      f"{lim.what.split(' (')[0]} (set {lim.env} to raise it, or pass "
                      f"--limit {kind}=SIZE)", where=where)


def parse_limit(text: str) -> tuple[str, int]:
    """``"yaml=10MiB"`` -> ``("yaml", 10485760)``: one ``--limit KIND=SIZE`` of the CLI
    (sizes as :func:`parse_size`: powers of 1024 for bytes, of 1000 for counts); a
    ValueError naming the kinds otherwise (argparse prints it as the usage error).

    >>> parse_limit("pixels=100M")
    ('image', 100000000)
    """
    kind, sep, size = text.partition("=")
    kind = LIMIT_ALIASES.get(kind.strip(), kind.strip())
    if not sep or kind not in LIMITS:
        raise ValueError(f"expected KIND=SIZE with KIND one of {', '.join(LIMITS)} (or "
                         f"{', '.join(LIMIT_ALIASES)}), got {text!r}")
    try:
        return kind, parse_size(size, binary=LIMITS[kind].unit == "bytes", name=kind)
    except InputError as exc:
        raise ValueError(str(exc)) from None


#: other names ``--limit`` takes for a kind: the unit of the image and cloud limits
LIMIT_ALIASES = {"pixels": "image", "points": "cloud"}


@contextlib.contextmanager
def limits_set(values: Iterable[tuple[str, int]]) -> Iterator[None]:
    """Set read limits for the block (the CLI's ``--limit``), restored afterwards.

    They are set as the limits' environment variables, so an option and its variable are
    one mechanism, the option wins over a variable already set, and worker processes a
    command starts (Dask's local cluster) read the same limits."""
    saved: dict[str, str | None] = {}
    try:
        for kind, value in values:
            env = LIMITS[kind].env
            saved.setdefault(env, os.environ.get(env))
            os.environ[env] = str(value)
        yield
    finally:
        for env, old in saved.items():
            if old is None:
                os.environ.pop(env, None)
            else:
                os.environ[env] = old


def check_count(kind: str, count: int, where: str, *, noun: str | None = None) -> None:
    """Refuse a declared size (pixels, points) above the ``kind`` limit before allocating."""
    if count > limit(kind):
        raise too_large(kind, count, where, noun=noun)


def regular(path: str | os.PathLike[str], *, what: str = "a file", allow_pipe: bool = False
            ) -> os.stat_result:
    """``stat`` of ``path`` if it is a regular file (or, with ``allow_pipe``, a FIFO or
    character device that is meant to stream); every other case is an InputError naming it.

    Called before anything is opened: opening a FIFO with no writer blocks forever, and
    ``/dev/zero`` never ends.
    """
    where = str(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise InputError("no such file", where=where) from None
    except NotADirectoryError:
        raise InputError("no such file (a parent is not a folder)", where=where) from None
    except OSError as exc:
        raise InputError(f"cannot read: {(exc.strerror or str(exc)).lower()}", where=where) from None
    mode = st.st_mode
    if stat.S_ISREG(mode):
        return st
    if allow_pipe and (stat.S_ISFIFO(mode) or stat.S_ISCHR(mode)):
        return st
    raise _is_not(mode, what, where)


def _kind(mode: int) -> str:
    """What a ``stat`` mode is, in words: ``a folder``, ``a device``, ``a named pipe (FIFO)``."""
    return ("a file" if stat.S_ISREG(mode) else "a folder" if stat.S_ISDIR(mode)
            else "a named pipe (FIFO)" if stat.S_ISFIFO(mode)
            else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
            else "a socket" if stat.S_ISSOCK(mode) else "not a regular file")


def _is_not(mode: int, what: str, where: str) -> InputError:
    kind = _kind(mode)
    note = "" if kind in ("a file", "a folder") or "file" not in what else " (only regular files are read)"
    return InputError(f"is {kind}, expected {what}{note}", where=where)


def why_not(path: str | os.PathLike[str], what: str, *, missing: str = "no such file"
            ) -> InputError:
    """The one-line reason ``path`` is not the file or folder a command expects (``what``),
    for a caller whose own test (``is_file()``, ``is_dir()``) said no: ``missing`` when
    nothing is there (or a link leads nowhere), else what is there - a device, a named
    pipe, a socket, a folder where a file was meant or a file where a folder was - so
    ``/dev/zero`` is never "no such file"."""
    where = str(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return InputError(missing, where=where)
    except NotADirectoryError:
        return InputError(f"{missing} (a parent is not a folder)", where=where)
    except OSError as exc:
        return InputError(f"cannot read: {(exc.strerror or str(exc)).lower()}", where=where)
    return _is_not(st.st_mode, what, where)


def read_bytes(path: str | os.PathLike[str], kind: str, *, what: str = "a file",
               allow_pipe: bool = False) -> bytes:
    """All bytes of ``path``, refused unread above the ``kind`` limit (:data:`LIMITS`).

    The read itself stops one byte past the limit, so a file that grows meanwhile (or a
    pipe, or a ``/proc`` file reporting size 0) is refused too, never read without end.
    """
    where = str(path)
    st = regular(path, what=what, allow_pipe=allow_pipe)
    cap = limit(kind)
    if st.st_size > cap:
        raise too_large(kind, st.st_size, where)
    try:
        with open(path, "rb") as fh:
            data = _read_at_most(fh, cap + 1)
    except OSError as exc:
        raise InputError(f"cannot read: {(exc.strerror or str(exc)).lower()}", where=where) from None
    if len(data) > cap:
        raise too_large(kind, len(data), where, noun="more than the limit")
    return data


def _read_at_most(fh, n: int, chunk: int = 1 << 20) -> bytes:
    """Up to ``n`` bytes of ``fh``, read a chunk at a time: ``fh.read(n)`` allocates ``n``
    bytes up front, which for a limit of a GiB is the allocation the limit exists to avoid."""
    parts: list[bytes] = []
    got = 0
    while got < n:
        part = fh.read(min(chunk, n - got))
        if not part:
            break
        parts.append(part)
        got += len(part)
    return b"".join(parts)


def read_text(path: str | os.PathLike[str], kind: str, *, what: str = "a text file",
              encoding: str = "utf-8", allow_pipe: bool = False) -> str:
    """The text of ``path`` (bounded as :func:`read_bytes`); a binary file (a NUL byte) or
    one that is not ``encoding`` is an InputError, not a ``UnicodeDecodeError``."""
    data = read_bytes(path, kind, what=what, allow_pipe=allow_pipe)
    if b"\0" in data:
        raise InputError(f"a binary file, expected {what}", where=str(path))
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InputError(f"not a UTF-8 text file (byte 0x{data[exc.start]:02x} on line {line})",
                         where=str(path)) from None


def iter_lines(path: str | os.PathLike[str], kind: str = "results", *,
               what: str = "a JSON Lines file") -> Iterator[tuple[int, str, bool]]:
    """``(number, text, complete)`` for each line of a text file, streamed: the file is
    bounded by the ``kind`` limit and each line by the ``line`` limit; ``complete`` is
    False for a last line without its newline. A NUL byte or bad UTF-8 is an InputError
    naming the line."""
    where = str(path)
    st = regular(path, what=what)
    if st.st_size > limit(kind):
        raise too_large(kind, st.st_size, where)
    cap = limit("line")
    try:
        fh = open(path, "rb")
    except OSError as exc:
        raise InputError(f"cannot read: {(exc.strerror or str(exc)).lower()}", where=where) from None
    with fh:
        number = 0
        while True:
            raw = fh.readline(cap + 1)
            if not raw:
                return
            number += 1
            if len(raw) > cap and not raw.endswith(b"\n"):
                raise too_large("line", len(raw), f"{where}:{number}", noun="a line longer than the limit")
            if b"\0" in raw:
                raise InputError(f"a binary file, expected {what}", where=f"{where}:{number}")
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                raise InputError(f"not UTF-8 text (a binary file?), expected {what}",
                                 where=f"{where}:{number}") from None
            yield number, text, text.endswith("\n")


# --- images: the decoded size from the header, before decoding ------------------------------


def image_size(head: bytes) -> tuple[int, int] | None:
    """``(width, height)`` from the first bytes of a PNG, JPEG, BMP, GIF or PNM/PGM file;
    None for a format this does not know (OpenCV's own pixel limit then applies).

    >>> import struct, zlib
    >>> png = b"\\x89PNG\\r\\n\\x1a\\n" + struct.pack(">I4sII", 13, b"IHDR", 640, 480)
    >>> image_size(png)
    (640, 480)
    """
    if head.startswith(b"\x89PNG\r\n\x1a\n"):
        if len(head) < 24 or head[12:16] != b"IHDR":
            raise ValueError("a PNG without its IHDR header")
        return struct.unpack(">II", head[16:24])
    if head.startswith(b"\xff\xd8"):
        return _jpeg_size(head)
    if head.startswith(b"BM") and len(head) >= 26:
        w, h = struct.unpack("<ii", head[18:26])
        return abs(w), abs(h)
    if head[:6] in (b"GIF87a", b"GIF89a") and len(head) >= 10:
        return struct.unpack("<HH", head[6:10])
    if head[:2] in (b"P1", b"P2", b"P3", b"P4", b"P5", b"P6"):
        fields = []
        for line in head[2:].split(b"\n"):
            fields += line.split(b"#")[0].split()
            if len(fields) >= 2:
                try:
                    return int(fields[0]), int(fields[1])
                except ValueError:
                    raise ValueError("a PNM header without width and height") from None
        return None
    return None


def _jpeg_size(head: bytes) -> tuple[int, int]:
    """Width and height from the first SOF marker of a JPEG (markers walked by length)."""
    i = 2
    while i + 4 <= len(head):
        if head[i] != 0xFF:
            raise ValueError("a JPEG whose markers are corrupt")
        marker = head[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        (length,) = struct.unpack(">H", head[i + 2:i + 4])
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            if i + 9 > len(head):
                break
            h, w = struct.unpack(">HH", head[i + 5:i + 9])
            return w, h
        if length < 2:
            raise ValueError("a JPEG whose markers are corrupt")
        i += 2 + length
    raise ValueError("a JPEG without a frame header in its first bytes")


#: bytes of a file read to find an image's size (JPEG EXIF blocks can be large)
IMAGE_HEAD_BYTES = 256 * 1024


def read_image_bytes(path: str | os.PathLike[str]) -> bytes:
    """The bytes of an image file whose header's width x height is within the ``image``
    limit, checked before anything is decoded. Not an image, or a header that contradicts
    itself, is an InputError naming the file."""
    where = str(path)
    st = regular(path, what="an image file")
    with open(path, "rb") as fh:
        head = fh.read(IMAGE_HEAD_BYTES)
    try:
        size = image_size(head)
    except (ValueError, struct.error) as exc:
        raise InputError(f"cannot decode this file as an image ({exc})", where=where) from None
    if size is not None:
        w, h = size
        if w <= 0 or h <= 0:
            raise InputError(f"cannot decode this file as an image (its header says {w}x{h} "
                             "pixels)", where=where)
        check_count("image", w * h, where, noun=f"{w}x{h} = {w * h:,} pixels")
    # the compressed file is at most a few bytes per pixel of what it may decode to
    cap = max(limit("image") * 8, 1 << 20)
    if st.st_size > cap:
        raise too_large("image", st.st_size, where, noun=f"a {st.st_size:,}-byte file")
    with open(path, "rb") as fh:
        return _read_at_most(fh, cap + 1)


def quiet_opencv() -> None:
    """Keep OpenCV's own ``[ WARN ]``/``[ERROR]`` log lines off stderr (secplan says what is
    wrong in one line) and cap its decoder at the image limit. Call before ``import cv2``;
    calling again after is harmless."""
    os.environ.setdefault("OPENCV_LOG_LEVEL", "ERROR")
    os.environ.setdefault("OPENCV_IO_MAX_IMAGE_PIXELS", str(limit("image")))
    import sys

    cv2 = sys.modules.get("cv2")
    if cv2 is not None:
        try:
            cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
        except AttributeError:  # pragma: no cover - a build without the logging module
            pass

