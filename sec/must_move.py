"""Which objects must move: an admissible bound for relational goals.

This generalises the Blocksworld analysis of Slaney & Thiébaux ("Blocks World revisited",
2001) and Gupta & Nau (1992) to any ontology whose intermediate actions have the properties
below, read off the YAML by :class:`~secplan.sec.heuristic.OntologyFacts` (never from action
names):

* **local** - an action changes the relations and the level of its ``main`` only;
* **no stacked main** - ``main`` has nothing on top of it when the action starts;
* **top after** - ``main`` has nothing on top of it when the action ends (``structure_post``
  excludes 3), so ``on(x, y)`` can become true only in an action whose main is ``x``;
* **clear landing** - ``main`` comes to rest on a new object only when that object has nothing
  on top, or is a support.

From those, for a state and a goal (relation literals), :func:`must_move_bound` collects

1. the set ``M`` of objects that must be the main of at least one action: ``x`` of an unmet
   ``on(x, y)``; the upper object of a ``not on`` / ``not touching`` that holds between an
   object and what it rests on; everything resting on a ``y`` that must receive something
   (clear landing); and everything above a member of ``M`` (no stacked main);
2. the objects of ``M`` that must be main **twice**: ``v`` resting on its goal destination
   ``d`` now, when ``d`` must move or receive something else, or ``v`` lying above ``d`` -
   ``v`` has to leave and land on ``d`` later;
3. **deadlocks** among the others (each moved once): a move of ``u`` must come before the one
   move of ``v`` when ``u`` lies above ``v``, above ``v``'s destination, or is that
   destination; a cycle of such precedences cannot be served by single moves, so one object
   of every cycle moves twice. Vertex-disjoint cycles each add one action (a cycle packing is
   a lower bound on the feedback vertex set).

Every counted action has a distinct main-slot, so the sum is a lower bound on the plan
length (docs/planner.md, "Relational goals"). Literals the analysis does not cover (beside,
touching, hidden objects, ...) fall back to "an action whose main is one of the literal's
objects", packed disjointly from ``M`` and from each other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from secplan.sec.state import Analysis, State, World, bits

#: A goal literal with its truth in the state: ``(name, objects, positive, holds)``.
Literal = tuple[str, tuple[int, ...], bool, bool]


def above_all(state: State, an: Analysis) -> list[int]:
    """``out[x]``: bitmask of everything resting on ``x``, directly or transitively (one pass
    over the levels, top down)."""
    adj = state.adj
    layers = an.layers
    out = [0] * len(adj)
    upper = 0
    for depth in range(len(layers) - 1, -1, -1):
        m = layers[depth]
        while m:
            low = m & -m
            i = low.bit_length() - 1
            m ^= low
            tops = adj[i] & upper
            acc = tops
            while tops:
                lb = tops & -tops
                acc |= out[lb.bit_length() - 1]
                tops ^= lb
            out[i] = acc
        upper = layers[depth]
    return out


@dataclass(frozen=True)
class MoveCount:
    """What :func:`must_move_bound` found: the bound and the objects whose moves it counts
    (the planner tries their steps first: helpful actions)."""

    actions: int
    helpful: int  # bitmask: objects of M and of the uncovered literals
    dest: dict[int, int]  # object -> its goal destination (positive ``on`` literals)


def must_move_bound(world: World, state: State, an: Analysis, literals: Sequence[Literal],
                    fallback_mask) -> MoveCount | None:
    """Fewest actions that make every literal hold (``None``: never).

    ``fallback_mask(name, objs, positive)`` gives, for a literal this analysis does not cover,
    the objects one of which must be a main (or ``None`` for a dead end); see
    :func:`secplan.sec.heuristic.literal_mask`.
    """
    n = len(state.adj)
    adj = state.adj
    supports = world.supports
    absent = state.absent
    level = an.level
    layers = an.layers + [0]
    hidden = {h for h, _ in state.inside}
    must = 0  # M
    receive = 0  # non-support objects some object must land on
    dest: dict[int, int] = {}  # v -> its goal destination (positive on(v, d))
    ambiguous = 0  # objects with two different on-destinations
    others: list[int] = []
    unmet = False

    def visible(i: int) -> bool:
        return i < n and not absent >> i & 1 and i not in hidden

    def rests(i: int) -> int:
        lv = level[i]
        return adj[i] & layers[lv - 1] if lv > 0 else 0

    for name, objs, positive, holds in literals:
        if holds != positive:
            unmet = True
        if name == "on" and visible(objs[0]) and visible(objs[1]):
            x, y = objs
            if positive:
                if supports >> x & 1:
                    return None  # a support rests on nothing and never moves
                if x in dest and dest[x] != y:
                    ambiguous |= 1 << x
                dest[x] = y
                if not holds:
                    must |= 1 << x
                    if not supports >> y & 1:
                        receive |= 1 << y
            elif holds:
                must |= 1 << x  # y cannot move with x on it
            continue
        if name == "touching" and not positive and holds and visible(objs[0]) \
                and visible(objs[1]):
            x, y = objs
            if rests(x) >> y & 1:
                must |= 1 << x
                continue
            if rests(y) >> x & 1:
                must |= 1 << y
                continue
        if holds == positive:
            continue
        m = fallback_mask(name, objs, positive)
        if m is None:
            return None
        others.append(m)
    if not unmet:
        return MoveCount(0, 0, dest)
    up = above_all(state, an)
    for y in bits(receive):
        must |= up[y]
    for x in bits(must):  # everything above a mover moves first
        must |= up[x]
    twice = 0
    for v, d in dest.items():
        if ambiguous >> v & 1 or not must >> v & 1:
            continue
        if rests(v) >> d & 1:
            if must >> d & 1 or receive >> d & 1:
                twice |= 1 << v  # it must leave d and land on it again
        elif not supports >> d & 1 and up[d] >> v & 1:
            twice |= 1 << v  # it lies above its destination: off first, back on later
    cycles = deadlocks(_precedences(up, must, dest, ambiguous, supports), must, twice, n)
    count = must.bit_count() + twice.bit_count() + cycles
    used = helpful = must
    others.sort(key=int.bit_count)
    for m in others:
        helpful |= m
        if not m & used:
            used |= m
            count += 1
    return MoveCount(max(1, count), helpful, dest)


F, L = 0, 1  # an object's first and last move


def _precedences(up: list[int], must: int, dest: dict[int, int], ambiguous: int,
                 supports: int) -> list[tuple[int, int, int, int]]:
    """The order the moves must keep: edges ``(u, kind, v, kind)`` meaning "that move of ``u``
    comes before that move of ``v``", where the kind is :data:`F` (first) or :data:`L` (last):

    * ``u`` above ``v``: ``u``'s first move before ``v``'s first (``v`` cannot move with ``u``
      on it);
    * ``u`` above ``v``'s destination ``d``: ``u``'s first move before ``v``'s last (``d`` must
      be clear when ``v`` lands);
    * ``d`` itself must move: ``d``'s last move before ``v``'s last (nothing moves with ``v``
      on it).
    """
    edges = []
    for v in bits(must):
        for u in bits(up[v] & must):
            edges.append((u, F, v, F))
        d = dest.get(v)
        if d is None or ambiguous >> v & 1 or supports >> d & 1:
            continue
        for u in bits(up[d] & must):
            edges.append((u, F, v, L))
        if must >> d & 1:
            edges.append((d, L, v, L))
    return edges


def deadlocks(edges: Sequence[tuple[int, int, int, int]], must: int, twice: int, n: int) -> int:
    """A lower bound on how many objects moved once so far must move once more, so that the
    precedences ``edges`` can be kept.

    An object moved once has one move for both its first and last; one moved twice has a first
    move before its last. A cycle of precedences is contradictory; making ``v`` move twice
    breaks it only where the cycle enters ``v``'s last move and leaves from its first (a
    *breakable* object). Greedily: find a shortest cycle with a breakable object, count one,
    let every object moved once on it move twice, repeat. The count is a lower bound: the
    optimal set of extra moves must hold a breakable object of each cycle found that is not
    among those split before it (splitting more objects never adds a cycle), and these are
    distinct.
    """
    split = twice
    count = 0
    while True:
        cyc = _breakable_cycle(edges, must & ~split, split, n)
        if cyc is None:
            return count
        count += 1
        split |= cyc


def _breakable_cycle(edges, single: int, split: int, n: int) -> int | None:
    """The once-moved objects (bitmask) of a shortest cycle through a breakable object."""
    def node(x: int, kind: int) -> int:
        return x + n if kind == L and split >> x & 1 else x

    succ: dict[int, int] = {}
    out_first: dict[int, int] = {}
    in_last: dict[int, int] = {}
    for u, ku, v, kv in edges:
        a, b = node(u, ku), node(v, kv)
        succ[a] = succ.get(a, 0) | 1 << b
        if single >> u & 1 and ku == F:
            out_first[u] = out_first.get(u, 0) | 1 << b
        if single >> v & 1 and kv == L:
            in_last[v] = in_last.get(v, 0) | 1 << a
    for x in bits(split & must_of(edges)):
        succ[x] = succ.get(x, 0) | 1 << (x + n)  # a first move before the last
    best: list[int] | None = None
    for s in bits(single):
        start, goal = out_first.get(s, 0) & ~(1 << s), in_last.get(s, 0)
        if not start or not goal:
            continue
        path = _path(succ, start, goal, 1 << s, best)
        if path is not None:
            best = path + [s]
            if len(best) <= 2:
                break
    if best is None:
        return None
    out = 0
    for x in best:
        x = x - n if x >= n else x
        if single >> x & 1:
            out |= 1 << x
    return out


def must_of(edges) -> int:
    """Bitmask of the objects the edges mention."""
    out = 0
    for u, _ku, v, _kv in edges:
        out |= 1 << u | 1 << v
    return out


def _path(succ: dict[int, int], start: int, goal: int, avoid: int,
          shorter_than: list[int] | None) -> list[int] | None:
    """Nodes of a shortest path from a node of ``start`` to a node of ``goal`` (breadth
    first, never through ``avoid``); ``None`` when there is none shorter than
    ``shorter_than``."""
    limit = len(shorter_than) - 1 if shorter_than is not None else 1 << 30
    parent = {x: -1 for x in bits(start)}
    frontier = list(parent)
    depth = 1
    while frontier and depth < limit:
        for x in frontier:
            if goal >> x & 1:
                out = [x]
                while parent[out[-1]] != -1:
                    out.append(parent[out[-1]])
                return out
        nxt = []
        for x in frontier:
            for y in bits(succ.get(x, 0) & ~avoid):
                if y not in parent:
                    parent[y] = x
                    nxt.append(y)
        frontier = nxt
        depth += 1
    return None
