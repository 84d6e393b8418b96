"""Dead code: vulture (``[tool.vulture]`` in pyproject.toml, run by ``make test``) finds none,
catches a function nothing calls, and its whitelist lists only names that still exist."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
WHITELIST = ROOT / "tools" / "vulture_whitelist.py"
PATHS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["vulture"]["paths"]


def vulture(cwd: Path) -> subprocess.CompletedProcess:
    exe = Path(sys.executable).with_name("vulture")
    return subprocess.run([str(exe)], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_the_sources_have_no_dead_code():
    run = vulture(ROOT)
    assert run.returncode == 0, run.stdout + run.stderr


def test_a_function_nothing_calls_is_reported(tmp_path):
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    for name in PATHS:
        shutil.copytree(ROOT / name, tmp_path / name, ignore=shutil.ignore_patterns("__pycache__"))
    goal = tmp_path / "sec" / "goal.py"
    goal.write_text(goal.read_text() + "\n\ndef _never_called():\n    return 1\n")
    run = vulture(tmp_path)
    assert run.returncode != 0
    assert "sec/goal.py" in run.stdout and "unused function '_never_called'" in run.stdout


def test_every_whitelisted_name_is_still_defined_somewhere():
    """A stale entry would hide the next dead name of the same spelling: each one must still
    be a definition, parameter, attribute or keyword in the sources."""
    names = re.findall(r"^_\.(\w+)", WHITELIST.read_text(), flags=re.M)
    assert names
    text = "\n".join(p.read_text() for name in PATHS for p in (ROOT / name).rglob("*.py")
                     if p != WHITELIST)
    missing = [n for n in names if not re.search(rf"(def |\.|\b){n}\b\s*[=(:,)]", text)]
    assert missing == []
