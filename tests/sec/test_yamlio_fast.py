"""libyaml's fast path (``shipped=True``) reads what the Python loader reads.

The shipped files (ontology, knowledge rules, recipes) are parsed by libyaml for speed; the
Python loader stays the authority: both give the same data and the same marks on every
shipped file (and every example), and whatever the fast path declines or refuses is read
again by the Python loader, so a message is the same with or without libyaml.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from secplan.errors import InputError
from secplan.sec import yamlio

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "ontology").glob("*.yaml"))
EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))

needs_libyaml = pytest.mark.skipif(not yaml.__with_libyaml__, reason="PyYAML without libyaml")


def _read(text: str, shipped: bool):
    """What loading ``text`` gives: ``shipped`` True the fast path where it applies, False
    the Python loader alone (libyaml switched off), as ``(data, marks)`` or the error."""
    saved = yamlio._CLoader
    if not shipped:
        yamlio._CLoader = None
    try:
        data, marks = yamlio.loads_with_marks(text, "f.yaml", shipped=shipped)
    except InputError as exc:
        return "error", str(exc)
    finally:
        yamlio._CLoader = saved
    return data, (marks._value, marks._key)


@needs_libyaml
@pytest.mark.parametrize("path", SHIPPED + EXAMPLES, ids=lambda p: p.name)
def test_both_loaders_read_every_shipped_file_alike(path):
    text = path.read_text(encoding="utf-8")
    ok, _ = yamlio._parse_fast(text, None)
    assert ok, "the fast path declined a shipped file"
    assert _read(text, shipped=True) == _read(text, shipped=False)


@needs_libyaml
@pytest.mark.parametrize("text", [
    "a:\t1\nb: 2\n",                         # libyaml accepts a tab here, PyYAML does not
    "[" * 201 + "]" * 201,                   # deeper than MAX_DEPTH (libyaml allows 1000)
    "a: " + "[" * 1200 + "]" * 1200,         # deeper than libyaml allows
    "\n".join("  " * i + f"k{i}:" for i in range(205)) + " 1\n",
    "a: &x [*x]\n",                          # recursive alias
    "a: *nope\n",                            # undefined alias
    "a: 1\n---\nb: 2\n",                     # two documents
    "a: \x07\n",                             # a control character
    "a: [1, 2\n",                            # unclosed bracket
    "on: [x]\nyes: 1\n",                     # YAML-1.1 booleans as keys stay strings
    "a: &a [1, 2]\nb: [*a, *a]\n",           # aliases
    "a: 'é ü 😀'\nb: [ключ, {c: ß}]\n",      # marks count characters, not bytes
    "a: 1\r\nb:\r\n  - 2\r\n",
    "a: |#\n  x\n",                        # libyaml reads '|#' as '|' and a comment
    "a: >-#c\n  x\n",
    "a: |2-\n   x\n",                      # an explicit indentation indicator
    "a: 1\nb: 2\na: 3\n",                   # a duplicate key
    "a: {x: 1, x: 2}\n",
    "roles: {main: arg, main: arg}\n",
    "a: 1\n'a': 2\n",                       # quoted or not, the same key
    "1: x\n'1': y\n",                       # an int and a string key differ
    "on: 1\n'on': 2\n",                     # a YAML-1.1 bool key is its text
    "a: &m {x: 1}\nb:\n  <<: *m\n  y: 2\n",  # merge keys are no duplicates
    "a: {x: 1}\nb:\n  <<: {x: 2}\n  y: 2\n",  # a merge key without an alias
    "~: 1\n1: 2\n.nan: 3\nyes: 4\n2001-12-14: 5\n",  # keys of every plain type
    "a: !!set {x, y}\nb: !!omap [x: 1]\nc: !!binary aGk=\nd: 2001-12-14t21:59:43.10-05:00\n",
    "a: [1, 1.5, .inf, -.Inf, .NaN, 0x1f, 0o17, 1_000, true, no, null, ~, '', \"s\"]\n",
    "a: [[[]], {}, {b: [{}]}]\n",
    "? [a, b]\n: 1\n",                     # a key that is a list: refused alike
    "",
])
def test_what_the_fast_path_reads_or_declines_ends_as_the_python_loader_says(text):
    assert _read(text, shipped=True) == _read(text, shipped=False)


@pytest.mark.parametrize("text", ["a:\t1\n", "a: |#\n  x\n", "a: >+#\n  x\n"])
def test_texts_libyaml_would_accept_wrongly_go_to_the_python_loader(text):
    """libyaml accepts a tab after ``key:`` and ``|#`` (a comment right after the block
    indicator), PyYAML does not: such a text never reaches libyaml, so what a user's file
    means does not depend on how PyYAML was built."""
    assert yamlio._parse_fast(text, None) == (False, None)
    with pytest.raises(InputError, match=r"^f.yaml:1:\d+: invalid YAML"):
        yamlio.loads(text, "f.yaml")


@needs_libyaml
def test_a_users_file_takes_the_fast_path(monkeypatch):
    """Users' scenes are parsed by libyaml (a 5 MiB scene in under 2 s): the Python loader
    is not even built for a valid file."""
    def refuse(*_a, **_k):
        raise AssertionError("the Python loader was used")

    monkeypatch.setattr(yamlio, "_Loader", refuse)
    data, marks = yamlio.load_file_with_marks(ROOT / "examples" / "kitchen_tray.yaml")
    assert data["supports"] and marks.value(("supports",)).startswith(str(ROOT))


def test_a_duplicate_key_names_both_lines():
    with pytest.raises(InputError, match=r"^s.yaml:4:1: invalid YAML: duplicate key 'objects' "
                       r"\(first at line 1\)"):
        yamlio.loads("objects: [a]\nsupports: [a]\n# x\nobjects: [b]\n", "s.yaml")


@needs_libyaml
def test_an_alias_bomb_is_refused_on_the_fast_path_too():
    bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 10)}]\n"
        for i in range(6))
    assert yamlio._parse_fast(bomb, None) == (False, None)
    with pytest.raises(InputError, match="more than 1000000 nodes"):
        yamlio.loads(bomb, "f.yaml", shipped=True)


def test_without_libyaml_the_python_loader_reads_shipped_files(monkeypatch):
    text = (ROOT / "ontology" / "knowledge.yaml").read_text(encoding="utf-8")
    expected = _read(text, shipped=False)
    monkeypatch.setattr(yamlio, "_CLoader", None)
    assert yamlio._parse_fast(text, None) == (False, None)
    assert _read(text, shipped=True) == expected


# --- the event reader (sec/yamlevents.py): no node tree unless a mark is asked for ----------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from secplan.sec import yamlevents  # noqa: E402

AWKWARD = [
    "on: [x]\nyes: 1\n", "a: 'é ü 😀'\nb: [ключ, {c: ß}]\n", "a: 1\r\nb:\r\n  - 2\r\n",
    "a: |2-\n   x\n", "1: x\n'1': y\n", "~: 1\n1: 2\n.nan: 3\nyes: 4\n",
    "a: [1, 1.5, .inf, -.Inf, .NaN, 0x1f, 0o17, 1_000, true, no, null, ~, '', \"s\"]\n",
    "a: [[[]], {}, {b: [{}]}]\n", "- x\n- {a: ~}\n", "plain", "", "# only a comment\n",
    "a: !!str 1\n", "a: ! 1\n", "a: &x 1\n", "a: 2001-12-14\n", "? [a, b]\n: 1\n",
    "a: 1\nb: 2\na: 3\n", "1: a\n1.0: b\n", ".nan: 1\n.nan: 2\n", "a: 1\n---\nb: 2\n",
    "a: [1, 2\n", "\n".join("  " * i + f"k{i}:" for i in range(205)) + " 1\n",
]


def _nodes(text: str):
    """What libyaml's composer path reads (the event reader's reference)."""
    return yamlio._parse_nodes(text, None)


@needs_libyaml
@pytest.mark.parametrize("path", SHIPPED + EXAMPLES, ids=lambda p: p.name)
def test_the_event_reader_reads_every_shipped_file_as_the_composer_does(path):
    text = path.read_text(encoding="utf-8")
    assert (True, yamlevents.build(text, yamlio.MAX_DEPTH)) == _nodes(text)


@needs_libyaml
@pytest.mark.parametrize("text", AWKWARD)
def test_the_event_reader_reads_as_the_composer_or_declines(text):
    """Declining is always allowed (the composer then decides); what it reads is the
    composer's data, type for type (``1`` is not ``True``, a bool key stays its text)."""
    try:
        data = yamlevents.build(text, yamlio.MAX_DEPTH)
    except yamlevents.Declined:
        return
    ok, expected = _nodes(text)
    assert ok and repr(data) == repr(expected)


@needs_libyaml
@pytest.mark.parametrize("text", ["a: &x 1\n", "a: !!str 1\n", "a: 2001-12-14\n", "1: a\n1.0: b\n",
                                  "a: 1\nb: 2\na: 3\n", "a: 1\n---\nb: 2\n", "[a, b\n",
                                  "[" * 200 + "]" * 200, "? [a]\n: 1\n", "a: {<<: {b: 1}}\n"])
def test_the_event_reader_declines_what_it_cannot_vouch_for(text):
    with pytest.raises(yamlevents.Declined):
        yamlevents.build(text, yamlio.MAX_DEPTH)


_WORDS = st.sampled_from(["a", "b", "on", "'on'", "1", "'1'", "1.0", "~", "-z", "+x", ".inf",
                          "'x y'", "yes", "0o7", "''", "\"q\""])


def _doc(depth: int = 0):
    leaf = _WORDS
    if depth >= 2:
        return leaf
    inner = st.deferred(lambda: _doc(depth + 1))
    return st.one_of(leaf, st.lists(inner, max_size=3).map(lambda xs: "[" + ", ".join(xs) + "]"),
                     st.lists(st.tuples(_WORDS, inner), max_size=3).map(
                         lambda kv: "{" + ", ".join(f"{k}: {v}" for k, v in kv) + "}"))


@needs_libyaml
@given(st.lists(st.tuples(_WORDS, _doc()), min_size=1, max_size=5),
       st.sampled_from(["block", "list"]))
@settings(max_examples=150, deadline=None)
def test_generated_documents_read_alike_by_events_and_nodes(entries, shape):
    """Flow and block collections of every plain type, keys repeated at random: the event
    reader gives the composer's data (same reprs) or declines, and declines every
    duplicate key the composer reports."""
    text = ("".join(f"{k}: {v}\n" for k, v in entries) if shape == "block"
            else "".join(f"- {{{k}: {v}}}\n" for k, v in entries))
    ok, expected = _nodes(text)
    try:
        data = yamlevents.build(text, yamlio.MAX_DEPTH)
    except yamlevents.Declined:
        return
    assert ok and repr(data) == repr(expected)


@needs_libyaml
def test_marks_are_composed_only_when_asked_for(monkeypatch):
    """A valid document is read without its node tree; the first mark asked for composes
    it, and the marks are the composer's."""
    text = (ROOT / "examples" / "kitchen_tray.yaml").read_text(encoding="utf-8")
    calls = []
    real = yamlio._compose
    monkeypatch.setattr(yamlio, "_compose", lambda t: calls.append(t) or real(t))
    data, marks = yamlio.loads_with_marks(text, "k.yaml")
    assert calls == []
    where = marks.value(("supports",))
    assert len(calls) == 1 and where.startswith("k.yaml:")
    reference = yamlio.Marks("k.yaml")
    reference.record(real(text))
    assert (marks._value, marks._key) == (reference._value, reference._key)
