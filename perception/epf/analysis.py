"""Where the 1-D EPF loses its error, and the readings of Sec. 2.2.2 that the text admits.

The thesis claims that "in almost all experiments EPF outperforms other standard 1d
filtering methods" (Sec. 2.3.4); secplan's benchmark found the opposite. This module holds
the tools to find out why:

* :func:`epf_1d`, a vectorised 1-D EPF in which every point where the text of Sec. 2.2.2
  can be read in more than one way is an option (a :class:`Reading`); with the readings
  of :data:`DENOISE_READINGS` it computes exactly what
  :func:`secplan.perception.epf.denoise` computes for a 1-D signal (tested to 1e-9), and
  it also returns how every sample was classed by each of the ``N`` subwindows over it;
* :func:`edge_distance` and :func:`error_by_edge_distance`: the squared error of a filter
  split by the distance of each sample to the nearest step of the clean signal, and the
  classes the EPF gave the samples of each distance bin.

The readings are discussed, with the sentence each comes from, in ``docs/epf.md``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = [
    "BINS",
    "CLASSES",
    "DEFAULT_READING",
    "DENOISE_READINGS",
    "READINGS",
    "EdgeErrorTable",
    "Epf1d",
    "Reading",
    "edge_distance",
    "epf_1d",
    "error_by_edge_distance",
]

#: classes a subwindow can give a sample (Eq. 2.8, the border rule split off "noise")
CLASSES: tuple[str, ...] = ("edge", "noise, moved", "noise, border: kept", "neither")
#: distance bins to the nearest step, in samples: [lo, hi] inclusive; hi None = no limit
BINS: tuple[tuple[int, int | None], ...] = ((0, 0), (1, 2), (3, 5), (6, 10), (11, None))


@dataclass(frozen=True)
class Reading:
    """One reading of Sec. 2.2.2 for the 1-D EPF.

    weight
        Which distance enters the weight ``(tau - delta)**2`` of Eqs. 2.9-2.10:
        ``"sample"``, the updated sample's own ``delta_rs`` (Eq. 2.9 as printed: the weight
        of a "noise" sample *grows* with its distance); ``"centre"``, the distance of the
        subwindow's centre sample to the mean (App. A.5, ``s = (tau - d(f(x), m(x)))**2``,
        one weight per subwindow); ``"mean"``, the subwindow's mean distance ``delta_m``
        (one weight per subwindow, small for subwindows near the edge threshold; what
        ``denoise`` does by default).
    border
        The rule "pixels at the border of the subwindow are not smoothed, when detected as
        noise": ``"off"``; ``"outermost"``, the first and last sample of the subwindow;
        ``"run"``, every noise sample that is joined to the subwindow's end by noise samples
        on the same side of the mean (a piece of an edge that enters from the border; the
        sentence's own reason, "one pixel [of the colour edge] cannot safely be
        differentiated", extended from one pixel to several).
    factor
        ``psi_rs`` in Eqs. 2.9-2.10: ``"class"``, the indicator of the class Eq. 2.8 defines
        (``denoise``); ``"intensity"``, the sample's smoothed value (OpenCV contrib's code).
    update
        ``"non-edge"``: every sample of a subwindow without an edge moves (OpenCV's code);
        ``"noise"``: only samples classed as noise (Eq. 2.8 text read literally).
    target
        Which sample a subwindow updates: ``"all"``, each of its samples ``(r, s)`` (the
        scatter ``denoise`` and OpenCV do); ``"centre"``, only its centre ``(i, j)``, which
        Eq. 2.9 writes on the left (``theta_ij <- theta_ij + psi_rs (tau - delta_rs)**2
        psi_m``, summed over the ``(r, s)`` of the subwindow: "each pixel is updated N = k l
        times") and App. A.1 as ``h(x)``, the output at the subwindow's centre.
    """

    weight: Literal["sample", "centre", "mean"] = "sample"
    border: Literal["off", "outermost", "run"] = "outermost"
    factor: Literal["class", "intensity"] = "class"
    update: Literal["non-edge", "noise"] = "non-edge"
    target: Literal["all", "centre"] = "all"

    def label(self) -> str:
        """Short text naming the options, e.g. ``weight=sample, border=outermost, ...``."""
        return (
            f"weight={self.weight}, border={self.border}, factor={self.factor}, "
            f"update={self.update}, target={self.target}"
        )


#: the readings compared in ``benchmarks/epf_1d.py``. "weight delta_m" is what ``denoise``
#: does by default (``reading="delta-m"``), "literal (Eq. 2.9)" what it does with
#: ``reading="literal"`` (the default before issue 29), "weight centre (A.5)" with
#: ``reading="centre"``
READINGS: dict[str, Reading] = {
    "literal (Eq. 2.9)": Reading(),
    "no border rule": Reading(border="off"),
    "border run": Reading(border="run"),
    "weight centre (A.5)": Reading(weight="centre"),
    "weight delta_m": Reading(weight="mean"),
    "weight delta_m + border run": Reading(weight="mean", border="run"),
    "factor intensity (OpenCV)": Reading(factor="intensity"),
    "noise only": Reading(update="noise"),
    "centre target (Eq. 2.9 index)": Reading(target="centre"),
    "centre target, noise only": Reading(target="centre", update="noise"),
}

#: the reading ``denoise`` uses by default (docs/epf.md, *The default reading*)
DEFAULT_READING = "weight delta_m"
#: ``denoise``'s ``reading`` argument -> the READINGS entry it computes (tested to 1e-9)
DENOISE_READINGS = {
    "delta-m": "weight delta_m",
    "literal": "literal (Eq. 2.9)",
    "centre": "weight centre (A.5)",
}


@dataclass
class Epf1d:
    """Result of :func:`epf_1d`.

    ``out``: the filtered signal; ``omega``: the total weight ``Omega - 1`` per sample;
    ``counts``: shape ``(n, len(CLASSES))``, how many of the ``N`` subwindows covering a
    sample gave it each class (rows sum to ``N``); ``noise_weight``: the part of
    ``omega`` that came from subwindows that classed the sample as noise.
    """

    out: np.ndarray
    omega: np.ndarray
    counts: np.ndarray
    noise_weight: np.ndarray


def epf_1d(
    x: np.ndarray | Sequence[float],
    window: int = 11,
    tau: float = 30.0,
    reading: Reading = Reading(weight="mean"),
    *,
    smoothing_sigma: float = 0.3,
    smoothing_size: int = 5,
) -> Epf1d:
    """EPF of a 1-D signal under ``reading``, with the class of every sample per subwindow.

    Same boundary (periodic mirroring, every sample in exactly ``window`` subwindows),
    pre-smoothing and ``Theta``/``Omega`` start as :func:`~secplan.perception.epf.denoise`;
    float64 throughout. Vectorised over subwindows (one ``(n + N - 1) x N`` array), so a
    1000-sample line takes well under a millisecond: the benchmark runs every reading on
    the same noisy draws.
    """
    from scipy.ndimage import correlate1d
    from secplan.perception.epf import gaussian_taps

    data = np.asarray(x, dtype=np.float64)
    if data.ndim != 1:
        raise ValueError(f"epf_1d needs a 1-D signal, got shape {data.shape}")
    n, k = data.size, int(window)
    before = k // 2
    smoothed = data
    if smoothing_sigma > 0 and smoothing_size > 1 and k > 1:
        smoothed = correlate1d(
            data, gaussian_taps(smoothing_size, smoothing_sigma), mode="reflect"
        )
    ext = np.pad(smoothed, k - 1, mode="symmetric")
    # subwindow i covers data samples i - (k - 1) .. i; its centre is i - (k - 1) + before
    win = np.lib.stride_tricks.sliding_window_view(ext, k)
    mean = win.mean(axis=1)
    diff = win - mean[:, None]
    delta = np.abs(diff)  # Eq. 2.6 (one channel: the Euclidean norm is |.|)
    delta_m = delta.mean(axis=1)  # Eq. 2.7
    edge = delta_m > tau  # Eq. 2.8, colour edge
    noise = (delta > tau) & ~edge[:, None]
    neither = ~noise & ~edge[:, None]

    protected = np.zeros_like(noise)
    if reading.border == "outermost":
        protected[:, 0] = noise[:, 0]
        protected[:, -1] = noise[:, -1]
    elif reading.border == "run":
        for side in (1.0, -1.0):
            same = noise & (np.sign(diff) == side)
            # noise samples joined to the left end, and to the right end, by same-side noise
            protected |= np.cumprod(same, axis=1).astype(bool)
            protected |= np.cumprod(same[:, ::-1], axis=1)[:, ::-1].astype(bool)
    elif reading.border != "off":
        raise ValueError(f"unknown border rule {reading.border!r}")
    moved_noise = noise & ~protected

    if reading.weight == "sample":
        base = delta
    elif reading.weight == "centre":
        base = np.broadcast_to(delta[:, before : before + 1], delta.shape)
    elif reading.weight == "mean":
        base = np.broadcast_to(delta_m[:, None], delta.shape)
    else:
        raise ValueError(f"unknown weight {reading.weight!r}")
    w = (tau - base) ** 2
    if reading.factor == "intensity":
        w = w * win
    elif reading.factor != "class":
        raise ValueError(f"unknown factor {reading.factor!r}")
    if reading.update == "non-edge":
        moved = moved_noise | neither
    elif reading.update == "noise":
        moved = moved_noise
    else:
        raise ValueError(f"unknown update rule {reading.update!r}")
    w = np.where(moved, w, 0.0)

    # scatter: subwindow i, offset o updates data sample i - (k - 1) + o (if inside)
    idx = np.arange(win.shape[0])[:, None] - (k - 1) + np.arange(k)[None, :]
    if reading.target == "centre":
        # Eq. 2.9 read with its own indices: subwindow (i, j) adds the weights of all its
        # samples (r, s) to its centre only
        w = np.broadcast_to(w.sum(axis=1, keepdims=True), w.shape) * (
            np.arange(k)[None, :] == before
        )
    elif reading.target != "all":
        raise ValueError(f"unknown target {reading.target!r}")
    inside = (idx >= 0) & (idx < n)
    at = idx[inside]
    omega = np.bincount(at, weights=w[inside], minlength=n)
    theta = np.bincount(at, weights=(w * mean[:, None])[inside], minlength=n)
    noise_weight = np.bincount(at, weights=np.where(noise, w, 0.0)[inside], minlength=n)
    classes = np.select(
        [np.broadcast_to(edge[:, None], delta.shape), moved_noise, protected], [0, 1, 2], 3
    )
    counts = np.zeros((n, len(CLASSES)), dtype=np.int64)
    np.add.at(counts, (at, classes[inside]), 1)
    out = (data + theta) / (1.0 + omega)
    return Epf1d(out=out, omega=omega, counts=counts, noise_weight=noise_weight)


def edge_distance(clean: np.ndarray, jump: float = 30.0) -> np.ndarray:
    """Distance (samples) of every sample to the nearest step of ``clean``.

    A step lies between samples ``e`` and ``e + 1`` where ``|clean[e+1] - clean[e]| >
    jump``; both ``e`` and ``e + 1`` are at distance 0. A signal without steps (the
    sinusoid) gets a distance larger than the signal's length everywhere.
    """
    clean = np.asarray(clean, dtype=np.float64)
    n = clean.size
    steps = np.flatnonzero(np.abs(np.diff(clean)) > jump)
    if steps.size == 0:
        return np.full(n, n + 1, dtype=np.int64)
    sides = np.concatenate([steps, steps + 1])
    pos = np.arange(n)
    return np.abs(pos[:, None] - sides[None, :]).min(axis=1)


def bin_label(lo: int, hi: int | None) -> str:
    """``"0"``, ``"1-2"``, ``">10"``: the label of a distance bin."""
    if hi is None:
        return f">{lo - 1}"
    return str(lo) if lo == hi else f"{lo}-{hi}"


def bin_index(distance: np.ndarray, bins: Sequence[tuple[int, int | None]] = BINS) -> np.ndarray:
    """Index into ``bins`` of every distance (each distance falls into exactly one bin)."""
    out = np.full(distance.shape, -1, dtype=np.int64)
    for b, (lo, hi) in enumerate(bins):
        out[(distance >= lo) & ((distance <= hi) if hi is not None else True)] = b
    if (out < 0).any():
        raise ValueError("the bins do not cover every distance")
    return out


@dataclass
class EdgeErrorTable:
    """Squared error split by distance to the nearest step, averaged over trials.

    For bin ``b``: ``samples[b]`` samples per signal; ``mse_share[b]``, the bin's
    contribution ``sum_b (y - u)**2 / n`` to the mean squared error (the contributions sum
    to ``mse``, the trial-averaged MSE); ``rmse[b]``, the RMSE over the bin's samples
    alone; ``counts[b, c]``, the mean number of subwindows that gave a sample of the bin
    class ``CLASSES[c]`` (rows sum to ``N``); ``noise_weight_share[b]``, the share of the
    bin's total weight ``Omega`` that came from "noise" classifications.
    """

    bins: tuple[tuple[int, int | None], ...]
    samples: np.ndarray
    mse_share: np.ndarray
    rmse: np.ndarray
    mse: float
    counts: np.ndarray | None = None
    noise_weight_share: np.ndarray | None = None
    extra: dict[str, float] = field(default_factory=dict)

    @property
    def total_rmse(self) -> float:
        """``sqrt(mse)``: the RMSE of the pooled squared error (equal to the mean RMSE
        of the trials only when all trials err alike)."""
        return float(np.sqrt(self.mse))


def error_by_edge_distance(
    clean: np.ndarray,
    outputs: Sequence[np.ndarray],
    results: Sequence[Epf1d] | None = None,
    bins: Sequence[tuple[int, int | None]] = BINS,
    jump: float = 30.0,
) -> EdgeErrorTable:
    """Split the squared error of ``outputs`` (one filtered signal per trial) by bin.

    ``results`` (the :class:`Epf1d` of the same trials) adds the class counts per bin.
    """
    clean = np.asarray(clean, dtype=np.float64)
    which = bin_index(edge_distance(clean, jump), bins)
    nb = len(bins)
    samples = np.bincount(which, minlength=nb).astype(np.float64)
    sq = np.mean([(np.asarray(o, dtype=np.float64) - clean) ** 2 for o in outputs], axis=0)
    sums = np.bincount(which, weights=sq, minlength=nb)
    n = clean.size
    with np.errstate(invalid="ignore", divide="ignore"):
        rmse_bins = np.sqrt(sums / samples)
    table = EdgeErrorTable(
        bins=tuple(bins),
        samples=samples,
        mse_share=sums / n,
        rmse=rmse_bins,
        mse=float(sq.mean()),
    )
    if results:
        counts = np.mean([r.counts for r in results], axis=0)
        table.counts = np.stack(
            [
                counts[which == b].mean(axis=0) if samples[b] else np.zeros(counts.shape[1])
                for b in range(nb)
            ]
        )
        omega = np.mean([r.omega for r in results], axis=0)
        noise_w = np.mean([r.noise_weight for r in results], axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            table.noise_weight_share = np.bincount(
                which, weights=noise_w, minlength=nb
            ) / np.bincount(which, weights=omega, minlength=nb)
    return table


# -- the same analysis on images (the 2-D protocol of Sec. 2.3.3) -----------------------------
def epf_2d(
    image: np.ndarray,
    window: Sequence[int],
    tau: float = 10.0,
    *,
    protect_border: bool = True,
    smoothing_sigma: float = 0.3,
    smoothing_size: int = 5,
    reading: str = "delta-m",
) -> Epf1d:
    """EPF of an image (``H x W`` or ``H x W x C``) with the class of every pixel per
    subwindow: :func:`epf_1d` in two dimensions, with ``denoise``'s ``reading``.

    Same boundary, pre-smoothing, distance (Euclidean over channels), weight, border rule
    (a sample is on the border of a subwindow when it is extreme along either axis) and
    update rule as :func:`~secplan.perception.epf.denoise`, float64 throughout (tested
    against it). Loops over the ``kr x kc`` window offsets, so memory stays a few copies of
    the image. ``counts`` has shape ``(H, W, len(CLASSES))``.
    """
    from scipy.ndimage import correlate1d
    from secplan.perception.epf import gaussian_taps

    data = np.asarray(image, dtype=np.float64)
    if data.ndim == 2:
        data = data[:, :, None]
    if data.ndim != 3:
        raise ValueError(f"epf_2d needs an H x W or H x W x C image, got shape {data.shape}")
    h, w_, _c = data.shape
    kr, kc = (int(k) for k in window)
    smoothed = data
    if smoothing_sigma > 0 and smoothing_size > 1:
        taps = gaussian_taps(smoothing_size, smoothing_sigma)
        for ax, k in ((0, kr), (1, kc)):
            if k > 1:
                smoothed = correlate1d(smoothed, taps, axis=ax, mode="reflect")
    ext = np.pad(smoothed, ((kr - 1, kr - 1), (kc - 1, kc - 1), (0, 0)), mode="symmetric")
    hs, ws = h + kr - 1, w_ + kc - 1  # subwindows per axis; (i, j) covers ext[i:i+kr, j:j+kc]
    csum = np.pad(ext.cumsum(0).cumsum(1), ((1, 0), (1, 0), (0, 0)))
    mean = (csum[kr:, kc:] - csum[:-kr, kc:] - csum[kr:, :-kc] + csum[:-kr, :-kc])[:hs, :ws]
    mean = mean / (kr * kc)

    def delta_at(a: int, b: int) -> np.ndarray:
        return np.sqrt(((ext[a : a + hs, b : b + ws] - mean) ** 2).sum(axis=2))

    offsets = [(a, b) for a in range(kr) for b in range(kc)]
    delta_m = sum(delta_at(a, b) for a, b in offsets) / len(offsets)
    edge = delta_m > tau
    shared = {"delta-m": delta_m, "centre": delta_at(kr // 2, kc // 2)}.get(reading)
    if shared is None and reading != "literal":
        raise ValueError(f"unknown reading {reading!r}")
    omega = np.zeros((h, w_))
    theta = np.zeros((h, w_, data.shape[2]))
    noise_weight = np.zeros((h, w_))
    counts = np.zeros((h, w_, len(CLASSES)), dtype=np.int64)
    for a, b in offsets:
        d = delta_at(a, b)
        noise = (d > tau) & ~edge
        border = protect_border and ((kr > 1 and a in (0, kr - 1)) or (kc > 1 and b in (0, kc - 1)))
        protected = noise if border else np.zeros_like(noise)
        moved = (noise & ~protected) | (~noise & ~edge)
        wt = np.where(moved, (tau - (d if shared is None else shared)) ** 2, 0.0)
        rows, cols = slice(kr - 1 - a, kr - 1 - a + h), slice(kc - 1 - b, kc - 1 - b + w_)
        omega += wt[rows, cols]
        theta += (wt[:, :, None] * mean)[rows, cols]
        noise_weight += np.where(noise, wt, 0.0)[rows, cols]
        cls = np.select([edge, noise & ~protected, protected], [0, 1, 2], 3)[rows, cols]
        for k in range(len(CLASSES)):
            counts[:, :, k] += cls == k
    out = (data + theta) / (1.0 + omega[:, :, None])
    if np.asarray(image).ndim == 2:
        out = out[:, :, 0]
    return Epf1d(out=out, omega=omega, counts=counts, noise_weight=noise_weight)


def edge_distance_2d(clean: np.ndarray, jump: float = 10.0) -> np.ndarray:
    """Chessboard distance (pixels) of every pixel to the nearest edge pixel of ``clean``:
    a pixel whose colour differs from a 4-neighbour's by more than ``jump`` (Euclidean over
    channels). The chessboard metric is the square subwindow's: a pixel at distance ``d``
    shares a ``k x k`` subwindow with an edge pixel exactly when ``d < k``."""
    from scipy.ndimage import distance_transform_cdt

    img = np.asarray(clean, dtype=np.float64)
    if img.ndim == 2:
        img = img[:, :, None]
    dv = np.sqrt(((img[1:] - img[:-1]) ** 2).sum(axis=2)) > jump
    dh = np.sqrt(((img[:, 1:] - img[:, :-1]) ** 2).sum(axis=2)) > jump
    at = np.zeros(img.shape[:2], dtype=bool)
    at[1:] |= dv
    at[:-1] |= dv
    at[:, 1:] |= dh
    at[:, :-1] |= dh
    if not at.any():
        return np.full(img.shape[:2], sum(img.shape[:2]), dtype=np.int64)
    return distance_transform_cdt(~at, metric="chessboard").astype(np.int64)


def error_by_edge_distance_2d(
    clean: np.ndarray,
    outputs: Sequence[np.ndarray],
    results: Sequence[Epf1d] | None = None,
    bins: Sequence[tuple[int, int | None]] = BINS,
    jump: float = 10.0,
) -> EdgeErrorTable:
    """:func:`error_by_edge_distance` for images: the squared error per pixel (mean over
    channels) split by :func:`edge_distance_2d`; the class counts per pixel likewise."""
    clean = np.asarray(clean, dtype=np.float64)
    which = bin_index(edge_distance_2d(clean, jump), bins).ravel()
    nb = len(bins)
    samples = np.bincount(which, minlength=nb).astype(np.float64)

    def per_pixel(x: np.ndarray) -> np.ndarray:
        e = (np.asarray(x, dtype=np.float64) - clean) ** 2
        return (e.mean(axis=2) if e.ndim == 3 else e).ravel()

    sq = np.mean([per_pixel(o) for o in outputs], axis=0)
    sums = np.bincount(which, weights=sq, minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        rmse_bins = np.sqrt(sums / samples)
    table = EdgeErrorTable(bins=tuple(bins), samples=samples, mse_share=sums / sq.size,
                           rmse=rmse_bins, mse=float(sq.mean()))
    if results:
        counts = np.mean([r.counts.reshape(-1, len(CLASSES)) for r in results], axis=0)
        table.counts = np.stack([counts[which == b].mean(axis=0) if samples[b]
                                 else np.zeros(len(CLASSES)) for b in range(nb)])
        omega = np.mean([r.omega.ravel() for r in results], axis=0)
        noise_w = np.mean([r.noise_weight.ravel() for r in results], axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            table.noise_weight_share = (np.bincount(which, weights=noise_w, minlength=nb)
                                        / np.bincount(which, weights=omega, minlength=nb))
    return table
