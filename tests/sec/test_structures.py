"""Levels, on/beside and the three structures of thesis Fig. 3.9."""

from __future__ import annotations

import networkx as nx
import pytest
from hypothesis import given, settings
from sec_strategies import scenes  # type: ignore[import-not-found]
from secplan.sec.scene import scene_from_dict
from secplan.sec.sem import changed_relations, levels, rests_on, sem_matrix, subgraphs
from secplan.sec.state import Analysis, bits


def test_fig_3_9_examples():
    G = nx.Graph()
    G.add_node("table", support=True)
    for n in ("plate", "cup", "apple", "lone"):
        G.add_node(n)
    G.add_edges_from([("table", "plate"), ("table", "cup"), ("plate", "cup"),
                      ("plate", "apple"), ("table", "lone")])
    assert [s["structure"] for s in subgraphs(G, "lone")] == [1]     # (a) plate on a table
    assert [s["structure"] for s in subgraphs(G, "cup")] == [2]      # (b) next to a cup
    assert [s["structure"] for s in subgraphs(G, "plate")] == [2, 3]  # (b) and (c) apple on top
    assert [s["structure"] for s in subgraphs(G, "apple")] == [1]    # the apple rests on plate
    assert rests_on(G, "apple") == ["plate"]
    assert levels(G) == {"table": 0, "plate": 1, "cup": 1, "apple": 2, "lone": 1}


def test_board_scene_decomposes_as_in_the_thesis(example):
    G = example("board_onto_plate").graph()
    parts = subgraphs(G, "cutting_board")
    assert [(p["structure"], p["other"]) for p in parts] == [(3, "green_apple"), (3, "red_apple")]
    assert sem_matrix(G)[3] == ["T", "T", "T", 3, "N"]


def test_changed_relations_between_keyframes(example):
    s = example("board_onto_plate")
    G0 = s.graph()
    G1 = G0.copy()
    G1.remove_edge("red_apple", "cutting_board")
    G1.add_edge("red_apple", "table")
    assert changed_relations(G0, G1) == [("cutting_board", "red_apple", "T", "N"),
                                         ("red_apple", "table", "N", "T")]


def test_structures_of_supports_are_rejected(example):
    from secplan.errors import InputError

    with pytest.raises(InputError, match="support"):
        subgraphs(example("board_onto_plate").graph(), "table")


@settings(max_examples=150, deadline=None)
@given(scenes(max_objects=8))
def test_level_invariants(data):
    s = scene_from_dict(data)
    an = Analysis(s.state, s.world.supports)
    for i in bits(an.present):
        if s.world.is_support(i):
            assert an.level[i] == 0
            continue
        assert an.level[i] >= 1
        below = an.rests_on(i)
        assert below, "every object rests on something"
        for j in bits(below):
            assert an.level[j] == an.level[i] - 1
        for j in bits(s.state.adj[i]):
            assert abs(an.level[j] - an.level[i]) <= 1  # touching objects are adjacent levels
        st = an.structures(i, s.world.supports)
        assert st in (1, 2, 4, 6)  # 1 alone, or any mix of 2 and 3
        assert bool(st & 4) == bool(an.on_top(i))


@settings(max_examples=60, deadline=None)
@given(scenes(max_objects=6))
def test_graph_round_trip(data):
    from secplan.sec.sem import from_graph

    s = scene_from_dict(data)
    world, state = from_graph(s.graph())
    assert state == s.state and world.names == s.world.names


def test_esec_pose_vectors_ride_on_the_edges(write):
    from secplan.sec.scene import load_scene

    s = load_scene(write("s.yaml", """
objects: [table, cup, box]
supports: [table]
relations: ["cup on table", "box on table", "cup beside box"]
esec:
  - {a: cup, b: box, relation: T, blocked: [{direction: [1.0, 0.0, 0.0], half_angle_deg: 90.0}],
     free: [0.0, 0.0, 1.0]}
  - {a: cup, b: table, relation: T, blocked: [{direction: [0.0, 0.0, -1.0], half_angle_deg: 90.0}]}
"""))
    G = s.graph()
    assert G.edges["cup", "box"]["esec"][("cup", "box")]["free"] == [0.0, 0.0, 1.0]
    assert G.graph["esec"][("cup", "table")]["blocked"][0]["direction"] == [0.0, 0.0, -1.0]
