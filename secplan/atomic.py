"""Atomic file writes: a reader never sees a half-written file, a failed write leaves nothing.

Data is written to a temporary file in the target's folder and moved into place with
``os.replace``, which is atomic on POSIX and Windows for paths on one file system.

The output rule (no output onto an input, no existing file replaced without ``--force``:
:mod:`secplan.outputs`) is checked here too, for every file at the moment it is written.

Every output path of every command goes through :func:`atomic_open` (or
:func:`prepare_dir` for output folders), so one mechanism turns the ways a path cannot be
written (no permission, read-only or pseudo file system, a parent that is a file, a target
that is a folder, disk full) into an :class:`~secplan.errors.InputError` naming the path -
exit 2 and one line - and removes what the attempt created: the temporary file and any
parent folders it had to make.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO

from secplan.errors import InputError


def _reason(exc: OSError) -> str:
    """A short human reason for an ``OSError`` (``permission denied``, ...)."""
    text = exc.strerror or exc.__class__.__name__
    return text[:1].lower() + text[1:]


def _make_parents(folder: Path, where: str) -> list[Path]:
    """Create ``folder`` and its missing parents; return those created (outermost first).

    Raises :class:`InputError` naming ``where`` when a parent is a file or cannot be made;
    the folders made before the failure are removed again.
    """
    missing: list[Path] = []
    p = folder
    while not p.exists():
        missing.append(p)
        if p.parent == p:
            break
        p = p.parent
    if p.exists() and not p.is_dir():
        raise InputError(f"cannot write: {p} is a file, not a folder", where=where)
    made: list[Path] = []
    try:
        for d in reversed(missing):
            d.mkdir()
            made.append(d)
    except OSError as exc:
        remove_dirs(made)
        raise InputError(f"cannot write: {_reason(exc)}", where=where) from None
    return made


def remove_dirs(made: list[Path]) -> None:
    """Remove the (empty) folders in ``made``, innermost first; ignore those not empty."""
    for d in reversed(made):
        try:
            d.rmdir()
        except OSError:
            pass


def prepare_dir(path: str | os.PathLike[str]) -> list[Path]:
    """Make sure ``path`` is a writable folder; return the folders created for it.

    Call it before computing a command's results so that a bad ``-o DIR`` fails early;
    pass the returned list to :func:`remove_dirs` if the command fails later.
    """
    target = Path(path)
    where = str(path)
    if target.exists() and not target.is_dir():
        raise InputError("cannot write: exists and is not a folder", where=where)
    made = _make_parents(target, where)
    try:  # permission bits say nothing for root or pseudo file systems: try it
        fd, tmp = tempfile.mkstemp(prefix=".secplan.", suffix=".tmp", dir=target)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        remove_dirs(made)
        raise InputError(f"cannot write: {_reason(exc)}", where=where) from None
    return made


def _temp_beside(path: str | os.PathLike[str]) -> tuple[Path, str, list[Path], int, str]:
    """Make the missing folders and a temporary file beside ``path``: ``(target, where,
    folders made, fd, temporary path)``. Any failure is an :class:`InputError` naming
    ``path``, with what was made removed again."""
    target = Path(path)
    where = str(path)
    if target.is_dir():
        raise InputError("cannot write: is a folder, expected a file name", where=where)
    from secplan.outputs import check_write

    check_write(target)  # never onto an input, never over a file without --force
    made = _make_parents(target.parent, where)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    except OSError as exc:
        remove_dirs(made)
        raise InputError(f"cannot write: {_reason(exc)}", where=where) from None
    return target, where, made, fd, tmp


def check_writable(path: str | os.PathLike[str]) -> None:
    """Raise :class:`InputError` now if a file could not be written at ``path`` later.

    It tries for real - makes the missing folders and a temporary file beside ``path`` -
    and removes both again (permission bits alone say nothing for root or for pseudo file
    systems such as /sys), so nothing is left behind either way.
    """
    target, _where, made, fd, tmp = _temp_beside(path)
    os.close(fd)
    os.unlink(tmp)
    remove_dirs(made)


@contextmanager
def atomic_open(path: str | os.PathLike[str], mode: str = "w", *, sync: bool = True,
                **kwargs) -> Iterator[IO]:
    """Open a temporary file beside ``path``; on success it replaces ``path``.

    ``sync=False`` skips the ``fsync`` before the rename: readers still never see a
    half-written file, but after a power loss the file may be empty. For many small files
    that are cheap to make again (the frames of a recording), where an fsync each costs more
    than drawing them.

    An ``OSError`` while creating, writing or moving the file becomes an
    :class:`InputError` naming ``path``; the temporary file and the folders made for it
    are removed.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_open(d / "x.txt") as fh:
    ...     _ = fh.write("hello")
    >>> (d / "x.txt").read_text()
    'hello'
    """
    target, where, made, fd, tmp = _temp_beside(path)
    try:
        # mkstemp creates 0600; give the file the permissions a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            if sync:
                os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        remove_dirs(made)
        if isinstance(exc, OSError) and not isinstance(exc, InputError):
            raise InputError(f"cannot write: {_reason(exc)}", where=where) from None
        raise


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically (UTF-8)."""
    with atomic_open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def write_bytes(path: str | os.PathLike[str], data: bytes, *, sync: bool = True) -> None:
    """Write ``data`` to ``path`` atomically (``sync``: see :func:`atomic_open`)."""
    with atomic_open(path, "wb", sync=sync) as fh:
        fh.write(data)
