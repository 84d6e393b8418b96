"""Observed SECs of simulated executions, for measuring action recognition.

Every ontology action is executed in its canonical scene (the one ``ontology lint`` runs it
in: :func:`secplan.sec.canonical.canonical_scene`); the kinematic cell executes the
action's movement primitives and records a
keyframe after each one. :func:`secplan.sec.matching.recognize` then ranks the ontology's
actions for that observed SEC.

:func:`record_execution` reads the keyframes from the cell's own bookkeeping: the observed
SEC is built from the very template it is then matched against (a self-consistency check
of templates, primitives and matcher, not a measure of recognition). :func:`record_perceived`
is the measurement: the pybullet cell's arm executes the action and every keyframe is
*perceived* - the three RGB-D cameras' depth (with Kinect/Xtion-like noise and dropouts)
back-projected into per-object clouds, :func:`secplan.geometry.perceive` turning them into
touching relations (:func:`perceived_keyframe`).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from secplan.robot.kinematic import KinematicCell
from secplan.robot.primitives import compile_step
from secplan.sec.engine import try_action
from secplan.sec.ontology import HAND, Action
from secplan.sec.canonical import canonical_scene
from secplan.sec.state import Analysis


#: fewer points than this and a cloud is not an object the cameras see (as benchmarks/geometry.py)
MIN_POINTS = 30
#: metres of table kept around the objects' footprint in a perceived keyframe
TABLE_MARGIN = 0.25


def canonical_binding(action: Action, scene) -> dict[str, list[str]]:
    """The role binding (by name) of ``action`` in its canonical scene ``scene``."""
    world, state = scene.world, scene.state
    args = {r: scene.index(f"{r}_object") for r in action.args}
    out = try_action(action, world, state, Analysis(state, world.supports), args)
    if out.binding is None or out.denial is not None:
        raise ValueError(f"{action.id}: not applicable in its canonical scene ({out.denial})")
    names = world.all_names(out.state)
    return {r: [names[i] for i in objs] for r, objs in out.binding.items()}


def record_execution(action: Action):
    """Execute ``action`` in its canonical scene; (observed keyframes, role binding by name).

    The keyframes are the kinematic cell's bookkeeping (self-consistency, see the module
    docstring)."""
    scene = canonical_scene(action)
    roles = canonical_binding(action, scene)
    cell = KinematicCell(scene)
    frames = [cell.observe()]
    for p in compile_step(action, roles, scene.esec):
        cell.execute(p)
        frames.append(cell.observe())
    return frames, roles


def perceived_keyframe(cell, *, noise: float = 1.0, dropout: float = 0.03,
                       rng: np.random.Generator | None = None) -> nx.Graph:
    """One keyframe of the SEC as the cameras of the pybullet ``cell`` perceive it.

    Object-object touching comes from perception only: the cameras' clouds (``noise`` scales
    the Xtion-like depth error, :meth:`SimCell.clouds <secplan.robot.sim.SimCell.clouds>`)
    through :func:`secplan.geometry.perceive`; an object with fewer than :data:`MIN_POINTS`
    points is not seen (absent). What cameras cannot see comes from the backend's
    :meth:`observe` as on a real arm: the hand's contacts (gripper state, force sensing) and
    what lies inside a container (the robot's memory). One correction uses the hand's
    state: perception's gravity completion puts an object that rests on nothing onto what
    lies below it (nothing floats on a still table) - an object the hand touches may hang
    in the hand, so its relations are kept only where the clouds themselves are within
    the touching gap (:func:`secplan.geometry.relations.touch_threshold`). The table's
    cloud is cut to :data:`TABLE_MARGIN` around the objects first (perception looks at it
    only within its 0.10 m radius of them; the cut saves most of the voxel filtering).
    """
    from secplan.geometry.relations import perceive, touch_threshold
    from secplan.sec.matching import keyframe

    tracked = cell.observe()
    clouds = {n: c for n, c in cell.clouds(noise=noise, dropout=dropout, rng=rng).items()
              if len(c) >= MIN_POINTS}
    supports = [s for s in cell.supports if s in clouds]
    _crop_supports(clouds, supports)
    found = perceive(clouds, supports=supports)
    hand = set(tracked.neighbors(HAND)) if HAND in tracked else set()
    touching = set()
    for rel in found.scene["relations"]:
        a, _r, b = rel.split(" ")
        if a in hand or b in hand:
            pair = found.pairs.get((a, b))
            if pair is None or pair.gap > touch_threshold(pair):
                continue
        touching.add(tuple(sorted((a, b))))
    seen = list(found.scene["objects"])
    absent = [n for n in tracked.nodes if n != HAND and n not in clouds]
    G = keyframe(seen + absent, sorted(touching), supports=cell.supports, absent=absent)
    G.graph["inside"] = {h: o for h, o in tracked.graph.get("inside", {}).items() if o in G}
    for n in sorted(hand & set(seen)):
        G.add_edge(HAND, n, relation="T")
    if HAND in G:
        G.nodes[HAND].update(support=False, present=True)
    return G


def record_perceived(action: Action, *, noise: float = 1.0, dropout: float = 0.03, seed: int = 0):
    """Execute ``action`` with the pybullet cell's arm in its canonical scene and perceive a
    keyframe before and after every primitive (:func:`perceived_keyframe`).

    Returns the perceived keyframes; raises :class:`~secplan.robot.backend.ExecutionError`
    when the arm cannot execute the action and :class:`~secplan.errors.InputError` when
    perception fails on a keyframe.
    """
    from secplan.robot.sim import SimCell

    scene = canonical_scene(action)
    roles = canonical_binding(action, scene)
    rng = np.random.default_rng(seed)
    with SimCell(scene) as cell:
        frames = [perceived_keyframe(cell, noise=noise, dropout=dropout, rng=rng)]
        for p in compile_step(action, roles, None):
            cell.execute(p)
            frames.append(perceived_keyframe(cell, noise=noise, dropout=dropout, rng=rng))
        return frames


def _crop_supports(clouds: dict[str, np.ndarray], supports: list[str]) -> None:
    others = [c for n, c in clouds.items() if n not in supports]
    if not others:
        return
    pts = np.concatenate(others)
    lo, hi = pts[:, :2].min(axis=0) - TABLE_MARGIN, pts[:, :2].max(axis=0) + TABLE_MARGIN
    for s in supports:
        c = clouds[s]
        clouds[s] = c[np.all((c[:, :2] >= lo) & (c[:, :2] <= hi), axis=1)]
