"""The import contracts (``pyproject.toml`` ``[tool.importlinter]``, docs/architecture.md) hold,
and each one catches what it is there to catch.

The catching is shown on a copy of the source tree with one bad import written into it -
inside a function, since the contracts count function-level imports too - checked by the
same ``tools/lint_imports.py`` that ``make test`` runs.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TOOL = ROOT / "tools" / "lint_imports.py"
#: the folders of the secplan package (pyproject.toml's packages and package-dir)
SOURCES = ("secplan", "sec", "ontology", "geometry", "pddl", "perception", "robot", "examples",
           "studio")


def lint(root: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(TOOL), "--root", str(root)], capture_output=True,
                          text=True, timeout=120)


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A copy of the sources and pyproject.toml that a test may break."""
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    for name in SOURCES:
        shutil.copytree(ROOT / name, tmp_path / name,
                        ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def _append(path: Path, code: str) -> None:
    path.write_text(path.read_text() + "\n\n" + code)


def test_the_repository_keeps_every_contract():
    run = lint(ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "3 kept, 0 broken" in run.stdout


def test_the_unchanged_copy_keeps_them_too(tree):
    assert lint(tree).returncode == 0


def test_a_function_level_plugin_import_in_the_core_is_caught(tree):
    _append(tree / "sec" / "goal.py",
            "def _uses_pddl():\n    from secplan.pddl import names\n\n    return names\n")
    run = lint(tree)
    assert run.returncode == 1
    assert "plugins above the core CLI" in run.stdout and "BROKEN" in run.stdout
    assert "secplan.sec.goal -> secplan.pddl.names" in run.stdout


def test_the_core_cli_importing_a_plugin_is_caught(tree):
    _append(tree / "secplan" / "cli" / "common.py",
            "def _robot():\n    import secplan.robot.loop\n\n    return secplan.robot.loop\n")
    run = lint(tree)
    assert run.returncode == 1
    assert "secplan.cli.common -> secplan.robot.loop" in run.stdout


def test_a_function_level_cycle_is_caught(tree):
    # sec.scene imports sec.state at the top; state importing scene back closes a cycle
    _append(tree / "sec" / "state.py",
            "def _scene():\n    from secplan.sec import scene\n\n    return scene\n")
    run = lint(tree)
    assert run.returncode == 1
    assert "no import cycles" in run.stdout and "BROKEN" in run.stdout
    assert "allowed in secplan.sec" in run.stdout and "- .state -> .scene" in run.stdout


def test_the_search_importing_the_sec_model_is_caught(tree):
    _append(tree / "sec" / "search.py",
            "def _engine():\n    from secplan.sec import engine\n\n    return engine\n")
    run = lint(tree)
    assert run.returncode == 1
    assert "the search knows nothing of SECs BROKEN" in run.stdout
    assert "secplan.sec.search -> secplan.sec.engine" in run.stdout


def test_a_new_package_must_be_placed_in_a_layer(tree):
    (tree / "secplan" / "newcomer.py").write_text('"""Not in any layer yet."""\n')
    run = lint(tree)
    assert run.returncode == 1
    assert "newcomer" in run.stdout
