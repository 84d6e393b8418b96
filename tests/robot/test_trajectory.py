"""IK with joint limits for the LBR iiwa and ruckig time parameterisation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("ruckig")
from secplan.robot.ik import LIMITS
from secplan.robot.trajectory import joint_motion, waypoint_motion

DT = 0.002


def _joint_vectors():
    return st.lists(st.floats(-1.0, 1.0), min_size=7, max_size=7).map(
        lambda u: np.asarray(u) * LIMITS.upper * 0.95)


def _within_limits(traj):
    _t, q, qd, qdd = traj.sample(DT)
    jerk = np.diff(qdd, axis=0) / DT
    assert np.all(q >= LIMITS.lower - 1e-9) and np.all(q <= LIMITS.upper + 1e-9)
    assert np.all(np.abs(qd) <= LIMITS.velocity * (1 + 1e-6))
    assert np.all(np.abs(qdd) <= LIMITS.acceleration * (1 + 1e-6))
    # finite differences of a piecewise-linear acceleration: exact up to rounding
    assert np.all(np.abs(jerk) <= LIMITS.jerk * (1 + 1e-3))
    return q, qd


@settings(max_examples=25, deadline=None)
@given(_joint_vectors(), _joint_vectors())
def test_joint_motion_respects_all_limits_and_ends_at_rest(q0, q1):
    traj = joint_motion(q0, q1)
    q, qd = _within_limits(traj)
    assert np.allclose(q[0], q0) and np.allclose(q[-1], q1, atol=1e-9)
    assert np.allclose(qd[-1], 0, atol=1e-9)


def test_joint_motion_is_time_optimal_for_one_joint():
    # one joint, a long move: the duration is bounded below by distance / max velocity
    q1 = np.zeros(7)
    q1[0] = 2.0
    traj = joint_motion(np.zeros(7), q1)
    lower = 2.0 / LIMITS.velocity[0]
    assert lower < traj.duration < lower + 2 * LIMITS.velocity[0] / LIMITS.acceleration[0]
    _, _, qd, _ = traj.sample(DT)
    assert np.max(np.abs(qd[:, 0])) == pytest.approx(LIMITS.velocity[0], rel=1e-6)


def test_slower_scale_takes_longer():
    q1 = np.full(7, 0.4)
    assert joint_motion(np.zeros(7), q1, scale=0.5).duration > joint_motion(np.zeros(7), q1).duration


@settings(max_examples=10, deadline=None)
@given(st.lists(_joint_vectors(), min_size=3, max_size=5))
def test_waypoint_motion_passes_every_waypoint_within_limits(qs):
    traj = waypoint_motion(qs)
    _q, qd = _within_limits(traj)
    for (seg, start), want in zip(traj.segments, qs[1:]):
        assert np.allclose(traj.at(start + seg.duration)[0], want, atol=1e-8)
    assert np.allclose(qd[-1], 0, atol=1e-9)


def test_targets_outside_the_limits_are_refused():
    q1 = np.zeros(7)
    q1[3] = 2.2  # joint 4: +-120 deg
    with pytest.raises(ValueError, match="joint 4 outside its limits"):
        joint_motion(np.zeros(7), q1)


@pytest.fixture(scope="module")
def arm():
    pytest.importorskip("pybullet")
    from secplan.robot.ik import KukaArm

    a = KukaArm()
    yield a
    a.close()


@pytest.mark.parametrize("target", [(0.55, 0.0, 0.04), (0.55, 0.4, 0.12), (0.45, -0.3, 0.30)])
def test_ik_reaches_table_targets_within_limits(arm, target):
    q = arm.solve(target)
    assert LIMITS.within(q)
    assert np.linalg.norm(arm.forward(q) - np.asarray(target)) <= 0.005
    # the tool points down: the flange sits straight above the TCP
    flange, _ = arm.flange_pose()
    assert np.allclose(flange[:2], target[:2], atol=0.01) and flange[2] > target[2]


@pytest.mark.parametrize("target, why", [((1.45, 0.0, 0.05), "reaches 0.82 m"),
                                         ((0.0, 0.0, -0.30), "no joint solution within the limits")])
def test_unreachable_targets_are_reported(arm, target, why):
    from secplan.robot.backend import Unreachable

    with pytest.raises(Unreachable, match=why):
        arm.solve(target, what="grasp of box")


def test_ik_then_ruckig_motion_ends_at_the_target(arm):
    from secplan.robot.ik import HOME_Q

    q = arm.solve((0.6, 0.2, 0.05))
    traj = joint_motion(HOME_Q, q)
    _within_limits(traj)
    assert np.linalg.norm(arm.forward(traj.end) - [0.6, 0.2, 0.05]) <= 0.005
