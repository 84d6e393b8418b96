"""The plugin's commands: files written, exit codes, one-line errors."""

from __future__ import annotations

from pathlib import Path

from secplan.cli.main import main

EX = Path(__file__).resolve().parents[2] / "examples"


def test_export_writes_domain_and_problem(tmp_path, capsys):
    assert main(["pddl", "export", str(EX / "cut_cucumber.yaml"), "--knowledge", "-o", str(tmp_path)]) == 0
    assert "(define (domain secplan-knowledge)" in (tmp_path / "domain.pddl").read_text()
    prob = (tmp_path / "problem.pddl").read_text()
    assert "(target-cut cucumber knife)" in prob and "; name cucumber_piece1 cucumber_piece1" in prob


def test_export_domain_only(tmp_path):
    assert main(["pddl", "export", "--domain-only", "-o", str(tmp_path)]) == 0
    assert (tmp_path / "domain.pddl").exists() and not (tmp_path / "problem.pddl").exists()


def test_bad_inputs_exit_2_with_one_line(tmp_path, capsys):
    assert main(["pddl", "export", str(tmp_path / "nope.yaml"), "-o", str(tmp_path)]) == 2
    assert main(["pddl", "export", str(EX / "cut_cucumber.yaml"), "--goal", "cut(cucumber, sword)",
                 "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("secplan: error:") for line in err)
    assert "sword" in err[1]
    assert not (tmp_path / "domain.pddl").exists()  # nothing half-written
    assert main(["crosscheck", str(EX / "cut_cucumber.yaml"), "--planners", "ff"]) == 2


def test_validate_exit_codes(tmp_path, capsys):
    good = tmp_path / "good.plan"
    good.write_text("(put_on_top red_apple table)\n(goal-pour bottle bowl)\n")
    scene = str(EX / "pour_into_bowl.yaml")
    assert main(["validate", scene, str(good)]) == 0
    bad = tmp_path / "bad.plan"
    bad.write_text("(goal-pour bottle bowl)\n")
    assert main(["validate", scene, str(bad)]) == 1
    assert "invalid at step 1 pour(bottle, bowl)" in capsys.readouterr().out
    assert main(["validate", scene, str(tmp_path / "missing.plan")]) == 2


def test_suite_generate_writes_manifest(tmp_path):
    assert main(["suite", "generate", "--n", "6", "--seed", "2", "-o", str(tmp_path)]) == 0
    import yaml

    man = yaml.safe_load((tmp_path / "suite.yaml").read_text())
    assert len(man["problems"]) == 6
    assert all((tmp_path / e["scene"]).exists() for e in man["problems"])
    assert main(["suite", "generate", "--n", "0", "-o", str(tmp_path)]) == 2
