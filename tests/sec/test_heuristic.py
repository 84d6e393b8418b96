"""The ontology-derived lower bounds (sec/heuristic.py) and the searches that use them.

The property tests pin the claim of docs/planner.md: with these bounds A* returns breadth-first
search's plan step for step (lowest-id tie-break included), for target actions, relational
goals and sequences, with and without knowledge rules, and with an overlay that breaks an
assumption of the bounds.
"""

from __future__ import annotations

import dataclasses

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sec_strategies import relation_literals
from secplan.sec.generate import tray_towers
from secplan.sec.goal import parse_goal_spec
from secplan.sec.heuristic import UNBOUNDED, OntologyFacts, drop_of, lift_rows, pivot_roles
from secplan.sec.knowledge import load_knowledge
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict
from secplan.sec.search import Status
from secplan.sec.task import Final, PlanningTask

ONTO = load_ontology()
RULES = load_knowledge(ontology=ONTO)
SETTINGS = settings(max_examples=80, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def labels(result) -> list[str]:
    return [s.label() for s in result.plan]


@st.composite
def kitchen_scenes(draw, max_objects: int = 6):
    """Towers on a table, side contacts, sometimes a bottle with sauce and a cutting board."""
    n = draw(st.integers(2, max_objects))
    names = ["table"] + [f"o{i}" for i in range(1, n + 1)]
    parent = {i: draw(st.integers(0, i - 1)) for i in range(1, n + 1)}
    relations = [f"{names[i]} on {names[p]}" for i, p in parent.items()]
    for i in range(1, n + 1):
        for j in range(i + 1, n + 1):
            if parent[i] == parent[j] and draw(st.integers(0, 3)) == 0:
                relations.append(f"{names[i]} touches {names[j]}")
    data = {"objects": names, "supports": ["table"], "relations": relations}
    kinds = {}
    if draw(st.booleans()):
        kinds[draw(st.sampled_from(names[1:]))] = "cutting_board"
    if draw(st.booleans()):
        holder = draw(st.sampled_from(names[1:]))
        data["objects"] = names + ["sauce"]
        data["contains"] = {holder: "sauce"}
        kinds["sauce"] = "sauce"
    if kinds:
        data["kinds"] = kinds
    return data


def _objects(data) -> list[str]:
    return [o for o in data["objects"] if o != "sauce"]


@st.composite
def target_problems(draw):
    data = draw(kitchen_scenes())
    objs = _objects(data)
    movable = objs[1:]
    action = draw(st.sampled_from(["put_on_top", "push_together", "push_apart", "push_on_top",
                                   "pour", "uncover_pick_place", "cut"]))
    main = draw(st.sampled_from(movable))
    others = [o for o in movable if o != main]
    if action in ("uncover_pick_place",):
        goal = f"{action}({main})"
    elif action in ("put_on_top", "push_on_top"):
        goal = f"{action}({main}, {draw(st.sampled_from([o for o in objs if o != main]))})"
    elif not others:
        goal = f"put_on_top({main}, table)"
    else:
        goal = f"{action}({main}, {draw(st.sampled_from(others))})"
    return data, goal, draw(st.booleans())


@st.composite
def relation_problems(draw):
    data = draw(kitchen_scenes(5))
    return data, relation_literals(draw, _objects(data), 1, 2)


@st.composite
def sequence_problems(draw):
    data = draw(kitchen_scenes(4))
    objs = _objects(data)
    stages = []
    for _ in range(2):
        x = draw(st.sampled_from(objs[1:]))
        y = draw(st.sampled_from([o for o in objs if o != x]))
        if draw(st.booleans()):
            stages.append(f"put_on_top({x}, {y})")
        else:
            stages.append(f"on({x}, {y})")
    return data, "; ".join(stages)


def _same(data, goal, knowledge=None, depth=5, onto=ONTO, rank="length,changes"):
    """A* and BFS under ``rank``: the same plan step for step under the thesis's ranking, the
    same length under ``length`` (where ties are broken without proof)."""
    s = scene_from_dict(data)
    a = plan(s, goal, onto, knowledge=knowledge, max_depth=depth, timeout=30, rank=rank)
    b = plan(s, goal, onto, knowledge=knowledge, max_depth=depth, timeout=30, search="bfs",
             rank=rank)
    assert a.rank == b.rank == rank
    if rank == "length,changes":
        assert labels(a) == labels(b), (goal, labels(a), labels(b))
    else:
        assert len(a.plan) == len(b.plan) and a.solved == b.solved, (goal, labels(a), labels(b))
    if b.status is Status.UNSOLVABLE:
        # a dead end the bound cannot prove may still lie beyond the depth for A*
        assert a.status is Status.UNSOLVABLE or a.limit == "max-depth"
    if a.status is Status.LIMIT:
        assert b.status is Status.LIMIT or a.limit == "max-depth"
    return a, b


@SETTINGS
@given(target_problems())
def test_astar_returns_the_bfs_plan_for_target_actions(case):
    data, goal, with_rules = case
    a, b = _same(data, goal, RULES if with_rules else None)
    if a.solved:
        assert a.optimal and a.bound == len(a.plan)


@SETTINGS
@given(relation_problems())
def test_astar_returns_the_bfs_plan_for_relational_goals(case):
    data, goal = case
    for rank in ("length,changes", "length"):
        a, _ = _same(data, goal, rank=rank)
        if a.solved:
            final = a.to_json()["final"]
            assert final is not None and a.optimal


@SETTINGS
@given(sequence_problems())
def test_astar_returns_the_bfs_plan_for_sequences(case):
    data, goal = case
    _same(data, goal, depth=5)
    _same(data, goal, depth=5, rank="length")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(target_problems())
def test_the_bound_never_exceeds_the_rest_of_the_optimal_plan(case):
    """h(state) <= (actions, changes) of the rest of the BFS plan, at every state it visits."""
    data, goal, with_rules = case
    s = scene_from_dict(data)
    kn = RULES if with_rules else None
    b = plan(s, goal, ONTO, knowledge=kn, max_depth=5, search="bfs", timeout=30)
    if not b.solved:
        return
    g = parse_goal_spec(goal, ONTO, s.names, {"table"})
    task = PlanningTask(ONTO, s.world, s.state, g, kn)
    for k, step in enumerate(b.plan):
        rest = b.plan[k:]
        h = task.heuristic(step.before)
        assert h is not None
        assert h <= (len(rest), sum(len(x.changed) for x in rest)), (goal, k, h)


def test_broken_assumption_falls_back_and_stays_exact(tmp_path):
    """An overlay letting put_on_top move a stacked main breaks "no stacked main"; the bound
    notices (weaker fallback) and A* still returns BFS's plan."""
    overlay = tmp_path / "stacked.yaml"
    overlay.write_text("version: 1\nactions:\n  - id: put_on_top\n"
                       "    structure_pre: {main: [yes, yes, yes], secondary: [yes, yes, no]}\n")
    onto = load_ontology([overlay])
    facts = OntologyFacts.of(list(onto.intermediate()))
    assert facts.stacked_can_move and not facts.local
    data = {"objects": ["table", "a", "b", "c", "d"], "supports": ["table"],
            "relations": ["a on table", "b on a", "c on b", "d on table"]}
    a, _ = _same(data, "put_on_top(a, d)", onto=onto)
    assert a.solved


def test_the_facts_read_from_the_shipped_ontology():
    actions = {a.id: a for a in ONTO.intermediate()}
    assert all(pivot_roles(a) is not None for a in actions.values())
    assert lift_rows(actions["put_on_top"]) and not lift_rows(actions["push_apart"])
    # a push keeps main on its support (same_support): the contact it makes is on main's own
    # level, so no shipped action drops main; without that pair push_together could drop it
    # one level (its partner touches main's support)
    assert drop_of(actions["push_together"]) is None
    loose = dataclasses.replace(actions["push_together"], same_support=())
    drop = drop_of(loose)
    assert drop is not None and drop.levels == 1 and not drop.onto_support
    facts = OntologyFacts.of(list(actions.values()))
    assert facts.local and facts.c_lift == 2 and facts.c_any == 1 and facts.drops == ()
    assert all(d.levels != UNBOUNDED for d in OntologyFacts.of([loose]).drops)


@pytest.mark.parametrize("towers,height,cups", [(2, 2, 4), (2, 3, 4), (3, 2, 6), (3, 3, 8)])
def test_tray_towers_expand_one_node_per_action(towers, height, cups):
    """On the issue's family the bound is exact: A* expands as many nodes as the plan has
    actions (the plan: every block to the table, tower by tower from the top, lowest id first)."""
    s = scene_from_dict(tray_towers(towers, height, cups))
    r = plan(s, "put_on_top(tray, plate)", ONTO, max_depth=towers * height + 1)
    assert r.solved and len(r.plan) == towers * height + 1
    assert r.expanded <= len(r.plan)
    assert all(step.args.get("secondary") == "table" for step in r.plan[:-1])


def test_search_variants_agree_on_length_where_they_must():
    s = scene_from_dict(tray_towers(3, 2, 6))
    best = plan(s, "put_on_top(tray, plate)", ONTO)
    for search in ("greedy", "wastar", "anytime"):
        r = plan(s, "put_on_top(tray, plate)", ONTO, search=search)
        assert r.solved and len(r.plan) >= len(best.plan)
        assert r.plan[-1].label() == "put_on_top(tray, plate)"
    any_ = plan(s, "put_on_top(tray, plate)", ONTO, search="anytime")
    assert any_.optimal and any_.bound == len(best.plan) and labels(any_) == labels(best)
    assert any_.improvements and any_.improvements[-1][1] == len(best.plan)


def test_anytime_reports_the_proven_bound_when_stopped():
    s = scene_from_dict(tray_towers(5, 4, 15))
    r = plan(s, "put_on_top(tray, plate)", ONTO, search="anytime", max_depth=30, max_nodes=30)
    # stopped by the node limit: whatever it has, the bound is a true lower bound
    assert r.bound is not None and r.bound <= 21
    if r.solved:
        assert len(r.plan) >= 21 and (r.optimal or r.bound <= len(r.plan))


@pytest.mark.parametrize("search", ["astar", "bfs", "greedy", "wastar", "anytime"])
def test_every_search_reports_the_depth_limit(example, search):
    """The old greedy loop said "unsolvable" where the depth limit had cut the search."""
    s = example("board_onto_plate")
    r = plan(s, "put_on_top(cutting_board, plate)", ONTO, search=search, max_depth=2)
    assert r.status is Status.LIMIT and r.limit == "max-depth"
    assert r.to_json()["status"] == "limit"
    if search in ("astar", "bfs"):  # with reopening the cut nodes prove the bound: 3 actions
        assert r.bound == 3 == len(plan(s, "put_on_top(cutting_board, plate)", ONTO).plan)


def test_relational_goal_already_true_is_an_empty_plan(example):
    s = example("board_onto_plate")
    r = plan(s, "on(red_apple, cutting_board)", ONTO)
    assert r.solved and r.plan == []


def test_relational_goal_needing_hiding_is_unsolvable(example):
    """No intermediate action hides anything, so absent(x) for a present x is a dead end."""
    s = example("board_onto_plate")
    r = plan(s, "absent(red_apple)", ONTO)
    assert r.status is Status.UNSOLVABLE and r.expanded == 0


def test_sequence_takes_the_targets_in_order(example):
    s = example("cut_cucumber")
    r = plan(s, "cut(cucumber, knife); put_on_top(cucumber_piece1, cutting_board)", ONTO)
    assert labels(r)[0] == "cut(cucumber, knife)"
    assert labels(r)[-1] == "put_on_top(cucumber_piece1, cutting_board)"
    assert ["cucumber_piece1", "cutting_board"] in r.to_json()["final"]["on"]


def test_a_relation_stage_is_passed_on_the_way(example):
    s = example("board_onto_plate")
    goal = "on(red_apple, table); put_on_top(cutting_board, plate)"
    r = plan(s, goal, ONTO, rank="length,changes")
    b = plan(s, goal, ONTO, search="bfs", rank="length,changes")
    assert labels(r) == labels(b)
    assert len(plan(s, goal, ONTO).plan) == len(r.plan)  # auto: length for a relation stage
    assert labels(r)[-1] == "put_on_top(cutting_board, plate)"


def test_final_state_is_the_goal_of_the_task(example):
    s = example("push_apple_to_pedestal")
    g = parse_goal_spec(s.goal, ONTO, s.names, {"table"})
    task = PlanningTask(ONTO, s.world, s.state, g)
    (key, _c, nxt, _info), = task.successors(task.initial)
    assert isinstance(nxt, Final) and task.is_goal(nxt) and task.heuristic(nxt) == (0, 0)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(["tray_towers", "board_towers", "nested", "mixed"]), st.integers(10, 24),
       st.integers(0, 10_000))
def test_scale_families_are_solved_optimally_expanding_little(family, n, seed):
    """On the generated kitchen families A* reaches the length the generator argues is
    optimal (an independent count of blockers) and expands at most 3 nodes per step."""
    from secplan.sec.generate import expected_length, generate_problem

    g = generate_problem(seed, n, family)
    r = plan(scene_from_dict(g.scene), g.goal, ONTO, max_depth=40, timeout=60)
    assert r.solved and len(r.plan) == expected_length(g.scene, g.goal)
    assert r.expanded <= 3 * len(r.plan)
