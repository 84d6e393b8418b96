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
3. **deadlocks** among the others: a first or last move of ``u`` must come before a first
   or last move of ``v`` when ``u`` lies on ``v``, on ``v``'s destination, or is that
   destination (:func:`deadlocks`); a cycle of such precedences cannot be served by moving
   each object once, so some object on it moves twice. A greedy sequence of cycles, each
   needing an extra move of an object no earlier cycle used, adds one action per cycle.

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
    must: int = 0  # bitmask: M, the objects that must move
    twice: int = 0  # bitmask: the objects counted as moving twice (deadlock breakers included)


def must_move_bound(world: World, state: State, an: Analysis, literals: Sequence[Literal],
                    fallback_mask, *, with_deadlocks: bool = True,
                    effort: int | None = None) -> MoveCount | None:
    """Fewest actions that make every literal hold (``None``: never).

    ``with_deadlocks=False`` leaves out the deadlock count (the part whose cost grows fastest
    with the scene): a weaker bound, linear in the objects, for greedy search on large scenes.
    ``effort``: the cycle searches the exact deadlock count may spend (default
    :data:`BREAKER_NODES`); more proves more where deadlocks are many (the search's root).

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
        return MoveCount(0, 0, dest, 0)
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
    # the greedy count depends on which cycles are shortest: with every object above (short
    # cycles) or only the direct contacts (the same cycles, through more objects); both are
    # lower bounds, so the larger is one too
    cycles = breakers = 0
    if with_deadlocks:
        cycles, breakers = _deadlock_count(up, adj, layers, level, must, twice, dest, ambiguous,
                                           supports, n,
                                           BREAKER_NODES if effort is None else effort)
    count = must.bit_count() + twice.bit_count() + cycles
    used = helpful = must
    others.sort(key=int.bit_count)
    for m in others:
        helpful |= m
        if not m & used:
            used |= m
            count += 1
    return MoveCount(max(1, count), helpful, dest, must, twice | breakers)


def _deadlock_count(up, adj, layers, level, must, twice, dest, ambiguous, supports,
                    n, effort: int) -> tuple[int, int]:
    """The fewest breakers (:func:`deadlock_breakers`) of the precedence graph, with the
    objects it made move twice.

    The graph has two forms - through everything above an object, or through direct contacts
    only: the same cycles, the second through fewer edges, so the same fewest breakers. The
    exact search runs on the first: its cycles are shorter, with fewer breakable objects each,
    so it branches less and proves more within its budget (on random 30-block problems it
    reaches the optimum's count where the second form's search runs out). The greedy count of
    the second form, a lower bound too, is where it starts."""
    tops = [adj[i] & layers[level[i] + 1] if level[i] >= 0 else 0 for i in range(n)]
    start = deadlock_breakers(_precedences(tops, must, dest, ambiguous, supports), must, twice,
                              n, exact=False)[0]
    if not start:
        return 0, 0  # no cycle in one form: none in the other
    return deadlock_breakers(_precedences(up, must, dest, ambiguous, supports), must, twice, n,
                             at_least=start, effort=effort)


F, L = 0, 1  # an object's first and last move
CYCLE_TRIES = 32  # cycles compared before the best of them is counted


def _precedences(over: list[int], must: int, dest: dict[int, int], ambiguous: int,
                 supports: int) -> list[tuple[int, int, int, int]]:
    """The order the moves must keep: edges ``(u, kind, v, kind)`` meaning "that move of ``u``
    comes before that move of ``v``", where the kind is :data:`F` (first) or :data:`L` (last):

    * ``u`` above ``v`` (in ``over[v]``): ``u``'s first move before ``v``'s first (``v``
      cannot move with ``u`` on it);
    * ``u`` above ``v``'s destination ``d``: ``u``'s first move before ``v``'s last (``d``
      must be clear when ``v`` lands);
    * ``d`` itself must move: ``d``'s last move before ``v``'s last (nothing moves with ``v``
      on it).

    ``over`` may hold everything above an object or only what rests on it directly: an
    object higher up reaches the same moves through the first moves of those between (which
    must move too), so both graphs have the same cycles, of different lengths.
    """
    edges = []
    for v in bits(must):
        for u in bits(over[v] & must):
            edges.append((u, F, v, F))
        d = dest.get(v)
        if d is None or ambiguous >> v & 1 or supports >> d & 1:
            continue
        for u in bits(over[d] & must):
            edges.append((u, F, v, L))
        if must >> d & 1:
            edges.append((d, L, v, L))
    return edges


def deadlock_breakers(edges: Sequence[tuple[int, int, int, int]], must: int, twice: int,
                      n: int, *, at_least: int = 0, exact: bool = True,
                      effort: int | None = None) -> tuple[int, int]:
    """``(count, breakers)``: a lower bound on how many objects moved once so far must move once more, so that the
    precedences ``edges`` can be kept.

    An object moved once has one move for both its first and last; one moved twice has a first
    move before its last. A cycle of precedences is contradictory; making ``v`` move twice
    breaks it only where the cycle enters ``v``'s last move and leaves from its first (a
    *breakable* object). Greedily: find a cycle with as few breakable objects as possible (one:
    that object's extra move is forced), count one, let every breakable object on it move
    twice, repeat. The count is a lower bound: the
    optimal set of extra moves must hold a breakable object of each cycle found that is not
    among those split before it (splitting more objects never adds a cycle), and these are
    distinct, since each is split as the cycle is counted. ``breakers`` (a bitmask) are the
    objects split on the way: moving one of them aside is where a plan starts to pay for the
    deadlocks (the planner tries such steps first; they never change the bound).

    ``exact`` then raises the greedy count towards the fewest breakers
    (:func:`_fewest_breakers`), from ``at_least`` where that is a known lower bound on the
    whole count (another form of the same graph counted it).
    """
    effort = BREAKER_NODES if effort is None else effort
    key = (tuple(edges), must, twice, n, at_least, exact, effort)
    hit = _DEADLOCKS.get(key)
    if hit is not None:
        return hit
    count = breakers = 0
    # a cycle lies within one strongly connected component and splitting an object outside
    # it leaves it a cycle, so the fewest breakers of the whole are the sum over components
    parts = _parts(edges, twice, n)
    for part in parts:
        moves = _Moves(part, n)
        split = twice
        low = 0
        while True:
            cyc = _breakable_cycle(moves, must & ~split, split, n)
            if cyc is None:
                break
            low += 1
            split |= cyc
        found = split & ~twice
        if low and exact:
            # a bound on the whole is one on its only component
            low, found = _fewest_breakers(moves, must, twice, n,
                                          max(low, at_least) if len(parts) == 1 else low, found,
                                          effort)
        count += low
        breakers |= found
    count = max(count, at_least)
    if len(_DEADLOCKS) > 100_000:
        _DEADLOCKS.clear()
    out = _DEADLOCKS[key] = (count, breakers)
    return out


def _parts(edges, split: int, n: int) -> list[list[tuple[int, int, int, int]]]:
    """The precedences inside each strongly connected component of the move graph (objects
    in ``split`` already move twice); edges on no cycle are left out."""
    comp = _components(_Moves(edges, n).graph(0, split)[0])
    groups: dict[int, list[tuple[int, int, int, int]]] = {}
    for edge in edges:
        u, ku, v, kv = edge
        c = comp.get(u + n if ku and split >> u & 1 else u)
        if c is not None and c >> (v + n if kv and split >> v & 1 else v) & 1:
            groups.setdefault(c, []).append(edge)
    return list(groups.values())


#: cycle searches :func:`_fewest_breakers` may spend on one precedence graph: none for the
#: states a search generates (their bound is pathmax'd from the root's, and a cheaper
#: evaluation of each pays more than a stronger one: random 50-block problems solved 5 of 10
#: within 10 s at 0, 4 at 64), many at the root (evaluated once, where a bound short by one
#: costs a whole f-layer)
BREAKER_NODES = 0
ROOT_BREAKER_NODES = 2000


def _fewest_breakers(moves: _Moves, must: int, twice: int, n: int, low: int,
                     breakers: int, effort: int) -> tuple[int, int]:
    """Raise the greedy count ``low`` towards the fewest objects whose second move breaks
    every cycle (a minimum feedback set over the breakable objects), within ``effort`` cycle
    searches.

    Branching: some object of any remaining cycle's breakable set must be among them
    (splitting more never adds a cycle), so "no set of ``k``" is proven by trying each
    breakable object of one cycle with ``k - 1`` left. The greedy count is a proven lower
    bound, so the search starts there; each ``k`` refuted raises it by one, and the budget
    running out leaves the last proven value. Returns ``(bound, breakers)``: the set found
    where one of the bound's size was found, else the greedy one."""
    left = [effort]

    def exists(split: int, k: int) -> int | None:
        """A set of at most ``k`` more objects (bitmask, ``split`` included), 0 when none
        exists; ``None`` when the budget ran out first. The greedy count of what is left is
        a lower bound too, so a branch it puts above ``k`` is refuted without branching."""
        first = 0
        rest = split
        greedy = 0
        while greedy <= k:
            if left[0] <= 0:
                return None
            left[0] -= 1
            cyc = _breakable_cycle(moves, must & ~rest, rest, n)
            if cyc is None:
                break
            if not greedy:
                first = cyc
            greedy += 1
            rest |= cyc
        if not greedy:
            return split
        if greedy > k:
            return 0
        for x in bits(first):
            found = exists(split | 1 << x, k - 1)
            if found != 0:
                return found  # a set, or the budget ran out
        return 0

    k = low
    while True:
        found = exists(twice, k)
        if found is None:
            return k, breakers  # k is proven (every smaller size was refuted)
        if found:
            return k, found & ~twice
        k += 1


#: deadlock_breakers() results by its arguments: sibling states whose moved object is not in
#: M have the same precedences, so their count is looked up, not recomputed
_DEADLOCKS: dict[tuple, tuple[int, int]] = {}


class _Moves:
    """A precedence graph compiled once for many cycle searches that differ only in which
    objects move twice: per object and pair of move kinds, the bitmask of the objects its
    edges lead to (and, for edges into a last move, come from). An object's first move is
    node ``x``; its last is ``x + n`` when it moves twice, else ``x`` too."""

    __slots__ = ("into_last", "n", "out")

    def __init__(self, edges, n: int) -> None:
        self.n = n
        # out[(ku, kv)][u]: objects v of edges (u, ku, v, kv)
        self.out: dict[tuple[int, int], dict[int, int]] = {}
        # into_last[ku][v]: objects u of edges (u, ku, v, L)
        self.into_last: tuple[dict[int, int], dict[int, int]] = ({}, {})
        for u, ku, v, kv in edges:
            row = self.out.setdefault((ku, kv), {})
            row[u] = row.get(u, 0) | 1 << v
            if kv:
                col = self.into_last[ku]
                col[v] = col.get(v, 0) | 1 << u

    def graph(self, single: int, split: int) -> tuple[dict[int, int], dict[int, int],
                                                      dict[int, int]]:
        """``(successors, out of first moves, into last moves)`` of every node, the last two
        for the objects of ``single`` only, with the objects of ``split`` moving twice (their
        first move before their last)."""
        n = self.n
        succ: dict[int, int] = {}
        out_first: dict[int, int] = {}
        for (ku, kv), row in self.out.items():
            for u, m in row.items():
                b = (m & ~split) | ((m & split) << n) if kv else m
                a = u + n if ku and split >> u & 1 else u
                succ[a] = succ.get(a, 0) | b
                if not ku and single >> u & 1:
                    out_first[u] = out_first.get(u, 0) | b
        in_last: dict[int, int] = {}
        from_first, from_last = self.into_last
        for v, m in from_first.items():
            if single >> v & 1:
                in_last[v] = m
        for v, m in from_last.items():
            if single >> v & 1:
                in_last[v] = in_last.get(v, 0) | (m & ~split) | ((m & split) << n)
        # a node ``x`` of a once-moved object is breakable on a cycle ``p -> x -> q`` when
        # some edge p -> x enters x's last move and some edge x -> q leaves from its first
        for x in bits(split):
            if x in succ or x + n in succ:
                succ[x] = succ.get(x, 0) | 1 << (x + n)  # a first move before the last
        return succ, out_first, in_last


def _breakable_cycle(moves: _Moves, single: int, split: int, n: int) -> int | None:
    """The once-moved objects (bitmask) of a shortest cycle through a breakable object."""
    succ, out_first, in_last = moves.graph(single, split)
    comp = _components(succ)

    def breakable(cycle: list[int]) -> int:
        out = 0
        k = len(cycle)
        for i, x in enumerate(cycle):  # the cycle backwards: cycle[i + 1] -> cycle[i]
            if x < n and single >> x & 1:
                prev, nxt = cycle[(i + 1) % k], cycle[i - 1]
                if in_last.get(x, 0) >> prev & 1 and out_first.get(x, 0) >> nxt & 1:
                    out |= 1 << x
        return out

    # prefer a cycle with one breakable object (its extra move is forced, none is wasted),
    # then fewer breakable objects, then a shorter cycle
    best: tuple[int, int, int] | None = None
    found = 0
    for s in bits(single):
        start, goal = out_first.get(s, 0) & ~(1 << s), in_last.get(s, 0)
        mine = comp.get(s, 0)
        if not start & mine or not goal & mine:
            continue  # no cycle through s: it lies in no strongly connected component
        path = _path(succ, start & mine, goal & mine, ~mine | 1 << s, None)
        if path is None:
            continue
        cycle = path + [s]
        mask = breakable(cycle)
        score = (mask.bit_count(), len(cycle), mask)
        if best is None or score < best:
            best = score
        found += 1
        if best[0] == 1 or found >= CYCLE_TRIES:
            break
    return None if best is None else best[2]


def _components(succ: dict[int, int]) -> dict[int, int]:
    """Node -> bitmask of its strongly connected component, for the nodes in components of
    more than one node (Tarjan's algorithm, iteratively, successors walked as bitmasks)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    stack: list[int] = []
    on_stack = 0
    out: dict[int, int] = {}
    counter = 0
    get = succ.get
    for root in succ:
        if root in index:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack |= 1 << root
        work = [[root, get(root, 0)]]
        while work:
            top = work[-1]
            v, rest = top
            descended = False
            while rest:
                bit = rest & -rest
                rest ^= bit
                u = bit.bit_length() - 1
                if u not in index:
                    top[1] = rest
                    index[u] = low[u] = counter
                    counter += 1
                    stack.append(u)
                    on_stack |= bit
                    work.append([u, get(u, 0)])
                    descended = True
                    break
                if on_stack & bit and index[u] < low[v]:
                    low[v] = index[u]
            if descended:
                continue
            work.pop()
            if work:
                p = work[-1][0]
                if low[v] < low[p]:
                    low[p] = low[v]
            if low[v] == index[v]:
                members = 0
                while True:
                    w = stack.pop()
                    on_stack &= ~(1 << w)
                    members |= 1 << w
                    if w == v:
                        break
                if members & (members - 1):
                    for w in bits(members):
                        out[w] = members
    return out


def _path(succ: dict[int, int], start: int, goal: int, avoid: int,
          shorter_than: list[int] | None) -> list[int] | None:
    """Nodes of a shortest path from a node of ``start`` to a node of ``goal``, goal end
    first (breadth first on bitmasks, never through ``avoid``); ``None`` when there is none
    shorter than ``shorter_than``. Ties go to the lowest node of each layer."""
    limit = len(shorter_than) - 1 if shorter_than is not None else 1 << 30
    layers = [start]
    seen = start | avoid
    frontier = start
    depth = 1
    get = succ.get
    while frontier and depth < limit:
        hit = frontier & goal
        if hit:
            node = (hit & -hit).bit_length() - 1
            out = [node]
            for layer in reversed(layers[:-1]):
                m = layer
                while m:
                    low = m & -m
                    p = low.bit_length() - 1
                    if get(p, 0) >> node & 1:
                        break
                    m ^= low
                node = p
                out.append(node)
            return out
        nxt = 0
        m = frontier
        while m:
            low = m & -m
            nxt |= get(low.bit_length() - 1, 0)
            m ^= low
        frontier = nxt & ~seen
        seen |= frontier
        layers.append(frontier)
        depth += 1
    return None
