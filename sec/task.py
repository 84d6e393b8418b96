"""The planning task built from ontology, scene and goal (thesis Sec. 3.2.6, Fig. 3.12).

It answers the search's questions (:mod:`secplan.sec.search`): is the target action
afforded in this state, which afforded structure-changing actions lead where, and how many
actions are still needed at least. All semantics come from :mod:`secplan.sec.engine`.

The heuristic (docs/planner.md) counts goal requirements that need distinct actions:

* a layer-1 relation of the target between two argument objects that is wrong now needs an
  action that changes a relation of one of them;
* an object on top of an argument role that must not be in structure 3 needs an action that
  moves that object (the argument itself cannot move while something is on it when no
  intermediate action allows structure 3 for a role whose relations it changes);
* an object beside a role that must not be in structure 2 needs an action moving either;
* a knowledge rule ``rests_on_kind`` needs an action moving the object or one of that kind.

Requirements with disjoint object sets need different actions unless one action changes the
relations of several present objects; the bound divides by that number ``p`` (computed from the
ontology: 2 for put_over, which moves main and hides secondary). With ``--search bfs`` the
heuristic is off, which is plain breadth-first order with exact tie-breaking.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from itertools import product

from secplan.sec.engine import (
    GROUND,
    RESTS_ON,
    Binding,
    Pivot,
    _effect,
    bits_tuple,
    compiled,
    pivot_of,
    successor,
    try_args,
)
from secplan.sec.ontology import Action, Ontology
from secplan.sec.state import S1, S2, S3, Analysis, State, World, bits, structure_bits

ALL_STRUCTURES = 7  # structure bits of 1, 2 and 3: no structure precondition


@dataclass(frozen=True)
class StepInfo:
    """What the search carries with a step, to report it afterwards."""

    action: Action
    binding: Binding | list  # by role name, or as the engine's list in compiled role order

    def roles(self) -> Binding:
        """The binding by role name."""
        if isinstance(self.binding, dict):
            return self.binding
        return dict(zip(compiled(self.action).roles, self.binding))


def step_key(action: Action, args: Mapping[str, int]) -> tuple:
    """Tie-break key: (main id, action number, other argument ids in role order)."""
    return (args["main"], action.number) + tuple(args[r] for r in action.args[1:])


def _pivot_roles(action: Action) -> set[str] | None:
    """Roles such that every relation the action changes involves one of them (None: no
    finite set of single objects does)."""
    changing = [r for r in action.rows
                if not r.involves_hand and r.first != r.last and r.first != "A"]
    hidden = {r.a for r in changing if r.last == "A"}
    single = {role for role, b in action.roles.items() if b.is_arg or b.kind in ("ground", "new")}
    cover = set(hidden)
    for row in changing:
        if row.a in cover or row.b in cover:
            continue
        pick = row.a if row.a in single else (row.b if row.b in single else None)
        if pick is None:
            return None  # only set-valued roles cover this row: no finite bound
        cover.add(pick)
    if not cover <= single:
        return None
    return cover


class PlanningTask:
    """Search task: states are :class:`State`; steps are afforded intermediate actions."""

    def __init__(self, ontology: Ontology, world: World, initial: State, target: Action,
                 target_args: Mapping[str, int], knowledge=None) -> None:
        self.ontology = ontology
        self.world = world
        self.initial = initial
        self.target = target
        self.target_args = dict(target_args)
        self.knowledge = knowledge
        self.actions = [a for a in ontology.intermediate()]
        self._plan_actions = []
        self.c_break = _break_cost(self.actions)
        self.c_any = min([_min_changes(a) for a in self.actions] or [0])
        # can a non-lifting intermediate action make main touch a support? If not, an object
        # resting on an object that stands on a support can only be cleared by lifting it
        self.grounds_without_lift = any(
            not _lift_rows(a) and any(
                "main" in (r.a, r.b) and r.last == "T"
                and a.roles.get(r.b if r.a == "main" else r.a) is not None
                and a.roles[r.b if r.a == "main" else r.a].kind in ("arg_or_support", "ground")
                for r in a.rows if not r.involves_hand)
            for a in self.actions)
        self.target_min_changes = _min_changes(target)
        for a in self.actions:
            others = []
            for role in a.args[1:]:
                allowed = structure_bits(a.structure_pre[role]) if role in a.structure_pre else ALL_STRUCTURES
                others.append((role, allowed, a.roles[role].kind == "arg_or_support"))
            main_mask = structure_bits(a.structure_pre["main"]) if "main" in a.structure_pre else ALL_STRUCTURES
            self._plan_actions.append((a, compiled(a), main_mask, others))
        self._cache: dict[State, Analysis] = {}
        self._goal_cache: dict[State, tuple | None] = {}
        self._target_c = compiled(target)
        self._target_argv = tuple(self.target_args[r] for r in target.args)
        covers = [_pivot_roles(a) for a in self.actions]
        self.pivots = None if any(c is None for c in covers) else max([1, *map(len, covers)])
        # can an object with something on top have its relations changed by an intermediate
        # action? (then a blocker's own action is not the only way to clear it)
        self.stacked_can_move = self.pivots is None or any(
            3 in a.structure_pre.get(role, {1, 2, 3})
            for a, cover in zip(self.actions, covers) for role in cover
        )
        self.target_key = step_key(target, self.target_args)
        self._compile_steps()

    # -- helpers -----------------------------------------------------------------------------
    def _compile_steps(self) -> None:
        """Per-task precomputation for :meth:`steps`: the :class:`~secplan.sec.engine.Pivot` of
        every intermediate action that has the pivot-main property (``None`` for the others,
        which take the general path), and which of them knowledge rules constrain."""
        self._pivots: list[Pivot | None] = [pivot_of(a) for a in self.actions]
        by_action = self.knowledge.by_action if self.knowledge is not None else {}
        self._ruled = [a.id in by_action for a in self.actions]
        # actions that bind ``contents: main``: main must hold something, or binding fails
        self._needs_contents = [any(spec.kind == "contents" and spec.of == "main"
                                    for spec in a.roles.values()) for a in self.actions]
        # StepInfo per (action number, role masks): the same binding recurs in many states
        self._infos: dict[int, dict[tuple[int, ...], StepInfo]] = {a.number: {} for a in self.actions}

    def analysis(self, state: State) -> Analysis:
        """Levels and structures of ``state``, cached. A successor made by the fast path of
        :meth:`steps` is cached as ``(parent analysis, moved object, its level)`` and turned
        into an :class:`Analysis` only when asked for (most generated states never are)."""
        an = self._cache.get(state)
        if an is None:
            if len(self._cache) > 200_000:
                self._cache.clear()
            an = Analysis(state, self.world.supports)
            self._cache[state] = an
        elif an.__class__ is tuple:
            an = Analysis.moved(an[0], state, an[1], an[2])
            self._cache[state] = an
        return an

    # -- the search's questions --------------------------------------------------------------
    def goal_step(self, state: State) -> tuple[tuple, int, StepInfo] | None:
        if state in self._goal_cache:
            return self._goal_cache[state]
        out = try_args(self._target_c, self.world, state, self.analysis(state),
                       self._target_argv, self.knowledge)
        res = None if not out.ok else (self.target_key, out.changed, StepInfo(self.target, out.binding))
        if len(self._goal_cache) > 200_000:
            self._goal_cache.clear()
        self._goal_cache[state] = res
        return res

    def successors(self, state: State) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """The search's successors: the afforded intermediate steps (see :meth:`steps`)."""
        return self.steps(state)

    def steps(self, state: State) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """Every afforded intermediate action in ``state``: ``(key, changed, next, info)``.

        Order: actions by number, main by index, then the other arguments by index in role
        order. Actions with a :class:`~secplan.sec.engine.Pivot` are expanded by the batched
        fast path (docs/engine-speed.md); it gives the same steps as
        :func:`~secplan.sec.engine.successor` (``tests/sec/test_successors.py``).
        """
        an = self.analysis(state)
        world = self.world
        supports = world.supports
        adj = state.adj
        n = len(adj)
        present = an.present
        movable = present & ~supports
        # structure bits of every object, as Analysis.structures (0 for supports and absent)
        level = an.level
        lay = an.layers + [0, 0]
        struct = [0] * n
        for i in bits(movable):
            lv = level[i]
            if lv > 0:
                nb = adj[i] & ~supports
                struct[i] = (S2 if nb & lay[lv] else 0) | (S3 if nb & lay[lv + 1] else 0) or S1
        # the fast path needs a grounded parent whose absent objects touch nothing
        fast_state = an.grounded() and not any(adj[i] for i in bits(state.absent))
        bad: dict[int, int] = {}  # structure mask -> objects whose structures it forbids

        def forbidden(m: int) -> int:
            f = bad.get(m)
            if f is None:
                f = bad[m] = sum(1 << i for i in range(n) if struct[i] & ~m)
            return f

        grounds: dict[int, int] = {}
        holding = 0
        for _hidden, holder in state.inside:
            holding |= 1 << holder
        for (action, comp, main_mask, others), pivot, ruled, needs_contents in zip(
                self._plan_actions, self._pivots, self._ruled, self._needs_contents):
            mains = list(bits((movable & holding if needs_contents else movable)
                              & ~forbidden(main_mask)))
            if not mains:
                continue
            pools = [list(bits((present if support_ok else movable) & ~forbidden(allowed)))
                     for _role, allowed, support_ok in others]
            if pivot is None or not fast_state:
                for main in mains:
                    yield from self._general(action, comp, state, an, main, pools)
                continue
            for _i, m in pivot.pre:
                forbidden(m)
            yield from self._pivot_steps(action, pivot, ruled, state, an, mains, pools, bad,
                                         grounds)

    def _general(self, action: Action, comp, state: State, an: Analysis, main: int,
                 pools: list[list[int]]) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """The steps with this main through :func:`~secplan.sec.engine.successor` (any
        action, any state)."""
        for combo in product(*pools) if pools else [()]:
            if main in combo or len(set(combo)) != len(combo):
                continue
            out = successor(comp, self.world, state, an, (main, *combo), self.knowledge)
            if out is None:
                continue
            new, changed, an2, b = out
            if new not in self._cache:
                self._cache[new] = an2
            yield (main, action.number) + combo, changed, new, StepInfo(action, b)

    def _pivot_steps(self, action: Action, p: Pivot, ruled: bool, state: State, an: Analysis,
                     mains: list[int], pools: list[list[int]], bad: dict[int, int],
                     grounds: dict[int, int]) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """The batched fast path for one pivot action (docs/engine-speed.md).

        Per main: the roles bound from main alone. Per combination: the other roles, layer 1
        and 2 on bitmasks, then main's new neighbour mask from the template rows. Nothing
        rests on main (checked; otherwise the general path), so removing main's contacts
        moves no other object's level; when main's new neighbours lie within three
        consecutive levels, only main's level changes, nothing floats, and main's structure
        follows from the parent's layers. Anything else falls back to the engine.
        """
        world = self.world
        supports = world.supports
        knowledge = self.knowledge if ruled else None
        adj = state.adj
        absent, inside, origin = state.absent, state.inside, state.origin
        level, layers = an.level, an.layers
        lay = layers + [0, 0, 0]  # layer(k) without bounds checks
        post = p.c.post
        number = action.number
        pm = p.main
        others = p.others
        cache = self._cache
        infos = self._infos[number]
        roles = p.c.roles
        derived_rest, checks, pre, guards = p.derived_rest, p.checks, p.pre, p.guards
        main_rows = p.main_rows
        touch_main = p.touch_main
        single = len(others) == 1
        o1 = others[0] if single else -1
        pool_mask = sum(1 << x for x in pools[0]) if single else 0
        for main in mains:
            mbit = 1 << main
            lv = level[main]
            am = adj[main]
            if lv < 0 or am & lay[lv + 1]:
                yield from self._general(action, p.c, state, an, main, pools)
                continue
            base = [0] * p.nroles
            base[pm] = mbit
            if not _derive(p.derived_main, base, adj, level, layers, an, grounds):
                continue
            taken_base = 0
            for t in base:
                taken_base |= t
            cleared = list(adj)  # main's contacts removed
            cleared[main] = 0
            for j in bits(am):
                cleared[j] ^= mbit
            if single:  # one other argument: layer-1 rows between the two as a mask
                cand = pool_mask & ~mbit
                for _ka, _kb, touch in p.arg_rows:
                    cand &= am if touch else ~am
                combos: Iterable[tuple[int, ...]] = [(x,) for x in bits(cand)]
            elif pools:
                combos = _combos(main, pools, adj, p.arg_rows)
            else:
                combos = [()]
            for combo in combos:
                masks = base.copy()
                if single:
                    x1 = combo[0]
                    masks[o1] = 1 << x1
                    if touch_main >= 0:  # the one role left: what else touches main
                        masks[touch_main] = am & ~(taken_base | 1 << x1)
                    elif derived_rest and not _derive(derived_rest, masks, adj, level, layers,
                                                      an, grounds):
                        continue
                else:
                    for ri, x in zip(others, combo):
                        masks[ri] = 1 << x
                    if derived_rest and not _derive(derived_rest, masks, adj, level, layers, an,
                                                    grounds):
                        continue
                ok = True
                if checks:
                    for ia, ib, touch in checks:
                        mb = masks[ib]
                        for x in bits(masks[ia]):
                            m = mb & ~(1 << x)
                            if (m & ~adj[x]) if touch else (m & adj[x]):
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        continue
                if pre:
                    for ri, m in pre:
                        if masks[ri] & bad[m]:
                            ok = False
                            break
                    if not ok:
                        continue
                if guards and any((masks[ia] | masks[ib]) & mbit for ia, ib in guards):
                    yield from self._general(action, p.c, state, an, main, [[x] for x in combo])
                    continue
                if knowledge is not None and knowledge.check(
                        action, world, state, an,
                        dict(zip(roles, map(bits_tuple, masks)))) is not None:
                    continue
                nb = am
                for ri, touch in main_rows:
                    if touch:
                        nb |= masks[ri] & ~mbit
                    else:
                        nb &= ~masks[ri] | mbit
                if not nb:
                    continue  # main would rest on nothing
                low = 0
                while not nb & layers[low]:
                    low += 1
                lst = cleared.copy()
                lst[main] = nb
                d = nb
                while d:
                    low_bit = d & -d
                    lst[low_bit.bit_length() - 1] |= mbit
                    d ^= low_bit
                new = State(tuple(lst), absent, inside, origin)
                if nb & ~(lay[low] | lay[low + 1] | lay[low + 2]):
                    # main bridges levels: others may move, the engine decides
                    denial, an2 = _effect(p.c, world, new, list(map(bits_tuple, masks)), False)
                    if denial is not None:
                        continue
                    pending: Analysis | tuple = an2
                else:
                    o = nb & ~supports
                    if ((S2 if o & lay[low + 1] else 0) | (S3 if o & lay[low + 2] else 0)
                            or S1) & ~post:
                        continue
                    pending = (an, main, low + 1)
                cache.setdefault(new, pending)
                mkey = tuple(masks)
                info = infos.get(mkey)
                if info is None:
                    info = infos[mkey] = StepInfo(action, list(map(bits_tuple, masks)))
                yield (main, number, *combo), (am ^ nb).bit_count(), new, info

    def heuristic(self, state: State) -> tuple[int, int]:
        """Lower bounds (actions, changed relations) still needed, the target included."""
        an = self.analysis(state)
        g = self.goal_step(state)
        if g is not None:
            return 1, g[1]
        if self.pivots is None:
            return 2, 0
        world = self.world
        target = self.target
        args = self.target_args
        if any(state.absent >> x & 1 for x in args.values()):
            return 2, 0
        # objects that must each be moved by an action of their own: everything stacked above
        # an argument that must not be in structure 3 (to move a blocker, what lies on it must
        # go first, recursively)
        closure = 0
        if not self.stacked_can_move:
            for role, allowed in target.structure_pre.items():
                x = args.get(role)
                if x is None or world.is_support(x) or structure_bits(allowed) & S3:
                    continue
                frontier = an.on_top(x)
                while frontier & ~closure:
                    closure |= frontier
                    nxt = 0
                    for o in bits(frontier):
                        nxt |= an.on_top(o)
                    frontier = nxt
        reqs: list[int] = []
        for row in target.rows:
            if row.involves_hand or row.first == "*" or row.first == "A":
                continue
            if row.a in args and row.b in args:
                x, y = args[row.a], args[row.b]
                touching = bool(state.adj[x] >> y & 1)
                if touching != (row.first == "T"):
                    reqs.append((1 << x) | (1 << y))
        for role, allowed in target.structure_pre.items():
            x = args.get(role)
            if x is None or world.is_support(x):
                continue
            mask = structure_bits(allowed)
            if not mask & S3 and self.stacked_can_move:
                for o in bits(an.on_top(x)):
                    reqs.append((1 << o) | (1 << x))
            if not mask & S2:
                for o in bits(an.beside(x) & ~world.supports):
                    reqs.append((1 << o) | (1 << x))
        if self.knowledge is not None:
            for rule in self.knowledge.by_action.get(target.id, ()):
                x = args.get(rule.role)
                if x is None or rule.condition != "rests_on_kind":
                    continue
                if not rule.holds(world, state, an, x):
                    m = 1 << x
                    for i in bits(an.present):
                        if world.kind(state, i) in rule.kinds:
                            m |= 1 << i
                    reqs.append(m)
        reqs.sort(key=lambda m: m.bit_count())
        used = closure
        k = 0
        for m in reqs:
            if not m & used:
                used |= m
                k += 1
        stacked = closure.bit_count()
        if self.pivots == 1:
            actions = stacked + k
            # clearing an object off one that stands on a support needs a lift; higher up, a
            # contact that lowers its level may do (push_together), which flips fewer relations
            changes = k * min(self.c_any, 1)
            for o in bits(closure):
                low = all(an.level[y] <= 1 for y in bits(an.rests_on(o)))
                changes += self.c_break if low and not self.grounds_without_lift else self.c_any
        else:
            actions = -(-(stacked + k) // self.pivots)
            changes = 0
        return 1 + max(1, actions), changes + self.target_min_changes


_NONEMPTY = ("arg", "arg_or_support", "ground", "new", "contents", "rests_on")


def _flips(row) -> bool:
    """A row whose first relation is fixed and whose last one flips touching."""
    return row.first in ("T", "N", "A") and (row.first == "T") != (row.last == "T")


def _min_changes(action: Action, skip_rows=()) -> int:
    """Touching relations ``action`` flips whenever it applies (a lower bound from its data).

    A row flips at least one pair when layer 1 fixes its first relation, the last one flips
    touching, and both roles always hold an object (a ``touching`` role may be empty, except
    main's when every other role is known not to touch main at the start: main rests on
    something, which then belongs to that role).
    """
    kind = {r: b.kind for r, b in action.roles.items()}
    kind["hand"] = "hand"
    apart = {r.b if r.a == "main" else r.a for r in action.rows
             if r.first == "N" and "main" in (r.a, r.b)}
    absent_roles = {r for r, k in kind.items() if k in ("new", "contents")}
    others = set(action.roles) - {"main"}
    count = 0
    for r in action.rows:
        if r.involves_hand or r in skip_rows or not _flips(r):
            continue
        if kind[r.a] in _NONEMPTY and kind[r.b] in _NONEMPTY:
            count += 1
        elif r.first == "T" and "main" in (r.a, r.b):
            other = r.b if r.a == "main" else r.a
            if kind[other] == "touching" and action.roles[other].of == "main" and \
                    all(q in apart or q in absent_roles or q == other for q in others):
                count += 1
    return count


def _lift_rows(action: Action) -> list:
    """Rows that can take main off what it rests on, and are not undone by a later row
    putting main back on its ``rests_on`` role."""
    rows = [r for r in action.rows if not r.involves_hand]
    out = []
    for k, r in enumerate(rows):
        if "main" not in (r.a, r.b) or r.last not in ("N", "A") or r.first not in ("T", "*"):
            continue
        restored = any(
            "main" in (q.a, q.b) and q.last == "T"
            and action.roles.get(q.b if q.a == "main" else q.a) is not None
            and action.roles[q.b if q.a == "main" else q.a].kind == "rests_on"
            for q in rows[k + 1:]
        )
        if not restored:
            out.append(r)
    return out


def _break_cost(actions: list[Action]) -> int:
    """Fewest touching relations an intermediate action flips when it takes main off an
    object main rests on: that contact itself plus the flips the action always makes."""
    costs = []
    for a in actions:
        lifts = _lift_rows(a)
        if lifts:
            costs.append(1 + _min_changes(a, skip_rows=lifts))
    return min(costs) if costs else 1


def _combos(main: int, pools: list[list[int]], adj: tuple[int, ...],
            arg_rows: tuple) -> Iterator[tuple[int, ...]]:
    """The other arguments' combinations in ``product`` order: distinct, without main, and
    passing the layer-1 rows between argument roles."""
    for combo in product(*pools):
        if main in combo or len(set(combo)) != len(combo):
            continue
        argv = (main, *combo)
        if all(bool(adj[argv[ka]] >> argv[kb] & 1) == touch for ka, kb, touch in arg_rows):
            yield combo


def _derive(derived: tuple, masks: list[int], adj: tuple[int, ...], level: list[int],
            layers: list[int], an: Analysis, grounds: dict[int, int]) -> bool:
    """Bind derived roles as bitmasks into ``masks`` (as :func:`~secplan.sec.engine.bind_list`
    does with tuples); ``False`` where a binding fails (``rests_on`` nothing, no ground)."""
    for ri, kind, of in derived:
        base = masks[of]
        if kind == RESTS_ON:
            m = 0
            for x in bits(base):
                lv = level[x]
                if lv > 0:
                    m |= adj[x] & layers[lv - 1]
            if not m:
                return False
        elif kind == GROUND:
            if not base:
                return False
            m = 0
            for x in bits(base):
                g = grounds.get(x)
                if g is None:
                    g = grounds[x] = an.ground(x)
                if g < 0:
                    return False
                m |= 1 << g
        else:  # touching: everything touching `of` that no other role holds
            taken = 0
            for t in masks:
                taken |= t
            m = 0
            for x in bits(base):
                m |= adj[x]
            m &= ~taken
        masks[ri] = m
    return True
