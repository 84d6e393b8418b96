"""The full EVO pipeline of Fig. 2.7 over a data set folder: odometry, EKF, point cloud.

:func:`run_evo` reads the frames of a :class:`~secplan.perception.evo.dataset.Dataset`,
predicts every pose with the IMU (EKF propagation), lets the visual odometry refine it,
fuses both and feeds the fused pose back to the depth filter - with the heading the vision
measured (``map_heading="visual"``, the default; docs/evo.md, session 4): a map built with the
fused heading inherits the gyro's bias, and the visual rotation measured against it can then
never show the filter that bias. Roll and pitch, which gravity shows the filter, and the
position (the IMU's scale) stay the fused ones. Frames that cannot be used
(missing or unreadable images, too few features) are *flagged*, not fatal: the IMU
prediction carries the pose, and :class:`RunResult` lists them with the reason.
Without an IMU (``use_imu=False``) a constant-velocity model predicts the pose, started from
the data set's initial velocity, which also fixes the monocular scale.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from secplan.errors import InputError

from .dataset import Dataset, iter_frames
from .ekf import EkfNoise, ImuClock, ImuEkf
from .odometry import STAGES, EmbeddedVisualOdometry, EvoConfig
from .so3 import exp_so3, log_so3, matrix_to_quat, with_heading_of

__all__ = ["MAP_HEADINGS", "RunResult", "run_evo", "run_frames", "tum_text"]

MAP_HEADINGS = ("visual", "fused")  # whose heading the map is triangulated with (EVO+IMU)


@dataclass
class RunResult:
    """Poses per frame, flags and timings of one run."""

    times: np.ndarray
    positions: np.ndarray
    rotations: np.ndarray
    degraded: list[tuple[int, str]]
    timings: dict[str, np.ndarray]
    cloud: np.ndarray
    used_points: np.ndarray
    extra: dict = field(default_factory=dict)

    @property
    def fps(self) -> float:
        """Frames per second of the odometry alone (sum of the four stages)."""
        total = np.sum([v for v in self.timings.values()], axis=0)
        return float(1.0 / np.mean(total)) if len(total) else 0.0


def tum_text(times: np.ndarray, positions: np.ndarray, rotations: np.ndarray) -> str:
    """TUM trajectory lines ``t x y z qx qy qz qw``."""
    q = matrix_to_quat(rotations)
    rows = np.column_stack([times, positions, q])
    return "# t x y z qx qy qz qw\n" + "".join(" ".join(f"{x:.9f}" for x in r) + "\n" for r in rows)


def run_evo(ds: Dataset, *, use_imu: bool = True, config: EvoConfig | None = None, noise: EkfNoise | None = None, progress: bool = False, preprocess=None, map_heading: str = "visual") -> RunResult:
    """Run EVO (+ EKF when ``use_imu``) over the data set; see the module docstring."""
    frames = iter_frames(ds)
    return run_frames(ds, frames, len(ds.frame_times), use_imu=use_imu, config=config, noise=noise, progress=progress, preprocess=preprocess, map_heading=map_heading)


def run_frames(ds: Dataset, frames, n_frames: int, *, use_imu: bool = True, config: EvoConfig | None = None, noise: EkfNoise | None = None, progress: bool = False, preprocess=None, map_heading: str = "visual") -> RunResult:
    """Like :func:`run_evo` over any iterable of ``(k, t, image or None, problem)``."""
    from secplan.progress import counter

    if map_heading not in MAP_HEADINGS:
        raise InputError(f"map_heading: expected one of {', '.join(MAP_HEADINGS)}, got {map_heading!r}")

    if use_imu and ds.imu is None:
        raise InputError(f"{ds.root / 'imu.txt'}: needed for EVO+IMU (or run without the IMU)")
    vo = EmbeddedVisualOdometry(ds.camera, config)
    R, c = ds.initial_rotation.copy(), ds.initial_position.copy()
    vo.reset(R, c)
    ekf = clock = None
    if use_imu:
        ekf = ImuEkf(R, c, ds.initial_velocity, noise)
        clock = ImuClock(ds.imu["t"], ds.imu["acc"], ds.imu["gyro"])
    vel = ds.initial_velocity.copy()
    omega = np.zeros(3)  # body turn rate of the constant-velocity model
    times, pos, rot, used = [], [], [], []
    timings = {s: [] for s in STAGES}
    degraded: list[tuple[int, str]] = []
    cloud: dict[int, np.ndarray] = {}
    initialised = False
    t_prev = None
    window = ekf.noise.rel_window if ekf is not None else 0
    anchor_k = 0
    with counter("EVO", n_frames, enabled=progress) as advance:
        for k, t, img, problem in frames:
            dt = 0.0 if t_prev is None else t - t_prev
            if ekf is not None:
                clock.advance(ekf, t)
                prior = (ekf.R.copy(), ekf.p.copy())
            else:
                prior = (R @ exp_so3(omega * dt), c + vel * dt)
            if img is None:
                R, c = prior
                degraded.append((k, problem))
                for s in STAGES:
                    timings[s].append(0.0)
                used.append(0)
            else:
                if preprocess is not None:
                    img = preprocess(img)

                def fuse(res, k=k, anchor_k=anchor_k):
                    if ekf is None or res.degraded:
                        return res.rotation, res.position
                    if window and ekf.R_anchor is not None and k - anchor_k >= window:
                        rel = vo.anchor_rotation(res.rotation)
                        if rel is not None:
                            ekf.update_relative_rotation(rel[0], rel[1] + res.covariance[:3, :3])
                    ekf.update_pose(res.rotation, res.position, res.covariance)
                    if map_heading == "visual":
                        return with_heading_of(res.rotation, ekf.R), ekf.p
                    return ekf.R, ekf.p

                res = vo.step(img, prior, fuse)
                if window and not res.degraded and (ekf.R_anchor is None or k - anchor_k >= window):
                    vo.mark_anchor(res.rotation, res.position)
                    ekf.clone_anchor()
                    anchor_k = k
                if res.degraded:
                    if initialised:
                        degraded.append((k, res.reason))
                else:
                    initialised = True
                if ekf is None and dt > 0 and not res.degraded:
                    vel = (vo.c - c) / dt
                    omega = log_so3(R.T @ vo.R) / dt
                # the output is the filter's pose (the map may hold the visual heading)
                R, c = (ekf.R.copy(), ekf.p.copy()) if ekf is not None else (vo.R.copy(), vo.c.copy())
                for s in STAGES:
                    timings[s].append(res.timings[s])
                used.append(res.inliers)
                ok = np.flatnonzero(vo.point_ok)
                for i, X in zip(vo.ids[ok].tolist(), vo.points[ok]):
                    cloud[i] = X
            times.append(t)
            pos.append(c.copy())
            rot.append(R.copy())
            t_prev = t
            advance()
    pts = np.array(list(cloud.values())) if cloud else np.zeros((0, 3))
    return RunResult(
        np.asarray(times),
        np.asarray(pos),
        np.asarray(rot),
        degraded,
        {s: np.asarray(v) for s, v in timings.items()},
        pts,
        np.asarray(used),
    )


def write_ply(path: str | Path, points: np.ndarray) -> None:
    """The map cloud as an ASCII PLY file (4 decimals), written atomically.

    The writer is :func:`secplan.geometry.pointcloud_io.write_ply`, the one owner of PLY output.
    """
    from secplan.geometry.pointcloud_io import write_ply as _write_ply

    _write_ply(path, points, encoding="ascii", decimals=4)
