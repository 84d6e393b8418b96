"""Unions of cones on the sphere and the free direction they leave."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.geometry.cones import (
    BlockedCone,
    clearance,
    fibonacci_sphere,
    free_direction,
    in_union,
)

from secplan.errors import InputError

unit_vectors = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 3).filter(
    lambda v: np.linalg.norm(v) > 0.1).map(lambda v: np.array(v) / np.linalg.norm(v))


def test_fibonacci_lattice_is_unit_and_even():
    d = fibonacci_sphere(2000)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert abs(d.mean(axis=0)).max() < 1e-3  # evenly spread: no preferred side


def test_half_sphere_blocks_exactly_one_side():
    cone = BlockedCone(np.array([0.0, 0.0, -1.0]), 90.0)
    d = fibonacci_sphere(500)
    assert np.array_equal(in_union(d, [cone]), d[:, 2] < 0)


def test_nothing_blocked_gives_world_up():
    f, clear = free_direction([])
    assert np.allclose(f, [0, 0, 1]) and clear == 180.0


@settings(max_examples=40, deadline=None)
@given(unit_vectors, st.floats(10.0, 120.0))
def test_single_cone_free_direction_is_its_antipode(axis, half):
    f, clear = free_direction([BlockedCone(axis, half)])
    assert np.degrees(np.arccos(np.clip(f @ -axis, -1, 1))) < 1.0
    assert clear == pytest.approx(180.0 - half, abs=1.0)


@settings(max_examples=30, deadline=None)
@given(st.lists(unit_vectors, min_size=1, max_size=6))
def test_free_direction_is_at_least_as_clear_as_any_lattice_direction(axes):
    cones = [BlockedCone(a, 90.0) for a in axes]
    f, clear = free_direction(cones)
    best_on_lattice = np.degrees(clearance(fibonacci_sphere(2000), cones).max())
    assert clear >= best_on_lattice - 1e-6
    assert np.isclose(np.linalg.norm(f), 1.0)


def test_bad_n_is_an_input_error():
    with pytest.raises(InputError, match="n:"):
        fibonacci_sphere(0)
