"""Tracking under a turn: the previous image is turned with the robot before LK (docs/evo.md)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")

from secplan.perception.evo_odometry import EmbeddedVisualOdometry, EvoConfig
from secplan.perception.evo_render import Renderer
from secplan.perception.evo_scenarios import make_scenario
from secplan.perception.evo_so3 import exp_so3


@settings(max_examples=30, deadline=None)
@given(st.floats(-6.0, 6.0), st.integers(0, 2**31 - 1))
def test_image_turn_recovers_a_rotation_about_the_centre(deg, seed):
    vo = EmbeddedVisualOdometry(config=EvoConfig(derotate=True))
    c = np.array([vo.camera.cx, vo.camera.cy])
    rng = np.random.default_rng(seed)
    vo.px = c + rng.uniform(-200, 200, (60, 2))
    th = np.radians(deg)
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    guess = c + (vo.px - c) @ R.T
    M = vo._image_turn(guess)
    if abs(deg) < 0.05:
        assert M is None  # too small to be worth a warp
    else:
        assert np.abs(vo.px @ M[:, :2].T + M[:, 2] - guess).max() < 1e-9


def test_turning_the_previous_image_stops_tracks_sliding_in_a_turn():
    """The camera turns in place by 2 deg per frame for 8 frames. Without the turned image the
    tracks slide away from the true feature positions (LK's window does not turn); with it
    they stay much closer."""
    sc = make_scenario("urban", seed=5)
    vo0 = EmbeddedVisualOdometry()
    cam = vo0.camera
    rend = Renderer(sc.world, cam)
    p, R = sc.trajectory.pose(np.array([3.0]))
    poses = [R[0] @ exp_so3(np.array([0.0, 0.0, np.radians(2.0) * j])) for j in range(9)]
    imgs = [rend.render(p[0], Rj) for Rj in poses]
    kps = cv2.FastFeatureDetector_create(10, True).detect(imgs[0], vo0._mask)
    pts = np.array([k.pt for k in kps], float)
    # where the features are: the exact image of each corner's ray, turned with the camera
    _m, e = cam.pixel_rays(pts)
    far = p[0] + (e @ R[0].T) * 1e4  # a far point along each ray: only the turn moves it
    errs = {}
    for derotate in (False, True):
        vo = EmbeddedVisualOdometry(cam, EvoConfig(derotate=derotate))
        n = len(pts)
        # fresh, untriangulated tracks at the corners: every per-track array gets n rows
        for name in ("count", "info_A", "info_b", "info_c", "first_origin", "first_dir", "points", "point_cov", "point_ok"):
            a = getattr(vo, name)
            setattr(vo, name, np.zeros((n,) + a.shape[1:], a.dtype))
        vo.px = pts.copy()
        vo.ids = np.arange(n)
        for j in range(1, 9):
            guess, _ok = cam.world_to_image(far[vo.ids], p[0], poses[j])
            vo._track(imgs[j - 1], imgs[j], guess)
        truth, ok = cam.world_to_image(far[vo.ids], p[0], poses[8])
        errs[derotate] = float(np.median(np.linalg.norm(vo.px - truth, axis=1)[ok]))
    assert errs[False] > 0.3  # the effect is real on these images
    assert errs[True] < 0.5 * errs[False]
