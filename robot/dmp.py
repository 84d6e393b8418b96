"""Cartesian Dynamic Movement Primitives per goal category (thesis Sec. 3.2.5, layer 3).

The thesis's execution layer moves the hand along trajectory shapes learned from
demonstration and generalised to new start and goal poses. Here one Cartesian DMP
(``movement_primitives.dmp.CartesianDMP``: position and orientation, quaternion
integration) is learned per goal category from a **synthetic demonstration** generated in
:func:`demonstration`:

* ``pick_and_place`` - a minimum-jerk transfer with a lift arc of :data:`LIFT` m at mid-way;
* ``push`` - a minimum-jerk slide that stays at contact height;
* ``cut`` - a minimum-jerk stroke with a sawing motion of :data:`SAW` m across it (two
  strokes);
* ``pour`` - a transfer with a higher arc (:data:`POUR_LIFT` m) and the tool tilting by
  :data:`POUR_TILT` rad at mid-way and back.

:func:`rollout` runs a learned DMP from a new start to a new goal; the DMP's spring-damper
pulls it to the goal while its forcing term (the learned shape; ``movement_primitives``
does not scale it with the goal distance) reproduces the arc, the slide or the saw. The
simulated cell (:mod:`secplan.robot.sim`) turns rollouts into IK waypoints through
:class:`PathShaper`.
"""

from __future__ import annotations

import numpy as np

CATEGORIES = ("pick_and_place", "push", "cut", "pour")
LIFT = 0.06
POUR_LIFT = 0.10
SAW = 0.01
POUR_TILT = 0.6
EXECUTION_TIME = 1.0
DT = 0.01
N_WEIGHTS = 20
#: the demonstration, in the motion frame (see :func:`motion_frame`): from the origin to one
#: unit along x'' (the horizontal direction of travel, normalised), y and z metric
DEMO_START = np.zeros(3)
DEMO_GOAL = np.array([1.0, 0.0, 0.0])
DOWN = np.array([0.0, 1.0, 0.0, 0.0])  # (w, x, y, z): tool z axis pointing down


def _min_jerk(s: np.ndarray) -> np.ndarray:
    return 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5


def _check_category(category: str) -> None:
    if category not in CATEGORIES:
        raise ValueError(f"category: {category!r} is not one of {', '.join(CATEGORIES)}")


def demonstration(category: str, start=DEMO_START, goal=DEMO_GOAL, n: int = 101):
    """``(T, Y)``: times and poses (x, y, z, qw, qx, qy, qz) of a synthetic demonstration."""
    _check_category(category)
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    t = np.linspace(0.0, EXECUTION_TIME, n)
    s = _min_jerk(t / EXECUTION_TIME)
    pos = start + s[:, None] * (goal - start)
    bump = np.sin(np.pi * s)
    quat = np.tile(DOWN, (n, 1))
    if category == "pick_and_place":
        pos[:, 2] += LIFT * bump
    elif category == "cut":
        pos[:, 1] += SAW * np.sin(4 * np.pi * s)  # across the direction of travel
    elif category == "pour":
        pos[:, 2] += POUR_LIFT * bump
        angle = POUR_TILT * bump  # about the world x axis, applied to the down pose
        rot = np.stack([np.cos(angle / 2), np.sin(angle / 2), np.zeros(n), np.zeros(n)], axis=1)
        quat = np.array([_qmul(r, DOWN) for r in rot])
    return t, np.hstack([pos, quat])


def _qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def learn(category: str):
    """A Cartesian DMP imitating the category's demonstration."""
    from movement_primitives.dmp import CartesianDMP

    T, Y = demonstration(category)
    dmp = CartesianDMP(execution_time=EXECUTION_TIME, dt=DT, n_weights_per_dim=N_WEIGHTS)
    dmp.imitate(T, Y)
    return dmp


def motion_frame(start: np.ndarray, goal: np.ndarray) -> tuple[np.ndarray, float]:
    """Rotation (columns x', y', z' in world coordinates) and horizontal length of a motion.

    x' is the horizontal direction from start to goal (world x when the motion is vertical),
    z' is world up. The DMP runs in coordinates (x'/length, y', z'): the direction of travel
    normalised, so that one learned shape serves every distance and direction (the classic
    DMP amplitude scaling, done by the frame), heights and sideways offsets in metres, so that
    a lift stays a lift of :data:`LIFT` m and a saw stays :data:`SAW` m wide."""
    d = goal[:2] - start[:2]
    length = float(np.linalg.norm(d))
    x = np.array([d[0], d[1], 0.0]) / length if length > 1e-6 else np.array([1.0, 0.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    return np.stack([x, np.cross(z, x), z], axis=1), length


def rollout(dmp, start, goal) -> np.ndarray:
    """Positions (n x 3, world frame, metres) of ``dmp`` generalised from ``start`` to
    ``goal``. (The orientation part of the DMP runs too, from and to tool-down; the cells
    use positions only.)"""
    start, goal = np.asarray(start, float), np.asarray(goal, float)
    for name, v in (("start", start), ("goal", goal)):
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise ValueError(f"{name}: need three finite coordinates, got {v!r}")
    R, length = motion_frame(start, goal)
    scale = np.array([length if length > 1e-6 else 1.0, 1.0, 1.0])
    g = (R.T @ (goal - start)) / scale
    dmp.configure(start_y=np.r_[np.zeros(3), DOWN], goal_y=np.r_[g, DOWN])
    _T, Y = dmp.open_loop()
    local = np.asarray(Y)[:, :3] * scale
    if length <= 1e-6:
        local[:, 0] = 0.0  # a vertical motion has no direction of travel
    return start + local @ R.T


class PathShaper:
    """Learned DMPs per category (learned on first use) -> waypoints for the IK."""

    def __init__(self) -> None:
        self.dmps: dict[str, object] = {}

    def dmp(self, category: str):
        _check_category(category)
        if category not in self.dmps:
            self.dmps[category] = learn(category)
        return self.dmps[category]

    def path(self, category: str, start, goal, n: int = 8, tol: float = 0.005) -> np.ndarray:
        """``n`` positions along the category's DMP from ``start`` to ``goal``. The rollout's
        end must lie within ``tol`` of the goal (else ValueError); the last waypoint is then
        the goal itself, so that the IK targets the exact pose."""
        Y = rollout(self.dmp(category), start, goal)
        err = float(np.linalg.norm(Y[-1] - goal))
        if err > tol:
            raise ValueError(f"the {category} DMP ends {err * 1000:.1f} mm from its goal")
        idx = np.linspace(0, len(Y) - 1, n).round().astype(int)
        out = Y[idx].copy()
        out[0], out[-1] = start, goal
        return out
