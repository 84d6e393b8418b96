"""Observed SECs of simulated executions, for measuring action recognition.

For every ontology action a canonical scene is built from its roles (as ``ontology lint``
does: a table, every argument object on it, touching where the first keyframe says so, a
neighbour beside main when main must be in structure 2 or the action separates main from
what touches it (a ``touching`` role), a hidden object where a role takes
contents); the kinematic cell executes the action's movement primitives and records a
keyframe after each one. :func:`secplan.sec.matching.recognize` then ranks the ontology's
actions for that observed SEC.
"""

from __future__ import annotations

from secplan.robot.kinematic import KinematicCell
from secplan.robot.primitives import compile_step
from secplan.sec.engine import try_action
from secplan.sec.ontology import Action
from secplan.sec.scene import scene_from_dict
from secplan.sec.state import Analysis


def canonical_scene(action: Action):
    """A small scene in which ``action`` applies (names ``<role>_object``)."""
    objects = ["table"]
    rel: list[str] = []
    index = {}
    for role in action.args:
        index[role] = f"{role}_object"
        objects.append(index[role])
    touching = set()
    for row in action.rows:
        if row.first == "T" and row.a in index and row.b in index:
            touching.add(tuple(sorted((index[row.a], index[row.b]))))
    main_pre = action.structure_pre.get("main", frozenset({1, 2, 3}))
    separates = any(b.kind == "touching" and b.of == "main" for b in action.roles.values())
    if ((1 not in main_pre or separates) and 2 in main_pre
            and not any(index["main"] in p for p in touching)):
        objects.append("neighbour")
        touching.add(tuple(sorted((index["main"], "neighbour"))))
    rel = [f"{o} on table" for o in objects[1:]] + [f"{a} beside {b}" for a, b in sorted(touching)]
    contains = {}
    for role, b in action.roles.items():
        if b.kind == "contents" and b.of in index:
            contains[index[b.of]] = [f"{role}_inside"]
    data = {"objects": objects, "supports": ["table"], "relations": rel}
    if contains:
        data["contains"] = contains
    return scene_from_dict(data, source=f"<canonical {action.id}>")


def record_execution(action: Action):
    """Execute ``action`` in its canonical scene; (observed keyframes, role binding by name)."""
    scene = canonical_scene(action)
    world, state = scene.world, scene.state
    args = {r: scene.index(f"{r}_object") for r in action.args}
    out = try_action(action, world, state, Analysis(state, world.supports), args)
    if out.binding is None or out.denial is not None:
        raise ValueError(f"{action.id}: not applicable in its canonical scene ({out.denial})")
    names = world.all_names(out.state)
    roles = {r: [names[i] for i in objs] for r, objs in out.binding.items()}
    cell = KinematicCell(scene)
    frames = [cell.observe()]
    for p in compile_step(action, roles, scene.esec):
        cell.execute(p)
        frames.append(cell.observe())
    return frames, roles
