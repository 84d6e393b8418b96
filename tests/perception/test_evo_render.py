"""The ray-cast renderer agrees with the camera model it renders through."""

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")

from evo_truth import cast_rays as _cast
from secplan.perception.evo.camera import HyperbolicCamera
from secplan.perception.evo.synthetic import Renderer, add_image_noise
from secplan.perception.evo.scenarios import make_scenario

SMALL = HyperbolicCamera(focal=125.0, cx=119.5, cy=119.5, width=240, height=240, r_min=14.0, r_max=118.0)


@pytest.mark.parametrize("scenario", ["line", "urban"])
def test_rendered_motion_matches_the_camera_projection(scenario):
    sc = make_scenario(scenario)
    rend = Renderer(sc.world, SMALL)
    p, R = sc.trajectory.pose(np.array([1.0, 1.0 + 2 / 30]))
    I0, I1 = rend.render(p[0], R[0]), rend.render(p[1], R[1])
    kps = cv2.FastFeatureDetector_create(10, True).detect(I0, SMALL.valid_mask().astype(np.uint8) * 255)
    pts = np.array([k.pt for k in kps])
    m, e = SMALL.pixel_rays(pts)
    o, d = p[0] + m @ R[0].T, e @ R[0].T
    t = _cast(o, d, sc.world)
    fin = np.isfinite(t)
    X = o[fin] + t[fin, None] * d[fin]
    expected, ok = SMALL.world_to_image(X, p[1], R[1])
    tracked, st, _ = cv2.calcOpticalFlowPyrLK(I0, I1, pts[fin].astype(np.float32).reshape(-1, 1, 2), None, winSize=(15, 15), maxLevel=3)
    good = ok & (st.ravel() == 1)
    err = np.linalg.norm(tracked.reshape(-1, 2)[good] - expected[good], axis=1)
    assert good.sum() > 50
    assert np.median(err) < 0.3  # sub-pixel agreement: the images follow T_H exactly


def test_render_is_deterministic_and_sees_sky_and_ground():
    sc = make_scenario("urban")
    rend = Renderer(sc.world, SMALL)
    p, R = sc.trajectory.pose(np.array([0.0]))
    a, b = rend.render(p[0], R[0]), rend.render(p[0], R[0])
    assert np.array_equal(a, b)
    ring = SMALL.valid_mask()
    assert a[~ring].max() == 0  # outside the mirror ring the image is black
    assert (a[ring] == int(sc.world.sky)).mean() > 0.01  # some sky between the facades
    assert a[ring].std() > 15  # textured


def test_image_noise_model():
    rng = np.random.default_rng(0)
    img = np.full((100, 100), 128, np.uint8)
    out = add_image_noise(img, 5.0, 0.04, rng)
    sp = (out == 0) | (out == 255)
    assert sp.mean() == pytest.approx(0.04, abs=0.01)
    assert out[~sp].astype(float).std() == pytest.approx(5.0, rel=0.1)
