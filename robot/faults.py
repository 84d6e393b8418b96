"""Fault injection for the loop's tests (``--inject``): what goes wrong, and when.

* ``miss-cut-piece`` - the camera does not see the first piece a cut makes: it is reported
  as part of its parent (thesis Sec. 3.3.3, scenario 4: "even for human beings it is hard to
  say whether the last two keyframes contain one or two pieces"). The observed SEC lacks the
  piece, the cut does not match its template, the loop replans from the perceived scene and
  the plan is a single cut, as in the thesis.
* ``drop:OBJECT`` - OBJECT slips from the gripper half way through its first transport.
* ``push:OBJECT`` - an external push moves OBJECT between the first and the second action
  (before the first when the plan has one action): it slides along its support until it
  touches its nearest neighbour there, or away from what it touches.
* ``unreachable:OBJECT`` - OBJECT (with what stands on it) stands out of the arm's reach from
  the start; the loop escalates with the reach in the message.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from secplan.errors import InputError

KINDS = ("miss-cut-piece", "drop", "push", "unreachable")


@dataclass
class Fault:
    kind: str
    obj: str | None = None
    done: bool = False

    def __str__(self) -> str:
        return self.kind + (f":{self.obj}" if self.obj else "")


def parse_fault(text: str, objects: list[str]) -> Fault:
    """``miss-cut-piece``, ``drop:OBJECT``, ``push:OBJECT`` or ``unreachable:OBJECT``."""
    kind, _, obj = text.partition(":")
    if kind not in KINDS:
        raise InputError(f"fault: unknown fault {kind!r}; choose miss-cut-piece, drop:OBJECT, "
                         "push:OBJECT or unreachable:OBJECT")
    if kind == "miss-cut-piece":
        if obj:
            raise InputError("fault: miss-cut-piece takes no object")
        return Fault(kind)
    if not obj:
        raise InputError(f"fault: {kind} needs an object, e.g. {kind}:red_apple")
    if obj not in objects:
        raise InputError(f"fault: unknown object {obj!r}; the scene has {', '.join(objects)}")
    return Fault(kind, obj)


def arm(fault: Fault, cell) -> None:
    """Prepare the cell before the run (drop, unreachable)."""
    if fault.kind == "drop":
        cell.drop.add(fault.obj)
    elif fault.kind == "unreachable":
        _move_far(cell, fault.obj)
        fault.done = True


def before_action(fault: Fault, cell, index: int, plan_length: int) -> str | None:
    """Called before each action; returns a log line when the fault struck."""
    if fault.done or fault.kind != "push":
        return None
    if index == 1 or (plan_length == 1 and index == 0):
        fault.done = True
        return _external_push(cell, fault.obj)
    return None


def after_primitive(fault: Fault, cell, primitive) -> None:
    """Camera faults: hide the first cut piece inside its parent."""
    if fault.kind == "miss-cut-piece" and not fault.done and primitive.mode == "cut_through":
        piece = primitive.roles["piece"][0]
        cell.merged[piece] = primitive.roles["main"][0]
        fault.done = True


def _move_far(cell, obj: str) -> None:
    from secplan.robot.layout import gaps

    b = cell.boxes[obj]
    riders = [n for n, o in cell.boxes.items() if n != obj and gaps(b, o)[0] < 0
              and gaps(b, o)[1] < 0 and o.low[2] >= b.top - 1e-6]
    shift = np.array([1.45 - b.centre[0], 0.0, 0.0])
    for n in [obj] + riders:
        cell.boxes[n].centre = cell.boxes[n].centre + shift


def _external_push(cell, obj: str) -> str:
    from secplan.robot.layout import gaps, touching_pairs

    b = cell.boxes[obj]
    under = cell._under(obj)
    before = touching_pairs({n: [x] for n, x in cell.boxes.items()})
    touching = [n for pair in before if obj in pair for n in pair if n not in (obj, under)]
    others = [n for n, o in cell.boxes.items() if n not in (obj, under) and n not in cell.supports
              and cell._under(n) == under]
    if touching:  # push it away from what it touches
        o = cell.boxes[touching[0]]
        d = np.sign(b.centre[1] - o.centre[1]) or 1.0
        b.centre[1] += d * 0.06
        return f"external push: {obj} pushed 6 cm away from {touching[0]}"
    if not others:
        b.centre[1] += 0.06
        return f"external push: {obj} moved 6 cm"
    near = min(others, key=lambda n: abs(cell.boxes[n].centre[1] - b.centre[1]))
    o = cell.boxes[near]
    d = np.sign(o.centre[1] - b.centre[1]) or 1.0
    b.centre[1] = o.centre[1] - d * (o.size[1] + b.size[1]) / 2
    b.centre[0] = o.centre[0]
    _ = gaps
    return f"external push: {obj} slid until it touches {near}"
