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
   ``d`` now, when ``d`` must move or receive something else - ``v`` has to leave ``d`` and
   land on it again;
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

from secplan.sec.state import Analysis, State, World, bits

#: A goal literal with its truth in the state: ``(name, objects, positive, holds)``.
Literal = tuple[str, tuple[int, ...], bool, bool]


def above(an: Analysis, x: int) -> int:
    """Bitmask of everything resting on ``x``, directly or transitively."""
    out = 0
    frontier = an.on_top(x)
    while frontier:
        out |= frontier
        nxt = 0
        for o in bits(frontier):
            nxt |= an.on_top(o)
        frontier = nxt & ~out
    return out


def must_move_bound(world: World, state: State, an: Analysis, literals: Sequence[Literal],
                    fallback_mask) -> int | None:
    """Fewest actions that make every literal hold (``None``: never).

    ``fallback_mask(name, objs, positive)`` gives, for a literal this analysis does not cover,
    the objects one of which must be a main (or ``None`` for a dead end); see
    :func:`secplan.sec.heuristic.literal_mask`.
    """
    n = len(state.adj)
    supports = world.supports
    absent = state.absent
    hidden = {h for h, _ in state.inside}
    must = 0  # M
    receive = 0  # non-support objects some object must land on
    dest: dict[int, int] = {}  # v -> its goal destination (positive on(v, d))
    ambiguous = 0  # objects with two different on-destinations
    others: list[int] = []
    unmet = False

    def visible(i: int) -> bool:
        return i < n and not absent >> i & 1 and i not in hidden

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
            if an.rests_on(x) >> y & 1:
                must |= 1 << x
                continue
            if an.rests_on(y) >> x & 1:
                must |= 1 << y
                continue
        if holds == positive:
            continue
        m = fallback_mask(name, objs, positive)
        if m is None:
            return None
        others.append(m)
    if not unmet:
        return 0
    for y in bits(receive):
        must |= an.on_top(y)
    frontier = must
    while frontier:  # everything above a mover moves first
        nxt = 0
        for o in bits(frontier):
            nxt |= an.on_top(o)
        nxt &= ~must
        must |= nxt
        frontier = nxt
    twice = 0
    for v, d in dest.items():
        if ambiguous >> v & 1 or not must >> v & 1 or not an.rests_on(v) >> d & 1:
            continue
        if must >> d & 1 or (receive >> d & 1):
            twice |= 1 << v
    single = must & ~twice
    cycles = _disjoint_cycles(_precedences(an, single, dest, ambiguous, supports))
    count = must.bit_count() + twice.bit_count() + cycles
    used = must
    others.sort(key=int.bit_count)
    for m in others:
        if not m & used:
            used |= m
            count += 1
    return max(1, count)


def _precedences(an: Analysis, single: int, dest: dict[int, int], ambiguous: int,
                 supports: int) -> dict[int, int]:
    """``pred[v]``: the single movers whose move must come before ``v``'s one move."""
    pred: dict[int, int] = {}
    for v in bits(single):
        p = above(an, v) & single
        d = dest.get(v)
        if d is not None and not ambiguous >> v & 1 and not supports >> d & 1:
            p |= above(an, d) & single
            if single >> d & 1:
                p |= 1 << d
        if p:
            pred[v] = p
    return pred


def _disjoint_cycles(pred: dict[int, int]) -> int:
    """How many vertex-disjoint cycles a greedy packing finds in the graph ``u -> v`` for
    ``u`` in ``pred[v]`` (shortest cycle first, its vertices removed, repeated)."""
    alive = 0
    for v, p in pred.items():
        alive |= (1 << v) | p
    count = 0
    while True:
        best: list[int] | None = None
        for s in bits(alive):
            cyc = _shortest_cycle(pred, alive, s)
            if cyc is not None and (best is None or len(cyc) < len(best)):
                best = cyc
                if len(best) == 1:
                    break
        if best is None:
            return count
        count += 1
        for v in best:
            alive &= ~(1 << v)


def _shortest_cycle(pred: dict[int, int], alive: int, s: int) -> list[int] | None:
    """The vertices of a shortest cycle through ``s`` (following predecessor edges)."""
    parent = {s: -1}
    frontier = [s]
    while frontier:
        nxt = []
        for v in frontier:
            for u in bits(pred.get(v, 0) & alive):
                if u == s:
                    out = [v]
                    while parent[out[-1]] != -1:
                        out.append(parent[out[-1]])
                    return out
                if u not in parent:
                    parent[u] = v
                    nxt.append(u)
        frontier = nxt
    return None
