"""Plan import: IPC plans through the native simulator, and native plans on the PDDL side."""

from __future__ import annotations

import pytest
from secplan.pddl.planners import parse_plan_text
from secplan.pddl.validate import simulate_plan

from secplan.errors import InputError

BOARD_PLAN = """\
(put_on_top red_apple table)
(put_on_top green_apple table)
(goal-put_on_top cutting_board plate)
; cost = 3 (unit cost)
"""


def test_the_thesis_plan_is_valid(example, ontology):
    v = simulate_plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology,
                      parse_plan_text(BOARD_PLAN))
    assert v.valid and v.steps[-1] == "put_on_top(cutting_board, plate)"


def test_a_plan_that_skips_a_step_names_the_step_and_the_precondition(example, ontology):
    steps = parse_plan_text(BOARD_PLAN)
    del steps[1]
    v = simulate_plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology, steps)
    assert not v.valid and v.step == 2
    assert "layer2" in v.reason and "structure 3" in v.reason


def test_last_step_must_be_the_target_and_steps_must_be_intermediate(example, ontology):
    s = example("cut_cucumber")
    v = simulate_plan(s, "cut(cucumber, knife)", ontology, [("put_on_top", "cucumber", "table")])
    assert not v.valid and "target" in v.reason
    v = simulate_plan(s, "cut(cucumber, knife)", ontology,
                      [("chop", "cucumber"), ("goal-cut", "cucumber", "knife", "cucumber_piece1")])
    assert not v.valid and v.step == 1 and "not an intermediate" in v.reason


def test_knowledge_rules_decide_validity(example, ontology, knowledge):
    s = example("cut_cucumber")
    steps = [("goal-cut", "cucumber", "knife", "cucumber_piece1")]
    assert simulate_plan(s, "cut(cucumber, knife)", ontology, steps).valid
    v = simulate_plan(s, "cut(cucumber, knife)", ontology, steps, knowledge)
    assert not v.valid and "knowledge" in v.reason and "cutting board" in v.reason


def test_malformed_plans_are_input_errors(example, ontology):
    with pytest.raises(InputError, match="plan.txt:2"):
        parse_plan_text("(push a b)\npush a b\n", "plan.txt")
    with pytest.raises(InputError, match="unknown object"):
        simulate_plan(example("cut_cucumber"), "cut(cucumber, knife)", ontology, [("goal-cut", "x", "y")])


def test_native_plan_checked_on_the_pddl_semantics(example, ontology, tmp_path):
    """The trace problem accepts the native plan and rejects the same plan with a step missing."""
    pytest.importorskip("up_fast_downward")
    from secplan.pddl.compile import compile_problem
    from secplan.pddl.planners import run_planner
    from secplan.pddl.validate import trace_problem

    s = example("board_onto_plate")
    p = compile_problem(s, s.goal, ontology)
    good = parse_plan_text(BOARD_PLAN)
    for steps, want in ((good, "solved"), ([good[0], good[2]], "unsolvable")):
        d, pr = trace_problem(p, steps)
        (tmp_path / "d.pddl").write_text(d)
        (tmp_path / "p.pddl").write_text(pr)
        assert run_planner("fast-downward-opt", tmp_path / "d.pddl", tmp_path / "p.pddl").status == want
