"""Peers for the EVO benchmark, run on the same data set.

* :func:`monocular_essential` - a standard monocular pipeline: the omnidirectional frame is
  dewarped to a forward-looking virtual pinhole view (90 deg), FAST corners are tracked
  with pyramidal LK from a keyframe, and ``cv2.findEssentialMat`` (RANSAC) +
  ``cv2.recoverPose`` give the motion since the keyframe. Monocular translation has no
  scale, so each motion is scaled to the ground-truth distance - a generous help the EVO
  pipeline does not get (it takes its scale from the IMU).
* :func:`imu_dead_reckoning` - integrates the IMU from the known initial state with no
  correction at all.
"""

from __future__ import annotations

import numpy as np

from .camera import camera_to_robot, dewarp, perspective_maps
from .dataset import Dataset, iter_frames
from .ekf import dead_reckoning

__all__ = ["imu_dead_reckoning", "monocular_essential"]


def imu_dead_reckoning(ds: Dataset) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, positions, rotations)`` from IMU integration alone."""
    p, R = dead_reckoning(ds.imu["t"], ds.imu["acc"], ds.imu["gyro"], ds.initial_rotation, ds.initial_position, ds.initial_velocity, ds.frame_times)
    return ds.frame_times.copy(), p, R


def monocular_essential(
    ds: Dataset, gt_positions: np.ndarray, *, fov_deg: float = 90.0, size: int = 320, min_flow: float = 6.0, frames=None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    """``(t, positions, rotations, info)`` of essential-matrix odometry (see module doc).

    Features are tracked from a keyframe; once their median flow exceeds ``min_flow`` px the
    essential matrix between keyframe and frame gives the relative pose (frame-to-frame
    baselines of a few tenths of a pixel are degenerate) and the frame becomes the next
    keyframe. In between, the pose moves on along the last direction by the true step.
    """
    import time

    import cv2

    maps, K = perspective_maps(ds.camera, 0.0, fov_deg, size)
    Rcr = camera_to_robot(0.0)  # camera axes -> robot axes
    fast = cv2.FastFeatureDetector_create(10, True)
    view_mask = (maps[0] >= 0).astype(np.uint8) * 255
    R = ds.initial_rotation.copy()
    c = ds.initial_position.copy()
    key_Rc, key_c, key_k = R @ Rcr, c.copy(), 0  # keyframe: world-from-camera, centre, index
    prev = None
    key_pts = cur_pts = np.zeros((0, 1, 2), np.float32)
    direction = np.zeros(3)
    out_p, out_R, times, failures, keyframes, spent = [], [], [], 0, 0, []

    def detect(view):
        kps = sorted(fast.detect(view, view_mask), key=lambda kp: -kp.response)[:500]
        return np.array([kp.pt for kp in kps], np.float32).reshape(-1, 1, 2)

    for k, t, img, _ in frames if frames is not None else iter_frames(ds):
        t0 = time.perf_counter()
        step = float(np.linalg.norm(gt_positions[k] - gt_positions[k - 1])) if k > 0 else 0.0
        if img is None:
            c = c + direction * step
        else:
            view = dewarp(img, maps)
            if prev is None:
                key_pts = cur_pts = detect(view)
            else:
                nxt, st, _ = cv2.calcOpticalFlowPyrLK(prev, view, cur_pts, None, winSize=(21, 21), maxLevel=3)
                good = st.ravel() == 1
                key_pts, cur_pts = key_pts[good], nxt[good]
                flow = np.median(np.linalg.norm((cur_pts - key_pts).reshape(-1, 2), axis=1)) if len(cur_pts) else 0.0
                c = c + direction * step
                if len(cur_pts) < 8:
                    failures += 1
                    key_Rc, key_c, key_k = R @ Rcr, c.copy(), k
                    key_pts = cur_pts = detect(view)
                elif flow > min_flow:
                    p0, p1 = key_pts.reshape(-1, 2), cur_pts.reshape(-1, 2)
                    E, mask = cv2.findEssentialMat(p1, p0, K, cv2.RANSAC, 0.999, 1.0)
                    ok = E is not None and E.shape == (3, 3)
                    if ok:
                        n_in, Rr, tr, _ = cv2.recoverPose(E, p1, p0, K, mask=mask)
                        ok = n_in >= 8
                    if ok:
                        # x_key = Rr x_cur + tr: the current camera in keyframe axes
                        dist = float(np.linalg.norm(gt_positions[k] - gt_positions[key_k]))
                        tdir = tr.ravel() / max(np.linalg.norm(tr), 1e-12)
                        c_new = key_c + key_Rc @ tdir * dist
                        Rc = key_Rc @ Rr
                        direction = (c_new - key_c) / max(dist, 1e-12)
                        c, R = c_new, Rc @ Rcr.T
                        keyframes += 1
                    else:
                        failures += 1
                    key_Rc, key_c, key_k = R @ Rcr, c.copy(), k
                    key_pts = cur_pts = detect(view)
            prev = view
        spent.append(time.perf_counter() - t0)
        times.append(t)
        out_p.append(c.copy())
        out_R.append(R.copy())
    info = {"failed_frames": failures, "keyframes": keyframes, "fps": float(1.0 / np.mean(spent)) if spent else 0.0}
    return np.asarray(times), np.asarray(out_p), np.asarray(out_R), info
