"""Compile the ontology (and knowledge rules) to a PDDL domain, and a scene + goal to a problem.

The domain reproduces the native planner's semantics (:mod:`secplan.sec.engine`) exactly;
docs/pddl.md explains each part. In short:

* **State** - ``touching`` (stored both ways), ``absent``, ``inside`` (hidden object, holder),
  as in :class:`secplan.sec.state.State`. Statics: ``support``, ``lower`` (object order, for
  the engine's "lowest index" tie-breaks), ``first-lvl``/``next-lvl`` (level objects) and one
  ``kind-K`` predicate per kind the knowledge rules name.
* **Derived predicates** (axioms) for the level semantics of :mod:`secplan.sec.state`:
  ``reach ?x ?l`` (at most ``l`` touching steps from a support), ``level``, ``rests-on``,
  ``beside``, the structures ``s1``/``s2``/``s3``, ``below`` and ``ground-of``.
* **Actions** - one schema per intermediate action (the planner's steps) and one
  ``goal-<id>`` schema per action for the final target step, enabled by a problem fact
  ``(target-<id> ...)`` naming the goal's objects. Derived roles (``rests_on``, ``ground``,
  ``contents``, ``touching``) become membership formulas; layer 1, layer 2 and the knowledge
  rules (and ``same_support`` pairs: a common ``rests-on`` object) are preconditions; the SEC template's last keyframe becomes conditional effects in
  which a later template row overrides an earlier one, as the engine writes rows in order.
* **Effect check** - the engine refuses an action whose outcome leaves an object unsupported
  or gives main a structure Table 3.4 forbids. That is a property of the *next* state, so each
  action records its main (``last-main``) and allowed structures (``post-s1..3``), and the
  derived ``settled`` checks them; every action and the goal require ``settled``. A refused
  outcome is thus a dead end, and plan lengths equal the native ones action for action.

* **Goals** - a target action (above; goal ``(and (done) (settled))``), relations (goal: their
  derived-predicate literals and ``settled``, no target step), or a sequence of stages (stage
  objects, target facts carrying the stage and pieces, a staged ``goal-<id>`` that moves
  ``cur-stage`` on, a zero-cost ``pass-stage`` for relation stages); docs/pddl.md, "Relational
  and sequence goals".

UP 1.3 has no derived predicates, so this module writes the PDDL itself (the trees of
:mod:`secplan.pddl.formula`); native plans are checked on it through Fast Downward's trace
problem (:func:`secplan.pddl.validate.trace_problem`).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from secplan.pddl import formula as F
from secplan.pddl.names import NameMap, sanitise
from secplan.sec import kinds as K
from secplan.sec.engine import ROLE_ORDER
from secplan.sec.goal import (
    RELATIONS,
    AnyGoal,
    Goal,
    GoalSequence,
    Relation,
    RelationGoal,
    resolve_goal,
    stages_of,
)
from secplan.sec.ontology import Action, Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import bits, piece_name

from secplan.errors import InputError

OBJ, LVL, STG = "obj", "lvl", "stg"
PASS_STAGE = "pass-stage"  # the zero-cost bookkeeping step of sequence goals


@dataclass
class Derived:
    name: str
    params: tuple[tuple[str, str], ...]
    body: tuple


@dataclass
class Schema:
    """One PDDL action: an intermediate step, a ``goal-<id>`` target step, or (``action``
    ``None``) the bookkeeping step ``pass-stage`` of sequence goals, which costs nothing."""

    name: str
    action: Action | None
    is_goal: bool
    params: tuple[tuple[str, str], ...]  # (?var, type)
    roles: tuple[str, ...]  # role of each object parameter (args, then new pieces)
    pre: tuple  # a conjunction of literals
    effects: list  # flat: [(vars, condition (conjunction of literals), literal)]
    derived: list = field(default_factory=list)  # the complex parts of pre and effects


@dataclass
class Domain:
    name: str
    predicates: dict[str, tuple[str, ...]]
    derived: list[Derived]
    actions: list[Schema]
    kinds: dict[str, str]  # object kind -> predicate
    max_new: int
    knowledge: bool
    staged: bool = False  # target facts carry a stage; pass-stage; see compile_domain
    types: tuple[str, ...] = (OBJ, LVL)

    def all_derived(self) -> list[Derived]:
        return self.derived + [d for s in self.actions for d in s.derived]

    def schema(self, name: str) -> Schema:
        for s in self.actions:
            if s.name == name:
                return s
        raise KeyError(name)


@dataclass
class Problem:
    name: str
    domain: Domain
    objects: list[str]  # PDDL names, scene objects then pieces
    levels: list[str]
    init: set[tuple]  # ground atoms (pred, *args)
    goal: tuple
    names: NameMap
    target: Schema | None  # the last stage's target step (None when it is relations)
    target_args: tuple[str, ...]  # PDDL names, args then pieces (then stage objects)
    pieces: list[str] = field(default_factory=list)
    stages: list[CompiledStage] = field(default_factory=list)
    extra_objects: list[tuple[str, list[str]]] = field(default_factory=list)  # (type, names)


@dataclass
class CompiledStage:
    """One stage of the goal as the problem encodes it.

    ``obj`` is the stage object of a sequence (``stage0``, ...; ``None`` for a single goal);
    a target stage has its ``goal-<id>`` schema and the full argument list of that step
    (args, the pieces it makes, and for sequences the stage and the next stage); a relation
    stage has neither.
    """

    goal: Goal | RelationGoal
    obj: str | None = None
    schema: Schema | None = None
    step_args: tuple[str, ...] = ()
    pieces: list[str] = field(default_factory=list)


class _Fresh:
    def __init__(self) -> None:
        self.k = 0

    def __call__(self, stem: str = "u") -> str:
        self.k += 1
        return f"?{stem}{self.k}"


def _p(name: str) -> str:
    return name.replace("_", "-")


def kind_predicate(kind: str) -> str:
    return "kind-" + sanitise(kind)


# -- derived predicates -------------------------------------------------------------------------
def _derived() -> list[Derived]:
    a = F.atom
    x, y, z, g, h, l, p = "?x", "?y", "?z", "?g", "?h", "?l", "?p"
    present = F.neg(a("absent", x))
    reach = F.conj(present, F.disj(
        F.conj(a("support", x), a("first-lvl", l)),
        F.exists([(p, LVL)], F.conj(a("next-lvl", p, l), F.disj(
            a("reach", x, p),
            F.exists([(y, OBJ)], F.conj(a("touching", x, y), a("reach", y, p))))))))
    level = F.conj(a("reach", x, l), F.disj(
        a("first-lvl", l), F.exists([(p, LVL)], F.conj(a("next-lvl", p, l), F.neg(a("reach", x, p))))))
    rests = F.conj(a("touching", x, y), F.exists([(l, LVL), (p, LVL)], F.conj(
        a("next-lvl", p, l), a("level", x, l), a("level", y, p))))
    beside = F.conj(a("touching", x, y), F.exists([(l, LVL)], F.conj(a("level", x, l), a("level", y, l))))
    s2 = F.conj(F.neg(a("support", x)), F.exists([(y, OBJ)], F.conj(F.neg(a("support", y)), a("beside", x, y))))
    s3 = F.conj(F.neg(a("support", x)), F.exists([(y, OBJ)], a("rests-on", y, x)))
    s1 = F.conj(F.neg(a("support", x)), F.exists([(l, LVL)], a("level", x, l)),
                F.neg(a("s2", x)), F.neg(a("s3", x)))
    grounded = F.forall([(x, OBJ)], F.disj(a("absent", x), F.exists([(l, LVL)], a("reach", x, l))))
    below = F.disj(a("rests-on", x, g), F.exists([(z, OBJ)], F.conj(a("rests-on", x, z), a("below", z, g))))
    base = F.conj(a("support", g), F.neg(a("absent", g)), F.disj(F.eq(x, g), a("below", x, g)))
    ground = F.conj(a("base", x, g), F.neg(F.exists([(h, OBJ)], F.conj(a("lower", h, g), a("base", x, h)))))
    settled = F.conj(_PDDL["effect_grounded"](), _PDDL["effect_structure"]())
    xo, yo = ((x, OBJ),), ((x, OBJ), (y, OBJ))
    return [
        Derived("reach", ((x, OBJ), (l, LVL)), reach),
        Derived("level", ((x, OBJ), (l, LVL)), level),
        Derived("rests-on", yo, rests),
        Derived("beside", yo, beside),
        Derived("s2", xo, s2),
        Derived("s3", xo, s3),
        Derived("s1", xo, s1),
        Derived("grounded", (), grounded),
        Derived("below", ((x, OBJ), (g, OBJ)), below),
        Derived("base", ((x, OBJ), (g, OBJ)), base),
        Derived("ground-of", ((x, OBJ), (g, OBJ)), ground),
        Derived("settled", (), settled),
    ]


def relation_formula(name: str, *args: str) -> tuple:
    """The derived-predicate formula of a goal relation (:class:`secplan.sec.goal.Relation`),
    as :meth:`secplan.sec.task.RelationStage.literal_holds` reads it: ``on`` is ``rests-on``;
    ``beside`` is touching at the same level with neither a support; ``touching`` needs both
    present; ``inside`` the hidden-in fact; ``absent`` also holds for a piece not made yet
    (its object starts absent)."""
    a = F.atom
    if name == "on":
        return a("rests-on", *args)
    if name == "beside":
        x, y = args
        return F.conj(a("beside", x, y), F.neg(a("support", x)), F.neg(a("support", y)))
    if name == "touching":
        x, y = args
        return F.conj(a("touching", x, y), F.neg(a("absent", x)), F.neg(a("absent", y)))
    if name == "inside":
        return a("inside", *args)
    if name == "absent":
        return a("absent", *args)
    raise InputError(f"goal: unknown relation {name!r}")


def literal_formula(rel: Relation, names: NameMap) -> tuple:
    """A relation literal of the goal over the problem's object names."""
    f = relation_formula(rel.name, *[names.pddl(x) for x in rel.args])
    return f if rel.positive else F.neg(f)


def want_predicate(name: str, positive: bool) -> str:
    """The problem fact naming a literal of a relation stage: ``want-on``, ``want-not-on``."""
    return f"want-{name}" if positive else f"want-not-{name}"


def _unmet() -> Derived:
    """``(unmet ?s)``: some literal ``want-...`` of relation stage ``?s`` is false now."""
    s, parts = "?s", []
    for name, arity in RELATIONS.items():
        vs = [("?x", OBJ), ("?y", OBJ)][:arity]
        args = [v for v, _ in vs]
        holds = relation_formula(name, *args)
        parts.append(F.exists(vs, F.conj(F.atom(want_predicate(name, True), s, *args), F.neg(holds))))
        parts.append(F.exists(vs, F.conj(F.atom(want_predicate(name, False), s, *args), holds)))
    return Derived("unmet", ((s, STG),), F.disj(*parts))


def _pass_stage() -> Schema:
    """``pass-stage ?s ?t``: leave relation stage ``?s`` for ``?t`` once its relations hold
    (in a settled state). Cost 0: plan lengths count real actions only."""
    s, t = "?s", "?t"
    pre = F.conj(F.atom("cur-stage", s), F.atom("rel-stage", s), F.atom("next-stage", s, t),
                 F.atom("settled"), F.neg(F.atom("unmet", s)))
    effects = [((), F.TRUE, ("del", "cur-stage", (s,))), ((), F.TRUE, ("add", "cur-stage", (t,)))]
    return Schema(PASS_STAGE, None, False, ((s, STG), (t, STG)), (), pre, effects)


# -- roles ----------------------------------------------------------------------------------------
def bind_order(action: Action) -> list[str]:
    """Roles in the order :func:`secplan.sec.engine.bind` binds them."""
    order = list(action.args)
    for kind in ROLE_ORDER:
        order += [r for r, b in action.roles.items() if b.kind == kind]
    return order


class _Roles:
    """Membership formulas ``v in B[role]`` for one action, with parameters for args/pieces."""

    def __init__(self, action: Action, params: Mapping[str, str], fresh: _Fresh) -> None:
        self.action = action
        self.params = dict(params)
        self.fresh = fresh
        self.order = bind_order(action)
        self._pvals = set(self.params.values())

    def eq(self, a: str, b: str) -> tuple:
        """Equality that knows the parameters name distinct objects."""
        if a != b and a in self._pvals and b in self._pvals:
            return F.FALSE
        return F.eq(a, b)

    def is_single(self, role: str) -> bool:
        return role in self.params

    def _bound_before(self, role: str, of: str | None) -> bool:
        return of is not None and of in self.order and self.order.index(of) < self.order.index(role)

    def member(self, role: str, v: str) -> tuple:
        if role in self.params:
            return self.eq(v, self.params[role])
        spec = self.action.roles.get(role)
        if spec is None:
            return F.FALSE  # the hand or an unknown role binds nothing
        of = spec.of
        if not self._bound_before(role, of):
            return F.FALSE
        if spec.kind not in ("rests_on", "ground", "contents", "touching"):
            raise InputError(f"action {self.action.id}: cannot compile role {role} ({spec.kind})")
        return _PDDL[spec.kind](self, role, of, v)

    def _over(self, of: str, f) -> tuple:
        if of in self.params:
            return f(self.params[of])
        u = self.fresh()
        return F.exists([(u, OBJ)], F.conj(self.member(of, u), f(u)))

    def nonempty(self, role: str) -> tuple:
        if role in self.params:
            return F.TRUE
        v = self.fresh()
        return F.exists([(v, OBJ)], self.member(role, v))

    def quantify(self, role: str) -> tuple[str, list, tuple]:
        """(term, quantified vars, membership condition) to range over B[role]."""
        if role in self.params:
            return self.params[role], [], F.TRUE
        v = self.fresh(_p(role))
        return v, [(v, OBJ)], self.member(role, v)


# -- actions --------------------------------------------------------------------------------------
def _binding_pre(action: Action, R: _Roles) -> tuple:
    parts = []
    for role in R.order:
        spec = action.roles[role]
        if spec.kind in ("rests_on", "contents"):
            parts.append(F.label(f"binds-{_p(role)}", R.nonempty(role)))
        elif spec.kind == "ground":
            if spec.of is None or not R._bound_before(role, spec.of):
                return F.FALSE
            u, g = R.fresh(), R.fresh()
            parts.append(F.label(f"binds-{_p(spec.of)}", R.nonempty(spec.of)))
            has = F.exists([(g, OBJ)], F.atom("ground-of", u, g))
            parts.append(F.label(f"binds-{_p(role)}",
                                 F.forall([(u, OBJ)], F.implies(R.member(spec.of, u), has))))
    return F.conj(*parts)


def _layer1(action: Action, R: _Roles) -> tuple:
    """Layer 1: every row's first keyframe, for distinct objects of its two roles."""
    parts = []
    for row in action.rows:
        if row.involves_hand or row.first == "*":
            continue
        x, xv, xc = R.quantify(row.a)
        y, yv, yc = R.quantify(row.b)
        px, py = F.neg(F.atom("absent", x)), F.neg(F.atom("absent", y))
        touch = F.atom("touching", x, y)
        want = {"T": F.conj(px, py, touch), "N": F.conj(px, py, F.neg(touch)),
                "A": F.atom("absent", x)}[row.first]
        word = {"T": "touches", "N": "apart-from", "A": "absent-in"}[row.first]
        parts.append(F.label(f"start-{_p(row.a)}-{word}-{_p(row.b)}",
                             F.forall(xv + yv, F.implies(F.conj(xc, yc, F.neg(R.eq(x, y))), want))))
    return F.conj(*parts)


def _structure_ok(x: str, allowed: frozenset[int], post: bool = False) -> tuple:
    return F.conj(*[F.neg(F.atom(f"s{k}", x)) for k in (1, 2, 3) if k not in allowed])


def _layer2(action: Action, R: _Roles) -> tuple:
    """Layer 2: allowed structures of the ``structure_pre`` roles (supports, absent pass)."""
    parts = []
    for role, allowed in action.structure_pre.items():
        x, xv, xc = R.quantify(role)
        ok = F.disj(F.atom("support", x), F.atom("absent", x), _structure_ok(x, allowed))
        parts.append(F.label(f"{_p(role)}-structure-allowed", F.forall(xv, F.implies(xc, ok))))
    return F.conj(*parts)


def _same_support(action: Action, R: _Roles) -> tuple:
    """``same_support`` pairs: every object of one role and every other object of the other
    rest on a common object (the engine's layer-2 check of the same name)."""
    parts = []
    for a, b in action.same_support:
        x, xv, xc = R.quantify(a)
        y, yv, yc = R.quantify(b)
        z = R.fresh("z")
        common = F.exists([(z, OBJ)], F.conj(F.atom("rests-on", x, z), F.atom("rests-on", y, z)))
        parts.append(F.label(f"{_p(a)}-{_p(b)}-same-support",
                             F.forall(xv + yv, F.implies(F.conj(xc, yc, F.neg(R.eq(x, y))), common))))
    return F.conj(*parts)


def _is_kind(rule, o: str, kinds: Mapping[str, str]) -> tuple:
    return F.disj(*[F.atom(kinds[k], o) for k in rule.kinds])


def _kind_holds(rule, x: str, kinds: Mapping[str, str], fresh: _Fresh) -> tuple:
    """Knowledge ``kind``: x is of a listed kind."""
    return _is_kind(rule, x, kinds)


def _rests_on_kind_holds(rule, x: str, kinds: Mapping[str, str], fresh: _Fresh) -> tuple:
    """Knowledge ``rests_on_kind``: x rests on an object of a listed kind."""
    y = fresh()
    return F.exists([(y, OBJ)], F.conj(F.atom("rests-on", x, y), _is_kind(rule, y, kinds)))


def _contains_kind_holds(rule, x: str, kinds: Mapping[str, str], fresh: _Fresh) -> tuple:
    """Knowledge ``contains_kind``: an object of a listed kind on top of x or inside it."""
    y = fresh()
    return F.exists([(y, OBJ)], F.conj(
        F.disj(F.atom("rests-on", y, x), F.atom("inside", y, x)), _is_kind(rule, y, kinds)))


def _rule_holds(rule, x: str, kinds: Mapping[str, str], fresh: _Fresh) -> tuple:
    return _PDDL[rule.condition](rule, x, kinds, fresh)


def _knowledge_pre(action: Action, R: _Roles, knowledge, kinds) -> tuple:
    if knowledge is None:
        return F.TRUE
    parts = []
    for rule in knowledge.by_action.get(action.id, ()):
        if rule.role not in action.roles:
            continue
        x, xv, xc = R.quantify(rule.role)
        parts.append(F.label(f"rule-{sanitise(rule.id)}",
                             F.forall(xv, F.implies(xc, _rule_holds(rule, x, kinds, R.fresh)))))
    return F.conj(*parts)


def _effects(action: Action, R: _Roles) -> list:
    """The last keyframe as conditional effects; a later row overrides an earlier one."""
    rows = [r for r in action.rows if not r.involves_hand]

    def hides(row, x: str) -> tuple:
        y = R.fresh()
        return F.conj(R.member(row.a, x), F.exists([(y, OBJ)], F.conj(R.member(row.b, y), F.neg(R.eq(y, x)))))

    def affects(row, p: str, q: str) -> tuple:
        if row.last == "A":
            return F.disj(hides(row, p), hides(row, q))
        return F.disj(F.conj(R.member(row.a, p), R.member(row.b, q)),
                      F.conj(R.member(row.a, q), R.member(row.b, p)))

    def later_pair(i: int, p: str, q: str) -> tuple:
        return F.disj(*[affects(r, p, q) for r in rows[i + 1:]])

    def later_event(i: int, x: str) -> tuple:
        return F.disj(*[hides(r, x) for r in rows[i + 1:]])  # hides() = "x in a, some other y in b"

    effs: list = []
    for i, row in enumerate(rows):
        x, xv, xc = R.quantify(row.a)
        if row.last in ("T", "N"):
            y, yv, yc = R.quantify(row.b)
            cond = F.conj(xc, yc, F.neg(R.eq(x, y)), F.neg(later_pair(i, x, y)))
            kind = "add" if row.last == "T" else "del"
            effs += F.forall_eff(xv + yv, F.when(cond, [(kind, "touching", (x, y)), (kind, "touching", (y, x))]))
            # row.a objects appear (leave their holder) unless a later row hides them again
            yy = R.fresh()
            h = R.fresh("h")
            has_other = F.exists([(yy, OBJ)], F.conj(R.member(row.b, yy), F.neg(R.eq(yy, x))))
            econd = F.conj(xc, has_other, F.neg(later_event(i, x)))
            inner = [("del", "absent", (x,))] + F.forall_eff([(h, OBJ)], [("del", "inside", (x, h))])
            effs += F.forall_eff(xv, F.when(econd, inner))
        else:  # "A": x disappears inside y
            z, h = R.fresh("z"), R.fresh("h")
            yy = R.fresh()
            has_other = F.exists([(yy, OBJ)], F.conj(R.member(row.b, yy), F.neg(R.eq(yy, x))))
            clear = F.forall_eff([(z, OBJ)], F.when(
                F.conj(F.neg(R.eq(z, x)), F.neg(later_pair(i, x, z))),
                [("del", "touching", (x, z)), ("del", "touching", (z, x))]))
            if R.is_single(row.b):
                last_y = R.eq(h, R.params[row.b])
            else:
                y2 = R.fresh()
                last_y = F.conj(R.member(row.b, h), F.neg(R.eq(h, x)), F.neg(F.exists([(y2, OBJ)], F.conj(
                    R.member(row.b, y2), F.neg(R.eq(y2, x)), F.atom("lower", h, y2)))))
            hold = F.forall_eff([(h, OBJ)], F.when(F.neg(last_y), [("del", "inside", (x, h))])
                                + F.when(last_y, [("add", "inside", (x, h))]))
            effs += F.forall_eff(xv, F.when(F.conj(xc, has_other), clear))
            effs += F.forall_eff(xv, F.when(F.conj(xc, has_other, F.neg(later_event(i, x))),
                                            [("add", "absent", (x,))] + hold))
    return effs


def _record_main(action: Action, R: _Roles) -> list:
    """Bookkeeping for the effect check in the next state: ``last-main`` and ``post-s1..3``."""
    effs: list = []
    main = R.params["main"]
    z = R.fresh("z")
    effs += F.forall_eff([(z, OBJ)], F.when(F.neg(R.eq(z, main)), [("del", "last-main", (z,))]))
    effs.append(("add", "last-main", (main,)))
    for k in (1, 2, 3):
        effs.append(("add" if k in action.structure_post else "del", f"post-s{k}", ()))
    return effs


def _schema(action: Action, is_goal: bool, knowledge, kinds, staged: bool = False) -> Schema:
    """The PDDL action of ``action``: an intermediate step, or (``is_goal``) its target step.

    A staged target step (sequence goals) takes two more parameters, the stage it completes
    and the next one: it needs ``(cur-stage ?stg)`` and ``(target-<id> ?stg args pieces)`` and
    moves ``cur-stage`` on instead of adding ``done``.
    """
    fresh = _Fresh()
    new_roles = [r for r in bind_order(action) if action.roles[r].kind == "new"]
    if new_roles and not is_goal:
        raise InputError(f"action {action.id}: intermediate actions cannot create pieces "
                         "(role kind 'new'); set intermediate: false")
    for r in new_roles:
        if action.roles[r].of not in action.args:
            raise InputError(f"action {action.id}: new piece {r} must be made from an argument role")
    roles = tuple(action.args) + tuple(new_roles)
    params = {r: f"?{_p(r)}" for r in roles}
    R = _Roles(action, params, fresh)
    pre = []
    stage_params: tuple[tuple[str, str], ...] = ()
    if is_goal and staged:
        stage_params = (("?stg", STG), ("?stg-next", STG))
        pre += [F.atom("cur-stage", "?stg"), F.atom("next-stage", "?stg", "?stg-next"),
                F.atom(f"target-{action.id}", "?stg", *[params[r] for r in roles])]
    elif is_goal:
        pre.append(F.atom(f"target-{action.id}", *[params[r] for r in action.args]))
        pre += _PDDL["new"](params, new_roles)
    pre += [F.atom("settled"), F.neg(F.atom("done"))]
    pre += _PDDL["arguments"](action, params)
    pre += [_binding_pre(action, R), _PDDL["layer1"](action, R), _PDDL["structure_pre"](action, R),
            _PDDL["same_support"](action, R), _knowledge_pre(action, R, knowledge, kinds)]
    effects = _PDDL["effect"](action, R) + _record_main(action, R)
    if is_goal and staged:
        effects += [("del", "cur-stage", ("?stg",)), ("add", "cur-stage", ("?stg-next",))]
    elif is_goal:
        effects.append(("add", "done", ()))
    name = f"goal-{action.id}" if is_goal else action.id
    order = [params[r] for r in roles]
    ax = F.Axiomatizer(name)
    pre_f = ax.literalize(F.conj(*pre), order)
    flat = [(vs, ax.literalize(c, order + [v for v, _ in vs], _effect_label(lit)), lit)
            for vs, c, lit in F.flatten_effects(effects)]
    extra = [Derived(n, ps, body) for n, ps, body in ax.defs]
    return Schema(name, action, is_goal, tuple((params[r], OBJ) for r in roles) + stage_params,
                  roles, pre_f, flat, extra)


def _effect_label(lit: tuple) -> str:
    """The name of an effect's condition: ``when-del-touching-main-primary`` (the effect and
    the roles its arguments range over)."""
    kind, pred, args = lit
    roles = ["".join(c for c in a.lstrip("?") if not c.isdigit()) or "x" for a in args]
    return "-".join(["when", kind, pred, *roles])


def compile_domain(ontology: Ontology, knowledge=None, *, goals: Sequence[str] | None = None,
                   staged: bool = False) -> Domain:
    """The PDDL domain of ``ontology`` (and ``knowledge`` rules, if given).

    ``goals`` limits the ``goal-<id>`` schemas to those action ids (a problem needs one per
    target; a relational goal none); ``None`` keeps one per action, for ``secplan pddl export
    --domain-only``. ``staged`` (sequence goals) adds the stage type ``stg``, the facts
    ``cur-stage``, ``next-stage``, ``rel-stage`` and ``want-<relation>`` /
    ``want-not-<relation>``, the derived ``unmet ?s`` and the zero-cost ``pass-stage``; target
    facts then carry the stage and the pieces (docs/pddl.md, "Relational and sequence goals").
    """
    kinds: dict[str, str] = {}
    if knowledge is not None:
        for rule in knowledge.rules:
            for k in rule.kinds:
                kinds.setdefault(k, kind_predicate(k))
    actions = [_schema(a, False, knowledge, kinds) for a in ontology.intermediate()]
    wanted = [a for a in ontology if goals is None or a.id in goals]
    actions += [_schema(a, True, knowledge, kinds, staged) for a in wanted]
    if staged:
        actions.append(_pass_stage())
    max_new = max([sum(1 for b in a.roles.values() if b.kind == "new") for a in ontology] + [0])
    preds: dict[str, tuple[str, ...]] = {
        "touching": (OBJ, OBJ), "absent": (OBJ,), "inside": (OBJ, OBJ), "support": (OBJ,),
        "lower": (OBJ, OBJ), "first-lvl": (LVL,), "next-lvl": (LVL, LVL), "last-main": (OBJ,),
        "post-s1": (), "post-s2": (), "post-s3": (), "done": (),
    }
    for k in range(1, max_new + 1):
        preds[f"fresh{k}"] = (OBJ,)
    for a in wanted:
        if staged:
            n_new = sum(1 for b in a.roles.values() if b.kind == "new")
            preds[f"target-{a.id}"] = (STG,) + (OBJ,) * (len(a.args) + n_new)
        else:
            preds[f"target-{a.id}"] = (OBJ,) * len(a.args)
    if staged:
        preds.update({"cur-stage": (STG,), "next-stage": (STG, STG), "rel-stage": (STG,)})
        for name, arity in RELATIONS.items():
            for positive in (True, False):
                preds[want_predicate(name, positive)] = (STG,) + (OBJ,) * arity
    for pred in sorted(set(kinds.values())):
        preds[pred] = (OBJ,)
    derived = _derived() + ([_unmet()] if staged else [])
    return Domain("secplan" + ("-knowledge" if knowledge is not None else ""), preds, derived,
                  actions, kinds, max_new, knowledge is not None, staged,
                  (OBJ, LVL, STG) if staged else (OBJ, LVL))


@dataclass
class ProblemNames:
    """The objects of a problem: scene objects, the pieces the goal's targets make (named and
    ordered as the engine names and appends them), and their PDDL names."""

    scene: list[str]
    pieces: list[tuple[str, str]]  # (piece, parent) in the order the targets make them
    stage_pieces: list[list[str]]  # the pieces each stage's target makes
    levels: list[str]
    stages: list[str]  # stage objects of a sequence goal (empty otherwise)
    names: NameMap


def problem_names(scene: Scene, goal: AnyGoal) -> ProblemNames:
    """Object names of the problem of ``scene`` and ``goal`` (shared by
    :func:`compile_problem` and :func:`secplan.pddl.validate.simulate_plan`, which rebuilds the
    map from the scene). A sequence has one stage object per stage, and one more when the last
    stage is a target (the stage after it); for goals other than a single target the PDDL
    names of objects keep clear of the level and stage objects."""
    scene_names = list(scene.world.names)
    stages = stages_of(goal)
    count: dict[str, int] = {}
    pieces: list[tuple[str, str]] = []
    per_stage: list[list[str]] = []
    for st in stages:
        made: list[str] = []
        if isinstance(st, Goal):
            for r in bind_order(st.action):
                if st.action.roles[r].kind != "new":
                    continue
                parent = st.args[st.action.roles[r].of]
                count[parent] = count.get(parent, 0) + 1
                pname = piece_name(parent, count[parent])
                if pname in scene_names:
                    raise InputError(f"the scene already has an object named {pname!r}, the name "
                                     f"of the piece {st.action.id} would make")
                pieces.append((pname, parent))
                made.append(pname)
        per_stage.append(made)
    all_names = scene_names + [p for p, _ in pieces]
    levels = [f"l{k}" for k in range(max(1, len(all_names)))]
    if isinstance(goal, Goal):
        return ProblemNames(scene_names, pieces, per_stage, levels, [], NameMap(all_names))
    stage_objs: list[str] = []
    if isinstance(goal, GoalSequence):
        stage_objs = [f"stage{k}" for k in range(len(stages) + isinstance(stages[-1], Goal))]
    return ProblemNames(scene_names, pieces, per_stage, levels, stage_objs,
                        NameMap(all_names, taken=levels + stage_objs))


def compile_problem(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology, knowledge=None,
                    domain: Domain | None = None) -> Problem:
    """The PDDL problem of ``scene`` and ``goal`` (compiles the domain if not given).

    ``goal`` is any goal form :func:`secplan.sec.goal.resolve_goal` takes: a target action
    (goal ``(and (done) (settled))``), relations (goal: their derived-predicate literals and
    ``settled``; no target step) or a sequence of stages (stage objects and facts; goal: the
    last stage reached, its relations if it is a relation stage, and ``settled``).
    """
    world, state = scene.world, scene.state
    if state.origin:
        raise InputError("scenes with pieces made during planning cannot be exported")
    goal = resolve_goal(scene, goal, ontology)
    stages = stages_of(goal)
    staged = isinstance(goal, GoalSequence)
    if domain is None:
        ids = list(dict.fromkeys(st.action.id for st in stages if isinstance(st, Goal)))
        domain = compile_domain(ontology, knowledge, goals=ids, staged=staged)
    pn = problem_names(scene, goal)
    names, scene_names, levels = pn.names, pn.scene, pn.levels
    objs = [names.pddl(n) for n in scene_names + [p for p, _ in pn.pieces]]
    n = len(objs)
    init: set[tuple] = set()
    for i in range(len(scene_names)):
        for j in bits(state.adj[i]):
            init.add(("touching", objs[i], objs[j]))
        if state.absent >> i & 1:
            init.add(("absent", objs[i]))
        if world.is_support(i):
            init.add(("support", objs[i]))
    for hidden, holder in state.inside:
        init.add(("inside", objs[hidden], objs[holder]))
    for i, j in itertools.combinations(range(n), 2):
        init.add(("lower", objs[i], objs[j]))
    init.add(("first-lvl", levels[0]))
    for a, b in zip(levels, levels[1:]):
        init.add(("next-lvl", a, b))
    kind_of = {objs[i]: world.kinds[i] for i in range(len(scene_names))}
    for pname, parent in pn.pieces:
        p = names.pddl(pname)
        init.add(("absent", p))
        kind_of[p] = kind_of[names.pddl(parent)]
    for o, kind in kind_of.items():
        if kind in domain.kinds:
            init.add((domain.kinds[kind], o))
    pieces = [names.pddl(p) for p, _ in pn.pieces]
    pname = sanitise(scene.name or "scene")
    if isinstance(goal, Goal):
        action = goal.action
        target = domain.schema(f"goal-{action.id}")
        for k, p in enumerate(pieces, 1):
            init.add((f"fresh{k}", p))
        args = tuple(names.pddl(goal.args[r]) for r in action.args)
        init.add((f"target-{action.id}",) + args)
        gf = F.conj(F.atom("done"), F.atom("settled"))
        stage = CompiledStage(goal, None, target, args + tuple(pieces), list(pieces))
        return Problem(pname, domain, objs, levels, init, gf, names, target,
                       args + tuple(pieces), pieces, [stage])
    so = pn.stages
    if staged:
        init.add(("cur-stage", so[0]))
        for a, b in zip(so, so[1:]):
            init.add(("next-stage", a, b))
    compiled_stages: list[CompiledStage] = []
    for k, st in enumerate(stages):
        obj = so[k] if staged else None
        made = [names.pddl(p) for p in pn.stage_pieces[k]]
        if isinstance(st, Goal):
            schema = domain.schema(f"goal-{st.action.id}")
            args = tuple(names.pddl(st.args[r]) for r in st.action.args) + tuple(made)
            init.add((f"target-{st.action.id}", obj) + args)
            compiled_stages.append(CompiledStage(st, obj, schema, args + (obj, so[k + 1]), made))
            continue
        if k < len(stages) - 1:  # passed by pass-stage; the last stage's relations are the goal
            init.add(("rel-stage", obj))
            for rel in st.relations:
                init.add((want_predicate(rel.name, rel.positive), obj)
                         + tuple(names.pddl(a) for a in rel.args))
        compiled_stages.append(CompiledStage(st, obj))
    last = stages[-1]
    parts = [F.atom("cur-stage", so[-1])] if staged else []
    if isinstance(last, RelationGoal):
        parts += [literal_formula(rel, names) for rel in last.relations]
    parts.append(F.atom("settled"))
    end = compiled_stages[-1]
    return Problem(pname, domain, objs, levels, init, F.conj(*parts), names, end.schema,
                   end.step_args, pieces, compiled_stages, [(STG, so)] if staged else [])


# -- the kinds (secplan.sec.kinds): this translation's implementation of each -------------------
def _argument_pre(action: Action, params: Mapping[str, str]) -> list:
    """Arguments present, distinct, and no support unless the role is ``arg_or_support``."""
    pre = []
    for i, r in enumerate(action.args):
        p = params[r]
        pre.append(F.neg(F.atom("absent", p)))
        if action.roles[r].kind != "arg_or_support":
            pre.append(F.neg(F.atom("support", p)))
        for r2 in action.args[:i]:
            pre.append(F.neg(F.eq(p, params[r2])))
    return pre


def _fresh_pre(params: Mapping[str, str], new_roles: Sequence[str]) -> list:
    """A target step's new pieces are the problem's next pieces (``fresh<k>`` facts)."""
    return [F.atom(f"fresh{k}", params[r]) for k, r in enumerate(new_roles, 1)]


def _member_via(rel: str):
    def member(R: _Roles, role: str, of: str, v: str) -> tuple:
        return R._over(of, lambda u: F.atom(rel, u, v))
    member.__doc__ = f"``v`` in the role: ``({rel} u v)`` for some u of the base role."
    return member


def _member_contents(R: _Roles, role: str, of: str, v: str) -> tuple:
    """``v`` in a ``contents`` role: hidden inside an object of the base role."""
    return R._over(of, lambda u: F.atom("inside", v, u))


def _member_touching(R: _Roles, role: str, of: str, v: str) -> tuple:
    """``v`` in a ``touching`` role: touches the base role, held by no earlier role."""
    taken = [r for r in R.order[: R.order.index(role)]]
    return F.conj(R._over(of, lambda u: F.atom("touching", u, v)),
                  *[F.neg(R.member(r, v)) for r in taken])


def _settled_grounded() -> tuple:
    """``settled``'s first part: every present object reaches a support (``grounded``)."""
    return F.atom("grounded")


def _settled_structure() -> tuple:
    """``settled``'s second part: the last main is absent or in a structure its action allows
    (``last-main``, ``post-s1..3``, written by :func:`_record_main`)."""
    a, x = F.atom, "?x"
    post = F.conj(*[F.implies(a(f"s{k}", x), a(f"post-s{k}")) for k in (1, 2, 3)])
    return F.forall([(x, OBJ)], F.disj(F.neg(a("last-main", x)), a("absent", x), post))


def _binds_nothing(R: _Roles, role: str, of: str, v: str) -> tuple:
    return F.FALSE


def _true(*_args) -> tuple:
    return F.TRUE


def _nothing(*_args) -> list:
    return []


_PDDL = K.table("pddl")
for _kind, _impl, _removed in (
        ("arguments", _argument_pre, _nothing),
        ("rests_on", _member_via("rests-on"), _binds_nothing),
        ("ground", _member_via("ground-of"), _binds_nothing),
        ("contents", _member_contents, _binds_nothing),
        ("new", _fresh_pre, _nothing),
        ("touching", _member_touching, _binds_nothing),
        ("layer1", _layer1, _true),
        ("structure_pre", _layer2, _true),
        ("same_support", _same_support, _true),
        ("kind", _kind_holds, _true),
        ("rests_on_kind", _rests_on_kind_holds, _true),
        ("contains_kind", _contains_kind_holds, _true),
        ("effect", _effects, _nothing),
        ("effect_grounded", _settled_grounded, _true),
        ("effect_structure", _settled_structure, _true)):
    K.implement("pddl", _kind, removed=_removed)(_impl)


# -- writing ----------------------------------------------------------------------------------------
COST_PER_STEP = 1000  # dominates: plans are compared by length first


def action_cost(action: Action) -> int:
    """Action cost in the generated domain: ``1000 + action number``.

    Any plan's cost divided by 1000 is its length (at most a few dozen steps of at most ~100),
    so optimal-cost plans are shortest plans; among equally short ones a PDDL planner then
    prefers lower action numbers, the native planner's action tie-break (e.g. put_on_top, 23,
    over push_on_top, 24). The native ranking's other criteria (changed relations, object ids)
    are not encoded, so equal-length plans may still differ.
    """
    return COST_PER_STEP + action.number


def schema_cost(schema: Schema) -> int:
    """Cost of a schema's steps: :func:`action_cost`, or 0 for bookkeeping (``pass-stage``)."""
    return 0 if schema.action is None else action_cost(schema.action)


def real_length(steps: Sequence[Sequence[str]]) -> int:
    """Actions in a PDDL plan, bookkeeping steps not counted: the native plan length."""
    return sum(1 for st in steps if st[0].lower() != PASS_STAGE)


def domain_pddl(domain: Domain) -> str:
    """``domain.pddl`` text."""
    out = [f"; generated by secplan from the ontology{' and knowledge rules' if domain.knowledge else ''}",
           f"(define (domain {domain.name})",
           "  (:requirements :typing :equality :negative-preconditions :disjunctive-preconditions",
           "                 :quantified-preconditions :conditional-effects :derived-predicates",
           "                 :action-costs)",
           f"  (:types {' '.join(domain.types)})", "  (:predicates"]
    for name, types in domain.predicates.items():
        ps = " ".join(f"?a{k} - {t}" for k, t in enumerate(types))
        out.append(f"    ({name}{' ' + ps if ps else ''})")
    out.append("    ; derived predicates")
    for d in domain.all_derived():
        ps = " ".join(f"{v} - {t}" for v, t in d.params)
        out.append(f"    ({d.name}{' ' + ps if ps else ''})")
    out.append("  )")
    out.append("  (:functions (total-cost) - number)")
    for d in domain.all_derived():
        ps = " ".join(f"{v} - {t}" for v, t in d.params)
        out.append(f"  (:derived ({d.name}{' ' + ps if ps else ''})")
        body = F.pddl_wrapped(d.body, 4, close=1)
        body[-1] += ")"
        out += body
    for s in domain.actions:
        ps = " ".join(f"{v} - {t}" for v, t in s.params)
        out.append("")
        if s.action is None:
            out.append(f"  ; {s.name}: bookkeeping, cost 0")
        else:
            a = s.action
            out.append(f"  ; {a.id} (action {a.number}, {a.name}): {a.signature()}"
                       + (" - the target step" if s.is_goal else ""))
        out += [f"  (:action {s.name}", f"    :parameters ({ps})", "    :precondition"]
        out += F.pddl_wrapped(s.pre, 6)
        out.append("    :effect (and")
        for vs, cond, lit in s.effects:
            out += F.pddl_wrapped(_flat_formula(vs, cond, lit), 6)
        out.append(f"      (increase (total-cost) {schema_cost(s)})))")
    out.append(")")
    return "\n".join(out) + "\n"


def _flat_formula(vs, cond, lit) -> tuple:
    """One flat effect as a tree :func:`secplan.pddl.formula.pddl_wrapped` can print: the
    effect literal as an atom (a delete as its negation), under ``when`` and ``forall``."""
    kind, pred, args = lit
    e = F.atom(pred, *args) if kind == "add" else ("not", F.atom(pred, *args))
    if cond != F.TRUE:
        e = ("when", cond, e)
    if vs:
        e = ("forall", tuple(vs), e)
    return e


def problem_pddl(problem: Problem) -> str:
    """``problem.pddl`` text (the name map as comments)."""
    out = [f"; generated by secplan: {problem.name}"]
    for orig, ident in problem.names.to_pddl.items():
        out.append(f"; name {ident} {orig}")
    out += [f"(define (problem {problem.name})", f"  (:domain {problem.domain.name})",
            "  (:objects"]
    for group, t in [(problem.objects, OBJ), (problem.levels, LVL)] + \
            [(g, t) for t, g in problem.extra_objects]:
        line = "   "
        for o in list(group) + [f"- {t}"]:
            if len(line) + 1 + len(o) > 120:
                out.append(line)
                line = "   "
            line += " " + o
        out.append(line)
    out[-1] += ")"
    out.append("  (:init")
    for fact in sorted(problem.init):
        out.append(f"    ({' '.join(fact)})")
    out.append("    (= (total-cost) 0)")
    goal = f"  (:goal {F.pddl(problem.goal)})"
    if len(goal) <= 120:
        out += ["  )", goal]
    else:
        out += ["  )", "  (:goal"] + F.pddl_wrapped(problem.goal, 4, close=1)
        out[-1] += ")"
    out += ["  (:metric minimize (total-cost))", ")"]
    return "\n".join(out) + "\n"
