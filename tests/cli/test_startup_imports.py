"""Start-up: ``secplan plan`` imports only what planning needs (docs/architecture.md, "Start-up").

A fresh interpreter imports ``secplan.cli`` and plans each thesis scene through the CLI's
``main()``; afterwards no plugin package and no heavy library may be in ``sys.modules``. The
plugin commands are registered only when the command is not a core one, and the built-in
ontology comes from its cache on the second run (no jsonschema then).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from secplan.cli import main as cli_main

ROOT = Path(__file__).resolve().parents[2]
#: what planning must not import: the plugin packages, the extras' libraries, and the core
#: libraries that only other commands use (networkx: SEM graphs; importlib.metadata: plugin
#: lookup)
PLUGINS = ("secplan.pddl", "secplan.perception", "secplan.robot", "secplan.geometry")
HEAVY = ("scipy", "open3d", "cv2", "numba", "unified_planning", "matplotlib", "dask", "numpy")
FORBIDDEN = PLUGINS + HEAVY + ("networkx", "importlib.metadata")
#: the thesis scenes of `secplan demo` (the cucumber twice: with and without the rules)
PLANS = [
    ["plan", "examples/push_apple_to_pedestal.yaml"],
    ["plan", "examples/board_onto_plate.yaml"],
    ["plan", "examples/pour_into_bowl.yaml"],
    ["plan", "examples/cut_cucumber.yaml"],
    ["plan", "examples/cut_cucumber.yaml", "--knowledge", "--json"],
]

_PROBE = """
import json, sys
import secplan.cli
from secplan.cli.main import main
codes = []
for argv in json.loads(sys.argv[1]):
    try:
        codes.append(main(argv))
    except SystemExit as exc:  # --help
        codes.append(exc.code)
print(json.dumps({"codes": codes, "modules": sorted(sys.modules)}))
"""


def _loaded(argvs: list[list[str]], cache: Path) -> tuple[list[int], list[str]]:
    env = dict(os.environ, SECPLAN_CACHE_DIR=str(cache))
    out = subprocess.run([sys.executable, "-c", _PROBE, json.dumps(argvs)], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    data = json.loads(out.stdout.strip().splitlines()[-1])
    return data["codes"], data["modules"]


def _offending(modules: list[str], names) -> list[str]:
    return sorted(m for m in modules if any(m == n or m.startswith(n + ".") for n in names))


def test_planning_the_thesis_scenes_imports_no_plugin_and_no_heavy_library(tmp_path):
    codes, modules = _loaded(PLANS, tmp_path / "cache")
    assert codes == [0] * len(PLANS)
    assert _offending(modules, FORBIDDEN) == []


def test_with_the_ontology_cached_planning_skips_the_schema_check(tmp_path):
    cache = tmp_path / "cache"
    _loaded(PLANS[:1], cache)  # fills the cache
    assert len(list(cache.iterdir())) == 1
    codes, modules = _loaded(PLANS[1:2], cache)
    assert codes == [0]
    assert _offending(modules, ("jsonschema",)) == []


def test_the_help_registers_every_plugin_without_its_heavy_libraries(tmp_path):
    codes, modules = _loaded([["--help"]], tmp_path / "cache")
    assert codes == [0]
    assert {"secplan.pddl.cli", "secplan.robot.cli", "secplan.perception.evo.cli"} <= set(modules)
    assert _offending(modules, HEAVY) == []


def test_a_plugin_command_still_finds_its_plugin(tmp_path):
    codes, modules = _loaded([["pddl", "export", "--help"]], tmp_path / "cache")
    assert codes == [0] and "secplan.pddl.cli" in modules


@pytest.mark.parametrize("argv, needed", [
    (["plan", "x.yaml"], False),
    (["plan", "--help"], False),
    (["--version"], True),
    (["ontology", "lint"], False),
    (["run", "x.yaml"], True),
    (["crosscheck"], True),
    ([], True),
    (["--help"], True),
    (["-h", "plan"], True),
    (["nosuch"], True),
])
def test_plugins_are_registered_unless_a_core_command_runs(argv, needed):
    core = cli_main.build_parser(["plan"])._subparsers._group_actions[0].choices
    assert {"plan", "affordance", "ontology", "demo"} <= set(core)
    assert "run" not in core
    assert cli_main._needs_plugins(argv, core) is needed


def test_help_lists_the_plugin_commands(capsys):
    for argv in (["--help"], ["-h", "plan"]):
        with pytest.raises(SystemExit):
            cli_main.main(argv)
        text = capsys.readouterr().out
        assert all(name in text for name in ("plan", "run", "crosscheck", "evo", "epf"))


def test_plan_names_the_layers_registered_as_entry_points():
    """``--layer``'s choices are the core's 'merged' and the ``secplan.layer`` entry points;
    'symbolic' loads the pddl plugin's layer and ``--symbolic-planner`` names its planners."""
    from secplan.cli import plan_cmd
    from secplan.pddl import symbolic
    from secplan.plugins import LAYER, names, planning_layer

    assert plan_cmd.LAYERS == ("merged", *names(LAYER))
    assert planning_layer("symbolic") is symbolic.plan_symbolic
    assert plan_cmd.PLANNERS == symbolic.PLANNERS


def test_a_third_party_command_still_registers_and_runs(tmp_path, monkeypatch, capsys):
    """A distribution's ``secplan.cli`` entry point: its command runs, ``--help`` lists it,
    and a core command does not load it."""
    (tmp_path / "secplan_hello_cli.py").write_text(
        "LOADED = []\n"
        "def register(sub, common):\n"
        "    LOADED.append(1)\n"
        "    p = sub.add_parser('hello', help='say hello (a third-party plugin)')\n"
        "    p.set_defaults(func=lambda args: print('hello from a plugin') or 0)\n")
    info = tmp_path / "secplan_hello-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: secplan-hello\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[secplan.cli]\nhello = secplan_hello_cli:register\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "secplan_hello_cli", raising=False)
    try:
        assert cli_main.main(["hello"]) == 0
        assert capsys.readouterr().out == "hello from a plugin\n"
        with pytest.raises(SystemExit):
            cli_main.main(["--help"])
        assert "say hello (a third-party plugin)" in capsys.readouterr().out
        loaded = sys.modules["secplan_hello_cli"].LOADED
        count = len(loaded)
        assert cli_main.main(["ontology", "list"]) == 0
        assert len(loaded) == count  # a core command did not register it
    finally:
        sys.modules.pop("secplan_hello_cli", None)
