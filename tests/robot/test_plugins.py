"""Backends and perception plugins come from entry points; a third-party one plugs in.

The third-party package is a throw-away distribution built in ``tmp_path``: a module and a
``*.dist-info`` folder with ``METADATA`` and ``entry_points.txt``, put on ``sys.path`` -
exactly what ``pip install`` leaves in site-packages, so ``importlib.metadata`` finds it.
"""

from __future__ import annotations

import json
import sys
import textwrap
from pathlib import Path

import pytest
from secplan.cli.main import main
from secplan.plugins import ROBOT, names, perception_plugin, robot_backend
from secplan.robot.backend import Backend, FaultInjection
from secplan.robot.faults import Fault, arm
from secplan.robot.kinematic import KinematicCell
from secplan.sec.scene import load_scene

from secplan.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "examples" / "board_onto_plate.yaml")

PLUGIN = '''
"""A third-party backend: the kinematic cell under another name, counting its cells."""
from secplan.robot.kinematic import KinematicCell

CELLS = []


class MineCell(KinematicCell):
    name = "mine"

    def execute(self, primitive):
        self.executed = getattr(self, "executed", 0) + 1
        super().execute(primitive)


def make(scene):
    cell = MineCell(scene)
    CELLS.append(cell)
    return cell
'''


@pytest.fixture
def mine(tmp_path, monkeypatch):
    """Install the distribution ``secplan-mine`` (backend ``mine``) on sys.path."""
    (tmp_path / "secplan_mine_backend.py").write_text(textwrap.dedent(PLUGIN))
    info = tmp_path / "secplan_mine-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: secplan-mine\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[secplan.robot]\nmine = secplan_mine_backend:make\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield
    sys.modules.pop("secplan_mine_backend", None)


def test_the_shipped_backends_are_registered_and_satisfy_both_protocols():
    assert {"kinematic", "sim"} <= set(names(ROBOT))
    cell = robot_backend("kinematic")(load_scene(SCENE))
    assert isinstance(cell, KinematicCell)
    assert isinstance(cell, Backend) and isinstance(cell, FaultInjection)


def test_perception_plugins_are_found_by_name():
    evo = perception_plugin("evo")
    assert evo.name == "evo" and "line" in evo.scenarios
    with pytest.raises(InputError, match=r"unknown perception plugin 'evoo' \(did you mean 'evo'\?\)"):
        perception_plugin("evoo")


def test_a_third_party_backend_runs_and_is_listed(mine, capsys):
    assert "mine" in names(ROBOT)
    assert main(["run", SCENE, "--backend", "mine", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "done"
    cells = sys.modules["secplan_mine_backend"].CELLS
    assert len(cells) == 1 and cells[0].executed > 0  # the plugin's cell did the work
    for argv in (["--help"], ["run", "--help"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 0
        text = capsys.readouterr().out
        assert "mine" in text and "kinematic" in text


def test_without_the_plugin_the_name_is_unknown(capsys):
    assert "mine" not in names(ROBOT)
    assert main(["run", SCENE, "--backend", "mine"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("secplan: error: --backend: unknown backend 'mine'")


def test_unknown_backend_says_did_you_mean(capsys):
    assert main(["run", SCENE, "--backend", "kinematc"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["secplan: error: --backend: unknown backend 'kinematc' (did you mean "
                   "'kinematic'?); registered: " + ", ".join(names(ROBOT))]


def test_a_backend_without_fault_injection_is_refused():
    class Bare:  # the Backend protocol only
        name = "bare"

        def perceive(self): ...

        def observe(self): ...

        def execute(self, primitive): ...

        def recover(self): ...

        def snapshot(self): ...

    assert isinstance(Bare(), Backend) and not isinstance(Bare(), FaultInjection)
    with pytest.raises(InputError, match=r"^fault: backend 'bare' offers no fault injection"):
        arm(Fault("drop", "red_apple"), Bare())


def test_evo_finds_the_epf_filter_through_the_perception_group(monkeypatch):
    """``secplan evo run --epf`` takes the denoiser from the entry point, not by import."""
    import numpy as np
    import secplan.plugins as plugins
    from secplan.perception.evo.cli import _epf_preprocess

    rng = np.random.default_rng(0)
    clean = np.zeros((60, 60))
    clean[:, 30:] = 200.0  # one vertical edge
    noisy = np.clip(clean + rng.normal(0, 6, clean.shape), 0, 255).astype(np.uint8)
    out = _epf_preprocess()(noisy)
    assert out.dtype == np.uint8 and out.shape == noisy.shape
    assert np.abs(out - clean).mean() < 0.7 * np.abs(noisy - clean).mean()
    monkeypatch.setattr(plugins, "names", lambda group: [])
    with pytest.raises(InputError, match=r"^--epf: the EPF perception plugin .* not installed"):
        _epf_preprocess()
