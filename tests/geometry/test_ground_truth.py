"""Exact ground truth from the generator's geometry: contacts, on/beside, blocked cones."""

import numpy as np
import pytest

pytest.importorskip("scipy")

from secplan.geometry.cones import fibonacci_sphere
from secplan.geometry.ground_truth import PairTruth, relation_strings, scene_truth
from secplan.geometry.synthetic import SceneObject, box, cylinder, make_scene, sphere

TABLE = SceneObject("table", "table", [box((0, 0, -0.02), (1, 1, 0.04))], support=True)


def test_box_on_table_blocks_the_lower_half_sphere_exactly():
    cube = SceneObject("cube", "box", [box((0, 0, 0.05), (0.1, 0.1, 0.1), yaw=0.3)])
    t = PairTruth(cube, TABLE)
    d = fibonacci_sphere(1000)
    assert t.touching and t.relation == "on"
    assert np.array_equal(t.blocked(d), d[:, 2] < -1e-9)
    assert PairTruth(TABLE, cube).relation == "under"


def test_separated_objects_block_a_narrow_cone_towards_each_other():
    a = SceneObject("a", "box", [box((0, 0, 0.05), (0.1, 0.1, 0.1))])
    b = SceneObject("b", "box", [box((0.15, 0, 0.05), (0.1, 0.1, 0.1))])
    t = PairTruth(a, b)
    assert t.distance == pytest.approx(0.05, abs=1e-6) and not t.touching
    assert t.axis[0] > 0.99 and t.half_angle_deg < 90
    assert t.blocked(np.array([1.0, 0, 0]))[0] and not t.blocked(np.array([-1.0, 0, 0]))[0]


def test_ball_beside_box_and_cup_on_box():
    crate = SceneObject("crate", "box", [box((0, 0, 0.05), (0.1, 0.1, 0.1))])
    ball = SceneObject("ball", "ball", [sphere((0.09, 0, 0.04), 0.04)])
    cup = SceneObject("cup", "cup", [cylinder((0, 0, 0.1), 0.03, 0.08)])
    assert PairTruth(ball, crate).relation == "beside"
    assert PairTruth(cup, crate).relation == "on"


def test_knife_in_holder_can_only_leave_upwards():
    s = make_scene(0, groups=["holder"])
    truth = scene_truth(s)
    knife = next(n for n in s.names() if n.startswith("knife"))
    holder = next(n for n in s.names() if n.startswith("holder"))
    t = truth[(knife, holder)]
    assert t.relation == "on" and t.half_angle_deg > 170
    assert not t.blocked(np.array([0, 0, 1.0]))[0]
    assert t.blocked(np.array([0.3, 0, 0.95]))[0]
    assert f"{knife} on {holder}" in relation_strings(truth)


def test_scene_truth_is_symmetric_in_the_pair():
    truth = scene_truth(make_scene(5, groups=["tower", "beside"]))
    d = fibonacci_sphere(300)
    for (a, b), t in truth.items():
        back = truth[(b, a)]
        assert t.touching == back.touching
        assert np.array_equal(t.blocked(d), back.blocked(-d))
