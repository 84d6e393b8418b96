"""Inverse kinematics with joint limits for the KUKA LBR iiwa 7 R800 (thesis Sec. 3.4).

The thesis executed its plans on KUKA Lightweight Robots; the LBR iiwa model shipped with
pybullet (``pybullet_data/kuka_iiwa/model.urdf``) stands in for them. :class:`KukaArm` loads
it into a pybullet client (its own DIRECT client unless one is given) and answers two
questions:

* :meth:`KukaArm.forward` - where the tool centre point (TCP) is for joint angles ``q``;
* :meth:`KukaArm.solve` - joint angles that put the TCP at a target position with the tool
  pointing along a direction (straight down by default), **inside the joint limits**.

``solve`` runs pybullet's damped-least-squares IK with the limits as its null-space bounds
from several seeds, then *checks* the answer: every joint within :data:`LIMITS` and the TCP
within ``tol`` of the target by forward kinematics. A target it cannot reach raises
:class:`~secplan.robot.backend.Unreachable` with the reason (outside the reach sphere, or the
closest solution's position error and which joint sits at its limit) - never a silent best
effort.

Joint limits (position, velocity) are the KUKA data sheet values of the LBR iiwa 7 R800
(see docs/robot.md); acceleration and jerk limits are not published by KUKA and are chosen
here (docs/robot.md gives the reasoning). They live in :data:`LIMITS` and are used by
:mod:`secplan.robot.trajectory`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from secplan.robot.backend import Unreachable

DOF = 7
_DEG = np.pi / 180.0


@dataclass(frozen=True)
class JointLimits:
    """Per-joint limits of the arm, SI units (rad, rad/s, rad/s^2, rad/s^3)."""

    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray

    def within(self, q: np.ndarray, slack: float = 1e-9) -> bool:
        q = np.asarray(q, float)
        return bool(np.all(q >= self.lower - slack) and np.all(q <= self.upper + slack))


#: LBR iiwa 7 R800: axis ranges and maximum axis speeds from the KUKA data sheet;
#: acceleration and jerk chosen (not published), see docs/robot.md.
LIMITS = JointLimits(
    lower=-np.array([170, 120, 170, 120, 170, 120, 175], float) * _DEG,
    upper=np.array([170, 120, 170, 120, 170, 120, 175], float) * _DEG,
    velocity=np.array([98, 98, 100, 130, 140, 180, 180], float) * _DEG,
    acceleration=np.array([300, 300, 300, 400, 400, 500, 500], float) * _DEG,
    jerk=np.array([1500, 1500, 1500, 2000, 2000, 2500, 2500], float) * _DEG,
)

#: a comfortable configuration above the table (elbow up, tool down)
HOME_Q = np.array([0.0, 0.35, 0.0, -1.45, 0.0, 1.35, 0.0])
#: flange (link 7 frame) to the tool centre point between the gripper's fingers, metres
TOOL_LENGTH = 0.20
SHOULDER = np.array([0.0, 0.0, 0.36])  # joint 2 axis of the pybullet model
REACH = 0.82  # shoulder to flange at full stretch (0.42 + 0.40) of the pybullet model


def _tool_quaternion(direction) -> tuple:
    """Tool frame whose z axis (the approach axis) points along ``-direction``."""
    d = -np.asarray(direction, float)
    d = d / (np.linalg.norm(d) or 1.0)
    z = d
    ref = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(ref, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.stack([x, y, z], axis=1)
    from scipy.spatial.transform import Rotation

    return tuple(Rotation.from_matrix(m).as_quat())


#: tool tilts tried in turn when the given approach direction has no solution, radians
TILTS = (0.0, 0.35, 0.6)


def _tilts(direction: np.ndarray, horizontal: np.ndarray):
    """The approach direction, then tilted away from the base by :data:`TILTS`: close to the
    base a tool pointing straight down folds joint 4 past its limit, a tilted one does not."""
    d = direction / (np.linalg.norm(direction) or 1.0)
    out = np.array([horizontal[0], horizontal[1], 0.0])
    n = np.linalg.norm(out)
    for a in TILTS:
        if a and n < 1e-6:
            break
        v = np.cos(a) * d + np.sin(a) * out / (n or 1.0)
        yield v / np.linalg.norm(v)


class KukaArm:
    """The LBR iiwa model in a pybullet client: forward and inverse kinematics with limits."""

    def __init__(self, client: int | None = None, base=(0.0, 0.0, 0.0)) -> None:
        import pybullet as p
        import pybullet_data

        self.p = p
        self.own = client is None
        self.cid = p.connect(p.DIRECT) if client is None else client
        path = pybullet_data.getDataPath() + "/kuka_iiwa/model.urdf"
        self.body = p.loadURDF(path, list(base), useFixedBase=True, physicsClientId=self.cid)
        self.joints = [j for j in range(p.getNumJoints(self.body, physicsClientId=self.cid))
                       if p.getJointInfo(self.body, j, physicsClientId=self.cid)[2] == p.JOINT_REVOLUTE]
        if len(self.joints) != DOF:
            raise RuntimeError(f"kuka_iiwa/model.urdf: expected {DOF} revolute joints")
        self.flange = self.joints[-1]
        self.base = np.asarray(base, float)
        self.set(HOME_Q)

    def close(self) -> None:
        if self.own:
            self.p.disconnect(self.cid)

    def set(self, q) -> None:
        """Put the arm at joint angles ``q`` (no dynamics: the arm is position controlled)."""
        for j, v in zip(self.joints, q):
            self.p.resetJointState(self.body, j, float(v), physicsClientId=self.cid)

    def flange_pose(self):
        s = self.p.getLinkState(self.body, self.flange, computeForwardKinematics=True,
                                physicsClientId=self.cid)
        return np.array(s[4]), np.array(s[5])

    def forward(self, q) -> np.ndarray:
        """TCP position (world frame) at joint angles ``q``; leaves the arm at ``q``."""
        self.set(q)
        pos, orn = self.flange_pose()
        rot = np.array(self.p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return pos + rot[:, 2] * TOOL_LENGTH

    def solve(self, target, direction=(0.0, 0.0, 1.0), *, seed=None, tol: float = 0.005,
              what: str = "target") -> np.ndarray:
        """Joint angles inside :data:`LIMITS` putting the TCP at ``target`` with the tool
        approaching along ``-direction`` (``direction`` is the free direction the hand comes
        from; +z: from above), tilted away from the base by up to 0.6 rad when the
        direction itself has no solution. Raises :class:`Unreachable` naming ``what`` and the reason."""
        target = np.asarray(target, float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"target: need three finite coordinates, got {target!r}")
        dist = float(np.linalg.norm(target + np.asarray(direction, float) * TOOL_LENGTH
                                    - self.base - SHOULDER))
        if dist > REACH:
            raise Unreachable(f"{what} at ({target[0]:.2f}, {target[1]:.2f}, {target[2]:.2f}) "
                              f"needs the flange {dist:.2f} m from the shoulder; the arm "
                              f"reaches {REACH:.2f} m")
        p = self.p
        lo, hi = list(LIMITS.lower), list(LIMITS.upper)
        ranges = list(LIMITS.upper - LIMITS.lower)
        seeds = [np.asarray(seed, float)] if seed is not None else []
        seeds += [HOME_Q, np.zeros(DOF), HOME_Q * [1, 1, 1, 0.6, 1, 0.6, 1]]
        best_q, best_err = None, np.inf
        for d in _tilts(np.asarray(direction, float), target - self.base):
            orn = _tool_quaternion(d)
            flange_target = target + d * TOOL_LENGTH
            for s in seeds:
                self.set(s)
                q = np.array(p.calculateInverseKinematics(
                    self.body, self.flange, list(flange_target), orn, lowerLimits=lo,
                    upperLimits=hi, jointRanges=ranges, restPoses=list(s), maxNumIterations=200,
                    residualThreshold=1e-5, physicsClientId=self.cid))[:DOF]
                q = np.clip(q, LIMITS.lower, LIMITS.upper)
                err = float(np.linalg.norm(self.forward(q) - target))
                if err < best_err:
                    best_q, best_err = q, err
                if err <= tol:
                    return q
        at = [i + 1 for i in range(DOF) if min(best_q[i] - LIMITS.lower[i], LIMITS.upper[i] - best_q[i]) < 0.02]
        lim = f"; joint {', '.join(map(str, at))} at its limit" if at else ""
        raise Unreachable(f"{what} at ({target[0]:.2f}, {target[1]:.2f}, {target[2]:.2f}): no "
                          f"joint solution within the limits (closest misses by "
                          f"{best_err * 1000:.0f} mm{lim})")
