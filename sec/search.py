"""Search algorithms over a planning task; they know nothing about SECs.

A task offers (pyperplan style):

* ``initial`` - a hashable state,
* ``goal_step(state)`` -> ``(key, changed, payload)`` when the target action applies in
  ``state`` (the plan then ends with it), else ``None``,
* ``successors(state)`` -> iterable of ``(key, changed, next_state, payload)``,
* ``heuristic(state)`` -> lower bounds ``(actions, changed relations)`` still needed, the
  target included (``None``: the goal is unreachable from ``state``).

Plans are ranked lexicographically by (number of actions, number of changed relations,
sequence of step keys); a step key is ``(main id, action number, other argument ids)``
(thesis Sec. 3.2.6: fewest actions, then fewest changed touching relations; ties by object id,
then action number). :func:`best_first` returns the minimum under that order: it is A* on the
lexicographic cost with an admissible ``heuristic``; with ``heuristic=None`` it is uniform-cost
search, i.e. breadth-first search with exact tie-breaking.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable, Hashable, Iterable
from dataclasses import dataclass, field
from typing import Any, Protocol


class Task(Protocol):
    initial: Hashable

    def goal_step(self, state: Any) -> tuple[tuple, int, Any] | None: ...

    def successors(self, state: Any) -> Iterable[tuple[tuple, int, Any, Any]]: ...

    def heuristic(self, state: Any) -> tuple[int, int] | None: ...


@dataclass
class Limits:
    """Search budgets; ``None`` means unlimited."""

    max_depth: int = 10  # actions in the plan, the target included
    max_nodes: int | None = 2_000_000  # states expanded
    timeout: float | None = 60.0  # seconds


@dataclass
class SearchResult:
    """Outcome of a search: the path (``[(key, changed, state, payload), ...]``) or why not."""

    status: str  # solved | unsolvable | limit
    path: list[tuple[tuple, int, Any, Any]] = field(default_factory=list)
    limit: str | None = None  # max-depth | max-nodes | timeout
    expanded: int = 0
    generated: int = 0
    seconds: float = 0.0
    solutions: list[list[tuple[tuple, int, Any, Any]]] = field(default_factory=list)


_GOAL = object()  # marks a terminal entry in the open list


def best_first(task: Task, limits: Limits, *, use_heuristic: bool = True,
               progress: Callable[[int, int], None] | None = None) -> SearchResult:
    """A* (or uniform-cost search) for the lexicographically cheapest plan."""
    t0 = time.perf_counter()
    start = task.initial
    h = task.heuristic if use_heuristic else (lambda s: (1, 0))
    # best cost seen per state: (length, changed, keys)
    best: dict[Hashable, tuple[int, int, tuple]] = {start: (0, 0, ())}
    parent: dict[Hashable, tuple[Hashable, tuple, int, Any] | None] = {start: None}
    counter = 0
    h0, c0 = h(start)
    open_list: list = [(h0, c0, (), counter, start, None)]
    expanded = generated = 0
    depth_cut = False
    while open_list:
        f, _fc, keys, _, state, terminal = heapq.heappop(open_list)
        if terminal is not None:
            path = _path(parent, state) + [terminal]
            return SearchResult("solved", path, None, expanded, generated,
                                time.perf_counter() - t0)
        length = len(keys)
        changed = best[state][1]
        if best[state] != (length, changed, keys):
            continue  # a better path reached this state after this entry was queued
        if limits.max_nodes is not None and expanded >= limits.max_nodes:
            return SearchResult("limit", [], "max-nodes", expanded, generated,
                                time.perf_counter() - t0)
        if limits.timeout is not None and (expanded & 255) == 0 and \
                time.perf_counter() - t0 > limits.timeout:
            return SearchResult("limit", [], "timeout", expanded, generated,
                                time.perf_counter() - t0)
        expanded += 1
        if progress is not None and (expanded & 1023) == 0:
            progress(expanded, generated)
        g = task.goal_step(state)
        if g is not None:
            gkey, gchanged, payload = g
            counter += 1
            heapq.heappush(open_list, (length + 1, changed + gchanged, keys + (gkey,), counter,
                                       state, (gkey, gchanged, None, payload)))
            continue  # going on from a goal state only makes longer plans
        if length + 1 >= limits.max_depth:
            depth_cut = True
            continue  # no room for an intermediate step plus the target
        for key, step_changed, nxt, payload in task.successors(state):
            generated += 1
            cost = (length + 1, changed + step_changed, keys + (key,))
            old = best.get(nxt)
            if old is not None and old <= cost:
                continue
            hn = h(nxt)
            if hn is None:  # the heuristic proved the goal unreachable from nxt
                continue
            if length + 1 + hn[0] > limits.max_depth:
                depth_cut = True
                continue
            best[nxt] = cost
            parent[nxt] = (state, key, step_changed, payload)
            counter += 1
            heapq.heappush(open_list, (length + 1 + hn[0], cost[1] + hn[1], cost[2], counter,
                                       nxt, None))
    status, limit = ("limit", "max-depth") if depth_cut else ("unsolvable", None)
    return SearchResult(status, [], limit, expanded, generated, time.perf_counter() - t0)


def greedy(task: Task, limits: Limits) -> SearchResult:
    """Greedy best-first search on the heuristic: a first plan, fast, not necessarily best."""
    t0 = time.perf_counter()
    start = task.initial
    parent: dict[Hashable, tuple[Hashable, tuple, int, Any] | None] = {start: None}
    depth = {start: 0}
    counter = 0
    open_list: list = [(task.heuristic(start), counter, start)]
    expanded = generated = 0
    while open_list:
        _h, _, state = heapq.heappop(open_list)
        if limits.max_nodes is not None and expanded >= limits.max_nodes:
            return SearchResult("limit", [], "max-nodes", expanded, generated,
                                time.perf_counter() - t0)
        if limits.timeout is not None and time.perf_counter() - t0 > limits.timeout:
            return SearchResult("limit", [], "timeout", expanded, generated,
                                time.perf_counter() - t0)
        expanded += 1
        g = task.goal_step(state)
        if g is not None:
            gkey, gchanged, payload = g
            path = _path(parent, state) + [(gkey, gchanged, None, payload)]
            return SearchResult("solved", path, None, expanded, generated,
                                time.perf_counter() - t0)
        if depth[state] + 1 >= limits.max_depth:
            continue
        for key, step_changed, nxt, payload in task.successors(state):
            generated += 1
            if nxt in parent:
                continue
            hn = task.heuristic(nxt)
            if hn is None:
                continue
            parent[nxt] = (state, key, step_changed, payload)
            depth[nxt] = depth[state] + 1
            counter += 1
            heapq.heappush(open_list, (hn, counter, nxt))
    return SearchResult("unsolvable", [], None, expanded, generated, time.perf_counter() - t0)


def _path(parent: dict, state: Hashable) -> list[tuple[tuple, int, Any, Any]]:
    out = []
    while parent[state] is not None:
        prev, key, changed, payload = parent[state]
        out.append((key, changed, state, payload))
        state = prev
    out.reverse()
    return out


def all_plans(task: Task, limits: Limits, max_solutions: int = 50) -> SearchResult:
    """Every plan up to ``limits.max_depth`` actions, best first (thesis: "all solutions").

    Iterative deepening over the plan length: depth-first enumeration of the plans of exactly
    1, 2, 3, ... actions; within a branch no state repeats (loop detection) and a branch ends
    where the target first applies. Going by length means that when ``max_solutions`` plans are
    reached, the ones returned are the best ``max_solutions`` of all (ranking as in
    :func:`best_first`), never an arbitrary deep-first sample. Stops after the length at which
    ``max_solutions`` plans exist (``limit == "max-solutions"`` when some were cut), when no
    branch is longer than the current bound (every plan found), or at the node/time budget.
    """
    t0 = time.perf_counter()
    found: list[tuple[tuple, list]] = []
    expanded = generated = 0
    limit: str | None = None
    on_branch: set = {task.initial}
    cut = False  # did the current bound stop a branch that might go on?

    def dfs(state, path, changed, keys, bound):
        nonlocal expanded, generated, limit, cut
        if limit is not None:
            return
        if limits.max_nodes is not None and expanded >= limits.max_nodes:
            limit = "max-nodes"
            return
        if limits.timeout is not None and time.perf_counter() - t0 > limits.timeout:
            limit = "timeout"
            return
        expanded += 1
        g = task.goal_step(state)
        if g is not None:
            if len(path) + 1 == bound:
                gkey, gchanged, payload = g
                full = path + [(gkey, gchanged, None, payload)]
                found.append(((len(full), changed + gchanged, keys + (gkey,)), full))
            return
        if len(path) + 1 >= bound:
            cut = True
            return
        for key, c, nxt, payload in task.successors(state):
            generated += 1
            if nxt in on_branch:
                continue
            on_branch.add(nxt)
            dfs(nxt, path + [(key, c, nxt, payload)], changed + c, keys + (key,), bound)
            on_branch.discard(nxt)
            if limit is not None:
                return

    for bound in range(1, limits.max_depth + 1):
        cut = False
        dfs(task.initial, [], 0, (), bound)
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
    status = "solved" if sols else ("limit" if limit else "unsolvable")
    return SearchResult(status, sols[0] if sols else [], limit, expanded, generated,
                        time.perf_counter() - t0, sols)
