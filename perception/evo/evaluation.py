"""Trajectory errors as in thesis Table 2.4, computed with the ``evo`` package.

* ``ape_rmse`` - absolute pose error, translation part, RMSE over all matched poses (Eq.
  2.16). No alignment by default: estimate and ground truth start from the same known pose,
  as in the thesis; ``align=True`` applies evo's SE(3) Umeyama alignment first.
* ``rpe_rmse`` - relative pose error, translation part, over pose pairs ``rpe_delta`` metres
  of travelled path apart (drift per distance); ``None`` when the path is shorter.
* ``final_displacement`` - distance between the last estimated and last true position.
* ``path_length`` - length of the ground-truth path (metres).

:func:`error_budget` splits an APE into its heading and its scale part (docs/evo.md, "the error budget"):
how large the APE would be with the heading error removed from every step, and how the
length of the estimated motion compares with the true one over short windows.

Poses are matched by time stamp (``max_dt`` seconds); a file with no matching stamps is an
:class:`~secplan.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from secplan.errors import InputError

from .dataset import read_tum
from .so3 import exp_so3, log_so3, matrix_to_quat

__all__ = ["error_budget", "evaluate", "evaluate_arrays"]


def _traj(t: np.ndarray, p: np.ndarray, R: np.ndarray):
    from evo.core.trajectory import PoseTrajectory3D

    q = matrix_to_quat(R)
    return PoseTrajectory3D(positions_xyz=p, orientations_quat_wxyz=q[:, [3, 0, 1, 2]], timestamps=t)


def evaluate_arrays(est: tuple, gt: tuple, *, rpe_delta: float = 1.0, align: bool = False, max_dt: float = 0.01) -> dict:
    """Metrics of an estimate ``(t, p, R)`` against ground truth ``(t, p, R)``."""
    from evo.core import filters, metrics, sync

    if not (rpe_delta > 0):
        raise InputError(f"rpe_delta: must be positive, got {rpe_delta}")
    te, pe, Re = est
    tg, pg, Rg = gt
    a = _traj(np.asarray(te, float), np.asarray(pe, float), np.asarray(Re, float))
    b = _traj(np.asarray(tg, float), np.asarray(pg, float), np.asarray(Rg, float))
    try:
        b, a = sync.associate_trajectories(b, a, max_diff=max_dt)
    except sync.SyncException as exc:
        raise InputError(f"trajectory: no time stamps match the ground truth within {max_dt} s ({exc})") from None
    if a.num_poses < 2:
        raise InputError("trajectory: fewer than two poses match the ground truth")
    if align:
        from evo.core.geometry import GeometryException

        try:
            a.align(b, correct_scale=False)
        except GeometryException as exc:
            raise InputError(f"align: cannot align these trajectories ({exc})") from None
    pair = (b, a)
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data(pair)
    length = float(b.path_length)
    out = {
        "ape_rmse": float(ape.get_statistic(metrics.StatisticsType.rmse)),
        "ape_max": float(ape.get_statistic(metrics.StatisticsType.max)),
        "final_displacement": float(np.linalg.norm(a.positions_xyz[-1] - b.positions_xyz[-1])),
        "path_length": length,
        "matched_poses": int(a.num_poses),
        "aligned": bool(align),
        "rpe_delta_m": float(rpe_delta),
    }
    if length > rpe_delta:
        rpe = metrics.RPE(metrics.PoseRelation.translation_part, delta=rpe_delta, delta_unit=metrics.Unit.meters, all_pairs=False)
        try:
            rpe.process_data(pair)
            out["rpe_rmse"] = float(rpe.get_statistic(metrics.StatisticsType.rmse))
        except (metrics.MetricsException, filters.FilterException):
            out["rpe_rmse"] = None  # evo finds no pose pairs rpe_delta apart
    else:
        out["rpe_rmse"] = None  # path shorter than one RPE step
    out["ape_percent_of_length"] = 100.0 * out["ape_rmse"] / length if length > 0 else None
    return out


def evaluate(estimate: str | Path, groundtruth: str | Path, **kw) -> dict:
    """Metrics of a TUM trajectory file against a TUM ground-truth file."""
    return evaluate_arrays(read_tum(estimate), read_tum(groundtruth), **kw)


def error_budget(est_p: np.ndarray, est_R: np.ndarray, gt_p: np.ndarray, gt_R: np.ndarray, *, window: int = 60, segments: int = 10) -> dict:
    """Where an APE comes from: heading against scale (frame-matched arrays, no alignment).

    * ``ape_rmse`` - the plain APE over the frames (no alignment, the same as Eq. 2.16).
    * ``ape_without_heading`` - APE of the estimate rebuilt step by step with each step
      turned back by that frame's heading error (the world-z part of ``R_est R_gt^T``):
      what would remain with a perfect compass. A pure heading drift gives 0.
    * ``heading_error_deg`` - the heading error at the last frame.
    * ``scale`` - least-squares scale of the estimate about the first position.
    * ``window_scale`` - for ``segments`` consecutive parts of the flight, the median ratio of
      estimated to true displacement over ``window`` frames: a vision-driven scale error shows
      the same profile under every IMU noise draw.

    Why: on the urban canyon the heading and the scale errors partly cancel, so the APE alone
    does not say which part a change improved.
    """
    est_p, gt_p = np.asarray(est_p, float), np.asarray(gt_p, float)
    est_R, gt_R = np.asarray(est_R, float), np.asarray(gt_R, float)
    n = len(gt_p)
    if est_p.shape != (n, 3) or gt_p.shape != (n, 3):
        raise InputError(f"error_budget: positions must both be (n, 3), got {est_p.shape} and {gt_p.shape}")
    if est_R.shape != (n, 3, 3) or gt_R.shape != (n, 3, 3):
        raise InputError(f"error_budget: rotations must both be (n, 3, 3), got {est_R.shape} and {gt_R.shape}")
    if not (isinstance(window, (int, np.integer)) and 1 <= window < n):
        raise InputError(f"error_budget: window must be an integer in [1, {n - 1}], got {window!r}")
    if not (isinstance(segments, (int, np.integer)) and segments >= 1):
        raise InputError(f"error_budget: segments must be a positive integer, got {segments!r}")
    ape = float(np.sqrt(np.mean(np.sum((est_p - gt_p) ** 2, axis=1))))
    heading = log_so3(np.einsum("nij,nkj->nik", est_R, gt_R))[:, 2]
    steps = np.diff(est_p, axis=0)
    back = exp_so3(np.column_stack([np.zeros((n - 1, 2)), -heading[:-1]]))
    rebuilt = gt_p[0] + np.vstack([np.zeros(3), np.cumsum(np.einsum("nij,nj->ni", back, steps), axis=0)])
    ape_nh = float(np.sqrt(np.mean(np.sum((rebuilt - gt_p) ** 2, axis=1))))
    de, dg = est_p - est_p[0], gt_p - gt_p[0]
    scale = float(np.sum(de * dg) / np.sum(dg * dg)) if np.any(dg) else float("nan")
    true_len = np.linalg.norm(gt_p[window:] - gt_p[:-window], axis=1)
    ratio = np.linalg.norm(est_p[window:] - est_p[:-window], axis=1) / np.where(true_len > 0, true_len, np.nan)
    parts = np.array_split(ratio, min(segments, len(ratio)))
    window_scale = [float(np.nanmedian(q)) if np.any(np.isfinite(q)) else float("nan") for q in parts]
    return {
        "ape_rmse": ape,
        "ape_without_heading": ape_nh,
        "heading_error_deg": float(np.degrees(heading[-1])),
        "scale": scale,
        "window_scale": window_scale,
    }
