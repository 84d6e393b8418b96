"""The grounded encoding agrees with the engine: per ground action (applicability and
successor) on random walks through generated scenes, and on plans both ways."""

from __future__ import annotations

import itertools
import random
import re
import tempfile
from pathlib import Path

import pytest

from secplan.pddl import grounded as G
from secplan.pddl.compile import compile_problem
from secplan.pddl.crosscheck import _plan_to_pddl
from secplan.pddl.planners import run_planner
from secplan.pddl.validate import simulate_plan
from secplan.sec.engine import try_action
from secplan.sec.generate import generate_problem
from secplan.sec.knowledge import load_knowledge
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict
from secplan.sec.state import Analysis, bits

ONTO = load_ontology()
KN = load_knowledge(ontology=ONTO)


def _problem(seed: int, family: str, n: int):
    g = generate_problem(random.Random(seed), n, family)
    scene = scene_from_dict(g.scene)
    kn = KN if g.knowledge else None
    return scene, g.goal, kn, G.compile_grounded(scene, g.goal, ONTO, kn)


def _disagreements(prob: G.GroundedProblem, scene, kn, state) -> list[str]:
    world = scene.world
    facts = G.state_facts(prob._ctx, world, state)
    by_step: dict[tuple, list[G.GroundAction]] = {}
    for a in prob.actions:
        by_step.setdefault(a.step, []).append(a)
    an = Analysis(state, world.supports)
    names = world.all_names(state)
    out = []
    for step, insts in by_step.items():
        act = insts[0].action
        objs = [prob.names.scene(x) for x in step[1:1 + len(act.args)]]
        args = {r: names.index(o) for r, o in zip(act.args, objs)}
        res = try_action(act, world, state, an, args, kn)
        nexts = [prob.apply(facts, a) for a in insts if prob.applicable(facts, a)]
        nexts = [f for f in nexts if G.REFUSED not in f]
        if len(nexts) > 1:
            out.append(f"{step}: {len(nexts)} instances apply")
        if bool(nexts) != res.ok:
            out.append(f"{step}: engine {res.denial or 'applies'}, grounded {bool(nexts)}")
        elif res.ok and not insts[0].is_goal and nexts[0] != G.state_facts(prob._ctx, world, res.state):
            out.append(f"{step}: successors differ")
    return out


CASES = [(s, f, n) for s in range(2) for f, n in (("tower", 5), ("clutter", 5), ("container", 5),
                                                  ("board", 6), ("unsolvable", 4))]


@pytest.mark.parametrize("seed,family,n", CASES)
def test_every_ground_action_agrees_with_the_engine_on_a_random_walk(seed, family, n):
    scene, _goal, kn, prob = _problem(seed, family, n)
    rng = random.Random(seed)
    state, world = scene.state, scene.world
    for _ in range(4):
        assert _disagreements(prob, scene, kn, state) == []
        an = Analysis(state, world.supports)
        succ = []
        for act in ONTO.intermediate():
            for combo in itertools.permutations(range(len(state.adj)), len(act.args)):
                res = try_action(act, world, state, an, dict(zip(act.args, combo)), kn, explain=False)
                if res.ok:
                    succ.append(res.state)
        if not succ:
            break
        state = rng.choice(succ)


def test_a_relational_goal_agrees_with_the_engine():
    scene, _goal, kn, prob = _problem(0, "kitchen_goals", 10)
    assert _disagreements(prob, scene, kn, scene.state) == []


@pytest.mark.parametrize("seed,family,n", [(1, "tower", 4), (0, "container", 5), (1, "board", 6),
                                           (1, "unsolvable", 4)])
def test_fast_downward_on_the_grounded_files_matches_the_native_planner(seed, family, n):
    scene, goal, kn, prob = _problem(seed, family, n)
    res = plan(scene, goal, ONTO, knowledge=kn, max_depth=30, timeout=60)
    with tempfile.TemporaryDirectory() as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(prob.domain_pddl())
        p.write_text(prob.problem_pddl())
        r = run_planner("fast-downward-opt", d, p, timeout=120, search=prob.search("fast-downward-opt"))
    if res.status == "unsolvable":
        assert r.status == "unsolvable"
        return
    assert not prob.conditional  # so A* with LM-cut ran
    assert r.status == "solved" and len(r.plan) == len(res.plan)
    assert simulate_plan(scene, goal, ONTO, prob.steps(r.plan), kn).valid
    native = _plan_to_pddl(res, compile_problem(scene, goal, ONTO, kn), scene.state)
    assert prob.validate(native)[0]
    assert not prob.validate(native[1:])[0] or len(native) <= 1


def test_the_grounded_files_read_like_pddl():
    _scene, _goal, _kn, prob = _problem(0, "board", 6)
    dom = prob.domain_pddl()
    assert ":derived" not in dom
    assert max(len(line) for line in dom.splitlines()) <= G.WIDTH
    assert not re.search(r"-c\d+\b", dom)
    lines = dom.splitlines()
    heads = [k for k, line in enumerate(lines) if line.startswith("  (:action ")]
    assert len(heads) == len(prob.actions)
    assert all(lines[k - 1].startswith("  ; ") for k in heads)  # the action's ontology entry
    assert all(re.search(r"\(action \d+, ", "\n".join(lines[k - 3:k])) for k in heads)


def test_sequences_are_refused_with_a_reason():
    scene, _goal, _kn, _prob = _problem(0, "tower", 4)
    with pytest.raises(G.NotGroundable, match="stage sequences"):
        G.compile_grounded(scene, "on(block1, table); on(block2, table)", ONTO)


def test_crosscheck_falls_back_to_the_derived_files_with_the_reason():
    from secplan.pddl.crosscheck import Case, check_case
    from secplan.sec import yamlio

    data = yamlio.load_file("examples/board_onto_plate.yaml")
    goal = "on(red_apple, plate); put_on_top(green_apple, red_apple)"
    r = check_case(Case("seq", data, goal), ["fast-downward-opt"], timeout=120, encoding="grounded")
    assert r.encoding.startswith("derived (fallback: the grounded encoding covers single targets")
    assert r.verdict == "agree"


def test_crosscheck_on_the_grounded_files_agrees_on_a_thesis_scene():
    from secplan.pddl.crosscheck import Case, check_case
    from secplan.sec import yamlio

    data = yamlio.load_file("examples/board_onto_plate.yaml")
    r = check_case(Case("plate", data, data["goal"]), ["fast-downward-opt"], timeout=120,
                   encoding="grounded")
    assert r.encoding == "grounded" and r.verdict == "agree"
    assert r.native_on_pddl == "valid" and r.planners["fast-downward-opt"]["length"] == 3


def test_a_goal_with_negated_relations_is_a_conjunction_of_literals():
    scene, _goal, kn, _prob = _problem(0, "tower", 5)
    names = scene.world.names
    goal = f"not on({names[1]}, {names[0]}), not touching({names[1]}, {names[2]}), on({names[2]}, {names[0]})"
    prob = G.compile_grounded(scene, goal, ONTO, kn)
    assert all(len(part) == 1 for part in prob.goal)  # no disjunction: no axiom in FD's translation


#: a plank on two blocks, two cups on the plank side by side and a third beside them on one
#: block: objects resting on several objects, where checks over "what main rests on" cannot
#: be one literal and are deferred (conditional effects adding ``refused``)
TWO_SUPPORTS = {
    "name": "plank-on-two-blocks",
    "objects": ["table", "a", "b", "plank", "c", "d", "e"],
    "supports": ["table"],
    "relations": ["a on table", "b on table", "plank on a", "plank on b", "c on plank",
                  "d on plank", "c beside d", "e on table", "e beside a"],
    "goal": "on(c, e)",
}


def test_objects_on_two_supports_use_deferred_checks_that_agree_with_the_engine():
    scene = scene_from_dict(TWO_SUPPORTS)
    prob = G.compile_grounded(scene, TWO_SUPPORTS["goal"], ONTO)
    assert prob.conditional and prob.search("fast-downward-opt") == ["--search", "astar(hmax())"]
    rng = random.Random(3)
    state, world = scene.state, scene.world
    for _ in range(5):
        assert _disagreements(prob, scene, None, state) == []
        an = Analysis(state, world.supports)
        succ = [res.state for act in ONTO.intermediate()
                for combo in itertools.permutations(range(len(state.adj)), len(act.args))
                if (res := try_action(act, world, state, an, dict(zip(act.args, combo)),
                                      explain=False)).ok]
        if not succ:
            break
        state = rng.choice(succ)


def test_fast_downward_with_deferred_checks_matches_the_native_planner():
    scene = scene_from_dict(TWO_SUPPORTS)
    goal = TWO_SUPPORTS["goal"]
    prob = G.compile_grounded(scene, goal, ONTO)
    res = plan(scene, goal, ONTO, max_depth=30, timeout=60)
    with tempfile.TemporaryDirectory() as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(prob.domain_pddl())
        p.write_text(prob.problem_pddl())
        r = run_planner("fast-downward-opt", d, p, timeout=120, search=prob.search("fast-downward-opt"))
    assert res.solved and r.status == "solved" and len(r.plan) == len(res.plan)
    assert simulate_plan(scene, goal, ONTO, prob.steps(r.plan), None).valid


#: a bottle holding two things: pouring puts both on the bowl, which held nothing - the one
#: way a non-support comes to hold two objects after the start (``one_resident_limit``)
TWO_CONTENTS = {
    "name": "two-contents",
    "objects": ["table", "bowl", "bottle", "pasta", "rice"],
    "supports": ["table"],
    "relations": ["bowl on table", "bottle on table"],
    "contains": {"bottle": ["pasta", "rice"]},
    "goal": "on(pasta, table)",
}


def _residents_over_limit(prob: G.GroundedProblem, scene, state) -> list[str]:
    """Non-supports outside the one-resident limit that hold two objects in ``state``."""
    ctx, world = prob._ctx, scene.world
    an = Analysis(state, world.supports)
    names = world.all_names(state)
    count: dict[str, int] = {}
    for i in range(len(state.adj)):
        for j in bits(an.rests_on(i)):
            z = prob.names.pddl(names[j])
            count[z] = count.get(z, 0) + 1
    return [f"{z} holds {k}" for z, k in count.items() if k > 1 and z not in ctx.multi]


def _walk(scene, kn, rng, steps: int):
    """The states of a random walk through the engine's successors."""
    state, world = scene.state, scene.world
    for _ in range(steps):
        yield state
        an = Analysis(state, world.supports)
        succ = [res.state for act in ONTO.intermediate()
                for combo in itertools.permutations(range(len(state.adj)), len(act.args))
                if (res := try_action(act, world, state, an, dict(zip(act.args, combo)), kn,
                                      explain=False)).ok]
        if not succ:
            return
        state = rng.choice(succ)


@pytest.mark.parametrize("family,n,seeds", [("tray_towers", 10, 1), ("nested", 10, 1),
                                            ("mixed", 10, 1), ("kitchen_goals", 10, 1),
                                            ("container", 6, 3), ("board", 6, 3), ("clutter", 6, 3)])
def test_only_the_limit_objects_ever_hold_two_on_random_walks(family, n, seeds):
    """The claim behind the pruned terms, checked on the engine's own states: a non-support
    outside ``ctx.multi`` never has two objects resting on it."""
    for seed in range(seeds):
        scene, _goal, kn, prob = _problem(seed, family, n)
        assert prob._ctx.multi is not None
        for state in _walk(scene, kn, random.Random(seed), 12):
            assert _residents_over_limit(prob, scene, state) == []


def test_contents_poured_together_count_for_the_limit_and_agree_with_the_engine():
    scene = scene_from_dict(TWO_CONTENTS)
    prob = G.compile_grounded(scene, TWO_CONTENTS["goal"], ONTO)
    assert "bowl" in prob._ctx.multi  # both contents may come to rest on it
    pour = try_action(ONTO.actions["pour"], scene.world, scene.state,
                      Analysis(scene.state, scene.world.supports),
                      {"main": scene.world.names.index("bottle"),
                       "container": scene.world.names.index("bowl")}, None)
    assert pour.ok and _residents_over_limit(prob, scene, pour.state) == []
    for state in (scene.state, pour.state):
        assert _disagreements(prob, scene, None, state) == []


def test_the_limit_shrinks_the_pushes_to_the_common_supports_that_can_be():
    """Two objects can share a support only on a support or a multi object, so a push's
    common-support disjunction has those few terms, not one per object."""
    scene, _goal, kn, prob = _problem(0, "tray_towers", 12)
    multi = prob._ctx.multi
    assert len(multi) < len(prob.objects) // 2
    for a in prob.actions:
        if a.action.id == "push_together":
            for part in a.pre:
                for t in part:
                    zs = {atom[2] for atom, pos in t if pos and atom[0] == "rests-on"}
                    assert len(zs) <= 1 or zs <= multi
