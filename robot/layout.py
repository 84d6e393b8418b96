"""Object boxes for a scene: the geometry a simulated cell is built from.

A scene from perception carries ``positions`` and ``sizes`` (box centres and extents); the
thesis scenarios are SEMs only. For those this module *invents* a layout that realises the
SEM: the table is a slab whose top is z = 0 with the robot base at the origin; objects on the
table are laid out along y in front of the robot, objects that touch side by side are placed
face to face, and objects resting on another object stand on its top face, spread out when
they do not touch each other. Sizes come from the object's kind (``apple`` 7 cm, ``board``
30 x 20 x 2 cm, ...), a 6 cm cube otherwise. The layout is checked against the SEM
(:func:`touching_pairs` must give exactly the scene's touching pairs); a scene it cannot
realise raises :class:`~secplan.errors.InputError` naming the pair.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, bits

from secplan.errors import InputError

TOUCH_TOL = 0.002  # metres: faces closer than this touch
TABLE_SIZE = (2.4, 1.6, 0.05)
TABLE_CENTRE = (0.8, 0.0, -0.025)
ROW_X = 0.55  # metres in front of the robot base where the table objects stand

#: kind keyword -> box size (x, y, z) in metres; the first keyword found in the kind wins
KIND_SIZES = (
    ("knife_holder", (0.08, 0.08, 0.12)), ("holder", (0.08, 0.08, 0.12)),
    ("knife", (0.03, 0.03, 0.20)), ("board", (0.20, 0.30, 0.02)), ("plate", (0.20, 0.20, 0.02)),
    ("bowl", (0.16, 0.16, 0.06)), ("bottle", (0.07, 0.07, 0.20)), ("cucumber", (0.05, 0.20, 0.04)),
    ("pedestal", (0.10, 0.10, 0.08)), ("apple", (0.07, 0.07, 0.07)), ("sauce", (0.10, 0.10, 0.01)),
    ("cup", (0.08, 0.08, 0.10)), ("box", (0.10, 0.10, 0.10)),
)
DEFAULT_SIZE = (0.06, 0.06, 0.06)


@dataclass
class Box:
    """An axis-aligned box: centre and full extents, metres."""

    centre: np.ndarray
    size: np.ndarray

    @property
    def low(self) -> np.ndarray:
        return self.centre - self.size / 2

    @property
    def high(self) -> np.ndarray:
        return self.centre + self.size / 2

    @property
    def top(self) -> float:
        return float(self.centre[2] + self.size[2] / 2)

    def copy(self) -> Box:
        return Box(self.centre.copy(), self.size.copy())


def size_for(kind: str) -> tuple[float, float, float]:
    """Default box size of an object kind (see :data:`KIND_SIZES`)."""
    k = kind.lower()
    for word, size in KIND_SIZES:
        if word in k:
            return size
    return DEFAULT_SIZE


def gaps(a: Box, b: Box) -> np.ndarray:
    """Per-axis gap between two boxes (negative: overlap along that axis)."""
    return np.abs(a.centre - b.centre) - (a.size + b.size) / 2


def boxes_touch(a: Box, b: Box, tol: float = TOUCH_TOL) -> bool:
    """Face contact (or overlap): the largest gap is within ``tol`` and the boxes overlap
    along the other two axes (an edge or corner contact is not touching)."""
    g = gaps(a, b)
    return bool(g.max() <= tol and np.sum(g > -tol) <= 1)


def touching_pairs(boxes: dict[str, list[Box]], tol: float = TOUCH_TOL) -> set[tuple[str, str]]:
    """Sorted name pairs whose boxes touch (an object may have several boxes)."""
    names = sorted(boxes)
    out = set()
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if any(boxes_touch(x, y, tol) for x in boxes[a] for y in boxes[b]):
                out.add((a, b))
    return out


def layout(scene: Scene) -> dict[str, Box]:
    """Boxes for every present object of ``scene`` (hidden ones get none)."""
    world, st = scene.world, scene.state
    an = Analysis(st, world.supports)
    names = world.all_names(st)
    boxes: dict[str, Box] = {}
    for i in bits(world.supports):
        boxes[names[i]] = Box(np.array(TABLE_CENTRE, float), np.array(TABLE_SIZE, float))
        if i != min(bits(world.supports)):
            raise InputError(f"{scene.source}: the simulated cell has one table; the scene has "
                             "several supports")
    sizes = {n: np.array(scene.sizes.get(n) or size_for(world.kind(st, i)), float)
             for i, n in enumerate(names)}
    if scene.positions:
        for i in bits(an.present):
            n = names[i]
            if world.is_support(i):
                continue
            if n not in scene.positions:
                raise InputError(f"{scene.source}: positions: {n!r} has no position")
            boxes[n] = Box(np.array(scene.positions[n], float), sizes[n])
        return boxes
    table = names[min(bits(world.supports))]
    _place_group(boxes, sizes, an, names, world, st, [i for i in bits(an.layer(1))], table,
                 centre=(ROW_X, 0.0), width=0.9)
    for depth in range(2, len(an.layers)):
        by_support: dict[int, list[int]] = {}
        for i in bits(an.layer(depth)):
            below = sorted(bits(an.rests_on(i)))
            by_support.setdefault(below[0], []).append(i)
        for s, items in by_support.items():
            sb = boxes[names[s]]
            _place_group(boxes, sizes, an, names, world, st, items, names[s],
                         centre=(float(sb.centre[0]), float(sb.centre[1])),
                         width=float(sb.size[1]))
    check_layout(scene, boxes)
    return boxes


def _place_group(boxes, sizes, an, names, world, st, items, support, *, centre, width) -> None:
    """Lay ``items`` (indices) out on ``support``'s top: touching ones face to face in y,
    groups spread evenly across ``width``."""
    top = boxes[support].top
    items_set = set(items)
    groups: list[list[int]] = []
    seen: set[int] = set()
    for i in items:
        if i in seen:
            continue
        comp, todo = [], [i]
        seen.add(i)
        while todo:
            j = todo.pop(0)
            comp.append(j)
            for k in bits(st.adj[j]):
                if k in items_set and k not in seen:
                    seen.add(k)
                    todo.append(k)
        groups.append(comp)
    lengths = [sum(sizes[names[j]][1] for j in g) for g in groups]
    free = width - sum(lengths)
    gap = max(0.02, free / (len(groups) + 1)) if len(groups) > 1 else 0.0
    total = sum(lengths) + gap * (len(groups) - 1)
    y = centre[1] - total / 2
    for g, length in zip(groups, lengths):
        for j in g:
            s = sizes[names[j]]
            boxes[names[j]] = Box(np.array([centre[0], y + s[1] / 2, top + s[2] / 2]), s.copy())
            y += s[1]
        y += gap


def check_layout(scene: Scene, boxes: dict[str, Box]) -> None:
    """The boxes must touch exactly where the scene's SEM says T."""
    world, st = scene.world, scene.state
    names = world.all_names(st)
    want = {tuple(sorted((names[i], names[j]))) for i in range(len(st.adj))
            for j in bits(st.adj[i]) if i < j}
    have = touching_pairs({n: [b] for n, b in boxes.items()})
    extra, missing = have - want, want - have
    if extra or missing:
        what = (f"{'-'.join(sorted(extra)[0])} would touch" if extra
                else f"{'-'.join(sorted(missing)[0])} cannot be made to touch")
        raise InputError(f"{scene.source}: the simulated cell cannot lay this scene out: {what} "
                         "(give positions: and sizes: in the scene file)")
