"""Layer 3 (thesis Sec. 3.2.5): a plan step -> a sequence of parameterised movement primitives.

Each ontology action lists its primitives over roles (``move(main, approach)``,
``grasp(main)``, ``move(secondary, place_on)``, ``release(main)``, ``home()``). Compiling a
plan step binds the roles to the step's objects and parameterises each primitive from the
scene: the object it acts on, and the approach direction - the free direction of the
geometry module's Enriched SEC for that object (the mean of its pairs' free vectors), straight
down from above when the scene has none.

One expansion is made here: a push (``push_onto``, ``push_to``, ``push_over``, ``push_away``,
``push_off``, ``push_path``) becomes a ``contact`` primitive followed by the slide, because the
templates have a keyframe where the hand already touches main and nothing else has changed
(``hand-main N T T N`` of push_on_top), and the loop looks after every primitive. Likewise
fill's ``dip`` is preceded by a ``lift``: its template has main off its support before it
touches the load.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from secplan.sec.ontology import Action

PUSHES = ("push_onto", "push_to", "push_over", "push_away", "push_off", "push_path")


@dataclass(frozen=True)
class PrimitiveCall:
    """One bound movement primitive: ``name`` (move, grasp, release, rotate, ..., home),
    ``mode`` (the primitive's second word: approach, lift, place_on, cut_through, ...), the
    object it acts on, and the approach direction (unit vector, world frame)."""

    name: str
    mode: str
    target: str | None
    role: str | None
    approach: tuple[float, float, float] = (0.0, 0.0, 1.0)
    roles: dict = field(default_factory=dict, compare=False, hash=False)

    @property
    def label(self) -> str:
        inner = ", ".join(x for x in (self.target, None if self.mode == self.name else self.mode) if x)
        return f"{self.name}({inner})"


def approach_direction(esec: list[dict], obj: str) -> tuple[float, float, float]:
    """Mean free direction of ``obj`` over its ESEC pairs (thesis Eq. 3.2); +z without any."""
    vs = [np.asarray(e["free"], float) for e in esec or []
          if e.get("a") == obj and e.get("free") is not None and len(e["free"]) == 3]
    if not vs:
        return (0.0, 0.0, 1.0)
    v = np.mean([x / (np.linalg.norm(x) or 1.0) for x in vs], axis=0)
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        return (0.0, 0.0, 1.0)
    return tuple(float(x) for x in v / n)


def compile_step(action: Action, roles: dict[str, list[str]], esec: list[dict] | None = None) -> list[PrimitiveCall]:
    """The primitives of one plan step, bound to its objects (``roles``: role -> names)."""
    out: list[PrimitiveCall] = []
    for prim in action.primitives:
        role = prim.args[0] if prim.args else None
        mode = prim.args[1] if len(prim.args) > 1 else prim.name
        target = roles[role][0] if role and roles.get(role) else None
        app = approach_direction(esec or [], target) if target else (0.0, 0.0, 1.0)
        if prim.name == "move" and mode == "dip":  # fill: main leaves its support first
            out.append(PrimitiveCall("move", "lift", roles["main"][0], "main", app, roles))
        if prim.name == "move" and mode in PUSHES:
            main = roles["main"][0]
            out.append(PrimitiveCall("move", "contact", main, "main", app, roles))
        out.append(PrimitiveCall(prim.name, mode, target, role, app, roles))
    return out
