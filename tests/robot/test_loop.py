"""The action-perception loop on the kinematic cell: the four thesis scenarios and faults."""

from __future__ import annotations

import argparse
import json

import pytest
from conftest import EXAMPLES
from secplan.robot.faults import parse_fault
from secplan.robot.kinematic import KinematicCell
from secplan.robot.loop import Recorder, run_loop
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene

from secplan.errors import InputError

SCENARIOS = ["board_onto_plate", "cut_cucumber", "pour_into_bowl", "push_apple_to_pedestal"]


def _run(name, ontology, knowledge=None, inject=None, **kw):
    scene = load_scene(EXAMPLES / f"{name}.yaml")
    cell = KinematicCell(scene)
    fault = parse_fault(inject, scene.names) if inject else None
    return scene, cell, run_loop(cell, scene.goal, ontology, knowledge=knowledge, fault=fault, **kw)


@pytest.mark.parametrize("name", SCENARIOS)
def test_scenarios_reach_their_goal(name, ontology):
    scene, cell, res = _run(name, ontology)
    assert res.status == "done", res.reason
    assert res.replans == 0 and all(e["ok"] for e in res.executed)
    predicted = plan(scene, scene.goal, ontology)
    assert [e["action"] for e in res.executed] == [s.label() for s in predicted.plan]
    # the final *perceived* scene is the planner's final scene
    assert res.final == predicted.to_json()["final"]
    assert cell.perceive().relations() == res.final


def test_cut_with_knowledge_is_the_thesis_plan(ontology, knowledge):
    _s, cell, res = _run("cut_cucumber", ontology, knowledge)
    assert res.status == "done"
    assert [e["action"] for e in res.executed] == [
        "put_on_top(green_apple, table)", "put_on_top(cucumber, cutting_board)", "cut(cucumber, knife)"]
    assert ["cucumber", "cucumber_piece1"] in res.final["beside"]


def test_missed_cut_piece_replans_a_single_cut(ontology, knowledge):
    _s, cell, res = _run("cut_cucumber", ontology, knowledge, "miss-cut-piece")
    assert res.status == "done"
    assert res.replans == 1
    assert res.plans[1] == ["cut(cucumber, knife)"]  # as in the thesis, Sec. 3.3.3
    failed = [e for e in res.executed if not e["ok"]]
    assert len(failed) == 1 and "piece-main" in failed[0]["reason"]


def test_dropped_object_is_replanned(ontology):
    _s, cell, res = _run("board_onto_plate", ontology, inject="drop:cutting_board")
    assert res.status == "done" and res.replans == 1
    bad = [e for e in res.executed if not e["ok"]]
    assert bad[0]["action"] == "put_on_top(cutting_board, plate)"
    assert "hand-main" in bad[0]["reason"]
    assert ["cutting_board", "plate"] in res.final["on"]


def test_external_push_is_noticed_and_replanned(ontology):
    _s, cell, res = _run("push_apple_to_pedestal", ontology, inject="push:red_apple")
    assert res.status == "done" and res.replans == 1
    assert res.plans[1] == ["push_apart(red_apple, pedestal)", "push_together(red_apple, pedestal)"]


def test_external_push_between_actions_is_replanned(ontology):
    rec = Recorder(None)
    _s, cell, res = _run("board_onto_plate", ontology, inject="push:plate", recorder=rec)
    assert any(line.startswith("external push") for line in rec.lines)
    assert any("differs from the plan's expectation" in line for line in rec.lines)
    assert res.replans >= 1
    assert res.status == "done" and ["cutting_board", "plate"] in res.final["on"]


def test_unreachable_object_escalates(ontology):
    _s, cell, res = _run("board_onto_plate", ontology, inject="unreachable:plate")
    assert res.status == "unreachable"
    assert "plate" in res.reason and "reaches 0.80 m" in res.reason


def test_no_plan_is_reported(ontology, tmp_path):
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    res = run_loop(KinematicCell(scene), scene.goal, ontology, max_depth=1)
    assert res.status == "no_plan" and "no plan" in res.reason and "limit" in res.reason


def test_fault_names_are_checked():
    with pytest.raises(InputError, match="unknown fault"):
        parse_fault("explode", ["a"])
    with pytest.raises(InputError, match="needs an object"):
        parse_fault("drop", ["a"])
    with pytest.raises(InputError, match="unknown object 'b'"):
        parse_fault("drop:b", ["a"])


def _cli(argv):
    from secplan.robot.cli import register

    from secplan.cli.main import _common_parser

    parser = argparse.ArgumentParser(prog="secplan")
    sub = parser.add_subparsers()
    register(sub, _common_parser())
    args = parser.parse_args(argv)
    return args.func(args)


def test_cli_json_and_record(tmp_path, capsys):
    out = tmp_path / "rec"
    rc = _cli(["run", str(EXAMPLES / "cut_cucumber.yaml"), "--knowledge", "--inject",
               "miss-cut-piece", "--json", "--record", str(out)])
    data = json.loads(capsys.readouterr().out)
    assert rc == 0 and data["status"] == "done" and data["replans"] == 1
    assert set(data) >= {"status", "executed", "replans", "final"}
    assert (out / "log.txt").exists() and (out / "plan_2.json").exists()
    assert list(out.glob("*.png")) and list(out.glob("sec_*.json"))
    png = next(out.glob("*.png")).read_bytes()
    assert png.startswith(b"\x89PNG")


def test_cli_exit_codes(capsys):
    assert _cli(["run", str(EXAMPLES / "board_onto_plate.yaml"), "--inject", "unreachable:plate"]) == 1
    assert "unreachable" in capsys.readouterr().out
    with pytest.raises(InputError, match="^fault: "):
        _cli(["run", str(EXAMPLES / "board_onto_plate.yaml"), "--inject", "drop:unicorn"])
