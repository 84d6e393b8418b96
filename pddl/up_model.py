"""A unified-planning model of the SEC domain: levels as state, no derived predicates.

The derived-predicate PDDL (:mod:`secplan.pddl.compile`) recomputes every object's level
(its distance from the supports) in every state by axioms, because an action could in
principle change the level of anything. In the shipped ontology it cannot: every action the
planner uses forbids structure 3 for its main object (nothing rests on main), so only main's
level moves, and the levels of objects that appear (a bottle's content, a cut piece). Where
:func:`locality` proves that for the ontology in use (overlays included), the task is built as
a :class:`unified_planning.model.Problem` whose state holds the levels (``lvl ?x ?l``) and the
ground support under every object (``gnd ?x ?g``); each action updates them for the moved
objects with conditional effects computed from the current state. There are no recomputation
steps, so plans are the native plans action for action; the engine's outcome check (nothing
floats, main ends in a structure Table 3.4 allows) becomes a precondition, because with
locality the outcome's levels are a formula of the current state. docs/pddl.md ("The UP
model") gives the argument and the limits; where the check fails, :func:`to_up` returns the
derived-predicate PDDL problem and a one-line reason.

The model covers single target goals (relations and stage sequences fall back) and the
knowledge rules.
"""

from __future__ import annotations

import itertools
from collections.abc import Collection, Sequence
from dataclasses import dataclass, field
from types import SimpleNamespace

from secplan.pddl.compile import Problem as PddlProblem
from secplan.pddl.compile import action_cost, bind_order, compile_problem, problem_names
from secplan.pddl.names import sanitise
from secplan.sec import kinds as K
from secplan.sec.goal import Goal, resolve_goal
from secplan.sec.ontology import Action, Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, State, World, bits

# -- the locality check ---------------------------------------------------------------------------
UNIFORM = ("arg", "arg_or_support", "rests_on", "ground")  # roles whose members share one level


@dataclass(frozen=True)
class _Iv:
    """Possible levels of a role's members relative to main's level ``L`` (None: unbounded)."""

    lo: int | None
    hi: int | None

    @property
    def bounded(self) -> bool:
        return self.lo is not None and self.hi is not None


def _appearing(action: Action) -> list[str]:
    """Roles whose objects are absent before the action: ``contents`` and ``new`` roles."""
    return [r for r, b in action.roles.items() if b.kind in ("contents", "new")]


def _intervals(action: Action) -> dict[str, _Iv]:
    """Level intervals of the roles in the state before the action, relative to main's level.

    main is at 0; what main rests on at -1; what touches main at -1..0 (structure 3 is
    forbidden); a role resting on a role of interval I at I-1; an argument touching a role of
    known interval (a first-keyframe ``T`` row) within one level of it. The rest is unbounded.
    """
    iv: dict[str, _Iv] = {"main": _Iv(0, 0)}
    for _ in range(len(action.roles) + 1):
        for role, b in action.roles.items():
            if role in iv and iv[role].bounded:
                continue
            if b.kind == "rests_on" and b.of in iv and iv[b.of].bounded:
                iv[role] = _Iv(iv[b.of].lo - 1, iv[b.of].hi - 1)
            elif b.kind == "touching" and b.of == "main":
                iv[role] = _Iv(-1, 0)
            elif b.kind in ("arg", "arg_or_support"):
                for row in action.rows:
                    if row.involves_hand or row.first != "T" or role not in (row.a, row.b):
                        continue
                    other = row.b if row.a == role else row.a
                    if other in iv and iv[other].bounded:
                        cand = _Iv(iv[other].lo - 1, iv[other].hi + 1)
                        cur = iv.get(role)
                        if cur is None or not cur.bounded:
                            iv[role] = cand
                        else:
                            iv[role] = _Iv(max(cur.lo, cand.lo), min(cur.hi, cand.hi))
    return iv


def _final_rows(action: Action, x: str) -> dict[str, str]:
    """For role ``x``: the last value (T/N) template rows leave between x and each other role."""
    out: dict[str, str] = {}
    for row in action.rows:
        if row.involves_hand or x not in (row.a, row.b) or row.a == row.b:
            continue
        out[row.b if row.a == x else row.a] = row.last
    return out


def action_locality(action: Action) -> str | None:
    """Why ``action`` is not local (None when it is): see :func:`locality`."""
    if "main" not in action.roles:
        return f"{action.id} has no main role"
    if not _appearing(action) and all(r.involves_hand or (r.first == r.last and r.first in "TN")
                                      for r in action.rows):
        return None  # changes no relation (punch, stir, ...): no level moves
    pre = action.structure_pre.get("main")
    if pre is None or 3 in pre:
        return f"{action.id} allows structure 3 for main (something may rest on the moved object)"
    appear = _appearing(action)
    if len(appear) > 1:
        return f"{action.id} makes objects of more than one role appear"
    for row in action.rows:
        if row.involves_hand:
            continue
        if row.last == "A" and row.first != "A":
            return f"{action.id} hides {row.a} (row {row.a}-{row.b} ends in A)"
        if row.b in appear and row.first == "A":
            return f"{action.id}: appearing role {row.b} is the second role of row {row.a}-{row.b}"
        changes = row.first != row.last or row.first == "*"
        if changes and "main" not in (row.a, row.b) and not (set(appear) & {row.a, row.b}):
            return f"{action.id} changes row {row.a}-{row.b}, which involves neither main nor an appearing object"
    for p in appear:
        if any(not row.involves_hand and p in (row.a, row.b) and row.first != "A"
               for row in action.rows):
            return f"{action.id}: appearing role {p} has a row that does not start in A"
    iv = _intervals(action)
    kinds = {r: b.kind for r, b in action.roles.items()}
    # main's neighbours after the action: roles whose last main row ends T, and the objects
    # that touched main before unless a `touching: main` role's row clears them
    fin = _final_rows(action, "main")
    groups = [r for r, v in fin.items() if v == "T"]
    cleared = any(kinds.get(r) == "touching" and action.roles[r].of == "main" and v == "N"
                  for r, v in fin.items())
    if not cleared:
        groups.append("<touching main>")
        iv["<touching main>"] = _Iv(-1, 0)
    else:  # neighbours kept because they sit in roles with no row to main
        groups += [r for r in action.roles if r != "main" and r not in fin and r not in appear]
    main_groups = [g for g in groups if g not in appear]
    why = _spread(action, "main", main_groups, iv, kinds)
    if why:
        return why
    # main's new level (relative), from its non-appearing neighbours
    lo = [iv[g].lo for g in main_groups if g in iv and iv[g].bounded]
    for p in appear:
        pfin = _final_rows(action, p)
        pg = [r for r, v in pfin.items() if v == "T"]
        if "main" in pg:
            if not lo or len(lo) != len(main_groups):
                return f"{action.id}: {p} appears next to main, whose new level is not bounded"
            iv["<main after>"] = _Iv(1 + min(lo), 1 + min(iv[g].hi for g in main_groups))
            pg = ["<main after>" if g == "main" else g for g in pg]
        why = _spread(action, p, pg, iv, kinds)
        if why:
            return why
    return None


def _spread(action: Action, who: str, groups: Sequence[str], iv: dict[str, _Iv],
            kinds: dict[str, str]) -> str | None:
    """The neighbours ``who`` has after the action lie within two levels of each other (so no
    other object finds a shorter way to a support through it): one level-uniform role, or
    roles whose relative intervals span at most two levels."""
    if len(groups) <= 1 and (not groups or kinds.get(groups[0]) in UNIFORM or groups[0] == "main"
                             or groups[0].startswith("<main")):
        return None
    ivs = [iv.get(g) for g in groups]
    if any(v is None or not v.bounded for v in ivs):
        return (f"{action.id}: the neighbours of {who} after the action ({', '.join(groups)}) "
                "have unbounded levels")
    if max(v.hi for v in ivs) - min(v.lo for v in ivs) > 2:
        return (f"{action.id}: the neighbours of {who} after the action ({', '.join(groups)}) "
                "may lie more than two levels apart")
    return None


def locality(actions: Sequence[Action]) -> str | None:
    """None when every action in ``actions`` is *local* - it changes the level of its main object
    and of the objects it makes appear, and nothing else - else the first reason it is not.

    Sufficient conditions, checked on the data (an action that changes no relation passes at
    once): main forbids structure 3 (nothing rests on it,
    so no other level depends on it); no row hides an object; every row that changes a relation
    involves main or the (single) appearing role; and main's neighbours after the action, and the
    appearing objects', lie within two levels of each other (level intervals of the roles, from
    the bindings and the first keyframe), so no object gets a shorter way to a support.
    """
    for a in actions:
        why = action_locality(a)
        if why:
            return why
    return None


# -- the UP problem -------------------------------------------------------------------------------
@dataclass
class UPTask:
    """The UP model of one problem, and the names that map native plans onto it."""

    problem: object  # unified_planning.model.Problem
    names: object  # secplan.pddl.names.NameMap (scene name -> UP object name)
    target: str  # the target step's action name, 'goal_<id>'
    target_args: tuple[str, ...]  # its arguments: the goal's objects and the pieces it makes
    actions: dict[str, Action] = field(default_factory=dict)  # UP action name -> ontology action
    omitted: list[str] = field(default_factory=list)  # intermediate actions that never apply here


@dataclass
class Fallback:
    """The check failed: the derived-predicate PDDL problem, and why."""

    reason: str
    pddl: PddlProblem | None = None


def to_up(scene: Scene, goal, ontology: Ontology | None = None, knowledge=None,
          actions: Collection[str] | None = None) -> UPTask | Fallback:
    """The UP model of ``scene`` and ``goal`` when :func:`locality` proves it exact, else a
    :class:`Fallback` with the derived-predicate PDDL problem and a one-line reason.

    ``actions`` restricts the model's intermediate actions to those ids (default: all). A plan
    that uses only them is a plan of the restricted model exactly when it is one of the whole
    model (each step is checked against its own schema; the others play no part), and UP's
    validator spends most of its time walking every schema of the problem (its ``kind``, its
    static fluents), so the cross-check (``crosscheck.check_case``) validates each native plan
    on the model of the plan's own actions. The locality check still runs over the whole
    ontology in use."""
    from secplan.sec.ontology import load_ontology

    onto = ontology if ontology is not None else load_ontology()
    g = resolve_goal(scene, goal, onto)

    def fallback(reason: str) -> Fallback:
        return Fallback(reason, compile_problem(scene, g, onto, knowledge))

    if not isinstance(g, Goal):
        return fallback("the UP model covers single target goals; relations and sequences use the "
                        "derived-predicate PDDL")
    if scene.state.origin:
        return fallback("scenes with pieces made during planning cannot be exported")
    inter = list(onto.intermediate())
    if any(b.kind == "new" for a in inter for b in a.roles.values()):
        return fallback("an intermediate action creates pieces")
    why = locality(inter + ([g.action] if g.action not in inter else []))
    if why:
        return fallback(why)
    keep = None if actions is None else set(actions)
    task = _Builder(scene, g, onto, knowledge, keep).build()
    # what the native planner needs and the model cannot give back (secplan.pddl.up_engine)
    task.problem.secplan_origin = (scene, g, onto, knowledge, task)
    return task


def initial_facts(state: State, world: World) -> list[tuple]:
    """The true state fluents of the model's initial state for ``state``: ``("touching", i, j)``
    (both directions), ``("absent", i)``, ``("inside", hidden, holder)``, ``(k, i)`` for level
    fluent ``lvl<k>(i)`` and ``("gnd", i, g)``; objects by scene index. The levels and grounds
    are derived (``Analysis``), so anyone who changes the touching relations (the UP
    replanner, ``secplan.pddl.up_engine``) rewrites them from here."""
    an = Analysis(state, world.supports)
    out: list[tuple] = []
    for i in range(len(state.adj)):
        out += [("touching", i, j) for j in bits(state.adj[i])]
        if state.absent >> i & 1:
            out.append(("absent", i))
        else:
            out.append((an.level[i], i))
            gi = an.ground(i)
            if gi >= 0:
                out.append(("gnd", i, gi))
    out += [("inside", hidden, holder) for hidden, holder in state.inside]
    return out


class _Builder:
    """Builds the UP problem (see the module docstring).

    Quantifiers over objects and levels are expanded here, over the problem's objects, and
    static facts (supports, object and level order, kinds) are evaluated while building: the
    action schemas keep their parameters, their bodies are quantifier-free. UP's simulator (and
    so its plan validator) evaluates nested quantifiers by substitution, which took 74 s for
    one precondition of the 5-object plate scene; expanded, shared sub-formulas are evaluated
    once per state.
    """

    def __init__(self, scene: Scene, goal: Goal, ontology: Ontology, knowledge,
                 keep: set[str] | None = None) -> None:
        import unified_planning.shortcuts as up

        self.up = up
        self.keep = keep
        self.scene, self.goal, self.ontology, self.knowledge = scene, goal, ontology, knowledge

    # -- simplifying connectives ---------------------------------------------------------------
    def T(self):
        return self.up.TRUE()

    def F(self):
        return self.up.FALSE()

    def A(self, *xs):
        out = []
        for x in xs:
            if x.is_false():
                return self.F()
            if not x.is_true():
                out.append(x)
        return out[0] if len(out) == 1 else (self.up.And(*out) if out else self.T())

    def O(self, *xs):
        out = []
        for x in xs:
            if x.is_true():
                return self.T()
            if not x.is_false():
                out.append(x)
        return out[0] if len(out) == 1 else (self.up.Or(*out) if out else self.F())

    def N(self, x):
        if x.is_true():
            return self.F()
        if x.is_false():
            return self.T()
        return self.up.Not(x)

    def eq(self, a, b):
        """Equality of two object terms: decided at build time for two constants."""
        if a.is_object_exp() and b.is_object_exp():
            return self.T() if a.object() == b.object() else self.F()
        if a == b:
            return self.T()
        return self.up.Equals(a, b)

    def ex(self, fn):
        return self.O(*[fn(o) for o in self.objs])

    def fa(self, fn):
        return self.A(*[fn(o) for o in self.objs])

    def static(self, table: set, *args):
        """A static fact: a constant for constant arguments."""
        return self.T() if tuple(a.object().name for a in args) in table else self.F()

    def build(self) -> UPTask:
        up = self.up
        scene, goal = self.scene, self.goal
        world, state = scene.world, scene.state
        pn = problem_names(scene, goal)
        names = pn.names
        Obj = up.UserType("obj")
        self.Obj = Obj
        B = up.BoolType()
        fl = {
            "touching": up.Fluent("touching", B, a=Obj, b=Obj),
            "absent": up.Fluent("absent", B, a=Obj),
            "inside": up.Fluent("inside", B, a=Obj, b=Obj),
            "gnd": up.Fluent("gnd", B, a=Obj, g=Obj),
            "done": up.Fluent("done", B),
        }
        scene_names = pn.scene
        all_names = scene_names + [p for p, _ in pn.pieces]
        n_lv = len(all_names)
        # levels: one fluent per level, lvl<k>(x); a present object holds exactly one
        lv = [up.Fluent(f"lvl{k}", B, a=Obj) for k in range(n_lv)]
        self.fl, self.lv = fl, lv
        prob = up.Problem(f"secplan_{sanitise(scene.name or 'scene').replace('-', '_')}")
        for x in list(fl.values()) + lv:
            prob.add_fluent(x, default_initial_value=False)
        objs = {n: up.Object(names.pddl(n), Obj) for n in all_names}
        prob.add_objects(list(objs.values()))
        O = [objs[n] for n in all_names]
        self.objs = [up.ObjectExp(o) for o in O]
        self.support = {(O[i].name,) for i in bits(world.supports)}
        self.lower = {(O[i].name, O[j].name) for i, j in itertools.combinations(range(len(O)), 2)}
        for (f, *args) in initial_facts(state, world):
            prob.set_initial_value((lv[f] if isinstance(f, int) else fl[f])(*(O[i] for i in args)), True)
        kind_of = {n: world.kinds[i] for i, n in enumerate(scene_names)}
        for pname, parent in pn.pieces:
            prob.set_initial_value(fl["absent"](objs[pname]), True)
            kind_of[pname] = kind_of[parent]
        self.kind_of = {objs[n].name: kd for n, kd in kind_of.items()}
        acts: dict[str, Action] = {}
        omitted = []
        costs = {}
        modelled = [a for a in self.ontology.intermediate() if self.keep is None or a.id in self.keep]
        # gnd is kept up to date where any modelled action (the target included) reads it
        self.ground_roles = any(b.kind == "ground" for a in modelled + [goal.action]
                                for b in a.roles.values())
        for a in modelled:
            if not state.inside and any(b.kind == "contents" for b in a.roles.values()):
                omitted.append(a.id)  # nothing is hidden, and no local action hides anything
                continue
            ua = self.action(a, is_goal=False)
            prob.add_action(ua)
            acts[ua.name] = a
            costs[ua] = up.Int(action_cost(a))
        targs = [names.pddl(goal.args[r]) for r in goal.action.args] + [names.pddl(p) for p, _ in pn.pieces]
        self.target = [up.ObjectExp(prob.object(t)) for t in targs]
        ga = self.action(goal.action, is_goal=True)
        prob.add_action(ga)
        acts[ga.name] = goal.action
        costs[ga] = up.Int(action_cost(goal.action))
        prob.add_goal(fl["done"]())
        prob.add_quality_metric(up.MinimizeActionCosts(costs))
        return UPTask(prob, names, ga.name, tuple(targs), acts, omitted)

    # -- formulas over the current state ---------------------------------------------------------
    def at(self, x, k: int):
        return self.lv[k](x) if 0 <= k < len(self.lv) else self.F()

    def is_support(self, x):
        if x.is_object_exp():
            return self.static(self.support, x)
        return self.O(*[self.eq(x, s) for s in self.objs if (s.object().name,) in self.support])

    def rests(self, x, y):
        """x rests on y: touching, y one level lower."""
        return self.A(self.fl["touching"](x, y),
                      self.O(*[self.A(self.at(x, k + 1), self.at(y, k)) for k in range(len(self.lv) - 1)]))

    def beside(self, x, y):
        return self.A(self.fl["touching"](x, y),
                      self.O(*[self.A(self.at(x, k), self.at(y, k)) for k in range(len(self.lv))]))

    def s2(self, x):
        return self.A(self.N(self.is_support(x)), self.ex(
            lambda y: self.A(self.N(self.is_support(y)), self.N(self.eq(x, y)), self.beside(x, y))))

    def s3(self, x):
        return self.A(self.N(self.is_support(x)), self.ex(lambda y: self.rests(y, x)))

    def is_kind(self, o, kinds) -> object:
        if o.is_object_exp():
            return self.T() if self.kind_of.get(o.object().name) in kinds else self.F()
        return self.O(*[self.eq(o, c) for c in self.objs if self.kind_of.get(c.object().name) in kinds])

    # -- one action ------------------------------------------------------------------------------
    def action(self, action: Action, is_goal: bool):
        up = self.up
        fl = self.fl
        A, O, N, eq = self.A, self.O, self.N, self.eq
        new_roles = [r for r in bind_order(action) if action.roles[r].kind == "new"]
        roles = list(action.args) + new_roles
        name = f"goal-{action.id}" if is_goal else action.id
        ua = up.InstantaneousAction(name.replace("-", "_"), **{r: self.Obj for r in roles})
        params = {r: up.ParameterExp(ua.parameter(r)) for r in roles}
        order = bind_order(action)
        appear = _appearing(action)
        P = appear[0] if appear else None
        memo: dict = {}

        def member(role: str, v):
            key = ("m", role, v)
            if key not in memo:
                memo[key] = _member(role, v)
            return memo[key]

        def _member(role: str, v):
            if role in params:
                return eq(v, params[role])
            spec = action.roles.get(role)
            if spec is None or spec.of not in order or order.index(spec.of) >= order.index(role):
                return self.F()
            if spec.kind not in ("contents", "rests_on", "ground", "touching"):
                return self.F()
            return _UP[spec.kind](ctx, role, spec.of, v)

        def over(of: str, fn):
            if of in params:
                return fn(params[of])
            return self.ex(lambda u: A(member(of, u), fn(u)))

        def forall_in(role: str, fn):
            if role in params:
                return fn(params[role])
            return self.fa(lambda x: O(N(member(role, x)), fn(x)))

        # what the kinds' implementations (secplan.sec.kinds, registered below) work with
        ctx = SimpleNamespace(b=self, action=action, params=params, order=order, member=member,
                              over=over, forall_in=forall_in)
        pre = [N(fl["done"]())]
        if is_goal:  # the goal's objects are fixed (the pieces it makes: kind ``new``)
            pre += [eq(params[r], t) for r, t in zip(action.args, self.target)]
            pre += _UP["new"](ctx, new_roles, self.target[len(action.args):])
        pre += _UP["arguments"](ctx)
        for role in order:  # binding: rests_on / contents / ground must bind something
            spec = action.roles[role]
            if spec.kind in ("rests_on", "contents", "ground") and role not in params:
                pre.append(self.ex(lambda v, role=role: member(role, v)))
        for kind in ("layer1", "structure_pre", "same_support"):
            pre += _UP[kind](ctx)
        if self.knowledge is not None:  # knowledge rules
            for rule in self.knowledge.by_action.get(action.id, ()):
                if rule.role not in action.roles:
                    continue

                def holds(x, rule=rule):
                    return _UP[rule.condition](ctx, x, set(rule.kinds))
                pre.append(forall_in(rule.role, holds))

        # -- the outcome, as formulas of the current state (locality) --------------------------
        main = params["main"]
        rows = [r for r in action.rows if not r.involves_hand and r.last in ("T", "N")]
        L = len(self.lv)

        def in_p(y):
            return member(P, y) if P is not None else self.F()

        def not_moved(y):
            return A(N(eq(y, main)), N(in_p(y)))

        effect = _UP["effect"]
        ctx.rows = rows

        def pt(x, y):
            """x touches y after the action (kind ``effect``)."""
            key = ("pt", x, y)
            if key not in memo:
                memo[key] = effect(ctx, x, y)
            return memo[key]

        def le_c(x, k):
            """x has an unmoved neighbour after the action below level k."""
            key = ("lec", x, k)
            if key not in memo:
                memo[key] = self.ex(lambda y: A(pt(x, y), not_moved(y),
                                                O(*[self.at(y, j) for j in range(min(k, L))])))
            return memo[key]

        def le_m(k):
            """main's level after the action is at most k."""
            key = ("lem", k)
            if key not in memo:
                parts = [le_c(main, k)]
                if P is not None and k > 0:
                    parts.append(self.ex(lambda p: A(in_p(p), pt(main, p), le_c(p, k - 1))))
                memo[key] = O(*parts)
            return memo[key]

        def le_p(p, k):
            key = ("lep", p, k)
            if key not in memo:
                memo[key] = O(le_c(p, k), A(pt(p, main), le_m(k - 1)) if k > 0 else self.F())
            return memo[key]

        def eq_m(k):
            return A(le_m(k), N(le_m(k - 1))) if k > 0 else le_m(0)

        def eq_p(p, k):
            return A(le_p(p, k), N(le_p(p, k - 1))) if k > 0 else le_p(p, 0)

        def post_at(y, k):
            parts = [A(not_moved(y), self.at(y, k)), A(eq(y, main), eq_m(k))]
            if P is not None:
                parts.append(A(in_p(y), eq_p(y, k)))
            return O(*parts)

        def appears(p):
            """p comes back: it is the first role of a row ending in T/N that has another object
            in its second role (the engine's rule)."""
            return O(*[self.ex(lambda o, row=row: A(member(row.b, o), N(eq(o, p))))
                       for row in rows if row.a == P])

        ctx.__dict__.update(main=main, L=L, P=P, pt=pt, in_p=in_p, appears=appears, le_m=le_m,
                            le_p=le_p, eq_m=eq_m, post_at=post_at)
        pre += _UP["effect_grounded"](ctx)
        pre += _UP["effect_structure"](ctx)
        for c in pre:
            if not c.is_true():
                ua.add_precondition(c)
        if is_goal:  # nothing follows the target step: its outcome check is its precondition
            ua.add_effect(fl["done"](), True)
            return ua

        # -- effects -----------------------------------------------------------------------------
        def put(fluent, cond):
            """fluent := cond (in the state before the action)."""
            if not cond.is_false():
                ua.add_effect(fluent, True, cond)
            nc = N(cond)
            if not nc.is_false():
                ua.add_effect(fluent, False, nc)

        for w in self.objs:
            if eq(w, main).is_true():
                continue
            t = pt(main, w)
            c = N(eq(w, main))
            if not c.is_true():
                t2 = A(c, t)
                ua.add_effect(fl["touching"](main, w), True, t2)
                ua.add_effect(fl["touching"](w, main), True, t2)
                ua.add_effect(fl["touching"](main, w), False, A(c, N(t)))
                ua.add_effect(fl["touching"](w, main), False, A(c, N(t)))
            else:
                put(fl["touching"](main, w), t)
                put(fl["touching"](w, main), t)
        for k in range(L):
            put(self.lv[k](main), eq_m(k))

        def base(x, g, eqx):
            """x rests on an unmoved object whose ground is g, after the action."""
            return self.ex(lambda y: A(pt(x, y), not_moved(y), fl["gnd"](y, g), O(*[
                A(eqx(k + 1), self.at(y, k)) for k in range(L - 1)])))

        def gc_m(g):
            key = ("gcm", g)
            if key not in memo:
                parts = [base(main, g, eq_m)]
                if P is not None:
                    parts.append(self.ex(lambda p: A(in_p(p), pt(main, p), O(*[
                        A(eq_m(k + 1), eq_p(p, k)) for k in range(L - 1)]),
                        base(p, g, lambda k: eq_p(p, k)))))
                memo[key] = O(*parts)
            return memo[key]

        def gc_p(p, g):
            return O(base(p, g, lambda k: eq_p(p, k)), A(pt(p, main), O(*[
                A(eq_p(p, k + 1), eq_m(k)) for k in range(L - 1)]), gc_m(g)))

        def lowest(gc, g):
            lower = [h for h in self.objs if self.static(self.lower, h, g).is_true()]
            return A(gc(g), N(O(*[gc(h) for h in lower])))

        if self.ground_roles:
            for g in self.objs:
                put(fl["gnd"](main, g), lowest(gc_m, g))
        if P is not None:
            for p in self.objs:
                c = A(in_p(p), appears(p))
                if c.is_false():
                    continue
                for w in self.objs:
                    if w is p or eq(w, p).is_true():
                        continue
                    tp = A(c, N(eq(w, main)), pt(p, w))  # main's pairs are written above
                    if not tp.is_false():
                        ua.add_effect(fl["touching"](p, w), True, tp)
                        ua.add_effect(fl["touching"](w, p), True, tp)
                ua.add_effect(fl["absent"](p), False, c)
                for h in self.objs:
                    ua.add_effect(fl["inside"](p, h), False, c)
                for k in range(L):
                    e = A(c, eq_p(p, k))
                    if not e.is_false():
                        ua.add_effect(self.lv[k](p), True, e)
                if self.ground_roles:
                    for g in self.objs:
                        e = A(c, lowest(lambda g_: gc_p(p, g_), g))
                        if not e.is_false():
                            ua.add_effect(fl["gnd"](p, g), True, e)
        return ua


# -- the kinds (secplan.sec.kinds): this translation's implementation of each -------------------
# Each takes ``ctx``, the action being built (``ctx.b`` the builder, ``ctx.params`` the
# parameters, ``ctx.member(role, v)`` role membership, ``ctx.over``/``ctx.forall_in``
# quantifiers; for the outcome ``ctx.pt`` touching after the action, ``ctx.le_m``/``eq_m``
# main's new level, ...) and returns preconditions (a list) or a formula.
def _arguments(ctx) -> list:
    """Arguments present, distinct, and no support unless the role is ``arg_or_support``."""
    b, action, params = ctx.b, ctx.action, ctx.params
    pre = []
    for i, r in enumerate(action.args):
        p = params[r]
        pre.append(b.N(b.fl["absent"](p)))
        if action.roles[r].kind != "arg_or_support":
            pre.append(b.N(b.is_support(p)))
        for r2 in action.args[:i]:
            pre.append(b.N(b.eq(p, params[r2])))
    return pre


def _new_pieces(ctx, new_roles: Sequence[str], pieces: Sequence) -> list:
    """A target step's new pieces are the problem's next piece objects."""
    return [ctx.b.eq(ctx.params[r], t) for r, t in zip(new_roles, pieces)]


def _member_rests_on(ctx, role: str, of: str, v):
    """``v`` in a ``rests_on`` role: an object of the base role rests on it."""
    return ctx.over(of, lambda u: ctx.b.rests(u, v))


def _member_ground(ctx, role: str, of: str, v):
    """``v`` in a ``ground`` role: the ground fluent ``gnd`` of a base-role object."""
    return ctx.over(of, lambda u: ctx.b.fl["gnd"](u, v))


def _member_contents(ctx, role: str, of: str, v):
    """``v`` in a ``contents`` role: hidden inside a base-role object."""
    return ctx.over(of, lambda u: ctx.b.fl["inside"](v, u))


def _member_touching(ctx, role: str, of: str, v):
    """``v`` in a ``touching`` role: touches the base role, held by no earlier role."""
    b = ctx.b
    base = ctx.over(of, lambda u: b.fl["touching"](u, v))
    taken = ctx.order[: ctx.order.index(role)]
    return b.A(base, *[b.N(ctx.member(r, v)) for r in taken])


def _layer1(ctx) -> list:
    """Every row's first keyframe, for distinct objects of its two roles."""
    b, pre = ctx.b, []
    A, O, N, fl = b.A, b.O, b.N, b.fl
    for row in ctx.action.rows:
        if row.involves_hand or row.first == "*":
            continue

        def l1(x, row=row):
            def inner(y):
                px, py = N(fl["absent"](x)), N(fl["absent"](y))
                t = fl["touching"](x, y)
                want = {"T": A(px, py, t), "N": A(px, py, N(t)), "A": fl["absent"](x)}[row.first]
                return O(b.eq(x, y), want)
            return ctx.forall_in(row.b, inner)
        pre.append(ctx.forall_in(row.a, l1))
    return pre


def _structure_pre(ctx) -> list:
    """Layer 2: allowed structures of the ``structure_pre`` roles (supports pass)."""
    b, pre = ctx.b, []
    A, O, N = b.A, b.O, b.N
    for role, allowed in ctx.action.structure_pre.items():
        def l2(x, allowed=allowed):
            bad = []
            if 3 not in allowed:
                bad.append(b.s3(x))
            if 2 not in allowed:
                bad.append(b.s2(x))
            if 1 not in allowed:
                bad.append(A(N(b.s2(x)), N(b.s3(x))))
            return O(b.is_support(x), b.fl["absent"](x), N(O(*bad)))
        pre.append(ctx.forall_in(role, l2))
    return pre


def _same_support(ctx) -> list:
    """Each ``same_support`` pair [A, B]: every object of A and every other object of B rest
    on a common object (the engine's layer-2 check; missing here until issue 25)."""
    b, pre = ctx.b, []
    for ra, rb in ctx.action.same_support:
        def pair(x, rb=rb):
            return ctx.forall_in(rb, lambda y: b.O(b.eq(x, y), b.ex(
                lambda z: b.A(b.rests(x, z), b.rests(y, z)))))
        pre.append(ctx.forall_in(ra, pair))
    return pre


def _kind(ctx, x, kinds: set[str]):
    """Knowledge ``kind``: x is of a listed kind (decided at build time for a constant)."""
    return ctx.b.is_kind(x, kinds)


def _rests_on_kind(ctx, x, kinds: set[str]):
    """Knowledge ``rests_on_kind``: x rests on an object of a listed kind."""
    b = ctx.b
    return b.ex(lambda y: b.A(b.rests(x, y), b.is_kind(y, kinds)))


def _contains_kind(ctx, x, kinds: set[str]):
    """Knowledge ``contains_kind``: an object of a listed kind on top of x or inside it."""
    b = ctx.b
    return b.ex(lambda y: b.A(b.O(b.rests(y, x), b.fl["inside"](y, x)), b.is_kind(y, kinds)))


def _post_touching(ctx, x, y):
    """Kind ``effect``: x touches y after the action (rows ending T/N in template order, a
    later row overriding an earlier one; local actions hide nothing)."""
    b, member = ctx.b, ctx.member
    A, O, N = b.A, b.O, b.N
    v = b.fl["touching"](x, y)
    for row in ctx.rows:
        hit = O(A(member(row.a, x), member(row.b, y)), A(member(row.b, x), member(row.a, y)))
        v = O(hit, v) if row.last == "T" else A(N(hit), v)
    return A(N(b.eq(x, y)), v)


def _touching_unchanged(ctx, x, y):
    return ctx.b.A(ctx.b.N(ctx.b.eq(x, y)), ctx.b.fl["touching"](x, y))


def _grounded(ctx) -> list:
    """The effect check: main, and every object that appears, reach a support afterwards."""
    b = ctx.b
    pre = [ctx.le_m(ctx.L)]
    if ctx.P is not None:
        pre.append(b.fa(lambda p: b.O(b.N(ctx.in_p(p)), b.N(ctx.appears(p)), ctx.le_p(p, ctx.L))))
    return pre


def _post_structure(ctx) -> list:
    """The effect check: main ends in a structure its Table 3.4 row allows."""
    b, main, L, pt, eq_m, post_at = ctx.b, ctx.main, ctx.L, ctx.pt, ctx.eq_m, ctx.post_at
    A, O, N = b.A, b.O, b.N
    post = ctx.action.structure_post
    s2p = b.ex(lambda y: A(pt(main, y), N(b.is_support(y)), O(*[
        A(eq_m(k), post_at(y, k)) for k in range(L)])))
    s3p = b.ex(lambda y: A(pt(main, y), O(*[
        A(eq_m(k), post_at(y, k + 1)) for k in range(L - 1)])))
    pre = []
    if 2 not in post:
        pre.append(N(s2p))
    if 3 not in post:
        pre.append(N(s3p))
    if 1 not in post:
        pre.append(O(s2p, s3p))
    return pre


def _no_pre(*_args) -> list:
    return []


def _binds_nothing(ctx, role: str, of: str, v):
    return ctx.b.F()


def _holds(ctx, x, kinds: set[str]):
    return ctx.b.T()


_UP = K.table("up")
for _kind_name, _impl, _removed in (
        ("arguments", _arguments, _no_pre),
        ("rests_on", _member_rests_on, _binds_nothing),
        ("ground", _member_ground, _binds_nothing),
        ("contents", _member_contents, _binds_nothing),
        ("new", _new_pieces, _no_pre),
        ("touching", _member_touching, _binds_nothing),
        ("layer1", _layer1, _no_pre),
        ("structure_pre", _structure_pre, _no_pre),
        ("same_support", _same_support, _no_pre),
        ("kind", _kind, _holds),
        ("rests_on_kind", _rests_on_kind, _holds),
        ("contains_kind", _contains_kind, _holds),
        ("effect", _post_touching, _touching_unchanged),
        ("effect_grounded", _grounded, _no_pre),
        ("effect_structure", _post_structure, _no_pre)):
    K.implement("up", _kind_name, removed=_removed)(_impl)


# -- native plans on the UP model -----------------------------------------------------------------
def plan_to_up(task: UPTask, steps: Sequence[Sequence[str]]):
    """PDDL-style steps (``(name, arg, ...)``, as :func:`secplan.pddl.crosscheck._plan_to_pddl`
    writes native plans) as a UP :class:`~unified_planning.plans.SequentialPlan`."""
    from unified_planning.plans import ActionInstance, SequentialPlan

    prob = task.problem
    out = []
    for st in steps:
        a = prob.action(st[0].replace("-", "_"))
        out.append(ActionInstance(a, tuple(prob.object(x) for x in st[1:])))
    return SequentialPlan(out)


def validate_plan(task: UPTask, steps: Sequence[Sequence[str]]) -> bool:
    """Is ``steps`` a plan of the UP model? UP's ``SequentialPlanValidator`` decides."""
    from unified_planning.engines import SequentialPlanValidator, ValidationResultStatus

    try:
        up_plan = plan_to_up(task, steps)
    except Exception:  # noqa: BLE001 - a step naming an action or object the model lacks
        return False
    res = SequentialPlanValidator().validate(task.problem, up_plan)
    return res.status == ValidationResultStatus.VALID


def plan_from_up(plan) -> list[tuple[str, ...]]:
    """A UP sequential plan as PDDL-style steps (``goal_cut`` -> ``goal-cut``)."""
    out = []
    for ai in plan.actions:
        name = ai.action.name
        if name.startswith("goal_"):
            name = "goal-" + name[len("goal_"):]
        out.append((name,) + tuple(str(p.object().name) for p in ai.actual_parameters))
    return out
