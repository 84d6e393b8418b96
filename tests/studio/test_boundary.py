"""The studio is a plugin: it imports the core, no core or other plugin module imports it,
and importing ``secplan.studio`` itself loads no web framework (``secplan --help`` stays fast)."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OTHERS = ["secplan", "sec", "ontology", "pddl", "geometry", "perception", "robot", "examples"]


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            out.add(node.module)
    return out


def test_no_other_package_imports_the_studio():
    offenders = [str(p.relative_to(ROOT)) for folder in OTHERS for p in (ROOT / folder).rglob("*.py")
                 if any(m == "secplan.studio" or m.startswith("secplan.studio.")
                        for m in _imports(p))]
    assert offenders == []


def test_importing_the_plugin_and_its_cli_loads_no_web_framework():
    code = ("import sys, secplan.studio, secplan.studio.cli; "
            "print(sorted(m for m in ('starlette', 'uvicorn', 'sse_starlette') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=60)
    assert r.stdout.strip() == "[]", r.stderr
