"""The APE error budget: heading and scale parts of a trajectory error."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.perception.evo.evaluation import error_budget
from secplan.perception.evo.so3 import exp_so3

from secplan.errors import InputError


def flight(n: int = 200):
    """A curved, slightly climbing flight with the body heading along the path."""
    t = np.linspace(0.0, 20.0, n)
    p = np.column_stack([10 * np.sin(0.15 * t) + t, 8 * (1 - np.cos(0.2 * t)), 0.05 * t])
    yaw = np.unwrap(np.arctan2(np.gradient(p[:, 1]), np.gradient(p[:, 0])))
    R = exp_so3(np.column_stack([np.zeros((n, 2)), yaw]))
    return p, R


def with_heading_drift(p, R, rate: float, scale: float = 1.0):
    """The estimate a filter with a heading drifting by ``rate`` per frame would give."""
    n = len(p)
    psi = rate * np.arange(n)
    Rz = exp_so3(np.column_stack([np.zeros((n, 2)), psi]))
    steps = np.einsum("nij,nj->ni", Rz[:-1], np.diff(p, axis=0)) * scale
    est_p = p[0] + np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    return est_p, np.einsum("nij,njk->nik", Rz, R)


def test_a_pure_heading_drift_is_all_heading():
    p, R = flight()
    est_p, est_R = with_heading_drift(p, R, np.radians(0.02))
    b = error_budget(est_p, est_R, p, R, window=20)
    assert b["ape_rmse"] > 0.3
    assert b["ape_without_heading"] < 1e-6
    assert b["heading_error_deg"] == pytest.approx(0.02 * 199, rel=1e-6)
    assert b["window_scale"] == pytest.approx([1.0] * 10, abs=1e-3)  # turning keeps the length


def test_a_pure_scale_error_is_not_heading():
    p, R = flight()
    est_p = p[0] + 0.97 * (p - p[0])
    b = error_budget(est_p, R, p, R, window=20, segments=4)
    assert b["ape_without_heading"] == pytest.approx(b["ape_rmse"], rel=1e-7)
    assert b["scale"] == pytest.approx(0.97, rel=1e-7)
    assert b["window_scale"] == pytest.approx([0.97] * 4, rel=1e-7)
    assert b["heading_error_deg"] == pytest.approx(0.0, abs=1e-5)


@settings(max_examples=25, deadline=None)
@given(rate=st.floats(-5e-4, 5e-4), scale=st.floats(0.9, 1.1))
def test_removing_the_heading_leaves_exactly_the_scale_error(rate, scale):
    p, R = flight(120)
    est_p, est_R = with_heading_drift(p, R, rate, scale)
    b = error_budget(est_p, est_R, p, R, window=10)
    scaled = p[0] + scale * (p - p[0])
    assert b["ape_without_heading"] == pytest.approx(np.sqrt(np.mean(np.sum((scaled - p) ** 2, 1))), abs=1e-7)
    assert b["window_scale"] == pytest.approx([scale] * 10, rel=1e-3)


@pytest.mark.parametrize(
    "kw, word",
    [({"window": 0}, "window"), ({"window": 500}, "window"), ({"window": 5, "segments": 0}, "segments")],
)
def test_bad_arguments_name_themselves(kw, word):
    p, R = flight(50)
    with pytest.raises(InputError, match=word):
        error_budget(p, R, p, R, **kw)
    with pytest.raises(InputError, match="positions"):
        error_budget(p[:-1], R, p, R, window=5)
    with pytest.raises(InputError, match="rotations"):
        error_budget(p, R[:-1], p, R, window=5)
