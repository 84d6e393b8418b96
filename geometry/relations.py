"""From per-object point clouds to a scene graph with poses: an Enriched SEM (thesis Eq. 3.2).

``perceive`` decides, for every pair of objects within the neighbourhood radius:

* **touching** - the robust gap between the clouds (third-smallest nearest-neighbour
  distance) is at most ``max(2.5 x point spacing, 4 x combined noise)``; the noise comes
  from the clouds themselves (RMS distance to local planes), so the threshold follows the
  sensor;
* **on / beside** - from the blocked directions: when the mean contact direction from A to
  B points within 45 degrees of straight down and A's bottom is not below B's top around
  A, "A on B"; within 45 degrees of straight up (and the heights agree), "B on A";
  otherwise "A beside B" - except that nothing stands beside the support plane: an
  object touching it with its bottom at the plane's height rests on it;
* **gravity completion** - nothing floats: an object that no "on" relation holds up rests
  on the object standing around it (a knife in a block) or else on the one with the
  highest points around its footprint among those wholly below it, however large the
  visible gap (the part in between is hidden from the camera);
* **hidden side contacts** - two objects on the same object, with no relation between
  them, touch beside when their outlines seen from above (convex hulls in x, y) come
  within the touching threshold: resting under gravity, an object fills the column
  under its visible outline, and a contact behind an object is seen by no camera;
* **the support** - named in ``supports``; else the object whose cloud is a level plane
  (RANSAC, >= 80 % inliers, normal within 15 degrees of z) with the largest area, lying
  below the others; else a level plane found by RANSAC in the unlabelled background
  points, written as an extra object ``table``.

Every pair within the radius also gets ESEC pose vectors for both orders: relation ``T``
or ``N``, the blocked cones and the free approach direction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import yaml

from secplan.errors import InputError
from secplan.sec.scene import NAME_RE, floating

from .pointcloud_io import box_mask, validate_points, voxel_downsample
from .reasoning import (
    DEFAULT_RADIUS,
    Cloud,
    PairDirections,
    blocked_directions,
    mirror,
    prepare_cloud,
)

DEFAULT_VOXEL = 0.003
_COS45 = np.cos(np.radians(45.0))
_LEVEL_COS = np.cos(np.radians(15.0))


@dataclass
class Perception:
    """What ``perceive`` found: the scene dictionary plus per-pair details."""

    scene: dict
    pairs: dict[tuple[str, str], PairDirections] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)

    def to_yaml(self) -> str:
        """The scene file text (relation strings always quoted)."""
        return dump_scene(self.scene)


def touch_threshold(result: PairDirections) -> float:
    """The largest gap (metres) still read as touching for this pair's clouds."""
    return max(2.5 * result.spacing, 4.0 * result.noise)


def classify(result: PairDirections, a: Cloud, b: Cloud, *, b_is_support: bool = False) -> str | None:
    """"on" (A on B), "under" (B on A), "beside", or None (not touching).

    ``b_is_support``: B is the scene's support plane. Nothing stands *beside* a table top:
    a touching object whose lowest points lie at or above the plane's height under it
    rests on it, whatever the contact directions say (a cup's foot seen from the side
    gives horizontal directions towards the table points next to it).
    """
    if not result.within_radius or result.gap > touch_threshold(result):
        return None
    axis = result.contact_axis
    slack = max(0.01, 3.0 * result.noise)
    # "A on B" needs A's lowest points at (or above) B's top around A, not just above
    # B's bottom: a mug behind a low crate, its foot hidden, shows a rim above the crate
    # and downward contact directions, but its bottom lies below the crate's top
    if axis is not None and axis[2] <= -_COS45 and a.bottom >= _top_or_bottom(a, b) - slack:
        return "on"
    if axis is not None and axis[2] >= _COS45 and b.bottom >= _top_or_bottom(b, a) - slack:
        return "under"
    if b_is_support:
        top = top_under(a, b)
        if top is not None and a.bottom >= top - 3.0 * result.noise:
            return "on"
    return "beside"


def _top_or_bottom(a: Cloud, b: Cloud) -> float:
    """B's top around A, or B's bottom when B has no points around A's footprint."""
    top = top_under(a, b)
    return b.bottom if top is None else top


def footprint_mask(a: Cloud, points: np.ndarray) -> np.ndarray:
    """Which ``points`` lie over A's footprint: its box in x and y, grown by 2 cm or a
    quarter of its width (the part right under an object is hidden by the object itself,
    so the points around it have to stand in for it)."""
    lo, hi = a.bounds
    grow = max(0.02, 0.25 * float(np.max(hi[:2] - lo[:2])))
    x, y = points[:, 0], points[:, 1]
    return (x >= lo[0] - grow) & (x <= hi[0] + grow) & (y >= lo[1] - grow) & (y <= hi[1] + grow)


def top_under(a: Cloud, b: Cloud) -> float | None:
    """Height of B's top around A's footprint (98th percentile of z), None if B is not there."""
    under = footprint_mask(a, b.points)
    if under.sum() < 5:
        return None
    return float(np.percentile(b.points[under, 2], 98.0))


def level_plane(points: np.ndarray, *, threshold: float, seed: int = 0):
    """RANSAC plane (open3d): ``(normal, offset, inlier_share)`` with the normal facing up."""
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    o3d.utility.random.seed(seed)
    (a, b, c, d), inliers = pcd.segment_plane(float(threshold), 3, 200)
    n = np.array([a, b, c])
    norm = np.linalg.norm(n)
    n, d = n / norm, d / norm
    if n[2] < 0:
        n, d = -n, -d
    return n, d, len(inliers) / len(points), np.asarray(inliers)


def find_support(clouds: dict[str, np.ndarray], *, seed: int = 0) -> str | None:
    """Name of the object whose cloud is the supporting plane, or None.

    Candidates are flat (the cloud's thinnest principal axis under 5 % of its widest) and
    level; RANSAC (open3d, 5 mm threshold, widened to three robust standard deviations of
    the residuals, at most 15 mm, for noisy clouds) must put >= 80 % of the points on one plane
    whose normal lies within 15 degrees of z, no higher than 2 cm above the lowest point of
    every other object. The widest such cloud wins.
    """
    bottoms = {n: float(np.percentile(p[:, 2], 2.0)) for n, p in clouds.items()}
    best, best_area = None, 0.0
    for name, pts in clouds.items():
        if len(pts) < 50:
            continue
        sample = pts[:: max(1, len(pts) // 2000)]
        sv = np.linalg.svd(sample - sample.mean(axis=0), compute_uv=False)
        if sv[2] > 0.05 * sv[0]:
            continue
        n, d, share, _ = level_plane(pts, threshold=0.005, seed=seed)
        if share < 0.8:  # noisier than 5 mm? measure the spread about that plane and retry
            resid = np.abs(pts @ n + d)
            thr = min(0.015, max(0.005, 3.0 * 1.4826 * float(np.median(resid))))
            share = float(np.mean(resid <= thr))
        if share < 0.8 or n[2] < _LEVEL_COS:
            continue
        lowest_other = min((z for m, z in bottoms.items() if m != name), default=np.inf)
        if -d > lowest_other + 0.02:  # plane n . x + d = 0 with n ~ z: height -d
            continue
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        area = float((hi[0] - lo[0]) * (hi[1] - lo[1]))
        if area > best_area:
            best, best_area = name, area
    return best


def perceive(
    clouds: dict[str, np.ndarray],
    *,
    supports: list[str] | None = None,
    background: np.ndarray | None = None,
    radius: float = DEFAULT_RADIUS,
    voxel: float = DEFAULT_VOXEL,
    method: str = "hybrid",
    k: int = 8,
    progress=None,
) -> Perception:
    """Turn named object clouds (metres, world frame, z up) into a scene with ESEC poses.

    ``supports`` names the support objects; when omitted the support is detected (see the
    module docstring). ``background`` is optional unlabelled points where a table may be
    found. ``progress`` is an optional callable ``progress(done, total)`` for long scenes.

    >>> import numpy as np
    >>> g = np.stack(np.meshgrid(np.linspace(0, 1, 41), np.linspace(0, 1, 41)), -1).reshape(-1, 2)
    >>> table = np.c_[g * .4 - .2, np.zeros(len(g))]
    >>> box = np.c_[g[:, :1] * .06, np.full(len(g), -.02), g[:, 1:] * .06 + .002]
    >>> p = perceive({"table": table, "box": box})
    >>> p.scene["supports"], p.scene["relations"]
    (['table'], ['box on table'])
    """
    if not isinstance(clouds, dict) or not clouds:
        raise InputError("clouds: need at least one named object cloud")
    if not (np.isfinite(radius) and radius > 0):
        raise InputError(f"radius: must be a positive number of metres, got {radius}")
    warnings: list[str] = []
    arrays: dict[str, np.ndarray] = {}
    for name, pts in clouds.items():
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise InputError(
                f"object name {name!r}: names start with a letter and hold only letters, digits, _ and -"
            )
        raw = validate_points(pts, where=name, dedupe=False)
        arrays[name] = voxel_downsample(raw, voxel)
    if supports is not None:
        unknown = [s for s in supports if s not in arrays]
        if unknown:
            raise InputError(
                f"supports: {', '.join(map(repr, unknown))} not among the objects ({', '.join(sorted(arrays))})"
            )
        support_names = list(dict.fromkeys(supports))
    else:
        found = find_support(arrays)
        if found is None and background is not None:
            bg = voxel_downsample(validate_points(background, where="background", dedupe=False), voxel)
            n, _d, _share, inl = level_plane(bg, threshold=0.005)
            if n[2] >= _LEVEL_COS and len(inl) >= 50:
                found = "table" if "table" not in arrays else "support_plane"
                arrays[found] = bg[inl]
        if found is None:
            raise InputError(
                "no support plane found among the clouds: name the support in supports.txt "
                "(or pass supports=[...]) or include the table's points"
            )
        support_names = [found]

    extent = {n: (p.min(axis=0), p.max(axis=0)) for n, p in arrays.items()}  # before cropping
    _crop_supports(arrays, extent, support_names, radius)
    prepared = {n: prepare_cloud(p, where=n) for n, p in arrays.items()}
    names = list(prepared)
    order = support_names + sorted(n for n in names if n not in support_names)
    relations: list[str] = []
    esec: list[dict] = []
    pairs: dict[tuple[str, str], PairDirections] = {}
    candidates = []
    for i, a in enumerate(order):
        for b in order[i + 1:]:
            if a in support_names and b in support_names:
                continue
            lo = np.maximum(prepared[a].bounds[0], prepared[b].bounds[0])
            hi = np.minimum(prepared[a].bounds[1], prepared[b].bounds[1])
            if np.linalg.norm(np.clip(lo - hi, 0, None)) <= radius:
                candidates.append((a, b))
    for done, (a, b) in enumerate(candidates, 1):
        # the object above (or the non-support) is A, so relations read "A on B"
        if a in support_names:
            a, b = b, a
        ab = blocked_directions(prepared[a], prepared[b], radius=radius, method=method, k=k)
        if progress is not None:
            progress(done, len(candidates))
        if not ab.within_radius:
            continue
        ba = mirror(ab)
        pairs[(a, b)], pairs[(b, a)] = ab, ba
        rel = classify(ab, prepared[a], prepared[b], b_is_support=b in support_names)
        if rel == "on":
            relations.append(f"{a} on {b}")
        elif rel == "under":
            relations.append(f"{b} on {a}")
        elif rel == "beside":
            x, y = sorted((a, b))
            relations.append(f"{x} beside {y}")
        tag = "N" if rel is None else "T"
        for p, q, r in ((a, b, ab), (b, a, ba)):
            esec.append({"a": p, "b": q, "relation": tag,
                         "blocked": [c.as_dict() for c in r.blocked],
                         "free": [round(float(x), 4) for x in r.free]})

    for a, b in _rest_unsupported(prepared, order, support_names, relations):
        x, y = sorted((a, b))
        if f"{x} beside {y}" in relations:  # the same contact, read from the clouds alone
            relations.remove(f"{x} beside {y}")
        relations.append(f"{a} on {b}")
        for e in esec:
            if {e["a"], e["b"]} == {a, b}:
                e["relation"] = "T"

    for a, b in _hidden_side_contacts(prepared, pairs, relations):
        relations.append(f"{a} beside {b}")
        for e in esec:
            if {e["a"], e["b"]} == {a, b}:
                e["relation"] = "T"

    scene = {
        "objects": order,
        "supports": support_names,
        "relations": relations,
        "kinds": {},
        "positions": {n: _rounded((extent[n][0] + extent[n][1]) / 2) for n in order},
        "sizes": {n: _rounded(extent[n][1] - extent[n][0]) for n in order},
        "esec": esec,
    }
    loose = floating(order, support_names, [tuple(r.split(" ")[::2]) for r in relations])
    if loose:
        warnings.append(f"not connected to a support by touching relations: {', '.join(loose)}")
    return Perception(scene, pairs, warnings)


def _crop_supports(arrays: dict[str, np.ndarray], extent, supports: list[str], radius: float) -> None:
    """Keep only the parts of support clouds near some object (a table is mostly far away)."""
    others = [extent[n] for n in arrays if n not in supports]
    if not others:
        return
    for s in supports:
        pts = arrays[s]
        keep = np.zeros(len(pts), dtype=bool)
        for lo, hi in others:
            keep |= box_mask(pts, lo - radius, hi + radius)
        if keep.sum() >= 50:
            arrays[s] = pts[keep]


def _rest_unsupported(prepared: dict[str, Cloud], order: list[str], supports: list[str],
                      relations: list[str]) -> list[tuple[str, str]]:
    """Gravity completion: an object resting on nothing goes onto what lies right below it.

    Nothing floats, so an object that no "on" relation holds up rests on something, and
    the part of it between its lowest visible points and that something is hidden from
    the camera - by the object itself (the underside of a ball: its lowest visible point
    hangs about a third of the radius above the contact) or by objects in front of it (a
    mug behind a crate shows only its rim). A visible gap is therefore no evidence
    against the contact, whatever its size. The object is put into an object that stands
    around it (:func:`_encloses`) and reaches above its bottom, else on the object with
    the highest points around its footprint (:func:`top_under`) among the objects lying
    wholly below its bottom.
    """
    held = {r.split(" ")[0] for r in relations if " on " in r}
    out = []
    for a in order:
        if a in supports or a in held:
            continue
        ca = prepared[a]
        best, best_top = None, -np.inf
        slack = max(0.005, 3.0 * ca.noise)
        for b in order:
            if b == a:
                continue
            if prepared[b].bounds[1][2] > ca.bottom + slack:
                if _encloses(prepared[b], ca):  # standing inside B (a knife in a block)
                    best, best_top = b, np.inf
                continue
            top = top_under(ca, prepared[b])
            if top is not None and top > best_top:
                best, best_top = b, top
        if best is not None:
            out.append((a, best))
    return out


def _hidden_side_contacts(prepared: dict[str, Cloud], pairs: dict, relations: list[str]) -> list[tuple[str, str]]:
    """Side contacts that the clouds cannot show: two objects standing on the same object
    whose outlines seen from above touch.

    Resting under gravity, an object fills the column under its visible outline down to
    what it stands on (its hidden part lies below or behind its visible surface). Two
    objects on the same support whose columns share heights touch beside when their
    outlines (convex hulls of their points in x, y) come within the touching threshold
    - a mug behind a crate, touching its back face, shows a rim that is 4 cm from the
    crate's visible faces but whose outline meets the outline of the crate's top.
    """
    support_of: dict[str, set[str]] = {}
    related: set[frozenset] = set()
    for r in relations:
        a, kind, b = r.split(" ")
        related.add(frozenset((a, b)))
        if kind == "on":
            support_of.setdefault(a, set()).add(b)
    outlines: dict[str, np.ndarray | None] = {}  # each cloud's hull once, not once per pair

    def outline(name: str) -> np.ndarray | None:
        if name not in outlines:
            outlines[name] = _outline(prepared[name])
        return outlines[name]

    out = []
    for (a, b), res in pairs.items():
        if a > b or frozenset((a, b)) in related:
            continue
        if not (support_of.get(a, set()) & support_of.get(b, set())):
            continue
        if _outline_distance(outline(a), outline(b)) <= touch_threshold(res):
            out.append((a, b))
    return out


def _outline(c: Cloud) -> np.ndarray | None:
    """Vertices (counter-clockwise) of the convex hull of a cloud's points in x, y."""
    from scipy.spatial import ConvexHull, QhullError

    xy = c.points[:, :2]
    try:
        return xy[ConvexHull(xy).vertices]
    except QhullError:
        return None


def _outline_distance(pa: np.ndarray | None, pb: np.ndarray | None) -> float:
    """Distance between two outlines (:func:`_outline`; 0 when they overlap, inf when one
    has none)."""
    if pa is None or pb is None:
        return float("inf")
    if not (_separated(pa, pb) or _separated(pb, pa)):
        return 0.0
    return min(_points_to_edges(pa, pb), _points_to_edges(pb, pa))


def _separated(p: np.ndarray, q: np.ndarray) -> bool:
    """Whether an edge of the convex polygon ``p`` (counter-clockwise) has all of ``q``
    strictly outside it (the separating axis test, one polygon's half)."""
    edges = np.roll(p, -1, axis=0) - p
    outward = np.c_[edges[:, 1], -edges[:, 0]]
    gap = np.min(outward @ q.T, axis=1) - np.einsum("ij,ij->i", outward, p)
    return bool(np.any(gap > 0.0))


def _points_to_edges(points: np.ndarray, poly: np.ndarray) -> float:
    """Smallest distance from ``points`` to the edges of the closed polygon ``poly``."""
    start, d = poly, np.roll(poly, -1, axis=0) - poly
    rel = points[:, None, :] - start[None, :, :]  # (points, edges, 2)
    t = np.clip(np.einsum("kij,ij->ki", rel, d) / np.maximum(np.einsum("ij,ij->i", d, d), 1e-18), 0.0, 1.0)
    return float(np.sqrt(np.min(np.sum((rel - t[:, :, None] * d[None]) ** 2, axis=2))))


def _encloses(b: Cloud, a: Cloud) -> bool:
    """Whether the centre of A's footprint lies inside B's outline seen from above.

    An object standing inside another one's outline (a knife in a knife block, a spoon in
    a cup) and reaching down below its top is held by it, not by what lies under both.
    """
    from scipy.spatial import ConvexHull, QhullError

    lo, hi = a.bounds
    c = (lo[:2] + hi[:2]) / 2.0
    blo, bhi = b.bounds
    if np.any(c < blo[:2]) or np.any(c > bhi[:2]):
        return False
    xy = b.points[:: max(1, len(b.points) // 2000), :2]
    try:
        eq = ConvexHull(xy).equations
    except QhullError:
        return False
    return bool(np.all(eq[:, :2] @ c + eq[:, 2] <= 0.0))


def _rounded(v) -> list[float]:
    return [round(float(x), 4) for x in v]


class _Quoted(str):
    """A string that the YAML dumper always writes in double quotes."""


class _SceneDumper(yaml.SafeDumper):
    pass


_SceneDumper.add_representer(
    _Quoted, lambda dumper, s: dumper.represent_scalar("tag:yaml.org,2002:str", str(s), style='"')
)


def dump_scene(scene: dict) -> str:
    """YAML text of a scene dict; relation strings are always quoted (``on`` is YAML 1.1 true)."""
    out = dict(scene)
    out["relations"] = [_Quoted(r) for r in scene.get("relations", [])]
    text = yaml.dump(out, Dumper=_SceneDumper, sort_keys=False, default_flow_style=None, width=100)
    return text
