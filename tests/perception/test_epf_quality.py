"""The benchmark protocols of thesis Sec. 2.3.3-2.3.4, run small."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("cv2")
pytest.importorskip("scipy")
pytest.importorskip("numba")

from secplan.perception.epf import quality as Q
from secplan.perception.epf import denoise


def test_signals_follow_their_definitions():
    line, saw, sine = Q.alternating_line(), Q.sawtooth(), Q.sinusoid()
    assert line.shape == saw.shape == sine.shape == (1000,)
    assert set(np.unique(line)) == {Q.LOW, Q.HIGH} and line[99] != line[100]
    assert saw[0] == 0 and saw[99] == 99 and saw[100] == 0
    np.testing.assert_allclose(sine[:250], sine[250:500], atol=1e-9)  # wavelength 250
    assert sine.min() == pytest.approx(Q.LOW, abs=0.01) and sine.max() == pytest.approx(
        Q.HIGH, abs=0.01
    )


def test_salt_and_pepper_hits_the_requested_share():
    rng = np.random.default_rng(0)
    x = np.full(1000, 50.0)
    y = Q.add_salt_pepper(x, 0.05, rng)
    changed = y != x
    assert changed.sum() == 50 and set(np.unique(y[changed])) <= {Q.PEPPER, Q.SALT}


def test_image_corruption_touches_one_channel_of_four_percent():
    rng = np.random.default_rng(1)
    img = np.full((50, 40, 3), 128, dtype=np.uint8)
    noisy = Q.corrupt_image(img, rng, sigma=0.0)
    per_pixel = (noisy != img).sum(axis=2)
    assert per_pixel.max() == 1 and per_pixel.sum() == round(0.04 * 50 * 40)


def test_scores_follow_eqs_2_14_and_2_15():
    a = np.array([0.0, 100.0, 50.0, 50.0])
    b = a + np.array([10.0, -10.0, 10.0, -10.0])
    assert Q.rmse(a, b) == pytest.approx(10.0)
    assert Q.psnr(a, b) == pytest.approx(20.0)  # 20 log10(100 / 10)
    assert Q.psnr(a, a) == float("inf")


def test_the_one_dimensional_protocol_runs_and_epf_helps_on_gaussian_noise():
    table = Q.run_1d(trials=3, seed=2)
    assert len(table) == 9
    for scores in table.values():
        assert set(scores) == {"Original", "EPF", "Gaussian", "Bilateral", "Median"}
    sine = table[("sinusoid", "gaussian")]
    assert sine["EPF"][1] > sine["Original"][1] + 5.0  # measured: about 11 dB better


def test_the_image_protocol_runs_on_a_crop():
    image = Q.sample_images()["astronaut"][100:228, 150:278]
    filters = {
        "EPF tau 30": lambda im: denoise(im, Q.epf_window(im.shape), 30.0, channel_axis=-1),
        "Median": Q.FILTERS_2D["Median"],
    }
    scores = Q.run_2d({"crop": image}, Q.corrupt_image, filters, repeats=1, seed=3)
    assert scores["EPF tau 30"][0] < scores["Original"][0]
    assert scores["EPF tau 30"][1] > scores["Original"][1] + 2.0


def test_epf_window_follows_the_thesis_rule():
    assert Q.epf_window((481, 321, 3)) == (10, 10)
    assert Q.epf_window((3000, 1800, 3)) == (20, 12)
