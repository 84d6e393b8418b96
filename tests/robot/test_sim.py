"""The pybullet cell: camera -> geometry perception, and the loop end to end in simulation."""

from __future__ import annotations

import pytest
from conftest import EXAMPLES

pytest.importorskip("pybullet")
pytest.importorskip("open3d")
pytest.importorskip("ruckig")
pytest.importorskip("movement_primitives")
pytest.importorskip("pytransform3d")
from secplan.robot.faults import parse_fault
from secplan.robot.loop import run_loop
from secplan.robot.sim import SimCell
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene

SCENARIOS = ["board_onto_plate", "cut_cucumber", "pour_into_bowl", "push_apple_to_pedestal"]


@pytest.mark.parametrize("name", SCENARIOS)
def test_cameras_and_geometry_perceive_the_scene_file(name):
    scene = load_scene(EXAMPLES / f"{name}.yaml")
    with SimCell(scene, dmp=False) as cell:
        seen = cell.perceive()
        assert seen.relations() == scene.relations()
        assert seen.esec  # ESEC free directions from the geometry module
        # the tracker (physics closest points) agrees with the camera
        G = cell.observe()
        assert {tuple(sorted(e)) for e in G.edges} == {
            tuple(sorted((a, b))) for a, b in _touching(scene)}
    assert cell.cid is None  # the with block disconnected the physics client
    cell.close()  # and closing again does nothing


def _touching(scene):
    rel = scene.relations()
    return [tuple(p) for p in rel["on"] + rel["beside"]]


def test_board_onto_plate_end_to_end_in_the_sim(ontology):
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    with SimCell(scene) as cell:
        res = run_loop(cell, scene.goal, ontology)
        assert res.status == "done", res.reason
        predicted = plan(scene, scene.goal, ontology).to_json()["final"]
        assert res.final == predicted and ["cutting_board", "plate"] in res.final["on"]
        assert cell.perceive().relations() == res.final  # seen by the cameras, not assumed
        assert cell.stats["motion_s"] > 0 and cell.stats["ik"] > 0


@pytest.mark.parametrize("name", ["cut_cucumber", "pour_into_bowl", "push_apple_to_pedestal"])
def test_other_thesis_scenarios_end_to_end_in_the_sim(name, ontology):
    scene = load_scene(EXAMPLES / f"{name}.yaml")
    with SimCell(scene, dmp=False) as cell:
        res = run_loop(cell, scene.goal, ontology)
        assert res.status == "done", res.reason
        assert res.final == plan(scene, scene.goal, ontology).to_json()["final"]
        assert cell.perceive().relations() == res.final  # the cameras see the goal reached


def test_dropped_board_falls_and_is_replanned_in_the_sim(ontology):
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    with SimCell(scene, dmp=False) as cell:
        fault = parse_fault("drop:cutting_board", scene.names)
        res = run_loop(cell, scene.goal, ontology, fault=fault)
        assert res.status == "done" and res.replans == 1
        bad = [e for e in res.executed if not e["ok"]]
        assert "hand-main" in bad[0]["reason"]
        assert ["cutting_board", "plate"] in res.final["on"]


def test_cli_runs_the_sim_backend(tmp_path, capsys):
    import json

    from secplan.cli.main import main

    rc = main(["run", str(EXAMPLES / "push_apple_to_pedestal.yaml"), "--backend", "sim",
               "--json", "--record", str(tmp_path / "rec")])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["status"] == "done"
    assert (tmp_path / "rec" / "log.txt").exists() and list((tmp_path / "rec").glob("*.png"))


def test_external_push_is_seen_by_the_cameras_and_replanned(ontology):
    scene = load_scene(EXAMPLES / "push_apple_to_pedestal.yaml")
    with SimCell(scene, dmp=False) as cell:
        res = run_loop(cell, scene.goal, ontology, fault=parse_fault("push:red_apple", scene.names))
        assert res.status == "done" and res.replans == 1
        assert res.plans[1] == ["push_apart(red_apple, pedestal)", "push_together(red_apple, pedestal)"]


def test_unreachable_object_is_reported_by_the_ik(ontology):
    scene = load_scene(EXAMPLES / "push_apple_to_pedestal.yaml")
    with SimCell(scene, dmp=False) as cell:
        res = run_loop(cell, scene.goal, ontology, fault=parse_fault("unreachable:red_apple", scene.names))
        assert res.status == "unreachable"
        assert "the arm reaches 0.82 m" in res.reason and "red_apple" in res.reason


def test_snapshot_labels_point_at_each_object_in_the_camera_image():
    """The recording's name tags in the pybullet cell: each visible object's projected pixel
    lies on that object in the front camera's image (the body there has the object's colour,
    shaded, nearer to it than to any other object's)."""
    import numpy as np

    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    with SimCell(scene, dmp=False) as cell:
        img = cell.snapshot().astype(int)
        labels = cell.snapshot_labels()
        assert set(labels) >= {"red_apple", "green_apple", "cutting_board", "plate"}
        h, w = img.shape[:2]
        for name in ("red_apple", "green_apple", "cutting_board", "plate"):
            x, y = labels[name]
            assert 0 <= x < w and 0 <= y < h, name
            patch = img[int(y) + 1:int(y) + 4, int(x) - 1:int(x) + 2].reshape(-1, 3).mean(axis=0)
            own = np.array(cell.palette[name])
            others = [np.array(cell.palette[n]) for n in labels if n not in (name, "hand")]
            # shading scales the colour: compare directions, not raw values
            def cos(a, b):
                return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b) + 1e-9))
            assert all(cos(patch, own) >= cos(patch, o) - 1e-6 for o in others), (name, patch)
