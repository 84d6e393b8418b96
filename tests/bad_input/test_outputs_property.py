"""The output rule as a property (docs/reliability.md, "Outputs"): for every sub-command that
writes - enumerated from the full parser, plugins included, so a new command is covered
automatically - an output path chosen from the command's own inputs or an alias of one (the
same path, ``./x``, a symbolic link, a hard link, a folder holding it) is refused with exit 2
and one line, and every input is byte-identical afterwards.

Commands without inputs (``suite generate``, ``geometry synth``, ``evo render``) are run
into a folder that holds a file they would write: without ``--force`` that is refused too.
A writing command without a recipe below fails :func:`test_every_writing_command_has_a_recipe`.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cli_commands import leaves
from secplan.cli.main import build_parser, main
from secplan.outputs import output_actions

REPO = Path(__file__).resolve().parents[2]
BOARD = REPO / "examples" / "board_onto_plate.yaml"
PARSER = build_parser()


WRITING = {cmd: p for cmd, p in leaves(PARSER) if output_actions(p)}


# --- recipes: tiny inputs and an argv for each writing command ----------------------------
# A recipe gets a fresh folder (the working directory) and returns (argv, inputs): argv
# without the output option under test, inputs the files (relative paths) an output may be
# aimed at. A recipe's argv keeps the command cheap and its other outputs out of the way.

def _scene(d: Path, name: str = "scene.yaml") -> str:
    shutil.copy(BOARD, d / name)
    return name


def _plan(d):
    return ["plan", _scene(d, "scene.svg"), "-q"], ["scene.svg"]


def _export(d):
    return ["pddl", "export", _scene(d)], ["scene.yaml"]


def _report(d):
    (d / "r.jsonl").write_text(json.dumps({"task": "x", "status": "ok"}) + "\n")
    return ["report", "r.jsonl"], ["r.jsonl"]


def _crosscheck(d):
    return ["crosscheck", _scene(d), "--planners", "none", "--scheduler", "none"], ["scene.yaml"]


def _run(d):
    return ["run", _scene(d)], ["scene.yaml"]


def _epf(d):
    import numpy as np

    np.save(d / "a.npy", np.arange(64.0).reshape(8, 8))
    return ["epf", "a.npy", "--window", "3", "--scheduler", "none"], ["a.npy"]


def _dataset(d: Path) -> None:
    ds = d / "ds"
    (ds / "images").mkdir(parents=True)
    for name in ("camera.yaml", "times.txt", "imu.txt", "groundtruth.txt"):
        (ds / name).write_text(f"# {name}\n")
    (ds / "images" / "000000.png").write_bytes(b"\x89PNG not really")


def _evo_run(d):
    _dataset(d)
    return ["evo", "run", "ds", "--quiet", "--scheduler", "none"], [
        "ds/groundtruth.txt", "ds/times.txt", "ds/camera.yaml", "ds/images/000000.png"]


def _perceive(d):
    (d / "clouds").mkdir()
    (d / "clouds" / "table.ply").write_text("ply\nformat ascii 1.0\nend_header\n")
    (d / "clouds" / "cup.ply").write_text("ply\nformat ascii 1.0\nend_header\n")
    return ["perceive", "clouds", "--scheduler", "none"], ["clouds/table.ply", "clouds/cup.ply"]


def _suite(d):
    (d / "out").mkdir()
    (d / "out" / "suite.yaml").write_text("seed: 7\nproblems: []\n")
    return ["suite", "generate", "--n", "1"], ["out/suite.yaml"]


def _synth(d):
    (d / "out").mkdir()
    (d / "out" / "truth.yaml").write_text("mine: true\n")
    return ["geometry", "synth"], ["out/truth.yaml"]


def _evo_render(d):
    (d / "out").mkdir()
    (d / "out" / "groundtruth.txt").write_text("# mine\n")
    return ["evo", "render", "--scenario", "line", "--frames", "2", "--quiet"], [
        "out/groundtruth.txt"]


def _play(d):
    (d / "out").mkdir()
    (d / "out" / "episodes.jsonl").write_text("mine\n")
    return ["play", "--episodes", "1"], ["out/episodes.jsonl"]


def _learn(d):
    (d / "t.jsonl").write_text(json.dumps({"supports": ["table"], "attempts": []}) + "\n")
    return ["learn", "t.jsonl"], ["t.jsonl"]


RECIPES = {
    "play": _play, "learn": _learn,
    "plan": _plan, "pddl export": _export, "report": _report, "crosscheck": _crosscheck,
    "run": _run, "epf": _epf, "evo run": _evo_run, "perceive": _perceive,
    "suite generate": _suite, "geometry synth": _synth, "evo render": _evo_render,
}

#: what the one error line says when the rule refuses (or the path is a folder)
REFUSED = re.compile(r"is the input|holds the input|input itself|exists; pass --force|"
                     r"already holds files|is a folder|not a folder|is a file")


def test_every_writing_command_has_a_recipe():
    assert sorted(WRITING) == sorted(RECIPES), "add a recipe for each new writing command"


def _cases():
    for cmd, p in sorted(WRITING.items()):
        for action in output_actions(p):
            yield pytest.param(cmd, action, id=f"{cmd}:{action.option_strings or action.dest}")


def _snapshot(d: Path) -> dict[str, bytes]:
    return {str(f.relative_to(d)): f.read_bytes() for f in sorted(d.rglob("*"))
            if f.is_file() and not f.is_symlink()}


def _output_value(d: Path, action, argv: list[str], target: str, alias: str) -> str:
    """The output path: ``target`` (an input) or an alias of it."""
    spec = action.secplan_output
    src = Path(target)
    if alias == "same":
        return target
    if alias == "dotslash":
        return "./" + target
    if alias == "symlink":
        link = f"link{src.suffix}"
        os.symlink(src.resolve(), d / link)
        return link
    if alias == "hardlink":
        hard = f"hard{src.suffix}"
        os.link(src, d / hard)
        return hard
    # a folder holding it: its own folder, or for an output whose file names are known a
    # folder where one of them is a hard link of the input
    if spec.kind == "dir" and spec.files is not None:
        folder = d / "held"
        folder.mkdir(exist_ok=True)
        ns = PARSER.parse_args([*argv, *_flag(action, str(folder))])
        name = Path(spec.files(ns, str(folder))[0]).name
        os.link(src, folder / name)
        return "held"
    return str(src.parent) if str(src.parent) != "." else "."


def _flag(action, value: str) -> list[str]:
    return [max(action.option_strings, key=len), value] if action.option_strings else [value]


@pytest.mark.parametrize(("cmd", "action"), list(_cases()))
@settings(max_examples=10, deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_an_output_onto_an_input_is_refused_and_the_inputs_stay(cmd, action, data, capsys):
    d = Path(tempfile.mkdtemp(prefix="secplan-out-"))
    cwd = os.getcwd()
    try:
        os.chdir(d)
        argv, inputs = RECIPES[cmd](d)
        target = data.draw(st.sampled_from(inputs), label="input")
        alias = data.draw(st.sampled_from(["same", "dotslash", "symlink", "hardlink", "folder"]),
                          label="alias")
        # other required outputs: fresh paths, out of the way
        for k, other in enumerate(output_actions(WRITING[cmd])):
            if other is not action and other.required:
                argv = [*argv, *_flag(other, f"fresh{k}.out")]
        value = _output_value(d, action, argv, target, alias)
        full = [*argv, *_flag(action, value)]
        before = _snapshot(d)
        code = main(full)
        err = capsys.readouterr().err
        assert code == 2, (full, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and REFUSED.search(lines[0]), (full, err)
        assert _snapshot(d) == before, full
    finally:
        os.chdir(cwd)
        shutil.rmtree(d, ignore_errors=True)
