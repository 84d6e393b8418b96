"""The thesis's strict/relaxed protocol and set scores."""

import numpy as np
import pytest

pytest.importorskip("scipy")

from secplan.geometry.cones import BlockedCone
from secplan.geometry.ground_truth import PairTruth
from secplan.geometry.metrics import score_pair, score_sets
from secplan.geometry.reasoning import PairDirections
from secplan.geometry.synthetic import SceneObject, box

CUBE = SceneObject("cube", "box", [box((0, 0, 0.05), (0.1, 0.1, 0.1))])
TABLE = SceneObject("table", "table", [box((0, 0, -0.02), (1, 1, 0.04))], support=True)


def _result(axes, half=90.0, free=(0, 0, 1.0)):
    cones = tuple(BlockedCone(np.array(a, float) / np.linalg.norm(a), half) for a in axes)
    return PairDirections(cones, np.array(free, float), 10.0, 0.0, None, 0.001, 0.003, 10)


def test_exact_half_sphere_passes_both():
    s = score_pair(_result([(0, 0, -1)]), PairTruth(CUBE, TABLE))
    assert s.strict and s.relaxed and s.free_share == pytest.approx(1.0, abs=0.01)


def test_tilted_half_sphere_fails_strict_but_passes_relaxed():
    s = score_pair(_result([(0.2, 0, -1)]), PairTruth(CUBE, TABLE))
    assert s.relaxed and not s.strict


def test_wider_cone_passes_strict_with_less_free_space():
    s = score_pair(_result([(0.2, 0, -1)], half=105.0), PairTruth(CUBE, TABLE))
    assert s.strict and 0.5 < s.free_share < 0.95


def test_wrong_free_direction_fails_both():
    s = score_pair(_result([(0, 0, 1)], free=(0, 0, -1)), PairTruth(CUBE, TABLE))
    assert not s.relaxed and not s.strict


def test_set_scores():
    sc = score_sets({"a on b", "c beside d"}, {"a on b", "e on b"})
    assert (sc.tp, sc.fp, sc.fn) == (1, 1, 1)
    assert sc.precision == sc.recall == sc.f1 == 0.5
    assert score_sets(set(), set()).f1 == 1.0
