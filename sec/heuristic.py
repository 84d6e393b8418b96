"""Admissible lower bounds for the SEC planner, read off the ontology's data.

The search (:mod:`secplan.sec.search`) ranks plans by (actions, changed touching relations,
step keys). A heuristic here returns ``(actions, changes)`` still needed, the target step
included, such that for every completion of the plan from the state with ``a`` actions and
``c`` changes, ``(actions, changes) <= (a, c)`` lexicographically. That is weaker than two
separate lower bounds: ``changes`` only has to bound completions that use exactly ``actions``
actions (a completion with more actions is worse whatever its changes). docs/planner.md gives
the argument; in short:

*Facts checked on the YAML when the bound is built* (:class:`OntologyFacts`):

* **pivot** - every relation an intermediate action changes involves its ``main``
  (:func:`pivot_roles`); so an object's relations change only in actions whose main it is or
  whose main touches it afterwards.
* **no stacked main** - no intermediate action lets ``main`` have something on top of it
  (``structure_pre.main`` excludes 3).
* **lifts and drops** - an action *lifts* main when a row takes main off something it rests
  on and no later row puts it back (:func:`lift_rows`); it flips at least ``1 +`` the
  relations it always flips besides (``c_lift``). A non-lifting action can bring main lower
  only through a new contact with a role that must touch what main rests on at the start
  (then main drops by at most one level) - or the drop is unbounded and the bound falls back.

*Bounds from the state* (:class:`OntologyBound`):

* every object stacked (directly or transitively) on a target argument that may not be in
  structure 3 must be the main of its own action: a lift, or - only when it lies directly on
  the argument and the argument's own base can receive it - a drop;
* every other unmet requirement of the target (a layer-1 relation between two arguments, a
  neighbour beside an argument that may not be in structure 2, a ``rests_on_kind`` knowledge
  rule) needs an action moving one of a few objects; disjoint ones need different actions;
* the target flips at least the relations its template always flips;
* a target whose ``same_support`` pair names a support as argument never applies (a support
  rests on nothing).

With fewer facts (an overlay that breaks one) the bounds fall back to weaker, still admissible
ones; with none of the pivot fact, to ``(2, 0)`` for a state where the target does not apply.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from secplan.sec.must_move import must_move_bound
from secplan.sec.ontology import Action, Row
from secplan.sec.state import S2, S3, Analysis, State, World, bits, structure_bits

UNBOUNDED = 10**9  # a level drop the data cannot bound
_NONEMPTY = ("arg", "arg_or_support", "ground", "new", "contents", "rests_on")


def pivot_roles(action: Action) -> set[str] | None:
    """Roles such that every relation ``action`` changes involves one of them.

    ``None`` when no finite set of single-object roles covers the changed rows (a role bound
    to a set of objects, such as ``touching``, can change many objects' relations at once).
    """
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
            return None
        cover.add(pick)
    if not cover <= single:
        return None
    return cover


def _flips(row: Row) -> bool:
    """A row whose first relation is fixed and whose last one flips touching."""
    return row.first in ("T", "N", "A") and (row.first == "T") != (row.last == "T")


def min_changes(action: Action, skip_rows: Sequence[Row] = ()) -> int:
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


def _partner(row: Row) -> str | None:
    if row.involves_hand or "main" not in (row.a, row.b):
        return None
    return row.b if row.a == "main" else row.a


def new_contacts(action: Action) -> list[tuple[Row, str, Any]]:
    """``(row, role, binding)`` for every row that may give main a new contact with another
    role (it ends ``T`` and does not start ``T``); the binding is ``None`` for an unknown role."""
    out = []
    for row in action.rows:
        other = _partner(row)
        if other is None or other == "main" or row.last != "T" or row.first == "T":
            continue
        out.append((row, other, action.roles.get(other)))
    return out


def lift_rows(action: Action) -> list[Row]:
    """Rows that can take main off what it rests on and are not undone by a later row
    putting main back on its ``rests_on`` role."""
    rows = [r for r in action.rows if not r.involves_hand]
    out = []
    for k, r in enumerate(rows):
        if "main" not in (r.a, r.b) or r.last not in ("N", "A") or r.first not in ("T", "*"):
            continue
        restored = any(
            _partner(q) is not None and q.last == "T"
            and action.roles.get(_partner(q)) is not None
            and action.roles[_partner(q)].kind == "rests_on"
            for q in rows[k + 1:]
        )
        if not restored:
            out.append(r)
    return out


@dataclass(frozen=True)
class Drop:
    """A non-lifting action that may bring main lower through a new contact."""

    action: Action
    changes: int  # relations it always flips
    levels: int  # how many levels main can drop at most (UNBOUNDED: not bounded by the data)
    onto_support: bool  # may the new contact be with a support?


def drop_of(action: Action) -> Drop | None:
    """How far a non-lifting ``action`` can lower main (``None``: it lifts, or adds no contact).

    A new contact of main with role R lowers main only if R lies lower. When R must touch what
    main rests on at the start (a ``T`` row between R and main's ``rests_on`` role), R is at
    most two levels below main, so main drops one level at most; when R must rest on a common
    object with main (a ``same_support`` pair), R is on main's level and lowers it not at all.
    """
    if lift_rows(action):
        return None
    supports_of_main = {r for r, b in action.roles.items() if b.kind == "rests_on" and b.of == "main"}
    # a role that must rest on a common object with main (``same_support``: a push) is at
    # main's own level, so a new contact with it lowers main by nothing
    level_mates = {r for pair in action.same_support if "main" in pair for r in pair} - {"main"}
    levels = 0
    onto_support = False
    for _row, other, spec in new_contacts(action):
        if spec is None:
            continue
        if spec.kind == "rests_on" and spec.of == "main":
            continue  # main already touches it
        if other in level_mates:
            continue
        bounded = any(
            not q.involves_hand and q.first == "T" and {q.a, q.b} == {other, s}
            for q in action.rows for s in supports_of_main)
        levels = max(levels, 1 if bounded else UNBOUNDED)
        onto_support = onto_support or spec.kind not in ("arg", "new", "contents")
    if levels == 0:
        return None
    return Drop(action, min_changes(action), levels, onto_support)


_FACTS: dict[tuple[int, ...], tuple[list[Action], OntologyFacts]] = {}


@dataclass(frozen=True)
class OntologyFacts:
    """What the bounds may assume about the intermediate actions, checked on their data."""

    pivots: int | None  # most pivot roles of one action (None: some action has no finite cover)
    stacked_can_move: bool  # may an object with something on top be a pivot?
    c_lift: int  # fewest flips of an action that lifts main
    c_any: int  # fewest flips of any intermediate action
    drops: tuple[Drop, ...]
    can_hide: bool = True  # may an intermediate action make an object absent?
    can_reveal: bool = True  # ... or make an absent object appear?
    lift_breaks_all: bool = False  # does every lift take main off everything it touches?
    lifting: tuple[Action, ...] = ()  # the intermediate actions that lift main
    top_after: bool = False  # does every intermediate action leave nothing on top of main?
    clear_landing: bool = False  # does main only ever come to rest on a clear object or support?

    @property
    def local(self) -> bool:
        """Does an intermediate action change the relations and level of its main only?
        (pivot main, nothing on top of main, every drop bounded by the data)"""
        return self.pivots == 1 and not self.stacked_can_move and \
            all(d.levels != UNBOUNDED for d in self.drops)

    @classmethod
    def of(cls, actions: Sequence[Action]) -> OntologyFacts:
        """The facts of these intermediate actions (cached: an ontology is read once and
        planned on many times; the key holds the actions, so their ids stay unique)."""
        key = tuple(map(id, actions))
        hit = _FACTS.get(key)
        if hit is not None and all(a is b for a, b in zip(hit[0], actions)):
            return hit[1]
        facts = cls._compute(actions)
        if len(_FACTS) > 64:
            _FACTS.clear()
        _FACTS[key] = (list(actions), facts)
        return facts

    @classmethod
    def _compute(cls, actions: Sequence[Action]) -> OntologyFacts:
        covers = [pivot_roles(a) for a in actions]
        pivots = None if any(c is None for c in covers) else max([1, *map(len, covers)])
        stacked_can_move = pivots is None or any(
            3 in a.structure_pre.get(role, {1, 2, 3})
            for a, cover in zip(actions, covers) for role in cover)
        lifts = [1 + min_changes(a, skip_rows=lift_rows(a)) for a in actions if lift_rows(a)]
        c_any = min([min_changes(a) for a in actions] or [0])
        drops = tuple(d for d in map(drop_of, actions) if d is not None)
        rows = [r for a in actions for r in a.rows if not r.involves_hand]
        can_hide = any(r.last == "A" and r.first != "A" for r in rows)
        can_reveal = any(r.first in ("A", "*") and r.last != "A" for r in rows)
        # a lift breaks every contact of main when one of its lift rows runs from main to the
        # role of everything touching main (put_on_top's ``primary``)
        breaks_all = bool(lifts) and all(
            any(action.roles.get(_partner(r)) is not None
                and action.roles[_partner(r)].kind == "touching"
                and action.roles[_partner(r)].of == "main" for r in lift_rows(action))
            for action in actions if lift_rows(action))
        lifting = tuple(a for a in actions if lift_rows(a))
        top_after = bool(actions) and all(3 not in a.structure_post for a in actions)
        clear_landing = (breaks_all or not lifting) and all(map(_landing_clear, actions))
        return cls(pivots, stacked_can_move, min(lifts) if lifts else c_any, c_any, drops,
                   can_hide, can_reveal, breaks_all, lifting, top_after, clear_landing)

    def usable_drops(self, height: int, base_is_support: bool, side_ok: bool) -> list[Drop]:
        """The drops that can take an object at ``height`` off the stack (see
        :meth:`leave_cost`)."""
        if not side_ok:
            return []
        return [d for d in self.drops
                if d.levels >= height and (d.onto_support or not base_is_support)]

    def can_drop(self, height: int, base_is_support: bool, side_ok: bool) -> bool:
        """May a non-lifting action take an object at ``height`` off the stack?"""
        return bool(self.usable_drops(height, base_is_support, side_ok))

    def leave_cost(self, height: int, base_is_support: bool, side_ok: bool = True,
                   after_drop: int = 0) -> int:
        """Fewest flips of one action taking an object ``height`` levels above a target
        argument out of the stack on it (``base_is_support``: the argument stands on a
        support, so a drop would have to make the object touch that support; ``side_ok``:
        the argument may have something beside it - a drop leaves the object touching the
        argument at its level, so where structure 2 is forbidden only a lift clears it in one
        action; ``after_drop``: flips a dropped object costs later, e.g. when the target breaks
        every contact of the argument, which a dropped object still touches)."""
        return min([self.c_lift] + [d.changes + after_drop for d in
                                    self.usable_drops(height, base_is_support, side_ok)])


class OntologyBound:
    """The heuristic of a planning task with a target action (see the module docstring)."""

    def __init__(self, facts: OntologyFacts, world: World, target: Action,
                 target_args: Mapping[str, int], knowledge=None) -> None:
        self.facts = facts
        self.world = world
        self.target = target
        self.args = dict(target_args)
        self.knowledge = knowledge
        self.target_min_changes = min_changes(target)
        # main's rows whose partner the state determines while main stays put (see
        # :meth:`target_changes`); the other rows keep the data-only count
        kinds = {r: b for r, b in target.roles.items()}
        self.main_rows = tuple(
            (r, _partner(r)) for r in target.rows
            if _partner(r) is not None and _partner(r) != "main"
            and r.first in ("T", "N", "*") and r.last in ("T", "N")
            and (kinds[_partner(r)].is_arg or (kinds[_partner(r)].of == "main" and
                 kinds[_partner(r)].kind in ("rests_on", "ground", "touching"))))
        self.rest_min_changes = min_changes(target, skip_rows=[r for r, _ in self.main_rows])
        self.main = self.args.get("main")
        # does every lift need its destination clear? (each lifting action's new contacts of
        # main go to roles whose structure precondition forbids 3)
        self.lift_needs_clear = facts.lift_breaks_all and _lift_destinations_clear(facts)
        # does the target take main off everything it touches? (then an object dropped
        # beside main costs the target one more flip)
        self.breaks_main_contacts = any(
            p is not None and p != "main" and kinds.get(p) is not None
            and kinds[p].kind == "touching" and kinds[p].of == "main"
            and r.first in ("T", "*") and r.last == "N"
            for r in target.rows for p in [_partner(r)])
        # target arguments that may not have anything on top (their stacks must go)
        self.clear_top = tuple(
            x for role, allowed in target.structure_pre.items()
            if (x := self.args.get(role)) is not None and not world.is_support(x)
            and not structure_bits(allowed) & S3)
        self.clear_side = tuple(
            x for role, allowed in target.structure_pre.items()
            if (x := self.args.get(role)) is not None and not world.is_support(x)
            and not structure_bits(allowed) & S2)
        # arguments whose every touching neighbour must share a support with them (a
        # same_support pair with a ``touching`` role of the argument: a push along the
        # support); the object such an argument rests on never does, unless both rest on a
        # common object too, so the argument itself has to move off it first
        self.keep_on_support = tuple(
            self.args[a] for pair in target.same_support for a, r in (pair, pair[::-1])
            if a in self.args and r in target.roles and target.roles[r].kind == "touching"
            and target.roles[r].of == a and not world.is_support(self.args[a]))
        self.arg_rows = tuple(
            (self.args[r.a], self.args[r.b], r.first == "T") for r in target.rows
            if not r.involves_hand and r.first in ("T", "N")
            and r.a in self.args and r.b in self.args)
        rules = knowledge.by_action.get(target.id, ()) if knowledge is not None else ()
        self.rules = tuple((self.args[rule.role], rule) for rule in rules
                           if rule.condition == "rests_on_kind" and rule.role in self.args)
        # dead ends read off static facts: kinds never change (pieces keep their parent's),
        # so a rule about an argument's kind, or one asking for a kind the scene lacks, fails
        # in every state
        scene_kinds = set(world.kinds)
        self.never = any(
            (rule.condition == "kind" and world.kind_of(self.args[rule.role]) not in rule.kinds)
            or (rule.condition == "rests_on_kind" and not scene_kinds & set(rule.kinds))
            for rule in rules if rule.role in self.args)
        # a same_support pair with a support as argument never holds: supports rest on nothing
        # and never move (push_on_top onto the table)
        self.never = self.never or any(
            r in self.args and world.is_support(self.args[r])
            for pair in target.same_support for r in pair)
        # argument roles whose contents the target binds: empty contents stay empty when no
        # intermediate action hides anything
        self.needs_contents = tuple(
            self.args[spec.of] for spec in target.roles.values()
            if spec.kind == "contents" and spec.of in self.args) if not facts.can_hide else ()

    def stacked(self, an: Analysis) -> list[tuple[int, int, bool, bool, int]]:
        """``(object, height above the argument, argument stands on a support, argument may
        be in structure 2, flips a drop costs the target later)`` for every object stacked on
        a clear-top argument (each once, at its first argument)."""
        out = []
        seen = 0
        for x in self.clear_top:
            base_support = an.level[x] <= 1
            side_ok = x not in self.clear_side
            after_drop = int(x == self.main and self.breaks_main_contacts)
            frontier = an.on_top(x)
            height = 1
            while frontier & ~seen:
                frontier &= ~seen
                seen |= frontier
                nxt = 0
                for o in bits(frontier):
                    out.append((o, height, base_support, side_ok, after_drop))
                    nxt |= an.on_top(o)
                frontier = nxt
                height += 1
        return out

    def __call__(self, state: State, an: Analysis) -> tuple[int, int] | None:
        """Lower bounds (actions, changes) for a state in which the target does not apply;
        ``None`` where the target can never apply."""
        if self.never:
            return None
        for x in self.needs_contents:
            if not any(holder == x for _h, holder in state.inside):
                return None
        facts = self.facts
        if facts.pivots is None:
            return 2, 0
        n = len(state.adj)
        if any(x >= n or state.absent >> x & 1 for x in self.args.values()):
            return 2, 0
        stack = self.stacked(an) if not facts.stacked_can_move else []
        closure = 0
        for o, *_rest in stack:
            closure |= 1 << o
        reqs: list[int] = []
        for x, y, want in self.arg_rows:
            if bool(state.adj[x] >> y & 1) != want:
                reqs.append((1 << x) | (1 << y))
        if facts.stacked_can_move:
            for x in self.clear_top:
                for o in bits(an.on_top(x)):
                    reqs.append((1 << o) | (1 << x))
        for x in self.clear_side:
            for o in bits(an.beside(x) & ~self.world.supports):
                reqs.append((1 << o) | (1 << x))
        for x in self.keep_on_support:
            below = an.rests_on(x)
            for y in bits(below & ~self.world.supports):
                if not below & an.rests_on(y):  # x must move (or y, where stacked objects move)
                    reqs.append((1 << x) | ((1 << y) if facts.stacked_can_move else 0))
        rule_reqs: dict[int, tuple[int, int]] = {}  # mask -> (object, mask of the kind's objects)
        for x, rule in self.rules:
            if not rule.holds(self.world, state, an, x):
                m = 1 << x
                for i in bits(an.present):
                    if self.world.kind(state, i) in rule.kinds:
                        m |= 1 << i
                reqs.append(m)
                rule_reqs[m] = (x, m & ~(1 << x))
        reqs.sort(key=int.bit_count)
        used = closure
        k = 0
        main_req = 0  # the chosen requirement that holds the target's main, if any
        chosen_rules = []
        for m in reqs:
            if not m & used:
                used |= m
                k += 1
                if self.main is not None and m >> self.main & 1:
                    main_req = m
                if m in rule_reqs:
                    chosen_rules.append(rule_reqs[m])
        if facts.local and facts.lift_breaks_all and self.lift_needs_clear:
            for x, holders in chosen_rules:
                k += self._rest_on_needs_more(an, x, holders, used)
        if facts.pivots == 1:
            actions = len(stack) + k
            changes = k * min(facts.c_any, 1) + self.stack_changes(state, stack, used & ~closure)
            target = self.target_min_changes
            if facts.local and self.main is not None and not used >> self.main & 1:
                target = max(target, self.target_changes(state, an, used))
            elif facts.local and main_req and self._only_main_can_move(an, main_req, used):
                target = max(target, self.moved_main_changes(state, an, used, main_req)
                             - facts.c_any)
        else:
            actions = -(-(len(stack) + k) // facts.pivots)
            changes = 0
            target = self.target_min_changes
        return 1 + max(1, actions), changes + target

    def stack_changes(self, state: State, stack: list[tuple[int, int, bool, bool, int]],
                      movers: int) -> int:
        """Flips of the actions that clear the stacks, one action per stacked object
        (``movers``: the objects of the other requirements, whose actions count apart).

        An object that only a lift can take off flips at least ``c_lift``. When every lift
        takes main off everything it touches, more is known. With exactly the bound's actions,
        an object that is neither stacked nor a mover is never a main, so its contact with a
        lifted object is broken by that lift and nothing else; a contact between two lifted
        objects by the first of the two lifts. So the lifts flip at least ``c_lift - 1`` each
        (what a lift flips besides its broken contacts) plus the larger of one broken contact
        per lift and the number of such distinct contacts.
        """
        facts = self.facts
        changes = 0
        lifted = droppable = 0
        for o, height, base_support, side_ok, after_drop in stack:
            if facts.can_drop(height, base_support, side_ok):
                droppable |= 1 << o
                changes += facts.leave_cost(height, base_support, side_ok, after_drop)
            else:
                lifted |= 1 << o
        count = lifted.bit_count()
        if not count:
            return changes
        if not facts.lift_breaks_all:
            return changes + count * facts.c_lift
        frozen = ~(lifted | droppable | movers)
        pairs = 0
        for o in bits(lifted):
            nb = state.adj[o]
            pairs += (nb & frozen).bit_count() + (nb & lifted & ~((2 << o) - 1)).bit_count()
        return changes + count * (facts.c_lift - 1) + max(count, pairs)

    def _rest_on_needs_more(self, an: Analysis, x: int, holders: int, used: int) -> int:
        """1 when making ``x`` rest on one of ``holders`` takes a second action: every
        holder carries something no counted action moves (a lift's destination may have
        nothing on top), and none lies low enough for a drop (two levels below ``x``).
        Under "local" facts and lifts that break every contact, only ``x``'s own action can
        put it on a holder: a holder's move either leaves it touching its destination only
        or keeps its support, which ``x`` would have to touch, so ``x`` would not rest on it."""
        lx = an.level[x]
        for y in bits(holders):
            if not an.on_top(y) & ~used:
                return 0
            if self.facts.drops and an.level[y] <= lx - 2:
                return 0
        return 1 if holders else 0

    def _only_main_can_move(self, an: Analysis, req: int, used: int) -> bool:
        """Is the target's main the only object of ``req`` that can be a main (the others
        carry something that never moves, under the exact count)?"""
        for o in bits(req & ~(1 << self.main)):
            tops = an.on_top(o)
            if not tops or tops & used:
                return False
        return True

    def moved_main_changes(self, state: State, an: Analysis, moved: int, req: int) -> int:
        """Flips of the one action that moves the target's main plus the target's, when main
        must move (its requirement's other objects cannot): a non-lifting move keeps what main
        rests on, so the target then flips as :meth:`target_changes` counts; a lift breaks
        every contact of main (``lift_breaks_all``) and the target flips at least its
        data-only count. The contacts a lift breaks are counted only with objects that never
        move (``req``'s others included): stacked objects break theirs themselves."""
        facts = self.facts
        stay = facts.c_any + self.target_changes(state, an, moved & ~(1 << self.main))
        x = self.main
        keep = ~moved | (req & ~(1 << x))
        contacts = (state.adj[x] & keep).bit_count() if x < len(state.adj) else 0
        lift = (facts.c_lift - 1 + max(1, contacts)) if facts.lift_breaks_all else facts.c_lift
        return min(stay, lift + self.target_min_changes)

    def target_changes(self, state: State, an: Analysis, moved: int) -> int:
        """Relations the target flips, when the completion has exactly the bound's actions.

        Then every action's main is a stacked object or in a requirement (``moved``); main
        of the target is neither, so it stays where it is, and so do the objects it rests on
        (something lies on them) and its ground. Relations among such objects change only in
        an action whose main is one of them (the pivot fact): none. So the target's rows
        between main and those partners flip exactly as they would now; the other rows count
        as in :func:`min_changes`.
        """
        x = self.main
        if self.world.is_support(x) or x >= len(state.adj) or state.absent >> x & 1 \
                or an.level[x] < 0:
            return self.target_min_changes
        rests = an.rests_on(x)
        roles = self.target.roles
        taken = 0
        for r, b in roles.items():
            if b.is_arg:
                taken |= 1 << self.args[r]
            elif b.of == "main" and b.kind == "rests_on":
                taken |= rests
            elif b.of == "main" and b.kind == "ground":
                g = an.ground(x)
                taken |= (1 << g) if g >= 0 else 0
        final: dict[int, bool] = {}
        for row, partner in self.main_rows:
            b = roles[partner]
            if b.is_arg:
                objs = 1 << self.args[partner]
                if objs & moved:
                    continue
            elif b.kind == "rests_on":
                objs = rests
            elif b.kind == "ground":
                g = an.ground(x)
                objs = (1 << g) if g >= 0 else 0
            else:  # touching: what main rests on that no other role holds
                objs = rests & ~taken
            for y in bits(objs):
                final[y] = row.last == "T"
        flips = sum(1 for y, t in final.items() if bool(state.adj[x] >> y & 1) != t)
        return flips + self.rest_min_changes


def _landing_clear(action: Action) -> bool:
    """Can main come to rest on an object in ``action`` only when that object has nothing on
    top (or is a support)? Read from the rows: every new contact of main goes to main's own
    support or ground, to an argument role whose ``structure_pre`` forbids 3, or - in an action
    that does not lift main and keeps main on what it rests on - to a ``same_support`` mate
    (which stands on main's own level, so main does not rest on it). A lift must also break
    every contact of main (:attr:`OntologyFacts.lift_breaks_all`), so that no old neighbour
    becomes what main rests on; the caller checks that."""
    lifting = bool(lift_rows(action))
    rests = {r for r, b in action.roles.items() if b.kind == "rests_on" and b.of == "main"}
    keeps_support = any(not q.involves_hand and {q.a, q.b} & rests and "main" in (q.a, q.b)
                        and q.first == "T" and q.last == "T" for q in action.rows)
    mates = {r for pair in action.same_support if "main" in pair for r in pair} - {"main"}
    for _row, other, spec in new_contacts(action):
        if spec is None:
            return False
        if (spec.kind == "rests_on" and spec.of == "main") or spec.kind == "ground":
            continue
        allowed = action.structure_pre.get(other)
        if spec.is_arg and allowed is not None and 3 not in allowed:
            continue
        if not lifting and keeps_support and other in mates:
            continue
        return False
    return True


def _lift_destinations_clear(facts: OntologyFacts) -> bool:
    """Every lifting action gives main new contacts only with argument roles that may not
    have anything on top, or with supports (read from the rows and ``structure_pre``)."""
    return all(_destinations_clear(a) for a in facts.lifting)


def _destinations_clear(action: Action) -> bool:
    for _row, other, spec in new_contacts(action):
        if spec is None:
            return False
        if (spec.kind == "rests_on" and spec.of == "main") or spec.kind == "ground":
            continue  # main's own support, or the support under its tower: never a holder
        allowed = action.structure_pre.get(other)
        if not spec.is_arg or allowed is None or 3 in allowed:
            return False
    return True


def literal_mask(facts: OntologyFacts, state: State, name: str, objs: tuple[int, ...],
                 positive: bool) -> int | None:
    """The objects one of which must be the main of an action for an unmet literal to flip
    (under :attr:`OntologyFacts.local`): its objects, and the holder of a hidden one (pouring
    or uncovering makes it appear). ``None``: the literal can never flip (it needs hiding or
    revealing that no intermediate action does, or a piece not made yet)."""
    n = len(state.adj)
    if name in ("absent", "inside"):
        if positive and not facts.can_hide:
            return None
        if not positive and not facts.can_reveal:
            return None
        if not positive and objs[0] >= n:
            return None  # a piece not made yet cannot appear by an intermediate step
    holder = dict(state.inside)
    m = 0
    for x in objs:
        if x < n:
            m |= 1 << x
            if x in holder:
                m |= 1 << holder[x]
    return m


def relation_bound(facts: OntologyFacts, world: World, state: State, an: Analysis,
                   literals: Sequence[tuple[str, tuple[int, ...], bool, bool]],
                   explain: dict | None = None, cheap: bool = False,
                   effort: int | None = None) -> tuple[int, int] | None:
    """Lower bounds (actions, changes) for making every relation literal hold; ``literals``
    are ``(name, objects, positive, holds now)``.

    When every intermediate action changes only its main's relations and level
    (:attr:`OntologyFacts.local`), a literal over objects X changes truth only in an action
    whose main is in X - or, for an object hidden inside a holder, whose main is the holder.
    Where the ontology also leaves main clear after every action and lands it only on clear
    objects (``top_after``, ``clear_landing``), :func:`secplan.sec.must_move.must_move_bound`
    counts the objects that must move, those that must move twice and the deadlocks between
    them (Slaney & Thiébaux's Blocksworld bound, generalised); otherwise literals with
    disjoint object sets need different actions (greedy packing). Each action flips at least
    ``c_any`` relations. ``None``: a literal is out of reach. ``explain``, when given, receives
    ``helpful``: a bitmask of the objects whose moves the bound counts (helpful actions), and
    ``dest``: each object's goal destination where an ``on`` literal names one, ``must``: the
    objects that must move. ``effort``: the deadlock search's budget
    (:func:`~secplan.sec.must_move.must_move_bound`). ``cheap``
    leaves out the deadlock count (linear time, weaker; for greedy search).
    """
    unmet = [(name, objs, positive) for name, objs, positive, holds in literals
             if holds != positive]
    if not unmet:
        return 0, 0
    if facts.local and facts.top_after and facts.clear_landing:
        # the bound asks for literal_mask itself, for the literals it does not cover (dead
        # ends included), so the masks of every literal are not built first
        count = must_move_bound(world, state, an, literals,
                                lambda name, objs, positive: literal_mask(facts, state, name,
                                                                          objs, positive),
                                with_deadlocks=not cheap, effort=effort)
        if count is None:
            return None
        if explain is not None:
            explain["helpful"] = count.helpful
            explain["dest"] = count.dest
            explain["must"] = count.must
            explain["twice"] = count.twice
        return count.actions, count.actions * facts.c_any
    masks = []
    for name, objs, positive in unmet:
        m = literal_mask(facts, state, name, objs, positive)
        if m is None:
            return None
        masks.append(m)
    if not facts.local:
        return 1, 0
    masks.sort(key=int.bit_count)
    used = k = 0
    for m in masks:
        if not m & used:
            used |= m
            k += 1
    if explain is not None:
        explain["helpful"] = used
    return max(1, k), max(1, k) * facts.c_any
