"""``secplan plan`` with relational and sequence goals, the search variants and their JSON."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from secplan.cli.main import main

EX = Path(__file__).resolve().parents[2] / "examples"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_relational_goal_from_the_cli(capsys):
    code, out, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--goal",
                       "on(cutting_board, plate), on(red_apple, table)", "--json")
    data = json.loads(out)
    assert code == 0 and data["status"] == "solved" and data["optimal"] is True
    assert [s["action"] for s in data["plan"]] == ["put_on_top"] * 3
    assert ["cutting_board", "plate"] in data["final"]["on"]
    assert ["red_apple", "table"] in data["final"]["on"]


def test_sequence_goal_from_the_cli(capsys):
    code, out, _ = run(capsys, "plan", EX / "cut_cucumber.yaml", "--goal",
                       "cut(cucumber, knife); put_on_top(cucumber_piece1, cutting_board)")
    assert code == 0
    steps = [ln.split()[1] for ln in out.splitlines() if ln.strip()[:1].isdigit()]
    assert steps[0] == "cut(cucumber,"
    assert steps[-1] == "put_on_top(cucumber_piece1,"


def test_goal_from_a_yaml_list(tmp_path, capsys):
    text = (EX / "board_onto_plate.yaml").read_text().replace(
        "goal: put_on_top(cutting_board, plate)",
        "goal:\n  - put_on_top(red_apple, plate)\n  - [\"on(green_apple, red_apple)\"]")
    scene = tmp_path / "scene.yaml"
    scene.write_text(text)
    code, out, err = run(capsys, "plan", scene, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["goal"] == "put_on_top(red_apple, plate); on(green_apple, red_apple)"
    assert ["green_apple", "red_apple"] in data["final"]["on"]


@pytest.mark.parametrize("goal,match", [
    ("on(cutting_board)", "on takes 2 object"),
    ("on(cutting_board, plat)", "did you mean 'plate'"),
    ("put_on_top(red_apple, plate), on(a, b)", "not a relation"),
    ("put_on_top(red_apple, plate);", "empty stage"),
    ("put_on_top(red_apple_piece1, plate)", "unknown object"),
    ("   ", "empty goal"),
])
def test_bad_goals_are_input_errors(capsys, goal, match):
    code, _, err = run(capsys, "plan", EX / "board_onto_plate.yaml", "--goal", goal)
    assert code == 2 and match in err and len(err.strip().splitlines()) == 1


def test_anytime_prints_plans_as_it_finds_them(capsys):
    code, out, _ = run(capsys, "plan", EX / "kitchen_tray.yaml", "--search", "anytime",
                       "--max-depth", "12")
    assert code == 0
    assert "found a plan of 10 action(s)" in out
    assert "10 action(s), 20 changed relation(s)" in out and "not proven optimal" not in out


def test_anytime_json_has_optimal_and_bound(capsys):
    code, out, _ = run(capsys, "plan", EX / "kitchen_tray.yaml", "--search", "anytime",
                       "--max-depth", "12", "--json")
    data = json.loads(out)
    assert code == 0 and data["optimal"] is True and data["bound"] == 10
    assert data["improvements"][0]["length"] == 10


def test_greedy_is_not_claimed_optimal(capsys):
    code, out, _ = run(capsys, "plan", EX / "kitchen_tray.yaml", "--search", "greedy", "--json",
                       "--max-depth", "30")
    data = json.loads(out)
    assert code == 0 and data["optimal"] is False


@pytest.mark.parametrize("argv,match", [
    (["--weight", "0.5", "--search", "wastar"], "--weight"),
    (["--timeout", "nan"], "--timeout"),
    (["--all", "--search", "greedy"], "--all"),
])
def test_bad_search_options(capsys, argv, match):
    code, _, err = run(capsys, "plan", EX / "board_onto_plate.yaml", *argv)
    assert code == 2 and match in err


def test_render_says_what_it_wrote_and_when_there_is_nothing_to_draw(tmp_path, capsys):
    out = tmp_path / "plan.svg"
    code, stdout, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--render", out, "-q")
    assert code == 0 and out.exists() and stdout.strip().endswith(f"wrote {out}")
    none = tmp_path / "none.svg"
    code, stdout, _ = run(capsys, "plan", EX / "board_onto_plate.yaml", "--render", none,
                          "--max-depth", "2", "-q")
    assert code == 1 and not none.exists() and "no plan to draw" in stdout


def test_an_unwritable_render_path_fails_before_planning(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, stdout, err = run(capsys, "plan", EX / "kitchen_tray.yaml", "--render",
                            blocker / "plan.svg", "-q")
    assert code == 2 and stdout == "" and "cannot write" in err
    assert len(err.strip().splitlines()) == 1
