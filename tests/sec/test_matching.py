"""SEC-template matching and action recognition (sec/matching.py)."""

from __future__ import annotations

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.sec.matching import keyframe, match, prefix_ok, recognize, relation
from secplan.sec.ontology import HAND

from secplan.errors import InputError


def frames_of_template(action, repeat=None):
    """Observed keyframes that are the template's columns, one object per role."""
    roles = {r: [r] for r in action.roles}
    out = []
    for k in range(action.keyframes):
        for _ in range((repeat or {}).get(k, 1)):
            G = nx.Graph()
            for row in action.rows:
                for x in (row.a, row.b):
                    if x != HAND and x not in G:
                        G.add_node(x)
            for row in action.rows:
                sym = row.symbols[k]
                if sym == "*":
                    sym = row.symbols[-1]  # any concrete value is allowed
                if sym == "A":
                    G.nodes[row.a]["present"] = False
            for row in action.rows:
                sym = row.symbols[k] if row.symbols[k] != "*" else row.symbols[-1]
                if sym == "T":
                    G.add_edge(row.a, row.b, relation="T")
            out.append(G)
    return out, roles


def test_every_action_matches_its_own_template(ontology):
    for action in ontology:
        frames, roles = frames_of_template(action)
        m = match(frames, action, roles)
        assert m.ok, (action.id, m.reason)
        assert m.skipped == 0 and m.between == 0


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_stuttering_observations_still_match(ontology, data):
    action = data.draw(st.sampled_from(list(ontology)))
    repeat = {k: data.draw(st.integers(1, 3)) for k in range(action.keyframes)}
    frames, roles = frames_of_template(action, repeat)
    assert match(frames, action, roles).ok


def test_reversed_template_does_not_match(ontology):
    for action in ontology:
        frames, roles = frames_of_template(action)
        if frames[0].edges == frames[-1].edges and all(
                frames[0].nodes[n] == frames[-1].nodes[n] for n in frames[0]):
            continue  # no net change: reversed is itself
        m = match(frames[::-1], action, roles)
        assert not m.ok, action.id
        assert m.keyframe is not None and m.reason


def test_missing_event_is_named(ontology):
    put = ontology.get("put_on_top")
    frames, roles = frames_of_template(put)
    del frames[2]  # the lift: main-primary T -> N never seen on its own
    m = match(frames, put, roles, labels=["k0", "grasp", "place", "release"])
    assert not m.ok
    assert m.reason.startswith("place:") and "main-secondary" in m.reason
    assert match(frames, put, roles, max_skipped=1).ok


def test_prefix_ok_accepts_a_partial_execution(ontology):
    put = ontology.get("put_on_top")
    frames, roles = frames_of_template(put)
    assert prefix_ok(frames[:3], put, roles).ok
    assert not match(frames[:3], put, roles).ok  # effect not reached yet
    assert "effect is not reached" in match(frames[:3], put, roles).reason


def test_hand_without_node_touches_nothing():
    G = keyframe(["table", "cup"], [("table", "cup")], supports=["table"])
    assert relation(G, HAND, "cup") == "N"
    assert relation(G, "cup", "ghost") == "A"
    assert relation(G, "table", "cup") == "T"


def test_bad_input_is_named(ontology):
    with pytest.raises(InputError, match="sec"):
        match([], ontology.get("push"), {"main": ["x"]})
    with pytest.raises(InputError, match=r"sec\[0\]"):
        match(["nope"], ontology.get("push"), {"main": ["x"]})
    with pytest.raises(InputError, match="touching pair"):
        keyframe(["a"], [("a", "b")])


def _pick_and_place_sec():
    objs = ["table", "cup", "box"]
    k = [keyframe(objs, [("table", "cup"), ("table", "box")], supports=["table"])]
    for touching in ([("table", "cup"), ("hand", "cup")], [("hand", "cup")],
                     [("hand", "cup"), ("cup", "box")]):
        k.append(keyframe(objs + ["hand"], touching + [("table", "box")], supports=["table"]))
    k.append(keyframe(objs, [("table", "box"), ("cup", "box")], supports=["table"]))
    return k


def test_recognition_ranks_pick_and_place_first(ontology):
    ranked = recognize(_pick_and_place_sec(), ontology)
    assert ranked[0].label == "put_on_top(cup, box)"
    assert ranked[0].binding["primary"] == ["table"]
    assert all(c.action.id != "punch" for c in ranked)  # the hand never touched the box


def test_recognition_reports_equal_templates_as_ties(ontology):
    objs = ["table", "cup"]
    sec = [keyframe(objs, [("table", "cup")], supports=["table"]),
           keyframe(objs + ["hand"], [("table", "cup"), ("hand", "cup")], supports=["table"]),
           keyframe(objs, [("table", "cup")], supports=["table"])]
    ranked = recognize(sec, ontology)
    ids = {c.action.id for c in ranked}
    assert {"punch", "push", "grasp"} <= ids
    assert "push" in ranked[0].ties


def test_executions_match_their_own_templates(ontology):
    """Every action executed on the kinematic cell yields an SEC its template matches (the
    loop relies on this)."""
    from secplan.robot.recognition import record_execution

    failing = []
    for action in ontology:
        frames, roles = record_execution(action)
        if not match(frames, action, roles).ok:
            failing.append(action.id)
    assert failing == []


def test_recognition_of_executions_up_to_equal_templates(ontology):
    from secplan.robot.recognition import record_execution

    for aid in ("put_on_top", "cut", "pour", "push_together", "take_down", "fill"):
        frames, _roles = record_execution(ontology.get(aid))
        assert recognize(frames, ontology)[0].action.id == aid
