"""Time-parameterised joint-space motions: jerk-limited and time-optimal with ruckig.

A movement primitive ends at a Cartesian target; :mod:`secplan.robot.ik` turns it into joint
angles, and :func:`joint_motion` into a trajectory from rest to rest that respects the
arm's velocity, acceleration and jerk limits (:data:`secplan.robot.ik.LIMITS`) and takes
the least time doing so (ruckig's offline calculation, all joints synchronised in time so
that the motion stays a straight-ish path in joint space). :func:`waypoint_motion`
follows joint waypoints (IK of a DMP rollout, :mod:`secplan.robot.dmp`) by chaining ruckig
segments that pass the intermediate waypoints without stopping.

A trajectory is sampled with :meth:`JointTrajectory.sample` (position, velocity,
acceleration per time step) - what a real LBR backend would stream through the FRI every
few milliseconds, and what the pybullet cell plays back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from secplan.robot.ik import DOF, LIMITS, JointLimits

THROUGH = 1 / 3  # share of the velocity limit at intermediate waypoints


@dataclass
class JointTrajectory:
    """A sequence of ruckig segments; ``duration`` in seconds."""

    segments: list
    duration: float

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time ``t`` (clamped to the duration)."""
        t = min(max(float(t), 0.0), self.duration)
        for seg, start in self.segments:
            if t <= start + seg.duration + 1e-12 or seg is self.segments[-1][0]:
                pos, vel, acc = seg.at_time(min(t - start, seg.duration))
                return np.array(pos), np.array(vel), np.array(acc)
        raise AssertionError("unreachable")

    def sample(self, dt: float = 0.01) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(t, q, qd, qdd)`` at steps of ``dt`` seconds, end point included."""
        if not dt > 0:
            raise ValueError(f"dt: must be positive, got {dt}")
        ts = np.append(np.arange(0.0, self.duration, dt), self.duration)
        q, qd, qdd = zip(*(self.at(t) for t in ts))
        return ts, np.array(q), np.array(qd), np.array(qdd)

    @property
    def end(self) -> np.ndarray:
        return self.at(self.duration)[0]


def _check(q, name: str, limits: JointLimits) -> np.ndarray:
    q = np.asarray(q, float)
    if q.shape != (DOF,) or not np.all(np.isfinite(q)):
        raise ValueError(f"{name}: need {DOF} finite joint angles, got shape {q.shape}")
    if not limits.within(q, slack=1e-6):
        j = int(np.argmax(np.maximum(limits.lower - q, q - limits.upper))) + 1
        raise ValueError(f"{name}: joint {j} outside its limits")
    return q


def _segment(q0, v0, a0, q1, v1, limits: JointLimits, scale: float):
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    otg = Ruckig(DOF)
    inp = InputParameter(DOF)
    inp.current_position, inp.current_velocity, inp.current_acceleration = list(q0), list(v0), list(a0)
    inp.target_position, inp.target_velocity = list(q1), list(v1)
    inp.target_acceleration = [0.0] * DOF
    inp.max_velocity = list(limits.velocity * scale)
    inp.max_acceleration = list(limits.acceleration * scale)
    inp.max_jerk = list(limits.jerk * scale)
    traj = Trajectory(DOF)
    res = otg.calculate(inp, traj)
    if res not in (Result.Working, Result.Finished):
        raise ValueError(f"ruckig could not time this motion ({res})")
    return traj


def joint_motion(q0, q1, *, limits: JointLimits = LIMITS, scale: float = 1.0) -> JointTrajectory:
    """Time-optimal jerk-limited motion from rest at ``q0`` to rest at ``q1``.

    ``scale`` (0, 1] slows the motion down uniformly (velocity, acceleration and jerk limits
    times ``scale``), as an operator's override would.

    >>> import numpy as np
    >>> m = joint_motion(np.zeros(7), np.full(7, 0.5))
    >>> round(m.duration, 2) > 0 and bool(np.allclose(m.end, 0.5))
    True
    """
    if not 0 < scale <= 1:
        raise ValueError(f"scale: must be in (0, 1], got {scale}")
    q0, q1 = _check(q0, "q0", limits), _check(q1, "q1", limits)
    z = np.zeros(DOF)
    seg = _segment(q0, z, z, q1, z, limits, scale)
    return JointTrajectory([(seg, 0.0)], float(seg.duration))


def waypoint_motion(qs, *, limits: JointLimits = LIMITS, scale: float = 1.0) -> JointTrajectory:
    """Through joint waypoints ``qs`` (first and last at rest): each intermediate waypoint
    is passed with the velocity of the central difference, capped to the limits, so the arm
    does not stop at every waypoint; each segment is ruckig time-optimal.

    ruckig does not know joint position limits: a joint passing a waypoint close to its limit
    while moving towards it would overshoot. The motion is sampled every 2 ms and, where it
    leaves the limits, rebuilt stopping at every waypoint (rest-to-rest segments between
    in-limit points); a motion that still leaves them raises ``ValueError``.
    """
    qs = [_check(q, f"qs[{i}]", limits) for i, q in enumerate(qs)]
    if len(qs) < 2:
        raise ValueError("qs: need at least two waypoints")
    traj = _through(qs, limits, scale, moving=True)
    if not _in_limits(traj, limits):
        traj = _through(qs, limits, scale, moving=False)
        if not _in_limits(traj, limits):
            raise ValueError("the motion through these waypoints leaves the joint limits")
    return traj


def _in_limits(traj: JointTrajectory, limits: JointLimits, dt: float = 0.002) -> bool:
    _t, q, _qd, _qdd = traj.sample(dt)
    return bool(np.all(q >= limits.lower - 1e-9) and np.all(q <= limits.upper + 1e-9))


def _through(qs, limits: JointLimits, scale: float, *, moving: bool) -> JointTrajectory:
    segs, t = [], 0.0
    v_prev, a_prev = np.zeros(DOF), np.zeros(DOF)
    for i in range(1, len(qs)):
        if moving and i < len(qs) - 1:
            d = qs[i + 1] - qs[i - 1]
            peak = float(np.max(np.abs(d) / (limits.velocity * scale)))
            # along the chord, at a third of the binding joint's speed: slow enough that the
            # next segment can always brake within its limits
            v = d / peak * THROUGH if peak > 0 else np.zeros(DOF)
        else:
            v = np.zeros(DOF)
        seg = _segment(qs[i - 1] if i == 1 else segs[-1][0].at_time(segs[-1][0].duration)[0],
                       v_prev, a_prev, qs[i], v, limits, scale)
        segs.append((seg, t))
        t += float(seg.duration)
        v_prev, a_prev = v, np.zeros(DOF)
    return JointTrajectory(segs, t)
