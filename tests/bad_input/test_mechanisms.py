"""The mechanisms behind the corpus, checked directly (library level, no CLI round trip)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from secplan.errors import InputError

REPO = Path(__file__).resolve().parents[2]


def test_atomic_write_failure_names_the_path_and_leaves_nothing(tmp_path):
    from secplan.atomic import write_text

    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match=r"file/a/b\.txt: cannot write: .*is a file"):
        write_text(tmp_path / "file" / "a" / "b.txt", "data")
    ro = tmp_path / "ro"
    ro.mkdir()
    if os.geteuid() != 0:  # root writes anywhere; /sys refuses everyone
        ro.chmod(0o500)
        with pytest.raises(InputError, match="cannot write"):
            write_text(ro / "new" / "x.txt", "data")
    with pytest.raises(InputError, match=r"/sys/secplan-x/y\.txt: cannot write"):
        write_text("/sys/secplan-x/y.txt", "data")
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["file", "ro"]


def test_atomic_write_removes_the_folders_it_made_when_the_writer_fails(tmp_path):
    from secplan.atomic import atomic_open

    with pytest.raises(RuntimeError):
        with atomic_open(tmp_path / "a" / "b" / "c.txt") as fh:
            fh.write("half")
            raise RuntimeError("the caller failed mid-write")
    assert list(tmp_path.iterdir()) == []


def test_expanded_size_counts_nodes_not_references():
    from secplan.sec import yamlio

    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 8):  # 9^7 ~ 4.8e6 nodes from 63 references
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]")
    with pytest.raises(InputError, match="expands to more than 1000000 nodes"):
        yamlio.loads("\n".join(lines), "bomb.yaml")
    many = "base: &b [1, 2]\n" + "".join(f"k{i}: *b\n" for i in range(5000))  # 5000 aliases, small
    assert len(yamlio.loads(many, "many.yaml")) == 5001


def test_library_errors_name_the_argument_and_the_cli_maps_them():
    import argparse

    import secplan
    from secplan.cli.main import cli_message

    scene = secplan.load_scene(REPO / "examples" / "board_onto_plate.yaml")
    with pytest.raises(InputError, match=r"^goal: unknown object 'x'"):
        secplan.plan(scene, "put_on_top(x, plate)", secplan.load_ontology())
    ns = argparse.Namespace(goal="put_on_top(x, plate)", scene="s.yaml")
    assert cli_message("goal: unknown object 'x'", ns) == "--goal: unknown object 'x'"
    assert cli_message("goal stage 2: bad", ns) == "--goal stage 2: bad"
    ns.goal = None  # the value came from the scene file's goal:
    assert cli_message("goal: unknown object 'x'", ns).startswith("s.yaml")
    assert cli_message("objects: duplicate", ns) == "objects: duplicate"


def test_crosscheck_exits_1_when_a_planner_fails(monkeypatch, capsys):
    import secplan.pddl.batch as batch
    import secplan.pddl.crosscheck as cc
    from secplan.cli.main import main

    def fake(cases, planners, **kw):
        return iter([(i, cc.CaseResult(c.name, 5, c.goal, False,
                                       {"status": "solved", "length": 3, "seconds": 0.0, "plan": []},
                                       {p: {"status": "error", "length": None, "cost": None,
                                            "seconds": 0.0, "message": "translator crashed"}
                                        for p in planners}, verdict="undecided"))
                     for i, c in enumerate(cases)])

    monkeypatch.setattr(batch, "iter_crosscheck", fake)
    assert main(["crosscheck", str(REPO / "examples" / "board_onto_plate.yaml")]) == 1
    assert "fast-downward-opt failed: translator crashed" in capsys.readouterr().err


def test_knowledge_switch_takes_no_value_and_equals_form_names_a_file():
    from secplan.cli.main import build_parser
    from secplan.cli.common import split_knowledge_equals

    parser = build_parser()
    args = parser.parse_args(["validate", "s.yaml", "--knowledge", "p.plan"])
    assert (args.scene, args.plan, args.knowledge) == ("s.yaml", "p.plan", "default")
    args = parser.parse_args(split_knowledge_equals(["validate", "s.yaml", "p.plan", "--knowledge=r.yaml"]))
    assert args.knowledge == "r.yaml"
    args = parser.parse_args(["plan", "s.yaml", "--knowledge-file", "r.yaml"])
    assert args.knowledge == "r.yaml"


def test_lint_reports_every_problem_with_its_line_and_column(tmp_path):
    from secplan.sec.lint import lint_files

    p = tmp_path / "mine.yaml"
    p.write_text("actions:\n  - id: push\n    structure_pree: {}\n  - id: punch\n    sec:\n"
                 "      hand-mian: N T N\n      main-main_support: T T T\n  - id: push\n")
    probs = lint_files([str(p)])["files"][0]["problems"]
    got = [(d["where"].removeprefix(str(p)), d["message"]) for d in probs]
    # (sec merges key by key: punch keeps its hand-main row, so the misspelt row is the one
    # problem of its sec; replacing the whole field used to add "the hand must touch main")
    assert [w for w, _ in got] == [":3:5", ":6:7", ":8:9"], got
    assert "did you mean 'structure_pre'" in got[0][1]
    assert "did you mean 'main'" in got[1][1]
    assert "duplicate id 'push'" in got[2][1]


@pytest.mark.parametrize("shape", ["flow", "block", "mapping"])
def test_nesting_is_bounded_at_the_first_level_too_many(shape):
    import time

    from secplan.sec import yamlio

    def doc(depth: int) -> str:
        if shape == "flow":
            return "a: " + "[" * depth + "1" + "]" * depth + "\n"
        if shape == "mapping":
            return "a: " + "{b: " * depth + "1" + "}" * depth + "\n"
        return "a:\n" + "".join("  " * i + "-\n" for i in range(1, depth + 1))

    inner = yamlio.MAX_DEPTH - 2  # the root mapping and 'a' take two levels
    assert yamlio.loads(doc(inner), "ok.yaml") is not None
    t0 = time.process_time()
    with pytest.raises(InputError, match=r"deep\.yaml:\d+:\d+: invalid YAML: nested more than"):
        yamlio.loads(doc((5 if shape == "block" else 50) * yamlio.MAX_DEPTH), "deep.yaml")
    # the scanner's read-ahead is quadratic in flow depth: the bound must stop it early
    assert time.process_time() - t0 < 2.0
