"""Omnidirectional camera models of EVO (thesis Sec. 2.2.3, "Camera calibration").

Two models map between pixels and viewing rays of a catadioptric camera (an upward looking
pinhole camera under a mirror):

* :class:`HyperbolicCamera` - the physical model of the thesis: a hyperbolic mirror
  ``z^2/a^2 - rho^2/b^2 = 1`` (Eq. 2.12, upper sheet) whose focal points ``F1 = (0, 0, +eps)``
  and ``F2 = (0, 0, -eps)`` lie ``2 eps = 2 sqrt(a^2 + b^2)`` apart. The robot position is the
  midpoint of the focal points (the origin of the robot frame), the camera's pinhole sits in
  ``F2``. ``image_to_world`` is the transformation T_H (pixel and distance -> point), and
  ``world_to_image`` its inverse T_H^-1 (Eq. 2.13). The thesis' scale factor ``s = r / r'``
  (mirror radius over image radius) is :meth:`HyperbolicCamera.scale_factor`; here it follows
  from the pinhole in F2 instead of being a free constant, which makes the model an exact
  single-viewpoint camera (every reflected ray passes through F1).
* :class:`PolynomialCamera` - Scaramuzza's model of Eq. 2.11: pixel ``(u, v)`` relative to the
  image centre looks along ``(u, v, a0 + a1 p + ... + an p^n)`` with ``p = sqrt(u^2 + v^2)``.
  :func:`fit_polynomial_camera` "calibrates" a0..an against a hyperbolic camera.

Conventions: robot frame x forward, y left, z up; image column ``u`` grows with robot ``x``
and row ``v`` with robot ``y`` (the picture is the view from above, as in the thesis'
Fig. 2.9b). Pixels are float ``(u, v)`` = (column, row) as OpenCV uses them.

Dewarping (thesis Fig. 2.7 c) to a cylindrical panorama or a virtual pinhole view is done
with precomputed ``cv2.remap`` tables from :func:`cylindrical_maps` / :func:`perspective_maps`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from secplan.errors import InputError

__all__ = [
    "HyperbolicCamera",
    "PolynomialCamera",
    "cylindrical_maps",
    "default_camera",
    "dewarp",
    "fit_polynomial_camera",
    "perspective_maps",
]


def _as_points(name: str, value, width: int) -> np.ndarray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != width:
        raise InputError(f"{name}: expected an array of shape (..., {width}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name}: contains NaN or infinite values")
    return arr


@dataclass(frozen=True)
class HyperbolicCamera:
    """Catadioptric camera with a hyperbolic mirror and a pinhole in the lower focus F2.

    Parameters are in metres (``a``, ``b``) and pixels (``focal``, ``cx``, ``cy``, radii).
    ``r_min`` and ``r_max`` bound the usable ring of the image: inside ``r_min`` the camera
    sees itself, outside ``r_max`` the mirror ends.
    """

    a: float = 0.03
    b: float = 0.04
    focal: float = 250.0
    cx: float = 239.5
    cy: float = 239.5
    width: int = 480
    height: int = 480
    r_min: float = 28.0
    r_max: float = 236.0

    def __post_init__(self) -> None:
        for name in ("a", "b", "focal", "r_max"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise InputError(f"camera.{name}: must be a positive number, got {value!r}")
        if not (0 <= self.r_min < self.r_max):
            raise InputError(f"camera.r_min: must satisfy 0 <= r_min < r_max, got {self.r_min}")
        if self.r_max / self.focal >= self.b / self.a:
            raise InputError(
                "camera.r_max: rays at this radius miss the mirror (need r_max/focal < b/a)"
            )

    @property
    def eps(self) -> float:
        """Half the distance between the focal points, sqrt(a^2 + b^2)."""
        return float(np.hypot(self.a, self.b))

    @property
    def viewpoint(self) -> np.ndarray:
        """The single effective viewpoint F1 in the robot frame."""
        return np.array([0.0, 0.0, self.eps])

    # -- pixel -> ray --------------------------------------------------------------------
    def _mirror_points(self, pixels: np.ndarray) -> np.ndarray:
        """Where the pinhole ray of each pixel meets the mirror (robot frame)."""
        x = (pixels[..., 0] - self.cx) / self.focal
        y = (pixels[..., 1] - self.cy) / self.focal
        k = np.hypot(x, y)
        # ray F2 + lam (x, y, 1); upper-sheet root of the mirror equation (see docs/evo.md)
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = self.b**2 / (self.eps - self.a * np.sqrt(1.0 + k * k))
        return np.stack([lam * x, lam * y, lam - self.eps], axis=-1)

    def scale_factor(self, pixels) -> np.ndarray:
        """The thesis' ``s = r / r'``: mirror radius (m) per image radius (px) of each pixel."""
        px = _as_points("pixels", pixels, 2)
        m = self._mirror_points(px)
        r_img = np.hypot(px[..., 0] - self.cx, px[..., 1] - self.cy)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(r_img > 0, np.hypot(m[..., 0], m[..., 1]) / r_img, np.nan)

    def pixel_rays(self, pixels) -> tuple[np.ndarray, np.ndarray]:
        """Reflection point on the mirror and unit direction e_H towards the object.

        Returns ``(mirror_points, directions)``, both ``(..., 3)`` in the robot frame.
        """
        px = _as_points("pixels", pixels, 2)
        m = self._mirror_points(px)
        d = m - self.viewpoint
        d /= np.linalg.norm(d, axis=-1, keepdims=True)
        return m, d

    def image_to_world(self, pixels, distance, position=None, rotation=None) -> np.ndarray:
        """T_H: the point seen at ``pixels`` that lies ``distance`` metres past the mirror.

        ``o = c + R (m + d e_H)`` with the robot position ``c`` and orientation ``R``
        (defaults: origin, identity).
        """
        m, e = self.pixel_rays(pixels)
        d = np.asarray(distance, dtype=np.float64)[..., None]
        pts = m + d * e
        if rotation is not None:
            pts = pts @ np.asarray(rotation, dtype=np.float64).T
        if position is not None:
            pts = pts + np.asarray(position, dtype=np.float64)
        return pts

    # -- point -> pixel ------------------------------------------------------------------
    def world_to_image(self, points, position=None, rotation=None) -> tuple[np.ndarray, np.ndarray]:
        """T_H^-1: pixel of each point and whether it lies in the usable ring of the image.

        Points are rotated into the robot frame first (``R^T (o - c)``), as the thesis says.
        """
        p = _as_points("points", points, 3)
        if position is not None:
            p = p - np.asarray(position, dtype=np.float64)
        if rotation is not None:
            p = p @ np.asarray(rotation, dtype=np.float64)
        return self._project_robot(p)

    def _project_robot(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        v = p - self.viewpoint
        n = np.linalg.norm(v, axis=-1)
        with np.errstate(divide="ignore", invalid="ignore"):
            uz = v[..., 2] / n
            e = self.eps / self.a
            # focal-polar form of the hyperbola: distance F1 -> mirror along the ray
            t = (self.b**2 / self.a) / (1.0 - e * uz)
            mx = t * v[..., 0] / n
            my = t * v[..., 1] / n
            mz = self.eps + t * uz
            h = mz + self.eps
            u = self.cx + self.focal * mx / h
            w = self.cy + self.focal * my / h
        px = np.stack([u, w], axis=-1)
        r = np.hypot(u - self.cx, w - self.cy)
        ok = (n > 1e-12) & (t > 0) & np.isfinite(r) & (r >= self.r_min) & (r <= self.r_max)
        return px, ok

    def ray_to_image(self, directions) -> tuple[np.ndarray, np.ndarray]:
        """Pixel of each viewing direction from the viewpoint F1 (robot frame)."""
        d = _as_points("directions", directions, 3)
        return self._project_robot(self.viewpoint + d)

    def valid_mask(self) -> np.ndarray:
        """Boolean image of the pixels that look at the world (usable ring)."""
        v, u = np.mgrid[0 : self.height, 0 : self.width]
        r = np.hypot(u - self.cx, v - self.cy)
        return (r >= self.r_min) & (r <= self.r_max)

    def elevation_range_deg(self) -> tuple[float, float]:
        """Elevation (deg above the horizon) seen at ``r_min`` and at ``r_max``."""
        _, d = self.pixel_rays(np.array([[self.cx + self.r_min, self.cy], [self.cx + self.r_max, self.cy]]))
        el = np.degrees(np.arcsin(np.clip(d[:, 2], -1, 1)))
        return float(el[0]), float(el[1])

    def to_dict(self) -> dict:
        """Plain parameters for camera.yaml."""
        return {
            "model": "hyperbolic",
            "a": self.a,
            "b": self.b,
            "focal": self.focal,
            "cx": self.cx,
            "cy": self.cy,
            "width": self.width,
            "height": self.height,
            "r_min": self.r_min,
            "r_max": self.r_max,
        }

    @classmethod
    def from_dict(cls, data: dict, where: str = "camera") -> HyperbolicCamera:
        """Inverse of :meth:`to_dict`; a wrong field raises :class:`InputError`."""
        if not isinstance(data, dict) or data.get("model") != "hyperbolic":
            raise InputError(f"{where}: expected a mapping with model: hyperbolic")
        kwargs = {}
        for name in ("a", "b", "focal", "cx", "cy", "width", "height", "r_min", "r_max"):
            if name not in data:
                raise InputError(f"{where}.{name}: missing")
            try:
                kwargs[name] = int(data[name]) if name in ("width", "height") else float(data[name])
            except (TypeError, ValueError):
                raise InputError(f"{where}.{name}: not a number: {data[name]!r}") from None
        return cls(**kwargs)


def default_camera() -> HyperbolicCamera:
    """The 480 x 480 px camera used by the synthetic benchmark (thesis Sec. 2.2.1)."""
    return HyperbolicCamera()


@dataclass(frozen=True)
class PolynomialCamera:
    """Scaramuzza's omnidirectional model (thesis Eq. 2.11).

    ``coeffs`` are a0..an (a0 < 0 here: the image centre looks straight down), ``cx, cy`` the
    image centre. Directions point from the single viewpoint.
    """

    coeffs: tuple[float, ...]
    cx: float = 239.5
    cy: float = 239.5
    r_max: float = 236.0
    _inv: np.ndarray = field(default=None, repr=False, compare=False)  # type: ignore[assignment]

    def __post_init__(self) -> None:
        c = np.asarray(self.coeffs, dtype=np.float64)
        if c.ndim != 1 or c.size < 2 or not np.all(np.isfinite(c)):
            raise InputError("coeffs: need at least two finite coefficients a0, a1, ...")
        if c[0] >= 0:
            raise InputError("coeffs: a0 must be negative (the centre pixel looks downwards)")

    def _f(self, p: np.ndarray) -> np.ndarray:
        return np.polynomial.polynomial.polyval(p, np.asarray(self.coeffs))

    def pixel_to_ray(self, pixels) -> np.ndarray:
        """Unit direction of each pixel (Eq. 2.11 normalised)."""
        px = _as_points("pixels", pixels, 2)
        u = px[..., 0] - self.cx
        v = px[..., 1] - self.cy
        d = np.stack([u, v, self._f(np.hypot(u, v))], axis=-1)
        return d / np.linalg.norm(d, axis=-1, keepdims=True)

    def ray_to_image(self, directions, iterations: int = 30) -> np.ndarray:
        """Pixel of each direction: solves ``f(p) / p = z / rho`` for the radius p (Newton)."""
        d = _as_points("directions", directions, 3)
        rho = np.hypot(d[..., 0], d[..., 1])
        c = np.asarray(self.coeffs)
        dc = np.polynomial.polynomial.polyder(c)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = d[..., 2] / rho  # want g(p) = f(p) - slope * p = 0
        # initial guess from a dense table, then Newton to machine precision
        grid = np.linspace(1e-6, self.r_max * 1.05, 2048)
        ratio = self._f(grid) / grid  # increasing in p for a valid model
        p = np.interp(slope, ratio, grid)
        for _ in range(iterations):
            g = self._f(p) - slope * p
            dg = np.polynomial.polynomial.polyval(p, dc) - slope
            step = g / dg
            p = p - step
            if np.all(np.abs(step[np.isfinite(step)]) < 1e-12):
                break
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.cx + p * d[..., 0] / rho
            v = self.cy + p * d[..., 1] / rho
        centre = rho < 1e-15
        u = np.where(centre, self.cx, u)
        v = np.where(centre, self.cy, v)
        return np.stack([u, v], axis=-1)


def fit_polynomial_camera(camera: HyperbolicCamera, degree: int = 4, samples: int = 400) -> PolynomialCamera:
    """Calibrate a0..an of Eq. 2.11 against a hyperbolic camera by linear least squares.

    Every sample radius p gives one linear equation ``f(p) = p * z / rho`` from the exact
    ray of that pixel - the same equations a checkerboard calibration would collect.
    """
    if not (1 <= int(degree) <= 10):
        raise InputError(f"degree: must be between 1 and 10, got {degree}")
    p = np.linspace(max(camera.r_min * 0.5, 1.0), camera.r_max, samples)
    _, d = camera.pixel_rays(np.stack([camera.cx + p, np.full_like(p, camera.cy)], axis=-1))
    target = p * d[:, 2] / d[:, 0]
    scale = float(camera.r_max)  # fit in p / r_max for a well-conditioned Vandermonde matrix
    vander = np.vander(p / scale, int(degree) + 1, increasing=True)
    coeffs, *_ = np.linalg.lstsq(vander, target, rcond=None)
    coeffs = coeffs / scale ** np.arange(int(degree) + 1)
    return PolynomialCamera(tuple(float(c) for c in coeffs), camera.cx, camera.cy, camera.r_max)


# -- dewarping -------------------------------------------------------------------------------
def cylindrical_maps(
    camera: HyperbolicCamera, width: int = 720, height: int = 160, elevation_deg: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """``cv2.remap`` tables for a cylindrical panorama (column = azimuth, row = elevation).

    Column 0 looks along robot +x, azimuth grows to the left (+y); row 0 is the top.
    """
    if width < 8 or height < 8:
        raise InputError(f"panorama size: width and height must be >= 8, got {width}x{height}")
    lo, hi = elevation_deg if elevation_deg is not None else camera.elevation_range_deg()
    az = np.arange(width) * (2 * np.pi / width)
    # uniform in tan(elevation): the projection onto a cylinder
    h = np.linspace(np.tan(np.radians(hi)), np.tan(np.radians(lo)), height)
    A, H = np.meshgrid(az, h)
    d = np.stack([np.cos(A), np.sin(A), H], axis=-1)
    px, ok = camera.ray_to_image(d)
    mx = np.where(ok, px[..., 0], -1).astype(np.float32)
    my = np.where(ok, px[..., 1], -1).astype(np.float32)
    return mx, my


def perspective_maps(
    camera: HyperbolicCamera, yaw_deg: float = 0.0, fov_deg: float = 90.0, size: int = 240
) -> tuple[tuple[np.ndarray, np.ndarray], np.ndarray]:
    """``cv2.remap`` tables for a virtual horizontal pinhole camera and its matrix K.

    The virtual camera looks along robot azimuth ``yaw_deg`` (OpenCV axes: z forward,
    x right, y down); it lets standard perspective pipelines run on the omnidirectional image.
    """
    if not (10.0 <= fov_deg <= 150.0):
        raise InputError(f"fov_deg: must be in [10, 150], got {fov_deg}")
    f = (size / 2) / np.tan(np.radians(fov_deg) / 2)
    K = np.array([[f, 0, (size - 1) / 2], [0, f, (size - 1) / 2], [0, 0, 1.0]])
    v, u = np.mgrid[0:size, 0:size].astype(np.float64)
    xc = (u - K[0, 2]) / f
    yc = (v - K[1, 2]) / f
    cam = np.stack([xc, yc, np.ones_like(xc)], axis=-1)
    Rcr = camera_to_robot(yaw_deg)
    d = cam @ Rcr.T
    px, ok = camera.ray_to_image(d)
    mx = np.where(ok, px[..., 0], -1).astype(np.float32)
    my = np.where(ok, px[..., 1], -1).astype(np.float32)
    return (mx, my), K


def camera_to_robot(yaw_deg: float = 0.0) -> np.ndarray:
    """Rotation from OpenCV camera axes (z fwd, x right, y down) to robot axes at a yaw."""
    base = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # columns: x,y,z cam in robot
    c, s = np.cos(np.radians(yaw_deg)), np.sin(np.radians(yaw_deg))
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return Rz @ base


def dewarp(image: np.ndarray, maps: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """Apply remap tables from :func:`cylindrical_maps` or :func:`perspective_maps`."""
    import cv2

    img = np.asarray(image)
    if img.ndim not in (2, 3):
        raise InputError(f"image: expected a 2-D or 3-D array, got shape {img.shape}")
    return cv2.remap(img, maps[0], maps[1], cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
