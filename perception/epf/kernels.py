"""Compiled inner loops of the Edge-Preserving Filter (numba, both cores).

The filter (thesis Sec. 2.2.2) looks at every sample once per subwindow that covers it. These
kernels do that work on a *flattened* padded array, so one set of loops serves data of any
dimension: a window offset ``(o_0, ..., o_{d-1})`` becomes one flat offset
``sum(o_i * stride_i)``, and the work is split into runs of consecutive flat indices along
the last axis. Inner loops run over those contiguous runs, which the compiler turns into SIMD
code; groups of runs are shared between threads with ``prange``. Inner loops index with
*unsigned* integers (``o + i`` with ``o`` and ``i`` of type uint64): with a signed index numba
must allow for negative indices, and that alone blocks vectorisation (ten times slower,
measured). Taking a slice per offset avoids that too, but builds an array view (with its
reference count) every time, a fixed cost per loop that showed as soon as runs were cut
short enough to keep their data in cache.

Arrays are channel-first, ``(C, F)`` with ``F`` the number of padded samples. Nothing here
validates its input: :func:`secplan.perception.epf.denoise` does that and owns the layout.

Kernels, in the order a call uses them:

* :func:`load_padded` -- the input, in its own layout and dtype, into the padded work array;
* :func:`correlate_flat` -- separable pre-smoothing and box means, one axis per call, and
  :func:`correlate_rows`, the same for the last two axes together (images);
* :func:`classify_scatter` -- everything a subwindow does (Eqs. 2.6-2.10) in one pass over
  its samples: the distances, their mean and the colour-edge test, the weights, and the
  weighted mean added to ``Theta`` and ``Omega`` of the samples it covers;
* :func:`normalise_store` -- ``Theta / Omega``, rounded and clipped for integer data, written
  straight into the output in its own layout.

Each kernel is compiled twice: :data:`PARALLEL` shares the work between threads,
:data:`SERIAL` runs it on the calling thread, which is faster for small data (waking the
thread pool costs milliseconds when the machine is busy).
"""

from __future__ import annotations

import os

# numba's OpenMP threads otherwise spin after every parallel kernel, waiting for the next
# one; on a busy 2-core machine the spinning thread took a core from the caller and 640 x
# 480 took 70-80 ms instead of 30 ms (measured at load average 6, either thread count).
# Set before numba starts its thread pool; a value the user set is kept.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numpy as np
from numba import njit, prange, uint64

_OPTIONS = {"fastmath": True, "cache": True, "nogil": True}


def load_padded(src, inner, x, pstarts, lengths, qstarts):  # pragma: no cover - compiled
    """Copy the data into the interior of the padded work array ``x`` ``(C, F)``.

    ``src`` is the C-contiguous input, flattened, whose layout is ``(A, C, inner)``: ``A``
    samples before the channel axis, ``inner`` after it (1 for channel-last data). Run
    ``r`` covers padded flat indices ``pstarts[r] ..`` and data sample indices
    ``qstarts[r] ..``, ``lengths[r]`` long; a run never crosses a row of the last axis, so
    within it either the sample index before or the one after the channels is fixed.
    """
    n_channels = x.shape[0]
    for job in prange(pstarts.shape[0]):
        s = uint64(pstarts[job])
        n = uint64(lengths[job])
        q = qstarts[job]
        if inner == 1 and n_channels == 3:  # RGB: a constant stride lets LLVM deinterleave
            base = uint64(3 * q)
            for i in range(n):
                j = base + uint64(3) * i
                x[0, s + i] = src[j]
                x[1, s + i] = src[j + uint64(1)]
                x[2, s + i] = src[j + uint64(2)]
        elif inner == 1:
            for ch in range(n_channels):
                base = uint64(q * n_channels + ch)
                for i in range(n):
                    x[ch, s + i] = src[base + uint64(n_channels) * i]
        else:
            a = q // inner
            b = q - a * inner
            for ch in range(n_channels):
                base = uint64((a * n_channels + ch) * inner + b)
                for i in range(n):
                    x[ch, s + i] = src[base + i]


def correlate_flat(src, dst, taps, shifts, starts, lengths):  # pragma: no cover - compiled
    """``dst[:, q] = sum_t taps[t] * src[:, q + shifts[t]]`` for every q of every run.

    ``starts``/``lengths`` list runs of consecutive flat indices; ``shifts`` are flat
    offsets (one axis' stride times the tap position), so one call filters along one axis.
    """
    n_channels = src.shape[0]
    n_taps = taps.shape[0]
    for job in prange(starts.shape[0]):
        s = starts[job]
        n = lengths[job]
        acc = np.empty(n, dtype=dst.dtype)
        for ch in range(n_channels):
            acc[:] = 0.0
            for t in range(n_taps):
                w = taps[t]
                o = s + shifts[t]
                inp = src[ch, o : o + n]
                for i in range(n):
                    acc[i] += w * inp[i]
            out = dst[ch, s : s + n]
            for i in range(n):
                out[i] = acc[i]


def correlate_rows(src, dst, taps_a, shifts_a, taps_b, before_b, starts, lengths):
    """Two passes of :func:`correlate_flat` in one: along ``shifts_a``, then the last axis.

    For each run the first filter is taken over the run extended by the reach of the
    second (``before_b`` samples before it, ``len(taps_b) - 1 - before_b`` after), into a
    buffer that stays in cache; the second filter reads that buffer. The sums are formed in
    the same order as two separate passes, so the result is the same, but the data travel
    through memory once instead of twice.
    """
    n_channels = src.shape[0]
    n_a = taps_a.shape[0]
    n_b = taps_b.shape[0]
    for job in prange(starts.shape[0]):
        s = starts[job]
        n = lengths[job]
        m = n + n_b - 1
        e = s - before_b
        across = np.empty(m, dtype=dst.dtype)
        acc = np.empty(n, dtype=dst.dtype)
        for ch in range(n_channels):
            across[:] = 0.0
            for t in range(n_a):
                w = taps_a[t]
                o = e + shifts_a[t]
                inp = src[ch, o : o + m]
                for i in range(m):
                    across[i] += w * inp[i]
            acc[:] = 0.0
            for t in range(n_b):
                w = taps_b[t]
                inp = across[t : t + n]
                for i in range(n):
                    acc[i] += w * inp[i]
            out = dst[ch, s : s + n]
            for i in range(n):
                out[i] = acc[i]


@njit(**_OPTIONS)
def _weigh_3(
    g, mean, offsets, allow_noise, allow_neither, tau, per_sample, start, length, weights, total
):
    """Step 1 of :func:`classify_scatter` for three channels (RGB), fused in one loop.

    ``weights[t, i]`` is the class factor times ``(tau - delta)**2`` with ``per_sample``
    (the printed Eq. 2.9), the class factor alone otherwise (the subwindow's own weight is
    applied in step 2). Two copies of the loop, so that neither tests the flag per sample.
    """
    s = uint64(start)
    n = uint64(length)
    for i in range(n):
        total[i] = 0.0
    for t in range(offsets.shape[0]):
        o = uint64(start + offsets[t])
        a_noise = allow_noise[t]
        a_neither = allow_neither[t]
        if per_sample:
            for i in range(n):
                e0 = g[0, o + i] - mean[0, s + i]
                e1 = g[1, o + i] - mean[1, s + i]
                e2 = g[2, o + i] - mean[2, s + i]
                delta = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
                total[i] += delta
                step = tau - delta
                weights[t, i] = step * step * (a_noise if delta > tau else a_neither)
        else:
            for i in range(n):
                e0 = g[0, o + i] - mean[0, s + i]
                e1 = g[1, o + i] - mean[1, s + i]
                e2 = g[2, o + i] - mean[2, s + i]
                delta = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
                total[i] += delta
                weights[t, i] = a_noise if delta > tau else a_neither


@njit(**_OPTIONS)
def _total_1(g, mean, offsets, start, length, total):
    """Step 1 of :func:`classify_scatter` for one channel: only ``delta_m``.

    With one channel the distance is ``|g - m|``, cheaper to form again in step 2 than to
    store and load from a weight table (measured: the table made step 1 2.3 times slower).
    """
    s = uint64(start)
    n = uint64(length)
    for i in range(n):
        total[i] = 0.0
    for t in range(offsets.shape[0]):
        o = uint64(start + offsets[t])
        for i in range(n):
            total[i] += np.abs(g[0, o + i] - mean[0, s + i])


@njit(**_OPTIONS)
def _spread_1(
    g, mean, offsets, allow_noise, allow_neither, tau, per_sample, start, lo, hi, kept, theta, omega
):
    """Step 2 of :func:`classify_scatter` for one channel, weights formed on the fly."""
    first = uint64(lo)
    n = uint64(hi - lo)
    c = uint64(start + lo)
    for t in range(offsets.shape[0]):
        p = uint64(start + lo + offsets[t])
        a_noise = allow_noise[t]
        a_neither = allow_neither[t]
        if per_sample:
            for i in range(n):
                m = mean[0, c + i]
                delta = np.abs(g[0, p + i] - m)
                step = tau - delta
                wi = step * step * (a_noise if delta > tau else a_neither) * kept[first + i]
                omega[p + i] += wi
                theta[0, p + i] += wi * m
        else:
            for i in range(n):
                m = mean[0, c + i]
                delta = np.abs(g[0, p + i] - m)
                wi = (a_noise if delta > tau else a_neither) * kept[first + i]
                omega[p + i] += wi
                theta[0, p + i] += wi * m


@njit(**_OPTIONS)
def _weigh_any(
    g, mean, offsets, allow_noise, allow_neither, tau, per_sample, start, length, weights, total
):
    """Step 1 of :func:`classify_scatter` for any number of channels (see :func:`_weigh_3`)."""
    s = uint64(start)
    n = uint64(length)
    d2 = np.empty(length, dtype=g.dtype)
    for i in range(n):
        total[i] = 0.0
    for t in range(offsets.shape[0]):
        o = uint64(start + offsets[t])
        a_noise = allow_noise[t]
        a_neither = allow_neither[t]
        for i in range(n):
            d2[i] = 0.0
        for ch in range(g.shape[0]):
            for i in range(n):
                e = g[ch, o + i] - mean[ch, s + i]
                d2[i] += e * e
        for i in range(n):
            delta = np.sqrt(d2[i])
            total[i] += delta
            factor = a_noise if delta > tau else a_neither
            if per_sample:
                step = tau - delta
                factor *= step * step
            weights[t, i] = factor


@njit(**_OPTIONS)
def _spread(mean, offsets, start, lo, hi, weights, kept, theta, omega):
    """Step 2 of :func:`classify_scatter` for the centres ``start + lo .. start + hi``."""
    n_channels = mean.shape[0]
    first = uint64(lo)
    n = uint64(hi - lo)
    c = uint64(start + lo)
    if n_channels == 3:
        for t in range(offsets.shape[0]):
            p = uint64(start + lo + offsets[t])
            for i in range(n):
                wi = weights[t, first + i] * kept[first + i]
                omega[p + i] += wi
                theta[0, p + i] += wi * mean[0, c + i]
                theta[1, p + i] += wi * mean[1, c + i]
                theta[2, p + i] += wi * mean[2, c + i]
    else:
        for t in range(offsets.shape[0]):
            p = uint64(start + lo + offsets[t])
            for i in range(n):
                omega[p + i] += weights[t, first + i] * kept[first + i]
            for ch in range(n_channels):
                for i in range(n):
                    wi = weights[t, first + i] * kept[first + i]
                    theta[ch, p + i] += wi * mean[ch, c + i]


def classify_scatter(
    g,
    mean,
    offsets,
    allow_noise,
    allow_neither,
    tau,
    weighting,
    starts,
    lengths,
    groups,
    order,
    theta,
    omega,
    bridge,
):  # pragma: no cover - compiled
    """Eqs. 2.6-2.10 for the subwindows centred on the runs of the groups in ``order``.

    ``weighting`` picks the distance in the weight ``(tau - d)**2`` (docs/epf.md, *The
    default reading*): :data:`WEIGHT_SAMPLE`, each sample's own ``delta`` (Eq. 2.9 as
    printed); :data:`WEIGHT_MEAN`, the subwindow's ``delta_m``; :data:`WEIGHT_CENTRE`, the
    distance of the subwindow's centre sample (App. A.5). The last two give one weight per
    subwindow, which step 2 multiplies into the class factors.

    For the centres ``c`` of a run and every window offset ``o`` (sample ``p = c + o``):

    1. ``delta = |g[:, p] - mean[:, c]|`` (Eq. 2.6), summed into ``delta_m(c)`` (Eq. 2.7);
       the weight ``(tau - delta)**2``, times ``allow_noise[t]`` when ``delta > tau``
       (noise; 0 on the subwindow border under the thesis's rule) or ``allow_neither[t]``
       otherwise, goes into a table with one row per offset (with one channel the weight
       is formed again in step 2 instead: ``|g - m|`` costs less than the table);
    2. once ``delta_m(c)`` is known: a subwindow with ``delta_m <= tau`` (no colour edge,
       Eq. 2.8) adds ``w * mean[:, c]`` to ``theta[:, p]`` and ``w`` to ``omega[p]``
       (Eqs. 2.9-2.10). Only stretches of such centres are visited, crossing gaps of at
       most ``bridge`` edge subwindows (with weight 0): each stretch costs a loop set-up
       per offset. A run whose subwindows all hold an edge skips the step.

    So every square root is taken once, and the samples of a subwindow are read while they
    are still in cache. Runs are grouped (``groups`` is a CSR pointer into the runs) so
    that the subwindows of two groups of the same parity never cover the same sample: the
    caller passes the even groups, then the odd ones, and within one call the groups go to
    different threads without locks (``order`` deals them out so that each thread's share
    is spread over the data). ``theta`` and ``omega`` must be zero on entry to the first
    call.
    """
    n_channels = g.shape[0]
    n_off = offsets.shape[0]
    limit = tau * n_off
    per_sample = weighting == WEIGHT_SAMPLE
    width = 1
    for r in range(lengths.shape[0]):
        width = max(width, lengths[r])
    for job in prange(order.shape[0]):
        group = order[job]
        # one channel forms its weights again in step 2 and needs no table
        weights = np.empty((n_off if n_channels != 1 else 1, width), dtype=g.dtype)
        total = np.empty(width, dtype=g.dtype)
        kept = np.empty(width, dtype=g.dtype)
        for r in range(groups[group], groups[group + 1]):
            s = starts[r]
            n = lengths[r]
            if n_channels == 3:
                _weigh_3(g, mean, offsets, allow_noise, allow_neither, tau, per_sample, s, n,
                         weights, total)
            elif n_channels == 1:
                _total_1(g, mean, offsets, s, n, total)
            else:
                _weigh_any(g, mean, offsets, allow_noise, allow_neither, tau, per_sample, s, n,
                           weights, total)
            # kept: 0 for a colour edge (Eq. 2.8), else the subwindow's own weight (1 when
            # the weight is per sample)
            if per_sample:
                for i in range(n):
                    kept[i] = 1.0 if total[i] <= limit else 0.0
            elif weighting == WEIGHT_MEAN:
                for i in range(n):
                    step = tau - total[i] / n_off
                    kept[i] = step * step if total[i] <= limit else 0.0
            else:  # the centre sample's distance (offset 0 is the centre itself)
                for i in range(n):
                    d2 = 0.0
                    for ch in range(n_channels):
                        e = g[ch, s + i] - mean[ch, s + i]
                        d2 += e * e
                    step = tau - np.sqrt(d2)
                    kept[i] = step * step if total[i] <= limit else 0.0
            # spread the stretches of kept centres; gaps shorter than ``bridge`` are
            # crossed (with weight 0) as each stretch costs a loop setup per offset
            lo = 0
            while lo < n:
                if kept[lo] == 0.0:
                    lo += 1
                    continue
                hi = lo + 1
                last = lo
                while hi < n and hi - last <= bridge:
                    if kept[hi] != 0.0:
                        last = hi
                    hi += 1
                if n_channels == 1:
                    _spread_1(
                        g,
                        mean,
                        offsets,
                        allow_noise,
                        allow_neither,
                        tau,
                        per_sample,
                        s,
                        lo,
                        last + 1,
                        kept,
                        theta,
                        omega,
                    )
                else:
                    _spread(mean, offsets, s, lo, last + 1, weights, kept, theta, omega)
                lo = last + 1


def normalise_store(
    x,
    theta,
    omega,
    pstarts,
    lengths,
    qstarts,
    out,
    inner,
    one,
    rounding,
    lo,
    hi,
    weight,
    want_weight,
):  # pragma: no cover - compiled
    """``out = (x + theta) / (1 + omega)`` on the data's samples (Eqs. 2.9-2.10).

    ``Theta`` starts from the unsmoothed input and ``Omega`` from one, so a sample that no
    subwindow updates keeps its value. ``out`` is the flattened C-contiguous result, laid
    out ``(A, C, inner)`` as in :func:`load_padded`; with ``rounding`` (integer output)
    values are rounded half to even and clipped to ``[lo, hi]`` before the store. ``one``,
    ``lo`` and ``hi`` carry the work dtype, so the arithmetic stays in it. With
    ``want_weight``, ``weight[q]`` receives ``Omega - 1`` for data sample ``q``.
    """
    n_channels = x.shape[0]
    width = 1
    for r in range(lengths.shape[0]):
        width = max(width, lengths[r])
    for job in prange(pstarts.shape[0]):
        s = uint64(pstarts[job])
        n = uint64(lengths[job])
        q = qstarts[job]
        if want_weight:
            for i in range(n):
                weight[uint64(q) + i] = omega[s + i]
        # each channel into a contiguous buffer first (vectorised), then to the output
        values = np.empty((n_channels, width), dtype=out.dtype)
        for ch in range(n_channels):
            for i in range(n):
                v = (x[ch, s + i] + theta[ch, s + i]) / (one + omega[s + i])
                if rounding:
                    v = min(max(np.rint(v), lo), hi)
                values[ch, i] = v
        if inner == 1 and n_channels == 3:  # RGB: a constant stride lets LLVM interleave
            base = uint64(3 * q)
            for i in range(n):
                j = base + uint64(3) * i
                out[j] = values[0, i]
                out[j + uint64(1)] = values[1, i]
                out[j + uint64(2)] = values[2, i]
        elif inner == 1:
            for ch in range(n_channels):
                base = uint64(q * n_channels + ch)
                for i in range(n):
                    out[base + uint64(n_channels) * i] = values[ch, i]
        else:
            a = q // inner
            b = q - a * inner
            for ch in range(n_channels):
                base = uint64((a * n_channels + ch) * inner + b)
                for i in range(n):
                    out[base + i] = values[ch, i]


#: ``weighting`` of :func:`classify_scatter`
WEIGHT_SAMPLE, WEIGHT_MEAN, WEIGHT_CENTRE = 0, 1, 2

_KERNELS = (load_padded, correlate_flat, correlate_rows, classify_scatter, normalise_store)
PARALLEL = {f.__name__: njit(parallel=True, **_OPTIONS)(f) for f in _KERNELS}
SERIAL = {f.__name__: njit(parallel=False, **_OPTIONS)(f) for f in _KERNELS}
