"""How noisy is the data, which ``tau`` fits it, and did a run change anything.

* :func:`estimate_noise` measures the two noises of the thesis's protocols robustly:
  the Gaussian level ``sigma`` from the median absolute deviation (MAD) of a high-pass
  residual, and salt-and-pepper-like impulses from the residual of a 3-sample median;
* :func:`auto_tau` turns the estimate into a threshold by the rule in :class:`NoiseEstimate`
  (``denoise(x, window, "auto")`` and ``secplan epf --tau auto`` use it);
* :func:`changed_fraction` and :func:`no_op_warning` say when a run left the data as it was
  (``secplan epf`` prints the warning on stderr).

The rule and its measured RMSE against the best fixed ``tau`` are in docs/epf.md
(*Choosing tau*) and docs/benchmarks.md (section ``epf-1d``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "GAUSS_FACTOR",
    "IMPULSE_QUANTILE",
    "NoiseEstimate",
    "auto_tau",
    "changed_fraction",
    "estimate_noise",
    "no_op_warning",
]

#: tau = GAUSS_FACTOR x the mean distance of a Gaussian-noise sample to its clean value
GAUSS_FACTOR = 3.0
#: a subwindow should pass with this quantile of the impulses it may hold (at least two)
IMPULSE_QUANTILE = 0.9
#: an impulse stands out of its 3-sample median by more than this many sigmas ...
_IMPULSE_SIGMAS = 5.0
#: ... and by more than this share of the data's 1-99 % range (noise-free data)
_IMPULSE_FLOOR = 0.02
#: a run that changes fewer samples than this share is reported as a no-op
NO_OP_FRACTION = 1e-3
#: ... and so is one whose RMS change is below this share of the estimated noise level
NO_OP_CHANGE = 0.1
_MAX_SAMPLES = 4_000_000  # larger data are estimated on a regular subsample of rows


@dataclass(frozen=True)
class NoiseEstimate:
    """Robust noise estimate of some data, and the ``tau`` chosen from it.

    ``sigma``: Gaussian level per channel (data units); ``impulse_fraction``: share of the
    samples that stand out of their 3-sample median by more than ``5 sigma sqrt(C)`` and 2 %
    of the data's range; ``impulse_height``: the 90 % quantile of how far they stand out
    (Euclidean over the ``C`` channels); ``tau``: the threshold of the rule

        tau = max(3 E[chi_C] sigma,  2 h k / N)

    ``E[chi_C] sigma`` is the mean distance of a Gaussian-noise sample to its clean value
    (``C`` channels; 0.80 sigma for one, 1.60 sigma for RGB), and 3 of it lets nearly every
    noise-only subwindow pass the edge test (a flat subwindow's ``delta_m`` is about 1 of
    it). An impulse of height ``h`` adds about ``2 h / N`` to ``delta_m`` of each of the
    ``N``-sample subwindows it is in; ``k`` is the 90 % quantile of the number of impulses
    in a subwindow (binomial, ``N`` trials at ``impulse_fraction``), at least 2. Either
    term alone would leave the other noise in place.
    """

    sigma: float
    impulse_fraction: float
    impulse_height: float
    channels: int
    window: tuple[int, ...]
    tau: float

    def as_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(self).items()}


def _chi_mean(channels: int) -> float:
    """``E[chi_C]``: mean length of a ``C``-dimensional standard normal vector."""
    return math.sqrt(2.0) * math.exp(math.lgamma((channels + 1) / 2) - math.lgamma(channels / 2))


def _binomial_quantile(n: int, p: float, q: float) -> int:
    """Smallest ``k`` with ``P(Binomial(n, p) <= k) >= q``."""
    if p <= 0.0:
        return 0
    if p >= 1.0:
        return n
    term = (1.0 - p) ** n
    total = term
    k = 0
    while total < q and k < n:
        term *= (n - k) / (k + 1) * p / (1.0 - p)
        k += 1
        total += term
    return k


def _subsample(data: np.ndarray) -> np.ndarray:
    """At most about ``_MAX_SAMPLES`` values: a contiguous slab from the middle of the
    first axis (contiguous, so every sample keeps its neighbours along every axis)."""
    if data.size <= _MAX_SAMPLES:
        return data
    rows = max(3, _MAX_SAMPLES * data.shape[0] // data.size)
    first = (data.shape[0] - rows) // 2
    return data[first : first + rows]


def estimate_noise(
    x: np.ndarray | Sequence,
    window: int | Sequence[int],
    *,
    channel_axis: int | None = None,
) -> NoiseEstimate:
    """Estimate the Gaussian and impulse noise of ``x`` and the ``tau`` of the rule.

    ``window`` and ``channel_axis`` mean what they mean for
    :func:`~secplan.perception.epf.denoise`; only the axes whose subwindow is longer than
    one sample are looked along (columns of a table filtered one by one stay apart).

    The Gaussian level is ``1.4826 MAD(r)`` of the residual ``r`` of the second difference
    ``(-1, 2, -1) / sqrt(6)`` applied along each of those axes: it is zero on straight
    lines (ramps, flat stretches), one sample wide at a step, and has the noise's own
    standard deviation on white noise, so the median ignores edges and impulses as long as
    they touch fewer than half the samples. Per channel; ``sigma`` is the root mean square
    over the channels.
    """
    from scipy.ndimage import correlate1d, median_filter
    from secplan.perception.epf.checks import check_channel_axis, check_data, normalise_window

    arr = check_data(x)
    channel = check_channel_axis(channel_axis, arr.ndim)
    spatial_axes = [ax for ax in range(arr.ndim) if ax != channel]
    sizes = normalise_window(window, [arr.shape[ax] for ax in spatial_axes], spatial_axes)
    data = np.asarray(arr, dtype=np.float64)
    data = data[..., None] if channel is None else np.moveaxis(data, channel, -1)
    data = _subsample(data)
    channels = data.shape[-1]
    axes = [ax for ax in range(data.ndim - 1) if sizes[ax] > 1 and data.shape[ax] >= 3]
    n_window = int(np.prod(sizes))
    if not axes:
        return NoiseEstimate(0.0, 0.0, 0.0, channels, sizes, 0.0)

    residual = data
    for ax in axes:
        residual = correlate1d(
            residual, np.array([-1.0, 2.0, -1.0]) / math.sqrt(6.0), axis=ax, mode="reflect"
        )
    flat = residual.reshape(-1, channels)
    mad = np.median(np.abs(flat - np.median(flat, axis=0)), axis=0)
    sigma = float(np.sqrt(np.mean((1.4826 * mad) ** 2)))

    size = [3 if ax in axes else 1 for ax in range(data.ndim - 1)] + [1]
    standout = np.sqrt(((data - median_filter(data, size=size, mode="reflect")) ** 2).sum(-1))
    lo, hi = np.percentile(data, [1.0, 99.0], axis=tuple(range(data.ndim - 1)))
    floor = _IMPULSE_FLOOR * float(np.max(hi - lo))
    impulses = standout.ravel()[
        standout.ravel() > max(_IMPULSE_SIGMAS * sigma * math.sqrt(channels), floor)
    ]
    fraction = impulses.size / standout.size
    height = float(np.quantile(impulses, 0.9)) if impulses.size else 0.0

    tau_gauss = GAUSS_FACTOR * _chi_mean(channels) * sigma
    k = max(2, _binomial_quantile(n_window, fraction, IMPULSE_QUANTILE)) if impulses.size else 0
    tau_impulse = 2.0 * height * k / n_window
    return NoiseEstimate(
        sigma=sigma,
        impulse_fraction=float(fraction),
        impulse_height=height,
        channels=channels,
        window=sizes,
        tau=float(max(tau_gauss, tau_impulse)),
    )


def auto_tau(
    x: np.ndarray | Sequence, window: int | Sequence[int], *, channel_axis: int | None = None
) -> float:
    """The ``tau`` of :class:`NoiseEstimate`'s rule for ``x`` (``denoise(x, w, "auto")``)."""
    return estimate_noise(x, window, channel_axis=channel_axis).tau


def changed_fraction(before: np.ndarray, after: np.ndarray) -> float:
    """Share of the samples (all channels counted) whose value the filter changed."""
    a = np.asarray(before)
    b = np.asarray(after)
    return float(np.count_nonzero(a != b)) / max(1, a.size)


def rms_change(before: np.ndarray, after: np.ndarray) -> float:
    """Root mean square of ``after - before`` over all samples."""
    d = np.asarray(after, dtype=np.float64) - np.asarray(before, dtype=np.float64)
    return float(np.sqrt(np.mean(d * d))) if d.size else 0.0


def no_op_warning(
    tau: float, changed: float, change: float, estimate: NoiseEstimate
) -> str | None:
    """One line when a run changed fewer than 0.1 % of the samples, or changed them by far
    less than the estimated noise (RMS change < 0.1 sigma); None when it did its work.

    Names the ``tau`` used, the estimated noise and the ``tau`` the rule suggests.
    """
    little = changed < NO_OP_FRACTION
    faint = estimate.sigma > 0 and change < NO_OP_CHANGE * estimate.sigma
    if not (little or faint):
        return None
    what = (
        f"changed only {100 * changed:.2f} % of the samples" if little
        else f"changed the samples by {change:.3g} RMS"
    )
    noise = f"estimated noise sigma {estimate.sigma:.3g}"
    if estimate.impulse_fraction >= 1e-3:
        noise += f" and {100 * estimate.impulse_fraction:.1f} % impulses"
    if estimate.tau <= 0:
        hint = "the data look noise-free"
    elif estimate.tau > tau:
        hint = f"try --tau {estimate.tau:.3g} (or --tau auto)"
    else:
        hint = f"tau is not the limit (--tau auto would pick {estimate.tau:.3g})"
    return f"tau {tau:g} {what}; {noise}: {hint}"
