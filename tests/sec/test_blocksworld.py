"""Blocksworld as SEC scenes: the IPC converter round-trips, the random states are uniform."""

from __future__ import annotations

import itertools
import random
from collections import Counter
from pathlib import Path

import pytest
from secplan.errors import InputError
from secplan.sec.blocksworld import (
    TABLE,
    count_states,
    parse_problem,
    problem_scene,
    random_problem,
    random_state,
    read_problem,
    scene_yaml,
    state_from_index,
)
from secplan.sec.goal import RelationGoal, resolve_goal
from secplan.sec.ontology import load_ontology
from secplan.sec.scene import load_scene, scene_from_dict

ROOT = Path(__file__).resolve().parents[2]
IPC = ROOT / "benchmarks" / "data" / "ipc-blocks"
NAMES = [f"probBLOCKS-{n}-{k}" for n, ks in
         [(4, "012"), (5, "012"), (6, "012"), (7, "012"), (8, "012"), (9, "012"), (10, "012"),
          (11, "012"), (12, "01"), (13, "01"), (14, "01"), (15, "01"), (16, "12"), (17, "0")]
         for k in ks]
ONTO = load_ontology()


def brute_force_states(blocks: list[str]) -> set[tuple]:
    """Every Blocksworld state, enumerated independently of the sampler: each block on the
    table or on another block, no two blocks on one, no cycles."""
    out = set()
    for below in itertools.product([TABLE, *blocks], repeat=len(blocks)):
        on = dict(zip(blocks, below))
        taken = [y for y in below if y != TABLE]
        if any(x == y for x, y in on.items()) or len(taken) != len(set(taken)):
            continue
        ok = True
        for b in blocks:  # every chain reaches the table
            y, steps = on[b], 0
            while y != TABLE and steps <= len(blocks):
                y, steps = on[y], steps + 1
            ok &= y == TABLE
        if ok:
            out.add(tuple(sorted(on.items())))
    return out


def test_the_counts_are_the_known_numbers_of_states():
    assert [count_states(n) for n in range(8)] == [1, 1, 3, 13, 73, 501, 4051, 37633]
    for n in range(1, 6):
        assert count_states(n) == len(brute_force_states([f"b{i}" for i in range(n)]))


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_index_to_state_is_a_bijection_onto_every_state(n):
    blocks = [f"b{i}" for i in range(n)]
    got = [tuple(sorted(state_from_index(blocks, i).items())) for i in range(count_states(n))]
    assert len(set(got)) == len(got)
    assert set(got) == brute_force_states(blocks)


@pytest.mark.parametrize("n,states", [(3, 13), (4, 73)])
def test_the_sampler_is_uniform(n, states):
    """Chi-square against the uniform distribution over all states (fixed seed, so the test
    is deterministic; the threshold is the 0.1 % critical value)."""
    blocks = [f"b{i}" for i in range(n)]
    per_state = 300
    rng = random.Random(12345)
    seen = Counter(tuple(sorted(random_state(rng, blocks).items()))
                   for _ in range(states * per_state))
    assert len(seen) == states
    chi2 = sum((c - per_state) ** 2 / per_state for c in seen.values())
    critical = {12: 32.9, 72: 116.3}[states - 1]
    assert chi2 < critical, chi2


def test_random_problems_are_deterministic_by_seed():
    assert random_problem(random.Random(5), 12, 3) == random_problem(random.Random(5), 12, 3)
    assert len({str(random_problem(random.Random(s), 12)) for s in range(10)}) == 10


@pytest.mark.parametrize("blocks,clutter", [(10, 0), (20, 4), (40, 10)])
def test_random_problems_load_with_a_complete_goal(blocks, clutter):
    scene, goal = random_problem(random.Random(blocks), blocks, clutter)
    s = scene_from_dict(scene)
    assert len(s.names) == 1 + blocks + clutter
    literals = [lit.strip() for lit in goal.split("),")]
    assert len(literals) == blocks  # every block once: on another block or on the table
    assert isinstance(resolve_goal(s, goal, ONTO), RelationGoal)
    rel = s.relations()["on"]
    assert all(x.startswith("b") or x.startswith(("cup", "plate", "cutting_board")) for x, _ in rel)


def test_the_committed_data_is_the_35_problems_with_domain_and_readme():
    assert sorted(p.stem for p in IPC.glob("probBLOCKS-*.pddl")) == sorted(NAMES)
    assert sorted(p.stem for p in IPC.glob("probBLOCKS-*.yaml")) == sorted(NAMES)
    assert (IPC / "domain.pddl").exists() and (IPC / "README.md").exists()


@pytest.mark.parametrize("name", NAMES)
def test_the_converter_round_trips_each_ipc_problem(name):
    problem = read_problem(IPC / f"{name}.pddl")
    committed = [ln for ln in (IPC / f"{name}.yaml").read_text().splitlines()
                 if not ln.startswith("#")]
    assert scene_yaml(problem_scene(problem, name)).splitlines() == committed, \
        "the committed scene differs from a fresh conversion"
    scene = load_scene(IPC / f"{name}.yaml")
    assert scene.names == [TABLE, *problem.blocks]
    on = {tuple(p) for p in scene.relations()["on"]}
    assert on == set(problem.on.items())  # the initial state is the PDDL :init
    goal = resolve_goal(scene, scene.goal, ONTO)
    assert isinstance(goal, RelationGoal)
    assert {(r.name, r.args, r.positive) for r in goal.relations} == \
        {("on", (x, y), True) for x, y in problem.goal}


GOOD = """(define (problem P) (:domain BLOCKS) (:objects A B)
(:INIT (CLEAR A) (ON A B) (ONTABLE B) (HANDEMPTY)) (:goal (AND (ON B A))))"""


def test_a_good_problem_parses():
    p = parse_problem(GOOD)
    assert p.on == {"a": "b", "b": TABLE} and p.goal == (("b", "a"),)


@pytest.mark.parametrize("text,words", [
    (GOOD.replace("(HANDEMPTY)", ""), ":init: HANDEMPTY missing"),
    (GOOD.replace("(CLEAR A)", "(CLEAR A) (CLEAR B)"), "CLEAR b is given but a rests on it"),
    (GOOD.replace("(ONTABLE B)", "(ON B A)"), "cycle"),
    (GOOD.replace("(ONTABLE B)", ""), "b rests on nothing"),
    (GOOD.replace("(ON B A)", "(HOLDING B)"), ":goal: unexpected HOLDING"),
    (GOOD.replace("(ON B A)", "(ON B C)"), ":goal: c is not in :objects"),
    (GOOD.replace("A B)", "A B - block)"), ":objects:"),
    (GOOD[:-1], "unbalanced '('"),
    (GOOD.replace("BLOCKS", "GRIPPER"), ":domain: expected BLOCKS"),
])
def test_bad_problems_are_one_line_errors_naming_file_and_section(text, words):
    with pytest.raises(InputError) as e:
        parse_problem(text, "p.pddl")
    msg = str(e.value)
    assert msg.startswith("p.pddl") and words in msg and "\n" not in msg


def test_an_unreadable_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="missing.pddl: no such file"):
        read_problem(tmp_path / "missing.pddl")
