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
from secplan.sec.goal import AnyGoal, resolve_goal
from secplan.sec.ontology import Action, Ontology
from secplan.sec.scene import Scene, describe
from secplan.sec.search import (
    DEFAULT_LIMITS,
    PRIORITIES,
    RANKS,
    Limits,
    SearchResult,
    Status,
    all_plans,
    anytime,
    best_first,
)
from secplan.sec.state import State, World
from secplan.sec.task import Final, PlanningTask, StepInfo

SEARCHES = ("astar", "bfs", "greedy", "wastar", "anytime")
SEARCH_HELP = {
    "astar": "A* on (actions, changes, keys): the breadth-first plan, found fast (default)",
    "bfs": "breadth-first (uniform-cost) search: the reference the others are tested against",
    "greedy": "greedy best-first on the heuristic: a first plan fast, not necessarily best",
    "wastar": "weighted A* (--weight W, default 2): at most W times longer than the optimum",
    "anytime": "greedy, then weighted A* with a falling weight: a first plan fast, improved "
               "until --timeout, with the proven bound",
}
RANK_HELP = {
    "auto": "length,changes when every stage is a target action (the thesis), else length",
    "length": "fewest actions (what PDDL planners optimise); ties towards fewer changes",
    "length,changes": "fewest actions, then fewest changed relations, then step keys (thesis)",
}


def resolve_rank(rank: str, task: PlanningTask) -> str:
    """The ranking a plan is optimal under: ``rank``, or for ``auto`` the thesis's
    ``length,changes`` when every stage of the goal is a target action and ``length`` when a
    stage is a set of relations (docs/planner.md, "Rankings")."""
    from secplan.errors import InputError

    if rank == "auto":
        return "length,changes" if task.all_targets else "length"
    if rank not in RANKS:
        raise InputError(f"rank: unknown ranking {rank!r}; choose auto, {', '.join(RANKS)}")
    return rank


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

    status: Status  # solved | unsolvable | limit (a str enum)
    goal: AnyGoal
    plan: list[Step] = field(default_factory=list)
    final: State | None = None
    limit: str | None = None
    expanded: int = 0
    generated: int = 0
    seconds: float = 0.0
    search: str = "astar"
    alternatives: list[list[Step]] = field(default_factory=list)
    world: World | None = None
    optimal: bool = False  # proven best under the ranking (A*, BFS, a finished anytime run)
    bound: int | None = None  # proven lower bound on the plan length
    improvements: list[tuple[float, int]] = field(default_factory=list)  # anytime: (s, length)
    stored: int = 0  # most states the search kept at once
    rank: str = "length,changes"  # the ranking ``optimal`` refers to

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def changed_relations(self) -> int:
        return sum(len(s.changed) for s in self.plan)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "status": str(self.status),
            "goal": str(self.goal),
            "optimal": self.optimal,
            "rank": self.rank,
            "bound": self.bound,
            "plan": [s.to_json() for s in self.plan],
            "final": describe(self.world, self.final) if self.final is not None and self.world else None,
            "stats": {"expanded": self.expanded, "generated": self.generated,
                      "seconds": round(self.seconds, 6), "search": self.search,
                      "stored": self.stored},
        }
        if self.limit:
            out["limit"] = self.limit
        if self.improvements:
            out["improvements"] = [{"seconds": t, "length": n} for t, n in self.improvements]
        if self.alternatives:
            out["alternatives"] = [[s.to_json() for s in alt] for alt in self.alternatives]
        return out


def changed_pairs(world: World, before: State, after: State) -> list[dict[str, str]]:
    """Touching relations that differ between two states, by name, e.g. T->N.

    Only pairs with an object whose contacts or presence changed can differ, so the cost is
    that of the change, not of all pairs (a plan of 178 steps on 120 objects spent 7 s here).
    """
    names = world.all_names(after)
    n = len(after.adj)
    nb = len(before.adj)

    def rel(st: State, i: int, j: int) -> str:
        if i >= len(st.adj) or j >= len(st.adj) or st.absent >> i & 1 or st.absent >> j & 1:
            return "A"
        return "T" if st.adj[i] >> j & 1 else "N"

    everything = (1 << n) - 1
    flipped = (before.absent ^ after.absent) & everything | (everything & ~((1 << nb) - 1))
    pairs: set[tuple[int, int]] = set()
    for i in range(n):
        diff = (before.adj[i] if i < nb else 0) ^ after.adj[i]
        if flipped >> i & 1:
            diff = everything & ~(1 << i)
        while diff:
            low = diff & -diff
            j = low.bit_length() - 1
            diff ^= low
            pairs.add((i, j) if i < j else (j, i))
    out = []
    for i, j in sorted(pairs):
        a, b = rel(before, i, j), rel(after, i, j)
        if a != b and "T" in (a, b):
            out.append({"objects": f"{names[i]}-{names[j]}", "from": a, "to": b})
    return out


def _scene_state(state: Any) -> State:
    """The scene state inside a search state (plain, ``(stage, State)`` or :class:`Final`)."""
    if isinstance(state, Final):
        return state.state
    if isinstance(state, tuple) and len(state) == 2 and isinstance(state[1], State):
        return state[1]
    return state


def _steps(world: World, initial: State, path: list) -> tuple[list[Step], State]:
    steps = []
    state = initial
    for key, changed, nxt, info in path:
        info: StepInfo
        binding = info.roles()
        after = _scene_state(nxt) if nxt is not None else apply(info.action, world, state, binding)[0]
        names = world.all_names(after)
        roles = {r: [names[i] for i in objs] for r, objs in binding.items()}
        args = {r: names[binding[r][0]] for r in info.action.args}
        steps.append(Step(info.action, roles, args, changed_pairs(world, state, after), state, after))
        state = after
    return steps, state


def plan(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology, *, knowledge=None,
         max_depth: int = DEFAULT_LIMITS.max_depth, max_nodes: int | None = DEFAULT_LIMITS.max_nodes,
         timeout: float | None = DEFAULT_LIMITS.timeout, search: str = "astar",
         weight: float = 2.0, all_solutions: bool = False, max_solutions: int = 50,
         rank: str = "auto", max_mib: int | None = DEFAULT_LIMITS.max_mib,
         progress: Callable[[int, int], None] | None = None,
         on_plan: Callable[[PlanResult], None] | None = None) -> PlanResult:
    """Find the best plan that reaches ``goal`` (a target action, relations or a sequence:
    :mod:`secplan.sec.goal`).

    ``max_depth`` counts actions, the target included; ``max_nodes`` counts expanded states;
    ``timeout`` is in seconds; ``max_mib`` caps the process's resident memory; ``None`` lifts
    a limit. ``rank`` is ``auto`` or one of :data:`~secplan.sec.search.RANKS`: what the plan is
    optimal under (``PlanResult.rank`` says which was used). ``search`` is one of :data:`SEARCHES` (see
    :data:`SEARCH_HELP`); ``weight`` is weighted A*'s. ``on_plan`` is called with every
    improving plan of an anytime search.
    """
    from secplan.errors import InputError

    if search not in SEARCHES:
        raise InputError(f"search: unknown search {search!r}; choose {', '.join(SEARCHES)}")
    if not (isinstance(weight, (int, float)) and weight >= 1.0):
        raise InputError(f"weight: must be a number >= 1, got {weight!r}")
    world = scene.world
    goal = resolve_goal(scene, goal, ontology)
    task = PlanningTask(ontology, world, scene.state, goal, knowledge)
    limits = Limits(max_depth=max_depth, max_nodes=max_nodes, timeout=timeout, max_mib=max_mib)
    rank = resolve_rank(rank, task)
    prios = PRIORITIES[rank]

    def result(res: SearchResult) -> PlanResult:
        out = PlanResult(res.status, goal, limit=res.limit, expanded=res.expanded,
                         generated=res.generated, seconds=res.seconds, search=search, world=world,
                         optimal=res.optimal, bound=res.bound, improvements=res.improvements,
                         stored=res.stored, rank=rank)
        if res.status is Status.SOLVED:
            out.plan, out.final = _steps(world, scene.state, res.path)
            if all_solutions:
                out.alternatives = [_steps(world, scene.state, p)[0] for p in res.solutions[1:]]
        return out

    res: SearchResult
    if all_solutions:
        res = all_plans(task, limits, max_solutions=max_solutions)
    elif search == "anytime":
        res = anytime(task, limits, progress=progress, rank=rank, first=prios.greedy,
                      first_heuristic=task.estimate,
                      on_plan=None if on_plan is None else (lambda r: on_plan(result(r))))
    elif search == "greedy":
        res = best_first(task, limits, prios.greedy, reopen=False, progress=progress, rank=rank,
                         heuristic=task.estimate)
    elif search == "wastar":
        res = best_first(task, limits, prios.weighted(float(weight)), progress=progress,
                         rank=rank)
    elif search == "bfs":
        res = best_first(task, limits, prios.bfs, use_heuristic=False, progress=progress,
                         rank=rank)
    else:
        res = best_first(task, limits, prios.astar, progress=progress, rank=rank)
    return result(res)
