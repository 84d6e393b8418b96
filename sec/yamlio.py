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

Duplicate keys: a mapping that gives a key twice (``relations`` twice in a scene, one
``contains`` holder twice, an overlay's ``roles: {main: ..., main: ...}``) is refused with
both lines - ``f.yaml:9:3: duplicate key 'main' (first at line 7)`` - rather than letting
the later value win silently (:func:`duplicate_key`, run on the composed node tree of both
loaders, so every file loaded through here is held to it).

Speed: every file is parsed by libyaml where PyYAML has it. Most are built straight from
libyaml's events, without a node tree (:mod:`secplan.sec.yamlevents`; a dense 5 MiB scene
of a million scalars in half the time of composing nodes with two marks per scalar, and a
tenth of the memory: benchmarks/reliability.py): their :class:`Marks` compose the tree
only when a mark is first asked for
(a message naming a line, the ontology's per-action places). What the event reader
declines (aliases, tags, timestamps, merge keys, a key colliding with an earlier one, too
deep) is composed by libyaml (``CSafeLoader``, nodes with the same marks) and constructed
by the same Python rules. The Python loader stays the authority on what is valid YAML and on
every message: libyaml accepts a few documents it refuses (a tab after ``key:``; a block
scalar header ``|#``), so a text with a tab, a ``|#``/``>#`` header or a character the
Python reader refuses is handed to the Python loader unread, and anything libyaml declines
or refuses is read again by the Python loader, whose message is the one reported.
``tests/sec/test_yamlio_fast.py`` pins that both loaders read every shipped file, every
example and a set of awkward texts alike; the fuzz tests compare them on mutated scenes.
"""

from __future__ import annotations

import contextlib
import gc
import os
import re
from collections.abc import Iterator
from typing import Any

import yaml

from secplan import readers
from secplan.errors import InputError
from secplan.sec import yamlevents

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


def duplicate_key(root: yaml.Node) -> int:
    """Raise ``ConstructorError`` at the second occurrence of a key given twice in one
    mapping, naming the line of the first; return the nesting depth seen (exact for a tree,
    a lower bound where aliases share nodes).

    Keys compare as the scalars the user typed (tag and text: ``1`` and ``'1'`` differ, as
    they construct differently; a YAML-1.1 bool key is its text, as :class:`_StrKeys` keeps
    it); merge keys (``<<``) are left to the constructor. Iterative, each distinct node
    once, so linear in the file.
    """
    seen: set[int] = set()
    stack: list[tuple[yaml.Node, int]] = [(root, 1)]
    deepest = 0
    while stack:
        node, depth = stack.pop()
        if depth > deepest:
            deepest = depth
        if isinstance(node, yaml.ScalarNode) or id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            first: dict[tuple[str, str], yaml.Node] = {}
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode) and key.tag != "tag:yaml.org,2002:merge":
                    tag = "tag:yaml.org,2002:str" if key.tag == "tag:yaml.org,2002:bool" else key.tag
                    k = (tag, key.value)
                    if k in first:
                        m0 = first[k].start_mark
                        at = (f"line {m0.line + 1}" if m0.line != key.start_mark.line
                              else f"line {m0.line + 1}, column {m0.column + 1}")
                        raise yaml.constructor.ConstructorError(
                            None, None, f"duplicate key {key.value!r} (first at {at}); give "
                            "each key once", key.start_mark)
                    first[k] = key
                else:
                    stack.append((key, depth + 1))
                stack.append((value, depth + 1))
        else:
            stack.extend((child, depth + 1) for child in node.value)
    return deepest


def check_tree(root: yaml.Node, text: str) -> int:
    """The checks every composed document passes before it is built, for both loaders:
    the expanded size (only where an alias can occur: ``*`` in the text; without one the
    node count is bounded by the file size) and duplicate keys. Returns the nesting depth
    (aliases followed) for the fast loader's depth bound."""
    if "*" in text:
        expanded_size(root)
        duplicate_key(root)
        return _height(root)
    return duplicate_key(root)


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
    _text = ""  # the document's text (check_tree looks for aliases in it)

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
            check_tree(node, self._text)
        return node


_STR, _SEQ, _MAP = ("tag:yaml.org,2002:str", "tag:yaml.org,2002:seq", "tag:yaml.org,2002:map")
_PLAIN = {"tag:yaml.org,2002:int", "tag:yaml.org,2002:float", "tag:yaml.org,2002:bool",
          "tag:yaml.org,2002:null"}
_BOOL = "tag:yaml.org,2002:bool"


def _build(loader: Any, node: yaml.Node) -> Any:
    """The data of a tree without aliases, as the safe constructor builds it, in a third of
    its time: strings, lists and plain mappings are built directly; numbers, booleans and
    null by the constructor's own functions; anything else (other tags, merge keys, a key
    that is not a scalar) by the constructor itself, subtree by subtree - so the result is
    the constructor's (tests/sec/test_yamlio_fast.py compares both on every shipped file)."""
    constructors = loader.yaml_constructors

    def build(n: yaml.Node) -> Any:
        tag = n.tag
        if isinstance(n, yaml.ScalarNode):
            if tag == _STR:
                return n.value
            if tag in _PLAIN:
                return constructors[tag](loader, n)
        elif isinstance(n, yaml.SequenceNode):
            if tag == _SEQ:
                return [build(c) for c in n.value]
        elif tag == _MAP and all(isinstance(k, yaml.ScalarNode) and (k.tag == _STR or k.tag in _PLAIN)
                                 for k, _ in n.value):
            out = {}
            for k, v in n.value:
                key = k.value if k.tag in (_STR, _BOOL) else constructors[k.tag](loader, k)
                out[key] = build(v)
            return out
        return loader.construct_object(n, deep=True)

    return build(node)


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

        _text = ""

        def __init__(self, stream: Any) -> None:
            super().__init__(stream)
            self._tags: dict[tuple[str, Any], str] = {}

        def resolve(self, kind, value, implicit):  # type: ignore[override]
            # A scalar's tag depends only on its text and quoting here (no path resolvers):
            # a scene repeats the same names and words thousands of times, and the resolver's
            # regex walk was a fifth of the parse. The memo lives as long as this loader.
            if kind is not yaml.ScalarNode or self.yaml_path_resolvers:
                return super().resolve(kind, value, implicit)
            key = (value, implicit)
            tag = self._tags.get(key)
            if tag is None:
                tag = self._tags[key] = super().resolve(kind, value, implicit)
            return tag

        def get_single_node(self):  # type: ignore[override]
            node = super().get_single_node()
            if node is not None and check_tree(node, self._text) > MAX_DEPTH:
                raise _Refused
            return node

        def construct_document(self, node):  # type: ignore[override]
            if "*" in self._text:  # shared nodes: the constructor's own bookkeeping
                return super().construct_document(node)
            return _build(self, node)
else:  # pragma: no cover - PyYAML built without libyaml
    _CLoader = None


#: a block scalar indicator with a comment glued to it: libyaml reads ``|#`` as ``|`` and a
#: comment, PyYAML refuses it
_BLOCK_COMMENT = re.compile(r"[|>][-+0-9]*#")


def _parse_fast(text: str, marks: Marks | None) -> tuple[bool, Any]:
    """``(True, data)`` parsed by libyaml - built from its events where
    :func:`yamlevents.build` vouches for the text, else composed by :class:`_CLoader` -
    or ``(False, None)`` where there is no libyaml or it declines or refuses the text (the
    Python loader then decides). A tab or a
    character the Python reader refuses sends the text to the Python loader unread, and so
    does a block scalar header followed by ``#`` (``|#``, ``>-#``), which libyaml takes as a
    comment and PyYAML refuses."""
    if (_CLoader is None or "\t" in text or _BLOCK_COMMENT.search(text)
            or yaml.reader.Reader.NON_PRINTABLE.search(text)):
        return False, None
    try:  # most files: data straight from libyaml's events, the marks only when asked for
        data = yamlevents.build(text, MAX_DEPTH)
    except yamlevents.Declined:
        pass
    else:
        if marks is not None:
            marks.defer(text)
        return True, data
    return _parse_nodes(text, marks)


def _compose(text: str) -> yaml.Node | None:
    """The node tree of ``text`` (for its marks), by libyaml where it reads it, else by the
    Python loader (a text :func:`_parse_fast` read without nodes composes either way)."""
    if _CLoader is not None:
        loader = _CLoader(text)
        loader._text = text
        try:
            return loader.get_single_node()
        except Exception:
            pass
        finally:
            loader.dispose()
    loader = _Loader(text)
    loader._text = text
    try:
        return loader.get_single_node()
    finally:
        loader.dispose()


def _parse_nodes(text: str, marks: Marks | None) -> tuple[bool, Any]:
    """:func:`_parse_fast` through libyaml's composer: the node tree, checked and built."""
    try:
        loader = _CLoader(text)
        loader._text = text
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
        self._values: dict[tuple, tuple[int, int]] = {}
        self._keys: dict[tuple, tuple[int, int]] = {}
        self._pending: list[yaml.Node] = []
        self._texts: list[str] = []  # documents read without nodes: composed on first use

    # The marks are collected from the node tree when first asked for: a document that
    # loads without a problem (most of them) never pays for the walk.
    @property
    def _value(self) -> dict[tuple, tuple[int, int]]:
        self._collect()
        return self._values

    @property
    def _key(self) -> dict[tuple, tuple[int, int]]:
        self._collect()
        return self._keys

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
        self._pending.clear()
        self._texts.clear()
        self._values.clear()
        self._keys.clear()

    def has(self, path: tuple) -> bool:
        """Whether ``path`` was written in this document."""
        return tuple(path) in self._value

    def record(self, root: yaml.Node) -> None:
        """Remember ``root``'s tree; its marks are collected on first use."""
        self._pending.append(root)

    def defer(self, text: str) -> None:
        """Remember a document read without its node tree: it is composed again (and its
        marks collected) only if a mark is asked for - a message naming a line, or a
        loader that keeps where each entry was written."""
        self._texts.append(text)

    def _collect(self) -> None:
        while self._texts:
            with collector_paused():
                node = _compose(self._texts.pop(0))
            if node is not None:
                self._pending.append(node)
        while self._pending:
            self._walk(self._pending.pop(0))

    def _walk(self, root: yaml.Node) -> None:
        """Collect the marks of ``root``'s tree (a node reached twice through aliases once)."""
        values, keys = self._values, self._keys
        seen: set[int] = set()
        stack: list[tuple[yaml.Node, tuple]] = [(root, ())]
        while stack:
            node, path = stack.pop()
            values.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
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
                        keys.setdefault(kp, (k.start_mark.line + 1, k.start_mark.column + 1))
                        stack.append((v, kp))


def _parse(text: str, source: str, marks: Marks | None, shipped: bool = False) -> Any:
    size = len(text.encode("utf-8", errors="replace"))
    if size > readers.limit("yaml"):
        raise readers.too_large("yaml", size, source)
    with collector_paused():
        return _parse_text(text, source, marks)


@contextlib.contextmanager
def collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector for the block (re-entrant).

    Composing builds millions of small objects (nodes, marks) that form no cycles and die
    by reference counting; the collector, triggered by their very allocation, walks all of
    them again and again - more than half the time of a 5 MiB scene. A caller that keeps
    the node tree alive a while (the marks of a scene being checked) pauses it around that
    too (:func:`secplan.sec.scene.load_scene`)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _parse_text(text: str, source: str, marks: Marks | None) -> Any:
    ok, data = _parse_fast(text, marks)
    if ok:
        return data
    try:
        loader = _Loader(text)
        loader._text = text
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
    """Parse YAML text safely; errors name ``source:line:column``. ``shipped`` is kept for
    callers that say a file is secplan's own; every text now takes libyaml's path where it
    is safe (module docstring)."""
    return _parse(text, source, None, shipped)


def loads_with_marks(text: str, source: str = "<string>", *, shipped: bool = False
                     ) -> tuple[Any, Marks]:
    """:func:`loads`, plus the :class:`Marks` of every value (for messages naming lines)."""
    marks = Marks(source)
    return _parse(text, source, marks, shipped), marks


def read_text(path: str | os.PathLike[str]) -> str:
    """The UTF-8 text of a user's YAML file, read through :mod:`secplan.readers` (a regular
    file within the ``yaml`` limit); every way it cannot be read is an InputError."""
    return readers.read_text(path, "yaml", what="a YAML file")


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
    data, marks = (load_file_with_marks(path) if path is not None
                   else load_file_with_marks(default, shipped=True))
    marks.source = str(path) if path is not None else shown
    if not isinstance(data, dict) or not isinstance(data.get(key), kind):
        noun = "list" if kind is list else "mapping"
        raise InputError(f"{what} must be a mapping with a {key!r} {noun}", where=marks.value((key,)))
    check_version(data, marks)
    return data, marks


def check_version(data: dict, marks: Marks) -> None:
    """Refuse a file that declares a format ``version`` other than 1: a file written for a
    later format would be half-understood (its new fields unknown), never right."""
    if "version" in data and not (type(data["version"]) is int and data["version"] == 1):
        raise InputError(f"version: {data['version']!r} is not supported; this secplan reads "
                         "version 1 files (write 'version: 1' or leave it out)",
                         where=marks.value(("version",)))
