"""Sets of directions on the unit sphere: unions of cones and the free direction they leave.

The geometric reasoning of the thesis (Sec. 3.2.3) ends with "a half sphere around each
resulting cluster is spawned ... the union of all spheres points to the blocked directions".
This module holds that last step and nothing else: a blocked region is a union of cones
``{d : angle(d, axis_i) < half_angle_i}``, and the recommended free direction is the one
farthest (in angle) from every blocked cone.

Only numpy is needed here.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from secplan.errors import InputError

UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class BlockedCone:
    """One cone of blocked directions: moving along any ``d`` inside it makes A touch B.

    ``direction`` is a unit vector, ``half_angle_deg`` the cone's half-angle in degrees
    (90 is the thesis's half sphere), ``weight`` the share of the contact points whose
    directions fell into this cluster.
    """

    direction: np.ndarray
    half_angle_deg: float
    weight: float = 1.0

    def as_dict(self) -> dict:
        """Plain data for JSON/YAML (lists of floats, rounded to 1e-4)."""
        return {
            "direction": [round(float(x), 4) for x in self.direction],
            "half_angle_deg": round(float(self.half_angle_deg), 2),
        }


def unit(vectors: np.ndarray, *, name: str = "vectors") -> np.ndarray:
    """Normalise rows (or one vector) to unit length; zero-length rows are an error."""
    v = np.asarray(vectors, dtype=float)
    norms = np.linalg.norm(v, axis=-1, keepdims=True)
    if np.any(norms < 1e-12) or not np.all(np.isfinite(norms)):
        raise InputError(f"{name}: zero-length or non-finite direction")
    return v / norms


@lru_cache(maxsize=8)
def _fibonacci(n: int) -> np.ndarray:
    i = np.arange(n, dtype=float) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(np.clip(1.0 - z * z, 0.0, None))
    phi = np.pi * (3.0 - np.sqrt(5.0)) * i
    out = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    out.setflags(write=False)
    return out


def fibonacci_sphere(n: int = 2000) -> np.ndarray:
    """``n`` nearly evenly spread unit vectors (a Fibonacci lattice), shape ``(n, 3)``.

    The mean spacing is about ``sqrt(4*pi/n)`` radians: 4.5 degrees for n=2000.

    >>> d = fibonacci_sphere(100)
    >>> d.shape, bool(np.allclose(np.linalg.norm(d, axis=1), 1.0))
    ((100, 3), True)
    """
    if int(n) < 1:
        raise InputError(f"n: need at least one direction, got {n}")
    return _fibonacci(int(n))


def _axes_and_cosines(cones: list[BlockedCone] | tuple[BlockedCone, ...]):
    axes = np.array([c.direction for c in cones], dtype=float).reshape(-1, 3)
    half = np.radians(np.array([c.half_angle_deg for c in cones], dtype=float))
    return axes, half


def in_union(directions: np.ndarray, cones) -> np.ndarray:
    """Boolean mask: which of ``directions`` (unit rows) lie strictly inside some cone."""
    d = np.atleast_2d(np.asarray(directions, dtype=float))
    if len(cones) == 0:
        return np.zeros(len(d), dtype=bool)
    axes, half = _axes_and_cosines(cones)
    angles = np.arccos(np.clip(d @ axes.T, -1.0, 1.0))
    return np.any(angles < half[None, :], axis=1)


def clearance(directions: np.ndarray, cones) -> np.ndarray:
    """Angle (radians) from each direction to the nearest blocked cone's boundary.

    Positive: the direction is free with that much room; negative: it is blocked, and the
    magnitude says how deep inside a cone it lies. With no cones every direction has
    clearance pi.
    """
    d = np.atleast_2d(np.asarray(directions, dtype=float))
    if len(cones) == 0:
        return np.full(len(d), np.pi)
    axes, half = _axes_and_cosines(cones)
    cos = np.clip(d @ axes.T, -1.0, 1.0)
    if np.all(half == half[0]):
        # equal cones (the usual case): the nearest boundary belongs to the nearest axis,
        # and arccos is decreasing, so one arccos per direction gives the same numbers
        return np.arccos(np.max(cos, axis=1)) - half[0]
    return np.min(np.arccos(cos) - half[None, :], axis=1)


def free_direction(cones, *, samples: int = 2000, prefer: np.ndarray = UP) -> tuple[np.ndarray, float]:
    """The direction with the largest angular clearance from all blocked cones.

    Returns ``(direction, clearance_deg)``. The clearance is negative when the cones cover
    the whole sphere; the direction is then the least deeply blocked one. A tiny bonus for
    ``prefer`` (world up by default: hands usually approach from above) breaks ties, so
    that an object with nothing around it gets ``prefer`` itself.

    The search is a sweep over a Fibonacci lattice followed by three rounds of local
    refinement, each on a finer spiral inside a shrinking cap around the best direction.
    """
    prefer = unit(prefer, name="prefer")
    if len(cones) == 0:
        return prefer.copy(), 180.0
    grid = fibonacci_sphere(samples)
    score = clearance(grid, cones) + 1e-4 * (grid @ prefer)
    best = grid[int(np.argmax(score))]
    step = np.sqrt(4.0 * np.pi / samples)
    for _ in range(3):
        cand = np.vstack([best, (_rotate_z_to(best) @ _cap(2.0 * step, 150).T).T])
        s = clearance(cand, cones) + 1e-4 * (cand @ prefer)
        best = cand[int(np.argmax(s))]
        step /= 4.0
    return best / np.linalg.norm(best), float(np.degrees(clearance(best, cones)[0]))


def _cap(radius: float, m: int) -> np.ndarray:
    """``m`` directions spread evenly over the cap of angular ``radius`` around +z."""
    i = np.arange(m, dtype=float) + 0.5
    theta = radius * np.sqrt(i / m)
    phi = np.pi * (3.0 - np.sqrt(5.0)) * i
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=1)


def _rotate_z_to(target: np.ndarray) -> np.ndarray:
    """A rotation matrix taking +z onto ``target`` (unit): the shortest-arc rotation."""
    from scipy.spatial.transform import Rotation

    rot, _ = Rotation.align_vectors(np.atleast_2d(target), [[0.0, 0.0, 1.0]])
    return rot.as_matrix()
