"""The core installs and runs without the extras: planning imports no array library.

pyproject's core dependencies hold only what the core imports (no numpy, since no core module
imports it); these tests pin that by hiding the extras' modules from a fresh interpreter.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HIDDEN = ("numpy", "scipy", "open3d", "cv2", "unified_planning", "matplotlib", "pybullet")

_PRELUDE = "import sys\n" + "".join(f"sys.modules[{m!r}] = None\n" for m in HIDDEN)


def _run(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", _PRELUDE + code], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("argv", [
    ["plan", "examples/board_onto_plate.yaml"],
    ["plan", "examples/cut_cucumber.yaml", "--goal", "cut(cucumber, knife)", "--knowledge"],
    ["affordance", "examples/board_onto_plate.yaml", "--main", "red_apple"],
    ["ontology", "lint"],
    ["--help"],
])
def test_core_commands_run_without_the_extras(argv):
    out = _run("from secplan.cli.main import main\n"
               f"try:\n    rc = main({argv!r})\nexcept SystemExit as e:\n    rc = e.code\n"
               "sys.exit(rc)")
    assert out.returncode == 0, out.stderr[-2000:]
    assert "Traceback" not in out.stderr


def test_planner_api_imports_no_array_library():
    out = _run("import secplan, secplan.sec.planner, secplan.sec.heuristic, secplan.pddl.compile\n"
               "bad = [m for m in sys.modules if m.split('.')[0] in "
               f"{HIDDEN!r} and sys.modules[m] is not None]\n"
               "assert not bad, bad\n")
    assert out.returncode == 0, out.stderr[-2000:]


def test_a_command_of_a_missing_extra_says_which_extra():
    out = _run("from secplan.cli.main import main\n"
               "sys.exit(main(['geometry', 'directions', 'a.ply', 'b.ply']))")
    assert out.returncode == 2, out.stderr[-2000:]
    assert "the 'geometry' extra" in out.stderr and "Traceback" not in out.stderr
