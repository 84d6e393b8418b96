"""The native SEC planner (thesis Sec. 3.2.6): scene + target action -> ranked plan.

>>> from secplan.sec.scene import load_scene
>>> from secplan.sec.ontology import load_ontology
>>> scene = load_scene("examples/board_onto_plate.yaml")      # doctest: +SKIP
>>> result = plan(scene, "put_on_top(cutting_board, plate)", load_ontology())  # doctest: +SKIP
>>> [s.label() for s in result.plan]                            # doctest: +SKIP
['put_on_top(red_apple, table)', 'put_on_top(green_apple, table)', 'put_on_top(cutting_board, plate)']
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from secplan.sec.engine import apply
from secplan.sec.goal import Goal, parse_goal
from secplan.sec.ontology import Action, Ontology
from secplan.sec.scene import Scene, describe
from secplan.sec.search import Limits, SearchResult, all_plans, best_first, greedy
from secplan.sec.state import State, World, bits
from secplan.sec.task import PlanningTask, StepInfo

SEARCHES = ("astar", "bfs", "greedy")


@dataclass
class Step:
    """One action of a plan with its bound roles and the relations it changed."""

    action: Action
    roles: dict[str, list[str]]
    args: dict[str, str]
    changed: list[dict[str, str]]
    before: State
    after: State

    def label(self) -> str:
        return f"{self.action.id}({', '.join(self.args[r] for r in self.action.args)})"

    def to_json(self) -> dict[str, Any]:
        roles = {r: (v[0] if len(v) == 1 else v) for r, v in self.roles.items()}
        return {"action": self.action.id, "roles": roles, "args": self.args,
                "changed": self.changed}


@dataclass
class PlanResult:
    """What :func:`plan` found, and the search statistics."""

    status: str  # solved | unsolvable | limit
    goal: Goal
    plan: list[Step] = field(default_factory=list)
    final: State | None = None
    limit: str | None = None
    expanded: int = 0
    generated: int = 0
    seconds: float = 0.0
    search: str = "astar"
    alternatives: list[list[Step]] = field(default_factory=list)
    world: World | None = None

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def changed_relations(self) -> int:
        return sum(len(s.changed) for s in self.plan)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "status": self.status,
            "goal": str(self.goal),
            "plan": [s.to_json() for s in self.plan],
            "final": describe(self.world, self.final) if self.final is not None and self.world else None,
            "stats": {"expanded": self.expanded, "generated": self.generated,
                      "seconds": round(self.seconds, 6), "search": self.search},
        }
        if self.limit:
            out["limit"] = self.limit
        if self.alternatives:
            out["alternatives"] = [[s.to_json() for s in alt] for alt in self.alternatives]
        return out


def changed_pairs(world: World, before: State, after: State) -> list[dict[str, str]]:
    """Touching relations that differ between two states, by name, e.g. T->N."""
    names = world.all_names(after)
    n = len(after.adj)
    out = []

    def rel(st: State, i: int, j: int) -> str:
        if i >= len(st.adj) or j >= len(st.adj) or st.absent >> i & 1 or st.absent >> j & 1:
            return "A"
        return "T" if st.adj[i] >> j & 1 else "N"

    for i in range(n):
        for j in range(i + 1, n):
            a, b = rel(before, i, j), rel(after, i, j)
            if a != b and "T" in (a, b):
                out.append({"objects": f"{names[i]}-{names[j]}", "from": a, "to": b})
    return out


def _steps(world: World, initial: State, path: list) -> tuple[list[Step], State]:
    steps = []
    state = initial
    for key, changed, nxt, info in path:
        info: StepInfo
        binding = info.roles()
        after = nxt if nxt is not None else apply(info.action, world, state, binding)[0]
        names = world.all_names(after)
        roles = {r: [names[i] for i in objs] for r, objs in binding.items()}
        args = {r: names[binding[r][0]] for r in info.action.args}
        steps.append(Step(info.action, roles, args, changed_pairs(world, state, after), state, after))
        state = after
    return steps, state


def plan(scene: Scene, goal: str | Goal, ontology: Ontology, *, knowledge=None,
         max_depth: int = 10, max_nodes: int | None = 2_000_000, timeout: float | None = 60.0,
         search: str = "astar", all_solutions: bool = False, max_solutions: int = 50,
         progress: Callable[[int, int], None] | None = None) -> PlanResult:
    """Find the best plan that ends with the goal's target action.

    ``max_depth`` counts actions, the target included; ``max_nodes`` counts expanded states;
    ``timeout`` is in seconds. ``search``: ``astar`` (default; same plans as breadth-first
    search, found faster), ``bfs``, or ``greedy`` (a first plan fast, not necessarily best).
    """
    if search not in SEARCHES:
        from secplan.errors import InputError

        raise InputError(f"--search: unknown search {search!r}; choose {', '.join(SEARCHES)}")
    world = scene.world
    if isinstance(goal, str):
        supports = {world.names[i] for i in bits(world.supports)}
        goal = parse_goal(goal, ontology, scene.names, supports)
    args = {role: scene.index(obj) for role, obj in goal.args.items()}
    task = PlanningTask(ontology, world, scene.state, goal.action, args, knowledge)
    limits = Limits(max_depth=max_depth, max_nodes=max_nodes, timeout=timeout)
    res: SearchResult
    if all_solutions:
        res = all_plans(task, limits, max_solutions=max_solutions)
    elif search == "greedy":
        res = greedy(task, limits)
    else:
        res = best_first(task, limits, use_heuristic=(search == "astar"), progress=progress)
    out = PlanResult(res.status, goal, limit=res.limit, expanded=res.expanded,
                     generated=res.generated, seconds=res.seconds, search=search, world=world)
    if res.status == "solved":
        out.plan, out.final = _steps(world, scene.state, res.path)
        if all_solutions:
            out.alternatives = [_steps(world, scene.state, p)[0] for p in res.solutions[1:]]
    return out
