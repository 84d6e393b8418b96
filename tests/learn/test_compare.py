"""When two templates are the same (docs/learning.md): the release normal form and ``*``."""

from __future__ import annotations

import itertools

from hypothesis import given
from hypothesis import strategies as st

from secplan.sec.learn.compare import normal_form, same_rows, same_template, template_exact
from secplan.sec.ontology import HAND


def _rows(**rows: str) -> dict[frozenset, tuple[str, ...]]:
    """``hand_main="N T N"`` -> ``{frozenset({"hand", "main"}): ("N", "T", "N")}``."""
    return {frozenset(k.split("_", 1)): tuple(v.split()) for k, v in rows.items()}


def test_no_two_different_shipped_templates_become_the_same(ontology):
    actions = list(ontology)
    for a, b in itertools.combinations(actions, 2):
        assert same_template(a, b) == template_exact(a, b), (a.id, b.id)
    assert all(same_template(a, a) for a in actions)


def test_a_release_one_keyframe_after_the_object_came_to_rest_is_the_same_template():
    # rip_off as the kinematic cell shows it: the piece lands, then the hand lets go
    seen = _rows(**{"hand_main": "N T T T N", "main_support": "T T T T T",
                    "piece_main": "A A N N N", "piece_ground": "A A N T T"})
    shipped = _rows(**{"hand_main": "N T T N", "main_support": "T T T T",
                       "piece_main": "A A N N", "piece_ground": "A A N T"})
    assert seen != shipped and same_rows(seen, shipped)
    assert normal_form(seen) == shipped


def test_a_release_before_the_object_comes_to_rest_is_another_template():
    # the hand lets go, then main lands: the order of the changes is kept
    before = _rows(hand_main="N T N N", main_ground="N N N T")
    together = _rows(hand_main="N T N", main_ground="N N T")
    assert not same_rows(before, together)


def test_the_touch_is_not_merged_with_a_lift():
    # put_on_top keeps its lift keyframe: it stays apart from push_on_top
    put = _rows(hand_main="N T T T N", main_primary="T T N N N", main_secondary="N N N T T")
    push = _rows(hand_main="N T T N", main_primary="T T N N", main_secondary="N N T T")
    assert not same_rows(put, push)


def test_a_star_matches_what_the_world_shows():
    # push_over: main-secondary_support can only be seen touching
    shipped = _rows(hand_main="N T T N", main_primary="T T N N", main_ssup="* * T T",
                    secondary_main="N N A A")
    seen = _rows(hand_main="N T T N", main_primary="T T N N", main_ssup="T T T T",
                 secondary_main="N N A A")
    assert same_rows(shipped, seen)
    assert same_rows(_rows(main_support="* * T T", hand_main="N T T N"),
                     _rows(main_support="T T T T", hand_main="N T T N"))
    assert not same_rows(_rows(main_support="N * T T", hand_main="N T T N"),
                         _rows(main_support="T T T T", hand_main="N T T N"))
    assert not same_rows(_rows(hand_main="N T N"), _rows(hand_main="N T N", main_x="T T T"))


SYM = st.sampled_from("TNA*")


@st.composite
def templates(draw) -> dict[frozenset, tuple[str, ...]]:
    """A hand row N ... T ... N and one to three object rows over the same keyframes."""
    n = draw(st.integers(3, 7))
    inner = draw(st.lists(st.sampled_from("TN"), min_size=n - 2, max_size=n - 2).filter(
        lambda x: "T" in x))
    rows = {frozenset((HAND, "main")): ("N", *inner, "N")}
    for k in range(draw(st.integers(1, 3))):
        body = draw(st.lists(SYM, min_size=n - 1, max_size=n - 1))
        rows[frozenset(("main", f"o{k}"))] = (*body, draw(st.sampled_from("TNA")))
    return rows


@given(templates())
def test_the_normal_form_is_idempotent_and_the_relation_reflexive(rows):
    nf = normal_form(rows)
    assert normal_form(nf) == nf
    assert same_rows(rows, rows) and same_rows(rows, nf)


@given(templates())
def test_splitting_a_release_from_the_last_object_change_keeps_the_template(rows):
    """Where the hand lets go in the same keyframe as an object row changes (a definite
    change: ``*`` may be none), the execution
    that lets go one keyframe later (the object rows change first) is the same template."""
    pairs = sorted(rows, key=sorted)
    hand = [HAND in p for p in pairs]
    cols = [tuple(rows[p][k] for p in pairs) for k in range(len(rows[pairs[0]]))]
    for k in range(len(cols) - 1):
        a, b = cols[k], cols[k + 1]
        released = all((x, y) in (("T", "N"), ("N", "N"), ("T", "T"))
                       for x, y, h in zip(a, b, hand) if h) and any(
            (x, y) == ("T", "N") for x, y, h in zip(a, b, hand) if h)
        moved = any(x != y and "*" not in (x, y) for x, y, h in zip(a, b, hand) if not h)
        if released and moved:
            mid = tuple(x if h else y for x, y, h in zip(a, b, hand))
            split = cols[:k + 1] + [mid] + cols[k + 1:]
            other = {p: tuple(c[i] for c in split) for i, p in enumerate(pairs)}
            assert same_rows(rows, other)


def test_uncover_push_never_applies_with_a_primary(ontology, episodes):
    """Its structure-1 main and same_support(main, primary) leave primary empty wherever it
    applies, so its main-primary row cannot be observed (docs/learning.md, "Limits")."""
    from secplan.sec.engine import try_action
    from secplan.sec.generate import suite
    from secplan.sec.learn.traces import graph, state_of
    from secplan.sec.scene import scene_from_dict
    from secplan.sec.state import Analysis

    states = []
    for name, g in suite(150, 3028):
        s = scene_from_dict(g.scene, source=name)
        states.append((s.world, s.state, Analysis(s.state, s.world.supports)))
    states += [state_of(graph(att["frames"][0], ep["supports"], ep.get("kinds", {})))
               for ep in episodes for att in ep["attempts"]]
    a = ontology.get("uncover_push")
    applies = with_primary = 0
    for world, state, an in states:
        for i in range(world.n):
            out = try_action(a, world, state, an, {"main": i}, simulate=False, explain=False)
            applies += out.ok
            with_primary += bool(out.ok and out.binding and out.binding.get("primary"))
    assert applies >= 20 and with_primary == 0, (applies, with_primary)
