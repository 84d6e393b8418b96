"""Rotation helpers shared by the EVO modules: thin, vectorised wrappers of scipy's ``Rotation``.

:class:`scipy.spatial.transform.Rotation` does the maths (exp/log maps, quaternions, Euler
angles); these functions only keep the array shapes the EVO code passes around: any number of
leading axes, ``(..., 3)`` vectors, ``(..., 4)`` quaternions, ``(..., 3, 3)`` matrices.
Quaternions are ``(x, y, z, w)`` as in the TUM trajectory format (scipy's scalar-last order);
rotation matrices map body (robot) coordinates to world coordinates.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["exp_so3", "log_so3", "matrix_to_quat", "quat_to_matrix", "rpy_to_matrix", "skew", "with_heading_of"]


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrices ``[v]x`` of shape (..., 3, 3)."""
    v = np.asarray(v, dtype=np.float64)
    z = np.zeros(v.shape[:-1])
    return np.stack(
        [
            np.stack([z, -v[..., 2], v[..., 1]], -1),
            np.stack([v[..., 2], z, -v[..., 0]], -1),
            np.stack([-v[..., 1], v[..., 0], z], -1),
        ],
        -2,
    )


def _apply(make, convert, a: np.ndarray, core: int, out_shape: tuple[int, ...]) -> np.ndarray:
    """``convert(make(rows))`` with the leading axes of ``a`` (all but its last ``core``) flattened.

    Rows holding NaN or inf give NaN (scipy would refuse them), as the pose of a diverged step.
    """
    lead = a.shape[: a.ndim - core]
    rows = a.reshape((-1,) + a.shape[a.ndim - core:])
    out = np.full((rows.shape[0],) + out_shape, np.nan)
    finite = np.isfinite(rows).all(axis=tuple(range(1, rows.ndim)))
    if finite.any():
        out[finite] = convert(make(rows[finite])).reshape((-1,) + out_shape)
    return out.reshape(lead + out_shape)


def exp_so3(w: np.ndarray) -> np.ndarray:
    """Rotation matrices of rotation vectors, shape (..., 3) -> (..., 3, 3)."""
    w = np.asarray(w, dtype=np.float64)
    return _apply(Rotation.from_rotvec, Rotation.as_matrix, w, 1, (3, 3))


def log_so3(R: np.ndarray) -> np.ndarray:
    """Rotation vectors of rotation matrices (inverse of :func:`exp_so3`), angles in [0, pi]."""
    R = np.asarray(R, dtype=np.float64)
    return _apply(Rotation.from_matrix, Rotation.as_rotvec, R, 2, (3,))


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w) with w >= 0 of rotation matrices."""
    R = np.asarray(R, dtype=np.float64)
    q = _apply(Rotation.from_matrix, Rotation.as_quat, R, 2, (4,))
    return np.where(q[..., 3:] < 0.0, -q, q)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices of quaternions (x, y, z, w); normalises first."""
    q = np.asarray(q, dtype=np.float64)
    return _apply(Rotation.from_quat, Rotation.as_matrix, q, 1, (3, 3))


def rpy_to_matrix(roll, pitch, yaw) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` for arrays of angles (radians)."""
    angles = np.stack(np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (yaw, pitch, roll))), -1)
    return _apply(lambda a: Rotation.from_euler("ZYX", a), Rotation.as_matrix, angles, 1, (3, 3))


def with_heading_of(R_heading: np.ndarray, R_tilt: np.ndarray) -> np.ndarray:
    """``R_tilt`` turned about the world z axis to the heading of ``R_heading``.

    Returns ``Rz(psi) R_tilt`` where ``psi`` is the turn about world z that best takes
    ``R_tilt`` to ``R_heading`` (exact when they differ only by such a turn). Roll and pitch -
    the body's view of gravity, ``R^T e_z`` - stay those of ``R_tilt``.
    """
    D = np.asarray(R_heading, float) @ np.asarray(R_tilt, float).T
    psi = np.arctan2(D[1, 0] - D[0, 1], D[0, 0] + D[1, 1])
    return Rotation.from_rotvec([0.0, 0.0, psi]).as_matrix() @ np.asarray(R_tilt, float)
