"""The problem generator: deterministic, valid scenes, the promised families and sizes."""

from __future__ import annotations

import hashlib
import json
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.sec.generate import (
    FAMILIES,
    MAX_BLOCKERS,
    SCALE_FAMILIES,
    SCALE_MAX_OBJECTS,
    SCALE_MIN_OBJECTS,
    expected_length,
    generate_problem,
    object_range,
    suite,
    tray_towers,
)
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


# ------------------------------------------------------------------ old families unchanged
#
# Digests of what the generator produced before the scale families were added (computed with
# the code of commit 24d58f4, `git show 24d58f4:sec/generate.py`): cross-check suites are
# regenerated from their seeds, so these must never change.

def _digest(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:16]


OLD_PROBLEMS = [
    (0, 3, "tower", "93f0243aa8de6429"), (1, 9, "tower", "9ff17b1f66147e55"),
    (7, 16, "tower", "c4e038e482ecdf34"), (2, 5, "clutter", "53158144adcac708"),
    (11, 16, "clutter", "9fa1c296f349c2b3"), (3, 6, "container", "16321acf6a7d5c80"),
    (5, 14, "container", "6ff56c5459dd795c"), (4, 7, "board", "580340a99c7889ab"),
    (8, 12, "board", "0c7eb3b39ee575dc"), (6, 5, "unsolvable", "3aa7808023a3adc6"),
    (9, 10, "unsolvable", "218a9ead528553c8"), (12, 8, None, "9335b9c3f244ea18"),
    (13, 15, None, "c2301456a44604d3"),
]


@pytest.mark.parametrize("seed,n,family,digest", OLD_PROBLEMS)
def test_old_families_give_the_problems_they_always_gave(seed, n, family, digest):
    assert _digest(list(generate_problem(seed, n, family))) == digest


@pytest.mark.parametrize("n,seed,max_objects,digest", [(25, 1, 16, "e6c54bb5c67ba8fc"),
                                                       (40, 3, 9, "031d2e8646139abc")])
def test_old_suites_are_unchanged(n, seed, max_objects, digest):
    assert _digest([[k, list(g)] for k, g in suite(n, seed, max_objects)]) == digest
    explicit = suite(n, seed, families=FAMILIES, objects=(3, max_objects))
    assert _digest([[k, list(g)] for k, g in explicit]) == digest


# ------------------------------------------------------------------ scale families

def _above(scene, name: str) -> set[str]:
    """Everything stacked on ``name`` in a loaded scene (its derived on-relations)."""
    on = scene.relations()["on"]
    out, todo = set(), [name]
    while todo:
        x = todo.pop()
        for a, b in on:
            if b == x and a not in out:
                out.add(a)
                todo.append(a)
    return out


def _bound_from_loaded_scene(scene, goal) -> int:
    """The analytic optimum of docs/generators.md computed from the loaded scene's levels
    (independently of the generator's own ``expected_length``)."""
    args = list(goal.args.values())
    if goal.action.id.startswith("uncover"):
        rel = scene.relations()
        beside = {x for pair in rel["beside"] for x in pair}
        extra = args[0] in beside
        if goal.action.id == "uncover_push":  # a push keeps main on a support (same_support)
            supports = {scene.names[i] for i in range(len(scene.names))
                        if scene.world.is_support(i)}
            extra = extra or any(x == args[0] and y not in supports for x, y in rel["on"])
        return len(_above(scene, args[0])) + extra + 1
    return len(set().union(*(_above(scene, a) for a in args))) + 1


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS),
       family=st.sampled_from(SCALE_FAMILIES))
def test_scale_scenes_load_with_the_asked_size_and_a_goal_that_parses(seed, n, family):
    g = generate_problem(seed, n, family)
    scene = scene_from_dict(g.scene)
    assert len(scene.names) == n  # hidden contents included, as n_objects counts them
    assert g.scene["name"] == f"{family}-{n}" and not g.knowledge
    goal = parse_goal(g.goal, ONTO, scene.names)
    length = expected_length(g.scene, g.goal)
    assert length == _bound_from_loaded_scene(scene, goal)
    assert 2 <= length <= MAX_BLOCKERS + 1
    if n >= 16:  # room for the full budget: plans of 5-15 actions
        assert 5 <= length <= 15


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS),
       family=st.sampled_from(SCALE_FAMILIES))
def test_scale_families_are_deterministic_per_seed(seed, n, family):
    g = generate_problem(seed, n, family)
    assert generate_problem(seed, n, family) == g
    assert generate_problem(random.Random(seed), n, family) == g


def test_scale_families_vary_with_the_seed():
    for family in SCALE_FAMILIES:
        assert len({str(generate_problem(s, 25, family)) for s in range(10)}) > 5, family


def test_object_ranges_old_and_scale():
    assert generate_problem(0, 40, "nested") and generate_problem(0, 10, "mixed")
    for family, n in [("nested", 9), ("board_towers", 41), ("tower", 17), (None, 17)]:
        with pytest.raises(ValueError, match="n_objects"):
            generate_problem(0, n, family)
    assert object_range("board") == (5, 16) and object_range("mixed") == (10, 40)
    with pytest.raises(ValueError, match="family"):
        object_range("pyramid")


def test_suite_cycles_the_given_families_within_the_object_range():
    out = suite(24, 7, families=("nested", "tray_towers", "tower"), objects=(12, 30))
    fams = [name.split("-")[1] for name, _ in out]
    assert fams == ["nested", "tray_towers", "tower"] * 8
    for (name, g), family in zip(out, fams):
        n = len(scene_from_dict(g.scene).names)
        assert 12 <= n <= (16 if family == "tower" else 30), name  # clipped to tower's 3..16
    assert suite(24, 7, families=("nested", "tray_towers", "tower"), objects=(12, 30)) == out
    with pytest.raises(ValueError, match="objects: tower takes 3..16"):
        suite(3, 0, families=("tower",), objects=(20, 40))
    with pytest.raises(ValueError, match="objects: empty range"):
        suite(3, 0, families=("nested",), objects=(30, 20))


# ------------------------------------------------------------------ tray_towers

@settings(max_examples=40, deadline=None)
@given(towers=st.integers(0, 5), height=st.integers(0, 5), cups=st.integers(0, 15))
def test_tray_towers_size_order_and_relations(towers, height, cups):
    data = tray_towers(towers, height, cups)
    scene = scene_from_dict(data)
    names = scene.names
    assert len(names) == 3 + towers * height + cups
    on = {a: b for a, b in scene.relations()["on"]}
    assert on["tray"] == "table" and on["plate"] == "table"
    for t in range(towers):  # ids follow tower by tower, bottom first
        for h in range(height):
            i = 3 + t * height + h
            assert on[names[i]] == ("tray" if h == 0 else names[i - 1])
    cup_ids = range(3 + towers * height, len(names))
    assert all(on[names[i]] == "table" for i in cup_ids)
    beside = {tuple(sorted(p)) for p in scene.relations()["beside"]}
    assert beside == {tuple(sorted((names[i], names[i - 1]))) for i in cup_ids
                      if (i - 3 - towers * height) % 2}
    assert expected_length(data, "put_on_top(tray, plate)") == towers * height + 1


def test_tray_towers_issue_sizes():
    for (t, h, c), n in [((3, 3, 8), 20), ((4, 3, 12), 27), ((5, 4, 15), 38)]:
        assert len(scene_from_dict(tray_towers(t, h, c)).names) == n
    with pytest.raises(ValueError, match="height"):
        tray_towers(2, -1, 0)


@pytest.mark.parametrize("towers,height,cups", [(0, 0, 3), (1, 2, 2), (2, 2, 2), (2, 2, 4),
                                                (1, 5, 3)])
def test_tray_towers_optimal_length_is_blocks_plus_one(towers, height, cups):
    r = plan(scene_from_dict(tray_towers(towers, height, cups)), "put_on_top(tray, plate)", ONTO,
             max_depth=20)
    assert r.status == "solved"
    assert len(r.plan) == towers * height + 1
    mains = [s.args["main"] for s in r.plan]
    blocks = [f"block{t}_{h}" for t in range(towers) for h in range(height)]
    assert sorted(mains[:-1]) == sorted(blocks) and mains[-1] == "tray"  # each block once


def _small(family: str, want, n: int = 10, seeds: int = 400):
    """The first small problem of ``family`` whose (goal, scene) satisfy ``want``."""
    for seed in range(seeds):
        g = generate_problem(seed, n, family)
        if want(g) and expected_length(g.scene, g.goal) <= 7:
            return g
    raise AssertionError(f"no {family} problem of {n} objects fits")


def _beside(g, other_is_box: bool) -> bool:
    cup = g.goal[g.goal.index("(") + 1:-1]
    return any(r.startswith(f"{cup} beside ") and (r.endswith(" box") == other_is_box)
               for r in g.scene["relations"])


SMALL_CASES = {
    "tray_towers": lambda g: True,
    "board_towers": lambda g: any(" on plate" in r or " on mat" in r for r in g.scene["relations"][2:]),
    "nested-uncover-table-neighbour": lambda g: g.goal.startswith("uncover") and _beside(g, False),
    "nested-uncover-beside-box": lambda g: g.goal.startswith("uncover") and _beside(g, True),
    "nested-uncover-alone": lambda g: g.goal.startswith("uncover") and " beside " not in str(g.scene),
    "nested-pour": lambda g: g.goal.startswith("pour"),
    "nested-box": lambda g: g.goal.startswith("put_on_top(box"),
    "nested-bowl": lambda g: g.goal.startswith("put_on_top(bowl"),
    "mixed": lambda g: True,
}


@pytest.mark.parametrize("case", sorted(SMALL_CASES))
def test_scale_families_exact_optimal_length_on_small_instances(case):
    family = case.split("-")[0]
    g = _small(family, SMALL_CASES[case])
    r = plan(scene_from_dict(g.scene), g.goal, ONTO, max_depth=20, timeout=60)
    assert r.status == "solved", (case, g)
    assert len(r.plan) == expected_length(g.scene, g.goal), (case, g, [s.label() for s in r.plan])


def test_every_family_has_one_generator():
    from secplan.sec import generate

    assert set(generate._GENERATORS) == set(generate.ALL_FAMILIES)


def test_an_uncover_push_from_the_tray_stays_within_the_budget():
    """The draw that found it (seed 1416, 21 objects, nested): a full pile on a cup on the tray
    with uncover_push needed one action more than the family's budget allows."""
    g = generate_problem(1416, 21, "nested")
    assert g.goal.startswith("uncover_push") and "cup0 on tray" in g.scene["relations"]
    assert expected_length(g.scene, g.goal) <= MAX_BLOCKERS + 1
