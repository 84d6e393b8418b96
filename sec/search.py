"""Search algorithms over a search problem; they know nothing about SECs.

A :class:`SearchProblem` - what a search needs of a planning task such as
:class:`secplan.sec.task.PlanningTask` - offers (pyperplan style):

* ``initial`` - a hashable state,
* ``is_goal(state)`` - has the plan ended (the target step was taken, the relations hold)?
* ``successors(state)`` -> iterable of ``(key, changed, next_state, payload)``,
* ``heuristic(state)`` -> lower bounds ``(actions, changed relations)`` still needed
  (``None``: the goal is unreachable from ``state``).

Plans are ranked lexicographically by (number of actions, number of changed relations,
sequence of step keys); a step key is ``(main id, action number, other argument ids)``
(thesis Sec. 3.2.6: fewest actions, then fewest changed touching relations; ties by object id,
then action number).

There is one loop, :func:`best_first`, over :class:`Node` s; what differs between A*,
weighted A*, greedy best-first and breadth-first (uniform-cost) search is only the
*priority* of a node (as in pyperplan's ``search/a_star.py``):

=============  ==========================================================  ==========
search         priority of a node with cost ``g`` and heuristic ``h``        optimal
=============  ==========================================================  ==========
``bfs``        ``g`` (heuristic only prunes by depth)                        yes
``astar``      ``g + h``                                                     yes
``wastar``     ``g + w * h``                                                 within w
``greedy``     ``h``                                                         no
=============  ==========================================================  ==========

``g`` and ``h`` are (actions, changes) pairs; the step keys so far break ties, so among
equally good plans the lowest keys win (the breadth-first plan, step for step, when the
heuristic is admissible: docs/planner.md). :func:`anytime` runs weighted A* with a falling
weight, pruned by the best plan so far, until the weight is 1 and the plan proven optimal.

Every search stops at :class:`Limits` (depth, expanded nodes, time) and says which one it hit
(:class:`SearchResult`'s ``status`` is a :class:`Status`).
"""

from __future__ import annotations

import heapq
import os
import time
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Protocol


class Status(str, Enum):
    """How a search ended; the same words in the CLI, JSON and Python API."""

    SOLVED = "solved"  # a plan was found (``optimal`` says whether it is proven best)
    UNSOLVABLE = "unsolvable"  # the reachable space was exhausted without a depth cut
    LIMIT = "limit"  # a limit stopped the search first (``limit`` says which)

    def __str__(self) -> str:
        return self.value


#: What "best plan" means (docs/planner.md, "Rankings"): ``length`` - fewest actions, what
#: every PDDL planner optimises (ties go towards fewer changed relations where the search
#: meets them, without proof); ``length,changes`` - fewest actions, then fewest changed
#: relations, then the step keys (the thesis's ranking: the breadth-first plan, step for step).
RANKS = ("length", "length,changes")


class SearchProblem(Protocol):
    """What a search needs of a planning task (the module docstring lists the four); the
    planning tasks (:class:`secplan.sec.task.PlanningTask`) implement it. Optional, where a
    problem has them: ``preference(state)`` and ``preferred_successors(state, tier)`` (helpful
    steps, in tiers, for partial expansion), ``root_heuristic(state)`` (the same bound with
    more effort, for the one evaluation of the root)."""

    initial: Hashable

    def is_goal(self, state: Any) -> bool: ...

    def successors(self, state: Any) -> Iterable[tuple[tuple, int, Any, Any]]: ...

    def heuristic(self, state: Any) -> tuple[int, int] | None: ...


@dataclass
class Limits:
    """Search budgets; ``None`` means unlimited. One set of defaults for every front end:
    time and memory; depth and node counts only when asked for."""

    max_depth: int | None = None  # actions in the plan, the target included
    max_nodes: int | None = None  # states expanded
    timeout: float | None = 60.0  # seconds
    max_mib: int | None = 4096  # resident memory of the process, MiB


DEFAULT_LIMITS = Limits()


class Node:
    """A search node: a state, how it was reached, and its cost so far."""

    __slots__ = ("changed", "evaluated", "h", "key", "keys", "length", "parent", "payload", "pref",
                 "state", "step_changed")

    def __init__(self, state: Hashable, parent: Node | None, key: tuple | None, step_changed: int,
                 payload: Any, h: tuple[int, int], evaluated: bool = True,
                 keys: bool = True) -> None:
        self.state = state
        self.evaluated = evaluated  # False: ``h`` is the parent's bound less this step (lazy A*)
        self.parent = parent
        self.key = key
        self.step_changed = step_changed
        self.payload = payload
        self.h = h
        self.pref = 0  # 0: a helpful step of its parent's (tried first among equals), else 1
        if parent is None:
            self.length, self.changed, self.keys = 0, 0, (() if keys else None)
        else:
            self.length = parent.length + 1
            self.changed = parent.changed + step_changed
            # the step keys so far, kept only where the ranking compares them
            self.keys = None if parent.keys is None else parent.keys + (key,)

    @property
    def g(self) -> tuple[int, int, tuple]:
        """The node's cost in the plan ranking: (actions, changes, step keys)."""
        return self.length, self.changed, self.keys

    def f(self) -> tuple[int, int, tuple]:
        """Admissible estimate of the best plan through this node (A*'s priority)."""
        return self.length + self.h[0], self.changed + self.h[1], self.keys

    def extract_solution(self) -> list[tuple[tuple, int, Any, Any]]:
        """The path from the root: ``[(key, changed, state, payload), ...]``."""
        out = []
        node = self
        while node.parent is not None:
            out.append((node.key, node.step_changed, node.state, node.payload))
            node = node.parent
        out.reverse()
        return out


Priority = Callable[[Node], tuple]


def astar_priority(node: Node) -> tuple:
    return node.f()


def bfs_priority(node: Node) -> tuple:
    return node.g


def greedy_priority(node: Node) -> tuple:
    return node.h[0], node.h[1], node.length, node.keys


def weighted_priority(weight: float) -> Priority:
    """Weighted A*: ``g + weight * h`` on actions and on changes."""
    def priority(node: Node) -> tuple:
        return (node.length + weight * node.h[0], node.changed + weight * node.h[1], node.keys)
    return priority


# -- the same searches under the ``length`` ranking: no step keys; ties on f go to the node
# -- closer to the goal (smaller h), then to fewer changes; the queue's counter breaks the rest
def astar_length_priority(node: Node) -> tuple:
    return node.length + node.h[0], node.h[0], node.pref, node.changed + node.h[1]


def bfs_length_priority(node: Node) -> tuple:
    return node.length, node.changed


def greedy_length_priority(node: Node) -> tuple:
    # deeper first among equals: a plateau is walked down, not searched across
    return node.h[0], node.pref, -node.length


def weighted_length_priority(weight: float) -> Priority:
    """Weighted A* on the plan length: ``g + weight * h`` actions."""
    def priority(node: Node) -> tuple:
        return node.length + weight * node.h[0], node.h[0], node.pref, node.changed
    priority.lazy = True  # type: ignore[attr-defined]  # evaluated when popped, as A*
    priority.partial = True  # type: ignore[attr-defined]  # helpful children first, as A*
    return priority


@dataclass(frozen=True)
class Priorities:
    """The priority of each search under one ranking (:data:`RANKS`)."""

    rank: str
    astar: Priority
    bfs: Priority
    greedy: Priority
    weighted: Callable[[float], Priority]

    @property
    def keys(self) -> bool:
        """Does this ranking compare step keys (so nodes must carry them)?"""
        return self.rank == "length,changes"


PRIORITIES = {
    "length,changes": Priorities("length,changes", astar_priority, bfs_priority, greedy_priority,
                                 weighted_priority),
    "length": Priorities("length", astar_length_priority, bfs_length_priority,
                         greedy_length_priority, weighted_length_priority),
}
_ADMISSIBLE_ORDERS = (astar_priority, bfs_priority, astar_length_priority, bfs_length_priority)
# orders whose nodes are evaluated when popped (lazy): A*'s, and greedy and weighted A* under
# ``length`` (weighted_length_priority marks its closures the same way)
for _order in (astar_priority, astar_length_priority, greedy_length_priority):
    _order.lazy = True  # type: ignore[attr-defined]


@dataclass
class SearchResult:
    """Outcome of a search: the path (``[(key, changed, state, payload), ...]``) or why not."""

    status: Status
    path: list[tuple[tuple, int, Any, Any]] = field(default_factory=list)
    limit: str | None = None  # "max-depth", "max-nodes", "timeout", "memory" or "max-solutions"
    expanded: int = 0
    generated: int = 0
    seconds: float = 0.0
    solutions: list[list[tuple[tuple, int, Any, Any]]] = field(default_factory=list)
    optimal: bool = False  # is the plan proven best under the ranking?
    bound: int | None = None  # proven lower bound on the plan length (actions)
    improvements: list[tuple[float, int]] = field(default_factory=list)  # (seconds, length)
    stored: int = 0  # states kept in memory at the end (the search's memory is proportional)
    rank: str = "length,changes"  # the ranking ``optimal`` refers to (:data:`RANKS`)


class _Budget:
    """The shared node and time budget of one search (or of an anytime series)."""

    def __init__(self, limits: Limits, t0: float | None = None) -> None:
        self.stored = 0
        self.limits = limits
        self.t0 = time.perf_counter() if t0 is None else t0
        self.expanded = 0
        self.generated = 0

    def hit(self) -> str | None:
        lim = self.limits
        if lim.max_nodes is not None and self.expanded >= lim.max_nodes:
            return "max-nodes"
        if lim.timeout is not None and self.elapsed() > lim.timeout:
            return "timeout"
        if lim.max_mib is not None and (self.expanded & 255) == 0 and resident_mib() > lim.max_mib:
            return "memory"
        return None

    def elapsed(self) -> float:
        return time.perf_counter() - self.t0


def resident_mib() -> float:
    """This process's resident memory in MiB (Linux ``/proc``; 0 where unavailable)."""
    try:
        with open("/proc/self/statm", "rb") as fh:
            pages = int(fh.read().split()[1])
    except (OSError, ValueError, IndexError):
        return 0.0
    return pages * _PAGE / 2**20


try:
    _PAGE = os.sysconf("SC_PAGE_SIZE")
except (AttributeError, ValueError, OSError):  # pragma: no cover - not POSIX
    _PAGE = 4096


def best_first(problem: SearchProblem, limits: Limits = DEFAULT_LIMITS, priority: Priority = astar_priority, *,
               reopen: bool = True, use_heuristic: bool = True,
               incumbent: tuple | None = None,
               progress: Callable[[int, int], None] | None = None,
               rank: str = "length,changes", heuristic: Callable | None = None,
               _budget: _Budget | None = None) -> SearchResult:
    """Best-first search in ``priority`` order; the first goal node popped is returned.

    ``reopen``: re-queue a state reached again at a lower cost (needed for optimality with an
    admissible heuristic; greedy search does without). ``use_heuristic=False`` replaces the
    heuristic by ``(1, 0)`` (breadth-first search keeps only its dead-end and depth pruning
    of a lower bound of one action). ``incumbent``: the cost ``(actions, changes, keys)`` of a
    known plan; nodes whose admissible estimate is no better are pruned (anytime search).
    The result's ``bound`` is a proven lower bound on the plan length when the search stops
    early, and the plan length when an admissible order (A*, BFS) solved it.

    A* evaluates the heuristic lazily: a new node is queued with its parent's estimate (the
    parent's bound less the step - "pathmax", still a lower bound) and evaluated when it is
    popped, then queued again if its estimate rose. Nodes are expanded in the same order as
    with eager evaluation, but most generated nodes (siblings of the path taken) are never
    evaluated.

    ``heuristic`` replaces ``problem.heuristic`` (greedy search may use a cheaper estimate).

    ``rank`` (:data:`RANKS`) says which costs a state reached again must beat to be re-queued
    and whether nodes carry their step keys; ``priority`` should be one of that ranking's
    (:data:`PRIORITIES`). ``incumbent`` is then ``(actions, changes, keys)`` or ``(actions,)``.
    """
    budget = _budget or _Budget(limits)
    by_keys = PRIORITIES[rank].keys
    # helpful actions (optional): ``problem.preference(state)`` -> key -> 0 (try first) or 1
    preference = getattr(problem, "preference", None) if not by_keys else None
    root_heuristic = None
    if use_heuristic:
        if heuristic is None:
            heuristic = problem.heuristic
            # the root is evaluated once: a problem may spend more on it (``root_heuristic``)
            root_heuristic = getattr(problem, "root_heuristic", None)
    else:
        def heuristic(state: Any) -> tuple[int, int]:
            return (0, 0) if problem.is_goal(state) else (1, 0)
    h0 = (root_heuristic or heuristic)(problem.initial)
    if h0 is None:
        return _result(budget, Status.UNSOLVABLE, None, [], optimal=False)
    root = Node(problem.initial, None, None, 0, None, h0, keys=by_keys)
    best: dict[Hashable, Node] = {root.state: root}
    counter = 0
    open_list: list = [(priority(root), 0, root)]
    cut_low: int | None = None  # the least plan length through a node the depth limit cut
    max_depth = limits.max_depth if limits.max_depth is not None else 1 << 62
    lazy = getattr(priority, "lazy", False) and use_heuristic
    drop = 0 if priority is greedy_length_priority else 1

    def stopped(limit: str, node: Node) -> SearchResult:
        res = _result(budget, Status.LIMIT, limit, open_list, extra=node, rank=rank)
        if not reopen:
            res.bound = None  # without reopening the queue proves no bound
        return res

    def pruned(node: Node) -> bool:  # no better than the incumbent plan (anytime)
        if by_keys:
            return node.f() >= incumbent
        return (node.length + node.h[0],) >= incumbent
    # partial expansion (``length`` ranking): a node's helpful steps are generated first, in
    # tiers (``problem.preferred_successors(state, tier)`` -> (steps, next tier, the least
    # preference rank in what is left), or None for the rest); after each tier the node is
    # queued again where the best of its deferred children would be, to generate the next
    # tier, then the rest, only if the search comes back to it. Those children's estimates
    # are no lower than that entry's (pathmax), so it stands in for them and the search stays
    # optimal (A*) or within its weight (weighted A*): docs/planner.md
    defer = getattr(problem, "preferred_successors", None) if not by_keys and (
        (priority is greedy_length_priority and not reopen)
        or priority is astar_length_priority or getattr(priority, "partial", False)) else None
    # a progress callback may also want the search's bounds: ``progress.bounds(f, best_h)``
    # with the f (actions) of the node being expanded and the least h expanded so far
    bounds = getattr(progress, "bounds", None)
    best_h = h0[0]
    while open_list:
        entry = heapq.heappop(open_list)
        prio, node = entry[0], entry[2]
        # a later visit of a node whose helpful steps came first: the tier of steps it is for
        tier = entry[3] if len(entry) > 3 else 0
        rest = tier > 0
        if best.get(node.state) is not node:
            continue  # a better path reached this state after this entry was queued
        if not node.evaluated:
            if limits.timeout is not None and budget.elapsed() > limits.timeout:
                # evaluating can take long on a big scene: stop on time here too
                return stopped("timeout", node)
            hn = heuristic(node.state)
            node.evaluated = True
            if hn is None:
                continue
            if drop and hn < node.h:
                hn = node.h  # pathmax: the parent's bound less the step still holds
            node.h = hn
            if node.length + hn[0] > max_depth:
                cut_low = _least(cut_low, node.length + hn[0])
                continue
            if incumbent is not None and pruned(node):
                continue
            new = priority(node)
            if new > prio:
                counter += 1
                heapq.heappush(open_list, (new, counter, node))
                continue
        if not rest and problem.is_goal(node.state):
            return _result(budget, Status.SOLVED, None, open_list, node=node,
                           optimal=priority in _ADMISSIBLE_ORDERS, rank=rank)
        hit = budget.hit()
        if hit is not None:
            return stopped(hit, node)
        if not rest:  # a later visit for deferred steps is the same node's expansion
            budget.expanded += 1
        if bounds is not None and node.h[0] < best_h:
            best_h = node.h[0]
        if progress is not None and (budget.expanded & 1023) == 0:
            if bounds is not None:
                bounds(node.length + node.h[0], best_h)
            progress(budget.expanded, budget.generated)
        helpful = preference(node.state) if preference is not None else None
        steps = None
        if defer is not None:
            part = defer(node.state, tier)
            if part is not None:
                steps, after, floor = part
                counter += 1
                heapq.heappush(open_list, (_deferred(priority, node, drop, floor), counter, node,
                                           after))
        if steps is None:
            steps = problem.successors(node.state)
        for key, step_changed, nxt, payload in steps:
            budget.generated += 1
            old = best.get(nxt)
            if old is not None:
                if not reopen:
                    continue
                length = node.length + 1
                if by_keys:
                    if (old.length, old.changed, old.keys) <= (
                            length, node.changed + step_changed, node.keys + (key,)):
                        continue
                elif (old.length, old.changed) <= (length, node.changed + step_changed):
                    continue
            if lazy:  # A*: the parent's bound less the step (pathmax); greedy: the parent's
                child = Node(nxt, node, key, step_changed, payload,
                             (node.h[0] - drop, node.h[1] - drop * step_changed),
                             evaluated=False)
            else:
                hn = heuristic(nxt)
                if hn is None:  # the heuristic proved the goal unreachable from nxt
                    continue
                if node.length + 1 + hn[0] > max_depth:
                    cut_low = _least(cut_low, node.length + 1 + hn[0])
                    continue
                child = Node(nxt, node, key, step_changed, payload, hn)
            if helpful is not None:
                child.pref = helpful(key)
            if incumbent is not None and pruned(child):
                continue
            best[nxt] = child
            budget.stored = max(budget.stored, len(best))
            counter += 1
            heapq.heappush(open_list, (priority(child), counter, child))
    if cut_low is not None:
        res = _result(budget, Status.LIMIT, "max-depth", [], rank=rank)
        # every plan passes through a node the depth limit cut (with reopening: at its least
        # cost), so the least of their estimates is a proven bound
        res.bound = cut_low if reopen else None
        return res
    return _result(budget, Status.UNSOLVABLE, None, [], rank=rank)


def _deferred(priority: Priority, node: Node, drop: int, floor: int) -> tuple:
    """The priority of the entry that stands in for ``node``'s deferred children: that of
    the best child they can hold - one step deeper, the bound less ``drop`` (as a lazy child
    starts), the preference rank ``floor`` (the least of the deferred steps' ranks) - so
    they come back exactly where the best of them would have been popped."""
    child = Node(node.state, node, None, 0, None, (node.h[0] - drop, node.h[1]), evaluated=False,
                 keys=False)
    child.pref = floor
    return priority(child)


def _least(a: int | None, b: int) -> int:
    return b if a is None else min(a, b)


def _result(budget: _Budget, status: Status, limit: str | None, open_list: list, *,
            node: Node | None = None, optimal: bool = False, extra: Node | None = None,
            rank: str = "length,changes") -> SearchResult:
    res = SearchResult(status, [], limit, budget.expanded, budget.generated, budget.elapsed(),
                       stored=budget.stored, rank=rank)
    if node is not None:
        res.path = node.extract_solution()
        res.optimal = optimal
        if optimal:
            res.bound = node.length
    if status is Status.LIMIT:
        res.bound = open_bound(open_list, extra)
    return res


def open_bound(open_list: Sequence, extra: Node | None = None) -> int | None:
    """The least admissible plan length over the queued nodes: a proven lower bound."""
    lows = [entry[2].length + entry[2].h[0] for entry in open_list]
    if extra is not None:
        lows.append(extra.length + extra.h[0])
    return min(lows) if lows else None


WEIGHTS = (5.0, 3.0, 2.0, 1.5, 1.25, 1.0)
ALL_PLANS_DEPTH = 10  # the plan length :func:`all_plans` enumerates to without a depth limit


def anytime(problem: SearchProblem, limits: Limits = DEFAULT_LIMITS, weights: Sequence[float] = WEIGHTS, *,
            on_plan: Callable[[SearchResult], None] | None = None,
            progress: Callable[[int, int], None] | None = None,
            rank: str = "length,changes", first: Priority | None = None,
            first_heuristic: Callable | None = None) -> SearchResult:
    """Weighted A* with a falling weight (restarting), each round pruned by the best plan so
    far; the last weight is 1 (A*), so a round that finishes proves the plan optimal.

    Returns the best plan found when the budget runs out (``optimal`` False, ``bound`` the
    proven lower bound on its length), or the proven optimum. ``on_plan`` is called with
    every improving plan (for printing the first plan fast). ``first``: the priority of an
    extra first round without reopening (greedy best-first), for a first plan at once on
    large problems, with ``first_heuristic`` in place of the problem's where given.
    """
    prios = PRIORITIES[rank]
    budget = _Budget(limits)
    best: SearchResult | None = None
    incumbent: tuple | None = None
    # the root's admissible bound, proven whatever happens; computed when a round with
    # reopening starts (it evaluates the root anyway), so that a first greedy plan never waits
    # for it (the root's deadlock search takes seconds at 100 objects)
    bound: int | None = None

    def root_bound(evaluate: Callable) -> int:
        root = evaluate(problem.initial)
        return root[0] if root is not None else 0
    improvements: list[tuple[float, int]] = []
    weights = list(weights)
    if not weights or weights[-1] != 1.0:
        weights.append(1.0)
    rounds: list[tuple[Priority, bool]] = [(first, False)] if first is not None else []
    rounds += [(prios.astar if w == 1.0 else prios.weighted(w), True) for w in weights]
    for prio, reopen in rounds:
        is_astar = prio is prios.astar
        if reopen and bound is None:
            bound = root_bound(getattr(problem, "root_heuristic", problem.heuristic))
        res = best_first(problem, limits, prio, incumbent=incumbent, progress=progress,
                         rank=rank, reopen=reopen, _budget=budget,
                         heuristic=None if reopen else first_heuristic)
        if res.status is Status.SOLVED:
            cost = _cost(res.path, rank)
            if incumbent is None or cost < incumbent:
                incumbent = cost
                best = res
                improvements.append((round(budget.elapsed(), 6), len(res.path)))
                if on_plan is not None:
                    on_plan(res)
            if is_astar:  # A* with an admissible heuristic: the plan is optimal
                best.optimal = True
                bound = len(best.path)
                break
            continue
        if not reopen:  # a greedy round proves nothing when it fails
            if res.status is Status.LIMIT and res.limit != "max-depth":
                if best is None:
                    best = res
                break
            continue
        if res.status is Status.UNSOLVABLE or (res.status is Status.LIMIT and res.limit == "max-depth"):
            # every node better than the incumbent was expanded: the incumbent is optimal
            if best is not None:
                best.optimal = True
                bound = len(best.path)
            else:
                best = res
            break
        # a node or time limit: report the incumbent with the bound this round proved
        if res.bound is not None:
            bound = max(bound, res.bound)
        if best is None:
            best = res
        break
    assert best is not None
    if bound is None:  # only the greedy round ran: the plain bound, as the budget is spent
        bound = root_bound(problem.heuristic)
    best.expanded, best.generated, best.seconds = budget.expanded, budget.generated, budget.elapsed()
    best.stored = budget.stored
    best.improvements = improvements
    if best.status is Status.SOLVED:
        best.bound = len(best.path) if best.optimal else min(bound, len(best.path))
    else:
        best.bound = bound or best.bound
    return best


def _cost(path: list, rank: str = "length,changes") -> tuple:
    """A plan's cost under ``rank``, as :func:`best_first` compares it with an incumbent."""
    if rank == "length":
        return (len(path),)
    return len(path), sum(step[1] for step in path), tuple(step[0] for step in path)


def all_plans(problem: SearchProblem, limits: Limits = DEFAULT_LIMITS, max_solutions: int = 50) -> SearchResult:
    """Every plan up to ``limits.max_depth`` actions, best first (thesis: "all solutions").

    Iterative deepening over the plan length: depth-first enumeration of the plans of exactly
    1, 2, 3, ... actions; within a branch no state repeats (loop detection) and a branch ends
    at a goal. Going by length means that when ``max_solutions`` plans are reached, the ones
    returned are the best ``max_solutions`` of all (ranking as in :func:`best_first`), never
    an arbitrary deep-first sample. Stops after the length at which ``max_solutions`` plans
    exist (``limit == "max-solutions"`` when some were cut), when no branch is longer than
    the current bound (every plan found), or at the node/time budget.
    """
    budget = _Budget(limits)
    found: list[tuple[tuple, list]] = []
    limit: str | None = None
    on_branch: set = {problem.initial}
    cut = False  # did the current bound stop a branch that might go on?

    def dfs(state, path, changed, keys, bound):
        nonlocal limit, cut
        if limit is not None:
            return
        if problem.is_goal(state):
            if len(path) == bound:
                found.append(((len(path), changed, keys), list(path)))
            return
        limit = budget.hit()
        if limit is not None:
            return
        budget.expanded += 1
        if len(path) >= bound:
            cut = True
            return
        for key, c, nxt, payload in problem.successors(state):
            budget.generated += 1
            if nxt in on_branch:
                continue
            on_branch.add(nxt)
            path.append((key, c, nxt, payload))
            dfs(nxt, path, changed + c, keys + (key,), bound)
            path.pop()
            on_branch.discard(nxt)
            if limit is not None:
                return

    for bound in range(1, (limits.max_depth or ALL_PLANS_DEPTH) + 1):
        cut = False
        dfs(problem.initial, [], 0, (), bound)
        if limit is not None or not cut:
            break
        if len(found) >= max_solutions:
            break
    found.sort(key=lambda item: item[0])
    if len(found) > max_solutions:
        found = found[:max_solutions]
        limit = limit or "max-solutions"
    elif len(found) == max_solutions and cut and limit is None:
        limit = "max-solutions"
    sols = [p for _, p in found]
    status = Status.SOLVED if sols else (Status.LIMIT if limit else Status.UNSOLVABLE)
    return SearchResult(status, sols[0] if sols else [], limit, budget.expanded, budget.generated,
                        budget.elapsed(), sols, optimal=bool(sols))
