"""PDDL names: valid identifiers, unique, and mapped back to the scene's names."""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import strategies as st
from secplan.pddl.names import RESERVED, NameMap, sanitise

SCENE_NAME = st.from_regex(r"[A-Za-z][A-Za-z0-9_\-]{0,8}", fullmatch=True)


@given(st.lists(SCENE_NAME, min_size=1, max_size=12, unique=True))
def test_names_are_valid_unique_and_reversible(names):
    m = NameMap(names)
    idents = [m.pddl(n) for n in names]
    assert len(set(idents)) == len(idents)
    for n, ident in zip(names, idents):
        assert re.fullmatch(r"[a-z][a-z0-9_\-]*", ident)
        assert ident not in RESERVED
        assert m.scene(ident.upper()) == n  # planners may change case


def test_case_collisions_and_keywords_get_distinct_names():
    m = NameMap(["Apple", "apple", "and"])
    assert [m.pddl(n) for n in ("Apple", "apple", "and")] == ["apple", "apple-2", "oand"]
    assert sanitise("x y") == "x_y"
