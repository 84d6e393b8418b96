"""Trajectory errors as in thesis Table 2.4, computed with the ``evo`` package.

* ``ape_rmse`` - absolute pose error, translation part, RMSE over all matched poses (Eq.
  2.16). No alignment by default: estimate and ground truth start from the same known pose,
  as in the thesis; ``align=True`` applies evo's SE(3) Umeyama alignment first.
* ``rpe_rmse`` - relative pose error, translation part, over pose pairs ``rpe_delta`` metres
  of travelled path apart (drift per distance); ``None`` when the path is shorter.
* ``final_displacement`` - distance between the last estimated and last true position.
* ``path_length`` - length of the ground-truth path (metres).

Poses are matched by time stamp (``max_dt`` seconds); a file with no matching stamps is an
:class:`~secplan.errors.InputError`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from secplan.errors import InputError

from .evo_dataset import read_tum
from .evo_so3 import matrix_to_quat

__all__ = ["evaluate", "evaluate_arrays"]


def _traj(t: np.ndarray, p: np.ndarray, R: np.ndarray):
    from evo.core.trajectory import PoseTrajectory3D

    q = matrix_to_quat(R)
    return PoseTrajectory3D(positions_xyz=p, orientations_quat_wxyz=q[:, [3, 0, 1, 2]], timestamps=t)


def evaluate_arrays(est: tuple, gt: tuple, *, rpe_delta: float = 1.0, align: bool = False, max_dt: float = 0.01) -> dict:
    """Metrics of an estimate ``(t, p, R)`` against ground truth ``(t, p, R)``."""
    from evo.core import filters, metrics, sync

    if not (rpe_delta > 0):
        raise InputError(f"--rpe-delta: must be positive, got {rpe_delta}")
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
            raise InputError(f"--align: cannot align these trajectories ({exc})") from None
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
