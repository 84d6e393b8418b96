"""The planning task built from ontology, scene and goal (thesis Sec. 3.2.6, Fig. 3.12).

It answers the search's questions (:mod:`secplan.sec.search`): which afforded actions lead
where from a state, has the plan ended, and how many actions are still needed at least. All
semantics come from :mod:`secplan.sec.engine`; the lower bounds from
:mod:`secplan.sec.heuristic`.

A goal is a sequence of *stages* (:mod:`secplan.sec.goal`): a target action, or a set of
relations. With one target-action stage (the thesis's case) states are plain :class:`State`
s; otherwise a state is ``(stage index, State)``. Either way the plan's end is a
:class:`Final` state, so the search only asks ``is_goal``.

* A target stage that applies in a state yields the target step; for the **last** stage it is
  then the only successor (any continuation is longer: a branch stops where the target first
  applies), for an earlier stage the intermediate steps stay available too (applying the
  target later may make the rest shorter).
* A relation stage is passed the moment its relations hold (passing at once never makes the
  rest longer: the same steps remain possible).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from itertools import product
from typing import Any, NamedTuple

from secplan.errors import InputError
from secplan.sec import kinds
from secplan.sec.engine import (
    GROUND,
    RESTS_ON,
    Binding,
    Denial,
    Pivot,
    bits_tuple,
    check_effect,
    compiled,
    pivot_of,
    successor,
    try_args,
)
from secplan.sec.goal import AnyGoal, Goal, RelationGoal, stages_of
from secplan.sec.heuristic import OntologyBound, OntologyFacts, min_changes, relation_bound
from secplan.sec.ontology import Action, Ontology
from secplan.sec.must_move import ROOT_BREAKER_NODES
from secplan.sec.state import S1, S2, S3, Analysis, State, World, bits, piece_name, structure_bits

ALL_STRUCTURES = 7  # structure bits of 1, 2 and 3: no structure precondition

#: the fast path's implementations of the kinds (:mod:`secplan.sec.kinds`). Its general route
#: runs the engine's code (registered there for both), with this table; its own
#: implementation is the ``arguments`` pools below. The prefilters of :meth:`PlanningTask.steps`
#: and the pivot route are specialisations of the registered implementations: a task built
#: while any entry is swapped (the sabotage check) runs the general route through the table.
_FAST = kinds.table("fastpath")


class _Arguments:
    """The fast path's ``arguments`` kind: which objects an argument role may take (present
    ones, supports only for ``arg_or_support`` roles; :meth:`pool`, as a mask) and the same
    check on a target step's arguments (called like the engine's). Distinct arguments: the
    combinations of :meth:`PlanningTask.steps`. ``removed``: the sabotage stand-in, which
    lets every object through."""

    def __init__(self, removed: bool = False) -> None:
        self.removed = removed

    def pool(self, present: int, movable: int, every: int, support_ok: bool) -> int:
        if self.removed:
            return every
        return present if support_ok else movable

    def __call__(self, c, world: World, state: State, args: Sequence[int],
                 explain: bool) -> Denial | None:
        if self.removed:
            return None
        every = (1 << len(state.adj)) - 1
        present = every & ~state.absent
        for k, x in enumerate(args):
            allowed = self.pool(present, present & ~world.supports, every, c.support_ok[k])
            if not allowed >> x & 1 or x in args[:k]:
                return Denial("binding", f"argument {c.action.args[k]} cannot take object {x}")
        return None


kinds.implement("fastpath", "arguments", removed=_Arguments(removed=True))(_Arguments())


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


class Final(NamedTuple):
    """The scene after the plan's last step: the search's goal."""

    state: State


def step_key(action: Action, args: Mapping[str, int]) -> tuple:
    """Tie-break key: (main id, action number, other argument ids in role order)."""
    return (args["main"], action.number) + tuple(args[r] for r in action.args[1:])


class TargetStage:
    """A target action with its argument objects (indices): does it apply, what it leaves."""

    def __init__(self, facts: OntologyFacts, world: World, action: Action,
                 args: Mapping[str, int], knowledge=None) -> None:
        self.action = action
        self.args = dict(args)
        self.world = world
        self.knowledge = knowledge
        self.compiled = compiled(action)
        self.argv = tuple(self.args[r] for r in action.args)
        self.key = step_key(action, self.args)
        self.bound = OntologyBound(facts, world, action, self.args, knowledge)
        self.min_changes = min_changes(action)
        self._cache: dict[State, tuple | None] = {}

    def step(self, state: State, an: Analysis) -> tuple[tuple, int, StepInfo, State] | None:
        """``(key, changed, info, state after)`` when the target applies in ``state``."""
        cache = self._cache
        if state in cache:
            return cache[state]
        n = len(state.adj)
        res = None
        if all(x < n for x in self.argv):
            out = try_args(self.compiled, self.world, state, an, self.argv, self.knowledge,
                           table=_FAST)
            if out.ok:
                res = (self.key, out.changed, StepInfo(self.action, out.binding), out.state)
        if len(cache) > 200_000:
            cache.clear()
        cache[state] = res
        return res


class RelationStage:
    """Relations the scene must hold: ``(name, object indices, positive)`` literals."""

    def __init__(self, literals: Sequence[tuple[str, tuple[int, ...], bool]]) -> None:
        self.literals = tuple(literals)
        self._last_fail = 0  # index of the literal that failed the last all_hold

    @staticmethod
    def literal_holds(name: str, objs: tuple[int, ...], state: State, an: Analysis,
                      supports: int) -> bool:
        n = len(state.adj)
        x = objs[0]
        if name == "absent":
            return x >= n or bool(state.absent >> x & 1)
        y = objs[1]
        if x >= n or y >= n:
            return False
        if name == "inside":
            return (x, y) in state.inside
        if state.absent >> x & 1 or state.absent >> y & 1:
            return False
        if name == "touching":
            return bool(state.adj[x] >> y & 1)
        if name == "on":
            return bool(an.rests_on(x) >> y & 1)
        # beside: touching at the same level, neither a support
        return not (supports >> x & 1 or supports >> y & 1) and bool(an.beside(x) >> y & 1)

    def all_hold(self, state: State, an: Analysis, supports: int) -> bool:
        """Do all literals hold in ``state``? It stops at the first that does not, trying
        first the one that failed last time: the states asked about in a row are mostly
        siblings, which fail on the same literal."""
        holds = self.literal_holds
        lits = self.literals
        k = self._last_fail
        name, objs, positive = lits[k]
        if holds(name, objs, state, an, supports) != positive:
            return False
        for i, (name, objs, positive) in enumerate(lits):
            if i != k and holds(name, objs, state, an, supports) != positive:
                self._last_fail = i
                return False
        return True

    def truths(self, state: State, an: Analysis,
               supports: int) -> list[tuple[str, tuple[int, ...], bool, bool]]:
        """Every literal with whether it holds in ``state``: ``(name, objects, positive,
        holds)``."""
        return [(name, objs, positive, self.literal_holds(name, objs, state, an, supports))
                for name, objs, positive in self.literals]


def resolve_stages(goal: AnyGoal, world: World, initial: State, facts: OntologyFacts,
                   knowledge=None) -> list[TargetStage | RelationStage]:
    """Turn a goal's object names into indices, naming the pieces each target will make as
    the engine names them (``<parent>_piece<k>``, indices appended in order)."""
    names = world.all_names(initial)
    index = {name: i for i, name in enumerate(names)}
    name_of = dict(enumerate(names))
    count: dict[int, int] = {}
    for parent in initial.origin:
        count[parent] = count.get(parent, 0) + 1
    n = len(initial.adj)

    def idx(name: str, where: str) -> int:
        if name not in index:
            raise InputError(f"goal: {where} names {name!r}, which is neither in the scene nor "
                             "made by an earlier stage")
        return index[name]

    out: list[TargetStage | RelationStage] = []
    for stage in stages_of(goal):
        if isinstance(stage, RelationGoal):
            out.append(RelationStage([(r.name, tuple(idx(a, str(r)) for a in r.args), r.positive)
                                      for r in stage.relations]))
            continue
        assert isinstance(stage, Goal)
        args = {role: idx(obj, str(stage)) for role, obj in stage.args.items()}
        out.append(TargetStage(facts, world, stage.action, args, knowledge))
        c = compiled(stage.action)
        for _i, kind, of in c.derived:
            if kind != "new":
                continue
            parent = args.get(c.roles[of])
            if parent is None:
                continue
            count[parent] = count.get(parent, 0) + 1
            base = name_of[parent]
            name_of[n] = piece_name(base, count[parent])
            index[name_of[n]] = n
            n += 1
    return out


class PlanningTask:
    """Search task: afforded intermediate actions, and the goal's stages."""

    def __init__(self, ontology: Ontology, world: World, initial: State, goal: AnyGoal,
                 knowledge=None) -> None:
        self.ontology = ontology
        self.world = world
        self.knowledge = knowledge
        self.actions = [a for a in ontology.intermediate()]
        self._plan_actions = []
        for a in self.actions:
            others = []
            for role in a.args[1:]:
                allowed = structure_bits(a.structure_pre[role]) if role in a.structure_pre else ALL_STRUCTURES
                others.append((role, allowed, a.roles[role].kind == "arg_or_support"))
            main_mask = structure_bits(a.structure_pre["main"]) if "main" in a.structure_pre else ALL_STRUCTURES
            self._plan_actions.append((a, compiled(a), main_mask, others))
        self._cache: dict[State, Analysis] = {}
        self._helpful: dict[State, int] = {}  # state -> objects the relational bound moves
        self.facts = OntologyFacts.of(self.actions)
        self.stages = resolve_stages(goal, world, initial, self.facts, knowledge)
        self.single = len(self.stages) == 1 and isinstance(self.stages[0], TargetStage)
        self.all_targets = all(isinstance(st, TargetStage) for st in self.stages)
        # what every stage after stage k still costs at least: (actions, changes)
        self._later: list[tuple[int, int]] = [(0, 0)] * len(self.stages)
        acc = (0, 0)
        for k in range(len(self.stages) - 1, -1, -1):
            self._later[k] = acc
            st = self.stages[k]
            if isinstance(st, TargetStage):
                acc = (acc[0] + 1, acc[1] + st.min_changes)
        self._compile_steps()
        self.initial: Any = initial if self.single else self._enter(0, initial)

    # -- helpers -----------------------------------------------------------------------------
    def _compile_steps(self) -> None:
        """Per-task precomputation for :meth:`steps`: the :class:`~secplan.sec.engine.Pivot` of
        every intermediate action that has the pivot-main property (``None`` for the others,
        which take the general path), and which of them knowledge rules constrain."""
        self._plain = not all(kinds.REGISTRY.is_default("fastpath", k) for k in kinds.KIND_NAMES)
        self._pivots: list[Pivot | None] = [None if self._plain else pivot_of(a)
                                            for a in self.actions]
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

    def _enter(self, k: int, state: State) -> Any:
        """The search state for reaching stage ``k`` in ``state``: relation stages that hold
        are passed at once; past the last stage the plan has ended."""
        stages = self.stages
        while k < len(stages) and isinstance(stages[k], RelationStage) and \
                stages[k].all_hold(state, self.analysis(state), self.world.supports):
            k += 1
        return Final(state) if k == len(stages) else (k, state)

    @property
    def target(self) -> Action | None:
        """The last stage's target action (None for a relational goal)."""
        last = self.stages[-1]
        return last.action if isinstance(last, TargetStage) else None

    # -- the search's questions --------------------------------------------------------------
    def is_goal(self, state: Any) -> bool:
        return type(state) is Final

    def successors(self, state: Any) -> Iterator[tuple[tuple, int, Any, StepInfo]]:
        """Target steps where a target stage applies, and the afforded intermediate steps."""
        if type(state) is Final:
            return
        if self.single:
            g = self.stages[0].step(state, self.analysis(state))
            if g is not None:
                yield g[0], g[1], Final(g[3]), g[2]
                return
            yield from self.steps(state)
            return
        k, inner = state
        stage = self.stages[k]
        if isinstance(stage, TargetStage):
            g = stage.step(inner, self.analysis(inner))
            if g is not None:
                yield g[0], g[1], self._enter(k + 1, g[3]), g[2]
                if k == len(self.stages) - 1:
                    return
        yield from self._entering(k, self.steps(inner))

    def preferred_successors(self, state: Any,
                             tier: int = 0) -> tuple[Iterator, int, int] | None:
        """The helpful part of :meth:`successors` in a relation stage, from ``tier`` on:
        ``(steps, next tier, the least preference rank (:meth:`preference`) of the steps
        after these)``, or ``None`` when what is left is the rest of the steps (and
        elsewhere, or before the stage's bound was computed for ``state``). Partial expansion
        in :func:`~secplan.sec.search.best_first` generates tier after tier and the rest only if
        the search comes back; on a large table each tier is a fraction of all steps.

        * tier 0: objects that must move onto their goal destination, where that stays put
          (Blocksworld: a block to its final place, always part of some optimal plan);
        * tier 1: objects that must move, onto supports (clear before you stack).
        """
        if tier > 1 or type(state) is Final or self.single:
            return None
        k, inner = state
        hit = self._helpful.get(inner)
        if hit is None or not isinstance(self.stages[k], RelationStage):
            return None
        _mask, dest, must, _twice = hit
        if not must:
            return None
        home = mains = 0
        for v, d in dest.items():
            if must >> v & 1 and not must >> d & 1:
                home |= 1 << d
                mains |= 1 << v
        if tier == 0 and mains:
            first = [step for step in self.steps(inner, mains, home)
                     if len(step[0]) > 2 and dest.get(step[0][0]) == step[0][2]]
            if first:  # an empty tier would cost the search a visit for nothing
                return self._entering(k, iter(first)), 1, 1
        return self._entering(k, self.steps(inner, must, self.world.supports)), 2, 3

    def _entering(self, k: int, steps: Iterator) -> Iterator[tuple[tuple, int, Any, StepInfo]]:
        """``steps`` of a scene state as steps of the search state in stage ``k``."""
        for key, changed, nxt, info in steps:
            yield key, changed, self._enter(k, nxt), info

    def steps(self, state: State, mains_in: int = -1,
              others_in: int = -1) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """Every afforded intermediate action in ``state``: ``(key, changed, next, info)``.

        Order: actions by number, main by index, then the other arguments by index in role
        order. ``mains_in`` / ``others_in`` (bitmasks) keep only steps whose main / other
        arguments lie in them. Actions with a :class:`~secplan.sec.engine.Pivot` are expanded by the batched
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

        if self._plain:
            yield from self._plain_steps(state, an, mains_in, others_in)
            return
        grounds: dict[int, int] = {}
        holding = 0
        for _hidden, holder in state.inside:
            holding |= 1 << holder
        for (action, comp, main_mask, others), pivot, ruled, needs_contents in zip(
                self._plan_actions, self._pivots, self._ruled, self._needs_contents):
            mains = list(bits((movable & holding if needs_contents else movable) & mains_in
                              & ~forbidden(main_mask)))
            if not mains:
                continue
            pools = [list(bits((present if support_ok else movable) & ~forbidden(allowed)
                               & others_in))
                     for _role, allowed, support_ok in others]
            if pivot is None or not fast_state:
                for main in mains:
                    yield from self._general(action, comp, state, an, main, pools)
                continue
            for _i, m in pivot.pre:
                forbidden(m)
            yield from self._pivot_steps(action, pivot, ruled, state, an, mains, pools, bad,
                                         grounds)

    def _plain_steps(self, state: State, an: Analysis, mains_in: int,
                     others_in: int) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """:meth:`steps` without specialisations: argument pools from the table's
        ``arguments``, every check through the table (a swapped implementation)."""
        every = (1 << len(state.adj)) - 1
        present = every & ~state.absent
        movable = present & ~self.world.supports
        pool = _FAST["arguments"].pool
        for action, comp, _mask, others in self._plan_actions:
            mains = list(bits(pool(present, movable, every, comp.support_ok[0]) & mains_in))
            pools = [list(bits(pool(present, movable, every, ok) & others_in))
                     for _role, _allowed, ok in others]
            for main in mains:
                yield from self._general(action, comp, state, an, main, pools, fast=False)

    def _general(self, action: Action, comp, state: State, an: Analysis, main: int,
                 pools: list[list[int]],
                 fast: bool = True) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """The steps with this main through :func:`~secplan.sec.engine.successor` (any
        action, any state)."""
        for combo in product(*pools) if pools else [()]:
            if main in combo or len(set(combo)) != len(combo):
                continue
            out = successor(comp, self.world, state, an, (main, *combo), self.knowledge,
                            _FAST, fast)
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
        same = p.c.same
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
                if same and not _same_support(same, masks, adj, level, layers):
                    continue
                if guards and any((masks[ia] | masks[ib]) & mbit for ia, ib in guards):
                    yield from self._general(action, p.c, state, an, main, [[x] for x in combo])
                    continue
                if knowledge is not None and knowledge.check(
                        action, world, state, an,
                        dict(zip(roles, map(bits_tuple, masks))), _FAST) is not None:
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
                    denial, an2 = check_effect(p.c, world, new, list(map(bits_tuple, masks)), False,
                                               _FAST)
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

    def preference(self, state: Any):
        """Helpful actions: a function of a step key, lower for the steps to try first - 0 a
        step of an object the relational bound counts a move of
        (:func:`~secplan.sec.heuristic.relation_bound`) onto its goal destination when that
        need not move itself, 1 onto a support by an object the bound counts twice (it lies
        above its destination, or breaks a deadlock), 2 onto a support, 3 elsewhere, 4 a step
        of any other object;
        ``None`` where the bound named no objects (target stages). Only the order among
        equally good nodes depends on it ("move what is misplaced, clear before you
        stack")."""
        if type(state) is Final or self.single:
            return None
        hit = self._helpful.get(state[1])
        if hit is None:
            return None
        mask, dest, must, twice = hit
        supports = self.world.supports

        def rank(key: tuple) -> int:
            main = key[0]
            if not mask >> main & 1:
                return 4
            if len(key) > 2:
                other = key[2]
                if dest.get(main) == other and not must >> other & 1:
                    return 0
                if supports >> other & 1:
                    return 1 if twice >> main & 1 else 2
            return 3
        return rank

    def estimate(self, state: Any) -> tuple[int, int] | None:
        """A cheaper lower bound for greedy search on large scenes: :meth:`heuristic` without
        the relational bound's deadlock count (linear in the objects)."""
        return self.heuristic(state, cheap=True)

    def root_heuristic(self, state: Any) -> tuple[int, int] | None:
        """:meth:`heuristic` with the deadlock search's larger root budget
        (:data:`~secplan.sec.must_move.ROOT_BREAKER_NODES`): a search evaluates its root once,
        and a root bound short by one move costs it a whole f-layer."""
        return self.heuristic(state, effort=ROOT_BREAKER_NODES)

    def heuristic(self, state: Any, cheap: bool = False,
                  effort: int | None = None) -> tuple[int, int] | None:
        """Lower bounds (actions, changed relations) still needed, the last step included
        (:mod:`secplan.sec.heuristic`); ``None`` when the goal is out of reach. ``effort``:
        the deadlock search's budget (default :data:`~secplan.sec.must_move.BREAKER_NODES`)."""
        if type(state) is Final:
            return 0, 0
        if self.single:
            k, inner = 0, state
        else:
            k, inner = state
        stage = self.stages[k]
        an = self.analysis(inner)
        if isinstance(stage, TargetStage):
            g = stage.step(inner, an)
            h = (1, g[1]) if g is not None else stage.bound(inner, an)
        else:
            explain: dict = {}
            h = relation_bound(self.facts, self.world, inner, an,
                               stage.truths(inner, an, self.world.supports), explain, cheap,
                               effort)
            if "helpful" in explain:
                if len(self._helpful) > 4096:
                    self._helpful.clear()
                self._helpful[inner] = (explain["helpful"], explain.get("dest", {}),
                                        explain.get("must", 0), explain.get("twice", 0))
        if h is None:
            return None
        later = self._later[k]
        return h[0] + later[0], h[1] + later[1]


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


def _same_support(same: tuple, masks: list[int], adj: tuple[int, ...], level: list[int],
                  layers: list[int]) -> bool:
    """The ``same_support`` pairs on bitmasks, as :func:`secplan.sec.engine._same_support`:
    every object of one role and every other object of the other rest on a common object."""
    for ia, ib in same:
        for x in bits(masks[ia]):
            lx = level[x]
            rx = adj[x] & layers[lx - 1] if lx > 0 else 0
            for y in bits(masks[ib] & ~(1 << x)):
                ly = level[y]
                if not rx & (adj[y] & layers[ly - 1] if ly > 0 else 0):
                    return False
    return True


def _derive(derived: tuple, masks: list[int], adj: tuple[int, ...], level: list[int],
            layers: list[int], an: Analysis, grounds: dict[int, int]) -> bool:
    """Bind derived roles as bitmasks into ``masks`` (as ``secplan.sec.engine._bind_list``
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
