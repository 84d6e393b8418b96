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

The faults act through the backend's :class:`~secplan.robot.backend.FaultInjection` calls
only (what a fault does to the boxes is the cell's business: :class:`KinematicCell
<secplan.robot.kinematic.KinematicCell>` implements them, the pybullet cell inherits them).
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

from secplan.robot.backend import FaultInjection

from secplan.errors import InputError

KINDS = ("miss-cut-piece", "drop", "push", "unreachable")


@dataclass
class Fault:
    kind: str
    obj: str | None = None
    done: bool = False

    def __str__(self) -> str:
        return self.kind + (f":{self.obj}" if self.obj else "")


def parse_fault(text: str, objects: list[str], supports: Collection[str] = ()) -> Fault:
    """``miss-cut-piece``, ``drop:OBJECT``, ``push:OBJECT`` or ``unreachable:OBJECT``.

    A support (``supports``) is refused as OBJECT: it is never grasped, pushed or carried,
    so the fault could not strike and the run would report a success it never tested."""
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
    if obj in supports:
        movable = [o for o in objects if o not in supports]
        raise InputError(f"fault: {kind}:{obj}: {obj!r} is a support, which the arm never grasps "
                         f"or moves, so the fault cannot happen; name one of {', '.join(movable)}")
    return Fault(kind, obj)


def arm(fault: Fault, cell) -> None:
    """Prepare the cell before the run (drop, unreachable); refuse a cell without faults."""
    if not isinstance(cell, FaultInjection):
        raise InputError(f"fault: backend {getattr(cell, 'name', type(cell).__name__)!r} offers no "
                         "fault injection (secplan.robot.backend.FaultInjection)")
    if fault.kind == "drop":
        cell.slip_on_next_transport(fault.obj)
    elif fault.kind == "unreachable":
        cell.move_out_of_reach(fault.obj)
        fault.done = True


def before_action(fault: Fault, cell: FaultInjection, index: int, plan_length: int) -> str | None:
    """Called before each action; returns a log line when the fault struck."""
    if fault.done or fault.kind != "push":
        return None
    if index == 1 or (plan_length == 1 and index == 0):
        fault.done = True
        return cell.external_push(fault.obj)
    return None


def after_primitive(fault: Fault, cell: FaultInjection, primitive) -> None:
    """Camera faults: hide the first cut piece inside its parent."""
    if fault.kind == "miss-cut-piece" and not fault.done and primitive.mode == "cut_through":
        cell.hide_in(primitive.roles["piece"][0], primitive.roles["main"][0])
        fault.done = True
