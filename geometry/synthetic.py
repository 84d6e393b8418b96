"""Synthetic table-top scenes seen by a simulated depth camera (the benchmark's data).

The thesis had no labelled benchmark for its geometric reasoning ("there is no labeled
benchmark ... one would need to generate the ground truth first"). This module makes one:

* scenes of convex primitives - boxes, spheres, cylinders, plates, a knife (a thin blade
  and a handle), a knife in a holder with a slot, towers of boxes, objects side by side and
  objects a few centimetres apart - placed on a table so that contacts are exact;
* a pinhole depth camera (640 x 480, 570 px focal length, roughly an Asus Xtion Pro) that
  ray casts the meshes with ``open3d.t.geometry.RaycastingScene``, so only visible
  surfaces produce points, each labelled with the object it hit;
* depth noise like a Kinect/Xtion: Gaussian along the ray with
  ``sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2`` metres (Nguyen, Izadi and Lovell 2012),
  scaled by ``noise``; random pixel dropouts; dropouts at depth discontinuities.

Every object is a union of convex parts (:class:`Part`); the ground truth
(:mod:`secplan.geometry.ground_truth`) works on the exact vertices of those parts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from secplan.errors import InputError

TABLE_SIZE = (1.0, 0.7, 0.04)  # metres; the table top is the plane z = 0


@dataclass(frozen=True)
class Part:
    """A convex polyhedron: its vertices and a triangulation of its surface."""

    vertices: np.ndarray
    triangles: np.ndarray


@dataclass
class SceneObject:
    """A named object made of convex parts; ``support`` marks the table."""

    name: str
    kind: str
    parts: list[Part]
    support: bool = False

    @property
    def vertices(self) -> np.ndarray:
        """All vertices of all parts."""
        return np.vstack([p.vertices for p in self.parts])


@dataclass
class Scene:
    """Objects on a table; ``groups`` records which template put each object there."""

    objects: list[SceneObject]
    groups: dict[str, str] = field(default_factory=dict)

    def names(self) -> list[str]:
        """Object names in order."""
        return [o.name for o in self.objects]

    def by_name(self, name: str) -> SceneObject:
        """The object called ``name``."""
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)


# --- primitives ---------------------------------------------------------------------------


def _hull_part(vertices: np.ndarray) -> Part:
    from scipy.spatial import ConvexHull

    v = np.ascontiguousarray(vertices, dtype=float)
    hull = ConvexHull(v)
    return Part(vertices=v[hull.vertices], triangles=_reindex(hull.simplices, hull.vertices))


def _reindex(simplices: np.ndarray, kept: np.ndarray) -> np.ndarray:
    lookup = -np.ones(int(simplices.max()) + 1, dtype=np.int64)
    lookup[kept] = np.arange(len(kept))
    return lookup[simplices].astype(np.int32)


def _rot_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def box(center, size, yaw: float = 0.0) -> Part:
    """An axis-aligned box of ``size`` (x, y, z) at ``center``, turned by ``yaw`` about z."""
    half = np.asarray(size, dtype=float) / 2.0
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    return _hull_part(corners @ _rot_z(yaw).T + np.asarray(center, dtype=float))


def cylinder(base_center, radius: float, height: float, yaw: float = 0.0, segments: int = 32) -> Part:
    """An upright cylinder (a polygonal prism with ``segments`` sides) standing on ``base_center``.

    ``segments`` is a multiple of 4 so that the prism touches a face at +-x and +-y exactly.
    """
    ang = np.arange(segments) * 2.0 * np.pi / segments
    ring = np.stack([radius * np.cos(ang), radius * np.sin(ang)], axis=1)
    v = np.vstack([np.c_[ring, np.zeros(segments)], np.c_[ring, np.full(segments, height)]])
    return _hull_part(v @ _rot_z(yaw).T + np.asarray(base_center, dtype=float))


def sphere(center, radius: float, yaw: float = 0.0, rings: int = 12, segments: int = 24) -> Part:
    """A UV sphere with its poles and its equator's +-x, +-y points on the true sphere."""
    lat = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)[1:-1]
    lon = np.arange(segments) * 2.0 * np.pi / segments
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    pts = np.stack([np.cos(la) * np.cos(lo), np.cos(la) * np.sin(lo), np.sin(la)], -1).reshape(-1, 3)
    pts = np.vstack([pts, [[0, 0, -1.0], [0, 0, 1.0]]]) * radius
    return _hull_part(pts @ _rot_z(yaw).T + np.asarray(center, dtype=float))


# --- scene templates ----------------------------------------------------------------------


def _table() -> SceneObject:
    sz = TABLE_SIZE[2]
    return SceneObject("table", "table", [box((0.0, 0.0, -sz / 2), TABLE_SIZE)], support=True)


def _local(origin, yaw):
    """Map a point given in a group's own frame (x along the group) to world coordinates."""
    R = _rot_z(yaw)
    o = np.asarray(origin, dtype=float)
    return lambda x, y, z: tuple(R @ np.array([x, y, z]) + o)


def _template_single(rng, origin, yaw, tag):
    at = _local(origin, yaw)
    shape = rng.choice(["box", "sphere", "cylinder"])
    if shape == "box":
        s = rng.uniform([0.05, 0.05, 0.04], [0.10, 0.09, 0.12])
        return [SceneObject(f"box{tag}", "box", [box(at(0, 0, s[2] / 2), s, yaw)])]
    if shape == "sphere":
        r = rng.uniform(0.03, 0.045)
        return [SceneObject(f"ball{tag}", "ball", [sphere(at(0, 0, r), r, yaw)])]
    r, h = rng.uniform(0.03, 0.045), rng.uniform(0.07, 0.12)
    return [SceneObject(f"cup{tag}", "cup", [cylinder(at(0, 0, 0), r, h, yaw)])]


def _template_plate(rng, origin, yaw, tag):
    at = _local(origin, yaw)
    r, h = rng.uniform(0.08, 0.10), 0.015
    plate = SceneObject(f"plate{tag}", "plate", [cylinder(at(0, 0, 0), r, h, yaw)])
    if rng.random() < 0.5:
        ra = rng.uniform(0.03, 0.04)
        top = SceneObject(f"apple{tag}", "apple", [sphere(at(0.01, 0, h + ra), ra, yaw)])
    else:
        s = rng.uniform([0.04, 0.04, 0.03], [0.07, 0.07, 0.06])
        top = SceneObject(f"cube{tag}", "cube", [box(at(0, 0.01, h + s[2] / 2), s, yaw)])
    return [plate, top]


def _template_knife_on_board(rng, origin, yaw, tag):
    at = _local(origin, yaw)
    bt = 0.02
    board = SceneObject(f"board{tag}", "cutting_board", [box(at(0, 0, bt / 2), (0.24, 0.14, bt), yaw)])
    blade_l, handle_l = 0.13, 0.08
    x0 = -0.10
    blade = box(at(x0 + handle_l + blade_l / 2, 0, bt + 0.0015), (blade_l, 0.022, 0.003), yaw)
    handle = box(at(x0 + handle_l / 2, 0, bt + 0.009), (handle_l, 0.024, 0.018), yaw)
    knife = SceneObject(f"knife{tag}", "knife", [blade, handle])
    return [board, knife]


def _template_holder(rng, origin, yaw, tag):
    """A knife block with one slot (open at the top) and a knife standing in it."""
    at = _local(origin, yaw)
    L, W, H = 0.10, 0.07, 0.11  # block
    floor = 0.02
    sw, sl = 0.012, 0.05  # slot width (y) and length (x)
    wall_x = (L - sl) / 2
    wall_y = (W - sw) / 2
    parts = [
        box(at(0, 0, floor / 2), (L, W, floor), yaw),
        box(at(0, -(sw + wall_y) / 2, (floor + H) / 2), (L, wall_y, H - floor), yaw),
        box(at(0, (sw + wall_y) / 2, (floor + H) / 2), (L, wall_y, H - floor), yaw),
        box(at(-(sl + wall_x) / 2, 0, (floor + H) / 2), (wall_x, sw, H - floor), yaw),
        box(at((sl + wall_x) / 2, 0, (floor + H) / 2), (wall_x, sw, H - floor), yaw),
    ]
    holder = SceneObject(f"holder{tag}", "knife_holder", parts)
    blade_l = 0.12
    blade = box(at(0, 0, floor + blade_l / 2), (0.03, 0.003, blade_l), yaw)
    handle = box(at(0, 0, floor + blade_l + 0.04), (0.03, 0.02, 0.08), yaw)
    knife = SceneObject(f"knife{tag}", "knife", [blade, handle])
    return [holder, knife]


def _template_tower(rng, origin, yaw, tag):
    at = _local(origin, yaw)
    n = int(rng.integers(2, 4))
    out, z = [], 0.0
    same = rng.random() < 0.4
    s = rng.uniform([0.08, 0.08, 0.03], [0.11, 0.11, 0.06])
    for i in range(n):
        if not same and i:
            s = s * np.array([rng.uniform(0.6, 0.85), rng.uniform(0.6, 0.85), 1.0])
        out.append(SceneObject(f"block{tag}{chr(97 + i)}", "block", [box(at(0, 0, z + s[2] / 2), s, yaw)]))
        z += s[2]
    return out


def _pair_shapes(rng, at, yaw, tag, gap: float):
    """Two objects in a row along the group's x axis with ``gap`` between them."""
    s = rng.uniform([0.05, 0.06, 0.05], [0.08, 0.10, 0.11])
    a = SceneObject(f"crate{tag}", "box", [box(at(-s[0] / 2, 0, s[2] / 2), s, yaw)])
    other = rng.choice(["box", "cylinder", "sphere"])
    if other == "box":
        t = rng.uniform([0.04, 0.05, 0.04], [0.08, 0.09, 0.10])
        b = SceneObject(f"carton{tag}", "box", [box(at(gap + t[0] / 2, 0, t[2] / 2), t, yaw)])
    elif other == "cylinder":
        r, h = rng.uniform(0.03, 0.04), rng.uniform(0.06, 0.11)
        b = SceneObject(f"mug{tag}", "cup", [cylinder(at(gap + r, 0, 0), r, h, yaw)])
    else:
        r = rng.uniform(0.025, min(0.04, s[2]))
        b = SceneObject(f"orange{tag}", "orange", [sphere(at(gap + r, 0, r), r, yaw)])
    return [a, b]


def _template_beside(rng, origin, yaw, tag):
    return _pair_shapes(rng, _local(origin, yaw), yaw, tag, 0.0)


def _template_near(rng, origin, yaw, tag):
    return _pair_shapes(rng, _local(origin, yaw), yaw, tag, float(rng.uniform(0.015, 0.05)))


TEMPLATES = {
    "single": _template_single,
    "plate": _template_plate,
    "knife_on_board": _template_knife_on_board,
    "holder": _template_holder,
    "tower": _template_tower,
    "beside": _template_beside,
    "near": _template_near,
}

# where groups go on the table: a 3 x 2 grid of slots 0.3 m apart (groups fit in ~0.26 m)
_SLOTS = [(x, y) for y in (0.12, -0.14) for x in (-0.3, 0.0, 0.3)]


def make_scene(seed: int = 0, *, groups: list[str] | None = None, n_groups: int = 4) -> Scene:
    """A random table-top scene; ``groups`` picks templates by name (see :data:`TEMPLATES`).

    Groups are placed in separate slots of the table with a random turn about z, so two
    groups never overlap; objects of neighbouring groups may still come within the
    reasoning's radius of each other.
    """
    rng = np.random.default_rng(seed)
    if groups is None:
        if not 1 <= n_groups <= len(_SLOTS):
            raise InputError(f"n_groups: must lie in 1..{len(_SLOTS)}, got {n_groups}")
        groups = list(rng.choice(list(TEMPLATES), size=n_groups))
    if len(groups) > len(_SLOTS):
        raise InputError(f"groups: at most {len(_SLOTS)} groups fit on the table, got {len(groups)}")
    for g in groups:
        if g not in TEMPLATES:
            raise InputError(f"groups: unknown template {g!r}; known: {', '.join(TEMPLATES)}")
    slots = rng.permutation(len(_SLOTS))[: len(groups)]
    objects = [_table()]
    membership = {"table": "table"}
    for i, (g, slot) in enumerate(zip(groups, slots)):
        x, y = _SLOTS[slot]
        origin = (x + rng.uniform(-0.02, 0.02), y + rng.uniform(-0.02, 0.02), 0.0)
        yaw = float(rng.uniform(-np.pi, np.pi))
        for obj in TEMPLATES[g](rng, origin, yaw, str(i + 1)):
            objects.append(obj)
            membership[obj.name] = g
    return Scene(objects, membership)


# --- the depth camera ---------------------------------------------------------------------


@dataclass(frozen=True)
class DepthCamera:
    """A pinhole depth camera looking from ``eye`` at ``target`` (z up)."""

    eye: tuple[float, float, float]
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    width: int = 640
    height: int = 480
    focal_px: float = 570.0
    near: float = 0.4
    far: float = 3.5

    def scaled(self, factor: float) -> DepthCamera:
        """The same camera with its resolution (and focal length) scaled by ``factor``."""
        return DepthCamera(
            self.eye, self.target, max(8, round(self.width * factor)),
            max(6, round(self.height * factor)), self.focal_px * factor, self.near, self.far,
        )

    def extrinsic(self) -> np.ndarray:
        """World-to-camera 4x4 matrix (camera looks along +z, image y down)."""
        eye = np.asarray(self.eye, dtype=float)
        fwd = np.asarray(self.target, dtype=float) - eye
        fwd /= np.linalg.norm(fwd)
        right = np.cross(fwd, [0.0, 0.0, 1.0])
        if np.linalg.norm(right) < 1e-9:
            right = np.array([1.0, 0.0, 0.0])
        right /= np.linalg.norm(right)
        down = np.cross(fwd, right)
        R = np.stack([right, down, fwd])
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = -R @ eye
        return T


def camera_ring(n: int = 1, *, distance: float = 1.0, elevation_deg: float = 50.0,
                spread_deg: float = 70.0, seed: int | None = None) -> list[DepthCamera]:
    """``n`` cameras in front of the table (at -y), ``distance`` from its centre.

    One camera looks from straight in front; more are spread over ``spread_deg`` of
    azimuth. With ``seed`` the azimuths and elevations are jittered a little.
    """
    rng = np.random.default_rng(seed) if seed is not None else None
    cams = []
    for i in range(n):
        az = 0.0 if n == 1 else -spread_deg / 2 + spread_deg * i / (n - 1)
        el = elevation_deg
        if rng is not None:
            az += rng.uniform(-10, 10)
            el += rng.uniform(-8, 8)
        a, e = np.radians(az - 90.0), np.radians(el)
        eye = distance * np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        cams.append(DepthCamera(tuple(eye)))
    return cams


def xtion_sigma(z: np.ndarray) -> np.ndarray:
    """Axial depth noise (metres) of a Kinect/Xtion-class sensor at depth ``z`` (metres)."""
    return 0.0012 + 0.0019 * (np.asarray(z) - 0.4) ** 2


def observe(scene: Scene, cameras: list[DepthCamera], *, noise: float = 1.0,
            dropout: float = 0.03, edge_dropout: float = 0.5, seed: int = 0) -> dict[str, np.ndarray]:
    """Ray cast ``scene`` from ``cameras``; return ``{object name: (N, 3) points}``.

    ``noise`` scales the Xtion-like axial noise (0 = exact depth); ``dropout`` is the share
    of pixels lost at random; ``edge_dropout`` the chance of losing a pixel whose depth
    differs from a neighbour's by more than 2 cm. Objects no camera sees are left out.
    """
    import open3d as o3d

    if noise < 0 or not np.isfinite(noise):
        raise InputError(f"noise: must be a non-negative number, got {noise}")
    if not 0.0 <= dropout < 1.0 or not 0.0 <= edge_dropout <= 1.0:
        raise InputError("dropout, edge_dropout: must be probabilities")
    rng = np.random.default_rng(seed)
    rc = o3d.t.geometry.RaycastingScene()
    owner: dict[int, int] = {}
    for oi, obj in enumerate(scene.objects):
        for part in obj.parts:
            gid = rc.add_triangles(
                o3d.core.Tensor(part.vertices.astype(np.float32)),
                o3d.core.Tensor(part.triangles.astype(np.uint32)),
            )
            owner[int(gid)] = oi
    lookup = np.full(max(owner) + 2, -1, dtype=np.int64)
    for gid, oi in owner.items():
        lookup[gid] = oi
    chunks: dict[int, list[np.ndarray]] = {}
    for cam in cameras:
        K = np.array([[cam.focal_px, 0, cam.width / 2], [0, cam.focal_px, cam.height / 2], [0, 0, 1.0]])
        rays = o3d.t.geometry.RaycastingScene.create_rays_pinhole(
            o3d.core.Tensor(K), o3d.core.Tensor(cam.extrinsic()), cam.width, cam.height
        )
        hit = rc.cast_rays(rays)
        t = hit["t_hit"].numpy()
        gid = hit["geometry_ids"].numpy().astype(np.int64)
        r = rays.numpy()
        origin, direction = r[..., :3], r[..., 3:]
        fwd = cam.extrinsic()[2, :3]
        depth = t * (direction @ fwd)  # distance along the optical axis
        valid = np.isfinite(t) & (depth > cam.near) & (depth < cam.far)
        # dropouts at depth discontinuities, then at random
        d = np.where(valid, depth, np.inf)
        jump = np.zeros_like(valid)
        for axis in (0, 1):
            with np.errstate(invalid="ignore"):
                diff = np.abs(np.diff(d, axis=axis))
            big = ~(diff < 0.02)
            if axis == 0:
                jump[1:, :] |= big
                jump[:-1, :] |= big
            else:
                jump[:, 1:] |= big
                jump[:, :-1] |= big
        valid &= ~(jump & (rng.random(valid.shape) < edge_dropout))
        valid &= rng.random(valid.shape) >= dropout
        z = depth[valid]
        noisy = z + rng.normal(0.0, 1.0, z.shape) * xtion_sigma(z) * noise
        pts = origin[valid] + direction[valid] * (t[valid] * noisy / z)[:, None]
        objs = lookup[np.clip(gid[valid], 0, len(lookup) - 1)]
        for oi in np.unique(objs):
            if oi >= 0:
                chunks.setdefault(int(oi), []).append(pts[objs == oi])
    return {scene.objects[oi].name: np.vstack(c).astype(float) for oi, c in sorted(chunks.items())}
