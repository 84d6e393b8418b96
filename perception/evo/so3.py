"""Small rotation helpers shared by the EVO modules (numpy only, vectorised).

Quaternions are ``(x, y, z, w)`` as in the TUM trajectory format; rotation matrices map
body (robot) coordinates to world coordinates.
"""

from __future__ import annotations

import numpy as np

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


def exp_so3(w: np.ndarray) -> np.ndarray:
    """Rotation matrices of rotation vectors (Rodrigues), shape (..., 3) -> (..., 3, 3)."""
    w = np.asarray(w, dtype=np.float64)
    th = np.linalg.norm(w, axis=-1)[..., None, None]
    K = skew(w)
    small = th < 1e-8
    ths = np.where(small, 1.0, th)
    A = np.where(small, 1.0 - th**2 / 6.0, np.sin(ths) / ths)
    B = np.where(small, 0.5 - th**2 / 24.0, (1.0 - np.cos(ths)) / ths**2)
    return np.eye(3) + A * K + B * (K @ K)


def log_so3(R: np.ndarray) -> np.ndarray:
    """Rotation vectors of rotation matrices (inverse of :func:`exp_so3`)."""
    R = np.asarray(R, dtype=np.float64)
    q = matrix_to_quat(R)
    v = q[..., :3]
    s = np.linalg.norm(v, axis=-1)
    ang = 2.0 * np.arctan2(s, q[..., 3])
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s > 1e-12, ang / s, 2.0)
    return v * f[..., None]


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w) with w >= 0 of rotation matrices."""
    R = np.asarray(R, dtype=np.float64)
    m00, m11, m22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    qw = np.sqrt(np.maximum(0.0, 1 + m00 + m11 + m22)) / 2
    qx = np.sqrt(np.maximum(0.0, 1 + m00 - m11 - m22)) / 2
    qy = np.sqrt(np.maximum(0.0, 1 - m00 + m11 - m22)) / 2
    qz = np.sqrt(np.maximum(0.0, 1 - m00 - m11 + m22)) / 2
    qx = np.copysign(qx, R[..., 2, 1] - R[..., 1, 2])
    qy = np.copysign(qy, R[..., 0, 2] - R[..., 2, 0])
    qz = np.copysign(qz, R[..., 1, 0] - R[..., 0, 1])
    q = np.stack([qx, qy, qz, qw], -1)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrices of quaternions (x, y, z, w); normalises first."""
    q = np.asarray(q, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def rpy_to_matrix(roll, pitch, yaw) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` for arrays of angles (radians)."""
    r, p, y = (np.asarray(a, dtype=np.float64) for a in (roll, pitch, yaw))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.stack(
        [
            np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], -1),
            np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], -1),
            np.stack([-sp, cp * sr, cp * cr], -1),
        ],
        -2,
    )


def with_heading_of(R_heading: np.ndarray, R_tilt: np.ndarray) -> np.ndarray:
    """``R_tilt`` turned about the world z axis to the heading of ``R_heading``.

    Returns ``Rz(psi) R_tilt`` where ``psi`` is the turn about world z that best takes
    ``R_tilt`` to ``R_heading`` (exact when they differ only by such a turn). Roll and pitch -
    the body's view of gravity, ``R^T e_z`` - stay those of ``R_tilt``.
    """
    D = np.asarray(R_heading, float) @ np.asarray(R_tilt, float).T
    psi = np.arctan2(D[1, 0] - D[0, 1], D[0, 0] + D[1, 1])
    return rpy_to_matrix(0.0, 0.0, psi) @ np.asarray(R_tilt, float)
