"""Extended Kalman filter fusing the 6-DoF visual pose with a 6-DoF IMU (Fig. 2.7 d).

Error-state EKF over position ``p``, velocity ``v``, orientation ``R`` (body to world) and
the accelerometer and gyroscope biases ``ba``, ``bg``; the error state is
``(dp, dv, dtheta, dba, dbg)`` (15), with the orientation error a right perturbation
``R = R_hat exp(dtheta)`` - the same convention as the odometry's covariance.

* :meth:`ImuEkf.propagate` integrates one IMU sample (specific force ``f`` and turn rate
  ``w`` in the body frame): ``a = R (f - ba) + g``, ``R <- R exp((w - bg) dt)``.
* :meth:`ImuEkf.update_pose` fuses a visual pose ``(R_vo, c_vo)`` with its 6x6 covariance
  over ``(dtheta, dp)`` from the least-squares solution. That covariance ignores the map's
  own (slowly drifting) error, so the rotation gets a floor of ``vo_floor_rot`` = 10 mrad: the
  gyro leads on short time scales, vision pins its bias (docs/evo.md has the measurements).
* :meth:`ImuEkf.clone_anchor` / :meth:`ImuEkf.update_relative_rotation` (optional,
  ``EkfNoise.rel_window`` > 0): stochastic cloning of the orientation at an anchor frame and a
  relative visual heading from the anchor to now, solved against one map so that the map's
  common drift cancels (the thesis' inverse estimation over the last L frames). Off by
  default: on the tuning world it helped one IMU noise draw of three (docs/evo.md).

Without updates the same propagation is IMU-only dead reckoning (a benchmark peer).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .so3 import exp_so3, log_so3, skew

__all__ = ["EkfNoise", "ImuClock", "ImuEkf", "dead_reckoning"]

G = np.array([0.0, 0.0, -9.81])


@dataclass(frozen=True)
class EkfNoise:
    """Process noise densities the filter assumes (continuous time)."""

    # the IMU's own noise figures (scenarios.ImuNoise, what a data sheet gives)
    accel: float = 0.01  # m/s^2/sqrt(Hz)
    gyro: float = 5e-4  # rad/s/sqrt(Hz)
    accel_walk: float = 2e-4  # m/s^3/sqrt(Hz)
    gyro_walk: float = 2e-5  # rad/s^2/sqrt(Hz)
    vo_inflation: float = 4.0  # the LS covariance ignores map errors; inflate it
    vo_floor_pos: float = 1e-3  # m, minimal position std of a visual pose
    vo_floor_rot: float = 1e-2  # rad: visual rotation is only as good as the drifting map (docs/evo.md)
    rel_window: int = 0  # frames between anchors of the relative visual rotation (0: off)
    rel_floor_rot: float = 0.0  # rad, minimal std of a relative visual rotation
    rel_yaw_only: bool = True


class ImuEkf:
    """The filter state and its covariance."""

    def __init__(self, R0: np.ndarray, p0: np.ndarray, v0: np.ndarray, noise: EkfNoise | None = None) -> None:
        self.R = np.asarray(R0, float).copy()
        self.p = np.asarray(p0, float).copy()
        self.v = np.asarray(v0, float).copy()
        self.ba = np.zeros(3)
        self.bg = np.zeros(3)
        self.noise = noise or EkfNoise()
        # 15 error states plus a clone of the orientation error at the window's anchor frame
        self.P = np.zeros((18, 18))
        self.P[:15, :15] = np.diag([1e-6] * 3 + [1e-4] * 3 + [1e-6] * 3 + [0.1**2] * 3 + [0.01**2] * 3)
        self.R_anchor: np.ndarray | None = None
        self.last_nis = 0.0

    def propagate(self, f: np.ndarray, w: np.ndarray, dt: float) -> None:
        """One IMU step of length ``dt`` seconds."""
        fb = np.asarray(f, float) - self.ba
        wb = np.asarray(w, float) - self.bg
        Rm = self.R
        a = Rm @ fb + G
        self.p = self.p + self.v * dt + 0.5 * a * dt * dt
        self.v = self.v + a * dt
        self.R = Rm @ exp_so3(wb * dt)
        F = np.eye(18)
        F[0:3, 3:6] = np.eye(3) * dt
        F[3:6, 6:9] = -Rm @ skew(fb) * dt
        F[3:6, 9:12] = -Rm * dt
        F[6:9, 6:9] = exp_so3(-wb * dt)
        F[6:9, 12:15] = -np.eye(3) * dt
        n = self.noise
        Q = np.zeros(18)
        Q[3:6] = n.accel**2 * dt
        Q[6:9] = n.gyro**2 * dt
        Q[9:12] = n.accel_walk**2 * dt
        Q[12:15] = n.gyro_walk**2 * dt
        self.P = F @ self.P @ F.T + np.diag(Q)

    def update_pose(self, R_vo: np.ndarray, c_vo: np.ndarray, cov: np.ndarray) -> float:
        """Fuse a visual pose; returns the normalised innovation squared (consistency)."""
        n = self.noise
        V = np.asarray(cov, float) * n.vo_inflation
        V = V + np.diag([n.vo_floor_rot**2] * 3 + [n.vo_floor_pos**2] * 3)
        r = np.concatenate([log_so3(self.R.T @ np.asarray(R_vo, float)), np.asarray(c_vo, float) - self.p])
        H = np.zeros((6, 18))
        H[0:3, 6:9] = np.eye(3)
        H[3:6, 0:3] = np.eye(3)
        return self._update(r, H, V)

    def clone_anchor(self) -> None:
        """Stochastic cloning: keep the current orientation (and its error) as the anchor."""
        self.R_anchor = self.R.copy()
        self.P[15:18, :] = self.P[6:9, :]
        self.P[:, 15:18] = self.P[:, 6:9]
        self.P[15:18, 15:18] = self.P[6:9, 6:9]

    def update_relative_rotation(self, dR: np.ndarray, cov: np.ndarray) -> float:
        """Fuse a visual rotation from the anchor frame to now (``R_anchor^T R``).

        The visual rotation is solved against one map for both frames, so the map's own slow
        drift cancels; what remains is the measurement noise ``cov`` (3x3, inflated like the
        absolute pose). This is what makes the gyro bias observable without following the map.
        """
        if self.R_anchor is None:
            raise ValueError("update_relative_rotation: no anchor cloned")
        n = self.noise
        V = np.asarray(cov, float) * n.vo_inflation + np.eye(3) * n.rel_floor_rot**2
        pred = self.R_anchor.T @ self.R
        r = log_so3(pred.T @ np.asarray(dR, float))
        H = np.zeros((3, 18))
        H[:, 6:9] = np.eye(3)
        H[:, 15:18] = -pred.T
        if n.rel_yaw_only:
            # only the heading: roll and pitch are seen by the accelerometer (gravity), and the
            # visual roll/pitch over a window are biased by the translation they trade with
            ez = self.R.T[:, 2:3].T  # world z in the body frame, as a row
            r, H, V = ez @ r, ez @ H, ez @ V @ ez.T
        return self._update(r, H, V)

    def _update(self, r: np.ndarray, H: np.ndarray, V: np.ndarray) -> float:
        S = H @ self.P @ H.T + V
        K = np.linalg.solve(S, H @ self.P).T
        dx = K @ r
        self.p = self.p + dx[0:3]
        self.v = self.v + dx[3:6]
        self.R = self.R @ exp_so3(dx[6:9])
        self.ba = self.ba + dx[9:12]
        self.bg = self.bg + dx[12:15]
        if self.R_anchor is not None:
            self.R_anchor = self.R_anchor @ exp_so3(dx[15:18])
        IKH = np.eye(18) - K @ H
        self.P = IKH @ self.P @ IKH.T + K @ V @ K.T
        self.last_nis = float(r @ np.linalg.solve(S, r))
        return self.last_nis


class ImuClock:
    """Feeds IMU samples to a filter up to a requested time.

    Between samples j and j+1 the reading is taken as their mean (midpoint rule), which
    halves the integration error of holding sample j, at no cost.
    """

    def __init__(self, t: np.ndarray, acc: np.ndarray, gyro: np.ndarray) -> None:
        self.t, self.acc, self.gyro = t, acc, gyro
        self.now = float(t[0])
        self.j = 0

    def advance(self, f: ImuEkf, until: float, covariance: bool = True) -> None:
        """Propagate ``f`` from the current time to ``until`` (no-op for times already past)."""
        while self.now < until - 1e-12 and self.j < len(self.t):
            nxt = float(self.t[self.j + 1]) if self.j + 1 < len(self.t) else np.inf
            dt = min(nxt, until) - self.now
            if dt > 0:
                k = min(self.j + 1, len(self.t) - 1)
                acc = 0.5 * (self.acc[self.j] + self.acc[k])
                gyro = 0.5 * (self.gyro[self.j] + self.gyro[k])
                if covariance:
                    f.propagate(acc, gyro, dt)
                else:
                    _propagate_state(f, acc, gyro, dt)
                self.now += dt
            if self.now >= nxt - 1e-12:
                self.j += 1
            if nxt == np.inf:
                break


def dead_reckoning(imu_t, acc, gyro, R0, p0, v0, frame_times) -> tuple[np.ndarray, np.ndarray]:
    """IMU-only poses at ``frame_times`` by integrating from a known initial state."""
    f = ImuEkf(R0, p0, v0)
    clock = ImuClock(np.asarray(imu_t, float), np.asarray(acc, float), np.asarray(gyro, float))
    P = np.zeros((len(frame_times), 3))
    Rs = np.zeros((len(frame_times), 3, 3))
    for k, tf in enumerate(frame_times):
        clock.advance(f, float(tf), covariance=False)
        P[k], Rs[k] = f.p, f.R
    return P, Rs


def _propagate_state(f: ImuEkf, acc: np.ndarray, gyro: np.ndarray, dt: float) -> None:
    """Nominal-state integration only (no covariance): cheap dead reckoning."""
    a = f.R @ (acc - f.ba) + G
    f.p = f.p + f.v * dt + 0.5 * a * dt * dt
    f.v = f.v + a * dt
    f.R = f.R @ exp_so3((gyro - f.bg) * dt)
