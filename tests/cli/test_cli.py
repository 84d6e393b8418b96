"""The secplan command line: exit codes, JSON, messages, files."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from secplan.cli.main import main

EX = Path(__file__).resolve().parents[2] / "examples"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_help_lists_commands_and_examples(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--help"])
    out = capsys.readouterr().out
    assert e.value.code == 0
    for cmd in ("plan", "affordance", "ontology", "demo", "scene"):
        assert cmd in out
    assert "examples:" in out


def test_plan_help_has_examples(capsys):
    with pytest.raises(SystemExit):
        main(["plan", "--help"])
    assert "exit status: 0 solved" in capsys.readouterr().out


def test_demo_prints_the_thesis_plans(capsys):
    code, out, _ = run(capsys, "demo")
    assert code == 0
    assert "1. put_on_top(red_apple, table)\n  2. put_on_top(green_apple, table)" in out
    assert "2. pour(bottle, bowl)" in out
    assert "2. put_on_top(cucumber, cutting_board)\n  3. cut(cucumber, knife)" in out


def test_plan_json_shape(capsys):
    code, out, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--goal",
                       "put_on_top(cutting_board, plate)", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["status"] == "solved"
    assert [s["action"] for s in data["plan"]] == ["put_on_top"] * 3
    assert data["plan"][0]["roles"]["main"] == "red_apple"
    assert data["plan"][0]["roles"]["secondary"] == "table"
    assert {"objects": "red_apple-cutting_board", "from": "T", "to": "N"} in data["plan"][0]["changed"]
    assert set(data["final"]) == {"on", "beside", "absent"}
    assert set(data["stats"]) >= {"expanded", "generated", "seconds"}


def test_plan_uses_the_scene_goal(capsys):
    code, out, _ = run(capsys, "plan", EX / "pour_into_bowl.yaml")
    assert code == 0 and "pour(bottle, bowl)" in out


def test_no_plan_exits_1_and_names_the_limit(capsys):
    code, out, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--max-depth", "2")
    assert code == 1 and "max-depth limit" in out
    code, out, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--max-depth", "2", "--json")
    data = json.loads(out)
    assert data["status"] == "limit" and data["limit"] == "max-depth" and data["plan"] == []


@pytest.mark.parametrize("argv,match", [
    (["plan", EX / "board_onto_plate.yaml", "--goal", "put_on_top(table, plate)"], "support"),
    (["plan", EX / "board_onto_plate.yaml", "--goal", "fly(plate)"], "unknown action"),
    (["plan", "missing.yaml", "--goal", "push(a)"], "no such file"),
    (["plan", EX / "board_onto_plate.yaml", "--max-depth", "0"], "--max-depth"),
    (["plan", EX / "board_onto_plate.yaml", "--render", "x.gif"], "--render"),
    (["affordance", EX / "board_onto_plate.yaml", "--main", "plate_"], "did you mean 'plate'"),
    (["ontology", "show", "fly"], "unknown action"),
    (["plan", EX / "board_onto_plate.yaml", "--ontology", "nope.yaml"], "no such file"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, match):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert err.startswith("secplan: error: ") and match in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_ontology_overlay_changes_the_plan(capsys, tmp_path):
    # forbid pick and place: the apples cannot leave the board, since a push moves an
    # object along its support (docs/semantics.md, "Pushes"), so the board stays loaded
    over = tmp_path / "no_pick.yaml"
    over.write_text("actions:\n  - id: put_on_top\n    intermediate: false\n")
    code, out, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--ontology", over, "--json")
    data = json.loads(out)
    assert code == 1 and data["status"] == "unsolvable" and data["plan"] == []
    # ... while pushing the red apple to the pedestal along the table needs no pick at all
    code, out, _ = run(capsys, "plan", EX / "push_apple_to_pedestal.yaml", "--ontology", over,
                       "--json")
    assert code == 0 and [s["action"] for s in json.loads(out)["plan"]] == ["push_together"]


def test_render_writes_a_picture(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    target = tmp_path / "plan.svg"
    code, _, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--render", target)
    assert code == 0
    text = target.read_text()
    assert text.lstrip().startswith("<?xml") and "<svg" in text
    assert not list(tmp_path.glob(".*.tmp"))  # the atomic write left nothing behind


def test_affordance_json(capsys):
    code, out, _ = run(capsys, "affordance", EX / "cut_cucumber.yaml", "--main", "cucumber",
                       "--secondary", "knife", "--json")
    data = json.loads(out)
    assert code == 0
    by_id = {a["action"]: a for a in data["actions"]}
    assert len(by_id) == 32
    assert by_id["cut"]["verdict"] == "allowed"
    assert by_id["stir"]["verdict"] == "needs_knowledge"
    assert by_id["push_apart"]["verdict"] == "denied" and by_id["push_apart"]["reasons"]


def test_scene_show(capsys):
    code, out, _ = run(capsys, "scene", "show", EX / "board_onto_plate.yaml", "--object", "cutting_board")
    assert code == 0 and "structure 3: cutting_board on table, green_apple" in out


def test_ontology_table_markdown(capsys):
    code, out, _ = run(capsys, "ontology", "table", "--markdown")
    assert code == 0
    assert "| 23 | Put on top | put_on_top | X X - | X X - (secondary) | X X - |" in out


def test_ontology_lint_builtin_is_clean(capsys):
    code, out, _ = run(capsys, "ontology", "lint")
    assert code == 0 and "32 actions, no problems" in out


def test_ontology_lint_reports_problems(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("actions:\n  - id: push\n    structure_post: [no, no, yes]\n")
    code, out, _ = run(capsys, "ontology", "lint", bad)
    assert code == 1 and "Table 3.4 does not allow for push" in out
    bad.write_text("actions:\n  - id: push\n    changes_structure: true\n")
    code, out, _ = run(capsys, "ontology", "lint", bad, "--json")
    assert code == 1
    assert "changes_structure" in json.loads(out)["files"][0]["problems"][0]["message"]


def test_ontology_show_json(capsys):
    code, out, _ = run(capsys, "ontology", "show", "pick and place", "--json")
    data = json.loads(out)
    assert data["id"] == "put_on_top" and data["sec"]["main-secondary"] == "N N N T T"


def test_python_dash_m(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "secplan", "plan", str(EX / "cut_cucumber.yaml"),
                           "--knowledge", "--json"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert len(json.loads(proc.stdout)["plan"]) == 3
