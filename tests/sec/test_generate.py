"""The problem generator: deterministic, valid scenes, the promised families and sizes."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.sec.generate import FAMILIES, generate_problem, suite
from secplan.sec.goal import parse_goal
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict

ONTO = load_ontology()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(5, 16), family=st.sampled_from(FAMILIES))
def test_every_generated_scene_loads_and_its_goal_parses(seed, n, family):
    g = generate_problem(seed, n, family)
    scene = scene_from_dict(g.scene)
    assert 3 <= len(scene.names) <= 16
    parse_goal(g.goal, ONTO, scene.names)


def test_same_seed_same_problem_and_different_seeds_differ():
    assert generate_problem(3, 10, "tower") == generate_problem(3, 10, "tower")
    assert len({str(generate_problem(s, 10, "tower")) for s in range(10)}) > 1


def test_object_count_is_what_was_asked_for_unbounded_families():
    for n in (3, 9, 16):
        g = generate_problem(1, n, "tower")
        assert len(scene_from_dict(g.scene).names) == n


@pytest.mark.parametrize("family,expect", [("tower", "solved"), ("container", "solved"),
                                           ("board", "solved"), ("unsolvable", "unsolvable")])
def test_families_are_solvable_or_not_as_advertised(family, expect):
    from secplan.sec.knowledge import load_knowledge

    for seed in range(3):
        g = generate_problem(seed, 6, family)
        kn = load_knowledge(ontology=ONTO) if g.knowledge else None
        r = plan(scene_from_dict(g.scene), g.goal, ONTO, knowledge=kn, max_depth=30)
        assert r.status == expect, (family, seed, g.goal)


def test_suite_cycles_families_and_rejects_bad_sizes():
    names = [name for name, _ in suite(10, 0)]
    assert {n.split("-")[1] for n in names} == set(FAMILIES)
    with pytest.raises(ValueError, match="n_objects"):
        generate_problem(0, 17)
    with pytest.raises(ValueError, match="family"):
        generate_problem(0, 5, "pyramid")
