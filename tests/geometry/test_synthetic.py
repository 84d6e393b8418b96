"""The simulated depth camera: visible surfaces only, Xtion-like noise, dropouts."""

import numpy as np
import pytest

o3d = pytest.importorskip("open3d")

from secplan.geometry.synthetic import (
    TEMPLATES,
    DepthCamera,
    camera_ring,
    make_scene,
    observe,
    xtion_sigma,
)

from secplan.errors import InputError

CAM = [DepthCamera((0.0, -0.8, 0.8)).scaled(0.4)]


def _distance_to_surface(scene, name, pts):
    obj = scene.by_name(name)
    rc = o3d.t.geometry.RaycastingScene()
    for p in obj.parts:
        rc.add_triangles(o3d.core.Tensor(p.vertices.astype(np.float32)),
                         o3d.core.Tensor(p.triangles.astype(np.uint32)))
    return rc.compute_distance(o3d.core.Tensor(pts.astype(np.float32))).numpy()


def test_noise_free_points_lie_on_the_objects_they_are_labelled_with():
    s = make_scene(1, groups=["tower", "plate"])
    clouds = observe(s, CAM, noise=0.0, dropout=0.0, edge_dropout=0.0)
    for name, pts in clouds.items():
        assert _distance_to_surface(s, name, pts).max() < 1e-4, name


def test_only_the_side_facing_the_camera_is_seen():
    s = make_scene(2, groups=["single"])
    clouds = observe(s, CAM, noise=0.0)
    name = next(n for n in clouds if n != "table")
    pts = clouds[name]
    centre = s.by_name(name).vertices.mean(axis=0)
    assert (pts[:, 1] < centre[1] + 1e-3).mean() > 0.6  # the camera sits at -y


def test_noise_follows_the_xtion_model():
    assert xtion_sigma(1.0) == pytest.approx(0.0012 + 0.0019 * 0.36)
    s = make_scene(3, groups=["single"])
    exact = observe(s, CAM, noise=0.0, dropout=0.0, edge_dropout=0.0, seed=4)["table"]
    noisy = observe(s, CAM, noise=1.0, dropout=0.0, edge_dropout=0.0, seed=4)["table"]
    err = np.abs(noisy[:, 2] - exact[:, 2])
    assert 0.0003 < np.median(err) < 0.003


def test_dropouts_remove_points_and_more_views_add_them():
    s = make_scene(4, groups=["beside"])
    full = sum(map(len, observe(s, CAM, dropout=0.0, edge_dropout=0.0).values()))
    dropped = sum(map(len, observe(s, CAM, dropout=0.3, edge_dropout=0.0).values()))
    assert 0.6 * full < dropped < 0.8 * full
    two = sum(map(len, observe(s, [c.scaled(0.4) for c in camera_ring(2)]).values()))
    assert two > full


def test_every_template_builds_and_bad_requests_are_input_errors():
    for g in TEMPLATES:
        assert len(make_scene(0, groups=[g]).objects) >= 2
    with pytest.raises(InputError, match="unknown template 'pyramid'"):
        make_scene(0, groups=["pyramid"])
    with pytest.raises(InputError, match="noise"):
        observe(make_scene(0, groups=["single"]), CAM, noise=-1)
