"""The simulated cell (thesis Fig. 3.11 in simulation): pybullet, the KUKA iiwa, an RGB-D camera.

pybullet runs in DIRECT mode (no window). The cell holds

* the LBR iiwa model of ``pybullet_data`` (:class:`secplan.robot.ik.KukaArm`) with the WSG-50
  gripper of ``pybullet_data`` on its flange, position controlled: every motion is an IK
  solution inside the joint limits and a ruckig jerk-limited trajectory
  (:mod:`secplan.robot.trajectory`) along a Cartesian DMP path
  (:mod:`secplan.robot.dmp`), played back at 20 Hz;
* a table slab and the scene's objects as boxes with mass, from the scene's positions and
  sizes or the invented layout of :mod:`secplan.robot.layout`;
* three simulated RGB-D cameras with segmentation (front, left, right, looking down on the
  table) whose depth images are back-projected into per-object point clouds; the clouds go
  to :func:`secplan.geometry.perceive`, which gives the **perceived** SEM, poses and ESEC
  free directions (:meth:`SimCell.perceive`).

What each movement primitive does to the objects (where a placed object goes, how a cut
splits its box, what a pour reveals) is the kinematic cell's bookkeeping
(:class:`secplan.robot.kinematic.KinematicCell`), which this class extends: the arm really
moves there, a grasped object is attached rigidly to the gripper (a fixed constraint in
effect: its pose follows the TCP), and after every primitive the free objects are simulated
under gravity until they rest and their poses are read back - so an object released in mid
air falls, and placements that do not hold show up in the next observation. Objects are
kept upright (their orientation is reset; poses are read as positions only).

:meth:`SimCell.observe` is the tracker of the backend protocol: touching pairs from the
physics engine's closest points (within 3 mm), plus the hand's contacts.

The arm and gripper do not collide with anything (they are moved, not simulated): the
thesis's arm knew what it touched from its own state and force sensing, and collision-free
path planning is not part of the thesis's execution layer.
"""

from __future__ import annotations

import time

import networkx as nx
import numpy as np
from secplan.robot.backend import ExecutionError
from secplan.robot.ik import HOME_Q, KukaArm
from secplan.robot.kinematic import KinematicCell
from secplan.robot.layout import Box
from secplan.sec.ontology import HAND
from secplan.sec.scene import Scene, scene_from_dict

from secplan.errors import InputError

TOUCH = 0.003  # metres: closest-point distance read as touching by the tracker
PLAYBACK_DT = 0.05  # seconds between played-back trajectory samples
SETTLE_STEPS = 120  # physics steps (1/240 s) after each primitive
#: (eye, target) of the three cameras, metres, world frame
CAMERAS = (((1.35, 0.0, 0.75), (0.55, 0.0, 0.0)),
           ((0.55, 0.95, 0.70), (0.55, 0.0, 0.0)),
           ((0.55, -0.95, 0.70), (0.55, 0.0, 0.0)))
KEEP_OUT = "__base_keep_out"
INNER = 0.32  # metres: no placements closer to the base axis (plus clearance)
WIDTH, HEIGHT, FOV, NEAR, FAR = 320, 240, 55.0, 0.05, 3.0


class SimCell(KinematicCell):
    """The pybullet cell; see the module docstring. ``dmp``: Cartesian paths from the DMPs
    of :mod:`secplan.robot.dmp` (True) or straight lines (False)."""

    name = "sim"

    def __init__(self, scene: Scene, *, dmp: bool = True, cameras=CAMERAS) -> None:
        import pybullet as p

        super().__init__(scene)
        self.p = p
        self.cid = p.connect(p.DIRECT)
        p.setGravity(0, 0, -9.81, physicsClientId=self.cid)
        p.setPhysicsEngineParameter(numSolverIterations=50, physicsClientId=self.cid)
        self.cameras = cameras
        self.arm = KukaArm(self.cid)
        self.q = HOME_Q.copy()
        self.gripper = self._load_gripper()
        for body in (self.arm.body, self.gripper):
            for link in range(-1, p.getNumJoints(body, physicsClientId=self.cid)):
                p.setCollisionFilterGroupMask(body, link, 0, 0, physicsClientId=self.cid)
        self.bodies: dict[str, int] = {}
        self.body_size: dict[str, np.ndarray] = {}
        self.grip_offset = np.zeros(3)
        self.stats = {"dmp": 0.0, "ik": 0.0, "trajectory": 0.0, "physics": 0.0, "camera": 0.0,
                      "geometry": 0.0, "motion_s": 0.0}
        self.shaper = None
        if dmp:
            from secplan.robot.dmp import PathShaper

            self.shaper = PathShaper()
        self._category = "pick_and_place"
        self._sync(settle=True)
        self.arm.set(self.q)
        self._place_gripper()

    def close(self) -> None:
        """Disconnect the physics client (once; closing again does nothing)."""
        if self.cid is not None:
            self.p.disconnect(self.cid)
            self.cid = None

    def __enter__(self) -> SimCell:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ bodies
    def _load_gripper(self) -> int:
        import pybullet_data

        path = pybullet_data.getDataPath() + "/gripper/wsg50_one_motor_gripper_new_free_base.sdf"
        return self.p.loadSDF(path, physicsClientId=self.cid)[0]

    def _place_gripper(self) -> None:
        pos, orn = self.arm.flange_pose()
        self.p.resetBasePositionAndOrientation(self.gripper, pos.tolist(), orn.tolist(),
                                               physicsClientId=self.cid)

    def _make_body(self, name: str, box: Box) -> int:
        p, cid = self.p, self.cid
        half = (box.size / 2).tolist()
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
        rgba = [c / 255 for c in self.palette[name]] + [1.0]
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=cid)
        mass = 0.0 if name in self.supports else 0.2
        body = p.createMultiBody(mass, col, vis, box.centre.tolist(), physicsClientId=cid)
        p.changeDynamics(body, -1, lateralFriction=0.8, restitution=0.0, physicsClientId=cid)
        return body

    def _sync(self, settle: bool) -> None:
        """Make the pybullet bodies match the bookkeeping boxes; let free objects settle
        under gravity and read their positions back."""
        p, cid = self.p, self.cid
        for name in [n for n in self.bodies if n not in self.boxes]:
            p.removeBody(self.bodies.pop(name), physicsClientId=cid)
            self.body_size.pop(name)
        for name, box in self.boxes.items():
            if name in self.bodies and not np.allclose(self.body_size[name], box.size):
                p.removeBody(self.bodies.pop(name), physicsClientId=cid)
            if name not in self.bodies:
                self.bodies[name] = self._make_body(name, box)
                self.body_size[name] = box.size.copy()
            p.resetBasePositionAndOrientation(self.bodies[name], box.centre.tolist(), [0, 0, 0, 1],
                                              physicsClientId=cid)
            p.resetBaseVelocity(self.bodies[name], [0, 0, 0], [0, 0, 0], physicsClientId=cid)
        if not settle:
            return
        t = time.perf_counter()
        held = self.bodies.get(self.held) if self.held else None
        if held is not None:  # attached to the gripper: no gravity on it
            p.changeDynamics(held, -1, mass=0.0, physicsClientId=cid)
        for _ in range(SETTLE_STEPS):
            p.stepSimulation(physicsClientId=cid)
        if held is not None:
            p.changeDynamics(held, -1, mass=0.2, physicsClientId=cid)
        for name, body in self.bodies.items():
            if name in self.supports or body == held:
                continue
            pos, _orn = p.getBasePositionAndOrientation(body, physicsClientId=cid)
            self.boxes[name].centre = np.array(pos, float)
            p.resetBasePositionAndOrientation(body, list(pos), [0, 0, 0, 1], physicsClientId=cid)
        self.stats["physics"] += time.perf_counter() - t

    # ------------------------------------------------------------------ arm motion
    def _reach(self, point: np.ndarray, what: str) -> None:
        t = time.perf_counter()
        try:
            self.arm.solve(np.asarray(point, float), seed=self.q, what=what)
        finally:
            self.arm.set(self.q)
            self.stats["ik"] += time.perf_counter() - t

    def _move_tcp(self, point: np.ndarray, what: str) -> None:
        from secplan.robot.trajectory import waypoint_motion

        point = np.asarray(point, float)
        if np.linalg.norm(point - self.tcp) < 1e-3:
            return
        t = time.perf_counter()
        if self.shaper is not None:
            path = self.shaper.path(self._category, self.tcp, point)
        else:
            path = np.linspace(self.tcp, point, 6)
        t = self._tick("dmp", t)
        qs, seed = [self.q], self.q
        try:
            for k, x in enumerate(path[1:], 1):
                last = k == len(path) - 1
                seed = self.arm.solve(x, seed=seed, what=what, tol=0.005 if last else 0.02)
                qs.append(seed)
        finally:
            self.arm.set(self.q)
        t = self._tick("ik", t)
        traj = waypoint_motion(qs)
        t = self._tick("trajectory", t)
        obj = self.bodies.get(self.held) if self.held else None
        for s in np.append(np.arange(0.0, traj.duration, PLAYBACK_DT), traj.duration):
            q = traj.at(s)[0]
            self.arm.set(q)
            self._place_gripper()
            if obj is not None:
                tcp = self.arm.forward(q)
                self.p.resetBasePositionAndOrientation(obj, (tcp - self.grip_offset).tolist(),
                                                       [0, 0, 0, 1], physicsClientId=self.cid)
        self.stats["motion_s"] += traj.duration
        self._tick("physics", t)
        self.q = np.asarray(traj.end, float)
        self.path_length += float(np.linalg.norm(point - self.tcp))
        self.tcp = point

    def _tick(self, key: str, t: float) -> float:
        now = time.perf_counter()
        self.stats[key] += now - t
        return now

    def _free_spot(self, obj: str, dest: str, prefer: np.ndarray | None = None) -> np.ndarray:
        """The kinematic cell's free spot, kept out of the ring around the base where the
        tool cannot point down (joint 4 would pass its 120 degree limit): a keep-out box
        stands in for it while the spot is chosen."""
        self.boxes[KEEP_OUT] = Box(np.array([0.0, 0.0, 0.0]), np.array([2 * INNER, 2 * INNER, 2.0]))
        try:
            return super()._free_spot(obj, dest, prefer)
        finally:
            del self.boxes[KEEP_OUT]

    def _carry(self, name: str, centre: np.ndarray) -> None:
        box = self.boxes[name]
        self._move_tcp(np.asarray(centre, float) + [0, 0, box.size[2] / 2], f"transport of {name}")
        box.centre = np.asarray(centre, float)

    # ------------------------------------------------------------------ protocol
    def execute(self, prim) -> None:
        """Run one primitive with the arm, then let the objects settle (see module doc)."""
        self._category = _category(prim)
        was_held = self.held
        super().execute(prim)
        if prim.name == "grasp" and self.held is not None:
            self.grip_offset = self.tcp - self.boxes[self.held].centre
        self._sync(settle=self.held is None or was_held is None)

    def recover(self) -> None:
        """Put down what the hand holds where it was taken from, and go home."""
        held = self.held
        super().recover()
        if held is not None:
            self.log.append(f"recover: {held} set down")
        from secplan.robot.trajectory import joint_motion

        traj = joint_motion(self.q, HOME_Q)
        self.stats["motion_s"] += traj.duration
        self.q = HOME_Q.copy()
        self.arm.set(self.q)
        self._place_gripper()
        self.tcp = self.arm.forward(self.q)
        self.arm.set(self.q)
        self._sync(settle=True)

    def _pairs_touching(self) -> set[tuple[str, str]]:
        p, cid = self.p, self.cid
        names = sorted(self.bodies)
        out = set()
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                if p.getClosestPoints(self.bodies[a], self.bodies[b], TOUCH, physicsClientId=cid):
                    out.add((a, b))
        return out

    def observe(self) -> nx.Graph:
        """One keyframe from the tracker: touching pairs from the physics engine (seen
        through the camera faults' merging), plus the hand's contacts."""
        G = nx.Graph()
        seen = lambda n: self.merged.get(n, n)
        for n, b in self.boxes.items():
            m = seen(n)
            if m not in G:
                G.add_node(m, support=m in self.supports, present=True, kind=self.kinds.get(m, m),
                           position=[round(float(x), 4) for x in b.centre])
        for a, b in self._pairs_touching():
            if seen(a) != seen(b):
                G.add_edge(seen(a), seen(b), relation="T")
        for h in sorted(self.hidden):
            G.add_node(h, support=False, present=False, kind=self.kinds.get(h, h))
        G.graph["inside"] = {h: seen(o) for h, o in self.hidden.items()}
        touched = {seen(c) for c in self.contacts} & set(G.nodes)
        if touched:
            G.add_node(HAND, support=False, present=True, kind=HAND)
            for c in sorted(touched):
                G.add_edge(HAND, c, relation="T")
        return G

    # ------------------------------------------------------------------ camera
    def _render(self, eye, target, *, rgb_only: bool = False):
        p = self.p
        view = p.computeViewMatrix(eye, target, [0, 0, 1])
        proj = p.computeProjectionMatrixFOV(FOV, WIDTH / HEIGHT, NEAR, FAR)
        flags = p.ER_NO_SEGMENTATION_MASK if rgb_only else 0
        _w, _h, rgb, depth, seg = p.getCameraImage(WIDTH, HEIGHT, view, proj, flags=flags,
                                                   renderer=p.ER_TINY_RENDERER,
                                                   physicsClientId=self.cid)
        rgb = np.reshape(rgb, (HEIGHT, WIDTH, 4))[:, :, :3].astype(np.uint8)
        return rgb, np.reshape(depth, (HEIGHT, WIDTH)), np.reshape(seg, (HEIGHT, WIDTH)), view, proj

    def clouds(self, *, noise: float = 0.0, dropout: float = 0.0,
               rng: np.random.Generator | None = None) -> dict[str, np.ndarray]:
        """Per-object point clouds (world frame) from the cameras' depth and segmentation,
        named as the camera's tracker sees them (a merged piece counts as its parent).

        ``noise`` scales a Kinect/Xtion-like depth error (Gaussian along each camera ray,
        :func:`secplan.geometry.synthetic.xtion_sigma` of the range; 0 = exact depth, the
        default); ``dropout`` is the share of points lost at random; ``rng`` draws both.
        """
        t = time.perf_counter()
        if noise or dropout:
            rng = rng if rng is not None else np.random.default_rng(0)
        by_body = {b: n for n, b in self.bodies.items()}
        parts: dict[str, list[np.ndarray]] = {}
        for eye, target in self.cameras:
            _rgb, depth, seg, view, proj = self._render(eye, target)
            pts, ids = _backproject(depth, seg, view, proj)
            if noise or dropout:
                pts, ids = _depth_noise(pts, ids, np.asarray(eye, float), noise, dropout, rng)
            for body in np.unique(ids):
                name = by_body.get(int(body))
                if name is None:
                    continue
                parts.setdefault(self.merged.get(name, name), []).append(pts[ids == body])
        self.stats["camera"] += time.perf_counter() - t
        return {n: np.concatenate(v) for n, v in parts.items()}

    def perceive(self) -> Scene:
        """The scene as the cameras and the geometry module see it (nothing held)."""
        from secplan.geometry.relations import perceive as geometry_perceive

        if self.held is not None:
            raise ExecutionError(f"cannot perceive the scene while holding {self.held}")
        self._sync(settle=True)  # an external push (fault injection) moved the bookkeeping
        clouds = self.clouds()
        t = time.perf_counter()
        try:
            found = geometry_perceive(clouds, supports=list(self.supports)).scene
        except InputError as exc:
            raise ExecutionError(f"perception failed: {exc}") from None
        finally:
            self.stats["geometry"] += time.perf_counter() - t
        for n in found["objects"]:
            if n not in self.order:
                self.order.append(n)
        objects = [n for n in self.order if n in found["objects"]]
        contains: dict[str, list[str]] = {}
        for h, holder in sorted(self.hidden.items()):  # the robot remembers what it covered
            contains.setdefault(self.merged.get(holder, holder), []).append(h)
        data = {"objects": objects, "supports": self.supports, "relations": found["relations"],
                "kinds": {n: k for n, k in self.kinds.items() if n in objects and k != n},
                "positions": {n: found["positions"][n] for n in objects if n not in self.supports},
                "sizes": {n: found["sizes"][n] for n in objects if n not in self.supports},
                "esec": found["esec"]}
        if contains:
            data["contains"] = contains
        try:
            return scene_from_dict(data, source="<sim camera>")
        except InputError as exc:
            raise ExecutionError(f"the perceived scene is not a valid SEM: {exc}") from None

    def snapshot(self) -> np.ndarray:
        """RGB image of the front camera, for --record."""
        eye, target = self.cameras[0]
        return self._render(eye, target, rgb_only=True)[0]

    def snapshot_labels(self) -> dict[str, tuple[float, float]]:
        """Each visible object's pixel in :meth:`snapshot`: the top centre of its body,
        projected through the front camera's view and projection matrices."""
        eye, target = self.cameras[0]
        view = self.p.computeViewMatrix(eye, target, [0, 0, 1])
        proj = self.p.computeProjectionMatrixFOV(FOV, WIDTH / HEIGHT, NEAR, FAR)
        M = (np.asarray(proj, float).reshape(4, 4, order="F")
             @ np.asarray(view, float).reshape(4, 4, order="F"))
        out: dict[str, tuple[float, float]] = {}
        for name, bs in self._visible().items():
            top = max(bs, key=lambda b: b.high[2])
            x, y, _z, w = M @ np.array([*top.centre[:2], top.high[2], 1.0])
            if w <= 0:
                continue  # behind the camera
            out[name] = ((x / w + 1) / 2 * WIDTH, (1 - y / w) / 2 * HEIGHT)
        return out


def _category(prim) -> str:
    """The DMP goal category of a primitive (thesis: pick and place, push, cut, pour)."""
    mode = prim.mode
    if mode.startswith("push") or mode == "contact":
        return "push"
    if mode.startswith("cut") or mode in ("chop", "rip", "bend"):
        return "cut"
    if mode in ("pour_above", "pour", "dip"):
        return "pour"
    return "pick_and_place"


def _depth_noise(pts: np.ndarray, ids: np.ndarray, eye: np.ndarray, noise: float, dropout: float,
                 rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Move every point along its camera ray by N(0, noise * xtion_sigma(range)); drop a
    ``dropout`` share at random."""
    from secplan.geometry.synthetic import xtion_sigma

    keep = rng.random(len(pts)) >= dropout
    pts, ids = pts[keep], ids[keep]
    ray = pts - eye
    rng_m = np.linalg.norm(ray, axis=1, keepdims=True)
    shift = rng.normal(size=(len(pts), 1)) * noise * xtion_sigma(rng_m)
    return pts + ray / np.maximum(rng_m, 1e-9) * shift, ids


def _backproject(depth: np.ndarray, seg: np.ndarray, view, proj) -> tuple[np.ndarray, np.ndarray]:
    """World points and body ids of the pixels that hit something (OpenGL depth buffer)."""
    h, w = depth.shape
    V = np.asarray(view, float).reshape(4, 4, order="F")
    P = np.asarray(proj, float).reshape(4, 4, order="F")
    inv = np.linalg.inv(P @ V)
    mask = (seg >= 0) & (depth < 0.9999)
    ys, xs = np.nonzero(mask)
    ndc = np.stack([(2 * xs + 1) / w - 1, 1 - (2 * ys + 1) / h, 2 * depth[ys, xs] - 1,
                    np.ones(len(xs))])
    world = inv @ ndc
    pts = (world[:3] / world[3]).T
    return pts, (seg[ys, xs] & ((1 << 24) - 1))
