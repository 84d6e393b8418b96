"""secplan as a UP engine (pddl/up_engine.py), and the UP parts of the cross-check:
``native_on_up``, ``up:`` planners and the top-k comparison with SymK."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from secplan.pddl import to_up
from secplan.pddl.crosscheck import Case, check_case, topk_case
from secplan.pddl.up_engine import register
from secplan.pddl.up_model import plan_from_up
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def plate():
    onto = load_ontology()
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    return onto, scene, to_up(scene, scene.goal, onto)


def test_oneshot_planner_secplan_returns_the_native_plan_and_up_validates_it(plate):
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as S
    from unified_planning.engines import ValidationResultStatus

    onto, scene, task = plate
    up.get_environment().credits_stream = None
    register()
    register()  # idempotent
    with up.OneshotPlanner(name="secplan") as planner:
        res = planner.solve(task.problem)
    assert res.status == S.SOLVED_SATISFICING
    native = plan(scene, scene.goal, onto)
    steps = plan_from_up(res.plan)
    assert [s[0] for s in steps] == ["put_on_top", "put_on_top", "goal-put_on_top"]
    assert [st.label() for st in native.plan][:2] == [f"{a}({b}, {c})" for a, b, c in steps[:2]]
    with up.PlanValidator(problem_kind=task.problem.kind) as v:
        assert v.validate(task.problem, res.plan).status == ValidationResultStatus.VALID


def test_a_problem_not_built_by_to_up_is_unsupported():
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as S

    register()
    p = up.Problem("plain")
    x = up.Fluent("x")
    p.add_fluent(x, default_initial_value=False)
    a = up.InstantaneousAction("set")
    a.add_effect(x, True)
    p.add_action(a)
    p.add_goal(x)
    with up.OneshotPlanner(name="secplan") as planner:
        assert planner.solve(p).status == S.UNSUPPORTED_PROBLEM


def test_anytime_planner_ends_with_the_optimal_plan(plate):
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as S

    _, _, task = plate
    register()
    with up.AnytimePlanner(name="secplan") as planner:
        results = list(planner.get_solutions(task.problem, timeout=10))
    assert results[-1].status == S.SOLVED_SATISFICING
    assert len(results[-1].plan.actions) == 3
    assert all(r.status == S.INTERMEDIATE for r in results[:-1])


def _case(name: str) -> Case:
    data = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text())
    return Case(name, data, data["goal"])


def test_crosscheck_validates_the_native_plan_on_the_up_model():
    r = check_case(_case("push_apple_to_pedestal"), ["up:secplan"], check_up=True, timeout=60)
    assert r.up_model == "local" and r.native_on_up == "valid"
    assert r.planners["up:secplan"]["status"] == "solved"
    assert r.planners["up:secplan"]["length"] == r.native["length"] == 1
    assert r.verdict == "agree"


def test_crosscheck_reports_the_fallback(tmp_path):
    over = tmp_path / "o.yaml"
    over.write_text("version: 1\nactions:\n  - id: push_on_top\n    structure_pre:\n"
                    "      main: [yes, yes, yes]\n      secondary: [yes, yes, no]\n")
    r = check_case(_case("push_apple_to_pedestal"), ["up:secplan"], check_up=True, timeout=60,
                   overlays=[str(over)])
    assert r.native_on_up == "fallback" and "push_on_top allows structure 3" in r.up_model
    assert r.planners["up:secplan"]["status"] == "fallback"
    assert r.verdict == "agree"


def test_top_k_agrees_with_symk_and_drops_plans_outside_the_native_space():
    r = topk_case(_case("push_apple_to_pedestal"), 3, timeout=120, symk_plans=10)
    # the target applies at once, so natively there is exactly one plan; SymK's other plans
    # first move something although the target already applies
    assert r.native_lengths == [1] and r.symk_lengths == [1]
    assert r.native_costs == r.symk_costs == [1028]
    assert r.symk_raw == 10
    assert r.verdict == "agree"


def test_cli_up_options(capsys):
    import json

    from secplan.cli.main import main

    scene = str(EXAMPLES / "push_apple_to_pedestal.yaml")
    assert main(["crosscheck", scene, "--top-k", "0"]) == 2
    assert main(["crosscheck", scene, "--planners", "up:nope"]) == 2
    assert "up:symk-opt" in capsys.readouterr().err
    assert main(["crosscheck", scene, "--up-check", "--planners", "up:secplan", "--json"]) == 0
    (r,) = json.loads(capsys.readouterr().out)
    assert r["native_on_up"] == "valid" and r["planners"]["up:secplan"]["length"] == 1
    assert main(["crosscheck", scene, "--up-check", "--planners", "up:secplan"]) == 0
    assert "native on UP" in capsys.readouterr().out


def test_the_replanner_plans_again_after_the_scene_changed(plate):
    """Replanner(problem, name="secplan"): perception saw someone take the red apple off the
    board; after updating touching(...) the plan has one step fewer, and it validates on the
    held problem (whose derived levels were rewritten)."""
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as S
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.exceptions import UPUsageError

    _, _, task = plate
    register()
    prob = task.problem
    touching = prob.fluent("touching")
    apple, board, table = (prob.object(n) for n in ("red_apple", "cutting_board", "table"))
    with up.Replanner(prob, name="secplan") as rp:
        first = rp.resolve(timeout=20)
        assert first.status == S.SOLVED_SATISFICING and len(first.plan.actions) == 3
        for a, b, v in ((apple, board, False), (board, apple, False), (apple, table, True), (table, apple, True)):
            rp.update_initial_value(touching(a, b), v)
        again = rp.resolve(timeout=20)
        assert again.status == S.SOLVED_SATISFICING
        assert [s[0] for s in plan_from_up(again.plan)] == ["put_on_top", "goal-put_on_top"]
        with up.PlanValidator(problem_kind=rp.problem.kind) as v:
            assert v.validate(rp.problem, again.plan).status == ValidationResultStatus.VALID
            assert v.validate(rp.problem, first.plan).status != ValidationResultStatus.VALID
        assert v.validate(prob, again.plan).status != ValidationResultStatus.VALID  # the original is untouched
        with pytest.raises(UPUsageError, match="derived from the touching"):
            rp.update_initial_value(prob.fluent("lvl1")(apple), True)
        with pytest.raises(UPUsageError, match="keeps the SEC goal"):
            rp.add_goal(touching(apple, board))


def test_the_replanner_refuses_a_problem_it_did_not_build():
    import unified_planning.shortcuts as up
    from unified_planning.exceptions import UPUsageError

    register()
    p = up.Problem("plain")
    x = up.Fluent("x")
    p.add_fluent(x, default_initial_value=False)
    p.add_goal(x)
    with pytest.raises(UPUsageError, match="built by secplan.pddl.to_up"):
        up.Replanner(p, name="secplan")
