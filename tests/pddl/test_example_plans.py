"""The shipped examples/*.plan files: the native planner's plans, valid for their scenes."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from secplan.cli.main import main
from secplan.pddl.example_plans import EXAMPLE_PLANS
from secplan.pddl.example_plans import main as check_plans

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "examples"


def test_every_shipped_plan_is_listed_and_current(capsys):
    assert sorted(p.name for p in EX.glob("*.plan")) == sorted(EXAMPLE_PLANS)
    assert check_plans(["--check"]) == 0, capsys.readouterr().err  # = the planner's plan now


@pytest.mark.parametrize("name", sorted(EXAMPLE_PLANS))
def test_validate_accepts_each_shipped_plan(capsys, name):
    scene, knowledge = EXAMPLE_PLANS[name]
    argv = ["validate", str(EX / scene), str(EX / name)] + (["--knowledge"] if knowledge else [])
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert out.startswith("valid"), out
    # the header says how to check it, and that command is the one just run
    assert f"secplan validate examples/{scene} examples/{name}" in (EX / name).read_text()


def test_the_knowledge_plan_needs_the_rules(capsys):
    """With the rules, the one-step SEC-level plan is refused (the cucumber must be on the
    cutting board first): the files are plans of their own problems, not of any."""
    code = main(["validate", str(EX / "cut_cucumber.yaml"), str(EX / "cut_cucumber.plan"),
                 "--knowledge"])
    assert code == 1, capsys.readouterr().out


def test_plans_are_package_data():
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    assert "*.plan" in data["secplan.examples"]
