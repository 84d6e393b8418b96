"""Blocked and free directions of an object pair from point clouds (thesis Sec. 3.2.3).

The thesis's algorithm, for object A and its neighbour B:

1. bin the distances between the voxels of A and the voxels of B in a histogram;
2. keep the points of A whose distance lies below the histogram's first maximum;
3. take the normals at those points; they point from A towards B;
4. cluster the normals with k-means (k ~ 8: over-segmentation is harmless, under-
   segmentation is not);
5. spawn a half sphere around every cluster centre; the union is the set of directions in
   which A cannot move without touching B.

What this module does at each step, and why (docs/geometry.md has the long form):

* Step 1 uses each point of A's distance to its *nearest* point of B (a KD-tree query,
  bounded by the neighbourhood ``radius``) instead of all voxel-to-voxel pairs: the near
  part of the histogram, the only part the method reads, is the same, and the cost drops
  from N*M to N log M (5,000 x 5,000 points in a few milliseconds).
* Step 3 offers three direction sources (``method``): ``"normals"`` is the thesis's
  (A's surface normal, turned towards B); ``"displacement"`` is the unit vector from each
  point of A to its nearest point of B; ``"hybrid"`` (the default) uses A's normal where it
  agrees with the displacement (facing surfaces), B's normal where that agrees (A rests on
  a surface of B that reaches under it), and otherwise the displacement with A's depth
  noise projected out. A depth camera never sees the faces that touch, so the thesis's
  normals point the wrong way exactly where objects touch; the benchmark measures all three.
* The evidence of both sides is pooled: a point of B near A, with its direction towards A
  reversed, is evidence for A just as a point of A near B is (exact: A blocked along d by B
  is B blocked along -d by A). A one-sided view often sees only one side of a seam.
* Cluster centres within ``snap_deg`` of vertical are snapped onto +-z (gravity prior).
* Step 5 can widen each half sphere by ``margin_deg`` (default 0, the thesis's half sphere;
  the spread of the over-segmented clusters already widens the union).

The free direction is the one with the largest angular clearance from the blocked union
(:func:`secplan.geometry.cones.free_direction`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from secplan.errors import InputError

from .cones import UP, BlockedCone, free_direction
from .pointcloud_io import box_mask, validate_points

METHODS = ("hybrid", "displacement", "normals")
DEFAULT_RADIUS = 0.10  # metres: room a hand needs around an object (hardware dependent)
DEFAULT_K = 8
DEFAULT_MARGIN_DEG = 0.0
DEFAULT_SNAP_DEG = 20.0
_MAX_CONTACT_POINTS = 400
_FIRST_SEARCH = 0.03  # metres
_AGREE_COS = np.cos(np.radians(30.0))


@dataclass
class Cloud:
    """One object's points with what the reasoning needs from them, computed once.

    ``noise`` is the median RMS distance of points to their local plane (an estimate of
    the depth noise), ``spacing`` the median distance between neighbouring points, ``tree``
    a ``scipy.spatial.cKDTree``. Normals are computed on demand (:meth:`normals_at`) and
    kept, because a pair needs them only at its few contact points.
    """

    points: np.ndarray
    noise: float
    spacing: float
    tree: object = field(repr=False)
    knn: int = 16

    def normals_at(self, idx: np.ndarray) -> np.ndarray:
        """Unit (unoriented) normals at the points ``idx``: PCA over ``knn`` neighbours."""
        if not hasattr(self, "_normals"):
            self._normals = np.full(self.points.shape, np.nan)
        idx = np.asarray(idx, dtype=np.int64)
        todo = np.unique(idx[np.isnan(self._normals[idx, 0])])
        if len(todo):
            self._normals[todo] = local_normals(self.points, self.tree, todo, self.knn)
        return self._normals[idx]

    @property
    def normals(self) -> np.ndarray:
        """Normals at every point (computed on first use)."""
        return self.normals_at(np.arange(len(self.points)))

    def __len__(self) -> int:
        return len(self.points)

    @property
    def bottom(self) -> float:
        """Height of the cloud's lowest part (2nd percentile of z, robust to stray points)."""
        if not hasattr(self, "_bottom"):
            self._bottom = float(np.percentile(self.points[:, 2], 2.0))
        return self._bottom

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Corners (min, max) of the axis-aligned bounding box."""
        if not hasattr(self, "_bounds"):
            self._bounds = (self.points.min(axis=0), self.points.max(axis=0))
        return self._bounds


def prepare_cloud(points, *, where: str = "points", knn: int = 16) -> Cloud:
    """Validate ``points`` and compute their noise, spacing and a KD-tree.

    The noise is the median, over a sample of about 800 points, of the RMS distance of a
    point's ``knn`` neighbours from their best-fit plane (square root of the smallest
    eigenvalue of their covariance); the spacing is the median nearest-neighbour distance.
    Exact duplicate points are dropped.
    """
    from scipy.spatial import cKDTree

    if int(knn) < 3:
        raise InputError(f"knn: need at least 3 neighbours for a normal, got {knn}")
    pts = validate_points(points, where=where, dedupe=False)
    if has_duplicates(pts):
        pts = validate_points(pts, where=where)
    # an unbalanced, uncompacted tree builds two to three times faster and answers the
    # same (exact) queries as fast; the answers are the same nearest neighbours
    tree = cKDTree(pts, balanced_tree=False, compact_nodes=False)
    kk = min(int(knn), len(pts))
    # noise and spacing need only a sample of the neighbourhoods
    probe = np.arange(0, len(pts), max(1, len(pts) // 800))
    dd, nn = tree.query(pts[probe], k=kk)
    cov = neighbourhood_covariance(pts, np.atleast_2d(nn))
    noise = float(np.median(np.sqrt(np.clip(smallest_eigenvalue(cov), 0.0, None))))
    spacing = float(np.median(dd[:, 1])) if kk > 1 else 0.0
    return Cloud(points=pts, noise=noise, spacing=spacing, tree=tree, knn=kk)


def has_duplicates(points: np.ndarray) -> bool:
    """Whether some row of ``points`` occurs twice (exactly).

    Two equal points share their x, so sorting x alone settles the usual case (no x
    repeats) in a fraction of the time of a full row sort or a zero-radius pair search;
    only when some x repeats are whole rows compared, after a lexicographic sort.
    """
    xs = np.sort(points[:, 0])
    if not np.any(xs[1:] == xs[:-1]):
        return False
    rows = points[np.lexsort(points.T[::-1])]
    return bool(np.any(np.all(rows[1:] == rows[:-1], axis=1)))


def neighbourhood_covariance(points: np.ndarray, nn: np.ndarray) -> np.ndarray:
    """Covariance matrices ``(n, 3, 3)`` of the neighbourhoods ``points[nn]`` (``nn``: ``(n, k)``).

    Written out as the six distinct sums of products over coordinate-major arrays, which
    is several times faster than a batched ``einsum`` for 3 x 3 results.
    """
    X = np.ascontiguousarray(points.T)[:, nn]  # (3, n, k)
    X -= X.mean(axis=2, keepdims=True)
    x, y, z = X
    xx, yy, zz = (x * x).sum(1), (y * y).sum(1), (z * z).sum(1)
    xy, yz, xz = (x * y).sum(1), (y * z).sum(1), (x * z).sum(1)
    return np.stack([np.stack([xx, xy, xz], -1), np.stack([xy, yy, yz], -1),
                     np.stack([xz, yz, zz], -1)], -2) / nn.shape[1]


def smallest_eigenvalue(cov: np.ndarray) -> np.ndarray:
    """Smallest eigenvalue of each symmetric 3 x 3 matrix in ``cov`` (closed form).

    The trigonometric solution of the characteristic cubic (Smith 1961): exact up to
    rounding (relative error ~1e-15 against LAPACK for the neighbourhoods of a cloud) and
    free of a per-matrix LAPACK call.
    """
    a, b, c = cov[:, 0, 0], cov[:, 1, 1], cov[:, 2, 2]
    d, e, f = cov[:, 0, 1], cov[:, 1, 2], cov[:, 0, 2]
    q = (a + b + c) / 3.0
    aq, bq, cq = a - q, b - q, c - q
    p = np.sqrt((aq * aq + bq * bq + cq * cq + 2.0 * (d * d + e * e + f * f)) / 6.0)
    ps = np.where(p > 0, p, 1.0)
    det = aq * (bq * cq - e * e) - d * (d * cq - e * f) + f * (d * e - bq * f)
    phi = np.arccos(np.clip(det / (2.0 * ps ** 3), -1.0, 1.0)) / 3.0
    return np.where(p > 0, q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0), q)


def local_normals(points: np.ndarray, tree, idx: np.ndarray, knn: int) -> np.ndarray:
    """Normals at ``points[idx]``: the least-variance axis of each point's ``knn`` neighbours.

    This is the estimate open3d's ``estimate_normals`` makes; doing it here for the few
    points a pair needs is several times faster than for a whole cloud.
    """
    _, nn = tree.query(points[idx], k=knn)
    _, vecs = np.linalg.eigh(neighbourhood_covariance(points, np.atleast_2d(nn)))
    return vecs[:, :, 0]


def _as_cloud(obj, where: str) -> Cloud:
    return obj if isinstance(obj, Cloud) else prepare_cloud(obj, where=where)


@dataclass(frozen=True)
class PairDirections:
    """The geometric reasoning's answer for the ordered pair (A, B).

    ``blocked``: cones of directions in which A cannot move without touching B;
    ``free``: recommended approach direction for the hand (unit vector);
    ``free_clearance_deg``: angle from ``free`` to the nearest blocked cone (negative if the
    cones cover the sphere); ``gap``: robust smallest distance between the clouds (metres,
    ``inf`` beyond ``radius``); ``contact_axis``: mean of the contact directions (unit, or
    ``None``); ``noise``: combined noise of the two clouds; ``spacing``: the coarser of the
    two point spacings; ``n_close``: points of A used.
    """

    blocked: tuple[BlockedCone, ...]
    free: np.ndarray
    free_clearance_deg: float
    gap: float
    contact_axis: np.ndarray | None
    noise: float
    spacing: float
    n_close: int

    @property
    def within_radius(self) -> bool:
        """Whether B came within the neighbourhood radius of A at all."""
        return bool(np.isfinite(self.gap))

    def as_dict(self) -> dict:
        """The JSON shape of ``secplan geometry directions --json``."""
        return {
            "blocked": [c.as_dict() for c in self.blocked],
            "free": [round(float(x), 4) for x in self.free],
        }


def mirror(result: PairDirections) -> PairDirections:
    """The answer for (B, A) from the answer for (A, B): every direction reversed.

    Exact for the blocked set (A blocked along d by B is B blocked along -d by A); the
    free direction is searched again so that ties still lean towards world up.
    """
    cones = tuple(BlockedCone(-c.direction, c.half_angle_deg, c.weight) for c in result.blocked)
    free, clear = free_direction(cones) if cones else (UP.copy(), 180.0)
    axis = None if result.contact_axis is None else -result.contact_axis
    return PairDirections(cones, free, clear, result.gap, axis, result.noise, result.spacing, result.n_close)


def _check_params(radius: float, k: int, margin_deg: float, method: str, bin_width) -> None:
    if not (np.isfinite(radius) and radius > 0):
        raise InputError(f"radius: must be a positive number of metres, got {radius}")
    if int(k) != k or k < 1:
        raise InputError(f"k: must be a positive integer, got {k}")
    if not (np.isfinite(margin_deg) and 0.0 <= margin_deg < 90.0):
        raise InputError(f"margin_deg: must lie in [0, 90), got {margin_deg}")
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if bin_width is not None and not (np.isfinite(bin_width) and bin_width > 0):
        raise InputError(f"bin_width: must be a positive number of metres, got {bin_width}")


def blocked_directions(
    a,
    b,
    *,
    radius: float = DEFAULT_RADIUS,
    k: int = DEFAULT_K,
    method: str = "hybrid",
    margin_deg: float = DEFAULT_MARGIN_DEG,
    bin_width: float | None = None,
    min_cluster_share: float = 0.05,
    symmetric: bool = True,
    snap_deg: float = DEFAULT_SNAP_DEG,
    seed: int = 0,
) -> PairDirections:
    """Directions in which object ``a`` cannot move without touching ``b``.

    ``a`` and ``b`` are ``(N, 3)`` point arrays in metres (world frame, z up) or
    :class:`Cloud` objects from :func:`prepare_cloud` (to reuse normals and trees over many
    pairs). Only points of ``b`` within ``radius`` of ``a`` count. Returns a
    :class:`PairDirections`; with nothing of ``b`` within ``radius``, nothing is blocked
    and the free direction is world up.

    >>> import numpy as np
    >>> g = np.stack(np.meshgrid(np.linspace(0, .1, 21), np.linspace(0, .1, 21)), -1).reshape(-1, 2)
    >>> table = np.c_[g * 3 - .1, np.zeros(len(g))]                  # a plane at z = 0
    >>> box = np.c_[g[:, :1], np.full(len(g), .05), g[:, 1:] + .004]   # a wall standing on it
    >>> r = blocked_directions(box, table)
    >>> np.round(r.contact_axis, 2) + 0.0, np.round(r.free, 2) + 0.0
    (array([ 0.,  0., -1.]), array([0., 0., 1.]))
    """
    _check_params(radius, k, margin_deg, method, bin_width)
    ca = _as_cloud(a, "a")
    cb = _as_cloud(b, "b")
    noise = float(np.hypot(ca.noise, cb.noise))
    spacing = float(max(ca.spacing, cb.spacing))

    dirs_ab, gap_ab = _side_directions(ca, cb, radius, noise, spacing, bin_width, method)
    if dirs_ab is None:
        return PairDirections((), UP.copy(), 180.0, float("inf"), None, noise, spacing, 0)
    dirs_ba, gap_ba = _side_directions(cb, ca, radius, noise, spacing, bin_width, method)
    # blocked(A, B, d) holds exactly when blocked(B, A, -d) does: pool both sides' evidence
    dirs = dirs_ab if dirs_ba is None or not symmetric else np.vstack([dirs_ab, -dirs_ba])
    gap = min(gap_ab, gap_ba)
    if len(dirs) == 0:
        return PairDirections((), UP.copy(), 180.0, gap, None, noise, spacing, 0)

    centres, shares = spherical_kmeans(dirs, k=int(k), seed=seed)
    if snap_deg > 0:
        centres, shares = _merge_equal(snap_to_gravity(centres, snap_deg), shares)
    keep = shares >= min_cluster_share
    keep[np.argmax(shares)] = True
    cones = tuple(
        BlockedCone(direction=c, half_angle_deg=90.0 + float(margin_deg), weight=float(s))
        for c, s in zip(centres[keep], shares[keep])
    )
    free, clear = free_direction(cones)
    mean = dirs.mean(axis=0)
    axis = mean / np.linalg.norm(mean) if np.linalg.norm(mean) > 1e-9 else None
    return PairDirections(cones, free, clear, gap, axis, noise, spacing, len(dirs))


def _side_directions(ca: Cloud, cb: Cloud, radius, noise, spacing, bin_width, method):
    """Contact directions seen from A's side (points of A near B), and the robust gap."""
    # a short search first (cheap: the tree prunes); the full radius only when it finds
    # little. Only points of A inside B's bounding box grown by the search bound can have
    # a neighbour of B within it, so only those are asked.
    bound = min(float(radius), _FIRST_SEARCH)
    cand = _inside_box(ca.points, cb.bounds, bound)
    dist, idx = cb.tree.query(ca.points[cand], k=1, distance_upper_bound=bound)
    if np.isfinite(dist).sum() < 12 and bound < radius:
        cand = _inside_box(ca.points, cb.bounds, float(radius))
        dist, idx = cb.tree.query(ca.points[cand], k=1, distance_upper_bound=float(radius))
    near = np.isfinite(dist)
    if not near.any():
        return None, float("inf")
    ia = cand[near]
    dn = dist[near]
    ib = idx[near]
    q = min(2, len(dn) - 1)
    gap = float(np.partition(dn, q)[q])
    close = _below_first_maximum(dn, bin_width or max(spacing, 2.0 * noise, 1e-4))
    # points closer than the noise give directions that are mostly noise: drop them while
    # enough points remain
    floor = dn[close] > noise
    if floor.sum() >= 8:
        close = close[floor]
    if len(close) > _MAX_CONTACT_POINTS:  # an even subsample is plenty for 8 clusters
        close = close[np.linspace(0, len(close) - 1, _MAX_CONTACT_POINTS).astype(int)]
    return _contact_directions(ca, cb, ia[close], ib[close], method), gap


def _inside_box(points: np.ndarray, bounds, grow: float) -> np.ndarray:
    """Indices of the points inside the box ``bounds`` grown by ``grow`` on every side."""
    return np.flatnonzero(box_mask(points, bounds[0] - grow, bounds[1] + grow))


def _below_first_maximum(distances: np.ndarray, bin_width: float, min_points: int = 12) -> np.ndarray:
    """Indices of the distances at or below the first maximum of their histogram.

    The histogram has bins of ``bin_width`` starting at zero and is smoothed with a
    [1, 2, 1] kernel before the first local maximum is looked for, so that a single noisy
    bin does not end the search. At least ``min_points`` (the nearest ones) are returned.
    """
    nbins = int(np.ceil(distances.max() / bin_width)) + 1
    counts = np.bincount(np.minimum((distances / bin_width).astype(int), nbins - 1), minlength=nbins)
    padded = np.concatenate([[0], counts, [0]]).astype(float)
    smooth = (padded[:-2] + 2.0 * padded[1:-1] + padded[2:]) / 4.0
    peak = len(smooth) - 1
    for i in range(len(smooth)):
        if smooth[i] > 0 and (i + 1 == len(smooth) or smooth[i] >= smooth[i + 1]):
            peak = i
            break
    chosen = np.flatnonzero(distances <= (peak + 1) * bin_width)
    if len(chosen) < min(min_points, len(distances)):
        chosen = np.argsort(distances)[: min(min_points, len(distances))]
    return chosen


def _contact_directions(ca: Cloud, cb: Cloud, sel_a, sel_b, method: str) -> np.ndarray:
    """Unit directions from the chosen points of A towards B, one per usable point."""
    disp = cb.points[sel_b] - ca.points[sel_a]
    length = np.linalg.norm(disp, axis=1)
    ok = length > 1e-9
    disp, sel_a, sel_b, length = disp[ok], sel_a[ok], sel_b[ok], length[ok]
    u = disp / length[:, None]
    na = ca.normals_at(sel_a)
    if method == "displacement":
        return u
    if method == "normals":
        # the thesis: A's normals, turned to point towards B
        sign = np.sign(np.einsum("ij,ij->i", na, u))
        sign[sign == 0] = 1.0
        return na * sign[:, None]
    # hybrid: decide, point by point, which surface the contact lies in
    nb = cb.normals_at(sel_b)
    pa, pb = ca.points[sel_a], cb.points[sel_b]
    cos_a = np.einsum("ij,ij->i", na, u)
    cos_b = np.einsum("ij,ij->i", nb, u)
    # default (a seam between side-by-side faces): the displacement, A's depth noise removed
    out = u - cos_a[:, None] * na
    tl = np.linalg.norm(out, axis=1)
    out = np.where(tl[:, None] > 1e-9, out / np.maximum(tl, 1e-12)[:, None], u)
    tol_h = max(0.01, 3.0 * max(ca.noise, cb.noise))
    flat_a = np.abs(na[:, 2]) >= _AGREE_COS
    flat_b = np.abs(nb[:, 2]) >= _AGREE_COS
    # a level surface is a contact plane when the other object's bottom lies at its height
    b_rests_on_a = flat_a & (np.abs(pa[:, 2] - cb.bottom) <= tol_h)
    a_rests_on_b = flat_b & (np.abs(pb[:, 2] - ca.bottom) <= tol_h)
    along_b = (np.abs(cos_b) >= _AGREE_COS) & (~flat_b | a_rests_on_b)
    out[along_b] = nb[along_b] * np.sign(cos_b[along_b])[:, None]
    facing = np.abs(cos_a) >= _AGREE_COS
    out[facing] = na[facing] * np.sign(cos_a[facing])[:, None]
    out[a_rests_on_b] = (0.0, 0.0, -1.0)
    out[b_rests_on_a & ~a_rests_on_b] = (0.0, 0.0, 1.0)
    return out


def snap_to_gravity(centres: np.ndarray, snap_deg: float) -> np.ndarray:
    """Snap cluster centres within ``snap_deg`` of straight up or down onto +-z.

    Table-top scenes are built under gravity: an object resting on another has its contact
    normal along z. A camera sees such contacts only from one side, which tilts the
    estimates towards the camera; snapping removes that tilt. (Snapping near-horizontal
    centres onto the horizon as well was tried and rejected: it flattens the mixed
    down-and-outward directions found at the foot of round objects; docs/geometry.md.)
    """
    c = np.array(centres, dtype=float)
    vert = np.abs(c[:, 2]) >= np.cos(np.radians(snap_deg))
    c[vert] = np.c_[np.zeros((int(vert.sum()), 2)), np.sign(c[vert, 2])]
    return c


def _merge_equal(centres: np.ndarray, shares: np.ndarray):
    """Merge centres that snapping made equal, adding their shares (largest first)."""
    out_c: list[np.ndarray] = []
    out_s: list[float] = []
    for c, w in zip(centres, shares):
        for i, oc in enumerate(out_c):
            if float(c @ oc) > 1.0 - 1e-9:
                out_s[i] += float(w)
                break
        else:
            out_c.append(c)
            out_s.append(float(w))
    order = np.argsort(-np.array(out_s), kind="stable")
    return np.array(out_c)[order], np.array(out_s)[order]


def spherical_kmeans(directions: np.ndarray, *, k: int = DEFAULT_K, seed: int = 0, iters: int = 20):
    """Cluster unit vectors by angle; return ``(centres, shares)``, largest share first.

    k-means on the sphere: points go to the centre with the largest dot product, centres
    are the normalised means of their members. Seeding is k-means++ with a fixed seed, so
    results are reproducible. Fewer than ``k`` distinct directions give fewer clusters.
    """
    d = np.asarray(directions, dtype=float)
    n = len(d)
    if n == 0:
        raise InputError("directions: nothing to cluster")
    k = max(1, min(int(k), n))
    rng = np.random.default_rng(seed)
    centres = [d[rng.integers(n)]]
    best = d @ centres[0]  # each direction's largest dot product with a chosen centre
    for _ in range(1, k):
        gap = np.clip(1.0 - best, 0.0, None)
        total = gap.sum()
        if total <= 1e-12:
            break
        centres.append(d[rng.choice(n, p=gap / total)])
        best = np.maximum(best, d @ centres[-1])
    c = np.array(centres)
    dT = np.ascontiguousarray(d.T)
    for _ in range(iters):
        assign = np.argmax(d @ c.T, axis=1)
        # per-cluster sums of the members (bincount adds in the same order as np.add.at)
        new = np.stack([np.bincount(assign, weights=col, minlength=len(c)) for col in dT], axis=1)
        norms = np.linalg.norm(new, axis=1)
        empty = norms < 1e-12
        new[~empty] /= norms[~empty, None]
        new[empty] = c[empty]
        if np.all(np.abs(new - c) <= 1e-8 + 1e-5 * np.abs(c)):  # np.allclose, without its overhead
            break
        c = new
    assign = np.argmax(d @ c.T, axis=1)
    counts = np.bincount(assign, minlength=len(c))
    used = counts > 0
    c, counts = c[used], counts[used]
    order = np.argsort(-counts, kind="stable")
    return c[order], counts[order] / n
