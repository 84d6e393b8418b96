"""``plan --recipe`` through both layers, the symbolic one included (the recipes themselves:
tests/sec/test_recipes.py)."""

from __future__ import annotations

import json

import pytest
from conftest import EXAMPLES

from secplan.cli.main import main


def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("layer", ["merged", "symbolic"])
def test_cli_cucumber_json_in_both_layers(capsys, layer):
    code, out, _err = _cli(capsys, "plan", EXAMPLES / "cut_cucumber.yaml", "--knowledge",
                           "--goal", "cut(cucumber, knife)", "--layer", layer, "--json")
    data = json.loads(out)
    assert code == 0 and data["layer"] == layer
    labels = [f"{s['action']}({', '.join(s['args'].values())})" for s in data["plan"]]
    assert labels == ["put_on_top(green_apple, table)", "put_on_top(cucumber, cutting_board)",
                      "cut(cucumber, knife)"]  # thesis Sec. 3.3.3, with knowledge
    if layer == "symbolic":
        assert data["symbolic"]["planner"] == "fast-downward"
        assert data["symbolic"]["plan"] == ["place(cucumber, table, cutting_board)",
                                            "cut(cucumber, knife)"]
        assert data["symbolic"]["targets"] == ["put_on_top(cucumber, cutting_board)",
                                               "cut(cucumber, knife)"]
    else:
        assert data["symbolic"] is None


@pytest.mark.parametrize("planner", ["native", "pyperplan"])
def test_cli_three_level_recipe(capsys, planner):
    code, out, _err = _cli(capsys, "plan", EXAMPLES / "fruit_salad.yaml", "--knowledge",
                           "--recipe", "prepare_dinner", "--layer", "symbolic",
                           "--symbolic-planner", planner)
    assert code == 0
    assert "symbolic plan (" + planner in out
    for k, step in enumerate(["put_on_top(lemon, table)", "put_on_top(apple, cutting_board)",
                              "cut(apple, knife)", "put_on_top(apple_piece1, bowl)"], 1):
        assert f"  {k}. {step}" in out


def test_cli_symbolic_unsolvable_exits_1(capsys, tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("objects: [table, cucumber, knife_holder, knife]\nsupports: [table]\n"
                     "relations: [cucumber on table, knife_holder on table, knife on knife_holder]\n")
    code, out, _ = _cli(capsys, "plan", scene, "--knowledge", "--goal", "cut(cucumber, knife)",
                        "--layer", "symbolic", "--json")
    data = json.loads(out)
    assert code == 1 and data["status"] == "unsolvable" and data["symbolic"]["status"] == "unsolvable"


@pytest.mark.parametrize("layer", ["merged", "symbolic"])
def test_cucumber_recipe_is_the_thesis_plan(capsys, layer):
    code, out, _err = _cli(capsys, "plan", EXAMPLES / "cut_cucumber.yaml", "--knowledge",
                           "--recipe", "cut_cucumber", "--layer", layer, "--json")
    data = json.loads(out)
    assert code == 0
    assert [f"{s['action']}({', '.join(s['args'].values())})" for s in data["plan"]] == [
        "put_on_top(green_apple, table)", "put_on_top(cucumber, cutting_board)",
        "cut(cucumber, knife)"]
