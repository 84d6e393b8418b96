"""Ground truth from the exact geometry of synthetic scenes: contacts, on/beside, blocked cones.

Definitions (docs/geometry.md gives the reasons):

* A translation of object A by ``t d`` (``t > 0``, ``d`` a unit vector) makes A overlap B
  exactly when ``t d`` lies inside the Minkowski difference ``B - A = {b - a}``. For convex
  parts this difference is the convex hull of all vertex differences, so it is exact for
  the polyhedra the camera sees.
* **Blocked direction** for the ordered pair (A, B): a ``d`` along which a straight motion
  of A, of any length, makes the *interiors* of A and B overlap. Grazing motions (sliding
  along the contact plane) are free. Objects made of several convex parts block ``d``
  when any pair of their parts does.
* **Touching**: the clouds' objects are at distance zero (the origin lies on the
  Minkowski difference); **distance**: the distance from the origin to it.
* **On / beside** for a touching pair: the mean of A's blocked directions (sampled evenly
  on the sphere) points within 45 degrees of straight down: "A on B"; of straight up:
  "B on A"; otherwise "A beside B".
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .cones import fibonacci_sphere
from .synthetic import Scene, SceneObject

TOUCH_TOL = 1e-7  # metres: contacts in the generator are exact up to float rounding
_COS45 = np.cos(np.radians(45.0))


@dataclass
class _Difference:
    """The Minkowski difference B_j - A_i of two convex parts, as hull facets."""

    normals: np.ndarray  # (F, 3) outward unit normals
    offsets: np.ndarray  # (F,) inside: normals @ x + offsets <= 0
    vertices: np.ndarray


def _difference(va: np.ndarray, vb: np.ndarray) -> _Difference:
    from scipy.spatial import ConvexHull

    diff = (vb[None, :, :] - va[:, None, :]).reshape(-1, 3)
    hull = ConvexHull(diff)
    eq = hull.equations
    return _Difference(eq[:, :3], eq[:, 3], diff[hull.vertices])


def _distance_to_hull(d: _Difference) -> float:
    """Distance from the origin to the convex hull (0 when inside or on it)."""
    if np.max(d.offsets) <= TOUCH_TOL:
        return 0.0
    from scipy.optimize import nnls

    V = d.vertices
    big = 1e3
    A = np.vstack([V.T, np.full((1, len(V)), big)])
    b = np.concatenate([np.zeros(3), [big]])
    lam, _ = nnls(A, b, maxiter=50 * len(V))
    lam = lam / max(lam.sum(), 1e-12)
    return float(np.linalg.norm(lam @ V))


def _blocked_by(d: _Difference, dirs: np.ndarray, eps: float = 1e-9) -> np.ndarray:
    """Which unit ``dirs`` send the origin into the hull's interior along the ray t > 0."""
    a = dirs @ d.normals.T  # (M, F)
    b = -d.offsets[None, :] - eps  # t * a < b for every facet
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = b / a
    lower = np.where(a < -1e-12, ratio, -np.inf).max(axis=1)
    upper = np.where(a > 1e-12, ratio, np.inf).min(axis=1)
    flat_ok = np.all((np.abs(a) > 1e-12) | (b > 0), axis=1)
    return flat_ok & (np.maximum(lower, 0.0) < upper)


class PairTruth:
    """Exact answers for the ordered pair (A, B) of a synthetic scene."""

    def __init__(self, a: SceneObject, b: SceneObject) -> None:
        self.a, self.b = a, b
        self._parts = [_difference(pa.vertices, pb.vertices) for pa in a.parts for pb in b.parts]

    @cached_property
    def distance(self) -> float:
        """Smallest distance between the two objects (metres)."""
        return min(_distance_to_hull(d) for d in self._parts)

    @property
    def touching(self) -> bool:
        """Whether the objects touch."""
        return self.distance <= TOUCH_TOL

    def blocked(self, directions: np.ndarray) -> np.ndarray:
        """Mask of the unit ``directions`` in which A cannot move without overlapping B."""
        dirs = np.atleast_2d(np.asarray(directions, dtype=float))
        out = np.zeros(len(dirs), dtype=bool)
        for d in self._parts:
            out |= _blocked_by(d, dirs)
        return out

    @cached_property
    def blocked_samples(self) -> np.ndarray:
        """The blocked mask over the standard 4,000-direction Fibonacci lattice."""
        return self.blocked(fibonacci_sphere(4000))

    @cached_property
    def axis(self) -> np.ndarray | None:
        """Unit mean of the blocked directions (the cone's centre), or None if none."""
        grid = fibonacci_sphere(4000)
        m = self.blocked_samples
        if not m.any():
            return None
        v = grid[m].mean(axis=0)
        n = np.linalg.norm(v)
        return v / n if n > 1e-9 else None

    @cached_property
    def half_angle_deg(self) -> float:
        """Half-angle of the smallest cone around :attr:`axis` holding every blocked sample."""
        if self.axis is None:
            return 0.0
        grid = fibonacci_sphere(4000)[self.blocked_samples]
        return float(np.degrees(np.arccos(np.clip(grid @ self.axis, -1, 1)).max()))

    @property
    def relation(self) -> str | None:
        """"on" (A on B), "under" (B on A), "beside", or None when not touching."""
        if not self.touching:
            return None
        ax = self.axis
        if ax is None:
            return "beside"
        if ax[2] <= -_COS45:
            return "on"
        if ax[2] >= _COS45:
            return "under"
        return "beside"


def scene_truth(scene: Scene, *, radius: float = 0.10) -> dict[tuple[str, str], PairTruth]:
    """Exact truth for every ordered pair of objects within ``radius`` of each other."""
    out: dict[tuple[str, str], PairTruth] = {}
    objs = scene.objects
    boxes = [(o.vertices.min(axis=0), o.vertices.max(axis=0)) for o in objs]
    for i, a in enumerate(objs):
        for j, b in enumerate(objs):
            if i >= j:
                continue
            lo = np.maximum(boxes[i][0], boxes[j][0])
            hi = np.minimum(boxes[i][1], boxes[j][1])
            if np.linalg.norm(np.clip(lo - hi, 0, None)) > radius:
                continue
            ab = PairTruth(a, b)
            if ab.distance > radius:
                continue
            out[(a.name, b.name)] = ab
            out[(b.name, a.name)] = PairTruth(b, a)
    return out


def relation_strings(truth: dict[tuple[str, str], PairTruth]) -> set[str]:
    """The scene-file relation strings the truth implies ("A on B", "A beside B" sorted)."""
    rels: set[str] = set()
    for (a, b), t in truth.items():
        r = t.relation
        if r == "on":
            rels.add(f"{a} on {b}")
        elif r == "beside":
            x, y = sorted((a, b))
            rels.add(f"{x} beside {y}")
    return rels
