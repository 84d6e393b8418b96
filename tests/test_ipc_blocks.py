"""benchmarks/ipc_blocks.py: its plan check catches bad plans, bad arguments exit 2."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

import ipc_blocks  # noqa: E402


def _solve(name: str):
    from secplan.sec.blocksworld import read_problem
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    problem = read_problem(ipc_blocks.DATA / f"{name}.pddl")
    scene = load_scene(ipc_blocks.DATA / f"{name}.yaml")
    kw, _rank = ipc_blocks.plan_kwargs(len(problem.blocks), 30.0, None)
    r = plan(scene, scene.goal, load_ontology(), **kw)
    assert r.solved
    return problem, scene, r


def test_the_replay_accepts_the_plan_and_rejects_sabotaged_ones():
    problem, scene, r = _solve("probBLOCKS-4-0")
    assert ipc_blocks.replay(scene, r.plan, problem.goal) == []
    short = ipc_blocks.replay(scene, r.plan[:-1], problem.goal)
    assert short and "lacks" in short[-1]
    swapped = ipc_blocks.replay(scene, r.plan[::-1], problem.goal)
    assert swapped and swapped[0].startswith("step 1")


def test_one_problem_without_fd_is_solved_valid_and_at_the_optimum(capsys):
    assert ipc_blocks.main(["--problems", "probBLOCKS-4-0", "--no-fd", "--no-write"]) == 0
    out = capsys.readouterr().out
    row = next(ln for ln in out.splitlines() if ln.startswith("| probBLOCKS-4-0 |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    optimum = ipc_blocks.load_optima().get("probBLOCKS-4-0")
    if optimum is not None:
        assert cells[2] == str(optimum) and cells[3] == str(optimum)
        assert cells[-1] == "agree"


def test_agreement_words():
    sp = {"length": 5, "problems": []}
    fd = {"status": "solved", "moves": 5}
    assert ipc_blocks.agreement(sp, fd, 5) == "agree"
    assert ipc_blocks.agreement({**sp, "length": 6}, fd, 5) == "secplan +1"
    assert ipc_blocks.agreement({**sp, "length": None}, fd, None) == "FD only"
    assert ipc_blocks.agreement({**sp, "length": None}, {"status": "timeout"}, None) == "neither"
    assert ipc_blocks.agreement({**sp, "length": None}, {"status": "timeout"}, 5) == "neither"
    assert ipc_blocks.agreement(sp, {"status": "timeout"}, None) == "secplan only"
    assert ipc_blocks.agreement({**sp, "length": 7}, fd, None) == "secplan +2 vs FD"
    assert ipc_blocks.agreement(sp, {"status": "solved", "moves": 6}, 5) == "FD +1 vs optimum"
    assert ipc_blocks.agreement({**sp, "problems": ["x"]}, fd, 5) == "invalid"


@pytest.mark.parametrize("argv,words", [
    (["--problems", "probBLOCKS-99-0"], "--problems: unknown problem 'probBLOCKS-99-0'"),
    (["--max-nodes", "0"], "--max-nodes: expected a positive number"),
    (["--convert", "/nonexistent/folder"], "--convert: /nonexistent/folder is not a folder"),
])
def test_bad_arguments_are_one_line_errors_with_exit_2(capsys, argv, words):
    assert ipc_blocks.main([*argv, "--no-fd", "--no-write"]) == 2
    err = capsys.readouterr().err.strip()
    assert words in err and "\n" not in err


def test_a_bad_timeout_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        ipc_blocks.main(["--timeout", "0"])
    assert e.value.code == 2
    assert "--timeout: expected seconds > 0" in capsys.readouterr().err
