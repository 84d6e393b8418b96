"""Cross-check against the thesis author's OpenCV implementation (cv2.ximgproc).

The two formulations coincide inside the image (where every subwindow lies within it) and
when the total weight of a pixel is large; there the results agree to one grey level (OpenCV
truncates). Elsewhere they differ by design, and these tests pin down how (docs/epf.md).
"""

from __future__ import annotations

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")
if not hasattr(cv2, "ximgproc"):
    pytest.skip("OpenCV contrib (ximgproc) is not installed", allow_module_level=True)

from secplan.perception.epf import denoise


def _image(shape=(40, 52), sigma=2.0, seed=3):
    rng = np.random.default_rng(seed)
    img = rng.normal(110.0, sigma, shape + (3,))
    img[15:, 25:] += 60.0  # a colour edge
    return np.clip(img, 0, 255).astype(np.uint8)


def _ours_on_opencv_smoothing(img, d, tau):
    """Our filter on OpenCV's own pre-smoothed image (5 x 5, sigma 0.3, 8-bit), smoothing off.

    Both then classify from identical numbers; our float smoothing would differ by a
    fraction of a grey level, enough to flip a subwindow whose mean distance is at tau.
    """
    smoothed = cv2.GaussianBlur(img, (5, 5), 0.3, 0.3).astype(np.float64)
    return denoise(
        smoothed,
        d,
        tau,
        channel_axis=-1,
        smoothing_sigma=0.0,
        protect_border=False,
        return_weight=True,
        reading="literal",  # OpenCV weighs each sample by its own distance (Eq. 2.9)
    )


def _interior(shape, d):
    mask = np.zeros(shape[:2], dtype=bool)
    mask[d - 1 : shape[0] - d, d - 1 : shape[1] - d] = True
    return mask


@pytest.mark.parametrize(
    "d, tau, sigma", [(3, 15.0, 1.0), (5, 20.0, 2.0), (8, 20.0, 2.0), (10, 25.0, 3.0)]
)
def test_agrees_where_the_formulations_coincide(d, tau, sigma):
    img = _image(sigma=sigma)
    theirs = cv2.ximgproc.edgePreservingFilter(img, d, tau).astype(int)
    ours, weight = _ours_on_opencv_smoothing(img, d, tau)
    # OpenCV weighs by the pixel's own intensity as well; the factor cancels in Theta/Omega
    # except for the "+1" of Omega's initial value, which is negligible for large weights
    region = _interior(img.shape, d) & (weight >= 1e3)
    assert region.mean() > 0.3
    diff = np.floor(ours).astype(int) - theirs
    assert np.abs(diff[region]).max() <= 1
    assert (diff[region] == 0).mean() > 0.97


def test_opencv_leaves_the_last_row_and_column_alone():
    img = _image(sigma=4.0)
    theirs = cv2.ximgproc.edgePreservingFilter(img, 5, 20.0)
    np.testing.assert_array_equal(theirs[-1], img[-1])
    np.testing.assert_array_equal(theirs[:, -1], img[:, -1])
    ours = denoise(img, 5, 20.0, channel_axis=-1)
    assert np.count_nonzero(ours[-1] != img[-1]) > img.shape[1]  # filtered like the middle


def test_weak_weights_differ_because_opencv_weighs_by_intensity():
    # near the threshold only a few subwindows contribute and Omega's initial 1 matters:
    # OpenCV's weights are the intensity (about 110 here) times ours, so it pulls such
    # pixels much further towards the means. Inside the image and at strong weights the
    # two still agree (previous test); here they must not.
    img = _image(sigma=5.0)
    theirs = cv2.ximgproc.edgePreservingFilter(img, 10, 10.0).astype(int)
    ours, weight = _ours_on_opencv_smoothing(img, 10, 10.0)
    inside = _interior(img.shape, 10)
    diff = np.abs(np.floor(ours).astype(int) - theirs)
    weak = inside & (weight > 0) & (weight < 1.0)
    assert weak.any() and diff[weak].max() >= 3
    assert np.abs(diff[inside & (weight >= 1e3)]).max() <= 1
