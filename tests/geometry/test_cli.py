"""The command line: `secplan geometry directions|synth` and `secplan perceive`."""

import json

import numpy as np
import pytest
import yaml

pytest.importorskip("open3d")

from secplan.cli.main import main


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("scene")
    assert main(["geometry", "synth", str(d), "--seed", "1", "--groups", "tower,plate"]) == 0
    return d


def test_synth_writes_clouds_and_truth(scene_dir):
    truth = yaml.safe_load((scene_dir / "truth.yaml").read_text())
    assert (scene_dir / "table.ply").exists() and "table" in truth["supports"]
    assert all((scene_dir / f"{n}.ply").exists() for n in truth["visible"])


def test_directions_json(scene_dir, capsys):
    truth = yaml.safe_load((scene_dir / "truth.yaml").read_text())
    a, _, _b = next(r for r in truth["relations"] if r.endswith(" on table")).split()
    assert main(["geometry", "directions", str(scene_dir / f"{a}.ply"), str(scene_dir / "table.ply"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"blocked", "free"} and out["free"][2] > 0.5
    assert all(set(c) == {"direction", "half_angle_deg"} for c in out["blocked"])


def test_perceive_writes_the_scene_file(scene_dir, tmp_path):
    out = tmp_path / "scene.yaml"
    assert main(["perceive", str(scene_dir), "-o", str(out)]) == 0
    truth = yaml.safe_load((scene_dir / "truth.yaml").read_text())
    scene = yaml.safe_load(out.read_text())
    assert set(scene["relations"]) == set(truth["relations"])


def test_perceive_reads_a_labelled_npz_and_supports_txt(tmp_path, capsys):
    assert main(["geometry", "synth", str(tmp_path), "--seed", "2", "--groups", "single", "--npz"]) == 0
    (tmp_path / "supports.txt").write_text("# the support\ntable\n")
    capsys.readouterr()
    assert main(["perceive", str(tmp_path)]) == 0
    scene = yaml.safe_load(capsys.readouterr().out)
    assert scene["supports"] == ["table"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["geometry", "directions", "nope.ply", "nope2.ply"], "nope.ply: no such file"),
        (["geometry", "directions", "cup.stl", "b.ply"], "unknown point cloud type '.stl'"),
        (["perceive", "no_such_dir"], "no such file or folder"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "cup.stl").write_text("solid x\n")
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("secplan: error: ") and message in err and "\n" not in err


def test_perceive_rejects_a_folder_without_clouds_and_leaves_no_file(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("hello")
    out = tmp_path / "scene.yaml"
    assert main(["perceive", str(tmp_path), "-o", str(out)]) == 2
    assert "no point clouds" in capsys.readouterr().err and not out.exists()


def test_nan_points_in_a_ply_are_reported(tmp_path, capsys):
    from secplan.geometry.pointcloud_io import write_ply

    pts = np.random.default_rng(0).random((50, 3))
    pts[3] = np.nan
    write_ply(tmp_path / "a.ply", pts)
    write_ply(tmp_path / "b.ply", np.random.default_rng(1).random((50, 3)))
    code = main(["geometry", "directions", str(tmp_path / "a.ply"), str(tmp_path / "b.ply")])
    err = capsys.readouterr().err
    assert code == 2 and ("NaN" in err or "no points" in err)


def test_perceive_a_folder_of_scenes_on_a_local_cluster(scene_dir, tmp_path, capsys):
    """Every sub-folder is a scene (a task): the same files as one perceive per scene, a
    folder without clouds is that scene's error, the others are written."""
    import shutil

    scenes = tmp_path / "scenes"
    shutil.copytree(scene_dir, scenes / "a")
    assert main(["geometry", "synth", str(scenes / "b"), "--seed", "2", "--groups", "single"]) == 0
    (scenes / "c").mkdir()
    (scenes / "c" / "notes.txt").write_text("no clouds here")
    single = tmp_path / "single"
    single.mkdir()
    for name in ("a", "b"):
        assert main(["perceive", str(scenes / name), "-o", str(single / f"{name}.yaml")]) == 0
    out, res = tmp_path / "out", tmp_path / "r.jsonl"
    capsys.readouterr()
    assert main(["perceive", str(scenes), "-o", str(out), "--jobs", "2", "--results", str(res)]) == 2
    captured = capsys.readouterr()
    assert "c: no point clouds" in captured.err and "perceived 2 of 3 scenes" in captured.out
    assert sorted(p.name for p in out.iterdir()) == ["a.yaml", "b.yaml"]
    for name in ("a", "b"):
        assert (out / f"{name}.yaml").read_bytes() == (single / f"{name}.yaml").read_bytes()
    recs = [json.loads(x) for x in res.read_text().splitlines()]
    assert {r["task"]: r["status"] for r in recs} == {"a": "ok", "b": "ok", "c": "error"}
