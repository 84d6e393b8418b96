"""Compiled inner loops of the Edge-Preserving Filter (numba, both cores).

The filter (thesis Sec. 2.2.2) visits every sample once per subwindow that covers it. These
kernels do that work on a *flattened* padded array, so one set of loops serves data of any
dimension: a window offset ``(o_0, ..., o_{d-1})`` becomes one flat offset
``sum(o_i * stride_i)``, and the work is split into runs ("lines") of consecutive flat
indices along the last axis. Inner loops run over those contiguous runs, which the compiler
turns into SIMD code; the runs are shared between threads with ``prange``. Every inner loop
indexes a slice with the bare loop counter: with an index like ``o + i`` numba must allow for
negative indices, and that alone blocks vectorisation (ten times slower, measured).

Arrays are channel-first, ``(C, F)`` with ``F`` the number of padded samples. Nothing here
validates its input: :func:`secplan.perception.epf.denoise` does that and owns the layout.

Kernels:

* :func:`correlate_flat` -- separable pre-smoothing and box means, one axis per call;
* :func:`mean_distance_keep` -- Eqs. 2.5-2.7 and the colour-edge test of Eq. 2.8 for every
  subwindow centre: ``keep[c] = 1`` when the mean pixelwise distance is at most ``tau``;
* :func:`gather_update` -- Eqs. 2.8-2.10 seen from each sample: the weighted sum of the
  means of all subwindows covering it, normalised with ``Omega`` initialised to one.

Each kernel is compiled twice: :data:`PARALLEL` shares the runs between threads,
:data:`SERIAL` runs them on the calling thread, which is faster for small data (waking the
thread pool costs milliseconds when the machine is busy).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

_OPTIONS = {"fastmath": True, "cache": True, "nogil": True}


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


@njit(inline="always")
def _distance_sum(g, mean, o, s, n, d2):  # pragma: no cover - compiled
    """``d2[i] = |g[:, o + i] - mean[:, s + i]|**2``, fused for one and three channels."""
    n_channels = g.shape[0]
    if n_channels == 1:
        g0 = g[0, o : o + n]
        m0 = mean[0, s : s + n]
        for i in range(n):
            e0 = g0[i] - m0[i]
            d2[i] = e0 * e0
    elif n_channels == 3:
        g0 = g[0, o : o + n]
        g1 = g[1, o : o + n]
        g2 = g[2, o : o + n]
        m0 = mean[0, s : s + n]
        m1 = mean[1, s : s + n]
        m2 = mean[2, s : s + n]
        for i in range(n):
            e0 = g0[i] - m0[i]
            e1 = g1[i] - m1[i]
            e2 = g2[i] - m2[i]
            d2[i] = e0 * e0 + e1 * e1 + e2 * e2
    else:
        d2[:] = 0.0
        for ch in range(n_channels):
            gc = g[ch, o : o + n]
            mc = mean[ch, s : s + n]
            for i in range(n):
                e = gc[i] - mc[i]
                d2[i] += e * e


def mean_distance_keep(g, mean, offsets, tau, starts, lengths, keep):  # pragma: no cover
    """Mark the subwindows without a colour edge.

    For every centre ``c`` of every run, ``delta_m(c)`` is the mean over the window offsets
    of the Euclidean distance between the smoothed sample ``g[:, c + o]`` and the window
    mean ``mean[:, c]`` (Eqs. 2.6-2.7). ``keep[c]`` becomes 1.0 when ``delta_m <= tau``
    (no colour edge, Eq. 2.8) and 0.0 otherwise.
    """
    n_channels = g.shape[0]
    n_off = offsets.shape[0]
    limit = tau * n_off
    for job in prange(starts.shape[0]):
        s = starts[job]
        n = lengths[job]
        total = np.zeros(n, dtype=g.dtype)
        d2 = np.empty(n, dtype=g.dtype)
        m0 = mean[0, s : s + n]
        m1 = mean[min(1, n_channels - 1), s : s + n]
        m2 = mean[min(2, n_channels - 1), s : s + n]
        for t in range(n_off):
            o = s + offsets[t]
            if n_channels == 3:  # fused: no round trip through d2
                g0 = g[0, o : o + n]
                g1 = g[1, o : o + n]
                g2 = g[2, o : o + n]
                for i in range(n):
                    e0 = g0[i] - m0[i]
                    e1 = g1[i] - m1[i]
                    e2 = g2[i] - m2[i]
                    total[i] += np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
            elif n_channels == 1:
                g0 = g[0, o : o + n]
                for i in range(n):
                    total[i] += np.abs(g0[i] - m0[i])
            else:
                _distance_sum(g, mean, o, s, n, d2)
                for i in range(n):
                    total[i] += np.sqrt(d2[i])
        out = keep[s : s + n]
        for i in range(n):
            out[i] = 1.0 if total[i] <= limit else 0.0


def gather_update(
    x, g, mean, keep, offsets, allow_noise, allow_neither, tau, starts, lengths, out, weight
):  # pragma: no cover - compiled
    """Weighted update and normalisation (Eqs. 2.9-2.10), gathered per sample.

    A sample ``p`` lies in the subwindow centred at ``c = p - o`` for every window offset
    ``o``. Its pixelwise distance there is ``delta = |g[:, p] - mean[:, c]|``; it is *noise*
    when ``delta > tau`` and *neither* otherwise (the colour-edge case is ``keep[c] == 0``).
    The weight ``(tau - delta)**2`` is applied when that class is allowed at offset ``t``
    (``allow_noise[t]`` is 0 on the subwindow border, the thesis's rule;
    ``allow_neither[t]`` selects whether unremarkable samples are smoothed too). Then

        out[:, p] = (x[:, p] + sum w * mean[:, c]) / (1 + sum w)

    which is Theta / Omega with Theta initialised to the input and Omega to ones.
    ``out`` may be ``x`` itself: a run reads ``x`` only at its own samples. ``weight[p]``
    receives ``Omega - 1``, the total weight that pulled the sample towards the means.
    """
    n_channels = g.shape[0]
    n_off = offsets.shape[0]
    for job in prange(starts.shape[0]):
        s = starts[job]
        n = lengths[job]
        theta = np.zeros((n_channels, n), dtype=g.dtype)
        omega = np.ones(n, dtype=g.dtype)
        d2 = np.empty(n, dtype=g.dtype)
        w = np.empty(n, dtype=g.dtype)
        g0 = g[0, s : s + n]
        g1 = g[min(1, n_channels - 1), s : s + n]
        g2 = g[min(2, n_channels - 1), s : s + n]
        for t in range(n_off):
            c0 = s - offsets[t]
            a_noise = allow_noise[t]
            a_neither = allow_neither[t]
            kc = keep[c0 : c0 + n]
            if n_channels == 3:  # fused: distance, weight and update in one loop
                m0 = mean[0, c0 : c0 + n]
                m1 = mean[1, c0 : c0 + n]
                m2 = mean[2, c0 : c0 + n]
                th0 = theta[0]
                th1 = theta[1]
                th2 = theta[2]
                for i in range(n):
                    e0 = g0[i] - m0[i]
                    e1 = g1[i] - m1[i]
                    e2 = g2[i] - m2[i]
                    delta = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
                    allowed = a_noise if delta > tau else a_neither
                    step = tau - delta
                    wi = step * step * allowed * kc[i]
                    omega[i] += wi
                    th0[i] += wi * m0[i]
                    th1[i] += wi * m1[i]
                    th2[i] += wi * m2[i]
            elif n_channels == 1:
                m0 = mean[0, c0 : c0 + n]
                th0 = theta[0]
                for i in range(n):
                    delta = np.abs(g0[i] - m0[i])
                    allowed = a_noise if delta > tau else a_neither
                    step = tau - delta
                    wi = step * step * allowed * kc[i]
                    omega[i] += wi
                    th0[i] += wi * m0[i]
            else:
                _distance_sum(g, mean, s, c0, n, d2)
                for i in range(n):
                    delta = np.sqrt(d2[i])
                    allowed = a_noise if delta > tau else a_neither
                    step = tau - delta
                    wi = step * step * allowed * kc[i]
                    w[i] = wi
                    omega[i] += wi
                for ch in range(n_channels):
                    mc = mean[ch, c0 : c0 + n]
                    th = theta[ch]
                    for i in range(n):
                        th[i] += w[i] * mc[i]
        for ch in range(n_channels):
            xc = x[ch, s : s + n]
            oc = out[ch, s : s + n]
            th = theta[ch]
            for i in range(n):
                oc[i] = (xc[i] + th[i]) / omega[i]
        wo = weight[s : s + n]
        for i in range(n):
            wo[i] = omega[i] - 1.0


_KERNELS = (correlate_flat, mean_distance_keep, gather_update)
PARALLEL = {f.__name__: njit(parallel=True, **_OPTIONS)(f) for f in _KERNELS}
SERIAL = {f.__name__: njit(parallel=False, **_OPTIONS)(f) for f in _KERNELS}
