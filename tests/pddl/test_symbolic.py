"""The symbolic layer (thesis Fig. 3.22): compile to a UP problem, solve, hand targets down."""

from __future__ import annotations

import pytest
from conftest import EXAMPLES
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.pddl.symbolic import (
    check_plan,
    compile_task,
    plan_symbolic,
    solve,
    solve_native,
    to_sec_goal,
    to_up,
)
from secplan.sec.generate import generate_problem
from secplan.sec.goal import Goal, parse_goal_spec, stages_of
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene, scene_from_dict

# Thesis Sec. 3.3.3, scenario 4, "once 'cutting happens on a cutting board' is known":
# pick and place the apple on top of the table; pick and place the cucumber on top of the
# cutting board; cut the cucumber with the knife.
THESIS_CUCUMBER = ["put_on_top(green_apple, table)", "put_on_top(cucumber, cutting_board)",
                   "cut(cucumber, knife)"]


def _goal(scene, text, ontology):
    return parse_goal_spec(text, ontology, scene.names)


@pytest.fixture(scope="module")
def cucumber():
    return load_scene(EXAMPLES / "cut_cucumber.yaml")


def test_compiles_to_a_up_problem_without_axioms(cucumber, ontology, knowledge):
    from unified_planning.model import Problem

    task = compile_task(cucumber, _goal(cucumber, "cut(cucumber, knife)", ontology), knowledge)
    problem = to_up(task)
    assert isinstance(problem, Problem)
    # plain typed STRIPS: no axioms, conditional effects, negative or quantified conditions
    assert set(problem.kind.features) == {"ACTION_BASED", "FLAT_TYPING"}
    assert {a.name for a in problem.actions} == {"place", "stage0"}
    # the rule's kind is a static fact of the board only
    ok = [str(f) for f, v in problem.explicit_initial_values.items()
          if str(f).startswith("ok_cut_on_board") and v.bool_constant_value()]
    assert ok == ["ok_cut_on_board(cutting_board)"]


@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan", "native"])
def test_every_planner_solves_the_cucumber_task(cucumber, ontology, knowledge, planner):
    task = compile_task(cucumber, _goal(cucumber, "cut(cucumber, knife)", ontology), knowledge)
    sym = solve(task, planner)
    assert sym.solved and check_plan(task, sym.steps)
    assert sym.labels() == ["place(cucumber, table, cutting_board)", "cut(cucumber, knife)"]


@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan"])
def test_cucumber_plan_is_the_thesis_plan_in_the_symbolic_layer(cucumber, ontology, knowledge,
                                                                planner):
    res = plan_symbolic(cucumber, _goal(cucumber, "cut(cucumber, knife)", ontology), ontology,
                        knowledge=knowledge, planner=planner)
    assert res.solved
    assert [str(s) for s in stages_of(res.sec_goal)] == ["put_on_top(cucumber, cutting_board)",
                                                         "cut(cucumber, knife)"]
    assert [s.label() for s in res.sec.plan] == THESIS_CUCUMBER


def test_cucumber_plan_is_the_thesis_plan_in_the_merged_layer(cucumber, ontology, knowledge):
    res = plan(cucumber, "cut(cucumber, knife)", ontology, knowledge=knowledge)
    assert [s.label() for s in res.plan] == THESIS_CUCUMBER


def test_without_rules_the_symbolic_plan_is_the_goal(cucumber, ontology):
    res = plan_symbolic(cucumber, _goal(cucumber, "cut(cucumber, knife)", ontology), ontology,
                        planner="native")
    assert res.symbolic.labels() == ["cut(cucumber, knife)"]
    assert [s.label() for s in res.sec.plan] == ["cut(cucumber, knife)"]  # the SEC-level plan


def test_no_board_is_unsolvable_on_the_symbolic_level(ontology, knowledge):
    scene = scene_from_dict({"objects": ["table", "cucumber", "knife_holder", "knife"],
                             "supports": ["table"],
                             "relations": ["cucumber on table", "knife_holder on table",
                                           "knife on knife_holder"]})
    for planner in ("native", "pyperplan", "fast-downward"):
        res = plan_symbolic(scene, _goal(scene, "cut(cucumber, knife)", ontology), ontology,
                            knowledge=knowledge, planner=planner)
        assert res.symbolic.status == "unsolvable" and res.sec is None


def test_a_failed_kind_rule_says_why(ontology, knowledge):
    scene = scene_from_dict({"objects": ["table", "clay"], "supports": ["table"],
                             "relations": ["clay on table"]})
    task = compile_task(scene, _goal(scene, "knead(clay)", ontology), knowledge)
    sym = solve_native(task)
    assert sym.status == "unsolvable"
    assert "rule knead_dough" in sym.reason and "'clay'" in sym.reason


def test_banned_placements_choose_another_board(ontology, knowledge):
    scene = scene_from_dict({
        "objects": ["table", "cucumber", "board_a", "board_b", "knife_holder", "knife"],
        "supports": ["table"], "kinds": {"board_a": "cutting_board", "board_b": "cutting_board"},
        "relations": ["cucumber on table", "board_a on table", "board_b on table",
                      "knife_holder on table", "knife on knife_holder"]})
    goal = _goal(scene, "cut(cucumber, knife)", ontology)
    first = solve_native(compile_task(scene, goal, knowledge)).labels()[0]
    other = "board_b" if first.endswith("board_a)") else "board_a"
    used = first.split(", ")[-1].rstrip(")")
    again = solve_native(compile_task(scene, goal, knowledge, banned=[("cucumber", used)]))
    assert again.labels()[0] == f"place(cucumber, table, {other})"


def test_pieces_can_be_placed_by_later_stages(ontology, knowledge):
    scene = load_scene(EXAMPLES / "fruit_salad.yaml")
    goal = _goal(scene, "cut(apple, knife); cut(apple_piece1, knife)", ontology)
    task = compile_task(scene, goal, knowledge)
    sym = solve_native(task)
    # the piece appears on the board beside its parent: no placement needed for it
    assert sym.labels() == ["place(apple, table, cutting_board)", "cut(apple, knife)",
                            "cut(apple_piece1, knife)"]
    assert check_plan(task, sym.steps)
    goal_stages = stages_of(to_sec_goal(task, sym.steps, ontology))
    assert isinstance(goal_stages[0], Goal) and str(goal_stages[0]) == "put_on_top(apple, cutting_board)"


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), n=st.integers(5, 8))
def test_native_and_pyperplan_agree_on_board_problems(seed, n, ontology, knowledge):
    """Both solve the same task: same status, same (optimal) length, both plans valid."""
    g = generate_problem(seed, n, "board")
    scene = scene_from_dict(dict(g.scene))
    task = compile_task(scene, _goal(scene, g.goal, ontology), knowledge)
    a, b = solve(task, "native"), solve(task, "pyperplan")
    assert a.status == b.status
    if a.solved:
        assert check_plan(task, a.steps) and check_plan(task, b.steps)
        assert len(a.steps) <= len(b.steps)  # native is breadth-first: optimal


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), n=st.integers(5, 9))
def test_symbolic_plans_obey_the_rules(seed, n, ontology, knowledge):
    """Every target action of a symbolic-layer SEC plan passes the knowledge rules."""
    from secplan.sec.state import Analysis

    g = generate_problem(seed, n, "board")
    scene = scene_from_dict(dict(g.scene))
    res = plan_symbolic(scene, _goal(scene, g.goal, ontology), ontology, knowledge=knowledge,
                        planner="native")
    assert res.solved
    world = res.sec.world
    for step in res.sec.plan:
        names = world.all_names(step.after)  # the pieces a cut makes included
        binding = {r: tuple(names.index(o) for o in objs) for r, objs in step.roles.items()}
        an = Analysis(step.before, world.supports)
        assert knowledge.check(step.action, world, step.before, an, binding) is None


def _two_boards():
    return scene_from_dict({
        "objects": ["table", "cucumber", "board_a", "board_b", "block1", "block2", "block3",
                    "knife_holder", "knife"],
        "supports": ["table"], "kinds": {"board_a": "cutting_board", "board_b": "cutting_board"},
        "relations": ["cucumber on table", "board_a on table", "board_b on table",
                      "block1 on board_a", "block2 on block1", "block3 on block2",
                      "knife_holder on table", "knife on knife_holder"]})


def test_layers_differ_where_the_symbolic_level_cannot_see_sec_costs(ontology, knowledge):
    """docs/semantics.md, 'Two layers': the symbolic level sees two equal boards; the native
    search takes the first (board_a, under a tower), the merged search the free one."""
    scene = _two_boards()
    goal = _goal(scene, "cut(cucumber, knife)", ontology)
    merged = plan(scene, goal, ontology, knowledge=knowledge)
    sym = plan_symbolic(scene, goal, ontology, knowledge=knowledge, planner="native")
    assert [s.label() for s in merged.plan] == ["put_on_top(cucumber, board_b)",
                                                "cut(cucumber, knife)"]
    assert sym.symbolic.labels()[0] == "place(cucumber, table, board_a)"
    assert len(sym.sec.plan) == 5  # three blocks off board_a first


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), n=st.integers(5, 9))
def test_the_merged_plan_is_never_longer(seed, n, ontology, knowledge):
    """A symbolic-layer plan obeys the rules (the SEC level keeps them as a guard), so it is a
    plan of the merged task too, and the merged search is optimal over those."""
    g = generate_problem(seed, n, "board")
    scene = scene_from_dict(dict(g.scene))
    goal = _goal(scene, g.goal, ontology)
    merged = plan(scene, goal, ontology, knowledge=knowledge)
    sym = plan_symbolic(scene, goal, ontology, knowledge=knowledge, planner="native")
    assert merged.solved and sym.solved
    assert (len(merged.plan), merged.changed_relations()) <= \
        (len(sym.sec.plan), sym.sec.changed_relations())
