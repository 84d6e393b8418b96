"""The Edge-Preserving Filter: agreement with the literal window-by-window reading of the
thesis, its invariants, and the behaviour Sec. 2.2.2 promises (edges kept, outliers gone)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")
pytest.importorskip("scipy")

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.perception.epf import filter as epf
from secplan.perception.epf import denoise
from secplan.perception.epf.reference import denoise_reference

CASES = [
    ((40,), 7, None),  # 1-D signal, odd window
    ((31,), 10, None),  # even window
    ((12, 15), (4, 5), None),  # gray image, one size per axis
    ((9, 11, 3), 4, -1),  # colour image
    ((3, 8, 9), (3, 3), 0),  # channels first
    ((5, 6, 7), (3, 2, 4), None),  # volume
    ((4, 3, 5, 2), 2, None),  # 4-D
    ((30, 3), (7, 1), None),  # three independent columns
    ((8,), 8, None),  # window as long as the data
    ((6, 7), (1, 1), None),  # single-sample window
]


def _noisy(shape, seed=0):
    rng = np.random.default_rng(seed)
    x = rng.normal(50.0, 6.0, shape)
    x.reshape(-1)[::7] += 60.0  # outliers
    return x


@pytest.mark.parametrize("shape, window, channel_axis", CASES)
@pytest.mark.parametrize("update", ["non-edge", "noise"])
@pytest.mark.parametrize("protect_border", [True, False])
def test_matches_the_literal_reading(shape, window, channel_axis, update, protect_border):
    x = _noisy(shape)
    kw = {"channel_axis": channel_axis, "update": update, "protect_border": protect_border}
    fast = denoise(x, window, 10.0, **kw)
    slow = denoise_reference(x, window, 10.0, **kw)
    np.testing.assert_allclose(fast, slow, rtol=0, atol=1e-9)


@pytest.mark.parametrize("sigma, size", [(0.0, 5), (1.0, 3), (0.8, 7)])
def test_matches_with_other_presmoothing(sigma, size):
    x = _noisy((14, 13, 3), seed=2)
    kw = {"channel_axis": -1, "smoothing_sigma": sigma, "smoothing_size": size}
    np.testing.assert_allclose(
        denoise(x, 5, 12.0, **kw), denoise_reference(x, 5, 12.0, **kw), atol=1e-9
    )


def test_float32_matches_in_single_precision():
    x = _noisy((20, 17, 3), seed=3).astype(np.float32)
    fast = denoise(x, 6, 10.0, channel_axis=-1)
    assert fast.dtype == np.float32
    slow = denoise_reference(x, 6, 10.0, channel_axis=-1)
    np.testing.assert_allclose(fast, slow, atol=2e-3)


def test_parallel_kernels_match_serial(monkeypatch):
    x = _noisy((60, 70, 3), seed=4)
    monkeypatch.setattr(epf, "_SERIAL_WORK", 10**12)
    serial = denoise(x, 10, 10.0, channel_axis=-1)
    monkeypatch.setattr(epf, "_SERIAL_WORK", 0)
    parallel = denoise(x, 10, 10.0, channel_axis=-1)
    np.testing.assert_allclose(parallel, serial, atol=1e-9)
    # and a long 1-D signal, split into several runs
    s = _noisy((5000,), seed=5)
    monkeypatch.setattr(epf, "_SERIAL_WORK", 0)
    np.testing.assert_allclose(denoise(s, 11, 30.0), denoise_reference(s, 11, 30.0), atol=1e-9)


def test_workspace_is_not_shared_with_the_result():
    x = _noisy((30, 30), seed=6)
    first = denoise(x, 5, 10.0)
    keep = first.copy()
    denoise(x[::-1].copy(), 5, 10.0)  # same size: reuses the cached buffers
    np.testing.assert_array_equal(first, keep)


# ------------------------------------------------------------------------- invariants

small_arrays = st.builds(
    lambda shape, seed, scale: np.random.default_rng(seed).normal(0, scale, shape),
    st.lists(st.integers(3, 9), min_size=1, max_size=3).map(tuple),
    st.integers(0, 2**32 - 1),
    st.floats(0.5, 80.0),
)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(x=small_arrays, k=st.integers(1, 3), tau=st.floats(0.0, 60.0))
def test_output_stays_within_the_input_range(x, k, tau):
    out = denoise(x, k, tau)
    assert out.min() >= x.min() - 1e-9 and out.max() <= x.max() + 1e-9


@settings(max_examples=30, deadline=None)
@given(x=small_arrays, k=st.integers(1, 3))
def test_tau_zero_changes_nothing(x, k):
    # with tau = 0 only perfectly flat subwindows pass, and their weights are (0 - 0)**2
    np.testing.assert_array_equal(denoise(x, k, 0.0, smoothing_sigma=0.0), x)


@settings(max_examples=30, deadline=None)
@given(x=small_arrays, k=st.sampled_from([1, 3, 5]), tau=st.floats(0.0, 60.0))
def test_mirroring_the_data_mirrors_the_result(x, k, tau):
    # centred odd windows and mirrored boundaries make the filter flip-equivariant
    k = min(k, min(x.shape) if min(x.shape) % 2 else min(x.shape) - 1)
    axes = tuple(range(x.ndim))
    flipped = denoise(np.flip(x, axes), k, tau)
    np.testing.assert_allclose(np.flip(flipped, axes), denoise(x, k, tau), atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(level=st.floats(-1e3, 1e3), k=st.integers(1, 6), tau=st.floats(0.0, 50.0))
def test_constant_data_is_a_fixed_point(level, k, tau):
    x = np.full((7, 8), level)
    np.testing.assert_allclose(denoise(x, k, tau), x, rtol=1e-12, atol=1e-9)


def test_columns_with_a_window_of_one_are_independent():
    x = _noisy((200, 3), seed=7)
    joint = denoise(x, (11, 1), 30.0)
    for c in range(3):
        np.testing.assert_allclose(joint[:, c], denoise(x[:, c], 11, 30.0), atol=1e-9)


def test_channel_axis_position_does_not_matter():
    x = _noisy((10, 12, 3), seed=8)
    last = denoise(x, 4, 15.0, channel_axis=-1)
    first = denoise(np.moveaxis(x, -1, 0), 4, 15.0, channel_axis=0)
    np.testing.assert_allclose(np.moveaxis(first, 0, -1), last, atol=1e-9)


def test_weight_is_zero_where_the_data_is_left_alone():
    x = _noisy((20, 20), seed=9)
    _, weight = denoise(x, 5, 0.0, return_weight=True)
    assert weight.shape == x.shape and np.all(weight == 0)
    _out, weight = denoise(x, 5, 30.0, return_weight=True)
    assert np.all(weight >= 0) and weight.mean() > 0


# ------------------------------------------------------------------ what Sec. 2.2.2 promises


def _fig_2_6_signal(seed=0):
    """Thesis Fig. 2.6: 100 samples, Gaussian noise of variance 1, an outlier at sample 10,
    a colour edge from sample 50 on."""
    rng = np.random.default_rng(seed)
    clean = np.where(np.arange(100) < 50, 20.0, 60.0)
    noisy = clean + rng.normal(0.0, 1.0, 100)
    noisy[10] += 15.0
    return clean, noisy


def test_outlier_is_removed_and_the_edge_kept():
    clean, noisy = _fig_2_6_signal()
    out = denoise(noisy, 9, 10.0)
    assert abs(out[10] - clean[10]) < 2.0 < abs(noisy[10] - clean[10])
    # the step stays a step: samples on either side keep their own level
    assert abs(out[49] - 20.0) < 2.5 and abs(out[50] - 60.0) < 2.5
    assert np.sqrt(np.mean((out - clean) ** 2)) < np.sqrt(np.mean((noisy - clean) ** 2))


def test_a_large_tau_smooths_across_the_edge():
    _clean, noisy = _fig_2_6_signal()
    # tau far above the step (Fig. 2.11c): the edge is no longer preserved
    out = denoise(noisy, 9, 100.0)
    assert 25.0 < out[49] < 55.0 and 25.0 < out[50] < 55.0


def test_border_rule_limits_noise_updates_to_windows_that_see_it_inside():
    # a 3-sample window: the outlier is on the border of the windows centred beside it, so
    # with the rule only the window centred on it may pull it towards its mean
    x = np.zeros(21)
    x[10] = 8.0  # window mean 8/3: delta 5.3 > tau (noise), mean delta 3.6 <= tau
    kw = {"smoothing_sigma": 0.0, "update": "noise", "reading": "literal"}
    protected = denoise(x, 3, 4.0, **kw)
    unprotected = denoise(x, 3, 4.0, protect_border=False, **kw)
    assert unprotected[10] < protected[10] < 8.0
    w = (4.0 - 16.0 / 3.0) ** 2  # Eq. 2.9 weight of the outlier in one subwindow
    assert protected[10] == pytest.approx((8.0 + w * 8.0 / 3.0) / (1.0 + w))
    assert unprotected[10] == pytest.approx((8.0 + 3 * w * 8.0 / 3.0) / (1.0 + 3 * w))


@pytest.mark.parametrize(
    "dtype", [np.uint8, np.uint16, np.int16, np.int32, np.float16, np.float32, np.float64]
)
def test_output_dtype_equals_input_dtype(dtype):
    rng = np.random.default_rng(10)
    x = rng.integers(0, 120, (16, 16)).astype(dtype)
    out = denoise(x, 5, 20.0)
    assert out.dtype == np.dtype(dtype) and out.shape == x.shape


def test_integer_output_is_rounded_not_truncated():
    x = np.array([10, 11] * 10, dtype=np.uint8)
    out = denoise(x, 4, 5.0)
    assert set(np.unique(out)) <= {10, 11}
    ref = denoise_reference(x, 4, 5.0)
    np.testing.assert_array_equal(out, np.rint(ref).astype(np.uint8))


# ------------------------------------------------------------------------------ bad input


@pytest.mark.parametrize(
    "x, kwargs, message",
    [
        (np.array([]), {}, "x: is empty"),
        (np.zeros((0, 4)), {}, "x: is empty"),
        (np.array(3.0), {}, "x: is a single number"),
        (np.array([1.0, np.nan, 2.0]), {}, "x: holds NaN or infinity (first at index 1)"),
        (np.array([[1.0, 2.0], [np.inf, 0.0]]), {"window": 1}, "index (1, 0)"),
        (np.array([True, False] * 5), {}, "x: needs real numbers"),
        (np.ones(5, dtype=complex), {}, "x: needs real numbers"),
        (np.array(["a", "b"]), {}, "x: needs real numbers"),
        (np.zeros(10), {"window": 11}, "window: 11 is larger than the data along axis 0"),
        (
            np.zeros((10, 4, 3)),
            {"window": 5, "channel_axis": -1},
            "window: 5 is larger than the data along axis 1 (4 samples)",
        ),
        (np.zeros(10), {"window": 0}, "window: sizes must be at least 1"),
        (np.zeros(10), {"window": 2.5}, "window: must be a positive integer"),
        (np.zeros((5, 5)), {"window": (3, 3, 3)}, "window: has 3 sizes"),
        (np.zeros(10), {"tau": -1.0}, "tau: must be a finite number >= 0"),
        (np.zeros(10), {"tau": float("nan")}, "tau: must be a finite number >= 0"),
        (np.zeros(10), {"tau": "10"}, "tau: must be a number"),
        (np.zeros((4, 4)), {"channel_axis": 2}, "channel_axis: 2 is out of range"),
        (np.zeros(4), {"channel_axis": 0}, "channel_axis: a 1-D array"),
        (np.zeros((4, 4)), {"channel_axis": 1.0}, "channel_axis: must be an integer"),
        (np.zeros(10), {"update": "all"}, "update: must be one of"),
        (np.zeros(10), {"smoothing_size": 4}, "smoothing_size: must be an odd"),
        (np.zeros(10), {"smoothing_sigma": -0.1}, "smoothing_sigma: must be a finite"),
    ],
)
def test_bad_input_names_the_argument(x, kwargs, message):
    from secplan.errors import InputError

    args = {"window": 3, "tau": 10.0}
    args.update(kwargs)
    window, tau = args.pop("window"), args.pop("tau")
    with pytest.raises(InputError) as err:
        denoise(x, window, tau, **args)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_docstring_examples_run():
    import doctest

    assert doctest.testmod(epf, verbose=False).failed == 0
