"""Cartesian DMPs per goal category: learned from synthetic demonstrations, generalised."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("movement_primitives")
pytest.importorskip("pytransform3d")
from secplan.robot.dmp import CATEGORIES, LIFT, SAW, PathShaper, demonstration, learn, rollout


@pytest.fixture(scope="module")
def dmps():
    return {c: learn(c) for c in CATEGORIES}


@pytest.mark.parametrize("category", CATEGORIES)
def test_dmp_reproduces_its_demonstration(dmps, category):
    _t, Y = demonstration(category)
    # the demonstration is written in the motion frame: one unit of travel along x
    got = rollout(dmps[category], Y[0, :3], Y[-1, :3])
    assert got.shape == (len(Y), 3)
    err = np.abs(got - Y[:, :3]).max(axis=0)
    assert err[0] < 0.025  # 2.5 % of the travel (the DMP lags the minimum-jerk profile a little)
    assert err[1] < 0.005 and err[2] < 0.005  # lift and saw, metres


@pytest.mark.parametrize("category", CATEGORIES)
@pytest.mark.parametrize("start, goal", [((0.40, 0.30, 0.10), (0.65, -0.10, 0.02)),
                                         ((0.55, -0.2, 0.25), (0.35, 0.35, 0.25)),
                                         ((0.5, 0.0, 0.30), (0.5, 0.0, 0.05))])
def test_dmp_reaches_a_new_goal(dmps, category, start, goal):
    path = rollout(dmps[category], start, goal)
    assert np.linalg.norm(path[0] - start) < 1e-6
    assert np.linalg.norm(path[-1] - np.asarray(goal)) < 0.005


def test_pick_and_place_keeps_its_lift_and_push_stays_low(dmps):
    start, goal = np.array([0.4, 0.3, 0.05]), np.array([0.6, -0.2, 0.05])
    lift = rollout(dmps["pick_and_place"], start, goal)
    assert lift[:, 2].max() - 0.05 == pytest.approx(LIFT, abs=0.01)
    push = rollout(dmps["push"], start, goal)
    assert np.abs(push[:, 2] - 0.05).max() < 0.005
    # the push path stays on the straight line between start and goal (within 5 mm)
    d = (goal - start) / np.linalg.norm(goal - start)
    off = (push - start) - np.outer((push - start) @ d, d)
    assert np.linalg.norm(off, axis=1).max() < 0.005


def test_cut_saws_across_the_stroke(dmps):
    start, goal = np.array([0.5, 0.0, 0.06]), np.array([0.5, 0.2, 0.06])
    cut = rollout(dmps["cut"], start, goal)
    across = cut[:, 0] - 0.5  # the stroke runs along y: the saw moves in x
    assert np.abs(across).max() == pytest.approx(SAW, abs=0.003)


def test_path_shaper_ends_exactly_at_the_goal():
    shaper = PathShaper()
    path = shaper.path("pour", (0.5, -0.3, 0.1), (0.6, 0.2, 0.2), n=6)
    assert path.shape == (6, 3)
    assert np.allclose(path[-1], (0.6, 0.2, 0.2)) and np.allclose(path[0], (0.5, -0.3, 0.1))
    assert path[:, 2].max() > 0.25  # the pour arc


def test_unknown_category_is_named():
    with pytest.raises(ValueError, match="'wipe' is not one of"):
        demonstration("wipe")
