"""Live lint of an editor buffer, with the core's own checks and messages.

An ontology overlay is linted by :func:`secplan.sec.lint.lint_file` (what ``secplan ontology
lint FILE`` runs), a scene by :func:`secplan.sec.scene.load_scene` (what every scene command
runs: its one message names the line), any other YAML file (knowledge rules, recipes) by the
safe YAML loader (:func:`secplan.sec.yamlio.load_file`: does it parse). Both read a file, so the buffer is written to a
private temporary file of the same name and the temporary path in the messages is replaced by
the file's own; nothing of the checks is copied here.

**Quick pass.** Reading the 700-line shipped ontology with line marks takes the pure-Python
YAML loader about a second, too slow to lint as one types. An ontology buffer is therefore
split into its entries (the items of the top-level ``actions:`` list); each entry is linted in
a file that holds the header and that entry *at its own lines* (every other line blanked), so
positions need no shifting, and the result is cached by the entry's text. Typing in one action
re-lints that action alone. What only the whole file can show - an id or a number given twice
in the file - is left to the **full pass** (``quick=False``), which the page asks for once the
typing pauses; its messages replace the quick ones.
"""

from __future__ import annotations

import re
import tempfile
import threading
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

from secplan.errors import InputError
from secplan.sec import yamlio

_ITEM = re.compile(r"^(\s*)- ")
_TOP = re.compile(r"^[A-Za-z_][\w-]*\s*:")
_WHERE = re.compile(r"^(?P<file>.*?):(?P<line>\d+):(?P<col>\d+)$")


@dataclass(frozen=True)
class Problem:
    """One lint message: 1-based line and column (0: the whole file) and the text."""

    line: int
    column: int
    message: str
    where: str

    def to_json(self) -> dict:
        return {"line": self.line, "column": self.column, "message": self.message,
                "where": self.where, "text": f"{self.where}: {self.message}"}


def _place(where: str, shown: str) -> tuple[int, int]:
    m = _WHERE.match(where)
    if m and m.group("file") == shown:
        return int(m.group("line")), int(m.group("col"))
    return 0, 0


def entries(lines: list[str]) -> tuple[int, list[tuple[int, int]]] | None:
    """Where the ``actions:`` items are: ``(first item line, [(start, end), ...])``
    (0-based, end exclusive), or None when the buffer has no such list."""
    try:
        top = next(i for i, t in enumerate(lines) if t.startswith("actions:"))
    except StopIteration:
        return None
    indent = None
    starts: list[int] = []
    end = len(lines)
    for i in range(top + 1, len(lines)):
        t = lines[i]
        if _TOP.match(t):  # the next top-level key ends the list
            end = i
            break
        m = _ITEM.match(t)
        if m and (indent is None or len(m.group(1)) == indent):
            indent = len(m.group(1))
            starts.append(i)
    if not starts:
        return None
    spans = [(s, e) for s, e in zip(starts, starts[1:] + [end])]
    return starts[0], spans


def _shift(p: Problem, by: int, shown: str, index: int | None = None) -> Problem:
    """``p`` moved ``by`` lines (a problem of the whole file, line 0, stays), and its
    ``actions[0]`` renamed ``actions[index]``."""
    message = p.message if index is None else p.message.replace("actions[0]", f"actions[{index}]")
    if p.line == 0 or not p.where.startswith(shown + ":"):
        return Problem(p.line, p.column, message, p.where)
    line = p.line + by
    return Problem(line, p.column, message, f"{shown}:{line}:{p.column}")


class Linter:
    """Lints buffers against one base ontology (the built-in one, plus ``overlays``)."""

    def __init__(self, overlays: tuple[str, ...] = ()) -> None:
        from secplan.sec.ontology import load_ontology

        self.base = load_ontology(list(overlays), strict=False)
        self._dir = tempfile.TemporaryDirectory(prefix="secplan-studio-")
        self._lock = threading.Lock()
        self._cache: OrderedDict[tuple, list[Problem]] = OrderedDict()

    def close(self) -> None:
        """Remove the temporary folder."""
        self._dir.cleanup()

    def _run(self, text: str, shown: str, kind: str) -> list[Problem]:
        """Lint ``text`` as the file ``shown`` with the core's function for ``kind``."""
        from secplan.sec.lint import lint_file
        from secplan.sec.scene import load_scene

        with self._lock:  # one temporary file per name; lints of one studio take turns
            tmp = Path(self._dir.name) / (Path(shown).name or "buffer.yaml")
            tmp.write_text(text, encoding="utf-8")
            name = str(tmp)
            found: list[tuple[str, str]] = []
            try:
                if kind == "ontology":
                    report = lint_file(name, self.base)
                    found = [(p["where"], p["message"]) for p in report["problems"]]
                elif kind == "scene":
                    load_scene(name)
                else:  # another YAML file: that it parses
                    yamlio.load_file(name)
            except InputError as exc:
                where = exc.where or name
                found = [(where, str(exc).removeprefix(f"{where}: "))]
        out = []
        for where, message in found:
            where = where.replace(name, shown)
            message = message.replace(name, shown)
            line, col = _place(where, shown)
            out.append(Problem(line, col, message, where))
        return out

    def lint(self, text: str, shown: str, kind: str, *, quick: bool = True) -> list[Problem]:
        """The problems of ``text`` (the buffer of file ``shown``), sorted by place.

        ``quick`` lints an ontology entry by entry with a cache (module docstring); a scene,
        a buffer without an ``actions:`` list, and ``quick=False`` are linted whole."""
        lines = text.split("\n")
        spans = entries(lines) if kind == "ontology" and quick else None
        if spans is None:
            return self._run(text, shown, kind)
        first, items = spans
        header = "\n".join(lines[:first])
        blank_after = [""] * len(lines)
        out: list[Problem] = []
        for k, (start, end) in enumerate(items):
            body = "\n".join(lines[start:end])
            key = (shown, header, body)  # an entry's problems do not depend on its place:
            hit = self._cache.get(key)  # they are kept relative to its first line
            if hit is None:
                doc = lines[:first] + blank_after[first:start] + lines[start:end]
                hit = [_shift(p, -start, shown)
                       for p in self._run("\n".join(doc) + "\n", shown, kind)]
                self._cache[key] = hit
                while len(self._cache) > 4096:
                    self._cache.popitem(last=False)
            # the entry was linted as the list's only item: its messages say actions[0]
            out.extend(_shift(p, start, shown, k) for p in hit)
        seen: set = set()
        unique = []
        for p in sorted(out, key=lambda p: (p.line, p.column)):
            if (p.where, p.message) not in seen:  # header problems come once per entry
                seen.add((p.where, p.message))
                unique.append(p)
        return unique
