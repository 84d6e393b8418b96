"""The Edge-Preserving Filter (EPF) for data of any dimension (thesis Sec. 2.2.2, App. A.1).

The filter looks at every sample through many small subwindows. A subwindow whose samples
scatter widely around their mean holds a *colour edge* and is left alone; inside a quiet
subwindow, samples are pulled towards the subwindow mean, so isolated outliers (salt and
pepper) and small noise disappear while steps larger than ``tau`` survive.

>>> import numpy as np
>>> step = np.r_[np.zeros(20), np.full(20, 100.0)]
>>> noisy = step.copy(); noisy[5] = 40.0           # an outlier on the flat part
>>> out = denoise(noisy, 9, 30)
>>> bool(out[5] < 5)                                  # the outlier is gone
True
>>> bool(out[19] < 5 and out[20] > 95)                 # the step of 100 > tau stays
True

Where the thesis leaves room, the choices are written down in ``docs/epf.md``; the ones
that change numbers are:

* the boundary: the data are extended by periodic mirroring (Fig. 2.5) and subwindows are
  centred on every sample of that extension, so every sample is updated by exactly ``N``
  subwindows, at the border as in the middle;
* the pre-smoothing (5 samples, sigma 0.3) is applied once to the whole mirrored data, along
  every axis whose subwindow is longer than one sample, so a sample has the same smoothed
  value in every subwindow (OpenCV's implementation does the same);
* the distance is the Euclidean norm over channels, not squared, so ``tau`` is in the
  data's own units (the "height of a colour edge", Sec. 2.3.2);
* the weight of Eqs. 2.9-2.10 is ``(tau - delta)**2`` times an indicator of the classes
  that are smoothed (``update``), one weight for all channels.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Sequence
from typing import Literal

import numpy as np

from secplan.errors import InputError
from secplan.perception.epf.checks import (
    check_channel_axis,
    check_data,
    check_nonnegative,
    check_smoothing_size,
    normalise_window,
)

__all__ = ["DEFAULT_READING", "READINGS", "UPDATE_RULES", "denoise", "normalise_window"]

#: which distance ``d`` enters the weight ``(tau - d)**2`` of Eqs. 2.9-2.10 (docs/epf.md,
#: *The default reading*); "literal" is the equation as the thesis prints it
READINGS: dict[str, str] = {
    "delta-m": "the subwindow's mean distance delta_m, one weight per subwindow (default: "
    "the reading that reproduces the thesis's 1-D claims; no sentence of the text gives it)",
    "literal": "each sample's own distance delta_rs: the thesis's literal Eq. 2.9 "
    "(the default before issue 29)",
    "centre": "the distance of the subwindow's centre sample, one weight per subwindow "
    "(App. A.5)",
}
DEFAULT_READING = "delta-m"

#: classes of Eq. 2.8 that are moved towards the subwindow mean
UPDATE_RULES: dict[str, str] = {
    "non-edge": "every sample of a subwindow without a colour edge (noise and neither)",
    "noise": "only samples classified as noise (delta > tau) in such a subwindow",
}

_RUN_LENGTH = 2048  # longest run of samples one thread handles at a time
#: bytes of the weight table (centres x window offsets, float32) of one run: small
#: enough to stay in a core's L2 cache (2 MiB here) between the two steps
_WEIGHT_TABLE = 2**19
_BRIDGE = 24  # edge subwindows between two kept ones that the spreading step crosses
#: dtypes the compiled load and store read and write directly (others go through numpy)
_COMPILED_DTYPES = frozenset(
    np.dtype(t)
    for t in (np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.float32, np.float64)
)
_SERIAL_WORK = 2_000_000  # below this many sample visits, one thread is faster


def denoise(
    x: np.ndarray | Sequence,
    window: int | Sequence[int],
    tau: float | Literal["auto"],
    *,
    smoothing_sigma: float = 0.3,
    smoothing_size: int = 5,
    channel_axis: int | None = None,
    update: Literal["non-edge", "noise"] = "non-edge",
    protect_border: bool = True,
    return_weight: bool = False,
    reading: Literal["delta-m", "literal", "centre"] = DEFAULT_READING,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Remove Gaussian and salt-and-pepper noise while keeping edges (EPF).

    Parameters
    ----------
    x : array_like
        Signal, image or volume: 1-D, 2-D, 3-D or more, float or integer, finite.
    window : int or sequence of int
        Subwindow size ``k`` along every non-channel axis (one int for all, or one per
        axis). ``N`` is the product. Each size must be at least 1 and at most the data's
        length along that axis. The thesis uses 11 for signals and 10 x 10 for images.
    tau : float or "auto"
        Threshold between noise and colour edge (Eq. 2.8), in the data's units, ``>= 0``.
        A subwindow whose mean pixelwise distance exceeds ``tau`` holds an edge.
        ``"auto"`` picks it from a robust noise estimate of ``x``
        (:func:`secplan.perception.epf.noise.estimate_noise`, rule in docs/epf.md).
    smoothing_sigma, smoothing_size : float, int
        Gaussian pre-smoothing of the subwindows (thesis: sigma 0.3, 5 samples). ``0``
        (or size 1) switches it off.
    channel_axis : int or None
        Axis holding the colour channels (e.g. ``-1`` for RGB). Distances are taken over
        the channels jointly; ``None`` means one channel.
    update : {"non-edge", "noise"}
        Which samples of a subwindow without a colour edge are moved towards its mean:
        ``"non-edge"``, all of them (as OpenCV's code does; the default, see docs/epf.md);
        ``"noise"``, only those whose own distance exceeds ``tau`` (Eq. 2.8 read literally).
    protect_border : bool
        Apply the thesis's rule that a sample on the border of a subwindow is not smoothed
        by it when it is classified as noise (a one-sample edge cannot be told from noise).
    return_weight : bool
        Also return the total weight ``Omega - 1`` of every sample (non-channel shape):
        how strongly it was pulled towards subwindow means; 0 where edges kept it as it was.
    reading : {"delta-m", "literal", "centre"}
        Which distance ``d`` enters the weight ``(tau - d)**2`` (:data:`READINGS`):
        ``"delta-m"`` (default), the subwindow's mean distance, the reading that
        reproduces the thesis's 1-D results; ``"literal"``, each sample's own distance, the
        thesis's Eq. 2.9 as printed; ``"centre"``, the centre sample's distance (App. A.5).

    Returns
    -------
    numpy.ndarray
        The filtered data, same shape and dtype as ``x`` (integers rounded and clipped);
        with ``return_weight``, the pair ``(filtered, weight)``.

    Raises
    ------
    secplan.errors.InputError
        Empty or non-numeric data, NaN or infinity, a window that does not fit, ``tau < 0``,
        a channel axis out of range, an unknown ``update`` or ``reading``.
    """
    arr = check_data(x)
    channel = check_channel_axis(channel_axis, arr.ndim)
    spatial_axes = [ax for ax in range(arr.ndim) if ax != channel]
    sizes = normalise_window(window, [arr.shape[ax] for ax in spatial_axes], spatial_axes)
    if isinstance(tau, str) and tau == "auto":
        from secplan.perception.epf.noise import auto_tau

        tau = auto_tau(arr, window, channel_axis=channel_axis)
    tau_f = check_nonnegative(tau, "tau")
    sigma = check_nonnegative(smoothing_sigma, "smoothing_sigma")
    size = check_smoothing_size(smoothing_size)
    if update not in UPDATE_RULES:
        raise InputError(
            f"update: must be one of {', '.join(map(repr, UPDATE_RULES))}, got {update!r}"
        )
    if not isinstance(reading, str) or reading not in READINGS:
        raise InputError(
            f"reading: must be one of {', '.join(map(repr, READINGS))}, got {reading!r}"
        )
    if not isinstance(protect_border, (bool, np.bool_)):
        raise InputError(f"protect_border: must be True or False, got {protect_border!r}")

    work = np.float64 if _needs_double(arr.dtype) else np.float32
    out = np.empty(arr.shape, dtype=arr.dtype)
    weight = _filter(
        arr,
        out,
        channel,
        sizes,
        work(tau_f),
        sigma,
        size,
        update == "non-edge",
        bool(protect_border),
        bool(return_weight),
        reading,
    )
    return (out, weight) if return_weight else out


def _channels_first(arr: np.ndarray, channel: int | None) -> np.ndarray:
    """A view with the channels first (a new axis of length one when there are none)."""
    return np.moveaxis(arr, channel, 0) if channel is not None else arr[np.newaxis]


def _after_channels(shape: Sequence[int], channel: int | None) -> int:
    """Samples per channel stride in a C-contiguous array: the product of the axes after
    the channel axis (1 when the channels are last or absent). The compiled load and store
    read and write the caller's layout, ``(before, channels, after)``, with it."""
    return 1 if channel is None else int(np.prod(shape[channel + 1 :]))


def _needs_double(dtype: np.dtype) -> bool:
    """float64 work for data that float32 cannot hold exactly enough."""
    if np.issubdtype(dtype, np.floating):
        return np.dtype(dtype).itemsize >= 8
    return np.dtype(dtype).itemsize >= 4


# ------------------------------------------------------------------------------ the work


def gaussian_taps(size: int, sigma: float) -> np.ndarray:
    """Normalised 1-D Gaussian kernel of ``size`` taps (OpenCV's getGaussianKernel form)."""
    r = (size - 1) / 2.0
    t = np.arange(size) - r
    w = np.exp(-(t * t) / (2.0 * sigma * sigma))
    return w / w.sum()


def _runs(
    shape: Sequence[int], lo: Sequence[int], hi: Sequence[int], chunk: int = _RUN_LENGTH
) -> tuple[np.ndarray, np.ndarray]:
    """Flat start indices and lengths of the runs covering the box ``[lo, hi)``.

    Runs go along the last axis (consecutive in memory) and are at most ``chunk`` long.
    """
    shape = list(shape)
    strides = np.ones(len(shape), dtype=np.int64)
    for ax in range(len(shape) - 2, -1, -1):
        strides[ax] = strides[ax + 1] * shape[ax + 1]
    base = np.zeros(1, dtype=np.int64)
    for ax in range(len(shape) - 1):
        coords = np.arange(lo[ax], hi[ax], dtype=np.int64) * strides[ax]
        base = (base[:, None] + coords[None, :]).ravel()
    base += lo[-1]
    length = hi[-1] - lo[-1]
    pieces = np.arange(0, length, chunk, dtype=np.int64)
    starts = (base[:, None] + pieces[None, :]).ravel()
    lengths = np.broadcast_to(np.minimum(chunk, length - pieces), (base.size, pieces.size))
    return np.ascontiguousarray(starts), np.ascontiguousarray(lengths.ravel())


@functools.lru_cache(maxsize=64)
def _box_runs(
    shape: tuple[int, ...], lo: tuple[int, ...], hi: tuple[int, ...], chunk: int = _RUN_LENGTH
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_runs`, remembered: frames of a video ask for the same runs every time.

    The arrays are shared between calls and must not be modified.
    """
    return _runs(shape, lo, hi, chunk)


def _flat_strides(shape: Sequence[int]) -> list[int]:
    strides = [1] * len(shape)
    for ax in range(len(shape) - 2, -1, -1):
        strides[ax] = strides[ax + 1] * shape[ax + 1]
    return strides


def _filter(
    arr: np.ndarray,
    out: np.ndarray,
    channel: int | None,
    sizes: tuple[int, ...],
    tau,
    sigma: float,
    smoothing_size: int,
    smooth_neither: bool,
    protect_border: bool,
    want_weight: bool = False,
    reading: str = DEFAULT_READING,
) -> np.ndarray | None:
    """EPF of ``arr`` (channels on axis ``channel``, or none) into ``out`` (same shape).

    ``tau`` carries the work dtype (float32 or float64) that all arithmetic runs in.
    Returns the weight ``Omega - 1`` (the non-channel shape) when ``want_weight``.
    """
    from secplan.perception.epf import kernels as epf_kernels

    spatial = tuple(n for ax, n in enumerate(arr.shape) if ax != channel)
    visits = int(np.prod([n + 2 * k for n, k in zip(spatial, sizes)])) * int(np.prod(sizes))
    # waking a second thread costs more than it saves on small data
    serial = visits < _SERIAL_WORK
    K = epf_kernels.SERIAL if serial else epf_kernels.PARALLEL
    threads = 1 if serial else _threads()
    work = np.dtype(type(tau))
    channels = 1 if channel is None else arr.shape[channel]
    ndim = len(spatial)
    before = [k // 2 for k in sizes]  # window covers c - before .. c + after
    after = [k - 1 - a for k, a in zip(sizes, before)]
    smooth_axes = [ax for ax in range(ndim) if sizes[ax] > 1]
    r = smoothing_size // 2 if (sigma > 0 and smoothing_size > 1 and smooth_axes) else 0
    # pad by k - 1 (every centre whose window touches the data) plus the smoothing radius
    pads = [sizes[ax] - 1 + (r if ax in smooth_axes else 0) for ax in range(ndim)]
    shape = tuple(n + 2 * p for n, p in zip(spatial, pads))
    x, pool, omega = _workspace(channels, shape, work)
    padded = x.reshape((channels,) + shape)
    inside = (slice(None),) + tuple(slice(p, p + n) for p, n in zip(pads, spatial))
    # runs over the data's samples: flat index in the padded array and in the data
    real_hi = [pads[ax] + spatial[ax] for ax in range(ndim)]
    pstarts, plengths = _box_runs(shape, tuple(pads), tuple(real_hi))
    qstarts, _ = _box_runs(spatial, (0,) * ndim, spatial)
    compiled_io = arr.dtype in _COMPILED_DTYPES
    if compiled_io:
        src = np.ascontiguousarray(arr).reshape(-1)
        inner = _after_channels(arr.shape, channel)
        K["load_padded"](src, inner, x, pstarts, plengths, qstarts)
    else:
        padded[inside] = _channels_first(arr, channel)
    _mirror(padded, pads, spatial)
    strides = _flat_strides(shape)
    full_lo = [0] * ndim
    full_hi = list(shape)
    # region where the smoothed data are valid: r trimmed off along smoothed axes
    valid_lo = [r if ax in smooth_axes else 0 for ax in range(ndim)]
    valid_hi = [shape[ax] - valid_lo[ax] for ax in range(ndim)]

    def spare(*busy: np.ndarray) -> np.ndarray:
        return next(b for b in pool if all(b is not other for other in busy))

    def separable(src, axes, taps, before, out_lo, out_hi, lo, hi, busy):
        """Filter ``src`` with ``taps[ax]`` along each of ``axes`` in turn (region ``lo``,
        ``hi`` narrowed to ``out_lo``, ``out_hi`` along each filtered axis); the last two
        axes of an image go through one fused pass."""
        lo, hi = list(lo), list(hi)
        fuse = ndim >= 2 and list(axes[-2:]) == [ndim - 2, ndim - 1]
        for ax in axes[:-2] if fuse else axes:
            lo[ax], hi[ax] = out_lo[ax], out_hi[ax]
            shifts = (np.arange(taps[ax].size, dtype=np.int64) - before[ax]) * strides[ax]
            starts, lengths = _box_runs(shape, tuple(lo), tuple(hi))
            dst = spare(*busy, src)
            K["correlate_flat"](src, dst, taps[ax], shifts, starts, lengths)
            src = dst
        if fuse:
            a, b = ndim - 2, ndim - 1
            lo[a], hi[a], lo[b], hi[b] = out_lo[a], out_hi[a], out_lo[b], out_hi[b]
            shifts = (np.arange(taps[a].size, dtype=np.int64) - before[a]) * strides[a]
            starts, lengths = _box_runs(shape, tuple(lo), tuple(hi))
            dst = spare(*busy, src)
            K["correlate_rows"](src, dst, taps[a], shifts, taps[b], before[b], starts, lengths)
            src = dst
        return src

    g = x
    if r:
        gauss = gaussian_taps(smoothing_size, sigma).astype(work)
        g = separable(
            x,
            smooth_axes,
            {ax: gauss for ax in smooth_axes},
            {ax: r for ax in smooth_axes},
            valid_lo,
            valid_hi,
            full_lo,
            full_hi,
            (x,),
        )

    # box means over the subwindows, for every centre that some window of the data needs
    centre_lo = [pads[ax] - after[ax] for ax in range(ndim)]
    centre_hi = [pads[ax] + spatial[ax] + before[ax] for ax in range(ndim)]
    box_axes = [ax for ax in range(ndim) if sizes[ax] > 1]
    box = {ax: np.full(sizes[ax], 1.0 / sizes[ax], dtype=work) for ax in box_axes}
    mean = separable(g, box_axes, box, before, centre_lo, centre_hi, valid_lo, valid_hi, (x, g))

    offsets, allow_noise, allow_neither = _window(
        tuple(sizes), tuple(strides), protect_border, smooth_neither, work.str
    )

    # Theta - x and Omega - 1, added up from the subwindows in two conflict-free sweeps
    theta = spare(x, g, mean)
    theta.fill(0.0)
    omega.fill(0.0)
    run = _scatter_run(centre_hi[-1] - centre_lo[-1], offsets.size)
    starts, lengths = _box_runs(shape, tuple(centre_lo), tuple(centre_hi), run)
    groups = _groups(starts, strides[0], centre_lo[0], sizes[0], ndim, run)
    for parity in (0, 1):
        K["classify_scatter"](
            g,
            mean,
            offsets,
            allow_noise,
            allow_neither,
            tau,
            _WEIGHTING[reading],
            starts,
            lengths,
            groups,
            _deal(groups.size - 1, parity, threads),
            theta,
            omega,
            _BRIDGE,
        )

    integer = np.issubdtype(out.dtype, np.integer)
    if compiled_io:
        info = np.iinfo(out.dtype) if integer else None
        lo_v, hi_v = (info.min, info.max) if integer else (0, 0)
        weight = np.empty(int(np.prod(spatial)) if want_weight else 0, dtype=work)
        K["normalise_store"](
            x,
            theta,
            omega,
            pstarts,
            plengths,
            qstarts,
            out.reshape(-1),
            _after_channels(out.shape, channel),
            work.type(1),
            integer,
            work.type(lo_v),
            work.type(hi_v),
            weight,
            want_weight,
        )
        return weight.reshape(spatial) if want_weight else None
    total = omega.reshape(shape)[inside[1:]]
    result = (padded[inside] + theta.reshape((channels,) + shape)[inside]) / (1 + total)
    if integer:
        info = np.iinfo(out.dtype)
        np.rint(result, out=result)
        np.clip(result, info.min, info.max, out=result)
    np.copyto(_channels_first(out, channel), result, casting="unsafe")
    return total.copy() if want_weight else None


#: :data:`READINGS` -> the ``weighting`` code of ``kernels.classify_scatter``
_WEIGHTING = {"literal": 0, "delta-m": 1, "centre": 2}


def _scatter_run(length: int, n_offsets: int) -> int:
    """Run length for :func:`classify_scatter`: long runs, cut evenly, table in cache.

    Every run costs a fixed set-up per window offset (measured on one thread at 640 x 480:
    runs of 128 centres instead of whole 649-centre rows took 9 % longer per frame at
    tau 10 and 23 % at tau 30), so runs are as long as the weight table allows, and a row
    is cut into equal pieces rather than a long one and a stub.
    """
    longest = max(64, min(1024, _WEIGHT_TABLE // (4 * n_offsets)))
    pieces = -(-length // longest)
    return -(-length // pieces)


def _groups(
    starts: np.ndarray, stride: int, lo: int, size: int, ndim: int, chunk: int
) -> np.ndarray:
    """CSR pointer grouping the runs into slabs along axis 0 for :func:`classify_scatter`.

    A slab is ``max(1, size - 1)`` centres thick (rounded up to whole runs for 1-D data),
    so the subwindows of slab ``j`` and slab ``j + 2`` never cover the same sample.
    """
    thick = max(1, size - 1)
    if ndim == 1:
        thick = chunk * -(-thick // chunk)
    slab = (starts // stride - lo) // thick
    return np.searchsorted(slab, np.arange(int(slab[-1]) + 2)).astype(np.int64)


@functools.lru_cache(maxsize=64)
def _deal(n_groups: int, parity: int, threads: int) -> np.ndarray:
    """The groups of one parity, dealt out so each thread's share spans the whole data.

    numba hands each thread one contiguous block of a ``prange``; in natural order one
    thread would get the top of an image and the other the bottom, and where the two
    differ in texture (how many subwindows pass the edge test) one would wait for the
    other. Dealing round-robin keeps the shares alike. (Shared between calls: read only.)
    """
    mine = np.arange(parity, n_groups, 2, dtype=np.int64)
    threads = max(1, threads)
    return np.concatenate([mine[t::threads] for t in range(threads)])


def _threads() -> int:
    import numba

    return numba.get_num_threads()


@functools.lru_cache(maxsize=64)
def _window(
    sizes: tuple[int, ...],
    strides: tuple[int, ...],
    protect_border: bool,
    smooth_neither: bool,
    work: str,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Window offsets as flat offsets, and the two class factors of each (Eq. 2.8).

    ``allow_noise`` is 0 for offsets on the subwindow border when the border rule is on
    (an offset is on the border if it is extreme along any axis whose window is longer
    than one); ``allow_neither`` is 1 everywhere when unremarkable samples are smoothed
    too. (Shared between calls: read only.)
    """
    ndim = len(sizes)
    before = [k // 2 for k in sizes]
    after = [k - 1 - b for k, b in zip(sizes, before)]
    grids = np.meshgrid(
        *[np.arange(-before[ax], after[ax] + 1) for ax in range(ndim)], indexing="ij"
    )
    offsets = np.zeros(grids[0].size, dtype=np.int64)
    on_border = np.zeros(offsets.size, dtype=bool)
    for ax, gr in enumerate(grids):
        offsets += gr.ravel().astype(np.int64) * strides[ax]
        if sizes[ax] > 1:  # an axis of extent one has no border to speak of
            on_border |= (gr.ravel() == -before[ax]) | (gr.ravel() == after[ax])
    allow_noise = np.where(on_border & protect_border, 0.0, 1.0).astype(work)
    allow_neither = np.full(offsets.size, 1.0 if smooth_neither else 0.0, dtype=work)
    return offsets, allow_noise, allow_neither


def _mirror(padded: np.ndarray, pads: Sequence[int], spatial: Sequence[int]) -> None:
    """Fill the margins of ``padded`` (channels first) by periodic mirroring (Fig. 2.5).

    The edge sample is repeated (``... b a | a b c ... z | z y ...``), and the pattern
    repeats with period ``2 n`` when a margin is wider than the data.
    """
    for ax, (p, n) in enumerate(zip(pads, spatial)):
        if p == 0:
            continue
        axis = ax + 1
        for side in (np.arange(-p, 0), np.arange(n, n + p)):
            e = np.mod(side, 2 * n)
            source = np.where(e < n, e, 2 * n - 1 - e) + p
            target = [slice(None)] * padded.ndim
            target[axis] = slice(side[0] + p, side[-1] + p + 1)
            padded[tuple(target)] = np.take(padded, source, axis=axis)


_LOCAL = threading.local()
_WORKSPACE_LIMIT = 256 * 2**20  # bytes kept between calls (per thread)


def _workspace(
    channels: int, shape: tuple[int, ...], work: np.dtype
) -> tuple[np.ndarray, list[np.ndarray], np.ndarray]:
    """Buffers for one call: the padded input, three scratch arrays and ``Omega``.

    The buffers of the last size are kept per thread, so filtering a video does not pay
    for fresh pages on every frame (about a quarter of the time at 640 x 480).
    """
    key = (channels, shape, np.dtype(work).str)
    cached = getattr(_LOCAL, "buffers", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    size = int(np.prod(shape))
    x = np.empty((channels, size), dtype=work)
    pool = [np.empty_like(x) for _ in range(3)]
    omega = np.empty(size, dtype=work)
    buffers = (x, pool, omega)
    _LOCAL.buffers = (key, buffers) if 4 * x.nbytes + omega.nbytes <= _WORKSPACE_LIMIT else None
    return buffers
