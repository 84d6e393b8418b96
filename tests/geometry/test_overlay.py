"""``secplan perceive --render/--truth``: the overlay looked at where a person would look.

The clouds are made here: a table, a red block and a green block standing on it apart from
each other, and a blue block on the red one. The known scene says the green block touches the
red one, which the clouds do not show: perception must miss it, and the picture must say so.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

pytest.importorskip("open3d")
pytest.importorskip("matplotlib")

from secplan.cli.main import main
from secplan.palette import Palette

STEP = 0.004


def box(lo, hi) -> np.ndarray:
    """Points on the surface of the box ``lo``..``hi`` (metres), about STEP apart."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    pts = []
    for axis in range(3):
        others = [a for a in range(3) if a != axis]
        u = np.arange(lo[others[0]], hi[others[0]] + 1e-9, STEP)
        v = np.arange(lo[others[1]], hi[others[1]] + 1e-9, STEP)
        uu, vv = np.meshgrid(u, v)
        for side in (lo[axis], hi[axis]):
            face = np.zeros((uu.size, 3))
            face[:, others[0]], face[:, others[1]], face[:, axis] = uu.ravel(), vv.ravel(), side
            pts.append(face)
    return np.unique(np.round(np.vstack(pts), 6), axis=0)


@pytest.fixture(scope="module")
def clouds(tmp_path_factory):
    from secplan.geometry.pointcloud_io import write_ply

    d = tmp_path_factory.mktemp("clouds")
    g = np.arange(-0.2, 0.2, STEP)
    gx, gy = np.meshgrid(g, g)
    write_ply(d / "table.ply", np.c_[gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    write_ply(d / "red_block.ply", box([-0.08, -0.03, 0.0], [-0.02, 0.03, 0.06]))
    write_ply(d / "green_block.ply", box([0.04, -0.03, 0.0], [0.10, 0.03, 0.06]))
    write_ply(d / "blue_block.ply", box([-0.07, -0.02, 0.06], [-0.03, 0.02, 0.10]))
    (d / "supports.txt").write_text("table\n")
    truth = d.parent / "known.yaml"
    truth.write_text(yaml.safe_dump({
        "objects": ["table", "red_block", "green_block", "blue_block"], "supports": ["table"],
        "relations": ["red_block on table", "green_block on table", "blue_block on red_block",
                      "green_block touches red_block"]}))
    return d, truth


def _render(clouds, tmp_path, *extra):
    from secplan.geometry.cli import read_scene_clouds
    from secplan.geometry.overlay import render_overlay
    from secplan.geometry.relations import perceive
    from secplan.geometry.score import load_known, score_relations

    d, truth = clouds
    groups, supports, _ = read_scene_clouds(d)
    p = perceive(groups, supports=supports)
    score = score_relations(p.scene, load_known(truth)) if "truth" in extra else None
    png = tmp_path / "overlay.png"
    layout = render_overlay(groups, p, png, score=score)
    import matplotlib.image

    return layout, (matplotlib.image.imread(png)[:, :, :3] * 255).astype(int), p


def _share_near(img, at, colour, radius=4, tol=40) -> float:
    """Share of the pixels within ``radius`` of ``at`` (column, row) close to ``colour``."""
    c, r = int(round(at[0])), int(round(at[1]))
    patch = img[r - radius:r + radius + 1, c - radius:c + radius + 1].reshape(-1, 3)
    return float(np.mean(np.abs(patch - np.array(colour)).max(axis=1) <= tol))


def _share_in(img, box, colour, tol=40) -> float:
    """Share of the pixels inside ``box`` (col0, row0, col1, row1) close to ``colour``."""
    c0, r0, c1, r1 = (int(round(v)) for v in box)
    patch = img[r0:r1 + 1, c0:c1 + 1].reshape(-1, 3)
    return float(np.mean(np.abs(patch - np.array(colour)).max(axis=1) <= tol))


def test_each_object_is_drawn_in_its_palette_colour(clouds, tmp_path):
    layout, img, p = _render(clouds, tmp_path)
    assert img.shape[:2] == (layout.height, layout.width)
    pal = Palette(p.scene["objects"], p.scene["supports"])
    assert pal["red_block"] == (214, 39, 40) and pal["green_block"] == (44, 160, 44)
    front, top = layout.boxes["front"], layout.boxes["top"]
    # the red block's region is red (from the front nothing stands before it), the green
    # block's green, the blue one's blue from above (it covers part of the red block there)
    assert _share_in(img, front["red_block"], pal["red_block"]) > 0.7
    assert _share_in(img, front["green_block"], pal["green_block"]) > 0.7
    assert _share_in(img, top["blue_block"], pal["blue_block"]) > 0.7
    assert _share_in(img, top["green_block"], pal["green_block"]) > 0.7
    assert _share_in(img, front["green_block"], pal["red_block"]) == 0.0
    assert _share_in(img, top["red_block"], pal["red_block"]) > 0.2  # its rim around the blue


def test_every_object_is_named_and_the_support_says_so(clouds, tmp_path):
    layout, _img, p = _render(clouds, tmp_path)
    for n in p.scene["objects"]:
        label = f"{n} (support)" if n in p.scene["supports"] else n
        assert layout.labels.count(label) == 2  # in both views


def test_a_missed_relation_is_drawn_and_marked(clouds, tmp_path):
    layout, img, p = _render(clouds, tmp_path, "truth")
    assert "green_block beside red_block" not in p.scene["relations"]
    drawn = {rel: (outcome, a, b) for rel, outcome, a, b in layout.relations}
    outcome, a, b = drawn["green_block beside red_block"]
    assert outcome == "fn"
    assert drawn["blue_block on red_block"][0] == "tp"
    # the dotted orange line (#ff7f0e) runs between the two blocks: look along it
    along = [_share_near(img, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])),
                         (255, 127, 14), radius=2, tol=60) for t in np.linspace(0.05, 0.95, 40)]
    assert sum(s > 0 for s in along) >= 10
    # and no such line where perception was right
    _, a, b = drawn["blue_block on red_block"]
    assert max(_share_near(img, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])),
                           (255, 127, 14), radius=1, tol=60) for t in np.linspace(0.1, 0.9, 20)) == 0


def test_perceive_truth_prints_the_scores_and_json(clouds, tmp_path, capsys):
    d, truth = clouds
    png = tmp_path / "o.png"
    assert main(["perceive", str(d), "--render", str(png), "--truth", str(truth)]) == 0
    out = capsys.readouterr().out
    assert "missed (beside): green_block beside red_block" in out
    assert png.stat().st_size > 10_000
    assert main(["perceive", str(d), "--truth", str(truth), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["kinds"]["beside"]["false_negatives"] == ["green_block beside red_block"]
    assert doc["overall"]["recall"] == pytest.approx(3 / 4)
    assert doc["overall"]["precision"] == 1.0


@pytest.mark.parametrize("extra, message", [
    (["--json"], "--json: prints the score against --truth"),
    (["--truth", "nope.yaml"], "no such file"),
])
def test_bad_options_are_one_line(clouds, tmp_path, extra, message, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["perceive", str(clouds[0]), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_render_never_replaces_a_file_without_force(clouds, tmp_path, capsys):
    png = tmp_path / "o.png"
    png.write_bytes(b"mine")
    assert main(["perceive", str(clouds[0]), "--render", str(png)]) == 2
    assert png.read_bytes() == b"mine" and "--force" in capsys.readouterr().err


def test_a_false_relation_is_drawn_red(clouds, tmp_path):
    """A known scene that says the blue block lies beside the red one, not on it: the
    perceived "on" is a false positive, drawn red, and the "beside" is missed."""
    from secplan.geometry.cli import read_scene_clouds
    from secplan.geometry.overlay import render_overlay
    from secplan.geometry.relations import perceive
    from secplan.geometry.score import load_known, score_relations

    d, _ = clouds
    truth = tmp_path / "truth.yaml"
    truth.write_text(yaml.safe_dump({
        "seed": 0, "objects": ["table", "red_block", "green_block", "blue_block"],
        "relations": ["red_block on table", "green_block on table", "blue_block beside red_block"]}))
    groups, supports, _ = read_scene_clouds(d)
    p = perceive(groups, supports=supports)
    score = score_relations(p.scene, load_known(truth))
    assert score.kinds["on"].false_positives == ("blue_block on red_block",)
    layout = render_overlay(groups, p, tmp_path / "o.png", score=score)
    import matplotlib.image

    img = (matplotlib.image.imread(tmp_path / "o.png")[:, :, :3] * 255).astype(int)
    drawn = {rel: (outcome, a, b) for rel, outcome, a, b in layout.relations}
    outcome, a, b = drawn["blue_block on red_block"]
    assert outcome == "fp"
    along = [_share_near(img, (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])),
                         (214, 39, 40), radius=1, tol=50) for t in np.linspace(0.1, 0.9, 30)]
    # the arrow starts over the blue block, where nothing else is red: red there is the
    # false positive's colour
    assert sum(s > 0 for s in along[:10]) >= 5
    assert drawn["blue_block beside red_block"][0] == "fn"
