"""The readings of Sec. 2.2.2 for the 1-D EPF, and the error-by-edge-distance analysis."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("scipy")
pytest.importorskip("numba")

from secplan.perception.epf import analysis as A
from secplan.perception.epf import quality as Q
from secplan.perception.epf import denoise

STEP = np.r_[np.zeros(40), np.full(40, 100.0)]  # step between samples 39 and 40


def _noisy(clean: np.ndarray, sigma: float, seed: int) -> np.ndarray:
    return clean + np.random.default_rng(seed).normal(0.0, sigma, clean.size)


@pytest.mark.parametrize("reading", list(A.DENOISE_READINGS))
@pytest.mark.parametrize("update", ["non-edge", "noise"])
@pytest.mark.parametrize("border", ["outermost", "off"])
def test_the_denoise_readings_are_what_denoise_computes(reading, update, border):
    x = Q.add_salt_pepper(_noisy(Q.alternating_line(300, 50), 10.0, 1), 0.05, np.random.default_rng(2))
    base = A.READINGS[A.DENOISE_READINGS[reading]]
    ours = A.epf_1d(x, 11, 30.0, A.Reading(weight=base.weight, update=update, border=border)).out
    fast = denoise(x, 11, 30.0, update=update, protect_border=border == "outermost",
                   reading=reading)
    np.testing.assert_allclose(ours, fast, atol=1e-9)


def test_the_default_reading_is_denoise_s_default():
    x = _noisy(Q.sawtooth(), 10.0, 8)
    ours = A.epf_1d(x, 11, 30.0, A.READINGS[A.DEFAULT_READING]).out
    np.testing.assert_allclose(ours, denoise(x, 11, 30.0), atol=1e-9)
    assert A.DENOISE_READINGS["delta-m"] == A.DEFAULT_READING


def test_class_counts_cover_every_subwindow():
    res = A.epf_1d(_noisy(STEP, 5.0, 3), 11, 30.0)
    assert (res.counts.sum(axis=1) == 11).all()


def test_the_printed_weight_pulls_the_step_samples_across_the_edge():
    # a window holding 2 samples of a 100-step has delta_m = 29.75 <= tau = 30: it passes
    # the edge test, and its inner step sample, 'noise' with delta = 81.8, gets the weight
    # (30 - 81.8)**2 = 2683 towards a mean of 18.2
    out = A.epf_1d(STEP, 11, 30.0, A.READINGS["literal (Eq. 2.9)"]).out
    assert out[40] < 60 and out[39] > 40  # the step samples land near the middle
    for name in ("border run", "weight delta_m", "weight delta_m + border run"):
        out = A.epf_1d(STEP, 11, 30.0, A.READINGS[name]).out
        assert out[39] < 5 and out[40] > 95, name
    # the border rule is what stops the one-sample case: without it more samples cross
    off = A.epf_1d(STEP, 11, 30.0, A.READINGS["no border rule"]).out
    assert abs(off[38] - STEP[38]) > 30


def test_on_a_noisy_step_the_edge_readings_keep_the_samples_on_their_side():
    clean = np.tile(STEP, 5)
    errors = {}
    for name in ("literal (Eq. 2.9)", "border run", "weight delta_m"):
        outs = [A.epf_1d(_noisy(clean, 10.0, s), 11, 30.0, A.READINGS[name]).out for s in range(5)]
        t = A.error_by_edge_distance(clean, outs)
        errors[name] = t.rmse[0]  # samples next to a step
    assert errors["literal (Eq. 2.9)"] > 25
    assert errors["border run"] < 12 and errors["weight delta_m"] < 8


def test_on_a_flat_stretch_the_epf_beats_the_median():
    x = _noisy(np.zeros(1000), 10.0, 4)
    median = Q.rmse(np.zeros(1000), Q.FILTERS_1D["Median"](x))
    for name in ("literal (Eq. 2.9)", "weight centre (A.5)", "weight delta_m", "border run"):
        out = A.epf_1d(x, 11, 30.0, A.READINGS[name]).out
        assert Q.rmse(np.zeros(1000), out) < 0.7 * median, name


def test_noise_only_leaves_gaussian_noise_in_place():
    x = _noisy(np.full(1000, 50.0), 10.0, 5)
    clean = np.full(1000, 50.0)
    literal = Q.rmse(clean, A.epf_1d(x, 11, 30.0, A.READINGS["noise only"]).out)
    default = Q.rmse(clean, A.epf_1d(x, 11, 30.0, A.READINGS["literal (Eq. 2.9)"]).out)
    assert literal > 9.0 and default < 3.0


def test_the_intensity_factor_matters_only_where_the_weight_is_small():
    bright = _noisy(np.full(500, 100.0), 3.0, 6)
    a = A.epf_1d(bright, 11, 30.0, A.Reading(factor="intensity")).out
    b = A.epf_1d(bright, 11, 30.0, A.Reading(factor="class")).out
    assert np.abs(a - b).max() < 0.01
    dark = np.abs(np.random.default_rng(7).normal(0.0, 1e-4, 500))  # values ~1e-4
    a = A.epf_1d(dark, 11, 30.0, A.Reading(factor="intensity")).out
    b = A.epf_1d(dark, 11, 30.0, A.Reading(factor="class")).out
    assert b.std() < 0.3 * dark.std() and a.std() > 2 * b.std()  # measured: 0.25, 2.5x


def test_the_centre_target_moves_only_the_centre_of_a_passing_subwindow():
    # the step samples' own subwindows hold 5-6 step samples: colour edges, kept exactly
    out = A.epf_1d(STEP, 11, 30.0, A.READINGS["centre target (Eq. 2.9 index)"]).out
    assert out[39] == 0.0 and out[40] == 100.0
    # a sample 4 away sees 2 step samples in its own window (delta_m 29.75): moved to 18.2
    assert out[36] == pytest.approx(200 / 11, abs=0.5)


def test_the_weight_readings_differ_where_claimed():
    # on the clean 100-step the 2-sample windows pass (delta_m 29.75): there the printed
    # weight, the centre's (A.5) and delta_m's give the step samples 54, 11 and 1.6
    outs = {n: A.epf_1d(STEP, 11, 30.0, A.READINGS[n]).out for n in
            ("literal (Eq. 2.9)", "weight centre (A.5)", "weight delta_m")}
    assert np.abs(outs["literal (Eq. 2.9)"] - outs["weight centre (A.5)"]).max() > 10
    assert np.abs(outs["literal (Eq. 2.9)"] - outs["weight delta_m"]).max() > 10


def test_edge_distance_counts_from_both_sides_of_a_step():
    d = A.edge_distance(STEP)
    assert d[39] == d[40] == 0 and d[38] == d[41] == 1 and d[0] == 39
    assert (A.edge_distance(Q.sinusoid()) > 1000).all()  # no steps at all


def test_the_bins_sum_to_the_total_error():
    clean = Q.alternating_line()
    draws = [Q.NOISES_1D["both"](clean, np.random.default_rng(s)) for s in range(4)]
    res = [A.epf_1d(d) for d in draws]
    t = A.error_by_edge_distance(clean, [r.out for r in res], res)
    mean_mse = np.mean([Q.rmse(clean, r.out) ** 2 for r in res])
    assert t.mse_share.sum() == pytest.approx(t.mse, rel=1e-12)
    assert t.mse == pytest.approx(mean_mse, rel=1e-12)
    assert t.samples.sum() == clean.size
    np.testing.assert_allclose(t.counts.sum(axis=1), 11.0)
    # every bin's RMSE and sample count reproduce its share
    np.testing.assert_allclose(t.rmse**2 * t.samples / clean.size, t.mse_share, rtol=1e-12)


# -- the 2-D analysis ---------------------------------------------------------------------------
def _image(rng, channels=3):
    img = np.zeros((23, 19, channels))
    img[:, 9:] = 100.0
    img[12:, :, 0] += 60.0
    return img + rng.normal(0.0, 5.0, img.shape)


@pytest.mark.parametrize("window,tau,border", [((4, 5), 10.0, True), ((3, 3), 30.0, True),
                                               ((5, 5), 30.0, False), ((10, 10), 10.0, True)])
@pytest.mark.parametrize("reading", ["delta-m", "literal", "centre"])
def test_epf_2d_is_what_denoise_computes(window, tau, border, reading):
    img = _image(np.random.default_rng(1))
    res = A.epf_2d(img, window, tau, protect_border=border, reading=reading)
    out, weight = denoise(img, window, tau, channel_axis=-1, protect_border=border,
                          return_weight=True, reading=reading)
    np.testing.assert_allclose(res.out, out, atol=1e-9)
    np.testing.assert_allclose(res.omega, weight, rtol=1e-9, atol=1e-7)
    # every pixel lies in exactly N subwindows, each gives it one class
    assert (res.counts.sum(axis=2) == window[0] * window[1]).all()


def test_epf_2d_on_one_channel():
    img = _image(np.random.default_rng(2), channels=1)[:, :, 0]
    np.testing.assert_allclose(A.epf_2d(img, (4, 4), 10.0).out, denoise(img, (4, 4), 10.0),
                               atol=1e-9)


def test_edge_distance_2d_is_the_chessboard_distance_to_a_step():
    img = np.zeros((6, 8))
    img[:, 5:] = 100.0
    d = A.edge_distance_2d(img, jump=30.0)
    assert (d[:, 4] == 0).all() and (d[:, 5] == 0).all()
    assert (d[:, 0] == 4).all() and (d[:, 7] == 2).all()
    assert (A.edge_distance_2d(np.zeros((4, 4)), 30.0) > 4).all()


def test_the_2d_bins_sum_to_the_total_error():
    rng = np.random.default_rng(3)
    clean = _image(rng) * 0 + np.where(np.arange(19) > 9, 120.0, 20.0)[None, :, None]
    noisy = clean + rng.normal(0.0, 5.0, clean.shape)
    res = A.epf_2d(noisy, (5, 5), 30.0)
    t = A.error_by_edge_distance_2d(clean, [res.out], [res], jump=30.0)
    assert t.mse_share.sum() == pytest.approx(t.mse)
    used = t.samples > 0
    assert t.counts[used].sum(axis=1) == pytest.approx(np.full(used.sum(), 25.0))
    # on a clean step far above tau the pixels at the step see edge subwindows, far ones not
    last = np.flatnonzero(used)[-1]
    assert t.counts[0, 0] > t.counts[last, 0]
