"""The thesis's denoising protocols (Sec. 2.3.3 and 2.3.4): test data, noise, filters, scores.

Everything the quality benchmark needs, as plain functions so that tests can run the same
protocol on a few trials:

* 1-D signals of Sec. 2.3.4: :func:`alternating_line`, :func:`sawtooth`, :func:`sinusoid`;
* noise models of Eq. 2.1 and the text after it: :func:`add_gaussian`,
  :func:`add_salt_pepper` (1-D) and :func:`corrupt_image` (Gaussian on every channel plus
  salt and pepper on one channel of a share of the pixels);
* scores: :func:`rmse` (Eq. 2.14) and :func:`psnr` (Eq. 2.15, peak = max of the original);
* the classic filters with the thesis's parameters: :data:`FILTERS_1D`, :data:`FILTERS_2D`;
* :func:`run_1d` and :func:`run_2d`, which return mean RMSE/PSNR per setting and filter.

Choices the thesis leaves open (signal amplitude, salt value, the 1-D median's
implementation) are listed in ``docs/epf.md``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping

import numpy as np
from secplan.perception.epf import denoise

# ------------------------------------------------------------------------------- signals

SIGNAL_LENGTH = 1000  # samples per test line (Sec. 2.3.4)
LOW, HIGH = 0.0, 100.0  # level of the 1-D signals (the sawtooth's natural 0..100)
SALT, PEPPER = HIGH, LOW  # "set to either 0 or its maximum value": the signal's range


def alternating_line(n: int = SIGNAL_LENGTH, period: int = 100) -> np.ndarray:
    """A line that switches between LOW and HIGH every ``period`` samples."""
    return np.where((np.arange(n) // period) % 2 == 0, LOW, HIGH).astype(np.float64)


def sawtooth(n: int = SIGNAL_LENGTH, period: int = 100) -> np.ndarray:
    """``f(x) = x - floor_100(x)``: rises from 0 to 99 and drops back every 100 samples."""
    x = np.arange(n, dtype=np.float64)
    return x - period * np.floor(x / period)


def sinusoid(n: int = SIGNAL_LENGTH, wavelength: float = 250.0) -> np.ndarray:
    """``sin(2 pi x / 250)`` scaled to LOW..HIGH (the thesis gives the shape, not the level)."""
    x = np.arange(n, dtype=np.float64)
    return LOW + (HIGH - LOW) * 0.5 * (1.0 + np.sin(2.0 * np.pi * x / wavelength))


SIGNALS: dict[str, Callable[[], np.ndarray]] = {
    "alternating line": alternating_line,
    "sawtooth": sawtooth,
    "sinusoid": sinusoid,
}

# --------------------------------------------------------------------------------- noise


def add_gaussian(x: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    """``x + n`` with ``n`` white Gaussian, zero mean, standard deviation ``sigma`` (Eq. 2.1)."""
    return x + rng.normal(0.0, sigma, size=x.shape)


def add_salt_pepper(
    x: np.ndarray,
    fraction: float,
    rng: np.random.Generator,
    *,
    low: float = PEPPER,
    high: float = SALT,
) -> np.ndarray:
    """Set ``fraction`` of the samples (chosen without repetition) to ``low`` or ``high``."""
    out = np.array(x, dtype=np.float64, copy=True)
    flat = out.reshape(-1)
    count = round(fraction * flat.size)
    where = rng.choice(flat.size, size=count, replace=False)
    flat[where] = np.where(rng.random(count) < 0.5, low, high)
    return out


NOISES_1D: dict[str, Callable[[np.ndarray, np.random.Generator], np.ndarray]] = {
    "gaussian": lambda x, rng: add_gaussian(x, 10.0, rng),
    "s&p": lambda x, rng: add_salt_pepper(x, 0.05, rng),
    "both": lambda x, rng: add_gaussian(add_salt_pepper(x, 0.05, rng), 10.0, rng),
}


def corrupt_image(
    image: np.ndarray,
    rng: np.random.Generator,
    *,
    sigma: float = 5.0,
    salt_pepper: float = 0.04,
) -> np.ndarray:
    """Thesis Sec. 2.3.3: Gaussian noise on every channel, then salt and pepper on one
    (random) channel of ``salt_pepper`` of the pixels; rounded and clipped to uint8."""
    noisy = image.astype(np.float64) + rng.normal(0.0, sigma, size=image.shape)
    if salt_pepper > 0:
        pixels = image.shape[0] * image.shape[1]
        count = round(salt_pepper * pixels)
        where = rng.choice(pixels, size=count, replace=False)
        rows, cols = np.unravel_index(where, image.shape[:2])
        chans = rng.integers(0, image.shape[2], size=count)
        noisy[rows, cols, chans] = np.where(rng.random(count) < 0.5, 0.0, 255.0)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


# -------------------------------------------------------------------------------- scores


def rmse(original: np.ndarray, denoised: np.ndarray) -> float:
    """Root-mean-square error over all samples and channels (Eq. 2.14)."""
    diff = np.asarray(original, dtype=np.float64) - np.asarray(denoised, dtype=np.float64)
    return float(np.sqrt(np.mean(diff * diff)))


def psnr(original: np.ndarray, denoised: np.ndarray) -> float:
    """``20 log10(max(original) / RMSE)`` in dB (Eq. 2.15); infinite for a perfect copy."""
    error = rmse(original, denoised)
    peak = float(np.max(original))
    return float("inf") if error == 0 else 20.0 * np.log10(peak / error)


# ------------------------------------------------------------------------------- filters


def _row(x: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(x, dtype=np.float32).reshape(1, -1)


def _gaussian_1d(x: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.GaussianBlur(_row(x), (7, 7), 3.0).ravel()


def _bilateral_1d(x: np.ndarray, sigma_c: float = 30.0, sigma_s: float = 30.0) -> np.ndarray:
    # the bilateral filter along the signal, radius 1.5 sigma_s as OpenCV chooses it, with
    # OpenCV's default border; cv2.bilateralFilter on a one-row image would also weigh the
    # mirrored copies of the row above and below, and takes 50 times longer
    radius = round(1.5 * sigma_s)
    padded = np.pad(np.asarray(x, dtype=np.float64), radius, mode="reflect")
    n = len(x)
    num = np.zeros(n)
    den = np.zeros(n)
    for dx in range(-radius, radius + 1):
        shifted = padded[radius + dx : radius + dx + n]
        w = np.exp(-(dx * dx) / (2 * sigma_s**2) - (shifted - x) ** 2 / (2 * sigma_c**2))
        num += w * shifted
        den += w
    return num / den


def _median_1d(x: np.ndarray) -> np.ndarray:
    # cv2.medianBlur takes float data only up to 5 taps; scipy's is the same median with
    # OpenCV's default border (mirror without repeating the edge sample)
    from scipy.ndimage import median_filter

    return median_filter(x, size=9, mode="mirror")


def _epf_1d(x: np.ndarray) -> np.ndarray:
    return denoise(x, 11, 30.0)


#: Sec. 2.3.4: EPF N = 11, tau = 30; Gaussian 7 taps, sigma 3; bilateral sigma_c = sigma_s
#: = 30; median 9 taps
FILTERS_1D: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "EPF": _epf_1d,
    "Gaussian": _gaussian_1d,
    "Bilateral": _bilateral_1d,
    "Median": _median_1d,
}


def epf_window(shape: tuple[int, ...]) -> tuple[int, int]:
    """Sec. 2.3.3: subwindow = image size / 150 per axis, at least 10 x 10."""
    return tuple(max(10, round(n / 150)) for n in shape[:2])  # type: ignore[return-value]


def _epf_2d(image: np.ndarray, tau: float = 10.0) -> np.ndarray:
    return denoise(image, epf_window(image.shape), tau, channel_axis=-1)


def _opencv_epf_2d(image: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.ximgproc.edgePreservingFilter(image, epf_window(image.shape)[0], 10.0)


def _gaussian_2d(image: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.GaussianBlur(image, (5, 5), 2.0)


def _bilateral_2d(image: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.bilateralFilter(image, -1, 110.0, 5.0)


def _median_2d(image: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.medianBlur(image, 3)


def _nlm_2d(image: np.ndarray) -> np.ndarray:
    import cv2

    return cv2.fastNlMeansDenoisingColored(image, None, 7, 7, 7, 21)


#: Sec. 2.3.3: EPF window size/150 (>= 10), tau = 10; Gaussian 5 x 5, sigma 2; bilateral
#: sigma_c = 110, sigma_s = 5; median 3; NLM h = h_colour = 7, template 7, search 21
FILTERS_2D: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "EPF": _epf_2d,
    "OpenCV EPF": _opencv_epf_2d,
    "Bilateral": _bilateral_2d,
    "Gaussian": _gaussian_2d,
    "Median": _median_2d,
    "NLM": _nlm_2d,
}


def sample_images() -> dict[str, np.ndarray]:
    """Colour photographs that ship inside scikit-image (no download), as uint8 RGB."""
    from skimage import data

    names = (
        "astronaut",
        "chelsea",
        "coffee",
        "rocket",
        "immunohistochemistry",
        "hubble_deep_field",
    )
    return {name: np.ascontiguousarray(getattr(data, name)()[..., :3]) for name in names}


# ----------------------------------------------------------------------------- protocols

Table = dict[tuple[str, str], dict[str, tuple[float, float]]]


def run_1d(
    trials: int = 1000,
    seed: int = 0,
    filters: Mapping[str, Callable[[np.ndarray], np.ndarray]] = FILTERS_1D,
    progress: Callable[[int], None] | None = None,
    noises: Mapping[str, Callable[[np.ndarray, np.random.Generator], np.ndarray]] = NOISES_1D,
    signals: Mapping[str, Callable[[], np.ndarray]] = SIGNALS,
) -> Table:
    """Sec. 2.3.4: every signal x noise, ``trials`` draws; mean (RMSE, PSNR) per filter.

    Returns ``{(signal, noise): {"Original": (rmse, psnr), filter: (rmse, psnr), ...}}``;
    "Original" scores the noisy input itself. ``signals`` replaces the three test lines
    (the 1-D benchmark also runs the thesis's levels read other ways).
    """
    rng = np.random.default_rng(seed)
    table: Table = {}
    for signal_name, make in signals.items():
        clean = make()
        for noise_name, corrupt in noises.items():
            scores: dict[str, list[tuple[float, float]]] = {"Original": []}
            for _ in range(trials):
                noisy = corrupt(clean, rng)
                scores["Original"].append((rmse(clean, noisy), psnr(clean, noisy)))
                for name, apply in filters.items():
                    out = apply(noisy)
                    scores.setdefault(name, []).append((rmse(clean, out), psnr(clean, out)))
                if progress is not None:
                    progress(1)
            table[(signal_name, noise_name)] = {
                k: tuple(np.mean(np.array(v), axis=0)) for k, v in scores.items()
            }
    return table


def run_2d(
    images: Mapping[str, np.ndarray],
    corrupt: Callable[[np.ndarray, np.random.Generator], np.ndarray],
    filters: Mapping[str, Callable[[np.ndarray], np.ndarray]] = FILTERS_2D,
    repeats: int = 1,
    seed: int = 0,
    progress: Callable[[int], None] | None = None,
) -> dict[str, tuple[float, float]]:
    """Corrupt every image ``repeats`` times, filter, and average (RMSE, PSNR) per filter."""
    rng = np.random.default_rng(seed)
    scores: dict[str, list[tuple[float, float]]] = {"Original": []}
    for image in images.values():
        for _ in range(repeats):
            noisy = corrupt(image, rng)
            scores["Original"].append((rmse(image, noisy), psnr(image, noisy)))
            for name, apply in filters.items():
                out = apply(noisy)
                scores.setdefault(name, []).append((rmse(image, out), psnr(image, out)))
            if progress is not None:
                progress(1)
    return {k: tuple(np.mean(np.array(v), axis=0)) for k, v in scores.items()}


def markdown_table(header: Iterable[str], rows: Iterable[Iterable[object]]) -> str:
    """A GitHub markdown table; floats with two decimals."""
    head = list(header)
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows:
        cells = [f"{c:.2f}" if isinstance(c, float) else str(c) for c in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
