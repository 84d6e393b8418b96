"""How the EPF's work is organised must not show in its result: thread count, run length,
the crossing of edge stretches, the compiled load and store, and the parity groups that let
two threads add into the same arrays without locks."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

numba = pytest.importorskip("numba")
pytest.importorskip("scipy")

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.perception.epf import filter as epf
from secplan.perception.epf import denoise
from secplan.perception.epf.reference import denoise_reference


def _textured(shape, seed=0, channels=None):
    """Flat patches, a step and noise: some subwindows hold colour edges and some do not,
    so the kept centres come in stretches with gaps between them."""
    rng = np.random.default_rng(seed)
    full = shape + ((channels,) if channels else ())
    x = rng.normal(50.0, 3.0, full)
    x[tuple(slice(n // 2, None) for n in shape[:1])] += 40.0
    x.reshape(-1)[::11] += 25.0
    return x


def test_result_does_not_depend_on_the_thread_count(monkeypatch):
    # every group is summed by one thread in a fixed order, so the bits are the same
    monkeypatch.setattr(epf, "_SERIAL_WORK", 0)
    x = _textured((50, 61), seed=1, channels=3)
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = denoise(x, 7, 12.0, channel_axis=-1)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        many = denoise(x, 7, 12.0, channel_axis=-1)
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(one, many)


def test_serial_and_parallel_compilations_agree_exactly(monkeypatch):
    x = _textured((40, 45), seed=2, channels=3).astype(np.float32)
    monkeypatch.setattr(epf, "_SERIAL_WORK", 10**12)
    serial = denoise(x, 6, 10.0, channel_axis=-1)
    monkeypatch.setattr(epf, "_SERIAL_WORK", 0)
    np.testing.assert_array_equal(denoise(x, 6, 10.0, channel_axis=-1), serial)


@pytest.mark.parametrize(
    "setting, value",
    [("_BRIDGE", 0), ("_BRIDGE", 10**6), ("_WEIGHT_TABLE", 1)],  # 1: shortest runs (64)
)
@pytest.mark.parametrize(
    "shape, window, channels",
    [((400,), 9, None), ((30, 140), (5, 4), None), ((26, 90), 6, 3), ((9, 10, 70), 3, 2)],
)
def test_run_length_and_bridging_change_only_rounding(
    monkeypatch, setting, value, shape, window, channels
):
    x = _textured(shape, seed=3, channels=channels)
    kw = {"channel_axis": -1 if channels else None}
    default = denoise(x, window, 12.0, **kw)
    monkeypatch.setattr(epf, setting, value)
    np.testing.assert_allclose(denoise(x, window, 12.0, **kw), default, rtol=0, atol=1e-10)


def test_stretches_of_kept_subwindows_match_the_literal_reading(monkeypatch):
    # short runs and no bridging: many separate stretches per run, each spread on its own
    monkeypatch.setattr(epf, "_BRIDGE", 0)
    monkeypatch.setattr(epf, "_WEIGHT_TABLE", 1)
    x = _textured((12, 150), seed=4)
    np.testing.assert_allclose(
        denoise(x, (3, 5), 10.0), denoise_reference(x, (3, 5), 10.0), rtol=0, atol=1e-9
    )


@pytest.mark.parametrize(
    "dtype", [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.float32, np.float64]
)
@pytest.mark.parametrize("channel_axis", [None, 0, 1, -1])
def test_compiled_load_and_store_match_numpy(monkeypatch, dtype, channel_axis):
    rng = np.random.default_rng(5)
    lo = 0 if np.dtype(dtype).kind == "u" else -40
    x = np.clip(rng.normal(60, 15, (11, 14, 3)), lo, 120)
    x[::2, 5:] = 100  # flat patches: some subwindows pass the edge test
    if channel_axis is not None:  # three channels on that axis
        x = np.moveaxis(x, -1, channel_axis)
    x = np.ascontiguousarray(x).astype(dtype)
    window = 4 if channel_axis is not None else (4, 4, 2)
    compiled, w_compiled = denoise(x, window, 18.0, channel_axis=channel_axis, return_weight=True)
    monkeypatch.setattr(epf, "_COMPILED_DTYPES", frozenset())
    plain, w_plain = denoise(x, window, 18.0, channel_axis=channel_axis, return_weight=True)
    assert compiled.dtype == plain.dtype == np.dtype(dtype)
    np.testing.assert_array_equal(w_compiled, w_plain)
    assert (w_plain > 0).any()
    if np.dtype(dtype).kind == "f":
        np.testing.assert_allclose(compiled, plain, rtol=1e-6 if dtype == np.float32 else 1e-13)
    else:  # the two divisions may round a value near .5 differently
        diff = np.abs(compiled.astype(np.int64) - plain.astype(np.int64))
        assert diff.max() <= 1 and (diff == 0).mean() > 0.99


def test_integer_output_is_clipped_to_its_range():
    # a signal hugging the top of uint8: rounding and clipping happen in the compiled store
    x = np.full(64, 255, dtype=np.uint8)
    x[::5] = 250
    out = denoise(x, 5, 30.0)
    assert out.dtype == np.uint8 and out.min() >= 250
    np.testing.assert_array_equal(out, np.clip(np.rint(denoise_reference(x, 5, 30.0)), 0, 255))


def test_importing_the_kernels_asks_openmp_to_wait_passively():
    # spinning OpenMP workers took a core from the caller on a loaded machine
    code = (
        "import os\n"
        "os.environ.pop('OMP_WAIT_POLICY', None)\n"
        "import secplan.perception.epf.kernels\n"
        "print(os.environ['OMP_WAIT_POLICY'])\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    run = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False
    )
    assert run.stdout.strip() == "PASSIVE", run.stderr
    env["OMP_WAIT_POLICY"] = "ACTIVE"  # a user's own choice is kept
    code = code.replace("os.environ.pop('OMP_WAIT_POLICY', None)\n", "")
    run = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=False
    )
    assert run.stdout.strip() == "ACTIVE", run.stderr


# ------------------------------------------------------------------ the parity groups


def _footprints(spatial, sizes):
    """Flat padded indices each group of :func:`classify_scatter` writes to, built the way
    ``denoise`` builds its runs (no pre-smoothing)."""
    ndim = len(spatial)
    before = [k // 2 for k in sizes]
    after = [k - 1 - b for k, b in zip(sizes, before)]
    pads = [k - 1 for k in sizes]
    shape = [n + 2 * p for n, p in zip(spatial, pads)]
    strides = epf._flat_strides(shape)
    grids = np.meshgrid(*[np.arange(-b, a + 1) for b, a in zip(before, after)], indexing="ij")
    offsets = sum(gr.ravel() * s for gr, s in zip(grids, strides))
    lo = [p - a for p, a in zip(pads, after)]
    hi = [p + n + b for p, n, b in zip(pads, spatial, before)]
    run = epf._scatter_run(hi[-1] - lo[-1], offsets.size)
    starts, lengths = epf._runs(shape, lo, hi, run)
    groups = epf._groups(starts, strides[0], lo[0], sizes[0], ndim, run)
    feet = []
    for g in range(groups.size - 1):
        cells = set()
        for r in range(groups[g], groups[g + 1]):
            centres = np.arange(starts[r], starts[r] + lengths[r])
            cells.update((centres[:, None] + offsets[None, :]).ravel().tolist())
        feet.append(cells)
    return feet


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spatial=st.lists(st.integers(1, 12), min_size=1, max_size=3).map(tuple),
    data=st.data(),
)
def test_groups_of_one_parity_never_write_the_same_sample(spatial, data):
    sizes = tuple(data.draw(st.integers(1, n)) for n in spatial)
    feet = _footprints(spatial, sizes)
    for parity in (0, 1):
        mine = feet[parity::2]
        seen: set[int] = set()
        for cells in mine:
            assert seen.isdisjoint(cells)
            seen |= cells


def test_groups_are_dealt_evenly_over_the_data():
    # numba gives each of two threads one half of the list: each half spans the data
    assert epf._deal(11, 0, 2).tolist() == [0, 4, 8, 2, 6, 10]
    assert epf._deal(11, 1, 2).tolist() == [1, 5, 9, 3, 7]
    assert epf._deal(11, 1, 1).tolist() == [1, 3, 5, 7, 9]


# ------------------------------------------------------------------ against the literal reading

small = st.builds(
    lambda shape, channels, seed: (
        np.random.default_rng(seed).normal(30.0, 8.0, shape + ((channels,) if channels else ())),
        -1 if channels else None,
    ),
    st.lists(st.integers(2, 7), min_size=1, max_size=2).map(tuple),
    st.sampled_from([None, 1, 2, 3, 4]),
    st.integers(0, 2**31),
)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=small, k=st.integers(1, 4), tau=st.floats(0.0, 40.0), noise_only=st.booleans())
def test_any_channel_count_matches_the_literal_reading(case, k, tau, noise_only):
    # one and three channels have fused loops; two and four take the general path
    x, channel_axis = case
    spatial = x.shape[:-1] if channel_axis is not None else x.shape
    window = tuple(min(k, n) for n in spatial)
    kw = {"channel_axis": channel_axis, "update": "noise" if noise_only else "non-edge"}
    np.testing.assert_allclose(
        denoise(x, window, tau, **kw), denoise_reference(x, window, tau, **kw), atol=1e-9
    )
