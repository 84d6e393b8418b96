"""The Edge-Preserving Filter written window by window, as the thesis describes it.

This is the slow, literal reading of Sec. 2.2.2 (Fig. 2.4 a-e), kept as the yardstick for
the compiled filter in :mod:`secplan.perception.epf`: for every subwindow centre of the
mirrored data it takes the subwindow, computes its mean (Eq. 2.5), the pixelwise distances
(Eq. 2.6) and their mean (Eq. 2.7), classifies (Eq. 2.8) and adds the weighted mean to
Theta and the weight to Omega (Eqs. 2.9-2.10). It shares no code with the fast path except
the Gaussian taps. Use it on small data only (pure Python loops over centres).
"""

from __future__ import annotations

import itertools

import numpy as np


def denoise_reference(
    x: np.ndarray,
    window: int | tuple[int, ...],
    tau: float,
    *,
    smoothing_sigma: float = 0.3,
    smoothing_size: int = 5,
    channel_axis: int | None = None,
    update: str = "non-edge",
    protect_border: bool = True,
    reading: str = "delta-m",
) -> np.ndarray:
    """Literal EPF in float64; same semantics as :func:`~secplan.perception.epf.denoise`.

    Returns float64 (no rounding back to the input dtype). Input is not validated.
    """
    from scipy.ndimage import correlate1d
    from secplan.perception.epf import gaussian_taps

    arr = np.asarray(x, dtype=np.float64)
    data = arr[..., None] if channel_axis is None else np.moveaxis(arr, channel_axis, -1)
    spatial = data.shape[:-1]
    ndim = len(spatial)
    sizes = (window,) * ndim if np.isscalar(window) else tuple(window)
    before = [k // 2 for k in sizes]
    after = [k - 1 - a for k, a in zip(sizes, before)]

    # b) Gaussian smoothing of the mirrored data (scipy's "reflect" repeats the edge sample)
    smoothed = data.copy()
    if smoothing_sigma > 0 and smoothing_size > 1:
        taps = gaussian_taps(smoothing_size, smoothing_sigma)
        for ax in range(ndim):
            if sizes[ax] > 1:
                smoothed = correlate1d(smoothed, taps, axis=ax, mode="reflect")
    # a) periodic mirrored boundary (Fig. 2.5): enough extension for every window
    pads = [k - 1 for k in sizes]
    ext = np.pad(smoothed, [(p, p) for p in pads] + [(0, 0)], mode="symmetric")

    theta = data.copy()
    omega = np.ones(spatial)
    offsets = list(itertools.product(*[range(-a, b + 1) for a, b in zip(before, after)]))
    border = [
        any(sizes[ax] > 1 and o[ax] in (-before[ax], after[ax]) for ax in range(ndim))
        for o in offsets
    ]
    centres = itertools.product(*[range(-b, n + a) for n, a, b in zip(spatial, before, after)])
    for c in centres:
        points = [tuple(ci + oi for ci, oi in zip(c, o)) for o in offsets]
        values = np.array([ext[tuple(pi + p for pi, p in zip(pt, pads))] for pt in points])
        mean = values.mean(axis=0)  # Eq. 2.5
        dist = np.sqrt(((values - mean) ** 2).sum(axis=1))  # Eq. 2.6, Euclidean norm
        if dist.mean() > tau:  # Eq. 2.7 / 2.8: colour edge, nothing is smoothed
            continue
        # the distance in the weight: the sample's own (Eq. 2.9 as printed), the
        # subwindow's mean (delta-m) or the centre sample's (App. A.5)
        centre = dist[offsets.index((0,) * ndim)]
        shared = {"delta-m": dist.mean(), "centre": centre}.get(reading)
        for pt, d, on_border in zip(points, dist, border):
            if not all(0 <= pi < n for pi, n in zip(pt, spatial)):
                continue  # a sample of the mirrored extension, not part of the output
            if d > tau:  # noise
                allowed = not (protect_border and on_border)
            else:  # neither
                allowed = update == "non-edge"
            if allowed:
                w = (tau - (d if shared is None else shared)) ** 2
                theta[pt] += w * mean  # Eq. 2.9
                omega[pt] += w  # Eq. 2.10
    out = theta / omega[..., None]
    return out[..., 0] if channel_axis is None else np.moveaxis(out, -1, channel_axis)
