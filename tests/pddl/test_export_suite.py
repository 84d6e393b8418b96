"""``secplan pddl export --suite``: one domain serves every problem of a suite (IPC layout),
and the exported files read like a domain file."""

from __future__ import annotations

import re
from pathlib import Path

from secplan.cli.main import main
from secplan.pddl.planners import run_planner


def _lines(path: Path) -> list[str]:
    return path.read_text().splitlines()


def test_one_domain_serves_every_problem_of_a_suite(tmp_path):
    suite, out = tmp_path / "suite", tmp_path / "ipc"
    assert main(["suite", "generate", "--n", "5", "--seed", "2", "--family", "tower,clutter",
                 "--objects", "3-4", "-o", str(suite)]) == 0
    assert main(["pddl", "export", "--suite", str(suite), "-o", str(out)]) == 0
    index = [ln.split() for ln in _lines(out / "index.txt")[1:]]
    assert [pid for pid, *_ in index] == ["p01", "p02", "p03", "p04", "p05"]
    assert {dom for _, dom, _ in index} == {"domain.pddl"}  # no knowledge rules: one domain
    for pid, dom, _scene in index:
        r = run_planner("fast-downward-opt", out / dom, out / f"{pid}.pddl", timeout=120)
        assert r.status in ("solved", "unsolvable"), (pid, r.message)


def test_the_domain_reads_like_a_domain_file(tmp_path):
    assert main(["pddl", "export", "examples/board_onto_plate.yaml", "-o", str(tmp_path)]) == 0
    lines = _lines(tmp_path / "domain.pddl")
    assert max(len(ln) for ln in lines) <= 120
    text = "\n".join(lines)
    assert not re.search(r"-c\d+\b", text)  # no fresh-numbered derived predicates
    heads = [k for k, ln in enumerate(lines) if ln.startswith("  (:action ")]
    assert heads and all(re.match(r"  ; \w+ \(action \d+, ", lines[k - 1]) for k in heads)
    problem = (tmp_path / "problem.pddl").read_text()
    assert "(target-put_on_top cutting_board plate)" in problem  # the goal: in the problem only
    assert "cutting_board" not in text and "plate" not in text


def test_grounded_export_has_no_axioms(tmp_path):
    assert main(["pddl", "export", "examples/board_onto_plate.yaml", "--encoding", "grounded",
                 "-o", str(tmp_path)]) == 0
    text = (tmp_path / "domain.pddl").read_text()
    assert ":derived" not in text and ":conditional-effects" not in text
