"""The search-tree explorer: a node's scene, g, h, and why each child would be pruned.

The searches keep no tree (only their open list and best costs, :mod:`secplan.sec.search`),
so the explorer rebuilds one node at a time, on demand, from the same planning task
(:class:`secplan.sec.task.PlanningTask`: its ``successors`` and ``heuristic``) the search
used. A node is named by its path from the root, the child index at each level
(``"0.2.1"``). For every child the explorer says what the searches would do with it:

* **dead end** - the heuristic returns ``None``: the goal is out of reach from it, no search
  queues it;
* **repeats a state of its path** - the search's duplicate detection drops it;
* **f > plan length** - ``g + h`` (actions) exceeds the length of the plan found, so an
  A* / breadth-first search that found that plan never expands it (it may still be generated);
* **on the plan** - the child the found plan takes;
* otherwise **open**: it could lie on an equally short plan.

What it does not replay is the order a particular search expanded nodes in, nor which
states a cheaper path reached first elsewhere in the tree (the searches do not record it).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from html import escape
from typing import Any

#: children listed per node at most (a wide scene has hundreds)
MAX_CHILDREN = 200


def _scene_state(state: Any):
    """The scene's State inside a search state (plain, ``(stage, State)`` or ``Final``)."""
    from secplan.sec.state import State
    from secplan.sec.task import Final

    if isinstance(state, Final):
        return state.state
    if isinstance(state, tuple) and len(state) == 2 and isinstance(state[1], State):
        return state[1]
    return state


def _label(info: Any, world, before) -> str:
    names = world.all_names(before)
    roles = info.roles()
    return f"{info.action.id}({', '.join(names[roles[r][0]] for r in info.action.args)})"


@dataclass
class Child:
    """One successor of a node: its step, cost, estimate and what the search does with it."""

    index: int
    label: str
    g: int
    h: tuple[int, int] | None
    verdict: str
    state: Any


class Explorer:
    """The tree of one search: its task, the plan found (step labels) and its length."""

    def __init__(self, scene, goal, ontology, plan_labels: list[str]) -> None:
        from secplan.sec.goal import resolve_goal
        from secplan.sec.task import PlanningTask

        self.scene = scene
        self.task = PlanningTask(ontology, scene.world, scene.state,
                                 resolve_goal(scene, goal, ontology))
        self.plan = plan_labels
        self.length = len(plan_labels) if plan_labels else None

    def node(self, path: str) -> tuple[list[tuple[Any, str]], Any]:
        """``([(state, label), ...] from the root, state)`` of the node at ``path``."""
        from secplan.errors import InputError

        trail: list[tuple[Any, str]] = [(self.task.initial, "start")]
        state = self.task.initial
        for part in [p for p in path.split(".") if p != ""]:
            if not part.isdigit():
                raise InputError(f"node: {path!r} is not a path of child numbers like 0.2.1")
            kids = list(self.task.successors(state))
            k = int(part)
            if k >= len(kids):
                raise InputError(f"node: {path!r}: step {k} does not exist ({len(kids)} children)")
            _key, _ch, nxt, info = kids[k]
            trail.append((nxt, _label(info, self.scene.world, _scene_state(state))))
            state = nxt
        return trail, state

    def children(self, trail: list[tuple[Any, str]], state: Any) -> list[Child]:
        """The node's successors with their verdicts (module docstring)."""
        g = len(trail)  # the children's g: one step more than the node's (root: g 0)
        seen = {s for s, _l in trail}
        on_plan = (self.plan[:g - 1] == [lbl for _s, lbl in trail[1:]])
        out = []
        for k, (_key, _ch, nxt, info) in enumerate(self.task.successors(state)):
            if k >= MAX_CHILDREN:
                break
            label = _label(info, self.scene.world, _scene_state(state))
            h = self.task.heuristic(nxt)
            if h is None:
                verdict = "dead end: the heuristic proves the goal out of reach"
            elif nxt in seen:
                verdict = "repeats a state of its path (duplicate detection drops it)"
            elif on_plan and g - 1 < len(self.plan) and self.plan[g - 1] == label:
                verdict = "on the plan"
            elif self.length is not None and g + h[0] > self.length:
                verdict = (f"f = {g} + {h[0]} > plan length {self.length}: A* and BFS never "
                           "expand it")
            else:
                verdict = "open: it could lie on an equally short plan"
            out.append(Child(k, label, g, h, verdict, nxt))
        return out

    def html(self, run_id: str, path: str) -> str:
        """The node at ``path``: its trail (links back), scene, g, h and children."""
        from secplan.studio.views import storyboard

        trail, state = self.node(path)
        h = self.task.heuristic(state)
        parts = path.split(".") if path else []
        crumbs = []
        for depth, (_s, label) in enumerate(trail):
            sub = ".".join(parts[:depth])
            crumbs.append(f"<a href='#' class='tree-link' data-node='{escape(sub, quote=True)}' "
                          f"onclick='studioTree(\"{run_id}\", this.dataset.node); return false'>"
                          f"{escape(label)}</a>")
        scene = dataclasses.replace(self.scene, state=_scene_state(state))
        rows = []
        for c in self.children(trail, state):
            sub = f"{path}.{c.index}" if path else str(c.index)
            hh = "-" if c.h is None else f"{c.h[0]} ({c.h[1]} changes)"
            rows.append(f"<tr><td><a href='#' class='tree-link' data-node='{sub}' "
                        f"onclick='studioTree(\"{run_id}\", this.dataset.node); return false'>"
                        f"{escape(c.label)}</a></td><td>{c.g}</td><td>{hh}</td>"
                        f"<td class='verdict'>{escape(c.verdict)}</td></tr>")
        goal = " - goal reached" if self.task.is_goal(state) else ""
        hh = "-" if h is None else f"{h[0]} actions, {h[1]} changes"
        return (f"<div id='tree-node' data-node='{escape(path, quote=True)}'>"
                f"<p class='trail'>{' &rarr; '.join(crumbs)}</p>"
                f"<p>g = {len(trail) - 1}, h = {hh}{goal}</p>"
                + storyboard(scene, element_id="tree-scene")
                + "<table class='tree'><tr><th>child</th><th>g</th><th>h</th><th>the search"
                  "</th></tr>" + "".join(rows) + "</table></div>")
