"""Relational and sequence goals in PDDL: compiled, solved by Fast Downward with the native
length, native plans accepted by the trace check, PDDL plans replayed natively, and the
command line's export."""

from __future__ import annotations

from pathlib import Path

import pytest
from secplan.pddl import batch
from secplan.pddl import crosscheck as cc
from secplan.pddl.compile import (
    PASS_STAGE,
    compile_problem,
    domain_pddl,
    problem_pddl,
    real_length,
)
from secplan.pddl.validate import simulate_plan, trace_problem
from secplan.sec.goal import Goal, parse_goal_spec, stages_of
from secplan.sec.scene import load_scene, scene_to_dict

from secplan.cli.main import main
from secplan.errors import InputError

EX = Path(__file__).resolve().parents[2] / "examples"

# (scene, goal, knowledge rules): relational, with a negation, sequences with a piece named
# by a later stage, relation stages before a target (one holds at once, one negated), a
# relation stage last, a relational goal that holds already
CASES = [
    ("board_onto_plate", "on(cutting_board, plate)", False),
    ("board_onto_plate", "not touching(red_apple, cutting_board), on(green_apple, plate)", False),
    ("cut_cucumber", "cut(cucumber, knife); put_on_top(cucumber_piece1, cutting_board)", False),
    ("cut_cucumber", "cut(cucumber, knife); put_on_top(cucumber_piece1, table)", True),
    ("board_onto_plate", "on(red_apple, plate); put_on_top(green_apple, red_apple)", False),
    ("board_onto_plate", "on(red_apple, cutting_board); put_on_top(red_apple, table)", False),
    # the target applies at once, but the negated stage before it must be made true first
    ("board_onto_plate", "not on(red_apple, cutting_board); put_on_top(green_apple, table)", False),
    ("cut_cucumber", "cut(cucumber, knife); on(cucumber_piece1, green_apple)", False),
    ("pour_into_bowl", "pour(bottle, bowl); not inside(sauce, bottle)", False),
    ("board_onto_plate", "on(red_apple, cutting_board)", False),  # holds already: empty plan
]


def _case(name: str, goal: str, knowledge: bool) -> cc.Case:
    return cc.Case(f"{name}: {goal}", scene_to_dict(load_scene(EX / f"{name}.yaml")), goal, knowledge)


@pytest.fixture(scope="module")
def results():
    pytest.importorskip("up_fast_downward")
    return batch.crosscheck([_case(*c) for c in CASES], ["fast-downward-opt"], jobs=2, timeout=120)


@pytest.mark.parametrize("k", range(len(CASES)), ids=[f"{c[0]}: {c[1]}" for c in CASES])
def test_fast_downward_agrees_with_the_native_planner(results, ontology, k):
    r = results[k]
    fd = r.planners["fast-downward-opt"]
    assert r.verdict == "agree", r.problems
    assert r.native["status"] == "solved" and fd["status"] == "solved"
    assert fd["length"] == r.native["length"]
    assert fd["native_check"].startswith("valid")
    assert r.native_on_pddl == "valid"
    steps = [tuple(s.split()) for s in fd["plan"]]
    assert real_length(steps) == fd["length"]
    # bookkeeping costs nothing: the cost is 1000 + action number per real action
    real = [ontology.get(s[0].removeprefix("goal-")) for s in steps if s[0] != PASS_STAGE]
    assert fd["cost"] == sum(1000 + a.number for a in real)
    wanted = [st.action.id for st in stages_of(parse_goal_spec(CASES[k][1], ontology))
              if isinstance(st, Goal)]
    # one target step per target stage, in stage order (none for a relational goal)
    assert [s[0].removeprefix("goal-") for s in steps if s[0].startswith("goal-")] == wanted


def test_a_goal_no_plan_reaches_is_unsolvable_for_both():
    pytest.importorskip("up_fast_downward")
    # supports never count as beside; the sauce can be poured into the bowl but not hidden there
    for name, goal in (("board_onto_plate", "beside(table, plate)"),
                       ("pour_into_bowl", "inside(sauce, bowl)")):
        r = cc.check_case(_case(name, goal, False), ["fast-downward-opt"], timeout=120)
        assert r.native["status"] == "unsolvable"
        assert r.planners["fast-downward-opt"]["status"] == "unsolvable"
        assert r.verdict == "agree"


def test_relational_goal_is_the_literals_and_settled_without_a_target(example, ontology):
    p = compile_problem(example("board_onto_plate"),
                        "on(cutting_board, plate), not beside(red_apple, green_apple)", ontology)
    text = problem_pddl(p)
    assert "(rests-on cutting_board plate)" in text and "(not (and (beside red_apple green_apple)" in text
    assert "(settled)" in text and "(done)" not in text
    assert p.target is None and not any(s.is_goal for s in p.domain.actions)
    assert "stg" not in domain_pddl(p.domain)


def test_single_target_problems_have_no_stage_machinery(example, ontology):
    p = compile_problem(example("cut_cucumber"), "cut(cucumber, knife)", ontology)
    d, t = domain_pddl(p.domain), problem_pddl(p)
    assert PASS_STAGE not in d and "stage" not in t and "(:types obj lvl)" in d
    assert ("fresh1", "cucumber_piece1") in p.init and ("target-cut", "cucumber", "knife") in p.init


def test_sequence_facts_tie_targets_and_pieces_to_stages(example, ontology):
    s = example("cut_cucumber")
    p = compile_problem(s, "cut(cucumber, knife); on(green_apple, table); cut(cucumber, knife)",
                        ontology)
    assert p.pieces == ["cucumber_piece1", "cucumber_piece2"]
    assert ("absent", "cucumber_piece1") in p.init and ("absent", "cucumber_piece2") in p.init
    assert ("target-cut", "stage0", "cucumber", "knife", "cucumber_piece1") in p.init
    assert ("target-cut", "stage2", "cucumber", "knife", "cucumber_piece2") in p.init
    assert ("rel-stage", "stage1") in p.init and ("want-on", "stage1", "green_apple", "table") in p.init
    assert ("cur-stage", "stage0") in p.init and ("next-stage", "stage2", "stage3") in p.init
    assert "(cur-stage stage3)" in problem_pddl(p)


def test_a_piece_named_like_a_scene_object_is_an_input_error(ontology, write):
    scene = load_scene(write("s.yaml", "objects: [table, cucumber, knife, cucumber_piece1]\n"
                                       "supports: [table]\nrelations: ['cucumber on table', "
                                       "'knife on table', 'cucumber_piece1 on table']\n"))
    with pytest.raises(InputError, match="already has an object named 'cucumber_piece1'"):
        compile_problem(scene, "on(knife, table); cut(cucumber, knife)", ontology)


SEQ = "on(red_apple, plate); put_on_top(green_apple, red_apple)"


P01 = (PASS_STAGE, "stage0", "stage1")


@pytest.mark.parametrize("steps,valid,reason", [
    ([("put_on_top", "red_apple", "plate"), P01,
      ("goal-put_on_top", "green_apple", "red_apple", "stage1", "stage2")], True, ""),
    # a plan of the exported problem: the relation stage is left by pass-stage, the target is
    # a goal- step with the stage arguments
    ([("put_on_top", "red_apple", "plate"), ("put_on_top", "green_apple", "red_apple")], False,
     "pass-stage stage0 stage1"),
    ([("put_on_top", "red_apple", "plate"), P01,
      ("goal-put_on_top", "green_apple", "red_apple")], False,
     "(goal-put_on_top green_apple red_apple stage1 stage2)"),
    ([("goal-put_on_top", "green_apple", "red_apple", "stage1", "stage2")], False, "does not hold yet"),
    ([P01], False, "does not hold yet"),
    ([("put_on_top", "red_apple", "plate"), P01], False, "ends before the target put_on_top"),
    ([("put_on_top", "red_apple", "table"), ("put_on_top", "green_apple", "red_apple")], False,
     "ends in stage 1 (on(red_apple, plate))"),
    ([("put_on_top", "red_apple", "plate"), P01, ("put_on_top", "green_apple", "table")], False,
     "last step must be the target put_on_top(green_apple, red_apple)"),
    ([("put_on_top", "red_apple", "plate"), P01,
      ("goal-put_on_top", "green_apple", "red_apple", "stage1", "stage2"),
      ("put_on_top", "green_apple", "table")], False, "ends the plan"),
])
def test_sequence_plans_are_replayed_stage_by_stage(example, ontology, steps, valid, reason):
    v = simulate_plan(example("board_onto_plate"), SEQ, ontology, steps)
    assert v.valid is valid, v.message()
    assert reason in v.reason
    assert len(v.steps) == real_length(steps)


def test_targets_come_in_order_and_pieces_only_once_made(example, ontology):
    s = example("cut_cucumber")
    goal = "cut(cucumber, knife); put_on_top(cucumber_piece1, cutting_board)"
    v = simulate_plan(s, goal, ontology, [("goal-put_on_top", "cucumber_piece1", "cutting_board")])
    assert not v.valid and v.step == 1 and "next target is cut(cucumber, knife)" in v.reason
    v = simulate_plan(s, goal, ontology, [("put_on_top", "cucumber_piece1", "table"),
                                          ("goal-cut", "cucumber", "knife", "cucumber_piece1")])
    assert not v.valid and v.step == 1 and "before it is made" in v.reason
    v = simulate_plan(s, goal, ontology, [("goal-cut", "cucumber", "knife", "cucumber_piece1",
                                           "stage0", "stage1")])
    assert not v.valid and "ends before" in v.reason


def test_relations_must_hold_at_the_end(example, ontology):
    s = example("board_onto_plate")
    goal = "not touching(red_apple, cutting_board), on(green_apple, plate)"
    v = simulate_plan(s, goal, ontology, [("put_on_top", "red_apple", "table")])
    assert not v.valid and "on(green_apple, plate)" in v.reason
    assert "touching" not in v.reason  # that one holds
    assert simulate_plan(s, goal, ontology, [("put_on_top", "red_apple", "table"),
                                             ("put_on_top", "green_apple", "plate")]).valid
    assert not simulate_plan(s, goal, ontology, []).valid
    assert simulate_plan(s, "on(red_apple, cutting_board)", ontology, []).valid


def test_trace_check_needs_the_stage_steps(example, ontology, tmp_path):
    """The native sequence plan, as PDDL steps, passes the trace check; without its pass-stage
    step, or with its target taken as a plain intermediate step, it does not."""
    pytest.importorskip("up_fast_downward")
    from secplan.pddl.planners import run_planner
    from secplan.sec.planner import plan

    s = example("board_onto_plate")
    p = compile_problem(s, SEQ, ontology)
    native = plan(s, SEQ, ontology)
    steps = cc._plan_to_pddl(native, p, s.state)
    assert [st[0] for st in steps].count(PASS_STAGE) == 1 and steps[-1][0] == "goal-put_on_top"
    no_pass = [st for st in steps if st[0] != PASS_STAGE]
    plain_target = steps[:-1] + [("put_on_top",) + steps[-1][1:3]]
    for trial, want in ((steps, "solved"), (no_pass, "unsolvable"), (plain_target, "unsolvable")):
        d, pr = trace_problem(p, trial)
        (tmp_path / "d.pddl").write_text(d)
        (tmp_path / "p.pddl").write_text(pr)
        assert run_planner("fast-downward-opt", tmp_path / "d.pddl", tmp_path / "p.pddl").status == want


def test_export_round_trip_through_the_command_line(tmp_path, ontology):
    """``secplan pddl export`` writes what compile_problem gives; Fast Downward's plan for the
    written files passes ``secplan validate`` and has the native length."""
    pytest.importorskip("up_fast_downward")
    from secplan.pddl.planners import run_planner
    from secplan.sec.planner import plan

    scene_path = str(EX / "cut_cucumber.yaml")
    goal = "on(green_apple, table); cut(cucumber, knife)"
    assert main(["pddl", "export", scene_path, "--goal", goal, "-o", str(tmp_path)]) == 0
    scene = load_scene(scene_path)
    p = compile_problem(scene, goal, ontology)
    assert (tmp_path / "domain.pddl").read_text() == domain_pddl(p.domain)
    assert (tmp_path / "problem.pddl").read_text() == problem_pddl(p)
    r = run_planner("fast-downward-opt", tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    assert r.status == "solved"
    assert real_length(r.plan) == len(plan(scene, goal, ontology).plan)
    (tmp_path / "fd.plan").write_text("".join(f"({' '.join(st)})\n" for st in r.plan))
    assert main(["validate", scene_path, "--goal", goal, str(tmp_path / "fd.plan")]) == 0
    (tmp_path / "short.plan").write_text("".join(f"({' '.join(st)})\n" for st in r.plan[1:]))
    assert main(["validate", scene_path, "--goal", goal, str(tmp_path / "short.plan")]) == 1


def test_scene_goal_may_be_a_list_of_stages(tmp_path, write, capsys):
    base = (EX / "cut_cucumber.yaml").read_text().replace("goal: cut(cucumber, knife)\n", "")
    listed = write("listed.yaml", base + "goal:\n  - cut(cucumber, knife)\n"
                   "  - ['on(cucumber_piece1, table)', 'not touching(knife, cucumber)']\n")
    text = "cut(cucumber, knife); on(cucumber_piece1, table), not touching(knife, cucumber)"
    assert main(["pddl", "export", str(listed), "-o", str(tmp_path / "a")]) == 0
    assert main(["pddl", "export", str(listed), "--goal", text, "-o", str(tmp_path / "b")]) == 0
    for f in ("domain.pddl", "problem.pddl"):
        assert (tmp_path / "a" / f).read_text() == (tmp_path / "b" / f).read_text()
    assert cc.goal_text(load_scene(listed).goal) == text
    bad = write("bad.yaml", base + "goal: 5\n")
    assert main(["pddl", "export", str(bad), "-o", str(tmp_path / "c")]) == 2
    assert "'goal' must be a string" in capsys.readouterr().err
