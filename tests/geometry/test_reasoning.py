"""Blocked and free directions of a pair (thesis Sec. 3.2.3) on clouds with known answers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("scipy")

from secplan.geometry.cones import in_union
from secplan.geometry.reasoning import (
    METHODS,
    blocked_directions,
    mirror,
    prepare_cloud,
    spherical_kmeans,
)

from secplan.errors import InputError

RNG = np.random.default_rng(7)


def _face(n, origin, u, v):
    s = RNG.random((n, 2))
    return np.asarray(origin) + s[:, :1] * np.asarray(u) + s[:, 1:] * np.asarray(v)


def box_front_and_top(x0, x1, h, n=1500, noise=0.0):
    """What a camera at -y sees of a box on z=0 from x0 to x1 (depth 0.1 m): front and top."""
    front = _face(n, (x0, 0, 0), (x1 - x0, 0, 0), (0, 0, h))
    top = _face(n, (x0, 0, h), (x1 - x0, 0, 0), (0, 0.1, 0))
    pts = np.vstack([front, top])
    return pts + RNG.normal(0, noise, pts.shape)


def table(n=4000, noise=0.0):
    pts = _face(n, (-0.2, -0.2, 0), (0.6, 0, 0), (0, 0.5, 0))
    pts = pts[~((pts[:, 1] > 0) & (pts[:, 0] > -0.02) & (pts[:, 0] < 0.25))]  # hidden behind boxes
    return pts + RNG.normal(0, noise, pts.shape)


@pytest.mark.parametrize("method", METHODS)
def test_box_on_table_is_blocked_downwards(method):
    r = blocked_directions(box_front_and_top(0, 0.1, 0.08, noise=0.001), table(noise=0.001), method=method)
    assert r.within_radius and r.gap < 0.005
    if method == "hybrid":
        assert r.contact_axis[2] < -0.9
        assert r.free[2] > 0.7
    if method != "normals":  # the thesis's normals point the wrong way here (docs/geometry.md)
        assert r.free[2] > 0.3
        assert in_union(np.array([0, 0, -1.0]), r.blocked)[0]


def test_boxes_side_by_side_block_each_other_sideways():
    a = box_front_and_top(0, 0.1, 0.08, noise=0.0005)
    b = box_front_and_top(0.1, 0.2, 0.06, noise=0.0005)
    r = blocked_directions(a, b)
    assert r.contact_axis[0] > 0.8  # B lies at +x
    assert in_union(np.array([1.0, 0, 0]), r.blocked)[0]
    assert not in_union(np.array([-1.0, 0, 0]), r.blocked)[0]
    assert r.free[0] < -0.3


def test_far_objects_block_nothing():
    r = blocked_directions(box_front_and_top(0, 0.1, 0.08), box_front_and_top(0.5, 0.6, 0.08), radius=0.1)
    assert not r.within_radius and r.blocked == () and np.allclose(r.free, [0, 0, 1])


def test_mirror_reverses_every_direction():
    a, b = box_front_and_top(0, 0.1, 0.08), box_front_and_top(0.1, 0.2, 0.06)
    r = blocked_directions(a, b)
    m = mirror(r)
    assert all(np.allclose(c.direction, -d.direction) for c, d in zip(m.blocked, r.blocked))
    assert m.gap == r.gap


@settings(max_examples=12, deadline=None)
@given(st.floats(-np.pi, np.pi), st.tuples(*[st.floats(-2, 2)] * 3))
def test_rigid_motions_about_z_carry_the_answer_along(yaw, shift):
    a = box_front_and_top(0, 0.1, 0.08, n=600)
    b = box_front_and_top(0.1, 0.2, 0.06, n=600)
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    r0 = blocked_directions(a, b)
    r1 = blocked_directions(a @ R.T + shift, b @ R.T + shift)
    assert np.degrees(np.arccos(np.clip((R @ r0.contact_axis) @ r1.contact_axis, -1, 1))) < 2.0
    assert r1.gap == pytest.approx(r0.gap, abs=1e-6)


def test_prepared_clouds_give_the_same_answer():
    a, b = box_front_and_top(0, 0.1, 0.08), table()
    r0 = blocked_directions(a, b)
    r1 = blocked_directions(prepare_cloud(a), prepare_cloud(b))
    assert np.allclose(r0.free, r1.free) and len(r0.blocked) == len(r1.blocked)


@pytest.mark.parametrize(
    "kwargs, message",
    [({"radius": 0}, "radius"), ({"k": 0}, "k:"), ({"margin_deg": 95}, "margin_deg"),
     ({"method": "magic"}, "method"), ({"bin_width": -1.0}, "bin_width")],
)
def test_bad_parameters(kwargs, message):
    with pytest.raises(InputError, match=message):
        blocked_directions(table(200), table(200), **kwargs)


def test_bad_clouds_name_the_argument():
    with pytest.raises(InputError, match="^a: .*empty"):
        blocked_directions(np.zeros((0, 3)), table(100))
    with pytest.raises(InputError, match="^b: .*NaN"):
        blocked_directions(table(100), np.array([[0, 0, np.nan]] * 5))


def test_kmeans_finds_separate_directions():
    d = np.vstack([np.tile([1.0, 0, 0], (30, 1)), np.tile([0, 0, -1.0], (10, 1))])
    centres, shares = spherical_kmeans(d, k=8)
    assert len(centres) == 2 and np.allclose(shares, [0.75, 0.25])
    assert np.allclose(centres[0], [1, 0, 0])


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 60), st.integers(0, 5), st.integers(0, 2**31 - 1))
def test_duplicate_check_agrees_with_a_full_row_sort(n, repeats, seed):
    from secplan.geometry.reasoning import has_duplicates

    rng = np.random.default_rng(seed)
    pts = rng.integers(0, 4, size=(n, 3)).astype(float)  # few values: x repeats often
    pts = pts if repeats == 0 else np.vstack([pts, pts[:repeats]])
    assert has_duplicates(pts) == (len(np.unique(pts, axis=0)) < len(pts))
    assert not has_duplicates(rng.random((n, 3)))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(1e-4, 1.0))
def test_closed_form_smallest_eigenvalue_matches_lapack(seed, flatness):
    from secplan.geometry.reasoning import smallest_eigenvalue

    rng = np.random.default_rng(seed)
    m = rng.normal(size=(50, 16, 3)) * [1.0, 0.5, flatness]
    m = m @ np.linalg.qr(rng.normal(size=(3, 3)))[0]
    cov = np.einsum("nki,nkj->nij", m - m.mean(1, keepdims=True), m - m.mean(1, keepdims=True)) / 16
    expected = np.linalg.eigvalsh(cov)[:, 0]
    assert np.allclose(smallest_eigenvalue(cov), expected, rtol=1e-9, atol=1e-12 * np.abs(cov).max())


def test_clearance_with_equal_cones_matches_the_general_formula():
    from secplan.geometry.cones import BlockedCone, clearance, fibonacci_sphere

    axes = fibonacci_sphere(7)
    dirs = fibonacci_sphere(300)
    same = [BlockedCone(a, 90.0) for a in axes]
    general = np.min(np.arccos(np.clip(dirs @ axes.T, -1, 1)) - np.radians(90.0), axis=1)
    assert np.array_equal(clearance(dirs, same), general)
    mixed = [BlockedCone(a, 90.0 + i) for i, a in enumerate(axes)]
    half = np.radians(90.0 + np.arange(7))
    assert np.allclose(clearance(dirs, mixed), np.min(np.arccos(np.clip(dirs @ axes.T, -1, 1)) - half, axis=1))


def test_prepare_cloud_drops_exact_duplicates():
    pts = table(300)
    doubled = np.vstack([pts, pts[:50]])
    c = prepare_cloud(doubled)
    assert len(c) == len(np.unique(doubled, axis=0)) == len(pts)
