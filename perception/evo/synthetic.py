"""Ray-cast renderer of omnidirectional images for the synthetic EVO benchmark.

Every pixel of the usable ring of a :class:`~secplan.perception.evo.camera.HyperbolicCamera`
has a fixed viewing ray in the robot frame (from the mirror point along e_H, as in T_H).
For a robot pose the rays are rotated into the world and intersected with the ground plane,
the boxes of a :class:`~secplan.perception.evo.scenarios.World` and optionally the inside of
a room. The hit point is shaded by a procedural texture: hashed random cells at three scales
(and lit windows on facades), each scale faded out once the pixel footprint on the surface
outgrows it, so far surfaces do not alias into flicker. No files are downloaded.

:func:`render_sequence` writes a data set folder::

    DIR/images/000000.png ...   480 x 480 grey images
    DIR/times.txt               frame index and time stamp (s)
    DIR/groundtruth.txt         TUM format: t x y z qx qy qz qw
    DIR/imu.txt                 t ax ay az gx gy gz (body frame, specific force, rad/s)
    DIR/camera.yaml             camera model parameters and scenario metadata
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from secplan.errors import InputError

from .camera import HyperbolicCamera, default_camera
from .scenarios import ImuNoise, Scenario, World, make_scenario, synthesize_imu, true_motion

__all__ = ["Renderer", "add_image_noise", "render_sequence"]

_KERNEL = None
DEFAULT_IMU_NOISE = ImuNoise()


def _kernel():
    """Compile (once, cached on disk) the numba ray caster."""
    global _KERNEL
    if _KERNEL is not None:
        return _KERNEL
    import numba as nb

    @nb.njit(cache=True, inline="always")
    def cell(ix, iy, seed):
        h = (ix * 374761393 + iy * 668265263 + seed * 2147483647) & 0xFFFFFFFF
        h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
        h = h ^ (h >> 16)
        return (h & 0xFFFF) / 65535.0

    @nb.njit(cache=True, inline="always")
    def fade(w):
        # an octave whose cells shrink below the pixel footprint fades to its mean
        if w <= 0.6:
            return 1.0
        if w >= 1.0:
            return 0.0
        return (1.0 - w) / 0.4

    @nb.njit(cache=True, inline="always")
    def overlap(a, w, lo, hi):
        # length of [a - w/2, a + w/2] inside [lo, hi], as a fraction of w
        x = min(a + 0.5 * w, hi) - max(a - 0.5 * w, lo)
        return max(x, 0.0) / w

    @nb.njit(cache=True)
    def box_cells(s, t, size, fp, seed):
        # random cells averaged over a pixel footprint of side fp (analytic anti-aliasing):
        # a real camera integrates light over the pixel, and LK needs that smoothness to
        # track sub-pixel motion without locking onto whole pixels
        w = fp / size
        a = s / size
        b = t / size
        i0 = np.floor(a - 0.5 * w)
        j0 = np.floor(b - 0.5 * w)
        v = 0.0
        for di in range(2):
            wx = overlap(a, w, i0 + di, i0 + di + 1.0)
            if wx <= 0.0:
                continue
            for dj in range(2):
                wy = overlap(b, w, j0 + dj, j0 + dj + 1.0)
                if wy > 0.0:
                    v += wx * wy * cell(int(i0) + di, int(j0) + dj, seed)
        return v

    @nb.njit(cache=True)
    def texture(s, t, kind, base, seed, fp):
        v = base
        # three octaves of random cells: 2 m, 0.5 m, 0.125 m
        size = 2.0
        amp = 45.0
        for _ in range(3):
            f = fade(fp / size)
            if f > 0.0:
                v += amp * f * (box_cells(s, t, size, fp, seed) - 0.5)
            size *= 0.25
            amp *= 0.8
        if kind == 0:  # facade: a grid of windows 1.4 m x 1.4 m on 3 m x 3.2 m bays
            f = fade(fp / 1.4)
            if f > 0.0:
                bs = s / 3.0
                bt = t / 3.2
                i = np.floor(bs)
                j = np.floor(bt)
                cover = overlap(bs, fp / 3.0, i + 0.27, i + 0.73) * overlap(bt, fp / 3.2, j + 0.3, j + 0.74)
                if cover > 0.0 and t > 1.0:
                    lit = cell(int(i), int(j), seed + 17)
                    cover *= f
                    v = (1.0 - cover) * v + cover * (25.0 + 200.0 * lit * lit)
        return v

    @nb.njit(cache=True, parallel=True)
    def render(origins, dirs, pix_index, pos, R, boxes, mats, room, has_room, ground_seed, sky, pix_angle, out):
        n = dirs.shape[0]
        sun0, sun1, _sun2 = 0.45, 0.3, 0.84
        for i in nb.prange(n):
            dx = R[0, 0] * dirs[i, 0] + R[0, 1] * dirs[i, 1] + R[0, 2] * dirs[i, 2]
            dy = R[1, 0] * dirs[i, 0] + R[1, 1] * dirs[i, 1] + R[1, 2] * dirs[i, 2]
            dz = R[2, 0] * dirs[i, 0] + R[2, 1] * dirs[i, 1] + R[2, 2] * dirs[i, 2]
            ox = pos[0] + R[0, 0] * origins[i, 0] + R[0, 1] * origins[i, 1] + R[0, 2] * origins[i, 2]
            oy = pos[1] + R[1, 0] * origins[i, 0] + R[1, 1] * origins[i, 1] + R[1, 2] * origins[i, 2]
            oz = pos[2] + R[2, 0] * origins[i, 0] + R[2, 1] * origins[i, 1] + R[2, 2] * origins[i, 2]
            best = 1e30
            axis = -1
            kind = 1
            base = 120.0
            seed = ground_seed
            if dz < -1e-12:
                best = -oz / dz
                axis = 2
            if has_room:
                tx = ((room[3] if dx > 0 else room[0]) - ox) / dx if abs(dx) > 1e-12 else 1e30
                ty = ((room[4] if dy > 0 else room[1]) - oy) / dy if abs(dy) > 1e-12 else 1e30
                tz = ((room[5] if dz > 0 else room[2]) - oz) / dz if abs(dz) > 1e-12 else 1e30
                te = min(tx, min(ty, tz))
                if te < best:
                    best = te
                    axis = 0 if te == tx else (1 if te == ty else 2)
                    kind = 1
                    base = 150.0 if axis != 2 else 110.0
                    seed = ground_seed + 1 + axis * 7 + (1 if (dx > 0 and axis == 0) or (dy > 0 and axis == 1) or (dz > 0 and axis == 2) else 0)
            for k in range(boxes.shape[0]):
                tmin = 1e-6
                tmax = best
                hit_axis = -1
                ok = True
                for a in range(3):
                    o = ox if a == 0 else (oy if a == 1 else oz)
                    d = dx if a == 0 else (dy if a == 1 else dz)
                    lo = boxes[k, a]
                    hi = boxes[k, a + 3]
                    if abs(d) < 1e-12:
                        if o < lo or o > hi:
                            ok = False
                            break
                    else:
                        t0 = (lo - o) / d
                        t1 = (hi - o) / d
                        if t0 > t1:
                            t0, t1 = t1, t0
                        if t0 > tmin:
                            tmin = t0
                            hit_axis = a
                        tmax = min(tmax, t1)
                        if tmin > tmax:
                            ok = False
                            break
                if ok and hit_axis >= 0 and tmin < best:
                    best = tmin
                    axis = hit_axis
                    kind = int(mats[k, 0])
                    base = mats[k, 1]
                    seed = int(mats[k, 2])
            if axis < 0:
                out[pix_index[i]] = sky
                continue
            hx = ox + best * dx
            hy = oy + best * dy
            hz = oz + best * dz
            dn = dx if axis == 0 else (dy if axis == 1 else dz)
            cosi = max(abs(dn), 0.1)
            fp = best * pix_angle / np.sqrt(cosi)
            if axis == 2:
                v = texture(hx, hy, 1, base, seed, fp)
                light = 0.85
            elif axis == 0:
                v = texture(hy, hz, kind, base, seed, fp)
                light = 0.7 + 0.3 * abs(sun0)
            else:
                v = texture(hx, hz, kind, base, seed, fp)
                light = 0.7 + 0.3 * abs(sun1)
            v = v * light
            out[pix_index[i]] = min(255.0, max(0.0, v))

    _KERNEL = render
    return render


class Renderer:
    """Renders frames of one world through one camera (rays precomputed once)."""

    def __init__(self, world: World, camera: HyperbolicCamera | None = None) -> None:
        self.camera = camera or default_camera()
        self.world = world
        mask = self.camera.valid_mask().ravel()
        v, u = np.mgrid[0 : self.camera.height, 0 : self.camera.width]
        px = np.stack([u.ravel(), v.ravel()], -1).astype(np.float64)[mask]
        self._origins, self._dirs = self.camera.pixel_rays(px)
        self._index = np.flatnonzero(mask).astype(np.int64)
        # angle subtended by one pixel, measured along the image radius at mid ring
        r = 0.5 * (self.camera.r_min + self.camera.r_max)
        _, d = self.camera.pixel_rays(np.array([[self.camera.cx + r, self.camera.cy], [self.camera.cx + r + 1, self.camera.cy]]))
        self._pix_angle = float(np.arccos(np.clip(d[0] @ d[1], -1, 1)))
        boxes = np.asarray(world.boxes, np.float64).reshape(-1, 6)
        self._boxes = np.ascontiguousarray(boxes)
        self._mats = np.ascontiguousarray(np.asarray(world.materials, np.float64).reshape(-1, 3))
        self._room = np.asarray(world.room if world.room is not None else np.zeros(6), np.float64)

    def render(self, position, rotation) -> np.ndarray:
        """Grey uint8 image of the world seen from a robot pose (position, rotation matrix)."""
        kernel = _kernel()
        out = np.zeros(self.camera.height * self.camera.width, np.float64)
        kernel(
            self._origins,
            self._dirs,
            self._index,
            np.asarray(position, np.float64),
            np.ascontiguousarray(rotation, np.float64),
            self._boxes,
            self._mats,
            self._room,
            self.world.room is not None,
            int(self.world.ground_seed),
            float(self.world.sky),
            self._pix_angle,
            out,
        )
        return np.round(out).astype(np.uint8).reshape(self.camera.height, self.camera.width)


def add_image_noise(image: np.ndarray, sigma: float, salt_pepper: float, rng: np.random.Generator) -> np.ndarray:
    """Gaussian noise (std ``sigma``) plus salt-and-pepper on a fraction of pixels (Sec. 2.2.2)."""
    out = image.astype(np.float64) + rng.normal(0.0, sigma, image.shape) if sigma > 0 else image.astype(np.float64)
    if salt_pepper > 0:
        m = rng.random(image.shape) < salt_pepper
        out[m] = np.where(rng.random(int(m.sum())) < 0.5, 0.0, 255.0)
    return np.clip(np.round(out), 0, 255).astype(np.uint8)


def _tum_lines(t: np.ndarray, p: np.ndarray, R: np.ndarray) -> str:
    from .so3 import matrix_to_quat

    q = matrix_to_quat(R)
    rows = np.column_stack([t, p, q])
    return "".join(" ".join(f"{x:.9f}" for x in row) + "\n" for row in rows)


def render_sequence(
    scenario: str | Scenario,
    out_dir: str | Path,
    *,
    camera: HyperbolicCamera | None = None,
    frames: int | None = None,
    noise_sigma: float = 0.0,
    salt_pepper: float = 0.0,
    imu_noise: ImuNoise | None = DEFAULT_IMU_NOISE,
    seed: int = 1,
    progress: bool = True,
) -> Path:
    """Render a scenario into ``out_dir`` (layout in the module docstring); returns the folder.

    ``frames`` limits the number of frames (tests, previews). Image noise is off by default.
    """
    import cv2
    import yaml

    from secplan.atomic import write_bytes, write_text
    from secplan.progress import counter

    sc = make_scenario(scenario, seed=seed) if isinstance(scenario, str) else scenario
    if frames is not None:
        if int(frames) < 1:
            raise InputError(f"frames: must be >= 1, got {frames}")
        sc.trajectory.duration = min(sc.trajectory.duration, (int(frames) - 1) / sc.fps)
    if noise_sigma < 0 or not (0 <= salt_pepper < 1):
        raise InputError("noise: sigma must be >= 0 and salt-and-pepper fraction in [0, 1)")
    cam = camera or default_camera()
    out = Path(out_dir)
    (out / "images").mkdir(parents=True, exist_ok=True)
    times = sc.frame_times()
    pos, rot = sc.trajectory.pose(times)
    renderer = Renderer(sc.world, cam)
    rng = np.random.default_rng(seed + 1000)
    with counter(f"rendering {sc.name}", len(times), enabled=progress) as advance:
        for k in range(len(times)):
            img = renderer.render(pos[k], rot[k])
            if noise_sigma > 0 or salt_pepper > 0:
                img = add_image_noise(img, noise_sigma, salt_pepper, rng)
            ok, buf = cv2.imencode(".png", img, [cv2.IMWRITE_PNG_COMPRESSION, 1])
            if not ok:  # pragma: no cover - OpenCV always encodes uint8 grey
                raise RuntimeError("PNG encoding failed")
            write_bytes(out / "images" / f"{k:06d}.png", buf.tobytes())
            advance()
    imu = synthesize_imu(sc.trajectory, sc.imu_rate, imu_noise, seed=seed + 2000)
    write_text(out / "times.txt", "".join(f"{k} {t:.9f}\n" for k, t in enumerate(times)))
    write_text(out / "groundtruth.txt", "# t x y z qx qy qz qw\n" + _tum_lines(times, pos, rot))
    imu_rows = np.column_stack([imu["t"], imu["acc"], imu["gyro"]])
    write_text(out / "imu.txt", "# t ax ay az gx gy gz\n" + "".join(" ".join(f"{x:.9f}" for x in r) + "\n" for r in imu_rows))
    v0 = true_motion(sc.trajectory, np.array([0.0]))[1][0]
    meta = {
        "camera": cam.to_dict(),
        "scenario": sc.name,
        "description": sc.description,
        "fps": sc.fps,
        "imu_rate": sc.imu_rate,
        "frames": len(times),
        "path_length": round(sc.trajectory.length(), 4),
        "initial_velocity": [float(x) for x in v0],
        "initial_position": [float(x) for x in pos[0]],
        "initial_quaternion": [float(x) for x in _quat(rot[0])],
        "image_noise": {"sigma": noise_sigma, "salt_pepper": salt_pepper},
        "imu_noise": None if imu_noise is None else dict(imu_noise.__dict__),
        "seed": seed,
    }
    write_text(out / "camera.yaml", yaml.safe_dump(meta, sort_keys=False))
    return out


def _quat(R: np.ndarray) -> np.ndarray:
    from .so3 import matrix_to_quat

    return matrix_to_quat(R)
