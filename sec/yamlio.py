"""Safe YAML reading for every user-facing file (scenes, ontologies, knowledge rules).

Three dangers are handled here, once, for all loaders:

* arbitrary objects: only ``yaml.SafeLoader`` (plain data) is used;
* resource bombs: files above :data:`MAX_BYTES` are refused unread, and a document whose
  *expanded* size (nodes counted as if every alias were a copy of its anchor) is above
  :data:`MAX_NODES` is refused after composing and before constructing ("billion
  laughs": 99 references can stand for 9^12 nodes, so references are not what is counted).
  Composing costs time and memory linear in the file; the count is linear in the distinct
  nodes (memoised per anchor), so time and memory stay bounded by the file size;
  recursive aliases and nesting too deep for the parser are refused too;
* YAML 1.1 booleans: a bare ``on``/``off``/``yes``/``no`` *key* becomes ``True``/``False`` in
  PyYAML. Mapping keys are kept as the strings the user typed, so ``on: [...]`` means the
  relation, not a boolean.

Errors are :class:`secplan.errors.InputError` naming ``file:line:column``.

Speed: the files secplan ships (``shipped=True``: the ontology, the default knowledge rules
and recipes) are parsed and composed by libyaml where PyYAML has it (``CSafeLoader``, ten
times faster: the 700-line ontology in 8 ms instead of 70 ms; its nodes carry the same
marks) and constructed by the same Python rules; ``tests/sec/test_yamlio_fast.py`` pins
that both loaders read every shipped file alike. A user's file is read by the Python
loader alone: libyaml accepts a few documents it refuses (a tab after ``key:``, ``|#``), and
its messages are not the ones documented. A shipped file the fast path declines is read
again by the Python loader, whose message is the one reported.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from secplan.errors import InputError

MAX_BYTES = 5 * 1024 * 1024
MAX_NODES = 1_000_000
MAX_DEPTH = 200  # nesting levels; the shipped files use fewer than 10


def expanded_size(root: yaml.Node, limit: int = MAX_NODES) -> int:
    """Number of nodes of ``root`` with every alias expanded (a shared node counted each time).

    Memoised per node object, so the cost is linear in the *distinct* nodes however large
    the expansion. Raises ``ConstructorError`` (with the offending node's mark) when the
    size passes ``limit`` or a node contains itself (a recursive alias). Iterative: deep
    nesting cannot overflow the stack.
    """
    size: dict[int, int] = {}
    active: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            active.discard(key)
            children = _children(node)
            total = 1 + sum(size[id(c)] for c in children)
            if total > limit:
                raise yaml.constructor.ConstructorError(
                    None, None,
                    f"the document expands to more than {limit} nodes through aliases "
                    "(an alias bomb?)", node.start_mark)
            size[key] = total
            continue
        if key in size:
            continue
        if key in active:
            raise yaml.constructor.ConstructorError(
                None, None, "recursive alias (a node that contains itself)", node.start_mark)
        active.add(key)
        stack.append((node, True))
        for child in _children(node):
            if id(child) in active:
                raise yaml.constructor.ConstructorError(
                    None, None, "recursive alias (a node that contains itself)", child.start_mark)
            if id(child) not in size:
                stack.append((child, False))
    return size[id(root)]


def _children(node: yaml.Node) -> list[yaml.Node]:
    """The direct child nodes of a sequence or mapping node (keys and values)."""
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


class _StrKeys:
    """Constructor rule of both loaders: mapping keys written as plain scalars are kept
    verbatim (no ``on`` -> True)."""

    def construct_mapping(self, node, deep=False):  # type: ignore[override]
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.tag == "tag:yaml.org,2002:bool":
                key_node.tag = "tag:yaml.org,2002:str"
        return super().construct_mapping(node, deep=deep)


class _Loader(_StrKeys, yaml.SafeLoader):
    """SafeLoader that bounds nesting and expanded size and keeps YAML-1.1 bool keys as
    strings."""

    _depth = 0

    def fetch_flow_collection_start(self, TokenClass):  # type: ignore[override]
        # the scanner reads ahead through '[[[[...' and its simple-key bookkeeping is
        # quadratic in the flow depth: refuse at the bound, before the composer sees a node
        if self.flow_level >= MAX_DEPTH:
            raise yaml.scanner.ScannerError(None, None, f"nested more than {MAX_DEPTH} levels deep",
                                            self.get_mark())
        super().fetch_flow_collection_start(TokenClass)

    def compose_node(self, parent, index):  # type: ignore[override]
        # PyYAML composes recursively: a bound here refuses a deep document at the first
        # level too many, long before Python's recursion limit (which costs seconds to reach)
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise yaml.composer.ComposerError(
                    None, None, f"nested more than {MAX_DEPTH} levels deep",
                    self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def get_single_node(self):  # type: ignore[override]
        node = super().get_single_node()
        if node is not None:
            expanded_size(node)
        return node


class _Refused(Exception):
    """The fast loader declines a document: the pure-Python loader reads it (and reports)."""


def _height(root: yaml.Node) -> int:
    """Levels of ``root``'s tree, the root one, aliases followed (memoised per node, so
    linear in the distinct nodes; call after :func:`expanded_size` has refused cycles): at
    least the nesting depth the Python composer counts. Recursive: libyaml refuses nesting
    beyond 1000 levels, and a RecursionError only sends the text to the Python loader."""
    memo: dict[int, int] = {}

    def height(node: yaml.Node) -> int:
        if isinstance(node, yaml.ScalarNode):
            return 1
        h = memo.get(id(node))
        if h is None:
            h = memo[id(node)] = 1 + max(map(height, _children(node)), default=0)
        return h

    return height(root)


_CSafeLoader = getattr(yaml, "CSafeLoader", None)
if _CSafeLoader is not None:
    class _CLoader(_StrKeys, _CSafeLoader):  # type: ignore[valid-type, misc]
        """libyaml's parser and composer with :class:`_Loader`'s constructor; a document
        :class:`_Loader` could refuse for size or depth raises :class:`_Refused`."""

        def get_single_node(self):  # type: ignore[override]
            node = super().get_single_node()
            if node is not None:
                expanded_size(node)
                if _height(node) > MAX_DEPTH:
                    raise _Refused
            return node
else:  # pragma: no cover - PyYAML built without libyaml
    _CLoader = None


def _parse_fast(text: str, marks: Marks | None) -> tuple[bool, Any]:
    """``(True, data)`` parsed by :class:`_CLoader`, or ``(False, None)`` where there is no
    libyaml or it declines or refuses the text (the Python loader then decides). A tab or a
    character the Python reader refuses sends the text to the Python loader unread."""
    if _CLoader is None or "\t" in text or yaml.reader.Reader.NON_PRINTABLE.search(text):
        return False, None
    try:
        loader = _CLoader(text)
        try:
            node = loader.get_single_node()
            if node is None:
                return True, None
            if marks is not None:
                marks.record(node)
            return True, loader.construct_document(node)
        finally:
            loader.dispose()
    except Exception:  # any refusal: the Python loader reads it again and says why
        if marks is not None:
            marks.clear()
        return False, None


class Marks:
    """Where each value of a loaded document was written: ``file:line:column`` by path.

    A path is the tuple of keys and indexes from the document's root, e.g.
    ``("actions", 3, "structure_pre", "main")``. :meth:`value` is the mark of the value,
    :meth:`key` the mark of the mapping key that names it (where a misspelt field is); a path
    that was not written (an inherited or missing field) gets the mark of its nearest
    written ancestor.
    """

    def __init__(self, source: str) -> None:
        self.source = source
        self._value: dict[tuple, tuple[int, int]] = {}
        self._key: dict[tuple, tuple[int, int]] = {}

    def _fmt(self, table: dict[tuple, tuple[int, int]], path: tuple) -> str:
        p = tuple(path)
        while p:
            if p in table:
                line, col = table[p]
                return f"{self.source}:{line}:{col}"
            p = p[:-1]
        if () in self._value:
            line, col = self._value[()]
            return f"{self.source}:{line}:{col}"
        return self.source

    def value(self, path: tuple = ()) -> str:
        """``file:line:column`` of the value at ``path`` (or its nearest written ancestor)."""
        return self._fmt(self._value, path)

    def key(self, path: tuple) -> str:
        """``file:line:column`` of the key naming ``path`` (the value's mark for list items)."""
        p = tuple(path)
        if p in self._key:
            line, col = self._key[p]
            return f"{self.source}:{line}:{col}"
        return self._fmt(self._value, p)

    def clear(self) -> None:
        """Forget every recorded mark."""
        self._value.clear()
        self._key.clear()

    def has(self, path: tuple) -> bool:
        """Whether ``path`` was written in this document."""
        return tuple(path) in self._value

    def record(self, root: yaml.Node) -> None:
        """Collect the marks of ``root``'s tree (a node reached twice through aliases once)."""
        seen: set[int] = set()
        stack: list[tuple[yaml.Node, tuple]] = [(root, ())]
        while stack:
            node, path = stack.pop()
            self._value.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
            if id(node) in seen:
                continue
            seen.add(id(node))
            if isinstance(node, yaml.SequenceNode):
                for i, child in enumerate(node.value):
                    stack.append((child, path + (i,)))
            elif isinstance(node, yaml.MappingNode):
                for k, v in node.value:
                    if isinstance(k, yaml.ScalarNode):
                        kp = path + (k.value,)
                        self._key.setdefault(kp, (k.start_mark.line + 1, k.start_mark.column + 1))
                        stack.append((v, kp))


def _parse(text: str, source: str, marks: Marks | None, shipped: bool = False) -> Any:
    if len(text.encode("utf-8", errors="replace")) > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // (1024 * 1024)} MiB", where=source)
    if shipped:
        ok, data = _parse_fast(text, marks)
        if ok:
            return data
    try:
        loader = _Loader(text)
    except yaml.reader.ReaderError as exc:  # a control character: say where it is
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        raise InputError(f"invalid YAML: character #x{exc.character:04x} is not allowed "
                         "(a binary or corrupt file?)", where=f"{source}:{line}:{col}") from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if marks is not None:
            marks.record(node)
        return loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        problem = exc.problem or exc.context or "invalid YAML"
        raise InputError(f"invalid YAML: {problem}", where=where) from None
    except RecursionError:
        raise InputError("invalid YAML: nested too deeply", where=source) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {' '.join(str(exc).split())}", where=source) from None
    finally:
        loader.dispose()


def loads(text: str, source: str = "<string>", *, shipped: bool = False) -> Any:
    """Parse YAML text safely; errors name ``source:line:column``. ``shipped``: a file
    secplan ships, parsed by libyaml where available (module docstring)."""
    return _parse(text, source, None, shipped)


def loads_with_marks(text: str, source: str = "<string>", *, shipped: bool = False
                     ) -> tuple[Any, Marks]:
    """:func:`loads`, plus the :class:`Marks` of every value (for messages naming lines)."""
    marks = Marks(source)
    return _parse(text, source, marks, shipped), marks


def read_text(path: str | os.PathLike[str]) -> str:
    """The UTF-8 text of a user's YAML file; every way it cannot be read is an InputError."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise InputError("no such file", where=str(p)) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", where=str(p)) from None
    if p.is_dir():
        raise InputError("is a folder, expected a YAML file", where=str(p))
    if size > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // (1024 * 1024)} MiB", where=str(p))
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise InputError(f"cannot read: {(exc.strerror or str(exc)).lower()}", where=str(p)) from None
    if b"\0" in data:
        raise InputError("a binary file, expected YAML text", where=str(p))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", where=str(p)) from None


def load_file(path: str | os.PathLike[str]) -> Any:
    """Read and parse a YAML file safely."""
    return loads(read_text(path), source=str(path))


def load_file_with_marks(path: str | os.PathLike[str], *, shipped: bool = False
                         ) -> tuple[Any, Marks]:
    """:func:`load_file`, plus the :class:`Marks` of every value."""
    return loads_with_marks(read_text(path), source=str(path), shipped=shipped)


def load_data_file(path: str | os.PathLike[str] | None, default: str | os.PathLike[str], shown: str,
                   key: str, kind: type, what: str) -> tuple[dict, Marks]:
    """A shipped-or-user data file whose top level is a mapping holding ``key`` (a ``kind``):
    the data and its marks, errors naming ``shown`` (the file as given, or its repository
    path for the default) - the common opening of the knowledge and recipe loaders.

    ``what`` is the sentence's subject, e.g. ``"a knowledge file"``."""
    from secplan.errors import InputError

    data, marks = (load_file_with_marks(path) if path is not None
                   else load_file_with_marks(default, shipped=True))
    marks.source = str(path) if path is not None else shown
    if not isinstance(data, dict) or not isinstance(data.get(key), kind):
        noun = "list" if kind is list else "mapping"
        raise InputError(f"{what} must be a mapping with a {key!r} {noun}", where=marks.value((key,)))
    return data, marks
