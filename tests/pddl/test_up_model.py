"""The UP model of the SEC domain (pddl/up_model.py): the locality check and its fallback,
UP's plan validator on native plans, and the PDDLWriter/PDDLReader round trip."""

from __future__ import annotations

from pathlib import Path

import pytest
from secplan.pddl import to_up
from secplan.pddl.compile import compile_problem
from secplan.pddl.crosscheck import _plan_to_pddl
from secplan.pddl.up_model import Fallback, UPTask, action_locality, locality, plan_to_up, validate_plan
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def plate():
    onto = load_ontology()
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    task = to_up(scene, scene.goal, onto)
    res = plan(scene, scene.goal, onto)
    steps = _plan_to_pddl(res, compile_problem(scene, scene.goal, onto), scene.state)
    return onto, scene, task, steps


def _validate(problem, up_plan):
    from unified_planning.engines import SequentialPlanValidator, ValidationResultStatus

    return SequentialPlanValidator().validate(problem, up_plan).status == ValidationResultStatus.VALID


def test_the_shipped_ontology_is_local():
    onto = load_ontology()
    assert locality(list(onto.intermediate())) is None
    fails = {a.id for a in onto if action_locality(a) is not None}
    assert fails == {"put_over", "push_over", "fill"}  # they hide, or change a row without main
    assert "hides secondary" in action_locality(onto.get("put_over"))


def test_to_up_builds_a_problem(plate):
    _, _, task, _ = plate
    assert isinstance(task, UPTask)
    names = {a.name for a in task.problem.actions}
    assert {"put_on_top", "push_on_top", "push_apart", "push_together", "goal_put_on_top"} <= names
    assert task.omitted == ["uncover_pick_place", "uncover_push", "pour"]  # nothing is hidden
    assert task.target_args == ("cutting_board", "plate")


def test_an_overlay_that_breaks_locality_falls_back(tmp_path):
    over = tmp_path / "o.yaml"
    over.write_text("version: 1\nactions:\n  - id: put_on_top\n    structure_pre:\n"
                    "      main: [yes, yes, yes]\n      secondary: [yes, yes, no]\n")
    onto = load_ontology([over])
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    out = to_up(scene, scene.goal, onto)
    assert isinstance(out, Fallback)
    assert "put_on_top allows structure 3 for main" in out.reason
    assert "\n" not in out.reason
    assert out.pddl is not None and out.pddl.target.name == "goal-put_on_top"


def test_an_intermediate_action_that_hides_falls_back(tmp_path):
    over = tmp_path / "o.yaml"
    over.write_text("version: 1\nactions:\n  - id: put_over\n    intermediate: true\n")
    onto = load_ontology([over])
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    out = to_up(scene, scene.goal, onto)
    assert isinstance(out, Fallback) and "put_over hides secondary" in out.reason


def test_relational_goals_fall_back():
    onto = load_ontology()
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    out = to_up(scene, "on(cutting_board, plate)", onto)
    assert isinstance(out, Fallback) and "single target goals" in out.reason


def test_the_validator_accepts_the_native_plan_and_rejects_a_broken_one(plate):
    _, _, task, steps = plate
    assert _validate(task.problem, plan_to_up(task, steps))
    assert not _validate(task.problem, plan_to_up(task, steps[1:]))  # the red apple is still on top
    assert not _validate(task.problem, plan_to_up(task, steps[:-1]))  # the target step is missing


SMALL = {"name": "small", "objects": ["table", "cup", "lid", "plate"], "supports": ["table"],
         "relations": ["cup on table", "lid on cup", "plate on table"]}


def test_the_model_of_the_plan_s_own_actions_validates_as_the_whole(plate):
    """``to_up(..., actions=...)`` drops the other schemas, and a plan over the kept actions is
    valid on the restricted model exactly when it is valid on the whole one (the fast path
    that crosscheck's ``--up-check`` takes)."""
    onto, scene, task, steps = plate
    used = {st[0] for st in steps if not st[0].startswith("goal-")}
    small = to_up(scene, scene.goal, onto, actions=used)
    assert {a.name for a in small.problem.actions} == used | {"goal_put_on_top"}
    assert len(small.problem.actions) < len(task.problem.actions)
    for cut in (steps, steps[1:], steps[:-1], steps[:1] + steps, list(reversed(steps))):
        whole = _validate(task.problem, plan_to_up(task, cut))
        assert _validate(small.problem, plan_to_up(small, cut)) == whole
    assert validate_plan(small, steps) and not validate_plan(small, steps[1:])


def test_a_step_outside_the_restricted_model_is_rejected_not_raised(plate):
    onto, scene, _, steps = plate
    small = to_up(scene, scene.goal, onto, actions=set())
    assert not validate_plan(small, steps)  # push/put steps name schemas the model lacks


def test_writer_and_reader_round_trip(tmp_path):
    """PDDLWriter's text read back by PDDLReader is the same task (same names; a plan valid
    for one is valid for the other). On a 4-object scene and the model of the plan's own
    actions: UP's pyparsing reader takes seconds there and minutes on the whole expanded
    domain."""
    from secplan.sec.scene import scene_from_dict
    from unified_planning.io import PDDLReader, PDDLWriter
    from unified_planning.plans import ActionInstance, SequentialPlan

    onto = load_ontology()
    scene = scene_from_dict(SMALL)
    goal = "put_on_top(cup, plate)"
    res = plan(scene, goal, onto)
    assert res.solved and len(res.plan) == 2  # the lid comes off first
    task = to_up(scene, goal, onto, actions={s.action.id for s in res.plan})
    steps = _plan_to_pddl(res, compile_problem(scene, goal, onto), scene.state)
    w = PDDLWriter(task.problem)
    d, p = tmp_path / "domain.pddl", tmp_path / "problem.pddl"
    w.write_domain(str(d))
    w.write_problem(str(p))
    back = PDDLReader().parse_problem(str(d), str(p))
    assert {a.name for a in back.actions} == {w.get_pddl_name(a) for a in task.problem.actions}
    assert {o.name for o in back.all_objects} == {w.get_pddl_name(o) for o in task.problem.all_objects}
    good = plan_to_up(task, steps)

    def there(up_plan):
        return SequentialPlan([ActionInstance(back.action(w.get_pddl_name(ai.action)),
                                              tuple(back.object(w.get_pddl_name(x.object()))
                                                    for x in ai.actual_parameters))
                               for ai in up_plan.actions])

    assert _validate(back, there(good))
    bad = plan_to_up(task, steps[1:])
    assert not _validate(back, there(bad))


HIDDEN = {"name": "hidden", "objects": ["table", "plate", "cup", "ball", "bottle", "sauce", "bowl"],
          "supports": ["table"],
          "relations": ["plate on table", "cup on plate", "bottle on table", "bowl on table"],
          "contains": {"cup": "ball", "bottle": "sauce"}}


@pytest.mark.parametrize("goal,first", [("put_on_top(ball, plate)", "uncover_pick_place"),
                                        ("put_on_top(sauce, plate)", "uncover_pick_place")])
def test_intermediate_steps_that_make_objects_appear(goal, first):
    """uncover as an intermediate step (the cup, or the bottle, moves to the table and what it
    hid appears there: levels and grounds of both change): the native plan is valid on the UP
    model; without its first step, or with the wrong target, it is not."""
    from secplan.pddl.up_model import validate_plan
    from secplan.sec.scene import scene_from_dict

    onto = load_ontology()
    scene = scene_from_dict(HIDDEN)
    task = to_up(scene, goal, onto)
    assert isinstance(task, UPTask) and task.omitted == []
    res = plan(scene, goal, onto)
    assert res.solved and first in [s.action.id for s in res.plan[:-1]]
    steps = _plan_to_pddl(res, compile_problem(scene, goal, onto), scene.state)
    assert validate_plan(task, steps)
    assert not validate_plan(task, steps[1:])
    assert not validate_plan(task, [steps[0], ("goal-put_on_top",) + steps[-1][1:-1] + ("table",)])


@pytest.mark.parametrize("seed,n,family", [(5, 5, "board")])
def test_generated_problems_with_appearing_objects(seed, n, family):
    """Cut with the knowledge rules (a piece appears next to main): the native plan is valid
    on the UP model, and the plan without its first step is not."""
    from secplan.pddl.up_model import validate_plan
    from secplan.sec.generate import generate_problem
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.scene import scene_from_dict

    g = generate_problem(seed, n, family)
    onto = load_ontology()
    kn = load_knowledge(None, ontology=onto) if g.knowledge else None
    scene = scene_from_dict(g.scene)
    task = to_up(scene, g.goal, onto, kn)
    assert isinstance(task, UPTask)
    res = plan(scene, g.goal, onto, knowledge=kn)
    assert res.solved and len(res.plan) >= 2
    steps = _plan_to_pddl(res, compile_problem(scene, g.goal, onto, kn), scene.state)
    assert validate_plan(task, steps)
    assert not validate_plan(task, steps[1:])
