"""``secplan run`` through the symbolic layer: replanning at the level that failed, in the
kinematic cell (as tests/robot/test_loop.py runs it)."""

from __future__ import annotations

import json

import pytest
from conftest import EXAMPLES
from secplan.sec.recipes import load_recipes, recipe_goal
from secplan.robot.faults import parse_fault
from secplan.robot.kinematic import KinematicCell
from secplan.robot.loop import Recorder, run_loop
from secplan.sec.scene import load_scene, scene_from_dict

from secplan.cli.main import main


def test_three_level_recipe_plans_and_runs(ontology, knowledge):
    scene = load_scene(EXAMPLES / "fruit_salad.yaml")
    recipes = load_recipes(ontology=ontology)
    assert recipes.depth("prepare_dinner") == 3
    goal = recipe_goal(recipes, "prepare_dinner", scene)
    cell = KinematicCell(scene)
    res = run_loop(cell, goal, ontology, knowledge=knowledge, layer="symbolic")
    assert res.status == "done", res.reason
    assert res.symbolic_plans == [["place(apple, table, cutting_board)", "cut(apple, knife)",
                                   "put_on_top(apple_piece1, bowl)"]]
    assert [e["action"] for e in res.executed] == [
        "put_on_top(lemon, table)", "put_on_top(apple, cutting_board)", "cut(apple, knife)",
        "put_on_top(apple_piece1, bowl)"]
    assert all(e["ok"] for e in res.executed) and res.replans == 0
    assert ["apple_piece1", "bowl"] in cell.perceive().relations()["on"]


def test_failed_sec_step_replans_the_sec_level(ontology, knowledge):
    scene = load_scene(EXAMPLES / "cut_cucumber.yaml")
    res = run_loop(KinematicCell(scene), "cut(cucumber, knife)", ontology, knowledge=knowledge,
                   layer="symbolic", fault=parse_fault("miss-cut-piece", scene.names))
    assert res.status == "done"
    assert res.replans == 1 and res.symbolic_replans == 0
    assert len(res.symbolic_plans) == 1  # the symbolic plan stood
    assert res.plans[-1] == ["cut(cucumber, knife)"]  # as in the thesis, Sec. 3.3.3
    assert [e["ok"] for e in res.executed] == [True, True, False, True]


def _two_boards(first: str):
    """Two cutting boards; board_a carries a tower of three blocks (listed ``first`` or not)."""
    boards = ["board_a", "board_b"] if first == "board_a" else ["board_b", "board_a"]
    return scene_from_dict({
        "name": "two-boards", "supports": ["table"],
        "objects": ["table", "cucumber", *boards, "block1", "block2", "block3", "knife_holder", "knife"],
        "kinds": {"board_a": "cutting_board", "board_b": "cutting_board"},
        "relations": ["cucumber on table", "board_a on table", "board_b on table",
                      "block1 on board_a", "block2 on block1", "block3 on block2",
                      "knife_holder on table", "knife on knife_holder"]})


@pytest.mark.parametrize("first", ["board_a", "board_b"])
def test_unreachable_target_replans_the_symbolic_level(ontology, knowledge, first):
    """Clearing board_a takes 3 actions, over the SEC depth limit of 3 with the placement:
    wherever the symbolic plan first puts the cucumber, it ends on board_b."""
    rec = Recorder(None)
    cell = KinematicCell(_two_boards(first))
    res = run_loop(cell, "cut(cucumber, knife)", ontology, knowledge=knowledge, layer="symbolic",
                   max_depth=3, recorder=rec)
    assert res.status == "done", res.reason
    assert res.symbolic_plans[-1] == ["place(cucumber, table, board_b)", "cut(cucumber, knife)"]
    if res.symbolic_plans[0][0].endswith("board_a)"):
        assert res.symbolic_replans == 1 and len(res.symbolic_plans) == 2
        assert any("replanning the symbolic level without placing cucumber on board_a" in line
                   for line in rec.lines)
    else:
        assert res.symbolic_replans == 0
    assert ["cucumber", "board_b"] in cell.perceive().relations()["on"]


def test_some_order_needs_the_symbolic_replan(ontology, knowledge):
    """The parametrised test above is not vacuous: in at least one order the first symbolic
    plan picks the blocked board (the symbolic level cannot see towers)."""
    firsts = []
    for first in ("board_a", "board_b"):
        res = run_loop(KinematicCell(_two_boards(first)), "cut(cucumber, knife)", ontology,
                       knowledge=knowledge, layer="symbolic", max_depth=3)
        firsts.append(res.symbolic_replans)
    assert max(firsts) == 1


def test_the_merged_layer_chooses_the_free_board_itself(ontology, knowledge):
    """The merged planner finds board_b itself (its search sees both boards)."""
    res = run_loop(KinematicCell(_two_boards("board_a")), "cut(cucumber, knife)", ontology,
                   knowledge=knowledge, max_depth=3)
    assert res.status == "done"
    assert [e["action"] for e in res.executed] == ["put_on_top(cucumber, board_b)",
                                                   "cut(cucumber, knife)"]


def test_no_symbolic_plan_is_reported(ontology, knowledge):
    scene = scene_from_dict({"objects": ["table", "cucumber", "knife_holder", "knife"],
                             "supports": ["table"],
                             "relations": ["cucumber on table", "knife_holder on table",
                                           "knife on knife_holder"]})
    res = run_loop(KinematicCell(scene), "cut(cucumber, knife)", ontology, knowledge=knowledge,
                   layer="symbolic", symbolic_planner="native")
    assert res.status == "no_plan" and "no symbolic plan" in res.reason
    assert res.executed == []


def test_run_cli_recipe_symbolic_json(capsys):
    rc = main(["run", str(EXAMPLES / "fruit_salad.yaml"), "--knowledge", "--recipe",
               "prepare_dinner", "--layer", "symbolic", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and data["status"] == "done"
    assert data["symbolic_plans"][0][0] == "place(apple, table, cutting_board)"
    assert data["symbolic_replans"] == 0
