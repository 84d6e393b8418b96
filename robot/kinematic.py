"""The kinematic cell: a fast backend without physics (objects attached when grasped).

Objects are axis-aligned boxes (:mod:`secplan.robot.layout`); the observed SEM is computed
from the boxes (face contact within 2 mm is touching) plus the hand's contacts - the robot
knows what it touches (force sensing in a real arm). Movement primitives act directly on the
boxes: a grasped object follows the hand, a placed object stands on the top face of its
destination at the free spot nearest to where it came from, a cut splits main's box in two.
Targets farther than the arm's reach from its shoulder are reported as
:class:`~secplan.robot.backend.Unreachable` (the LBR iiwa 7 R800: 0.80 m).

Fault injection (:mod:`secplan.robot.faults`, through the
:class:`~secplan.robot.backend.FaultInjection` methods below) changes what the cell does (an object slips
from the gripper, an external push) or what its camera reports (a cut piece merged into its
parent).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from secplan.robot.backend import ExecutionError, Unreachable
from secplan.robot.layout import Box, layout, touching_pairs
from secplan.robot.primitives import PrimitiveCall
from secplan.sec.ontology import HAND
from secplan.sec.scene import Scene, scene_from_dict
from secplan.sec.state import bits

from secplan.errors import InputError
from secplan.palette import Palette

SHOULDER = np.array([0.0, 0.0, 0.34])  # LBR iiwa: joint 2 axis above the base
REACH = 0.80  # metres from the shoulder to the flange, LBR iiwa 7 R800
HOME = np.array([0.35, 0.0, 0.55])
LIFT = 0.15
CLEAR = 0.02  # free-spot clearance to other objects


class KinematicCell:
    """Boxes, a hand and a camera that reports SEMs; see the module docstring."""

    name = "kinematic"

    def __init__(self, scene: Scene) -> None:
        world, st = scene.world, scene.state
        names = world.all_names(st)
        self.supports = [names[i] for i in bits(world.supports)]
        self.boxes: dict[str, Box] = layout(scene)
        self.kinds = {n: world.kind(st, i) for i, n in enumerate(names)}
        self.order = list(names)  # perceived scenes keep the ids of the scene file
        self.hidden: dict[str, str] = {names[h]: names[o] for h, o in st.inside}
        self.held: str | None = None
        self.contacts: set[str] = set()
        self.tcp = HOME.copy()
        self.taken_from: dict[str, str] = {}
        self.pour_target: str | None = None
        self.dipped: str | None = None
        self.drop: set[str] = set()  # objects that slip from the gripper on their next transport
        self.merged: dict[str, str] = {}  # camera faults: object -> the object it is seen as
        self.path_length = 0.0
        self.log: list[str] = []
        # one colour per object for the whole run (pictures, the sim cell's bodies)
        self.palette = Palette(list(names) + list(self.hidden), supports=self.supports)
        self.palette.fix(HAND, (0, 0, 0))

    # ------------------------------------------------------------------ camera
    def _visible(self) -> dict[str, list[Box]]:
        out: dict[str, list[Box]] = {}
        for n, b in self.boxes.items():
            out.setdefault(self.merged.get(n, n), []).append(b)
        return out

    def observe(self) -> nx.Graph:
        """One keyframe: the SEM graph of what the camera sees, with the hand's contacts."""
        vis = self._visible()
        G = nx.Graph()
        for n, bs in vis.items():
            G.add_node(n, support=n in self.supports, present=True, kind=self.kinds.get(n, n),
                       position=[round(float(x), 4) for x in bs[0].centre])
        for a, b in touching_pairs(vis):
            G.add_edge(a, b, relation="T")
        for h, holder in sorted(self.hidden.items()):  # known to be inside: absent, A
            G.add_node(h, support=False, present=False, kind=self.kinds.get(h, h))
        G.graph["inside"] = {h: self.merged.get(o, o) for h, o in self.hidden.items()}
        touched = {self.merged.get(c, c) for c in self.contacts} & set(G.nodes)
        if touched:
            G.add_node(HAND, support=False, present=True, kind=HAND)
            for c in sorted(touched):
                G.add_edge(HAND, c, relation="T")
        return G

    def perceive(self) -> Scene:
        """The current scene as the camera sees it (the planner's format), nothing held."""
        if self.held is not None:
            raise ExecutionError(f"cannot perceive the scene while holding {self.held}")
        vis = self._visible()
        for n in vis:
            if n not in self.order:
                self.order.append(n)
        objects = [n for n in self.order if n in vis]
        rel = [f"{a} touches {b}" for a, b in sorted(touching_pairs(vis))]
        contains: dict[str, list[str]] = {}
        for h, holder in sorted(self.hidden.items()):
            contains.setdefault(self.merged.get(holder, holder), []).append(h)
        data = {"objects": objects, "supports": self.supports, "relations": rel,
                "kinds": {n: k for n, k in self.kinds.items() if n in vis and k != n},
                "positions": {n: [round(float(x), 4) for x in vis[n][0].centre] for n in objects
                              if n not in self.supports},
                "sizes": {n: [round(float(x), 4) for x in vis[n][0].size] for n in objects
                          if n not in self.supports}}
        if contains:
            data["contains"] = contains
        try:
            return scene_from_dict(data, source=f"<{self.name} camera>")
        except InputError as exc:
            raise ExecutionError(f"the perceived scene is not a valid SEM: {exc}") from None

    # ------------------------------------------------------------------ geometry helpers
    def _reach(self, point: np.ndarray, what: str) -> None:
        d = float(np.linalg.norm(point - SHOULDER))
        if d > REACH:
            raise Unreachable(f"{what} at ({point[0]:.2f}, {point[1]:.2f}, {point[2]:.2f}) is "
                              f"{d:.2f} m from the shoulder; the arm reaches {REACH:.2f} m")

    def _move_tcp(self, point: np.ndarray, what: str) -> None:
        point = np.asarray(point, float)
        self._reach(point, what)
        self.path_length += float(np.linalg.norm(point - self.tcp))
        self.tcp = point

    def _box(self, name: str | None) -> Box:
        if name is None or name not in self.boxes:
            raise ExecutionError(f"object {name!r} is not in the cell")
        return self.boxes[name]

    def _under(self, name: str) -> str | None:
        """What ``name`` stands on (the highest box touching its bottom face)."""
        b = self.boxes[name]
        best, top = None, -np.inf
        for n, o in self.boxes.items():
            if n == name:
                continue
            from secplan.robot.layout import gaps

            g = gaps(b, o)
            if g[0] < 0 and g[1] < 0 and abs(b.low[2] - o.top) < 0.003 and o.top > top:
                best, top = n, o.top
        return best

    def _carry(self, name: str, centre: np.ndarray) -> None:
        self.boxes[name].centre = np.asarray(centre, float)
        self.tcp = self.boxes[name].centre + np.array([0, 0, self.boxes[name].size[2] / 2])

    def _free_spot(self, obj: str, dest: str, prefer: np.ndarray | None = None) -> np.ndarray:
        """Centre for ``obj`` standing on ``dest``'s top, touching nothing else."""
        ob, db = self._box(obj), self._box(dest)
        half = ob.size / 2
        ref = db.centre[:2] if prefer is None else np.asarray(prefer[:2], float)
        if dest in self.supports:
            lo, hi = ref - 0.35, ref + 0.35
            lo, hi = np.maximum(lo, db.low[:2] + half[:2]), np.minimum(hi, db.high[:2] - half[:2])
        else:
            lo, hi = db.low[:2] + half[:2], db.high[:2] - half[:2]
            if np.any(lo > hi):  # smaller destination: centre on it
                lo = hi = db.centre[:2]
        xs = np.arange(lo[0], hi[0] + 1e-9, 0.01) if hi[0] > lo[0] else np.array([lo[0]])
        ys = np.arange(lo[1], hi[1] + 1e-9, 0.01) if hi[1] > lo[1] else np.array([lo[1]])
        cand = np.array(np.meshgrid(xs, ys)).reshape(2, -1).T
        cand = cand[np.argsort(np.linalg.norm(cand - ref, axis=1), kind="stable")]
        z = db.top + half[2]
        others = [b for n, b in self.boxes.items() if n not in (obj, dest) and n not in self.supports]
        on_support = dest in self.supports
        from secplan.robot.layout import gaps

        # on a table keep room around other objects for later placements when possible
        for clear in ((0.08, CLEAR) if on_support else (CLEAR,)):
            for xy in cand:
                c = np.array([xy[0], xy[1], z])
                trial = Box(c, ob.size)
                if all(gaps(trial, o).max() > clear for o in others) and (
                        not on_support or float(np.linalg.norm(c - SHOULDER)) <= REACH - 0.05):
                    return c
        raise ExecutionError(f"no free place for {obj} on {dest}")

    def _settle(self, name: str) -> None:
        """Let ``name`` fall straight down onto the highest box under its centre."""
        b = self.boxes[name]
        best = -np.inf
        for n, o in self.boxes.items():
            if n == name:
                continue
            if np.all(np.abs(b.centre[:2] - o.centre[:2]) < (o.size[:2] + b.size[:2]) / 2) \
                    and o.top <= b.low[2] + 1e-6:
                best = max(best, o.top)
        b.centre[2] = best + b.size[2] / 2

    def _reveal(self, holder: str, dest: str, near: np.ndarray) -> None:
        for h in [h for h, o in self.hidden.items() if o == holder]:
            del self.hidden[h]
            self.boxes[h] = Box(np.zeros(3), np.array(_size(self.kinds.get(h, h)), float))
            self.boxes[h].centre = self._free_spot(h, dest, near)

    # ------------------------------------------------------------------ primitives
    def execute(self, p: PrimitiveCall) -> None:
        """Run one movement primitive; see the module docstring for the semantics."""
        roles = p.roles
        mode = p.mode
        self.log.append(p.label)
        if p.name == "home":
            self.contacts.clear()
            if self.held is not None:
                raise ExecutionError(f"home() while still holding {self.held}")
            self._move_tcp(HOME, "home")
            return
        target = p.target
        tb = self._box(target) if target in self.boxes else None
        if p.name == "move" and mode == "approach":
            self._move_tcp(tb.centre + np.array([0, 0, tb.size[2] / 2]) + 0.10 * np.array(p.approach),
                           f"approach to {target}")
            return
        if p.name == "move" and mode == "contact":
            self._move_tcp(tb.centre, f"contact with {target}")
            self.contacts.add(target)
            return
        if p.name == "grasp":
            self._move_tcp(tb.centre, f"grasp of {target}")
            self.held = target
            self.contacts.add(target)
            self.taken_from[target] = self._under(target) or self.supports[0]
            return
        if p.name == "release":
            self.held = None
            self.contacts.clear()
            return
        if p.name == "move" and mode == "lift":
            obj = self.held
            if obj is None:
                raise ExecutionError(f"lift of {target}: the hand holds nothing")
            old = self.boxes[obj].centre.copy()
            if self.dipped:  # fill: the load goes into main as it leaves the container
                self.hidden[self.dipped] = obj
                del self.boxes[self.dipped]
                self.dipped = None
            self._reach(old + [0, 0, LIFT], f"lift of {obj}")
            self._carry(obj, old + [0, 0, LIFT])
            if "hidden" in roles and obj == roles["main"][0]:  # uncover: what was under main shows
                ground = roles.get("ground", self.supports)[0]
                self._reveal(obj, ground, old)
            return
        if p.name == "move" and mode in ("place_on", "place", "cover", "pour_above", "dip",
                                         "cut_start", "cut_through", "rip", "bend"):
            return self._transport(p)
        if p.name == "rotate" and mode == "pour":
            if self.pour_target is None:
                raise ExecutionError("pour: the bottle is not above a container")
            self._reveal(target, self.pour_target, self.boxes[self.pour_target].centre)
            self.pour_target = None
            return
        if p.name == "move" and mode in ("push_onto", "push_to", "push_over", "push_away",
                                         "push_off", "push_path"):
            return self._push(p)
        # strike, flick, press, chop, scratch, draw, stir, knead, rub, scoop, rotate, pinch,
        # squeeze: the hand works on main without changing a touching relation
        self._move_tcp(tb.centre, f"{mode} of {target}")
        self.contacts.add(target)

    def _transport(self, p: PrimitiveCall) -> None:
        obj, dest, mode, roles = self.held, p.target, p.mode, p.roles
        if obj is None:
            raise ExecutionError(f"{p.label}: the hand holds nothing")
        start = self.boxes[obj].centre.copy()
        if mode == "pour_above":
            db = self._box(dest)
            self._carry(obj, np.array([db.centre[0], db.centre[1], db.top + LIFT + self.boxes[obj].size[2] / 2]))
            self.pour_target = dest
            return
        if mode == "cut_start":
            mb = self._box(dest)
            self._move_tcp(mb.centre, f"cut at {dest}")
            self._carry(obj, np.array([mb.centre[0], mb.centre[1], mb.top + self.boxes[obj].size[2] / 2]))
            return
        if mode == "cut_through":
            piece = roles["piece"][0]
            self._split(dest, piece)
            self._carry(obj, self.boxes[obj].centre + [0, 0, 0.05])
            return
        if mode in ("rip", "bend"):
            piece = roles["piece"][0]
            self._split(dest, piece)
            self.held = piece
            self._carry(piece, self.boxes[dest].centre + [0, 0, 0.12])
            return
        if mode == "dip":
            lb = self._box(dest)
            self._carry(obj, np.array([lb.centre[0], lb.centre[1], lb.top + self.boxes[obj].size[2] / 2]))
            self.dipped = dest
            return
        if mode == "cover":
            sec = self._box(dest)
            support = self._under(dest) or self.supports[0]
            centre = np.array([sec.centre[0], sec.centre[1], self.boxes[support].top
                               + self.boxes[obj].size[2] / 2])
            self._reach(centre, f"cover of {dest}")
            self.hidden[dest] = obj
            del self.boxes[dest]
            self._carry(obj, centre)
            return
        prefer = start if dest in self.supports or self.taken_from.get(obj) == dest else None
        centre = self._free_spot(obj, dest, prefer)
        if obj in self.drop:  # fault: it slips half way
            self.drop.discard(obj)
            mid = (start + centre) / 2
            self.boxes[obj].centre = mid
            self._settle(obj)
            self.held = None
            self.contacts.discard(obj)
            self.log.append(f"fault: {obj} slipped from the gripper")
            return
        self._move_tcp(centre + [0, 0, self.boxes[obj].size[2] / 2], f"place of {obj} on {dest}")
        self._carry(obj, centre)

    def _split(self, main: str, piece: str) -> None:
        mb = self._box(main)
        axis = int(np.argmax(mb.size[:2]))
        keep = mb.size[axis] * 0.6
        lo = mb.low[axis]
        pc = mb.centre.copy()
        psize = mb.size.copy()
        psize[axis] = mb.size[axis] - keep
        pc[axis] = lo + keep + psize[axis] / 2
        mb.size[axis] = keep
        mb.centre[axis] = lo + keep / 2
        if piece in self.boxes:
            if piece not in self.merged:
                raise ExecutionError(f"a new piece {piece!r} would take the name of an existing object")
            # an earlier piece the camera never saw has this name: it keeps being seen as part
            # of its parent under a private name
            k = 1
            while f"{piece}_unseen{k}" in self.boxes:
                k += 1
            hidden_name = f"{piece}_unseen{k}"
            self.boxes[hidden_name] = self.boxes.pop(piece)
            self.merged[hidden_name] = self.merged.pop(piece)
            self.kinds[hidden_name] = self.kinds.get(piece, piece)
        self.boxes[piece] = Box(pc, psize)
        self.kinds[piece] = self.kinds.get(main, main)

    def _push(self, p: PrimitiveCall) -> None:
        main = p.roles["main"][0]
        mb = self._box(main)
        dest, mode = p.target, p.mode
        self.contacts.add(main)
        if mode in ("push_onto", "push_off"):
            ground = dest if mode == "push_onto" else p.roles.get("ground", self.supports)[0]
            old = mb.centre.copy()
            centre = self._free_spot(main, ground, None if mode == "push_onto" else old)
            self._move_tcp(centre, f"push of {main}")
            mb.centre = centre
            if mode == "push_off" and "hidden" in p.roles:
                self._reveal(main, ground, old)
            return
        if mode == "push_over":
            sec = self._box(dest)
            support = self._under(dest) or self.supports[0]
            mb.centre = np.array([sec.centre[0], sec.centre[1], self.boxes[support].top + mb.size[2] / 2])
            self._move_tcp(mb.centre, f"push of {main}")
            self.hidden[dest] = main
            del self.boxes[dest]
            return
        if mode == "push_to":
            sb = self._box(dest)
            d = mb.centre[:2] - sb.centre[:2]
            axis = int(np.argmax(np.abs(d)))
            c = mb.centre.copy()
            c[axis] = sb.centre[axis] + np.sign(d[axis]) * (sb.size[axis] + mb.size[axis]) / 2
            other = 1 - axis
            c[other] = sb.centre[other]
            self._move_tcp(c, f"push of {main} to {dest}")
            mb.centre = c
            return
        if mode == "push_away":
            sb = self._box(dest)
            d = mb.centre[:2] - sb.centre[:2]
            axis = int(np.argmax(np.abs(d)))
            c = mb.centre.copy()
            c[axis] += np.sign(d[axis]) * 0.05
            self._move_tcp(c, f"push of {main} away from {dest}")
            mb.centre = c
            return
        # push_path: slide 3 cm along y if that changes no relation, else stay
        before = touching_pairs({n: [b] for n, b in self.boxes.items()})
        for dy in (0.03, -0.03, 0.0):
            mb.centre[1] += dy
            if touching_pairs({n: [b] for n, b in self.boxes.items()}) == before:
                break
            mb.centre[1] -= dy
        self._move_tcp(mb.centre, f"push of {main}")

    # ------------------------------------------------------------------ fault injection
    # the FaultInjection protocol of secplan.robot.backend, used by secplan.robot.faults
    def slip_on_next_transport(self, obj: str) -> None:
        """``obj`` slips from the gripper half way through its next transport."""
        self.drop.add(obj)

    def hide_in(self, obj: str, parent: str) -> None:
        """The camera reports ``obj`` as part of ``parent`` from now on."""
        self.merged[obj] = parent

    def move_out_of_reach(self, obj: str) -> None:
        """Shift ``obj`` and what stands on it to x = 1.45 m, beyond the arm's reach."""
        from secplan.robot.layout import gaps

        b = self.boxes[obj]
        riders = [n for n, o in self.boxes.items() if n != obj and gaps(b, o)[0] < 0
                  and gaps(b, o)[1] < 0 and o.low[2] >= b.top - 1e-6]
        shift = np.array([1.45 - b.centre[0], 0.0, 0.0])
        for n in [obj] + riders:
            self.boxes[n].centre = self.boxes[n].centre + shift

    def external_push(self, obj: str) -> str:
        """Push ``obj`` 6 cm away from what it touches, or slide it along its support until
        it touches its nearest neighbour there (6 cm when it has none); a log line."""
        b = self.boxes[obj]
        under = self._under(obj)
        before = touching_pairs({n: [x] for n, x in self.boxes.items()})
        touching = [n for pair in before if obj in pair for n in pair if n not in (obj, under)]
        others = [n for n, o in self.boxes.items() if n not in (obj, under)
                  and n not in self.supports and self._under(n) == under]
        if touching:  # push it away from what it touches
            o = self.boxes[touching[0]]
            d = np.sign(b.centre[1] - o.centre[1]) or 1.0
            b.centre[1] += d * 0.06
            return f"external push: {obj} pushed 6 cm away from {touching[0]}"
        if not others:
            b.centre[1] += 0.06
            return f"external push: {obj} moved 6 cm"
        near = min(others, key=lambda n: abs(self.boxes[n].centre[1] - b.centre[1]))
        o = self.boxes[near]
        d = np.sign(o.centre[1] - b.centre[1]) or 1.0
        b.centre[1] = o.centre[1] - d * (o.size[1] + b.size[1]) / 2
        b.centre[0] = o.centre[0]
        return f"external push: {obj} slid until it touches {near}"

    def recover(self) -> None:
        """After a failed action: put a held object back where it was taken from, go home."""
        if self.held is not None:
            obj = self.held
            dest = self.taken_from.get(obj, self.supports[0])
            if dest not in self.boxes:
                dest = self.supports[0]
            self.boxes[obj].centre = self._free_spot(obj, dest, self.boxes[obj].centre)
            self.held = None
            self.log.append(f"recover: put {obj} back on {dest}")
        self.contacts.clear()
        self.tcp = HOME.copy()
        self.pour_target = None
        self.dipped = None

    #: the front view's window: y from -0.6 to 0.6 m, z from -0.05 to 0.7 m
    VIEW = (-0.6, 0.6, -0.05, 0.7)
    SNAPSHOT = (320, 200)

    def _pixel(self, y: float, z: float) -> tuple[float, float]:
        y0, y1, z0, z1 = self.VIEW
        width, height = self.SNAPSHOT
        return (y - y0) / (y1 - y0) * width, (z1 - z) / (z1 - z0) * height

    def snapshot(self) -> np.ndarray:
        """A front view (looking along +x) of the boxes as an RGB image, for --record: each
        object in its palette colour with a dark outline, far objects drawn first."""
        width, height = self.SNAPSHOT
        img = np.full((height, width, 3), 255, np.uint8)
        order = sorted(self._visible().items(), key=lambda kv: -max(b.centre[0] for b in kv[1]))
        for name, bs in order:
            colour = np.array(self.palette[name], np.uint8)
            for b in bs:
                c0, r0 = (int(v) for v in self._pixel(b.low[1], b.high[2]))
                c1, r1 = (int(v) for v in self._pixel(b.high[1], b.low[2]))
                c0, r0, c1, r1 = max(c0, 0), max(r0, 0), max(c1, 0), max(r1, 0)
                img[r0:r1, c0:c1] = (60, 60, 60)
                img[r0 + 1:max(r1 - 1, r0 + 1), c0 + 1:max(c1 - 1, c0 + 1)] = colour
        c, r = (int(v) for v in self._pixel(self.tcp[1], self.tcp[2]))
        img[max(r - 4, 0):r + 4, max(c - 4, 0):c + 4] = (0, 0, 0)
        return img

    def snapshot_labels(self) -> dict[str, tuple[float, float]]:
        """Where each visible object is in :meth:`snapshot`'s image (the top centre of its
        highest box, in pixels), for the recording's name tags."""
        out: dict[str, tuple[float, float]] = {}
        for name, bs in self._visible().items():
            top = max(bs, key=lambda b: b.high[2])
            out[name] = self._pixel(float(top.centre[1]), float(top.high[2]))
        out[HAND] = self._pixel(float(self.tcp[1]), float(self.tcp[2]) + 0.01)
        return out


def _size(kind: str):
    from secplan.robot.layout import size_for

    return size_for(kind)
