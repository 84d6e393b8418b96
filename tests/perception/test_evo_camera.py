"""Camera models of EVO: T_H and its inverse, Scaramuzza's polynomial, dewarping."""

import numpy as np
import pytest

hyp = pytest.importorskip("hypothesis")
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.perception.evo.camera import (
    HyperbolicCamera,
    cylindrical_maps,
    default_camera,
    fit_polynomial_camera,
    perspective_maps,
)

from secplan.errors import InputError

CAM = default_camera()


def ring_pixel(r, phi):
    return np.array([CAM.cx + r * np.cos(phi), CAM.cy + r * np.sin(phi)])


@settings(max_examples=200, deadline=None)
@given(
    r=st.floats(CAM.r_min + 0.01, CAM.r_max - 0.01),
    phi=st.floats(-np.pi, np.pi),
    d=st.floats(0.05, 500.0),
    yaw=st.floats(-np.pi, np.pi),
    pos=st.tuples(*[st.floats(-100, 100)] * 3),
)
def test_world_image_world_round_trip(r, phi, d, yaw, pos):
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    px = ring_pixel(r, phi)
    X = CAM.image_to_world(px[None], np.array([d]), pos, R)
    back, ok = CAM.world_to_image(X, pos, R)
    assert ok[0]
    np.testing.assert_allclose(back[0], px, atol=1e-8)


def test_reflection_points_lie_on_the_mirror_and_rays_pass_through_F1():
    px = np.stack([ring_pixel(r, 0.3 * r) for r in np.linspace(CAM.r_min, CAM.r_max, 50)])
    m, e = CAM.pixel_rays(px)
    rho = np.hypot(m[:, 0], m[:, 1])
    np.testing.assert_allclose(m[:, 2] ** 2 / CAM.a**2 - rho**2 / CAM.b**2, 1.0, atol=1e-9)  # Eq. 2.12
    # the reflected ray, continued backwards, passes through the focal point F1
    to_f1 = CAM.viewpoint - m
    cross = np.cross(to_f1, e)
    assert np.abs(cross).max() < 1e-12
    # scale factor s = r / r' is the mirror radius per image radius
    s = CAM.scale_factor(px)
    np.testing.assert_allclose(s * np.hypot(px[:, 0] - CAM.cx, px[:, 1] - CAM.cy), rho, rtol=1e-12)


def test_centre_looks_down_and_rim_looks_above_the_horizon():
    lo, hi = CAM.elevation_range_deg()
    assert lo < -45 and hi > 10


@pytest.mark.parametrize("degree, tol_deg", [(4, 0.02), (6, 2e-4)])
def test_polynomial_model_fitted_to_the_mirror(degree, tol_deg):
    poly = fit_polynomial_camera(CAM, degree)
    rng = np.random.default_rng(0)
    px = np.stack([ring_pixel(r, p) for r, p in zip(rng.uniform(CAM.r_min, CAM.r_max, 300), rng.uniform(-3, 3, 300))])
    _, e = CAM.pixel_rays(px)
    d = poly.pixel_to_ray(px)
    ang = np.degrees(np.arccos(np.clip(np.sum(d * e, axis=1), -1, 1)))
    assert ang.max() < tol_deg
    # the polynomial model's own inverse is exact
    np.testing.assert_allclose(poly.ray_to_image(d), px, atol=1e-8)


def test_cylindrical_panorama_columns_are_azimuths():
    mx, my = cylindrical_maps(CAM, width=360, height=60)
    _, e = CAM.pixel_rays(np.stack([mx[30], my[30]], -1).astype(np.float64))
    az = np.degrees(np.arctan2(e[:, 1], e[:, 0])) % 360
    np.testing.assert_allclose(az, np.arange(360), atol=0.05)


def test_perspective_view_centre_looks_forward():
    (mx, my), K = perspective_maps(CAM, yaw_deg=90.0, fov_deg=90, size=101)
    _, e = CAM.pixel_rays(np.array([[mx[50, 50], my[50, 50]]], dtype=np.float64))
    np.testing.assert_allclose(e[0], [0, 1, 0], atol=1e-3)
    assert K[0, 0] == pytest.approx(50.5, rel=1e-6)


def test_bad_camera_parameters_name_the_field():
    with pytest.raises(InputError, match="camera.a"):
        HyperbolicCamera(a=-1)
    with pytest.raises(InputError, match="r_max"):
        HyperbolicCamera(focal=100.0)
    with pytest.raises(InputError, match="pixels"):
        CAM.pixel_rays(np.zeros((3, 3)))
