"""The SEC simulator: bind an action's roles in a state, check its layers, apply its effect.

This is the one place that gives the ontology's data meaning (thesis Secs. 3.2.5-3.2.6);
affordance, the planner, the PDDL cross-check and lint all call it.

* **Binding.** Roles in ``args`` come from the goal or the planner (present, distinct objects;
  a support only for an ``arg_or_support`` role); derived roles are read off
  the state: ``rests_on: R`` (what R rests on), ``ground: R`` (the support under R's tower),
  ``contents: R`` (objects hidden inside R), ``new: R`` (a new piece of R), and last
  ``touching: R`` (everything touching R that no other role holds).
* **Layer 1** - every template row's first keyframe holds: ``T`` touching, ``N`` both present
  and not touching, ``A`` the row's first role is absent, ``*`` anything.
* **Layer 2** - every role listed in ``structure_pre`` has only allowed structures (Fig. 3.9,
  Table 3.3). Supports are surfaces and have no structure; they pass. Then every
  ``same_support`` pair ``[A, B]``: each object of A and each object of B rest on a common
  object (a push moves an object along its support; a support rests on nothing, so it never
  qualifies; an empty role holds vacuously).
* **Knowledge** - optional rules (:mod:`secplan.sec.knowledge`).
* **Effect** - every row's last keyframe is written into the state (``A`` hides the row's
  first role inside its second; leaving ``A`` makes it appear). The outcome must keep every
  object on a support and give main a structure Table 3.4 allows.

Each check above is a *kind* of :mod:`secplan.sec.kinds`, which lists them with their meaning:
the engine registers its implementation of each (for itself and for the fast path's general
route, which runs this code with its own table) and looks them up in its table when it runs
them, so the differential test can remove any one (docs/differential.md).

Each action is compiled once (:class:`Compiled`: role indices, rows and masks as tuples) so
that the planner's inner loop does no dictionary work; reasons are only formatted when asked
for (``explain=True``).

Entry points
------------

Callers use these (arguments by role name, objects as indices of the state):

* :func:`try_action` - one action, all layers in order; an :class:`Outcome` with the
  binding, the :class:`Denial` (layer and reason) or the successor state. Lint, affordance,
  recognition, the PDDL validator and the cross-check call it; use it unless you are the search.
* :func:`bind` - the roles alone (a :data:`Binding` or a :class:`Denial`), e.g. matching;
  :func:`apply` - the effect of an already bound action (the planner rebuilds a plan's
  steps with it).

Fast paths for the search (:class:`secplan.sec.task.PlanningTask`), which calls the engine
for every argument combination of every expanded state and so skips the per-call work above:

* :func:`compiled` - the cached :class:`Compiled` action, taken once per task;
* :func:`try_args` - :func:`try_action` on a compiled action with the arguments as a
  sequence in ``action.args`` order (reasons only with ``explain=True``);
* :func:`successor` - the successor or ``None``, no reasons and no :class:`Outcome`; it
  trusts the caller's checks of the arguments (present, supports, ``structure_pre``) and
  skips rows they already decide;
* :func:`pivot_of` / :class:`Pivot`, :func:`bits_tuple` and :func:`check_effect` - the
  batched expansion of actions that only rewire ``main`` (docs/engine-speed.md): the task
  binds and rewires bitmasks itself and asks the engine only for the effect check.

Everything with a leading underscore is private to this module.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from secplan.sec import kinds
from secplan.sec.ontology import Action
from secplan.sec.state import Analysis, State, World, bits, structure_bits, structures_of_bits

ROLE_ORDER = kinds.BINDING_KINDS  # the derived roles in binding order
LAYERS = ("binding", "layer1", "layer2", "knowledge", "effect")


@dataclass(frozen=True)
class Denial:
    """Why an action is not applicable: the layer that failed and a sentence."""

    layer: str  # one of LAYERS
    reason: str

    def __str__(self) -> str:
        return f"{self.layer}: {self.reason}"


#: the objects bound to each role of an action: role name -> tuple of object indices (not
#: :class:`secplan.sec.ontology.RoleSpec`, which says *how* a role gets its objects)
Binding = dict[str, tuple[int, ...]]


class Compiled:
    """An action's data as index tuples for fast checks (built once per action)."""

    __slots__ = (
        "action",
        "arg_rows",
        "args",
        "derived",
        "index",
        "new",
        "post",
        "pre",
        "pre_derived",
        "roles",
        "rows",
        "rows_fast",
        "same",
        "support_ok",
    )

    def __init__(self, action: Action) -> None:
        self.action = action
        self.roles = tuple(action.roles)
        self.index = {r: i for i, r in enumerate(self.roles)}
        ix = self.index
        self.args = tuple(ix[r] for r in action.args)
        self.support_ok = tuple(action.roles[r].kind == "arg_or_support" for r in action.args)
        derived = []
        for kind in ROLE_ORDER:
            for role, spec in action.roles.items():
                if spec.kind == kind:
                    derived.append((ix[role], kind, ix[spec.of]))
        self.derived = tuple(derived)
        self.rows = tuple((ix[r.a], ix[r.b], r.first, r.last, r) for r in action.rows
                          if not r.involves_hand)
        self.pre = tuple((ix[r], structure_bits(v)) for r, v in action.structure_pre.items())
        self.post = structure_bits(action.structure_post)
        self.new = tuple((ix[r], ix[s.of]) for r, s in action.roles.items() if s.kind == "new")
        self.same = tuple((ix[a], ix[b]) for a, b in action.same_support)
        # rows between two argument roles with a T/N start: checked before any binding work,
        # as (position of a in args, position of b in args, must touch)
        pos = {r: k for k, r in enumerate(action.args)}
        self.arg_rows = tuple((pos[r.a], pos[r.b], r.first == "T") for r in action.rows
                              if r.a in pos and r.b in pos and r.first in ("T", "N"))
        # the fast path skips rows already checked by arg_rows and rows that hold by
        # construction (R - touching(R) starts T), and structure checks of argument roles
        # (the planner filters arguments by structure before it calls)

        def trivial(r) -> bool:
            if r.a in pos and r.b in pos and r.first in ("T", "N"):
                return True
            for x, y in ((r.a, r.b), (r.b, r.a)):
                spec = action.roles.get(y)
                if r.first == "T" and spec is not None and spec.kind == "touching" and spec.of == x:
                    return True
            return False

        self.rows_fast = tuple(row for row in self.rows if not trivial(row[4]))
        self.pre_derived = tuple((i, m) for i, m in self.pre if self.roles[i] not in pos)


_COMPILED: dict[int, Compiled] = {}


def compiled(action: Action) -> Compiled:
    """The compiled form of ``action`` (cached)."""
    c = _COMPILED.get(id(action))
    if c is None or c.action is not action:
        c = Compiled(action)
        _COMPILED[id(action)] = c
    return c


def _names(world: World, state: State, objs: Sequence[int]) -> str:
    return ", ".join(world.name(state, i) for i in objs) or "nothing"


_FAIL = Denial("binding", "")  # returned by the fast path instead of a formatted reason

#: the engine's implementations of the kinds (:mod:`secplan.sec.kinds`), looked up per call
_E = kinds.table("engine")
_BOTH = ("engine", "fastpath")  # the fast path's general route runs the engine's code
_CHECKS = ("layer1", "structure_pre", "same_support")  # layers 1 and 2, in order
_BIND_FAIL = {"rests_on": "{role}: {objs} rests on nothing",
              "ground": "{role}: no support under {objs}",
              "contents": "{role}: nothing is inside {objs}"}


def _bind_nothing(base, b, state, an, n_new) -> tuple:
    return ()


@kinds.implement(_BOTH, "rests_on", removed=_bind_nothing)
def _bind_rests_on(base: tuple, b: list, state: State, an: Analysis, n_new: int) -> tuple | None:
    """What ``base``'s objects rest on (``None``: nothing)."""
    m = 0
    for x in base:
        m |= an.rests_on(x)
    return tuple(bits(m)) if m else None


@kinds.implement(_BOTH, "ground", removed=_bind_nothing)
def _bind_ground(base: tuple, b: list, state: State, an: Analysis, n_new: int) -> tuple | None:
    """The support under each of ``base``'s towers (``None``: some object has none)."""
    g = sorted({an.ground(x) for x in base})
    return None if not g or g[0] < 0 else tuple(g)


@kinds.implement(_BOTH, "contents", removed=_bind_nothing)
def _bind_contents(base: tuple, b: list, state: State, an: Analysis, n_new: int) -> tuple | None:
    """The objects hidden inside ``base``'s objects (``None``: nothing is)."""
    hidden = tuple(sorted(h for h, holder in state.inside if holder in base))
    return hidden or None


@kinds.implement(_BOTH, "new", removed=_bind_nothing)
def _bind_new(base: tuple, b: list, state: State, an: Analysis, n_new: int) -> tuple:
    """The next object index: a new piece, appended after the state's objects."""
    return (len(state.adj) + n_new,)


@kinds.implement(_BOTH, "touching", removed=_bind_nothing)
def _bind_touching(base: tuple, b: list, state: State, an: Analysis, n_new: int) -> tuple:
    """Everything touching ``base``'s objects that no other role holds."""
    taken = 0
    for objs in b:
        for x in objs:
            taken |= 1 << x
    m = 0
    for x in base:
        m |= state.adj[x]
    return tuple(bits(m & ~taken))


def _bind_list(c: Compiled, world: World, state: State, an: Analysis, args: Sequence[int],
               explain: bool = False, table: dict = _E) -> list | Denial:
    """Bind every role; ``args`` in the order of ``action.args``. A list indexed like roles."""
    b: list = [()] * len(c.roles)
    for i, x in zip(c.args, args):
        b[i] = (x,)
    n_new = 0
    for i, kind, of in c.derived:
        got = table[kind](b[of], b, state, an, n_new)
        if got is None:
            if not explain:
                return _FAIL
            return Denial("binding", _BIND_FAIL[kind].format(
                role=c.roles[i], objs=_names(world, state, b[of])))
        if kind == "new":
            n_new += 1
        b[i] = got
    return b


def _arguments_ok(c: Compiled, world: World, state: State, args: Sequence[int],
                  explain: bool) -> Denial | None:
    return None


@kinds.implement("engine", "arguments", removed=_arguments_ok)
def _arguments(c: Compiled, world: World, state: State, args: Sequence[int],
               explain: bool) -> Denial | None:
    """Every argument present and distinct; a support only for ``arg_or_support`` roles."""
    n = len(state.adj)
    for k, x in enumerate(args):
        if x >= n or state.absent >> x & 1:
            return Denial("binding", f"{c.action.args[k]} {world.name(state, x)} "
                                     "is absent") if explain else _FAIL
        if world.supports >> x & 1 and not c.support_ok[k]:
            return Denial("binding", f"{c.action.args[k]} {world.name(state, x)} is "
                                     "a support and cannot be moved") if explain else _FAIL
        if x in args[:k]:
            return Denial("binding", f"{c.action.args[k]} {world.name(state, x)} is also "
                                     f"{c.action.args[args.index(x)]}: the roles name distinct "
                                     "objects") if explain else _FAIL
    return None


def bind(action: Action, world: World, state: State, an: Analysis,
         args: Mapping[str, int]) -> Binding | Denial:
    """Bind every role of ``action``; ``args`` gives the goal's objects by role name."""
    missing = [r for r in action.args if r not in args]
    if missing:
        return Denial("binding", f"no object given for role {missing[0]}")
    c = compiled(action)
    b = _bind_list(c, world, state, an, [args[r] for r in action.args], explain=True)
    return b if isinstance(b, Denial) else dict(zip(c.roles, b))


def _holds(c: Compiled, world: World, state: State, an: Analysis, b: list, explain: bool,
           fast: bool) -> Denial | None:
    """The stand-in of a removed check: it always holds."""
    return None


@kinds.implement(_BOTH, "layer1", removed=_holds)
def _layer1(c: Compiled, world: World, state: State, an: Analysis, b: list, explain: bool,
            fast: bool = False) -> Denial | None:
    """The first keyframe of every row (``fast``: the rows the caller has not decided)."""
    adj, absent, n = state.adj, state.absent, len(state.adj)
    for ia, ib, want, _last, row in c.rows_fast if fast else c.rows:
        if want == "*":
            continue
        for x in b[ia]:
            px = x < n and not absent >> x & 1
            for y in b[ib]:
                if x == y:
                    continue
                py = y < n and not absent >> y & 1
                if want == "A":
                    ok = not px
                else:
                    touching = px and py and adj[x] >> y & 1
                    ok = bool(touching) if want == "T" else (px and py and not touching)
                if not ok:
                    if not explain:
                        return _FAIL
                    have = "A" if not (px and py) else ("T" if adj[x] >> y & 1 else "N")
                    return Denial("layer1", f"{row.a}-{row.b} must be {want} at the start but "
                                            f"{world.name(state, x)}-{world.name(state, y)} is {have}")
    return None


@kinds.implement(_BOTH, "structure_pre", removed=_holds)
def _layer2(c: Compiled, world: World, state: State, an: Analysis, b: list,
            explain: bool, fast: bool = False) -> Denial | None:
    """Allowed structures of the ``structure_pre`` roles (``fast``: derived roles only)."""
    supports = world.supports
    for i, mask in c.pre_derived if fast else c.pre:
        for x in b[i]:
            if supports >> x & 1 or x >= len(state.adj) or state.absent >> x & 1:
                continue
            have = an.structures(x, supports)
            if have & ~mask:
                if not explain:
                    return _FAIL
                bad = structures_of_bits(have & ~mask)
                allowed = structures_of_bits(mask)
                return Denial("layer2", f"{c.roles[i]} {world.name(state, x)} is in structure "
                                        f"{', '.join(map(str, bad))} ({_structure_words(bad)}), which "
                                        f"{c.action.id} does not allow (allowed: "
                                        f"{', '.join(map(str, allowed)) or 'none'})")
    return None


@kinds.implement(_BOTH, "same_support", removed=_holds)
def _same_support(c: Compiled, world: World, state: State, an: Analysis, b: list,
                  explain: bool, fast: bool = False) -> Denial | None:
    """The ``same_support`` pairs: every object of one role and every object of the other
    rest on a common object at the start."""
    for ia, ib in c.same:
        for x in b[ia]:
            rx = an.rests_on(x) if x < len(state.adj) else 0
            for y in b[ib]:
                if x == y:
                    continue
                if not rx & (an.rests_on(y) if y < len(state.adj) else 0):
                    if not explain:
                        return _FAIL
                    return Denial("layer2", f"{c.roles[ia]} {world.name(state, x)} and "
                                            f"{c.roles[ib]} {world.name(state, y)} do not rest "
                                            f"on the same support, and {c.action.id} pushes "
                                            "along a support")
    return None


def _structure_words(structs: Sequence[int]) -> str:
    words = {1: "alone on its support", 2: "something beside it", 3: "something on top of it"}
    return "; ".join(words[s] for s in structs)


def _write_nothing(c: Compiled, state: State, b: list) -> tuple[State, int]:
    return state, 0


@kinds.implement(_BOTH, "effect", removed=_write_nothing)
def _apply(c: Compiled, state: State, b: list) -> tuple[State, int]:
    """Write every row's last keyframe, in template order; (new state, changed pairs)."""
    adj = list(state.adj)
    absent = state.absent
    inside = dict(state.inside) if state.inside else {}
    origin = state.origin
    for i, of in c.new:
        if not b[i]:
            continue  # no piece bound (a removed ``new`` kind: the sabotage check)
        (idx,) = b[i]
        while len(adj) <= idx:
            adj.append(0)
            absent |= 1 << (len(adj) - 1)
            origin = origin + (b[of][0],)
    n_old = len(state.adj)
    for ia, ib, _first, last, _row in c.rows:
        for x in b[ia]:
            for y in b[ib]:
                if x == y:
                    continue
                if last == "A":  # x disappears inside/under y
                    for j in bits(adj[x]):
                        adj[j] &= ~(1 << x)
                    adj[x] = 0
                    absent |= 1 << x
                    inside[x] = y
                    continue
                if absent >> x & 1:
                    absent &= ~(1 << x)
                    inside.pop(x, None)
                if last == "T":
                    adj[x] |= 1 << y
                    adj[y] |= 1 << x
                else:  # N
                    adj[x] &= ~(1 << y)
                    adj[y] &= ~(1 << x)
    old = state.adj
    changed = 0
    for i, m in enumerate(adj):
        diff = m ^ (old[i] if i < n_old else 0)
        if diff:
            changed += diff.bit_count()
    ins = tuple(sorted(inside.items())) if inside else ()
    return State(tuple(adj), absent, ins, origin), changed // 2


def apply(action: Action, world: World, state: State, b: Binding) -> tuple[State, int]:
    """Write the template's last keyframe into ``state``; return (new state, changed pairs).

    Changed pairs count touching relations that flipped (T <-> not T), the planner's second
    ranking criterion (thesis: "the total number of changing touching relations").
    """
    c = compiled(action)
    return _E["effect"](c, state, [b.get(r, ()) for r in c.roles])


def _settled(*_args) -> Denial | None:
    return None


@kinds.implement(_BOTH, "effect_grounded", removed=_settled)
def _effect_grounded(c: Compiled, world: World, new: State, an: Analysis, b: list,
                     explain: bool) -> Denial | None:
    """Every present object of the outcome rests on a support (directly or through others)."""
    if an.grounded():
        return None
    if not explain:
        return _FAIL
    floating = [world.name(new, i) for i in bits(an.present) if an.level[i] < 0]
    return Denial("effect", f"{', '.join(floating)} would rest on nothing")


@kinds.implement(_BOTH, "effect_structure", removed=_settled)
def _effect_structure(c: Compiled, world: World, new: State, an: Analysis, b: list,
                      explain: bool) -> Denial | None:
    """main's structures in the outcome are all allowed by its Table 3.4 row."""
    main = c.index.get("main")
    for x in b[main] if main is not None else ():
        if x >= len(new.adj) or new.absent >> x & 1:
            continue
        have = an.structures(x, world.supports)
        if have & ~c.post:
            if not explain:
                return _FAIL
            bad = structures_of_bits(have & ~c.post)
            return Denial("effect", f"main {world.name(new, x)} would end in structure "
                                    f"{', '.join(map(str, bad))}, which Table 3.4 does not allow "
                                    f"for {c.action.id}")
    return None


def check_effect(c: Compiled, world: World, new: State, b: list,
                 explain: bool, table: dict = _E) -> tuple[Denial | None, Analysis]:
    """The effect layer on the successor ``new`` (``b``: the binding as a list in compiled role
    order): every object on a support, main in a structure Table 3.4 allows. Returns the
    denial (``None`` when it passes) and the successor's :class:`Analysis`."""
    an = Analysis(new, world.supports)
    d = table["effect_grounded"](c, world, new, an, b, explain) \
        or table["effect_structure"](c, world, new, an, b, explain)
    return d, an


@dataclass
class Outcome:
    """Result of :func:`try_action`."""

    binding: Binding | None
    denial: Denial | None
    state: State | None = None
    changed: int = 0
    analysis: Analysis | None = None

    @property
    def ok(self) -> bool:
        return self.denial is None


def try_args(c: Compiled, world: World, state: State, an: Analysis, args: Sequence[int],
             knowledge=None, *, simulate: bool = True, explain: bool = False,
             table: dict = _E) -> Outcome:
    """All layers in order for arguments given in ``action.args`` order (``table``: whose
    implementations of the kinds, :mod:`secplan.sec.kinds`; the engine's unless the fast
    path asks)."""
    d = table["arguments"](c, world, state, args, explain)
    if d is not None:
        return Outcome(None, d)
    b = _bind_list(c, world, state, an, args, explain, table)
    if isinstance(b, Denial):
        return Outcome(None, b)
    for kind in _CHECKS:
        d = table[kind](c, world, state, an, b, explain, False)
        if d is not None:
            break
    if d is None and knowledge is not None:
        d = knowledge.check(c.action, world, state, an, dict(zip(c.roles, b)), table)
    if d is not None:
        return Outcome(dict(zip(c.roles, b)) if explain else None, d)
    binding = dict(zip(c.roles, b))
    if not simulate:
        return Outcome(binding, None)
    new, changed = table["effect"](c, state, b)
    d, an2 = check_effect(c, world, new, b, explain, table)
    return Outcome(binding, d, new, changed, an2)


def successor(c: Compiled, world: World, state: State, an: Analysis, args: Sequence[int],
              knowledge=None, table: dict = _E,
              fast: bool = True) -> tuple[State, int, Analysis, list] | None:
    """The planner's fast path of :func:`try_args`: the successor or ``None``, no reasons.

    The caller guarantees that the arguments are present, distinct, that supports are only
    given for ``arg_or_support`` roles and (``fast``) that every argument passes its
    ``structure_pre`` and the rows between argument roles; ``fast=False`` checks every row
    and structure (the fast path's general route with a swapped implementation).
    """
    if fast:
        adj = state.adj
        for ka, kb, touch in c.arg_rows:
            if bool(adj[args[ka]] >> args[kb] & 1) != touch:
                return None
    b = _bind_list(c, world, state, an, args, False, table)
    if b is _FAIL:
        return None
    for kind in _CHECKS:
        if table[kind](c, world, state, an, b, False, fast) is not None:
            return None
    if knowledge is not None and knowledge.check(c.action, world, state, an,
                                                 dict(zip(c.roles, b)), table) is not None:
        return None
    new, changed = table["effect"](c, state, b)
    d, an2 = check_effect(c, world, new, b, False, table)
    if d is not None:
        return None
    return new, changed, an2, b


def try_action(action: Action, world: World, state: State, an: Analysis,
               args: Mapping[str, int], knowledge=None, *, simulate: bool = True,
               explain: bool = True) -> Outcome:
    """All layers in order; on success (and ``simulate``) also the successor state."""
    missing = [r for r in action.args if r not in args]
    if missing:
        return Outcome(None, Denial("binding", f"no object given for role {missing[0]}"))
    c = compiled(action)
    return try_args(c, world, state, an, [args[r] for r in action.args], knowledge,
                    simulate=simulate, explain=explain)


# -- the planner's batched fast path (docs/engine-speed.md) -----------------------------------
_PIVOT_KINDS = ("arg", "arg_or_support", "rests_on", "ground", "touching")
RESTS_ON, GROUND, TOUCHING = 0, 1, 2


class Pivot:
    """An action whose effect only rewires main, compiled for :meth:`PlanningTask.steps`.

    Built when the action's data has the *pivot-main property*: every template row that can
    change a relation (first and last keyframe differ, or the first is ``*``) is a row between
    ``main`` and another role, and starts and ends in ``T``/``N``/``*``; the rows that do not
    involve main keep a fixed ``T`` or ``N``; no role is ``new`` or ``contents`` (every bound
    object is present). Then a successor differs from its parent only in main's neighbour
    mask, which the rows compute as ``mask |= role`` / ``mask &= ~role`` in row order; see
    :func:`pivot_of` for what else this allows (levels move for main alone).
    """

    __slots__ = ("arg_rows", "c", "checks", "derived_main", "derived_rest", "guards", "main",
                 "main_rows", "nroles", "others", "pre", "touch_main")

    def __init__(self, c: Compiled, derived_main: tuple, derived_rest: tuple, checks: tuple,
                 guards: tuple, main_rows: tuple) -> None:
        self.c = c
        self.main = c.args[0]
        self.others = c.args[1:]
        self.nroles = len(c.roles)
        self.arg_rows = c.arg_rows
        self.derived_main = derived_main  # (role, kind, of) depending on main alone
        self.derived_rest = derived_rest  # the rest, in ROLE_ORDER
        self.checks = checks  # layer-1 rows of c.rows_fast as (role a, role b, must touch)
        self.guards = guards  # rows without main: (role a, role b), must not hold main
        self.main_rows = main_rows  # (other role, ends touching) in template order
        self.pre = c.pre_derived
        # the common case: the only role bound per combination is ``touching: main``
        self.touch_main = derived_rest[0][0] if len(derived_rest) == 1 and \
            derived_rest[0][1:] == (TOUCHING, self.main) else -1


def pivot_of(action: Action) -> Pivot | None:
    """The :class:`Pivot` of ``action``, or ``None`` when its data lacks the property."""
    c = compiled(action)
    if not c.args or c.roles[c.args[0]] != "main" or "main" not in action.roles:
        return None
    kinds = {r: spec.kind for r, spec in action.roles.items()}
    if any(k not in _PIVOT_KINDS for k in kinds.values()):
        return None
    ix = c.index
    main_rows, guards, checks = [], [], []
    for ia, ib, first, last, _row in c.rows:
        if "A" in (first, last):
            return None
        if ix["main"] in (ia, ib):
            if ia == ib:
                return None
            main_rows.append((ib if ia == ix["main"] else ia, last == "T"))
        elif first == last and first in ("T", "N"):
            guards.append((ia, ib))
        else:
            return None
    for ia, ib, first, _last, _row in c.rows_fast:
        if first != "*":
            checks.append((ia, ib, first == "T"))
    code = {"rests_on": RESTS_ON, "ground": GROUND, "touching": TOUCHING}
    main_only = {ix["main"]}
    dm, dr = [], []
    for i, kind, of in c.derived:
        if kind != "touching" and of in main_only:
            main_only.add(i)
            dm.append((i, code[kind], of))
        else:
            dr.append((i, code[kind], of))
    return Pivot(c, tuple(dm), tuple(dr), tuple(checks), tuple(guards), tuple(main_rows))


_TUPLES: dict[int, tuple[int, ...]] = {}


def bits_tuple(mask: int) -> tuple[int, ...]:
    """``tuple(bits(mask))``, memoised (bindings repeat across states)."""
    t = _TUPLES.get(mask)
    if t is None:
        if len(_TUPLES) > 100_000:
            _TUPLES.clear()
        t = _TUPLES[mask] = tuple(bits(mask))
    return t
