"""Observed SECs of simulated executions, for measuring action recognition.

Every ontology action is executed in its canonical scene (the one ``ontology lint`` runs it
in: :func:`secplan.sec.canonical.canonical_scene`); the kinematic cell executes the action's movement primitives and records a
keyframe after each one. :func:`secplan.sec.matching.recognize` then ranks the ontology's
actions for that observed SEC.
"""

from __future__ import annotations

from secplan.robot.kinematic import KinematicCell
from secplan.robot.primitives import compile_step
from secplan.sec.engine import try_action
from secplan.sec.ontology import Action
from secplan.sec.canonical import canonical_scene
from secplan.sec.state import Analysis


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
