"""Tracking that does not slide: the previous image turned with the robot before LK, and each
track aligned with its first view warped by the geometry (docs/evo.md)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")

from evo_truth import cast_rays
from secplan.perception.evo.odometry import EmbeddedVisualOdometry, EvoConfig
from secplan.perception.evo.synthetic import Renderer
from secplan.perception.evo.scenarios import make_scenario
from secplan.perception.evo.so3 import exp_so3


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
    errs = {}
    for derotate in (False, True):
        vo = EmbeddedVisualOdometry(cam, EvoConfig(derotate=derotate))
        vo.reset(R[0], p[0])
        vo._detect(imgs[0])  # fresh, untriangulated tracks at FAST corners
        # where the features are: a far point along each corner's ray, which only the turn moves
        _m, e = cam.pixel_rays(vo.px)
        far = p[0] + (e @ R[0].T) * 1e4
        for j in range(1, 9):
            guess, _ok = cam.world_to_image(far[vo.ids], p[0], poses[j])
            vo._track(imgs[j - 1], imgs[j], guess)
        truth, ok = cam.world_to_image(far[vo.ids], p[0], poses[8])
        errs[derotate] = float(np.median(np.linalg.norm(vo.px - truth, axis=1)[ok]))
    assert errs[False] > 0.3  # the effect is real on these images
    assert errs[True] < 0.5 * errs[False]


def _forward_flight(seed: int, frames: int):
    """Frames of the urban canyon flown straight on, and the pose of each."""
    sc = make_scenario("urban", seed=seed)
    t = 3.0 + np.arange(frames + 1) / sc.fps
    p, R = sc.trajectory.pose(t)
    rend = Renderer(sc.world, EmbeddedVisualOdometry().camera)
    return sc.world, p, R, [rend.render(p[j], R[j]) for j in range(frames + 1)]


@pytest.mark.parametrize("reanchor", [0.0, 1.05])
def test_aligning_with_the_first_view_stops_tracks_drifting(reanchor):
    """Twelve frames of forward flight with the true poses and points. Frame-to-frame LK lets the
    tracks drift away from their physical points; aligning each with its first view, warped by
    the affine map the geometry predicts, keeps them on them - also when the first view is
    replaced by a newer one whenever the warp has scaled it by 5 %."""
    world, p, R, imgs = _forward_flight(seed=5, frames=12)
    errs = {}
    for refine in (False, True):
        vo = EmbeddedVisualOdometry(config=EvoConfig(refine=refine, refine_reanchor=reanchor))
        cam = vo.camera
        vo.reset(R[0], p[0])
        vo._detect(imgs[0])
        m, e = cam.pixel_rays(vo.px)
        o, d = p[0] + m @ R[0].T, e @ R[0].T
        X = o + cast_rays(o, d, world)[:, None] * d  # the physical point behind each corner
        hit = np.isfinite(X).all(axis=1)
        vo._keep(hit)  # ids still index X
        vo.points, vo.point_ok = X[hit], np.ones(int(hit.sum()), bool)  # as if triangulated exactly
        for j in range(1, len(imgs)):
            guess, _ok = cam.world_to_image(X[vo.ids], p[j], R[j])
            vo._track(imgs[j - 1], imgs[j], guess)
            if refine:
                vo._refine(imgs[j], R[j], p[j])
        truth, ok = cam.world_to_image(X[vo.ids], p[-1], R[-1])
        assert ok.sum() > 100
        errs[refine] = float(np.median(np.linalg.norm(vo.px - truth, axis=1)[ok]))
        if refine:
            assert vo.refined > len(vo.px) // 2  # most tracks took their first-view match
            renewed = np.any(vo.birth_R != R[0], axis=(1, 2))
            assert renewed.any() == (reanchor > 0)  # new first views only when asked for
    assert errs[False] > 0.4  # the drift is real on these images
    assert errs[True] < 0.4 * errs[False]


def _tracks_born_at(vo: EmbeddedVisualOdometry, px: np.ndarray, dist: np.ndarray, R: np.ndarray, c: np.ndarray) -> None:
    """Give ``vo`` tracks first seen at pixels ``px`` from pose (R, c), triangulated ``dist`` out."""
    n = len(px)
    m, e = vo.camera.pixel_rays(px)
    vo.px, vo.birth_px = px.copy(), px.copy()
    vo.birth_R, vo.birth_c = np.broadcast_to(R, (n, 3, 3)).copy(), np.broadcast_to(c, (n, 3)).copy()
    vo.points = c + (m + dist[:, None] * e) @ R.T
    vo.point_ok = np.ones(n, bool)


@settings(max_examples=40, deadline=None)
@given(st.floats(-20.0, 20.0), st.floats(0.5, 80.0), st.integers(0, 2**31 - 1))
def test_first_view_warp_is_the_image_turn_when_the_robot_only_yaws(deg, dist, seed):
    """Turning about the mirror axis turns the image rigidly about its centre, whatever the
    distance, so the warp from the first view is that 2-D rotation (identity for no turn)."""
    vo = EmbeddedVisualOdometry()
    cam = vo.camera
    rng = np.random.default_rng(seed)
    r = rng.uniform(cam.r_min + 10, cam.r_max - 10, 20)
    a = rng.uniform(-np.pi, np.pi, 20)
    px = np.stack([cam.cx + r * np.cos(a), cam.cy + r * np.sin(a)], axis=1)
    R0 = exp_so3(rng.normal(size=3) * np.array([0.0, 0.0, 1.0]))
    c0 = rng.normal(size=3)
    _tracks_born_at(vo, px, np.full(20, dist), R0, c0)
    th = np.radians(deg)
    A, ok = vo._birth_warp(R0 @ exp_so3(np.array([0.0, 0.0, th])), c0)
    assert ok.all()
    turn = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    # a turn of the robot by +th moves the scene, and the image, by -th
    assert np.abs(A - turn.T).max() < 1e-4


def test_first_view_warp_grows_as_the_robot_approaches():
    """Flying towards a point at 10 m for 5 m roughly doubles its patch (affine scale ~2)."""
    vo = EmbeddedVisualOdometry()
    cam = vo.camera
    px = np.array([[cam.cx + 0.5 * (cam.r_min + cam.r_max), cam.cy]])  # looking along +x
    R0, c0 = np.eye(3), np.zeros(3)
    _tracks_born_at(vo, px, np.array([10.0]), R0, c0)
    A, ok = vo._birth_warp(R0, c0 + 0.5 * (vo.points[0] - c0))
    s = np.linalg.svd(A[0], compute_uv=False)
    assert ok[0] and 1.6 < s[0] < 2.4 and 1.6 < s[1] < 2.4
