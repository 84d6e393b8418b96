"""The cross-check: agreement on real problems, and that a disagreement is caught and reproduced."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.pddl import batch
from secplan.pddl import crosscheck as cc
from secplan.pddl.planners import PlannerResult
from secplan.sec.generate import generate_problem
from secplan.sec.scene import scene_to_dict

fd = pytest.importorskip("up_fast_downward")


def _case(example, name, knowledge=False):
    s = example(name)
    return cc.Case(name, scene_to_dict(s), s.goal, knowledge)


def test_thesis_scenarios_agree_with_fast_downward(example):
    cases = [_case(example, "board_onto_plate"), _case(example, "cut_cucumber", True)]
    results = batch.crosscheck(cases, ["fast-downward-opt"], jobs=2, timeout=120)
    for r in results:
        assert r.verdict == "agree", r.problems
        assert r.native_on_pddl == "valid"
        assert r.planners["fast-downward-opt"]["length"] == r.native["length"]


def test_symbolic_layer_gives_the_native_knowledge_plan(example):
    """With the knowledge rules in the domain, Fast Downward plays the thesis's symbolic
    planner (Fig. 3.22) and returns the native cucumber plan step for step: action costs
    1000 + number break ties between equally long plans as the native planner does here."""
    (r,) = batch.crosscheck([_case(example, "cut_cucumber", True)], ["fast-downward-opt"], jobs=1,
                         timeout=120)
    fd_plan = [step.split()[0].removeprefix("goal-") for step in r.planners["fast-downward-opt"]["plan"]]
    assert fd_plan == [step.split("(")[0] for step in r.native["plan"]]
    assert fd_plan == ["put_on_top", "put_on_top", "cut"]


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10**6), family=st.sampled_from(["tower", "clutter", "container", "unsolvable"]))
def test_generated_small_problems_agree(seed, family):
    g = generate_problem(seed, 5, family)
    r = cc.check_case(cc.Case(f"{family}-{seed}", g.scene, g.goal, g.knowledge),
                      ["fast-downward-opt"], timeout=120)
    assert r.verdict == "agree", (g.goal, r.problems)


def test_a_wrong_planner_answer_is_a_disagreement_with_a_reproduction(example, tmp_path, monkeypatch):
    """Feed the check a planner that returns a plan one step too short."""
    from secplan.pddl import planners

    real = planners.run_planner

    def short(name, d, p, timeout=300.0):
        r = real(name, d, p, timeout)
        if "allow-" not in Path(p).read_text():  # keep the trace check honest
            r = PlannerResult(name, "solved", [r.plan[-1]], r.seconds)
        return r

    monkeypatch.setattr(planners, "run_planner", short)
    case = _case(example, "board_onto_plate")
    r = cc.check_case(case, ["fast-downward-opt"])
    assert r.verdict == "disagree"
    assert any("native simulator" in p for p in r.problems)
    assert any("length 1 != native 3" in p for p in r.problems)
    out = cc.write_reproduction(case, r, tmp_path)
    assert (out / "scene.yaml").exists() and "(goal-put_on_top" in (out / "fast-downward-opt.plan").read_text()


def test_an_optimal_plan_costlier_than_the_native_one_is_a_disagreement(monkeypatch):
    """A valid plan of the native length, but with push_on_top (action 24) where the native
    plan has put_on_top (23): no optimal-cost planner may return it, since the native plan is
    cheaper and valid on the PDDL side. (The apple and the box lie apart on the table, so the
    push, which moves along the support, is valid too.)"""
    from secplan.pddl import planners

    real = planners.run_planner
    costly = [("push_on_top", "apple", "box")]

    def fake(name, d, p, timeout=300.0):
        r = real(name, d, p, timeout)
        if "allow-" not in Path(p).read_text():
            r = PlannerResult(name, "solved", costly, r.seconds)
        return r

    monkeypatch.setattr(planners, "run_planner", fake)
    scene = {"objects": ["table", "box", "apple"], "supports": ["table"],
             "relations": ["box on table", "apple on table"]}
    r = cc.check_case(cc.Case("apple_beside_box", scene, "on(apple, box)", False),
                      ["fast-downward-opt"])
    info = r.planners["fast-downward-opt"]
    assert r.native["plan"] == ["put_on_top(apple, box)"]
    assert info["native_check"].startswith("valid")
    assert info["length"] == r.native["length"] == 1
    assert info["cost"] == r.native["cost"] + 1 == 1000 + 23 + 1
    assert r.verdict == "disagree"
    assert any("optimal cost 1024 > native plan's cost 1023" in p for p in r.problems)
