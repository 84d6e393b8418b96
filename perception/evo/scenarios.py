"""Synthetic scenarios for EVO: ground-truth flights, worlds to render, IMU readings.

The thesis benchmarks EVO on a public synthetic "Urban Canyon" (400 m through an artificial
city) and an "Indoor" scene (a 3 m circle flown three times, 28 m), and then on six short
trajectories (Sec. 2.3.7): a 2 m line, a 1.5 m lift-off, two 2 m squares and two 2 m circles
(heading along the flight or fixed). None of the thesis data can be fetched here, so this
module builds look-alikes procedurally, with exact ground truth:

* a :class:`Trajectory` is a planar path (lines and arcs, rounded corners) flown at a
  constant speed, an altitude profile, a heading mode and a small roll/pitch wobble - so the
  motion is 6-DoF and the IMU sees real accelerations and turn rates;
* a :class:`World` is a set of axis-aligned textured boxes (buildings, or the inside of a
  room) over a ground plane, which :mod:`.synthetic` ray casts;
* :func:`synthesize_imu` differentiates the trajectory and adds white noise plus a bias
  (constant part and random walk) to accelerometer and gyroscope.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from secplan.errors import InputError

from .so3 import log_so3, rpy_to_matrix

GRAVITY = 9.81

__all__ = [
    "SCENARIOS",
    "ImuNoise",
    "Scenario",
    "Trajectory",
    "World",
    "make_scenario",
    "rounded_polyline",
    "synthesize_imu",
]


# -- planar paths ----------------------------------------------------------------------------
@dataclass(frozen=True)
class _Segment:
    kind: str  # "line" or "arc"
    start: np.ndarray  # line: start point; arc: centre
    vec: np.ndarray  # line: unit direction; arc: unused
    length: float
    radius: float = 0.0
    phi0: float = 0.0  # arc: start angle around the centre
    turn: float = 1.0  # arc: +1 counter-clockwise, -1 clockwise


def rounded_polyline(points, radius: float) -> list[_Segment]:
    """Lines through ``points`` with every inner corner replaced by an arc of ``radius``."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 2:
        raise InputError("path: need at least two 2-D points")
    segs: list[_Segment] = []
    cur = pts[0]
    for i in range(1, len(pts)):
        a, b = pts[i - 1], pts[i]
        d = b - a
        L = float(np.linalg.norm(d))
        if L <= 0:
            raise InputError(f"path: points {i - 1} and {i} coincide")
        u = d / L
        if i + 1 < len(pts):
            d2 = pts[i + 1] - b
            u2 = d2 / np.linalg.norm(d2)
            cross = u[0] * u2[1] - u[1] * u2[0]
            ang = float(np.arctan2(cross, np.dot(u, u2)))
            cut = radius * np.tan(abs(ang) / 2)
            end = b - u * cut
            segs.append(_Segment("line", cur.copy(), u, float(np.linalg.norm(end - cur))))
            if abs(ang) > 1e-9 and radius > 0:
                turn = np.sign(ang)
                normal = np.array([-u[1], u[0]]) * turn
                centre = end + normal * radius
                phi0 = float(np.arctan2(end[1] - centre[1], end[0] - centre[0]))
                segs.append(_Segment("arc", centre, u, radius * abs(ang), radius, phi0, turn))
            cur = b + u2 * cut
        else:
            segs.append(_Segment("line", cur.copy(), u, float(np.linalg.norm(b - cur))))
    return [s for s in segs if s.length > 1e-12]


def circle_path(centre, radius: float, turns: float, phi0: float = -np.pi / 2) -> list[_Segment]:
    """A counter-clockwise circle flown ``turns`` times, starting at angle ``phi0``."""
    return [_Segment("arc", np.asarray(centre, float), np.zeros(2), 2 * np.pi * radius * turns, radius, phi0, 1.0)]


def _eval_path(segs: list[_Segment], s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and unit tangents at arc lengths ``s``.

    Beyond the ends the first and last segments continue (a line goes on, an arc keeps
    turning), so finite differences at the start and the end of a flight stay exact.
    """
    lengths = np.array([g.length for g in segs])
    ends = np.cumsum(lengths)
    idx = np.minimum(np.searchsorted(ends, s, side="right"), len(segs) - 1)
    local = s - (ends - lengths)[idx]
    pos = np.zeros(s.shape + (2,))
    tan = np.zeros(s.shape + (2,))
    for k, g in enumerate(segs):
        m = idx == k
        if not np.any(m):
            continue
        t = local[m]
        if g.kind == "line":
            pos[m] = g.start + t[:, None] * g.vec
            tan[m] = g.vec
        else:
            phi = g.phi0 + g.turn * t / g.radius
            pos[m] = g.start + g.radius * np.stack([np.cos(phi), np.sin(phi)], -1)
            tan[m] = g.turn * np.stack([-np.sin(phi), np.cos(phi)], -1)
    return pos, tan


@dataclass
class Trajectory:
    """A ground-truth flight: ``pose(t)`` gives positions (n, 3) and rotations (n, 3, 3).

    ``heading``: ``"tangent"`` (pointing into the direction of flight) or a fixed yaw in
    radians. ``altitude(t)`` gives z; ``climb`` (m/s) is used when the path has no length
    (lift-off). ``wobble`` is the roll/pitch amplitude (rad) of a slow oscillation.
    """

    segments: list[_Segment] | None
    speed: float
    duration: float
    altitude: Callable[[np.ndarray], np.ndarray]
    heading: str | float = "tangent"
    wobble: float = 0.02
    origin_xy: tuple[float, float] = (0.0, 0.0)

    def pose(self, t) -> tuple[np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=np.float64))
        if self.segments:
            xy, tan = _eval_path(self.segments, self.speed * t)
        else:
            xy = np.broadcast_to(np.asarray(self.origin_xy, float), t.shape + (2,)).copy()
            tan = np.broadcast_to(np.array([1.0, 0.0]), t.shape + (2,)).copy()
        z = self.altitude(t)
        pos = np.concatenate([xy, z[:, None]], axis=1)
        yaw = np.arctan2(tan[:, 1], tan[:, 0]) if self.heading == "tangent" else np.full(t.shape, float(self.heading))
        if self.heading == "tangent":
            yaw = np.unwrap(yaw)
        roll = self.wobble * np.sin(2 * np.pi * 0.31 * t)
        pitch = self.wobble * np.sin(2 * np.pi * 0.23 * t + 1.0)
        return pos, rpy_to_matrix(roll, pitch, yaw)

    def length(self, rate: float = 200.0) -> float:
        """Flown path length in metres (3-D, sampled)."""
        t = np.linspace(0, self.duration, max(2, int(self.duration * rate)))
        p, _ = self.pose(t)
        return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


# -- worlds ----------------------------------------------------------------------------------
@dataclass
class World:
    """Axis-aligned boxes over a ground plane ``z = 0``, each with a texture seed.

    ``boxes`` is (K, 6): xmin, ymin, zmin, xmax, ymax, zmax. ``materials`` is (K, 3): kind
    (0 = facade with windows, 1 = plain textured wall), base brightness, seed. ``room`` (6,) is
    an optional box seen from the inside (walls, floor, ceiling).
    """

    boxes: np.ndarray
    materials: np.ndarray
    room: np.ndarray | None = None
    ground_seed: int = 7
    sky: float = 205.0


def urban_world(path: list[_Segment], half_width: float, rng: np.random.Generator) -> World:
    """Buildings lining both sides of every straight street of ``path``."""
    boxes, mats = [], []
    samples, _ = _eval_path(path, np.linspace(0, sum(g.length for g in path), 4000))
    for g in path:
        if g.kind != "line" or g.length < 4:
            continue
        u = g.vec
        n = np.array([-u[1], u[0]])
        for side in (-1.0, 1.0):
            s = -12.0
            while s < g.length + 12.0:
                length = rng.uniform(8.0, 22.0)
                depth = rng.uniform(8.0, 16.0)
                gap = rng.uniform(0.5, 4.0) if rng.random() < 0.7 else rng.uniform(6.0, 10.0)
                off = half_width + rng.uniform(0.0, 1.5)
                c0 = g.start + u * s + n * side * off
                c1 = c0 + u * length + n * side * depth
                lo = np.minimum(c0, c1)
                hi = np.maximum(c0, c1)
                # drop buildings that would stand in the street somewhere along the route
                dx = np.maximum(np.maximum(lo[0] - samples[:, 0], samples[:, 0] - hi[0]), 0)
                dy = np.maximum(np.maximum(lo[1] - samples[:, 1], samples[:, 1] - hi[1]), 0)
                if np.min(np.hypot(dx, dy)) > half_width - 0.5:
                    h = rng.uniform(9.0, 35.0)
                    boxes.append([lo[0], lo[1], 0.0, hi[0], hi[1], h])
                    mats.append([0.0 if rng.random() < 0.8 else 1.0, rng.uniform(90, 190), rng.integers(1, 2**30)])
                s += length + gap
    return World(np.asarray(boxes, float), np.asarray(mats, float), None, int(rng.integers(1, 2**30)))


def room_world(size=(10.0, 10.0, 3.2), centre=(0.0, 0.0), rng: np.random.Generator | None = None) -> World:
    """A furnished-looking room: textured walls, floor and ceiling, plus a few boxes."""
    rng = rng or np.random.default_rng(3)
    sx, sy, sz = size
    cx, cy = centre
    room = np.array([cx - sx / 2, cy - sy / 2, 0.0, cx + sx / 2, cy + sy / 2, sz])
    boxes, mats = [], []
    # cupboards and tables along the walls, away from the flight area in the middle
    for k in range(10):
        side = k % 4
        a = rng.uniform(-sx / 2 + 0.8, sx / 2 - 1.8)
        w, dpt, h = rng.uniform(0.6, 1.6), rng.uniform(0.4, 0.8), rng.uniform(0.5, 2.2)
        if side == 0:
            lo, hi = (cx + a, cy - sy / 2, 0), (cx + a + w, cy - sy / 2 + dpt, h)
        elif side == 1:
            lo, hi = (cx + a, cy + sy / 2 - dpt, 0), (cx + a + w, cy + sy / 2, h)
        elif side == 2:
            lo, hi = (cx - sx / 2, cy + a, 0), (cx - sx / 2 + dpt, cy + a + w, h)
        else:
            lo, hi = (cx + sx / 2 - dpt, cy + a, 0), (cx + sx / 2, cy + a + w, h)
        boxes.append([*lo, *hi])
        mats.append([1.0, rng.uniform(60, 200), rng.integers(1, 2**30)])
    return World(np.asarray(boxes, float), np.asarray(mats, float), room, int(rng.integers(1, 2**30)), sky=0.0)


# -- scenarios -------------------------------------------------------------------------------
@dataclass
class Scenario:
    """A named flight through a world, with its camera/IMU rates."""

    name: str
    trajectory: Trajectory
    world: World
    fps: float = 30.0
    imu_rate: float = 200.0
    description: str = ""

    @property
    def n_frames(self) -> int:
        return int(np.floor(self.trajectory.duration * self.fps)) + 1

    def frame_times(self) -> np.ndarray:
        return np.arange(self.n_frames) / self.fps


def _const(z: float) -> Callable[[np.ndarray], np.ndarray]:
    return lambda t: np.full(np.shape(t), z) + 0.05 * np.sin(2 * np.pi * 0.17 * np.asarray(t))


def _urban(speed: float, seed: int) -> Scenario:
    rng = np.random.default_rng(seed)
    corners = [(0, 0), (110, 0), (110, 70), (30, 70), (30, 130), (115, 130)]
    half_width = 8.0
    path = rounded_polyline(corners, radius=7.0)
    length = sum(g.length for g in path)
    traj = Trajectory(
        path,
        speed,
        length / speed,
        lambda t: 4.0 + 1.0 * np.sin(2 * np.pi * np.asarray(t) / 40.0),
        "tangent",
        wobble=0.03,
    )
    return Scenario("urban", traj, urban_world(path, half_width, rng), description="urban canyon, ~400 m with five turns")


def _indoor(speed: float, seed: int) -> Scenario:
    path = circle_path((0.0, 1.5), 1.5, 3.0)
    length = sum(g.length for g in path)
    traj = Trajectory(path, speed, length / speed, _const(1.3), "tangent", wobble=0.02)
    return Scenario("indoor", traj, room_world(rng=np.random.default_rng(seed)), description="3 m circle flown three times (28 m)")


def _short(kind: str, seed: int) -> Scenario:
    world = room_world(rng=np.random.default_rng(seed))
    v = 0.5
    if kind == "line":
        path = rounded_polyline([(-1.0, 0.0), (1.0, 0.0)], 0.0)
        traj = Trajectory(path, v, 2.0 / v, _const(1.2), "tangent")
    elif kind == "liftoff":
        traj = Trajectory(None, 0.0, 1.5 / 0.4, lambda t: 0.3 + 0.4 * np.asarray(t), 0.0, origin_xy=(0.0, 0.0))
    elif kind in ("square", "square_fixed"):
        pts = [(-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1), (1, -1)]
        path = rounded_polyline(pts, 0.25)
        length = 8.0 - 4 * (2 * 0.25 - np.pi * 0.25 / 2)
        path = _trim(path, length)
        traj = Trajectory(path, v, length / v, _const(1.2), "tangent" if kind == "square" else 0.0)
    elif kind in ("circle", "circle_fixed"):
        path = circle_path((0.0, 0.0), 1.0, 1.0)
        traj = Trajectory(path, v, 2 * np.pi / v, _const(1.2), "tangent" if kind == "circle" else 0.0)
    else:  # pragma: no cover - guarded by SCENARIOS
        raise InputError(f"scenario: unknown short trajectory {kind!r}")
    return Scenario(kind, traj, world, description=f"short trajectory '{kind}' (thesis Sec. 2.3.7)")


def _trim(path: list[_Segment], length: float) -> list[_Segment]:
    out, total = [], 0.0
    for g in path:
        if total + g.length >= length:
            rest = length - total
            out.append(_Segment(g.kind, g.start, g.vec, rest, g.radius, g.phi0, g.turn))
            break
        out.append(g)
        total += g.length
    return out


SCENARIOS: dict[str, str] = {
    "urban": "urban canyon: ~400 m between building facades with five turns",
    "indoor": "indoor room: a 3 m circle flown three times",
    "line": "2 m straight line in the x-y plane",
    "liftoff": "1.5 m straight up (lift-off)",
    "square": "2 m square, heading along the flight",
    "square_fixed": "2 m square, constant heading",
    "circle": "2 m circle, heading along the flight",
    "circle_fixed": "2 m circle, constant heading",
}


def make_scenario(name: str, *, speed: float | None = None, seed: int = 1, duration: float | None = None) -> Scenario:
    """Build scenario ``name`` (see :data:`SCENARIOS`); ``duration`` cuts it short (tests)."""
    from secplan.errors import suggest

    if name not in SCENARIOS:
        raise InputError(f"scenario: unknown scenario {name!r}{suggest(name, SCENARIOS)}; choose from {', '.join(SCENARIOS)}")
    if speed is not None and not (np.isfinite(speed) and speed > 0):
        raise InputError(f"speed: must be a positive number, got {speed}")
    if name == "urban":
        sc = _urban(speed or 8.0, seed)
    elif name == "indoor":
        sc = _indoor(speed or 1.0, seed)
    else:
        sc = _short(name, seed)
    if duration is not None:
        if not (duration > 0):
            raise InputError(f"duration: must be positive, got {duration}")
        sc.trajectory.duration = min(sc.trajectory.duration, float(duration))
    return sc


# -- IMU -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ImuNoise:
    """Noise model: white-noise densities, constant bias magnitude and bias random walk."""

    accel_noise: float = 0.01  # m/s^2/sqrt(Hz)
    gyro_noise: float = 5e-4  # rad/s/sqrt(Hz)
    accel_bias: float = 0.05  # m/s^2, constant part (random direction)
    gyro_bias: float = 0.003  # rad/s, constant part (random direction)
    accel_walk: float = 2e-4  # m/s^3/sqrt(Hz)
    gyro_walk: float = 2e-5  # rad/s^2/sqrt(Hz)


def true_motion(traj: Trajectory, t: np.ndarray, h: float = 1e-3) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities, specific forces (body) and body turn rates at times ``t``."""
    t = np.asarray(t, dtype=np.float64)
    p0, R0 = traj.pose(t)
    pm, Rm = traj.pose(t - h)
    pp, Rp = traj.pose(t + h)
    vel = (pp - pm) / (2 * h)
    acc = (pp - 2 * p0 + pm) / (h * h)
    f_world = acc + np.array([0.0, 0.0, GRAVITY])
    f_body = np.einsum("nji,nj->ni", R0, f_world)
    omega = log_so3(np.einsum("nji,njk->nik", Rm, Rp)) / (2 * h)
    return p0, vel, f_body, omega


def synthesize_imu(traj: Trajectory, rate: float, noise: ImuNoise | None, seed: int = 0) -> dict[str, np.ndarray]:
    """IMU readings at ``rate`` Hz: ``t``, ``acc`` (n, 3) and ``gyro`` (n, 3), plus biases."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, traj.duration + 1e-9, 1.0 / rate)
    _, _, f, w = true_motion(traj, t)
    ba = np.zeros((len(t), 3))
    bg = np.zeros((len(t), 3))
    if noise is not None:
        dt = 1.0 / rate

        def unit() -> np.ndarray:
            v = rng.normal(size=3)
            return v / np.linalg.norm(v)

        ba = noise.accel_bias * unit() + np.cumsum(rng.normal(size=(len(t), 3)) * noise.accel_walk * np.sqrt(dt), axis=0)
        bg = noise.gyro_bias * unit() + np.cumsum(rng.normal(size=(len(t), 3)) * noise.gyro_walk * np.sqrt(dt), axis=0)
        f = f + ba + rng.normal(size=f.shape) * noise.accel_noise * np.sqrt(rate)
        w = w + bg + rng.normal(size=w.shape) * noise.gyro_noise * np.sqrt(rate)
    return {"t": t, "acc": f, "gyro": w, "acc_bias": ba, "gyro_bias": bg}
