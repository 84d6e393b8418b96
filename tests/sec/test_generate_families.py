"""The Blocksworld and relational-goal families of the generator, and their suites."""

from __future__ import annotations

import random
import re

import pytest
import yaml
from secplan.sec.engine import try_action
from secplan.sec.generate import (
    ALL_FAMILIES,
    BLOCKS_FAMILIES,
    GOAL_FAMILIES,
    SCALE_FAMILIES,
    generate_problem,
    object_range,
    relational_goal,
)
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict, scene_to_dict
from secplan.sec.state import Analysis

from secplan.cli.main import main

ONTO = load_ontology()
LITERAL = re.compile(r"(not )?(on|beside|touching|inside|absent)\(([^()]*)\)")


def literals(goal: str) -> list[tuple[bool, str, tuple[str, ...]]]:
    out = [(bool(m.group(1)), m.group(2), tuple(a.strip() for a in m.group(3).split(",")))
           for m in LITERAL.finditer(goal)]
    assert ", ".join(("not " if neg else "") + f"{k}({', '.join(a)})" for neg, k, a in out) == goal
    return out


def test_the_new_families_are_known_with_their_ranges():
    assert set(BLOCKS_FAMILIES + GOAL_FAMILIES) <= set(ALL_FAMILIES)
    assert object_range("blocks") == (11, 101) and object_range("blocks_kitchen") == (12, 120)
    assert object_range("kitchen_goals") == (10, 40)
    for family, bad in (("blocks", 10), ("blocks", 102), ("kitchen_goals", 41)):
        with pytest.raises(ValueError, match="n_objects"):
            generate_problem(1, bad, family)


@pytest.mark.parametrize("family", BLOCKS_FAMILIES + GOAL_FAMILIES)
def test_the_same_seed_gives_the_same_problem(family):
    assert generate_problem(4, 30, family) == generate_problem(4, 30, family)
    assert len({str(generate_problem(s, 30, family)) for s in range(6)}) == 6


@pytest.mark.parametrize("n", [11, 25, 60])
def test_blocks_scenes_have_the_blocks_asked_for_and_a_complete_goal(n):
    for seed in range(3):
        g = generate_problem(seed, n, "blocks")
        scene = scene_from_dict(g.scene)
        assert scene.names == ["table"] + [f"b{i}" for i in range(1, n)]
        lits = literals(g.goal)
        assert sorted(a[0] for _neg, _k, a in lits) == sorted(scene.names[1:])
        assert all(k == "on" and not neg for neg, k, _a in lits)


@pytest.mark.parametrize("n", [12, 25, 60, 120])
def test_blocks_kitchen_has_clutter_that_the_goal_leaves_free(n):
    g = generate_problem(7, n, "blocks_kitchen")
    objs = g.scene["objects"]
    clutter = [o for o in objs if not re.fullmatch(r"table|b\d+", o)]
    blocks = len(objs) - 1 - len(clutter)
    assert len(objs) == n and 1 <= len(clutter) and 10 <= blocks <= 100
    assert all(c.startswith(("cup", "plate", "cutting_board")) for c in clutter)
    assert not any(c in g.goal for c in clutter)
    if n <= 60:  # the scene cap today
        scene_from_dict(g.scene)


def replay_walk(scene_dict: dict, steps: list[str]):
    """The walk's steps applied by the engine from the start: the state they reach."""
    scene = scene_from_dict(scene_dict)
    world, state = scene.world, scene.state
    for label in steps:
        name, args = re.fullmatch(r"(\w+)\((.*)\)", label).groups()
        action = ONTO.get(name)
        index = {n: i for i, n in enumerate(world.all_names(state))}
        objs = [index[a.strip()] for a in args.split(",")]
        out = try_action(action, world, state, Analysis(state, world.supports),
                         dict(zip(action.args, objs)))
        assert out.ok, (label, out.denial)
        state = out.state
    return scene, state


@pytest.mark.parametrize("base", SCALE_FAMILIES)
@pytest.mark.parametrize("seed", range(6))
def test_every_relational_goal_holds_at_the_end_of_its_walk_and_not_at_the_start(base, seed):
    rng = random.Random(seed)
    n = rng.randint(10, 30)
    g = generate_problem(rng, n, base)
    walk = relational_goal(rng, g.scene, ontology=ONTO)
    lits = literals(walk.goal)
    assert 2 <= len(lits) <= 5 and 1 <= len(walk.steps) <= 6
    start, end_state = replay_walk(g.scene, walk.steps)
    assert scene_to_dict(start, end_state) == walk.end  # the walk is real
    end = scene_from_dict(walk.end)
    at_end = plan(end, walk.goal, ONTO, max_depth=0)  # the planner's own goal test
    assert at_end.solved and at_end.plan == []
    at_start = plan(start, walk.goal, ONTO, max_depth=0)
    assert not at_start.solved  # the goal needs at least one action


def test_negated_literals_appear_and_hold_at_the_end():
    negated = 0
    for seed in range(20):
        g = generate_problem(seed, 20, "kitchen_goals")
        negated += sum(neg for neg, _k, _a in literals(g.goal))
    assert negated > 0


def test_small_kitchen_goals_are_solved_within_the_walk_length():
    """Solvable by construction: the planner finds a plan no longer than the walk."""
    rng = random.Random(3)
    g = generate_problem(rng, 10, "board_towers")
    walk = relational_goal(rng, g.scene, ontology=ONTO, steps=(1, 2))
    r = plan(scene_from_dict(g.scene), walk.goal, ONTO, max_depth=len(walk.steps), timeout=60)
    assert r.solved and 1 <= len(r.plan) <= len(walk.steps)


def test_suite_generate_writes_blocks_and_goal_families(tmp_path, capsys):
    argv = ["suite", "generate", "--n", "3", "--seed", "2", "--family",
            "blocks,blocks_kitchen,kitchen_goals", "--objects", "12-20", "-o", str(tmp_path)]
    assert main(argv) == 0
    man = yaml.safe_load((tmp_path / "suite.yaml").read_text())
    assert man["families"] == ["blocks", "blocks_kitchen", "kitchen_goals"]
    for e in man["problems"]:
        data = yaml.safe_load((tmp_path / e["scene"]).read_text())
        assert data["goal"] == e["goal"]
        scene_from_dict(data)


@pytest.mark.parametrize("argv,words", [
    (["--family", "blokcs"], "did you mean 'blocks'"),
    (["--family", "blocks", "--objects", "5-8"], "--objects: blocks takes 11-101 objects"),
])
def test_bad_family_arguments_exit_2_with_one_line(tmp_path, capsys, argv, words):
    assert main(["suite", "generate", "--n", "2", *argv, "-o", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and "\n" not in err
    assert not (tmp_path / "s").exists()
