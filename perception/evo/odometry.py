"""Embedded Visual Odometry: features, tracks, motion and depth (thesis Sec. 2.2.3).

One :class:`EmbeddedVisualOdometry` object consumes omnidirectional frames one at a time:

1. **Features and optical flow** (Fig. 2.7 b): FAST corners, tracked frame to frame with
   pyramidal Lucas-Kanade (OpenCV), started where the prior pose (the IMU prediction)
   puts each feature (optionally with the previous image turned by the predicted turn about
   the mirror axis, ``derotate``); a forward-backward check drops lost tracks. Then every
   track is aligned with the patch of its first view, warped by the affine map that the
   geometry (its point, the first and the predicted pose) predicts (``refine``), so that it
   stays on its physical point instead of sliding a little in every frame; a patch that the
   warp has scaled by more than ``refine_reanchor`` is replaced by the current view. New
   corners are added in empty cells of a grid so features stay spread over the whole ring.
2. **Motion - the inverse estimation**: the global points of the tracked features are
   projected into the new frame with T_H^-1 and the 6-DoF pose (translation and rotation) is
   found by Gauss-Newton on the squared pixel distances to the tracked positions, with a
   Huber weight against outliers; features whose distance stays large are dropped. The
   inverse of the Gauss-Newton matrix, scaled by the residual variance, is the pose
   covariance handed to the EKF (the thesis' "covariance from the non-linear least
   squares solution").
3. **Depth - the forward estimation** (the depth filter): every frame adds each track's
   viewing ray (T_H: mirror point and direction, world frame) to the track's normal
   equations; the global point is the one closest to all rays, each ray's distance weighted
   by the inverse depth ``1/d`` as in the thesis so that near and far rays count alike.
   The thesis sums over the last L frames; here ``window`` = L makes older rays fade by
   ``1 - 1/L`` per frame and the default keeps them all (docs/evo.md says why). A point is
   used for motion only after ``min_track`` >= 3 observations, with enough parallax and a
   small enough depth uncertainty.

The triangulated points are the point cloud of Fig. 2.7 f (:meth:`point_cloud`).
``step`` returns a :class:`FrameResult` with the pose, its covariance, counts and flags
(``degraded`` when too few features carry the motion), and per-stage timings (Table 2.6).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from secplan.errors import InputError

from .camera import HyperbolicCamera, default_camera
from .so3 import exp_so3, skew

__all__ = ["STAGES", "EmbeddedVisualOdometry", "EvoConfig", "FrameResult"]

STAGES = ("feature extraction", "optical flow", "motion computation", "depth filter update")


@dataclass(frozen=True)
class EvoConfig:
    """Tuning of the odometry; defaults are the values used by the benchmark."""

    max_features: int = 300
    fast_threshold: int = 10
    cell: int = 24  # px, one new feature per empty grid cell
    lk_window: int = 15
    lk_levels: int = 3
    fb_threshold: float = 0.7  # px, forward-backward LK disagreement that drops a track
    window: int | None = None  # L: rays fade with 1 - 1/L per frame; None keeps them all
    min_track: int = 3  # frames a feature must be seen before it carries motion
    min_parallax_deg: float = 1.0
    pixel_sigma: float = 0.4  # px, tracking noise (rays and residuals), chosen on the tuning worlds (docs/evo.md)
    max_rel_depth_sd: float = 0.3  # points whose depth is less certain are not used for motion
    max_ray_chi2: float = 4.0  # per degree of freedom: rays of a track must meet in a point
    huber: float = 2.0  # Mahalanobis distance where the Huber weight starts to fall
    outlier: float = 4.0  # Mahalanobis distance after motion that drops a track
    iterations: int = 8
    min_points: int = 12  # fewer motion points than this -> degraded frame, prior kept
    ring_margin: float = 6.0  # px kept clear of the ring's edges
    predict_flow: bool = True  # start LK at the pixel the prior pose predicts (gyro-aided tracking)
    derotate: bool = False  # turn the previous image by the predicted turn before LK (docs/evo.md)
    refine: bool = True  # align each track with its first view, warped by the geometry (docs/evo.md)
    refine_min_zncc: float = 0.8  # a worse match keeps the LK pixel
    refine_max_shift: float = 2.0  # px; a refinement that moves the LK pixel further is not trusted
    refine_reanchor: float = 0.0  # a warp that scales the first view by more than this factor (>1) starts a new first view; 0: never

    def __post_init__(self) -> None:
        if self.min_track < 3:
            raise InputError("min_track: features must be tracked for at least 3 frames (thesis)")
        if self.window is not None and self.window < self.min_track:
            raise InputError("window: must be at least min_track (or None)")
        if self.max_features < 8:
            raise InputError("max_features: need at least 8")
        if not self.pixel_sigma > 0:
            raise InputError(f"pixel_sigma: must be a positive number of pixels, got {self.pixel_sigma}")


@dataclass
class FrameResult:
    """What the odometry says about one frame."""

    rotation: np.ndarray
    position: np.ndarray
    covariance: np.ndarray  # 6x6 over (rotation vector, position), right perturbation
    tracked: int
    used: int
    inliers: int
    degraded: bool
    reason: str = ""
    timings: dict[str, float] = field(default_factory=dict)


class EmbeddedVisualOdometry:
    """Frame-by-frame EVO; see the module docstring for the steps."""

    def __init__(self, camera: HyperbolicCamera | None = None, config: EvoConfig | None = None) -> None:
        import cv2

        self.cv2 = cv2
        self.camera = camera or default_camera()
        self.cfg = config or EvoConfig()
        self._fast = cv2.FastFeatureDetector_create(self.cfg.fast_threshold, True)
        self._forget = 1.0 if self.cfg.window is None else 1.0 - 1.0 / self.cfg.window
        self.px = np.zeros((0, 2))
        self.ids = np.zeros(0, np.int64)
        self.count = np.zeros(0, np.int64)
        self.info_A = np.zeros((0, 3, 3))
        self.info_b = np.zeros((0, 3))
        self.info_c = np.zeros(0)
        self.first_origin = np.zeros((0, 3))
        self.first_dir = np.zeros((0, 3))
        self.last_dir = np.zeros((0, 3))
        self.points = np.zeros((0, 3))
        self.point_cov = np.zeros((0, 3, 3))
        self.point_ok = np.zeros(0, bool)
        # the first view of every track (refine): pixel, pose and the patch around the pixel
        self.birth_px = np.zeros((0, 2))
        self.birth_R = np.zeros((0, 3, 3))
        self.birth_c = np.zeros((0, 3))
        h = self.cfg.lk_window // 2 + 1
        self._grid = np.arange(-h, h + 1, dtype=np.float64)
        self.birth_patch = np.zeros((0, (2 * h + 1) ** 2), np.float32)  # flattened windows
        self.refined = 0  # tracks the last frame's alignment moved to their first-view match
        self._next_id = 0
        self._prev: np.ndarray | None = None
        self.R = np.eye(3)
        self.c = np.zeros(3)
        m = self.cfg.ring_margin
        self._r_lo, self._r_hi = self.camera.r_min + m, self.camera.r_max - m
        self._mask = self._ring_mask()
        self.frames = 0
        # angular size of one pixel at mid ring: converts pixel noise into ray noise
        r = 0.5 * (self.camera.r_min + self.camera.r_max)
        _, d = self.camera.pixel_rays(np.array([[self.camera.cx + r, self.camera.cy], [self.camera.cx + r + 1, self.camera.cy]]))
        self._ray_sigma = self.cfg.pixel_sigma * float(np.arccos(np.clip(d[0] @ d[1], -1, 1)))

    # -- public ------------------------------------------------------------------------------
    def reset(self, rotation: np.ndarray, position: np.ndarray) -> None:
        """Set the current pose (before the first frame, or after an external correction)."""
        self.R = np.asarray(rotation, np.float64).copy()
        self.c = np.asarray(position, np.float64).copy()

    def step(self, image: np.ndarray, prior: tuple[np.ndarray, np.ndarray] | None = None, fuse=None) -> FrameResult:
        """Process one frame.

        ``prior`` is the predicted pose ``(R, c)`` (e.g. from the IMU); without it the last
        pose is used. ``fuse(result) -> (R, c)`` may replace the visual pose by a fused one
        before the depth filter runs (the EKF of Fig. 2.7 d).
        """
        img = self._check_image(image)
        timings = {s: 0.0 for s in STAGES}
        t0 = time.perf_counter()
        R0, c0 = prior if prior is not None else (self.R, self.c)
        if self._prev is not None and len(self.px):
            guess = self._predicted_pixels(np.asarray(R0, float), np.asarray(c0, float)) if (prior is not None and self.cfg.predict_flow) else None
            self._track(self._prev, img, guess)
            if self.cfg.refine and len(self.px):
                self._refine(img, np.asarray(R0, float), np.asarray(c0, float))
        t1 = time.perf_counter()
        timings["optical flow"] = t1 - t0
        res = self._motion(np.asarray(R0, float), np.asarray(c0, float))
        t2 = time.perf_counter()
        timings["motion computation"] = t2 - t1
        if fuse is not None:
            R, c = fuse(res)
        else:
            R, c = res.rotation, res.position
        self.R, self.c = np.asarray(R, float), np.asarray(c, float)
        self._depth_update()
        t3 = time.perf_counter()
        timings["depth filter update"] = t3 - t2
        self._detect(img)
        timings["feature extraction"] = time.perf_counter() - t3
        self._prev = img
        self.frames += 1
        res.timings = timings
        return res

    # -- stages ------------------------------------------------------------------------------
    def _check_image(self, image) -> np.ndarray:
        img = np.asarray(image)
        if img.ndim == 3 and img.shape[2] in (3, 4):
            img = self.cv2.cvtColor(img, self.cv2.COLOR_BGR2GRAY if img.shape[2] == 3 else self.cv2.COLOR_BGRA2GRAY)
        if img.ndim != 2 or img.shape != (self.camera.height, self.camera.width):
            raise InputError(
                f"image: expected {self.camera.width}x{self.camera.height} px, got shape {img.shape}"
            )
        if img.dtype != np.uint8:
            img = np.clip(img, 0, 255).astype(np.uint8)
        return np.ascontiguousarray(img)

    def _ring_mask(self) -> np.ndarray:
        v, u = np.mgrid[0 : self.camera.height, 0 : self.camera.width]
        r = np.hypot(u - self.camera.cx, v - self.camera.cy)
        return ((r >= self._r_lo) & (r <= self._r_hi)).astype(np.uint8) * 255

    def _in_ring(self, px: np.ndarray) -> np.ndarray:
        r = np.hypot(px[:, 0] - self.camera.cx, px[:, 1] - self.camera.cy)
        return (r >= self._r_lo) & (r <= self._r_hi)

    def _keep(self, keep: np.ndarray) -> None:
        self.px = self.px[keep]
        self.ids = self.ids[keep]
        self.count = self.count[keep]
        self.info_A = self.info_A[keep]
        self.info_b = self.info_b[keep]
        self.info_c = self.info_c[keep]
        self.first_origin = self.first_origin[keep]
        self.first_dir = self.first_dir[keep]
        self.points = self.points[keep]
        self.point_cov = self.point_cov[keep]
        self.point_ok = self.point_ok[keep]
        self.birth_px = self.birth_px[keep]
        self.birth_R = self.birth_R[keep]
        self.birth_c = self.birth_c[keep]
        self.birth_patch = self.birth_patch[keep]

    def _predicted_pixels(self, R0: np.ndarray, c0: np.ndarray) -> np.ndarray | None:
        """Where each track should appear at the prior pose ``(R0, c0)``.

        Triangulated tracks are projected from their global point; the others are taken as
        far away (their last ray rotated into the new frame), which is what the gyro knows.
        Returns None when no prediction is usable, so LK starts from the last pixels.
        """
        m, e = self.camera.pixel_rays(self.px)
        far = self.c + (m + 20.0 * e) @ self.R.T  # a point 20 m out along the last ray
        X = np.where(self.point_ok[:, None], self.points, far)
        uv, ok = self.camera._project_robot((X - c0) @ R0)
        ok = np.asarray(ok, bool) & np.all(np.isfinite(uv), axis=1) & self._in_ring(np.nan_to_num(uv))
        if not np.any(ok):
            return None
        # a wild prediction (bad prior) is worse than none: fall back to the last pixel there
        jump = np.linalg.norm(np.nan_to_num(uv) - self.px, axis=1)
        ok &= jump < 40.0
        return np.where(ok[:, None], uv, self.px)

    def _image_turn(self, guess: np.ndarray) -> np.ndarray | None:
        """The rotation about the image centre that best moves the tracks to their predictions.

        A turn of the robot about its z axis (the mirror's axis) turns the whole image about its
        centre. LK's translation-only window does not turn with it, and each track then slides a
        little in every frame (about 2 % of the flow, measured on a camera turning in place).
        Returns the 2x3 affine map, or None when the turn is negligible.
        """
        c = np.array([self.camera.cx, self.camera.cy])
        a, b = self.px - c, guess - c
        moved = np.linalg.norm(b - a, axis=1) > 0
        if moved.sum() < self.cfg.min_points:
            return None
        ang = np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], np.einsum("ni,ni->n", a, b))[moved]
        theta = float(np.median(ang))
        if abs(theta) < np.radians(0.05):
            return None
        co, si = np.cos(theta), np.sin(theta)
        Rm = np.array([[co, -si], [si, co]])
        return np.hstack([Rm, (c - Rm @ c)[:, None]])

    def _track(self, prev: np.ndarray, img: np.ndarray, guess: np.ndarray | None = None) -> None:
        cv2 = self.cv2
        start = self.px
        if guess is not None and self.cfg.derotate:
            M = self._image_turn(guess)
            if M is not None:
                prev = cv2.warpAffine(prev, M, (prev.shape[1], prev.shape[0]), flags=cv2.INTER_LINEAR)
                start = self.px @ M[:, :2].T + M[:, 2]
        p0 = start.astype(np.float32).reshape(-1, 1, 2)
        crit = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 20, 0.03)
        win = (self.cfg.lk_window, self.cfg.lk_window)
        if guess is None:
            p1, st, _ = cv2.calcOpticalFlowPyrLK(prev, img, p0, None, winSize=win, maxLevel=self.cfg.lk_levels, criteria=crit)
        else:
            p1 = guess.astype(np.float32).reshape(-1, 1, 2).copy()
            p1, st, _ = cv2.calcOpticalFlowPyrLK(
                prev, img, p0, p1, winSize=win, maxLevel=self.cfg.lk_levels, criteria=crit, flags=cv2.OPTFLOW_USE_INITIAL_FLOW
            )
        pb, st2, _ = cv2.calcOpticalFlowPyrLK(img, prev, p1, None, winSize=win, maxLevel=self.cfg.lk_levels, criteria=crit)
        p1 = p1.reshape(-1, 2).astype(np.float64)
        fb = np.linalg.norm(pb.reshape(-1, 2) - start, axis=1)
        keep = (st.ravel() == 1) & (st2.ravel() == 1) & (fb < self.cfg.fb_threshold) & self._in_ring(p1)
        self.px = p1
        self._keep(keep)

    def _sample(self, img: np.ndarray, centre: np.ndarray, A: np.ndarray, grid: np.ndarray) -> np.ndarray:
        """Bilinear samples of float32 ``img`` at ``centre + A w`` for w on ``grid`` x ``grid``.

        Returns ``(n, g*g)`` float32, row-major over the window (v outer, u inner).
        """
        g = len(grid)
        if len(centre) == 0:
            return np.zeros((0, g * g), np.float32)
        wu = np.tile(grid, g).astype(np.float32)
        wv = np.repeat(grid, g).astype(np.float32)
        c = centre.astype(np.float32)
        Af = A.astype(np.float32)
        mx = c[:, 0, None] + Af[:, 0, 0, None] * wu + Af[:, 0, 1, None] * wv
        my = c[:, 1, None] + Af[:, 1, 0, None] * wu + Af[:, 1, 1, None] * wv
        return self.cv2.remap(img, mx, my, self.cv2.INTER_LINEAR, borderMode=self.cv2.BORDER_REPLICATE)

    def _first_view_patches(self, imgf: np.ndarray, px: np.ndarray) -> np.ndarray:
        """The unwarped patch around each pixel of float32 ``imgf``: a track's first view."""
        return self._sample(imgf, px, np.broadcast_to(np.eye(2), (len(px), 2, 2)), self._grid)

    def _birth_warp(self, R0: np.ndarray, c0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The affine map from a track's first view to the view at pose ``(R0, c0)``.

        The point behind each first pixel is taken at its triangulated distance (10 m while it
        has none); moving the first pixel by one pixel along u and v at that distance and
        projecting into the new view gives the columns of the 2x2 map (central differences).
        Returns ``(A, ok)``.
        """
        n = len(self.px)
        m, e = self.camera.pixel_rays(self.birth_px)
        ob = self.birth_c + np.einsum("nij,nj->ni", self.birth_R, m)
        db = np.einsum("nij,nj->ni", self.birth_R, e)
        dist = np.where(self.point_ok, np.einsum("ni,ni->n", self.points - ob, db), 10.0)
        dist = np.where(np.isfinite(dist) & (dist > 0.1), dist, 10.0)
        offs = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
        q = (self.birth_px[:, None, :] + offs[None]).reshape(-1, 2)
        mq, eq = self.camera.pixel_rays(q)
        Rb = np.repeat(self.birth_R, 4, axis=0)
        Xq = np.repeat(self.birth_c, 4, axis=0) + np.einsum("nij,nj->ni", Rb, mq + np.repeat(dist, 4)[:, None] * eq)
        uv, ok = self.camera._project_robot((Xq - c0) @ R0)
        uv = np.asarray(uv).reshape(n, 4, 2)
        A = np.stack([(uv[:, 0] - uv[:, 1]) / 2.0, (uv[:, 2] - uv[:, 3]) / 2.0], axis=2)
        det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
        good = np.all(np.asarray(ok, bool).reshape(n, 4), axis=1) & np.all(np.isfinite(A), axis=(1, 2))
        good &= (det > 0.25) & (det < 4.0)
        return np.where(good[:, None, None], A, np.eye(2)), good

    def _refine(self, img: np.ndarray, R0: np.ndarray, c0: np.ndarray, iterations: int = 6) -> None:
        """Align every track's window with the patch of its first view (drift-free tracking).

        Frame-to-frame LK lets each track slide a little in every frame because its
        translation-only window does not turn or scale with the view (docs/evo.md, session 4).
        Here the first view's patch is warped by the affine map the geometry predicts
        (:meth:`_birth_warp`) and only the pixel is solved for: Gauss-Newton on the zero-mean
        intensity difference, with the template's gradient carried through the warp (inverse
        compositional, so each track's 2x2 matrix is computed once), starting from the LK
        pixel. A match worse than ``refine_min_zncc`` or one further than
        ``refine_max_shift`` from the LK pixel keeps the LK pixel.
        """
        cfg = self.cfg
        n = len(self.px)
        A, good = self._birth_warp(R0, c0)
        g = len(self._grid)
        P = self.birth_patch.reshape(n, g, g)
        T = P[:, 1:-1, 1:-1].reshape(n, -1).astype(np.float64)
        gu = (0.5 * (P[:, 1:-1, 2:] - P[:, 1:-1, :-2])).reshape(n, -1)
        gv = (0.5 * (P[:, 2:, 1:-1] - P[:, :-2, 1:-1])).reshape(n, -1)
        det = A[:, 0, 0] * A[:, 1, 1] - A[:, 0, 1] * A[:, 1, 0]
        # d I(p + A w) / d p = A^-T grad T(w), with A^-1 = adj(A) / det
        gx = (A[:, 1, 1, None] * gu - A[:, 1, 0, None] * gv) / det[:, None]
        gy = (-A[:, 0, 1, None] * gu + A[:, 0, 0, None] * gv) / det[:, None]
        gx -= gx.mean(axis=1, keepdims=True)
        gy -= gy.mean(axis=1, keepdims=True)
        hxx, hxy, hyy = np.einsum("ni,ni->n", gx, gx), np.einsum("ni,ni->n", gx, gy), np.einsum("ni,ni->n", gy, gy)
        hdet = hxx * hyy - hxy**2
        good &= hdet > 1e-6 * np.maximum(hxx + hyy, 1e-12) ** 2
        Tz = T - T.mean(axis=1, keepdims=True)
        p = self.px.copy()
        grid = self._grid[1:-1]
        imgf = img.astype(np.float32)
        active = np.flatnonzero(good)
        for _ in range(iterations):
            if len(active) == 0:
                break
            S = self._sample(imgf, p[active], A[active], grid)
            r = S - S.mean(axis=1, keepdims=True) - Tz[active]
            bx, by = np.einsum("ni,ni->n", gx[active], r), np.einsum("ni,ni->n", gy[active], r)
            du = -(hyy[active] * bx - hxy[active] * by) / hdet[active]
            dv = -(-hxy[active] * bx + hxx[active] * by) / hdet[active]
            p[active, 0] += du
            p[active, 1] += dv
            active = active[np.maximum(np.abs(du), np.abs(dv)) >= 0.005]
        S = self._sample(imgf, p, A, grid).astype(np.float64)
        Sz = S - S.mean(axis=1, keepdims=True)
        zncc = np.einsum("ni,ni->n", Sz, Tz) / np.sqrt(np.maximum(np.einsum("ni,ni->n", Sz, Sz) * np.einsum("ni,ni->n", Tz, Tz), 1e-12))
        accept = good & (zncc >= cfg.refine_min_zncc) & (np.linalg.norm(p - self.px, axis=1) <= cfg.refine_max_shift)
        accept &= self._in_ring(p)
        self.px = np.where(accept[:, None], p, self.px)
        self.refined = int(accept.sum())
        if cfg.refine_reanchor > 1.0:
            sv = np.linalg.svd(A, compute_uv=False)
            far = (sv[:, 0] > cfg.refine_reanchor) | (sv[:, 1] < 1.0 / cfg.refine_reanchor)
            new = np.flatnonzero((accept & far) | ~good)
            if len(new):
                self.birth_px[new] = self.px[new]
                self.birth_R[new] = R0
                self.birth_c[new] = c0
                self.birth_patch[new] = self._first_view_patches(imgf, self.px[new])

    def _project(self, X: np.ndarray, R: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pixels of world points and the Jacobian d pixel / d robot-frame point."""
        p = (X - c) @ R
        uv, _ok = self.camera._project_robot(p)
        h = 1e-4 * np.maximum(np.linalg.norm(p, axis=1), 1e-3)
        J = np.empty((len(p), 2, 3))
        for k in range(3):
            dp = p.copy()
            dp[:, k] += h
            uk, _ = self.camera._project_robot(dp)
            J[:, :, k] = (uk - uv) / h[:, None]
        return uv, J, p

    def _whitened(self, X, C, obs, R, c, s2):
        """Residuals, their Mahalanobis lengths and the pose Jacobian at a pose.

        Each residual's covariance is the pixel noise plus the point's own uncertainty
        carried into the image, so uncertain (far, low-parallax) points weigh less.
        """
        uv, Jp, p = self._project(X, R, c)
        r = uv - obs
        bad = ~np.all(np.isfinite(r), axis=1) | ~np.all(np.isfinite(Jp), axis=(1, 2))
        r[bad] = 0.0
        Jp[bad] = 0.0
        JR = Jp @ R.T  # d pixel / d world point
        S = np.einsum("naj,njk,nbk->nab", JR, C, JR) + s2 * np.eye(2)
        det = S[:, 0, 0] * S[:, 1, 1] - S[:, 0, 1] * S[:, 1, 0]
        Winv = np.stack([np.stack([S[:, 1, 1], -S[:, 0, 1]], -1), np.stack([-S[:, 1, 0], S[:, 0, 0]], -1)], -2) / det[:, None, None]
        e = np.sqrt(np.maximum(np.einsum("na,nab,nb->n", r, Winv, r), 0.0))
        e[bad] = np.inf
        Jpose = np.concatenate([skew(p), np.broadcast_to(-R.T, (len(p), 3, 3))], axis=2)
        J = Jp @ Jpose
        J[bad] = 0.0
        return Winv, J, r, e, bad

    def _gauss_newton(self, X, C, obs, R0: np.ndarray, c0: np.ndarray):
        """Robust Gauss-Newton pose of one frame against fixed points ``X`` (covariances ``C``).

        Returns ``(R, c, inliers, covariance or None)``; the covariance is the inverse of the
        Gauss-Newton matrix over the inliers.
        """
        cfg = self.cfg
        R, c = R0.copy(), c0.copy()
        s2 = cfg.pixel_sigma**2
        for _it in range(cfg.iterations):
            Winv, J, r, e, bad = self._whitened(X, C, obs, R, c, s2)
            w = np.where(e <= cfg.huber, 1.0, cfg.huber / np.maximum(e, 1e-12))
            w[bad] = 0.0
            WJ = np.einsum("nab,nbj->naj", Winv, J)
            H = np.einsum("n,nai,naj->ij", w, J, WJ)
            g = np.einsum("n,nai,na->i", w, WJ, r)
            try:
                delta = -np.linalg.solve(H + 1e-9 * np.eye(6), g)
            except np.linalg.LinAlgError:
                break
            R = R @ exp_so3(delta[:3])
            c = c + delta[3:]
            if np.linalg.norm(delta) < 1e-7:
                break
        Winv, J, r, e, bad = self._whitened(X, C, obs, R, c, s2)
        inl = ~bad & (e < cfg.outlier)
        cov = None
        if inl.sum() >= cfg.min_points:
            WJ = np.einsum("nab,nbj->naj", Winv[inl], J[inl])
            try:
                cov = np.linalg.inv(np.einsum("nai,naj->ij", J[inl], WJ))
            except np.linalg.LinAlgError:
                cov = None
        return R, c, inl, cov

    def _motion(self, R0: np.ndarray, c0: np.ndarray) -> FrameResult:
        cfg = self.cfg
        sel = np.flatnonzero(self.point_ok)
        tracked = len(self.px)
        if len(sel) < cfg.min_points:
            cov = np.diag([1e-2] * 3 + [1.0] * 3)
            return FrameResult(R0, c0, cov, tracked, len(sel), 0, True, "too few triangulated features")
        R, c, inl, cov = self._gauss_newton(self.points[sel], self.point_cov[sel], self.px[sel], R0, c0)
        n_in = int(inl.sum())
        if n_in < cfg.min_points:
            cov = np.diag([1e-2] * 3 + [1.0] * 3)
            return FrameResult(R0, c0, cov, tracked, len(sel), n_in, True, "motion did not converge (too few inliers)")
        if cov is None:
            cov = np.diag([1e-2] * 3 + [1.0] * 3)
        # drop the outliers' tracks: they are moving things or lost features
        drop = np.zeros(len(self.px), bool)
        drop[sel[~inl]] = True
        self._keep(~drop)
        return FrameResult(R, c, cov, tracked, len(sel), n_in, False)

    # -- relative rotation over a window (inverse estimation over the last L frames) ----------
    def mark_anchor(self, rotation: np.ndarray, position: np.ndarray) -> None:
        """Remember this frame's feature pixels and visual pose as the anchor of a window."""
        self._anchor = (self.ids.copy(), self.px.copy(), np.asarray(rotation, float).copy(), np.asarray(position, float).copy())

    def anchor_rotation(self, rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """Visual rotation from the anchor frame to now, both solved against the *current* map.

        The anchor's pose is re-estimated from its stored pixels against today's points, so an
        error common to the whole map (its slow drift) is in both poses and cancels in
        ``R_anchor^T R_now``. Returns ``(relative rotation, 3x3 covariance)`` or None when
        fewer than ``min_points`` triangulated features are shared.
        """
        anchor = getattr(self, "_anchor", None)
        if anchor is None:
            return None
        ids_a, px_a, R_a, c_a = anchor
        _common, ia, ib = np.intersect1d(ids_a, self.ids[self.point_ok], return_indices=True)
        if len(ia) < self.cfg.min_points:
            return None
        sel = np.flatnonzero(self.point_ok)[ib]
        R_a2, _c, _inl, cov_a = self._gauss_newton(self.points[sel], self.point_cov[sel], px_a[ia], R_a, c_a)
        if cov_a is None:
            return None
        return R_a2.T @ np.asarray(rotation, float), cov_a[:3, :3]

    def _depth_update(self) -> None:
        """Forward estimation: add this frame's ray of every track to its depth filter.

        Each track holds the normal equations ``A X = b`` of the point closest to all its
        rays, every ray weighted by ``f^age / d^2`` (inverse depth, so the sum is a sum of
        squared angles; ``f = 1 - 1/L`` fades rays older than about L frames, or ``f = 1``
        keeps them all). Solving gives the point; ``sigma_ray^2 A^-1`` is its covariance.
        """
        n = len(self.px)
        if n == 0:
            return
        m, e = self.camera.pixel_rays(self.px)
        o = self.c + m @ self.R.T
        d = e @ self.R.T
        P = np.eye(3) - d[:, :, None] * d[:, None, :]
        dist = np.where(self.point_ok | (self.count >= self.cfg.min_track), np.linalg.norm(self.points - o, axis=1), 10.0)
        dist = np.where(np.isfinite(dist) & (dist > 0.05), dist, 10.0)
        w = 1.0 / dist**2
        f = self._forget
        self.info_A = f * self.info_A + w[:, None, None] * P
        Po = np.einsum("nij,nj->ni", P, o)
        self.info_b = f * self.info_b + w[:, None] * Po
        self.info_c = f * self.info_c + w * np.einsum("ni,ni->n", o, Po)
        self.last_dir = d
        self.count += 1
        ready = np.flatnonzero(self.count >= self.cfg.min_track)
        if len(ready) == 0:
            return
        A = self.info_A[ready]
        det = np.linalg.det(A)
        scale = np.einsum("mii->m", A) ** 3 + 1e-300
        good = det / scale > 1e-12
        X = np.full((len(ready), 3), np.nan)
        X[good] = np.linalg.solve(A[good], self.info_b[ready][good][..., None])[..., 0]
        cov = np.zeros((len(ready), 3, 3))
        cov[good] = self._ray_sigma**2 * np.linalg.inv(A[good])
        # cheirality (in front of the first and the latest ray) and parallax
        front = good.copy()
        front[good] = (np.einsum("mj,mj->m", X[good] - o[ready][good], d[ready][good]) > 0.05) & (
            np.einsum("mj,mj->m", X[good] - self.first_origin[ready][good], self.first_dir[ready][good]) > 0.05
        )
        cosang = np.einsum("mj,mj->m", self.first_dir[ready], d[ready])
        par = np.degrees(np.arccos(np.clip(cosang, -1, 1))) >= self.cfg.min_parallax_deg
        rng = np.linalg.norm(np.nan_to_num(X) - self.c, axis=1)
        sd = np.sqrt(np.maximum(np.linalg.eigvalsh(cov)[:, -1], 0.0))
        certain = sd <= self.cfg.max_rel_depth_sd * np.maximum(rng, 1e-3)
        # rays that do not meet in one point belong to no physical point (T-junctions,
        # silhouettes against the sky, drifting tracks): drop such tracks
        Xs = np.nan_to_num(X)
        resid = (
            np.einsum("mi,mij,mj->m", Xs, A, Xs) - 2 * np.einsum("mi,mi->m", self.info_b[ready], Xs) + self.info_c[ready]
        )
        dof = np.maximum(2 * np.minimum(self.count[ready], 1e9) - 3, 1)
        chi = np.maximum(resid, 0.0) / self._ray_sigma**2 / dof
        inconsistent = good & (chi > self.cfg.max_ray_chi2)
        ok = front & par & certain & ~inconsistent
        self.points[ready[good]] = X[good]
        self.point_cov[ready[good]] = cov[good]
        self.point_ok[ready] = ok
        if np.any(inconsistent):
            keep = np.ones(n, bool)
            keep[ready[inconsistent]] = False
            self._keep(keep)
            self.last_dir = self.last_dir[keep]

    def _detect(self, img: np.ndarray) -> None:
        cfg = self.cfg
        room = cfg.max_features - len(self.px)
        if room <= 0:
            return
        kps = self._fast.detect(img, self._mask)
        if not kps:
            return
        pts = np.array([k.pt for k in kps], dtype=np.float64)
        resp = np.array([k.response for k in kps])
        cs = cfg.cell
        gw = self.camera.width // cs + 1
        occupied = np.zeros((self.camera.height // cs + 1) * gw, bool)
        if len(self.px):
            cidx = (self.px[:, 1] // cs).astype(int) * gw + (self.px[:, 0] // cs).astype(int)
            occupied[np.clip(cidx, 0, len(occupied) - 1)] = True
        order = np.argsort(-resp)
        pts = pts[order]
        cidx = (pts[:, 1] // cs).astype(int) * gw + (pts[:, 0] // cs).astype(int)
        # strongest corner of every free cell
        _, first = np.unique(cidx, return_index=True)
        first = np.sort(first)
        fresh = first[~occupied[cidx[first]]][:room]
        new = pts[fresh]
        if len(new) == 0:
            return
        # refine to sub-pixel so the first observation is as good as the tracked ones
        crit = (self.cv2.TERM_CRITERIA_EPS | self.cv2.TERM_CRITERIA_COUNT, 10, 0.01)
        refined = self.cv2.cornerSubPix(img, new.astype(np.float32).reshape(-1, 1, 2), (3, 3), (-1, -1), crit)
        new = refined.reshape(-1, 2).astype(np.float64)
        new = new[self._in_ring(new)]
        k = len(new)
        m, e = self.camera.pixel_rays(new)
        o = self.c + m @ self.R.T
        d = e @ self.R.T
        P = np.eye(3) - d[:, :, None] * d[:, None, :]
        self.px = np.vstack([self.px, new])
        self.ids = np.concatenate([self.ids, np.arange(self._next_id, self._next_id + k)])
        self._next_id += k
        self.count = np.concatenate([self.count, np.ones(k, np.int64)])
        self.info_A = np.concatenate([self.info_A, P / 100.0])
        Po = np.einsum("nij,nj->ni", P, o)
        self.info_b = np.concatenate([self.info_b, Po / 100.0])
        self.info_c = np.concatenate([self.info_c, np.einsum("ni,ni->n", o, Po) / 100.0])
        self.first_origin = np.vstack([self.first_origin, o])
        self.first_dir = np.vstack([self.first_dir, d])
        self.points = np.vstack([self.points, np.zeros((k, 3))])
        self.point_cov = np.concatenate([self.point_cov, np.zeros((k, 3, 3))])
        self.point_ok = np.concatenate([self.point_ok, np.zeros(k, bool)])
        self.birth_px = np.vstack([self.birth_px, new])
        self.birth_R = np.concatenate([self.birth_R, np.broadcast_to(self.R, (k, 3, 3))])
        self.birth_c = np.vstack([self.birth_c, np.broadcast_to(self.c, (k, 3))])
        self.birth_patch = np.concatenate([self.birth_patch, self._first_view_patches(img.astype(np.float32), new)])
