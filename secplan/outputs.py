"""The output rule: no command writes onto one of its inputs, and no existing file is
replaced without ``--force`` (docs/reliability.md, "Outputs").

Every output option of every command is added with :func:`add_output`, which records what
the option writes (a file, a folder, an appended results file, or paths the command works
out itself and :func:`claim` s) and gives the command a ``--force`` flag. Before the
command's handler runs - before it reads or writes anything - :func:`session` (entered by
``secplan.cli.main.main``):

* collects the inputs: every argument value that is not an output and names an existing
  path (a folder stands for the files in it, or for those its option's ``reads`` hook says
  the command reads), by ``os.path.realpath`` and by ``(st_dev, st_ino)``, so a symbolic
  link, a hard link or ``./x`` is the same file;
* resolves each output to the files it will create (``pddl export -o DIR``: DIR/domain.pddl
  and DIR/problem.pddl; a folder whose files are not known in advance: every file already
  in it) and refuses, with :class:`~secplan.errors.InputError` (exit 2, one line naming both
  paths), an output file that is an input, and an existing file without ``--force``.

The same check guards every write at the moment it happens: :mod:`secplan.atomic` (the one
way commands write files) and the results writer call :func:`check_write`, so a path a
command works out late is held to the rule too; a file the command created itself in this
run may be written again. Writes stay atomic (a temporary file beside the target, renamed).
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from secplan.errors import InputError

FORCE_HELP = ("replace output files that already exist (an input of the command is never "
              "replaced, with or without --force)")

#: most files of an input or output folder looked at (a folder with more is still checked
#: for its first ones; the write-time check covers the rest)
MAX_FOLDER_FILES = 20000

KINDS = ("file", "dir", "append", "claimed")


@dataclass(frozen=True)
class OutputSpec:
    """What an output option writes.

    ``kind``: ``file`` (the value is the file), ``dir`` (a folder: ``files(args, value)``
    names the files it will create, or None: any file in it may be written), ``append``
    (a results file records are appended to; ``exclude`` names the input options that
    may be the same file, ``--resume``), ``claimed`` (file or folder: the command works the
    paths out and calls :func:`claim` before reading). ``override`` is the dest of a
    per-command flag that allows replacing the input itself (``epf --overwrite-input``).
    """

    kind: str = "file"
    files: Callable[[argparse.Namespace, str], list[str]] | None = None
    override: str | None = None
    exclude: tuple[str, ...] = ()


def add_output(parser: argparse.ArgumentParser, *flags: str, kind: str = "file",
               files: Callable | None = None, override: str | None = None,
               exclude: tuple[str, ...] = (), **kwargs) -> argparse.Action:
    """``parser.add_argument(*flags, **kwargs)`` for an output option, registered with the
    output rule; the parser gets ``--force`` (once)."""
    if kind not in KINDS:
        raise ValueError(f"unknown output kind {kind!r}")
    action = parser.add_argument(*flags, **kwargs)
    action.secplan_output = OutputSpec(kind, files, override, exclude)  # type: ignore[attr-defined]
    if not any("--force" in a.option_strings for a in parser._actions):
        parser.add_argument("--force", action="store_true", help=FORCE_HELP)
    return action


def reads(action: argparse.Action, files: Callable[[Path], Iterable[Path]]) -> argparse.Action:
    """Say which files of a folder given to input option ``action`` the command reads
    (default: every file below it)."""
    action.secplan_reads = files  # type: ignore[attr-defined]
    return action


def output_actions(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """The output options of one (leaf) parser."""
    return [a for a in parser._actions if hasattr(a, "secplan_output")]


def leaf_parser(parser: argparse.ArgumentParser, args: argparse.Namespace) -> argparse.ArgumentParser:
    """The sub-command parser that parsed ``args``."""
    while True:
        subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
        if not subs:
            return parser
        name = getattr(args, subs[0].dest, None)
        if name is None or name not in subs[0].choices:
            return parser
        parser = subs[0].choices[name]


def _label(action: argparse.Action) -> str:
    if action.option_strings:
        return max(action.option_strings, key=len)
    return action.metavar if isinstance(action.metavar, str) else action.dest.upper()


def _files_below(folder: Path) -> Iterator[Path]:
    n = 0
    for root, dirs, names in os.walk(folder):
        dirs.sort()
        for name in sorted(names):
            yield Path(root) / name
            n += 1
            if n >= MAX_FOLDER_FILES:
                return


def _identity(path: str | os.PathLike[str]) -> tuple[int, int] | None:
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return (st.st_dev, st.st_ino)


class Session:
    """The inputs of one command run, its ``--force`` and the files it created."""

    def __init__(self, force: bool = False) -> None:
        self.force = force
        self.by_path: dict[str, tuple[str, str]] = {}
        self.by_inode: dict[tuple[int, int], tuple[str, str]] = {}
        self.folders: list[tuple[str, str, str]] = []  # (realpath, label, path)
        self.allowed: set[str] = set()  # checked or created in this run: may be written

    # --- inputs ---------------------------------------------------------------------------

    def add_input(self, label: str, path: str | os.PathLike[str],
                  read: Callable[[Path], Iterable[Path]] | None = None) -> None:
        """Record an input (a folder: the files below it, or those ``read`` names)."""
        p = Path(path)
        try:
            is_dir = p.is_dir()
        except (OSError, ValueError):
            return
        if is_dir:
            self.folders.append((os.path.realpath(p), label, str(path)))
            files = read(p) if read is not None else _files_below(p)
            for f in files:
                self._add_file(label, f, shown=f"{f}")
        else:
            self._add_file(label, p, shown=str(path))

    def _add_file(self, label: str, path: Path, shown: str) -> None:
        try:
            if not os.path.lexists(path):
                return
        except ValueError:
            return
        self.by_path.setdefault(os.path.realpath(path), (label, shown))
        ident = _identity(path)
        if ident is not None:
            self.by_inode.setdefault(ident, (label, shown))

    def input_at(self, path: str | os.PathLike[str]) -> tuple[str, str] | None:
        """``(option, path)`` of the input that ``path`` is (by realpath or inode), or None."""
        hit = self.by_path.get(os.path.realpath(path))
        if hit is None:
            ident = _identity(path)
            if ident is not None:
                hit = self.by_inode.get(ident)
        return hit

    # --- outputs --------------------------------------------------------------------------

    def check(self, where: str, path: str | os.PathLike[str], *, override: bool = False,
              append: bool = False, exclude: Iterable[str] = ()) -> None:
        """Refuse writing ``path`` (for option ``where``) when it is an input, or when it
        exists, is not a folder and neither ``--force`` nor this run made it."""
        real = os.path.realpath(path)
        if real in self.allowed:
            return
        if os.path.isdir(path):
            raise InputError("cannot write: is a folder, expected a file name", where=str(path))
        if not override:
            hit = self.input_at(path)
            if hit is not None and hit[0] not in exclude:
                label, shown = hit
                raise InputError(f"{path} is the input {label} {shown}; an output never "
                                 "replaces an input: write it elsewhere", where=where or None)
        if not (append or override or self.force):
            try:
                exists = os.path.lexists(path) and not os.path.isdir(path)
            except ValueError:
                exists = False
            if exists:
                raise InputError(f"{path} exists; pass --force to replace it",
                                 where=where or None)
        self.allowed.add(real)

    def check_folder_path(self, where: str, folder: str | os.PathLike[str]) -> None:
        """A folder output whose files are known: it must not be a file (an input least)."""
        if os.path.lexists(folder) and not os.path.isdir(folder):
            hit = self.input_at(folder)
            if hit is not None:
                raise InputError(f"{folder} is the input {hit[0]} {hit[1]}; an output never "
                                 "replaces an input: write it elsewhere", where=where)
            raise InputError("cannot write: exists and is not a folder", where=str(folder))

    def check_folder(self, where: str, folder: str | os.PathLike[str]) -> None:
        """A folder output whose files are not known in advance: no input below it, and
        without ``--force`` no file in it already."""
        real = os.path.realpath(folder)
        self.check_folder_path(where, folder)
        for rpath, (label, shown) in self.by_path.items():
            if rpath == real:
                raise InputError(f"{folder} is the input {label} {shown}; an output never "
                                 "replaces an input: write it elsewhere", where=where)
            if rpath.startswith(real.rstrip(os.sep) + os.sep):
                raise InputError(f"{folder} holds the input {label} {shown}; an output folder "
                                 "never holds an input: write it elsewhere", where=where)
        for rfolder, label, shown in self.folders:
            if rfolder == real:
                raise InputError(f"{folder} is the input folder {label} {shown}; write the "
                                 "output elsewhere", where=where)
        if self.force or not os.path.isdir(folder):
            return
        for f in _files_below(Path(folder)):
            raise InputError(f"{folder} already holds files ({f}); pass --force to write "
                             "into it, or choose an empty folder", where=where)

    def created(self, path: str | os.PathLike[str]) -> None:
        self.allowed.add(os.path.realpath(path))


_current: Session | None = None


def current() -> Session | None:
    """The session of the command running in this process (None outside the CLI)."""
    return _current


def claim(where: str, paths: Iterable[str | os.PathLike[str]], *, override: bool = False,
          append: bool = False) -> None:
    """Check output files a command worked out itself (``epf`` targets, ``perceive`` scene
    files) before it reads anything; outside the CLI it does nothing."""
    if _current is None:
        return
    for p in paths:
        _current.check(where, p, override=override, append=append)


def check_write(path: str | os.PathLike[str], *, append: bool = False) -> None:
    """The write-time check (:mod:`secplan.atomic`, the results writer)."""
    if _current is not None:
        _current.check("", path, append=append)
        _current.created(path)


def _input_values(value) -> list[str]:
    values = value if isinstance(value, (list, tuple)) else [value]
    return [str(v) for v in values if isinstance(v, (str, os.PathLike)) and str(v)]


def begin(parser: argparse.ArgumentParser, args: argparse.Namespace) -> Session:
    """The session of ``args`` (parsed by the full ``parser``): inputs collected, each
    registered output checked. Raises :class:`InputError` for an output that breaks the rule."""
    leaf = leaf_parser(parser, args)
    outs = output_actions(leaf)
    out_dests = {a.dest for a in outs}
    # --resume goes on with an earlier run: the outputs it made may be made again
    s = Session(force=bool(getattr(args, "force", False) or getattr(args, "resume", None)))
    for action in leaf._actions:
        if action.dest in out_dests or isinstance(action, (argparse._HelpAction,
                                                           argparse._SubParsersAction)):
            continue
        for v in _input_values(getattr(args, action.dest, None)):
            try:
                if os.path.lexists(v):
                    s.add_input(action.dest, v, getattr(action, "secplan_reads", None))
            except ValueError:
                continue
    # labels: option names instead of dests
    names = {a.dest: _label(a) for a in leaf._actions}
    s.by_path = {k: (names.get(lab, lab), shown) for k, (lab, shown) in s.by_path.items()}
    s.by_inode = {k: (names.get(lab, lab), shown) for k, (lab, shown) in s.by_inode.items()}
    s.folders = [(r, names.get(lab, lab), shown) for r, lab, shown in s.folders]
    for action in outs:
        spec = action.secplan_output  # type: ignore[attr-defined]
        if spec.kind == "append":  # --resume: the file its records are appended to, by design
            for d in spec.exclude:
                s.allowed.update(os.path.realpath(v) for v in _input_values(getattr(args, d, None)))
    for action in outs:
        spec: OutputSpec = action.secplan_output  # type: ignore[attr-defined]
        value = getattr(args, action.dest, None)
        if not value or spec.kind == "claimed":
            continue
        where = _label(action)
        override = bool(spec.override and getattr(args, spec.override, False))
        exclude = {names.get(d, d) for d in spec.exclude}
        if spec.kind == "file":
            s.check(where, value, override=override, exclude=exclude)
        elif spec.kind == "append":
            s.check(where, value, append=True, exclude=exclude)
        elif spec.files is not None:
            files = spec.files(args, value)
            if files != [value]:  # a folder of files (evo run -o with one DIR: the file)
                s.check_folder_path(where, value)
            for f in files:
                s.check(where, f, override=override)
        else:
            s.check_folder(where, value)
    return s


@contextmanager
def session(parser: argparse.ArgumentParser, args: argparse.Namespace) -> Iterator[Session]:
    """Check the outputs of ``args`` and hold the rule for every write while the block runs."""
    global _current
    previous = _current
    s = begin(parser, args)
    _current = s
    try:
        yield s
    finally:
        _current = previous
