"""Issue 29: the noise estimate, ``tau="auto"``, the no-op warning, and the default reading
under the thesis's 1-D protocol (Sec. 2.3.4)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("scipy")
pytest.importorskip("numba")

from secplan.errors import InputError
from secplan.perception.epf import DEFAULT_READING, denoise
from secplan.perception.epf import noise as N
from secplan.perception.epf import quality as Q


def _draws(signal, noise, trials, seed=0):
    rng = np.random.default_rng(seed)
    clean = Q.SIGNALS[signal]()
    return clean, [Q.NOISES_1D[noise](clean, rng) for _ in range(trials)]


def test_the_estimate_finds_gaussian_noise_and_impulses():
    clean, (g,) = _draws("alternating line", "gaussian", 1)
    est = N.estimate_noise(g, 11)
    assert est.sigma == pytest.approx(10.0, rel=0.1) and est.impulse_fraction < 0.005
    assert est.tau == pytest.approx(3.0 * np.sqrt(2 / np.pi) * est.sigma)  # 3 E[chi_1] sigma
    _, (sp,) = _draws("sawtooth", "s&p", 1)
    est = N.estimate_noise(sp, 11)
    assert est.sigma < 0.5 and 0.03 < est.impulse_fraction < 0.06  # 5 %, some at their level
    assert 25 < est.tau < 40  # two impulses of ~90 may pass an 11-sample subwindow


def test_rgb_estimate_is_per_channel_and_the_rule_uses_the_channel_count():
    rng = np.random.default_rng(3)
    img = np.full((120, 160, 3), 100.0) + rng.normal(0.0, 5.0, (120, 160, 3))
    est = N.estimate_noise(img, 10, channel_axis=-1)
    assert est.sigma == pytest.approx(5.0, rel=0.1) and est.channels == 3
    assert est.tau == pytest.approx(3.0 * 1.5958 * est.sigma, rel=1e-3)  # E[chi_3] = 1.5958


def test_tau_auto_in_the_api_is_the_rule():
    _, (x,) = _draws("sinusoid", "both", 1, seed=4)
    np.testing.assert_array_equal(denoise(x, 11, "auto"), denoise(x, 11, N.auto_tau(x, 11)))
    with pytest.raises(InputError, match="tau: must be a number"):
        denoise(x, 11, "automatic")


def test_constant_data_estimate_zero_and_a_run_on_them_warns_without_a_tau_to_try():
    x = np.full(200, 7.0)
    est = N.estimate_noise(x, 11)
    assert est.sigma == 0 and est.tau == 0
    message = N.no_op_warning(30.0, N.changed_fraction(x, denoise(x, 11, 30.0)), 0.0, est)
    assert message is not None and "the data look noise-free" in message


@pytest.mark.parametrize("signal", list(Q.SIGNALS))
@pytest.mark.parametrize("noise", list(Q.NOISES_1D))
def test_tau_auto_is_within_10_percent_of_the_best_fixed_tau(signal, noise):
    """The issue's target on every 1-D setting (10 draws; best of tau 10, 15, ..., 60)."""
    clean, draws = _draws(signal, noise, 10, seed=11)
    auto = np.mean([Q.rmse(clean, denoise(d, 11, "auto")) for d in draws])
    best = min(np.mean([Q.rmse(clean, denoise(d, 11, float(t))) for d in draws])
               for t in range(10, 61, 5))
    assert auto <= 1.10 * best


def test_tau_auto_on_a_photograph_is_within_10_percent_of_the_best_fixed_tau():
    # a 214 x 320 crop at full resolution: fast enough for a test. (Downsampled photographs
    # hold more texture per pixel, which the estimate counts as noise: docs/epf.md)
    image = Q.sample_images()["rocket"][100:314, 100:420].copy()
    noisy = Q.corrupt_image(image, np.random.default_rng(2))
    auto = Q.rmse(image, denoise(noisy, 10, "auto", channel_axis=-1))
    best = min(Q.rmse(image, denoise(noisy, 10, float(t), channel_axis=-1))
               for t in range(10, 61, 5))
    assert auto <= 1.10 * best


def test_the_warning_fires_on_a_no_op_and_not_on_work():
    rng = np.random.default_rng(6)
    x = np.r_[np.zeros(300), np.full(300, 255.0)] + rng.normal(0.0, 35.0, 600)
    est = N.estimate_noise(x, 11)
    out = denoise(x, 11, 2.0)
    changed = N.changed_fraction(x, out)
    message = N.no_op_warning(2.0, changed, N.rms_change(x, out), est)
    assert message is not None and message.startswith("tau 2 ") and "\n" not in message
    assert f"try --tau {est.tau:.3g}" in message
    out = denoise(x, 11, est.tau)
    assert N.no_op_warning(est.tau, N.changed_fraction(x, out), N.rms_change(x, out), est) is None


def test_the_default_reading_beats_the_literal_one_and_the_baselines_under_the_protocol():
    """Sec. 2.3.4's nine settings, 10 draws each (fixed seeds). The thesis's Table 2.2 values
    are withheld from the reference copy, so its claim is checked instead: "in almost all
    experiments EPF outperforms other standard 1d filtering methods". With 1,000 draws the
    default beats Gaussian, bilateral and median together in 5 of 9 settings, the literal
    Eq. 2.9 in 1 (docs/benchmarks.md, epf-1d); and it beats the literal reading in all 9."""
    assert DEFAULT_READING == "delta-m"
    filters = {
        "default": lambda x: denoise(x, 11, 30.0),
        "literal": lambda x: denoise(x, 11, 30.0, reading="literal"),
        **{b: Q.FILTERS_1D[b] for b in ("Gaussian", "Bilateral", "Median")},
    }
    table = Q.run_1d(10, seed=0, filters=filters)
    beats_literal = sum(s["default"][0] < s["literal"][0] for s in table.values())
    beats_all = sum(s["default"][0] < min(s[b][0] for b in ("Gaussian", "Bilateral", "Median"))
                    for s in table.values())
    literal_beats_all = sum(
        s["literal"][0] < min(s[b][0] for b in ("Gaussian", "Bilateral", "Median"))
        for s in table.values())
    assert beats_literal == 9
    assert beats_all >= 4 and literal_beats_all <= 2


def test_bad_reading_is_refused_naming_the_argument():
    with pytest.raises(InputError, match="reading: must be one of 'delta-m', 'literal', 'centre'"):
        denoise(np.zeros(20), 5, 1.0, reading="thesis")
