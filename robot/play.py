"""Random play in a cell: the traces that :mod:`secplan.sec.learn` learns the ontology from.

An *episode* draws a random scene from the generators (:func:`secplan.sec.generate.generate_problem`),
puts it into a cell (the kinematic one by default) and makes a few *attempts*. An attempt is
one movement program - the primitive list of one ontology action (``move(main, approach)``,
``grasp(main)``, ...; :mod:`secplan.robot.primitives`), the motions the cell offers - aimed at
objects drawn at random. The cell's world decides what happens. Its physics is the
*generating ontology*: when the SEC simulator
(:func:`secplan.sec.engine.try_action`) would not allow the action on the objects aimed at,
the object does not yield: the hand reaches and touches it and the attempt stops there
(:class:`~secplan.robot.backend.ExecutionError`), the cell recovers and nothing has changed.
The learner never sees that ontology - only what the camera and the hand report.

The trace of an episode (one JSON object a line, :func:`episode_record`) holds the scene's
objects, supports and kinds and, for every attempt, the program (primitive labels over
parameter names), the objects it was aimed at, the SEM before it and after every primitive
(the keyframes, hand contacts included), whether the arm reported success, and the error.

Attempts per step: up to ``tries`` random programs until one succeeds (a robot that keeps
trying things until something happens): failures are recorded too - they are the negative
evidence of condition learning.
"""

from __future__ import annotations

import json
import random
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import networkx as nx
from secplan.robot.backend import ExecutionError
from secplan.robot.primitives import compile_step
from secplan.sec.engine import try_action
from secplan.sec.generate import FAMILIES, generate_problem, tray_towers
from secplan.sec.ontology import HAND, Action, Ontology
from secplan.sec.scene import Scene, scene_from_dict
from secplan.sec.state import Analysis

from secplan.errors import InputError

#: scene families play draws from (``unsolvable`` holds the same kinds of scenes)
PLAY_FAMILIES = tuple(f for f in FAMILIES if f != "unsolvable")
#: fewest and most objects of a play scene
PLAY_OBJECTS = (4, 8)
#: trace format version (a field of every line)
TRACE_VERSION = 1


def frame(G: nx.Graph) -> dict[str, Any]:
    """One keyframe as plain data: present and absent objects, touching pairs (hand included)."""
    present = sorted(n for n, d in G.nodes(data=True) if d.get("present", True) and n != HAND)
    absent = sorted(n for n, d in G.nodes(data=True) if d.get("present", True) is False)
    touch = sorted(sorted((str(a), str(b))) for a, b, d in G.edges(data=True)
                   if d.get("relation", "T") == "T")
    inside = {str(h): str(o) for h, o in sorted(G.graph.get("inside", {}).items())}
    return {"present": present, "absent": absent, "touch": touch, "inside": inside}


def _arg_choices(action: Action, scene: Scene, rng: random.Random) -> dict[str, str] | None:
    """Random distinct objects for the action's argument roles (supports only where allowed)."""
    world, st = scene.world, scene.state
    names = world.all_names(st)
    present = [i for i in range(len(names)) if not st.absent >> i & 1]
    movable = [i for i in present if not world.is_support(i)]
    chosen: dict[str, str] = {}
    used: set[int] = set()
    for role in action.args:
        pool = present if action.roles[role].kind == "arg_or_support" else movable
        pool = [i for i in pool if i not in used]
        if not pool:
            return None
        i = rng.choice(pool)
        used.add(i)
        chosen[role] = names[i]
    return chosen


def _program(action: Action) -> list[str]:
    return [str(p) for p in action.primitives]


def attempt(cell, scene: Scene, action: Action, args: dict[str, str],
            ontology: Ontology | None = None) -> dict[str, Any]:
    """Run ``action``'s movement program on ``args`` in ``cell``; the attempt's record.

    The world answers the motion, not the intention: when another action of ``ontology``
    runs the same program on the same argument roles (take_down and uncover_pick_place,
    push_down and uncover_push), the first of them that the world allows is what happens.
    """
    world, st = scene.world, scene.state
    names = world.all_names(st)
    index = {n: i for i, n in enumerate(names)}
    an = Analysis(st, world.supports)
    same = [a for a in (ontology or []) if a.id != action.id and a.args == action.args
            and _program(a) == _program(action)]
    out = try_action(action, world, st, an, {r: index[o] for r, o in args.items()}, explain=False)
    for other in same:
        if out.ok:
            break
        alt = try_action(other, world, st, an, {r: index[o] for r, o in args.items()}, explain=False)
        if alt.ok:
            action, out = other, alt
    rec: dict[str, Any] = {"program": _program(action), "args": args,
                           "frames": [frame(cell.observe())], "primitives": [], "ok": True}
    if out.binding is not None:
        roles = {r: [names[i] if i < len(names) else f"{args.get('main', r)}_piece"
                     for i in objs] for r, objs in out.binding.items()}
    else:  # denied while binding: aim the program at the arguments alone
        roles = {r: [o] for r, o in args.items()}
    for r in action.roles:
        roles.setdefault(r, [])
    if action.roles.get("piece") is not None and out.ok:
        from secplan.sec.state import piece_name

        parent = roles[action.roles["piece"].of][0]
        k = 1
        while piece_name(parent, k) in names:
            k += 1
        roles["piece"] = [piece_name(parent, k)]
    calls = compile_step(action, {r: v for r, v in roles.items() if v}, None)
    try:
        for p in calls:
            if not out.ok and p.name not in ("home",) and p.mode != "approach" \
                    and p.target in (roles.get("main") or [None]) + (roles.get("tool") or []):
                # the hand reaches the object; it does not yield
                cell.execute(_touch(p))
                rec["primitives"].append(p.label)
                rec["frames"].append(frame(cell.observe()))
                raise ExecutionError(f"{p.label}: the object does not yield")
            cell.execute(p)
            rec["primitives"].append(p.label)
            rec["frames"].append(frame(cell.observe()))
    except ExecutionError as exc:  # Unreachable is one
        rec["ok"] = False
        rec["error"] = str(exc)
        try:
            cell.recover()
        except ExecutionError as again:  # the cell cannot put it back: the episode ends
            rec["broken"] = str(again)
            return rec
        rec["primitives"].append("recover()")
        rec["frames"].append(frame(cell.observe()))
    return rec


def _touch(p):
    """The primitive that only brings the hand into contact with ``p``'s object."""
    from secplan.robot.primitives import PrimitiveCall

    return PrimitiveCall("move", "contact", p.target, p.role, p.approach, p.roles)


def play_episode(seed: int, ontology: Ontology, *, steps: int = 6, tries: int = 6,
                 make_cell: Callable[[Scene], Any] | None = None) -> dict[str, Any]:
    """One episode of play from ``seed`` (the same seed, the same episode)."""
    rng = random.Random(seed)
    if make_cell is None:
        from secplan.robot.kinematic import KinematicCell

        make_cell = KinematicCell
    for _draw in range(20):  # a scene the cell cannot lay out is drawn again
        family = rng.choice(PLAY_FAMILIES + ("tray_towers",))
        if family == "tray_towers":  # towers beside cups that touch (structure 2)
            data = tray_towers(rng.randint(1, 2), rng.randint(1, 2), rng.randint(2, 4))
        else:
            data = dict(generate_problem(rng, rng.randint(*PLAY_OBJECTS), family).scene)
        data.pop("goal", None)
        scene = scene_from_dict(data, source=f"<play seed {seed}>")
        try:
            cell = make_cell(scene)
            break
        except InputError:
            continue
    else:
        raise InputError(f"play seed {seed}: no scene the cell can lay out in 20 draws")
    actions = list(ontology)
    attempts: list[dict[str, Any]] = []
    kinds: dict[str, str] = dict(getattr(cell, "kinds", {}))
    for _step in range(steps):
        if attempts and "broken" in attempts[-1]:
            break
        try:
            scene = cell.perceive()
        except ExecutionError:
            break
        for _try in range(tries):
            action = rng.choice(actions)
            args = _arg_choices(action, scene, rng)
            if args is None:
                continue
            rec = attempt(cell, scene, action, args, ontology)
            attempts.append(rec)
            if rec["ok"] or "broken" in rec:
                break
            try:
                scene = cell.perceive()
            except ExecutionError:
                break
    kinds.update(getattr(cell, "kinds", {}))
    return episode_record(seed, family, data, kinds, attempts)


def episode_record(seed: int, family: str, scene: dict, kinds: dict[str, str],
                   attempts: list[dict[str, Any]]) -> dict[str, Any]:
    """The JSON object of one episode (one line of a trace file)."""
    return {"version": TRACE_VERSION, "seed": seed, "family": family,
            "objects": list(scene["objects"]), "supports": list(scene.get("supports", [])),
            "kinds": {k: v for k, v in sorted(kinds.items())}, "attempts": attempts}


def episode_seeds(seed: int, episodes: int) -> list[int]:
    """The episodes' own seeds, drawn from ``seed`` (episode k always gets the same one)."""
    rng = random.Random(f"secplan-play-{seed}")
    return [rng.randrange(10**9, 2 * 10**9) for _ in range(episodes)]


def play(seeds: Sequence[int], ontology: Ontology, **kw) -> Iterator[str]:
    """One JSON line per seed."""
    for s in seeds:
        yield json.dumps(play_episode(s, ontology, **kw), sort_keys=True)


_ONTOLOGIES: dict[tuple, Ontology] = {}


def episode_task(seed: int, overlays: tuple[str, ...], base: str | None, steps: int,
                 tries: int) -> dict[str, str]:
    """One episode as a scale-out task (:mod:`secplan.scaleout`): ``{"line": JSON}``. The
    worker loads the ontology itself (once per process) from the same files as the driver."""
    from secplan.sec.ontology import load_ontology

    key = (overlays, base)
    if key not in _ONTOLOGIES:
        _ONTOLOGIES[key] = load_ontology(list(overlays), base=base)
    line = json.dumps(play_episode(seed, _ONTOLOGIES[key], steps=steps, tries=tries),
                      sort_keys=True)
    return {"line": line}
