"""The grounded, axiom-free PDDL encoding of one problem (``--encoding grounded``).

The derived encoding (:mod:`secplan.pddl.compile`) recomputes every level in every state with
axioms, which LM-cut, iPDB, merge-and-shrink and UP's engines refuse. Here the relations the
engine reads off the levels are *state*: ``rests-on ?x ?y`` (``Analysis.rests_on``), ``beside ?x
?y`` (same level, neither a support) and ``ground-of ?x ?g`` (``Analysis.ground``) are plain
fluents next to ``touching``, ``absent`` and ``inside``, and every action instance writes them
for the objects it moves. That is exact where :func:`secplan.pddl.up_model.locality` holds
(nothing rests on main, no intermediate action hides anything: only main and the objects that
appear change level) and where main's new relations follow from the roles: either main keeps
what it rests on (its level is unchanged; an object it comes to touch shares its support, so
it is beside), or main ends touching one object ``X`` (it rests on ``X`` and gets ``X``'s
ground). An action outside these shapes is refused with a one-line reason (use
``--encoding derived``).

Per problem, each action is grounded over the problem's objects (arguments pairwise distinct,
supports only for ``arg_or_support`` roles, the ground support of a non-support as a choice
with its ``ground-of`` fact as precondition); static facts (supports, kinds, which container
can hold what) are evaluated away. Every condition is built as a ground formula in DNF
(:mod:`secplan.pddl.dnf`):

* a check on an argument is a precondition: a conjunction of literals, or a short disjunction
  (a common support, "structure 2 or 3") that the translator splits;
* a check on every member of a state-dependent role (``rests_on``, ``touching``, ``contents``)
  cannot be a conjunction of literals, so it is *deferred*: a conditional effect adds
  ``(refused)`` where a member fails, and every action and the goal need ``(not (refused))``.
  The step is then a dead end, as the engine's refusal; plan lengths stay the native ones.

Terms no reachable state satisfies are dropped: under clear landing a non-support holds at
most one object unless it is in the few exceptions of :func:`one_resident_limit`, so a push's
"common support" is one of a few candidates, not any object (about n^2 operators, not n^3).

Which Fast Downward searches accept the result: all of them where no instance has a deferred
check (STRIPS with negative and split disjunctive preconditions); with conditional effects
(push_apart, push_together and pour in the shipped ontology) A* with LM-cut, blind search and
SymK, not iPDB or merge-and-shrink (docs/pddl.md, "The grounded encoding").

Goals: single targets (a ``goal-<id>`` instance with the goal's objects, adding ``done``) and
relations (their literals over the fluents); stage sequences are refused (derived encoding).
"""

from __future__ import annotations

import itertools
from collections import ChainMap
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from secplan.pddl import dnf as D
from secplan.pddl.compile import action_cost, bind_order, problem_names
from secplan.pddl.names import NameMap, sanitise
from secplan.pddl.up_model import action_locality
from secplan.sec.goal import AnyGoal, Goal, RelationGoal, resolve_goal
from secplan.sec.heuristic import OntologyFacts
from secplan.sec.ontology import Action, Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, State, World, bits

from secplan.errors import InputError

REFUSED = ("refused",)
DONE = ("done",)
WIDTH = 120


class NotGroundable(InputError):
    """The grounded encoding cannot express this problem exactly (the message says why)."""


@dataclass
class GroundAction:
    """One ground action instance.

    ``step`` is the same step in the derived encoding's words (``("put_on_top", "a", "b")``,
    ``("goal-cut", "cucumber", "knife", "cucumber_piece1")``), so plans map onto
    :func:`secplan.pddl.validate.simulate_plan`; ``pre`` is a conjunction of DNF parts;
    ``effects`` are ``(condition term, (atom, add?))``.
    """

    name: str
    action: Action
    is_goal: bool
    step: tuple[str, ...]
    binding: dict[str, tuple[str, ...]]
    pre: list = field(default_factory=list)
    effects: list = field(default_factory=list)

    @property
    def cost(self) -> int:
        return action_cost(self.action)


@dataclass
class GroundedProblem:
    """Domain and problem of the grounded encoding, and the maps back to the native plan."""

    name: str
    objects: list[str]
    init: set
    goal: list  # conjunction of DNF parts
    actions: list[GroundAction]
    names: NameMap
    goal_text: str
    tracks_ground: bool

    def action(self, name: str) -> GroundAction:
        return self._by_name()[name.lower()]

    def _by_name(self) -> dict[str, GroundAction]:
        cache = getattr(self, "_cache", None)
        if cache is None:
            cache = {a.name: a for a in self.actions}
            self._cache = cache
        return cache

    @property
    def conditional(self) -> bool:
        """Has some instance a conditional effect (a deferred check)?"""
        return any(c for a in self.actions for c, _ in a.effects)

    def search(self, planner: str) -> list[str] | None:
        """The search options for ``planner`` on these files (LM-cut without conditional
        effects, h^max with them; ``None``: the planner's own)."""
        from secplan.pddl.planners import GROUNDED_SEARCH, GROUNDED_SEARCH_CONDITIONAL

        return (GROUNDED_SEARCH_CONDITIONAL if self.conditional else GROUNDED_SEARCH).get(planner)

    def cost_of(self, step: Sequence[str]) -> int:
        """The cost of a step in the derived encoding's form (all its instances cost the same)."""
        for a in self.actions:
            if a.step == tuple(x.lower() for x in step):
                return a.cost
        raise InputError(f"plan: no instance of step {' '.join(step)!r} in the grounded problem")

    def steps(self, plan: Sequence[Sequence[str]]) -> list[tuple[str, ...]]:
        """A planner's plan (``(ground-name,)`` steps) in the derived encoding's step form."""
        out = []
        for st in plan:
            a = self._by_name().get(st[0].lower())
            if a is None:
                raise InputError(f"plan: unknown action {st[0]!r} of the grounded problem")
            out.append(a.step)
        return out

    # -- a small simulator of the ground actions (VAL-style, for checks both ways) -----------------
    def applicable(self, facts: set, a: GroundAction) -> bool:
        return all(_holds(part, facts) for part in a.pre)

    def apply(self, facts: set, a: GroundAction) -> set:
        adds, dels = [], []
        for cond, (atom, add) in a.effects:
            if all((at in facts) == p for at, p in cond):
                (adds if add else dels).append(atom)
        return (facts - set(dels)) | set(adds)

    def is_goal(self, facts: set) -> bool:
        return all(_holds(part, facts) for part in self.goal)

    def validate(self, steps: Sequence[Sequence[str]]) -> tuple[bool, str]:
        """Is ``steps`` (derived-encoding step form) a plan of this problem? Where several
        instances share a step (ground choices), the applicable one is taken."""
        by_step: dict[tuple, list[GroundAction]] = {}
        for a in self.actions:
            by_step.setdefault(tuple(a.step), []).append(a)
        facts = set(self.init)
        for k, st in enumerate(steps, 1):
            cands = [a for a in by_step.get(tuple(x.lower() for x in st), ())
                     if self.applicable(facts, a)]
            if not cands:
                return False, f"step {k} {' '.join(st)}: no applicable instance"
            facts = self.apply(facts, cands[0])
        if not self.is_goal(facts):
            return False, "the plan ends where the goal does not hold"
        return True, f"valid plan of {len(steps)} action(s)"

    # -- text ---------------------------------------------------------------------------------------
    def domain_pddl(self) -> str:
        cond = any(c for a in self.actions for c, _ in a.effects)
        reqs = ":strips :negative-preconditions :disjunctive-preconditions" + \
            (" :conditional-effects" if cond else "") + " :action-costs"
        out = [f"; secplan, grounded encoding (no axioms) of {self.name}: goal {self.goal_text}",
               "; one action per ground instance; docs/pddl.md, 'The grounded encoding'",
               f"(define (domain secplan-grounded-{self.name})",
               f"  (:requirements {reqs})",
               "  (:predicates",
               "    (touching ?x ?y)        ; stored once, objects in problem order",
               "    (absent ?x)             ; hidden or not made yet",
               "    (inside ?x ?holder)     ; x hidden inside (or under) holder",
               "    (rests-on ?x ?y)        ; x touches y one level lower",
               "    (beside ?x ?y)          ; touching at the same level, neither a support",
               "    (ground-of ?x ?g)       ; the support at the bottom of x's tower",
               "    (refused)               ; a step the engine refuses was taken: a dead end",
               "    (done))                 ; the target step was taken",
               "  (:functions (total-cost) - number)"]
        out[4:4] = _wrap_words("  (:constants", self.objects, ")")
        for a in self.actions:
            out.append("")
            comment = (f"{a.action.id} (action {a.action.number}, {a.action.name})"
                       + (" - the target step" if a.is_goal else "") + ": "
                       + ", ".join(f"{r}={' '.join(v) or '-'}" for r, v in a.binding.items()))
            out += _wrap_words("  ;", comment.split(" "), "")
            out.append(f"  (:action {a.name}")
            out.append("    :parameters ()")
            out += _wrap_conj(":precondition", a.pre, 4)
            out += _effect_lines(a, 4)
            out.append("  )")
        out.append(")")
        return "\n".join(_fit(line) for line in out) + "\n"

    def problem_pddl(self) -> str:
        out = [f"; secplan, grounded encoding: {self.name}, goal {self.goal_text}"]
        for orig, ident in self.names.to_pddl.items():
            out.append(f"; name {ident} {orig}")
        out.append(f"(define (problem {self.name})")
        out.append(f"  (:domain secplan-grounded-{self.name})")
        out.append("  ; the objects are the domain's constants")
        out.append("  (:init")
        for fact in sorted(self.init):
            out.append(f"    ({' '.join(fact)})")
        out.append("    (= (total-cost) 0))")
        out += _wrap_conj("(:goal", self.goal, 2, close=")")
        out.append("  (:metric minimize (total-cost))")
        out.append(")")
        return "\n".join(_fit(line) for line in out) + "\n"


def _holds(part, facts: set) -> bool:
    return any(all((a in facts) == p for a, p in t) for t in part)


# -- writing ----------------------------------------------------------------------------------------
def _lit_text(lit) -> str:
    atom, positive = lit
    s = f"({' '.join(atom)})"
    return s if positive else f"(not {s})"


def _term_text(lits) -> str:
    if len(lits) == 1:
        return _lit_text(lits[0])
    return "(and " + " ".join(_lit_text(x) for x in lits) + ")"


def _wrap_words(head: str, words: Sequence[str], tail: str) -> list[str]:
    lines, cur = [], head
    for w in words:
        if len(cur) + 1 + len(w) > WIDTH - len(tail):
            lines.append(cur)
            cur = " " * (len(head) - len(head.lstrip())) + ("; " if head.lstrip() == ";" else "   ") + w
        else:
            cur += " " + w
    lines.append(cur + tail)
    return lines


def _part_lines(part, indent: int) -> list[str]:
    pad = " " * indent
    ts = D.terms(part)
    if not ts:
        return [pad + "(or)"]
    if len(ts) == 1:
        return [pad + _lit_text(x) for x in ts[0]] if ts[0] else []
    lines = [pad + "(or"]
    for t in ts:
        text = _term_text(t)
        if len(text) + indent + 2 <= WIDTH:
            lines.append(pad + "  " + text)
        else:
            lines += _wrap_words(pad + "  (and", [_lit_text(x) for x in t], ")")
    lines[-1] += ")"
    return lines


def _wrap_conj(head: str, parts, indent: int, close: str = "") -> list[str]:
    pad = " " * indent
    body = []
    for part in parts:
        body += _part_lines(part, indent + 2)
    if not body:
        return [f"{pad}{head} (and){close}"]
    body[-1] += ")" + close
    return [f"{pad}{head} (and"] + body


def _effect_lines(a: GroundAction, indent: int) -> list[str]:
    pad = " " * (indent + 2)
    lines = []
    for cond, (atom, add) in a.effects:
        eff = _lit_text((atom, add))
        if not cond:
            lines.append(pad + eff)
            continue
        lits = sorted(cond, key=lambda x: (x[0], not x[1]))
        text = f"(when {_term_text(lits)} {eff})"
        if len(text) + len(pad) <= WIDTH:
            lines.append(pad + text)
        else:
            inner = _wrap_words(pad + "(when (and", [_lit_text(x) for x in lits], ")")
            lines += inner[:-1] + [inner[-1] + f" {eff})"] if len(inner[-1]) + len(eff) < WIDTH - 2 \
                else inner + [pad + f"  {eff})"]
    lines.append(pad + f"(increase (total-cost) {a.cost}))")
    return [" " * indent + ":effect (and"] + lines


def _fit(line: str) -> str:
    if len(line) > WIDTH:  # a single literal longer than the width (very long object names)
        return line
    return line


# -- grounding ---------------------------------------------------------------------------------------
def _memo(fn):
    """Cache an atom builder per context (the same atoms are asked for all the time)."""
    def wrapper(self, *args):
        key = (fn.__name__,) + args
        v = self._memo.get(key)
        if v is None:
            v = self._memo[key] = fn(self, *args)
        return v
    wrapper.__name__, wrapper.__doc__ = fn.__name__, fn.__doc__
    return wrapper


class _Ctx:
    """The problem's objects and static facts, and the atom builders (static parts evaluated)."""

    def __init__(self, scene: Scene, goal: AnyGoal, tracks_ground: bool) -> None:
        world, state = scene.world, scene.state
        pn = problem_names(scene, goal)
        self.names = pn.names
        self.scene_objs = [pn.names.pddl(n) for n in pn.scene]
        self.pieces = [(pn.names.pddl(p), pn.names.pddl(par)) for p, par in pn.pieces]
        self.stage_pieces = [[pn.names.pddl(p) for p in ps] for ps in pn.stage_pieces]
        self.objs = self.scene_objs + [p for p, _ in self.pieces]
        self.index = {o: i for i, o in enumerate(self.objs)}
        self.piece_set = {p for p, _ in self.pieces}
        self.support = {self.scene_objs[i] for i in bits(world.supports)}
        self.kind = {self.scene_objs[i]: world.kinds[i] for i in range(len(self.scene_objs))}
        for p, parent in self.pieces:
            self.kind[p] = self.kind[parent]
        self.inside0 = {(self.scene_objs[h], self.scene_objs[k]) for h, k in state.inside}
        an = Analysis(state, world.supports)
        #: objects that rest on at most one object at the start, and so in every state (an
        #: action that moves main leaves it on one object or on what it rested on; objects
        #: that appear rest on one object)
        self.single = {self.scene_objs[i] for i in range(len(self.scene_objs))
                       if an.rests_on(i).bit_count() <= 1}
        self.tracks_ground = tracks_ground
        #: non-supports that can hold two objects at once (see :func:`one_resident_limit`);
        #: ``None``: no such limit is known, every object may
        self.multi: set[str] | None = None
        self._memo: dict = {}

    def reachable(self, f, known=None):
        """``f`` without the terms no reachable state satisfies: two objects resting on one
        non-support that can hold only one (``multi``; the literals ``known`` fixes count)."""
        if self.multi is None or f == D.TRUE or not f:
            return f
        fixed = [a for a, v in (known or {}).items() if v and a[0] == "rests-on"]
        keep = [t for t in f if not self._crowded(fixed + [a for a, v in t if v and a[0] == "rests-on"])]
        return f if len(keep) == len(f) else frozenset(keep)

    def _crowded(self, on_atoms) -> bool:
        seen: dict[str, str] = {}
        for _, x, z in on_atoms:
            if z in self.multi:
                continue
            if seen.setdefault(z, x) != x:
                return True
        return False

    def canon(self, x: str, y: str) -> tuple[str, str]:
        return (x, y) if self.index[x] < self.index[y] else (y, x)

    @_memo
    def T(self, x: str, y: str):
        if x == y or x in self.piece_set or y in self.piece_set:
            return D.FALSE  # pieces are made by the last step: before it they touch nothing
        return D.and_(D.lit(("touching",) + self.canon(x, y)), D.lit(("absent", x), False),
                      D.lit(("absent", y), False))

    @_memo
    def ON(self, x: str, y: str):
        """x rests on y (with the touching it implies, so the DNF reasoning sees it)."""
        if x == y or x in self.support:
            return D.FALSE
        return D.and_(D.lit(("rests-on", x, y)), self.T(x, y))

    @_memo
    def BES(self, x: str, y: str):
        if x == y or x in self.support or y in self.support:
            return D.FALSE
        return D.and_(D.lit(("beside",) + self.canon(x, y)), self.T(x, y))

    @_memo
    def on_bare(self, x: str, y: str):
        """x rests on y as the single fluent literal (for formulas that get negated)."""
        if x == y or x in self.support:
            return D.FALSE
        return D.lit(("rests-on", x, y))

    @_memo
    def bes_bare(self, x: str, y: str):
        if x == y or x in self.support or y in self.support:
            return D.FALSE
        return D.lit(("beside",) + self.canon(x, y))

    @_memo
    def ABS(self, x: str):
        if x in self.piece_set:
            return D.TRUE
        return D.lit(("absent", x))

    @_memo
    def INS(self, x: str, h: str):
        if (x, h) not in self.inside0:
            return D.FALSE  # nothing an intermediate action does hides anything
        return D.and_(D.lit(("inside", x, h)), self.ABS(x))

    @_memo
    def GND(self, x: str, g: str):
        if x in self.support:
            return D.const(x == g)
        return D.lit(("ground-of", x, g))

    def present_facts(self, y: str) -> dict:
        """What "y is present" implies: not absent, inside nothing."""
        out = {("absent", y): False}
        for h, k in self.inside0:
            if h == y:
                out[("inside", y, k)] = False
        return out


def state_facts(ctx: _Ctx, world: World, state: State) -> set:
    """The grounded encoding's true atoms for an engine state (scene objects then pieces)."""
    an = Analysis(state, world.supports)
    names = ctx.objs
    n = len(state.adj)
    out = set()
    for i in range(len(names)):
        if i >= n or state.absent >> i & 1:
            out.add(("absent", names[i]))
    for i in range(n):
        for j in bits(state.adj[i]):
            if i < j:
                out.add(("touching", names[i], names[j]))
        for j in bits(an.rests_on(i)):
            out.add(("rests-on", names[i], names[j]))
        for j in bits(an.beside(i)):
            if i < j and not (world.supports >> i & 1 or world.supports >> j & 1):
                out.add(("beside", names[i], names[j]))
        if ctx.tracks_ground and not (world.supports >> i & 1) and not state.absent >> i & 1:
            g = an.ground(i)
            if g >= 0:
                out.add(("ground-of", names[i], names[g]))
    for h, k in state.inside:
        out.add(("inside", names[h], names[k]))
    return out



def _forbidden_structure(s2, s3, allowed) -> object:
    """The formula "the object is in a structure (Table 3.4) outside ``allowed``", from its
    structure-2 (something beside) and structure-3 (something on top) formulas; structure 1
    is neither."""
    bad = []
    if 3 not in allowed:
        bad.append(s3)
    if 2 not in allowed:
        bad.append(s2)
    if 1 not in allowed:
        bad.append(D.and_(D.not_(s2), D.not_(s3)))
    return D.or_(*bad)

class _Instance:
    """Grounds one action with its arguments (and ground choices) into :class:`GroundAction`s."""

    def __init__(self, ctx: _Ctx, action: Action, knowledge, is_goal: bool) -> None:
        self.ctx, self.action, self.knowledge, self.is_goal = ctx, action, knowledge, is_goal
        self.order = bind_order(action)
        self.rows = [r for r in action.rows if not r.involves_hand]

    # roles -> {object: membership (DNF)}
    def bind(self, args: Mapping[str, str], pieces: Sequence[str], choice: Mapping[str, str]):
        ctx, a = self.ctx, self.action
        M: dict[str, dict[str, object]] = {}
        new_iter = iter(pieces)
        for role in self.order:
            spec = a.roles[role]
            if spec.is_arg:
                M[role] = {args[role]: D.TRUE}
                continue
            base = M.get(spec.of)
            if base is None:
                raise NotGroundable(f"action {a.id}: role {role} reads role {spec.of}, bound later")
            if spec.kind != "new" and (len(base) != 1 or next(iter(base.values())) != D.TRUE):
                raise NotGroundable(f"action {a.id}: role {role} is derived from the set role "
                                    f"{spec.of}; the grounded encoding derives roles of one object")
            x = next(iter(base))
            if spec.kind == "rests_on":
                M[role] = {y: ctx.ON(x, y) for y in ctx.scene_objs if ctx.ON(x, y)}
            elif spec.kind == "ground":
                M[role] = {(x if x in ctx.support else choice[x]): D.TRUE}
            elif spec.kind == "contents":
                # all or nothing: nothing an intermediate action does hides anything, and an
                # action that frees an object's contents frees all of them, so an object holds
                # either everything it held at the start or nothing
                M[role] = {v: D.TRUE for v in ctx.scene_objs if ctx.INS(v, x)}
            elif spec.kind == "new":
                M[role] = {next(new_iter): D.TRUE}
            else:  # touching: everything touching x that no role bound before holds
                earlier = self.order[: self.order.index(role)]
                out = {}
                for y in ctx.scene_objs:
                    m = ctx.T(x, y)
                    for r in earlier:
                        if a.roles[r].kind == "contents":
                            continue  # hidden objects touch nothing
                        my = M[r].get(y)
                        if my is not None:
                            m = D.and_(m, D.not_(my))
                    if m:
                        out[y] = m
                M[role] = out
        return M

    def ground_needs(self, args: Mapping[str, str]) -> list[str]:
        """Non-support objects whose ground support is a role (chosen per instance)."""
        out = []
        for role in self.order:
            spec = self.action.roles[role]
            if spec.kind == "ground" and spec.of in args and args[spec.of] not in self.ctx.support:
                out.append(args[spec.of])
        return out

    def build(self, args: Mapping[str, str], pieces: Sequence[str], name: str,
              step: tuple[str, ...]) -> list[GroundAction]:
        ctx = self.ctx
        needs = list(dict.fromkeys(self.ground_needs(args)))
        out: list[GroundAction] = []
        for gs in itertools.product(sorted(ctx.support), repeat=len(needs)):
            choice = dict(zip(needs, gs))
            out += self._build(args, pieces, choice, name, step)
        return out

    def _build(self, args, pieces, choice, name, step) -> list[GroundAction]:
        ctx, a = self.ctx, self.action
        M = self.bind(args, pieces, choice)
        pre: list = [D.lit(REFUSED, False)]
        if self.is_goal:
            pre.append(D.lit(DONE, False))
        deferred: list = []
        if len(set(args.values())) != len(args):
            return []
        for r in a.args:
            if a.roles[r].kind != "arg_or_support" and args[r] in ctx.support:
                return []  # a support cannot be moved
            pre.append(D.not_(ctx.ABS(args[r])))
        for x, g in choice.items():
            pre.append(ctx.GND(x, g))
        for role in self.order:
            kind = a.roles[role].kind
            if kind in ("rests_on", "contents") and not M[role]:
                return []  # binding fails: nothing to rest on / nothing inside
            if kind == "contents":
                x = next(iter(M[a.roles[role].of]))
                pre += [ctx.INS(v, x) for v in M[role]]
        known = _known(pre)
        if known is None:
            return []

        def present(role: str, x: str):
            kind = a.roles[role].kind if role in a.roles else "arg"
            if kind in ("contents", "new"):
                return D.FALSE
            return D.TRUE  # arguments (precondition), touching/rests_on/ground members

        # rests_on roles of an object that rests on one object in every state (ctx.single):
        # "for every member" is "for the one member", so their checks join one disjunction
        # over the candidates instead of conditional effects
        one = {r: next(iter(M[a.roles[r].of])) for r in self.order
               if a.roles[r].kind == "rests_on" and next(iter(M[a.roles[r].of])) in ctx.single}
        per_z: dict[str, dict[str, list]] = {r: {} for r in one}

        def check(cond, want, roles=(), objs=()) -> None:
            if cond == D.TRUE:
                if want != D.TRUE:
                    pre.append(want)
                return
            if not cond:
                return
            loose = [(r, o) for r, o in zip(roles, objs) if M[r][o] != D.TRUE]
            if len(loose) == 1 and loose[0][0] in one:
                r, o = loose[0]
                per_z[r].setdefault(o, []).append(want)
                return
            viol = _violation(cond, want)
            if viol:
                deferred.append(viol)

        for row in self.rows:  # layer 1
            if row.first == "*":
                continue
            for x, mx in M.get(row.a, {}).items():
                for y, my in M.get(row.b, {}).items():
                    if x == y:
                        continue
                    both = D.and_(present(row.a, x), present(row.b, y))
                    want = {"T": D.and_(both, ctx.T(x, y)), "N": D.and_(both, D.not_(ctx.T(x, y))),
                            "A": D.not_(present(row.a, x))}[row.first]
                    check(D.and_(mx, my), want, (row.a, row.b), (x, y))
        for role, allowed in a.structure_pre.items():  # layer 2
            for x, mx in M.get(role, {}).items():
                if x in ctx.support or present(role, x) == D.FALSE:
                    continue
                check(mx, self.structure_ok(x, allowed), (role,), (x,))
        known = _known(pre)
        if known is None:
            return []
        for ra, rb in a.same_support:
            for x, mx in M.get(ra, {}).items():
                for y, my in M.get(rb, {}).items():
                    if x == y:
                        continue
                    cond = D.and_(mx, my)
                    common = D.or_(*[D.and_(ctx.ON(x, z), ctx.ON(y, z)) for z in ctx.scene_objs])
                    if cond == D.TRUE:
                        on_x = [r for r, ox in one.items() if ox == x]
                        if on_x:  # the common support is x's one support
                            for z in M[on_x[0]]:
                                per_z[on_x[0]].setdefault(z, []).append(ctx.ON(y, z))
                        else:
                            pre.append(common)
                        continue
                    # a member touching x shares a support with x only if it is beside x
                    if D.and_(cond, D.not_(ctx.T(x, y))):
                        raise NotGroundable(f"action {a.id}: same_support {ra}/{rb} over a set "
                                            "role whose members need not touch")
                    if D.assume(D.and_(cond, ctx.BES(x, y)), known):
                        raise NotGroundable(f"action {a.id}: same_support {ra}/{rb} over a set "
                                            "role that may hold objects beside")
                    deferred.append(D.and_(cond, D.not_(ctx.BES(x, y))))
        if self.knowledge is not None:
            for rule in self.knowledge.by_action.get(a.id, ()):
                for x, mx in M.get(rule.role, {}).items():
                    check(mx, self.rule_holds(rule, x), (rule.role,), (x,))
        for r, zs in per_z.items():
            if zs:
                pre.append(D.or_(*[D.and_(m, *zs.get(z, [])) for z, m in M[r].items()]))
        known = _known(pre)
        if known is None:
            return []
        for ra, rb in a.same_support:  # both single: same level, so neither rests on the other
            if len(M.get(ra, {})) == 1 and len(M.get(rb, {})) == 1:
                (x, mx), = M[ra].items()
                (y, my), = M[rb].items()
                if mx == D.TRUE and my == D.TRUE and x != y:
                    known[("rests-on", x, y)] = False
                    known[("rests-on", y, x)] = False
        try:
            effects, post_pre, post_def = self.outcome(M, args, choice, known)
        except D.TooBig as e:
            raise NotGroundable(f"action {a.id}: a condition grows too large ({e} terms)") from e
        pre += post_pre
        deferred += post_def
        known = _known(pre)
        if known is None:
            return []
        # disjunctions simplified by the literals the precondition fixes, and without the
        # terms no reachable state has (ctx.reachable)
        pre = [ctx.reachable(p if D.is_conj(p) else D.assume(p, known)) for p in pre]
        pre = [p for p in pre if p != D.TRUE]
        if any(not p for p in pre):
            return []
        effs = []
        for viol in deferred:
            v = ctx.reachable(_slim(D.assume(viol, known)), known)
            for t in D.terms(v):
                if len(t) == 1:  # a one-literal violation: its negation is a precondition
                    pre.append(D.lit(t[0][0], not t[0][1]))
                    continue
                effs.append((frozenset(t), (REFUSED, True)))
        if _known(pre) is None:
            return []
        if self.is_goal:
            effs.append((frozenset(), (DONE, True)))
        else:
            for cond, lit in effects:
                c = ctx.reachable(D.assume(cond, known), known)
                for t in D.terms(c):
                    effs.append((frozenset(t), lit))
        binding = {r: tuple(sorted(M[r], key=ctx.index.get)) if all(m == D.TRUE for m in M[r].values())
                   else ("(" + a.roles[r].kind + " " + a.roles[r].of + ")",) for r in self.order}
        marks = [(c, lit[0]) for c, lit in effs if lit[0][0] == "@ground"]
        effs = [e for e in effs if e[1][0][0] != "@ground"]
        xs = sorted({atom[2] for _, atom in marks})
        out = []
        for gs in itertools.product(sorted(ctx.support), repeat=len(xs)):
            # the ground of each object X the moved objects come to rest on alone: a choice,
            # fixed by (ground-of X g) in the precondition
            more = dict(zip(xs, gs))
            pre2 = pre + [ctx.GND(x, g) for x, g in more.items()]
            effs2 = list(effs)
            for c, (_, x, X) in marks:
                for sup in sorted(ctx.support):
                    effs2.append((c, (("ground-of", x, sup), sup == more[X])))
            full = {**choice, **more}
            gname = name + "".join(f"--{g}" for g in full.values())
            out.append(GroundAction(gname, a, self.is_goal, step, binding, pre2, _dedupe(effs2)))
        return out

    def structure_ok(self, x: str, allowed) -> object:
        key = ("structure_ok", x, frozenset(allowed))
        if key not in self.ctx._memo:
            self.ctx._memo[key] = self._structure_ok(x, allowed)
        return self.ctx._memo[key]

    def _structure_ok(self, x: str, allowed) -> object:
        ctx = self.ctx
        s3 = D.or_(*[ctx.on_bare(y, x) for y in ctx.objs])
        s2 = D.or_(*[ctx.bes_bare(x, y) for y in ctx.objs])
        return D.not_(_forbidden_structure(s2, s3, allowed))

    def rule_holds(self, rule, x: str):
        ctx = self.ctx
        kinds = set(rule.kinds)
        if rule.condition == "kind":
            return D.const(ctx.kind.get(x) in kinds)
        of_kind = [y for y in ctx.objs if ctx.kind.get(y) in kinds]
        if rule.condition == "rests_on_kind":
            return D.or_(*[ctx.on_bare(x, y) for y in of_kind])
        return D.or_(*[D.or_(ctx.on_bare(y, x), _bare(ctx.INS(y, x))) for y in of_kind])

    # -- the effect, and the engine's outcome check ------------------------------------------------
    def pair_after(self, M, p: str, q: str, start):
        """Whether p touches q after the rows (a later row overrides an earlier one)."""
        v = start
        for row in self.rows:
            if row.last not in ("T", "N"):
                raise NotGroundable(f"action {self.action.id}: row {row.a}-{row.b} ends in A")
            ma, mb = M.get(row.a, {}), M.get(row.b, {})
            hit = D.or_(D.and_(ma.get(p, D.FALSE), mb.get(q, D.FALSE)),
                        D.and_(ma.get(q, D.FALSE), mb.get(p, D.FALSE)))
            if not hit:
                continue
            v = D.or_(hit, v) if row.last == "T" else D.and_(D.not_(hit), v)
        return v

    def outcome(self, M, args, choice, known):
        """(effects, preconditions, deferred checks) of the action's outcome (see module doc)."""
        ctx, a = self.ctx, self.action
        main = args.get("main")
        if main is None:
            raise NotGroundable(f"action {a.id} has no main role")
        why = action_locality(a)
        if why:
            raise NotGroundable(f"the grounded encoding needs local actions: {why}")
        effects: list = []
        pre: list = []
        deferred: list = []
        appear_roles = [r for r, s in a.roles.items() if s.kind in ("contents", "new")]
        others = [y for y in ctx.objs if y != main]
        pt = {y: self.pair_after(M, main, y, ctx.T(main, y)) for y in others}
        post = a.structure_post

        def post_check(s2, s3) -> None:
            s2, s3 = _slim(s2), _slim(s3)
            ok = D.assume(D.not_(_slim(_forbidden_structure(s2, s3, post))), known)
            if ok != D.TRUE:
                pre.append(ok)

        unchanged = not appear_roles and all(_equiv(pt[y], ctx.T(main, y), known) for y in others)
        if unchanged:  # no relation changes: the outcome is the current state
            s3 = D.or_(*[ctx.on_bare(y, main) for y in ctx.objs])
            s2 = D.or_(*[ctx.bes_bare(main, y) for y in ctx.objs])
            post_check(s2, s3)
            return effects, pre, deferred
        same = set()  # single roles that share a support with main (same level)
        for ra, rb in a.same_support:
            for r1, r2 in ((ra, rb), (rb, ra)):
                if r1 == "main" and len(M.get(r2, {})) == 1:
                    (y, m), = M[r2].items()
                    if m == D.TRUE:
                        same.add(y)

        def scen(y: str, touching: bool, on: bool, bes: bool):
            k = {("touching",) + ctx.canon(main, y): touching, ("rests-on", main, y): on,
                 ("beside",) + ctx.canon(main, y): bes}
            if touching:
                k.update(ctx.present_facts(y))
            return ChainMap(k, known)

        keeps = all(D.assume(ctx.ON(main, y), known) == D.FALSE
                    or D.assume(pt[y], scen(y, True, True, False)) == D.TRUE for y in others)
        appearing = {p for r in appear_roles for p in M.get(r, {})}
        # every object main may come to touch shares its support (asked only where main keeps it)
        if keeps and all(y in same or y in appearing for y in others
                         if D.assume(pt[y], scen(y, False, False, False)) != D.FALSE):
            # main keeps what it rests on: same level; new neighbours share its support
            s2_terms = []
            for y in others:
                if y in appearing:  # an object that appears touching main is beside it
                    s2_terms.append(D.assume(pt[y], {("absent", y): False}))
                    continue
                on2 = D.and_(pt[y], ctx.ON(main, y))
                bes2 = D.and_(pt[y], D.or_(ctx.BES(main, y), D.const(y in same)
                                            if y not in ctx.support else D.FALSE))
                self.put(effects, ("touching",) + ctx.canon(main, y), pt[y], known, fluent=ctx.T(main, y))
                self.put(effects, ("rests-on", main, y), on2, known, fluent=ctx.ON(main, y))
                self.put(effects, ("beside",) + ctx.canon(main, y), bes2, known, fluent=ctx.BES(main, y))
                if y not in ctx.support:
                    s2_terms.append(bes2)
                if ctx.tracks_ground and not _equiv(on2, ctx.ON(main, y), known):
                    raise NotGroundable(f"action {a.id}: main keeps its level but changes what it "
                                        "rests on, so its ground support may change")
            post_check(D.or_(*s2_terms), D.FALSE)
        else:
            live = [y for y in others if D.assume(pt[y], known) != D.FALSE]
            if len(live) != 1 or D.assume(pt[live[0]], known) != D.TRUE:
                raise NotGroundable(f"action {a.id}: main's new level does not follow from its "
                                    "roles (it neither keeps its support nor ends on one object)")
            X = live[0]
            if X in [p for r in appear_roles for p in M.get(r, {})]:
                raise NotGroundable(f"action {a.id}: main ends on an object that appears")
            for y in others:
                self.put(effects, ("touching",) + ctx.canon(main, y), D.const(y == X), known,
                         fluent=ctx.T(main, y))
                self.put(effects, ("rests-on", main, y), D.const(y == X), known, fluent=ctx.ON(main, y))
                self.put(effects, ("beside",) + ctx.canon(main, y), D.FALSE, known,
                         fluent=ctx.BES(main, y))
            if ctx.tracks_ground:
                self.ground_effects(effects, main, X, choice, pre, known)
            post_check(D.FALSE, D.FALSE)
        for role in appear_roles:
            for p, mp in M.get(role, {}).items():
                self.appear(effects, M, role, p, mp, main, choice, pre, known)
        return effects, pre, deferred

    def ground_effects(self, effects, x: str, X: str, choice, pre, known) -> None:
        """x now rests on X alone: x's ground is X's (a choice when X is not a support)."""
        ctx = self.ctx
        if X in ctx.support:
            g = X
        else:
            g = choice.get(X)
            if g is None:  # one instance per ground of X (expanded in _build)
                effects.append((D.TRUE, (("@ground", x, X), True)))
                return
        for s in sorted(ctx.support):
            self.put(effects, ("ground-of", x, s), D.const(s == g), known, fluent=ctx.GND(x, s))

    def appear(self, effects, M, role: str, p: str, mp, main: str, choice, pre, known) -> None:
        ctx, a = self.ctx, self.action
        appears = D.or_(*[D.or_(*[m for y, m in M.get(row.b, {}).items() if y != p])
                          for row in self.rows if row.a == role and row.last in ("T", "N")])
        cond = D.assume(D.and_(mp, appears), known)
        if not cond:
            return
        hidden = {("absent", p): True}
        if D.is_conj(mp):
            hidden.update({atom: pos for atom, pos in D.literals(mp)})
        for y in ctx.objs:
            if y != p:
                hidden[("touching",) + ctx.canon(p, y)] = False
        ptp = {y: D.assume(self.pair_after(M, p, y, D.FALSE), hidden) for y in ctx.objs if y != p}
        live = [y for y, v in ptp.items() if D.assume(v, known) != D.FALSE]
        effects.append((cond, (("absent", p), False)))
        for h, k in ctx.inside0:
            if h == p:
                effects.append((cond, (("inside", p, k), False)))
        if main in live and D.assume(ptp[main], known) == D.TRUE and all(
                y == main or _equiv(ptp[y], ctx.ON(main, y), known) for y in live):
            # next to main and on what main rests on: p is at main's level, beside it
            if not self.is_goal and main not in ctx.single:
                raise NotGroundable(f"action {a.id}: {role} appears on the several objects main "
                                    "rests on")
            effects.append((cond, (("touching",) + ctx.canon(p, main), True)))
            effects.append((cond, (("beside",) + ctx.canon(p, main), True)))
            for y in live:
                if y != main:
                    c = D.and_(cond, ctx.ON(main, y))
                    effects.append((c, (("touching",) + ctx.canon(p, y), True)))
                    effects.append((c, (("rests-on", p, y), True)))
            if ctx.tracks_ground:
                for s in sorted(ctx.support):
                    effects.append((D.and_(cond, ctx.GND(main, s)), (("ground-of", p, s), True)))
            return
        if len(live) != 1 or D.assume(ptp[live[0]], known) != D.TRUE or live[0] == main:
            raise NotGroundable(f"action {a.id}: {role} appears next to more than one object "
                                "or next to main")
        X = live[0]
        effects.append((cond, (("touching",) + ctx.canon(p, X), True)))
        effects.append((cond, (("rests-on", p, X), True)))
        if ctx.tracks_ground:
            g = X if X in ctx.support else choice.get(X)
            if g is None:
                effects.append((cond, (("@ground", p, X), True)))
            else:
                effects.append((cond, (("ground-of", p, g), True)))

    def put(self, effects, atom, new, known, fluent=None) -> None:
        """``atom := new`` (``fluent``: the atom's formula with the literals it implies)."""
        cur = fluent if fluent is not None else D.lit(atom)
        new = D.assume(new, known)
        cur_now = D.assume(cur, known)
        if not new:  # the cheap cases first: false after (a delete where it may hold)
            if cur_now:
                effects.append((D.TRUE, (atom, False)))
            return
        if new == D.TRUE:  # true after (an add where it may not hold)
            if cur_now != D.TRUE:
                effects.append((D.TRUE, (atom, True)))
            return
        if new == cur or new == cur_now or _equiv(new, cur, known):
            return
        # an add where the atom holds and a delete where it does not change nothing
        pos = frozenset(t for t in new if (atom, True) not in t)
        if pos:
            effects.append((pos, (atom, True)))
        if cur_now:
            neg = frozenset(t for t in D.not_(new) if (atom, False) not in t)
            if neg:
                effects.append((neg, (atom, False)))


def _bare(f):
    """``inside`` without the ``absent`` it implies."""
    return frozenset(frozenset(x for x in t if x[0][0] != "absent") for t in f)


def _slim(f):
    """Drop literals a term's other literals imply (``beside``/``rests-on`` imply touching),
    so that negating the formula stays small."""
    out = []
    for t in f:
        implied = {frozenset(atom[1:]) for atom, pos in t if pos and atom[0] in ("beside", "rests-on")}
        present = {o for atom, pos in t if pos and atom[0] in ("beside", "rests-on", "touching")
                   for o in atom[1:]}
        out.append(frozenset(x for x in t if not (x[1] and x[0][0] == "touching"
                                                  and frozenset(x[0][1:]) in implied)
                             and not (not x[1] and x[0][0] == "absent" and x[0][1] in present)))
    return D.or_(*[frozenset({t}) for t in out]) if out else D.FALSE


def _violation(cond, want):
    """``cond and not want``, cheaply where ``want`` is a conjunction of literals."""
    if len(want) != 1:
        return D.and_(cond, D.not_(want))
    (w,) = want
    terms = []
    for t in cond:
        for atom, pos in w:
            if (atom, pos) in t or (atom, not pos) in t:
                if (atom, not pos) in t:
                    terms.append(t)
                    break
                continue
            terms.append(t | {(atom, not pos)})
    return D.or_(*[frozenset({t}) for t in terms if D._consistent(t)]) if terms else D.FALSE


def _equiv(a, b, known) -> bool:
    """Are ``a`` and ``b`` the same formula wherever ``known`` holds?"""
    return not D.assume(D.and_(a, D.not_(b)), known) and not D.assume(D.and_(b, D.not_(a)), known)


def _known(pre) -> dict | None:
    """The literals the precondition fixes; ``None`` when it contradicts itself."""
    out: dict = {}
    for part in pre:
        if not part:
            return None
        if D.is_conj(part):
            for atom, positive in D.literals(part):
                if out.get(atom, positive) != positive:
                    return None
                out[atom] = positive
    return out


def _dedupe(effs):
    seen, out = set(), []
    for e in effs:
        if e not in seen:
            seen.add(e)
            out.append(e)
    return out


def _ident(*parts: str) -> str:
    return "--".join(parts)


class CompileTimeout(Exception):
    """Grounding took longer than the caller's ``deadline``."""


def compile_grounded(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology,
                     knowledge=None, *, deadline: float | None = None) -> GroundedProblem:
    """The grounded encoding of ``scene`` and ``goal`` (see the module docstring); raises
    :class:`NotGroundable` (an :class:`InputError`) where it cannot be exact, and
    :class:`CompileTimeout` past ``deadline`` (a ``time.monotonic()`` value)."""
    world, state = scene.world, scene.state
    if state.origin:
        raise InputError("scenes with pieces made during planning cannot be exported")
    g = resolve_goal(scene, goal, ontology)
    if not isinstance(g, (Goal, RelationGoal)):
        raise NotGroundable("the grounded encoding covers single targets and relations; stage "
                            "sequences use --encoding derived")
    if not Analysis(state, world.supports).grounded():
        raise NotGroundable("the grounded encoding needs every present object on a support")
    inter = list(ontology.intermediate())
    modelled = inter + ([g.action] if isinstance(g, Goal) else [])
    tracks = any(s.kind == "ground" for act in modelled for s in act.roles.values())
    ctx = _Ctx(scene, g, tracks)
    for act in inter:
        if any(s.kind == "new" for s in act.roles.values()):
            raise NotGroundable(f"action {act.id}: intermediate actions cannot create pieces")
    # actions that make objects appear first, without the one-resident limit: where their
    # objects may appear is part of that limit (one_resident_limit)
    appearing = [a for a in inter if any(s.kind == "contents" for s in a.roles.values())]
    by_action: dict[str, list[GroundAction]] = {}
    for act in appearing:
        by_action[act.id] = _ground_action(ctx, act, knowledge, scene, deadline)
    ctx.multi = one_resident_limit(ctx, scene, inter, [x for act in appearing for x in by_action[act.id]])
    for act in inter:
        if act.id not in by_action:
            by_action[act.id] = _ground_action(ctx, act, knowledge, scene, deadline)
    actions: list[GroundAction] = [x for act in inter for x in by_action[act.id]]
    if isinstance(g, Goal):
        act = g.action
        inst = _Instance(ctx, act, knowledge, True)
        combo = tuple(ctx.names.pddl(g.args[r]) for r in act.args)
        pieces = tuple(ctx.stage_pieces[0])
        args = dict(zip(act.args, combo))
        actions += _build_all(inst, args, pieces, _ident("goal-" + act.id, *combo, *pieces),
                              ("goal-" + act.id,) + combo + pieces)
        goal_parts = [D.lit(DONE), D.lit(REFUSED, False)]
    else:
        goal_parts = [D.lit(REFUSED, False)] + [_literal(ctx, rel) for rel in g.relations]
    init = state_facts(ctx, world, state)
    for p, _ in ctx.pieces:
        init.add(("absent", p))
    name = sanitise(scene.name or "scene")
    out = GroundedProblem(name, ctx.objs, init, goal_parts, actions, ctx.names, str(g), tracks)
    out._ctx = ctx
    return out


def _ground_action(ctx: _Ctx, act: Action, knowledge, scene: Scene,
                   deadline: float | None) -> list[GroundAction]:
    """Every instance of the intermediate action ``act`` over the problem's objects."""
    import time
    inst = _Instance(ctx, act, knowledge, False)
    cands = {r: [o for o in ctx.scene_objs if act.roles[r].kind == "arg_or_support"
                 or o not in ctx.support] for r in act.args}
    out: list[GroundAction] = []
    for combo in itertools.product(*[cands[r] for r in act.args]):
        if len(set(combo)) != len(combo):
            continue
        args = dict(zip(act.args, combo))
        out += _build_all(inst, args, (), _ident(act.id, *combo), (act.id,) + combo)
        if deadline is not None and time.monotonic() > deadline:
            raise CompileTimeout(f"grounding {scene.name or 'the scene'} took too long")
    return out


def one_resident_limit(ctx: _Ctx, scene: Scene, inter: Sequence[Action],
                       appear_actions: Sequence[GroundAction]) -> set[str] | None:
    """The objects that may hold two objects at once in a reachable state; every other
    non-support holds at most one. ``None`` where no such limit follows from the ontology.

    Why: where every intermediate action has *clear landing*
    (:attr:`secplan.sec.heuristic.OntologyFacts.clear_landing`: main comes to rest on a new
    object only when nothing rests on it, or on a support) and only main and appearing objects
    change relations (the locality the encoding needs anyway), a non-support gains a second
    object resting on it only through an object that *appears* on it. So the objects that may
    hold two are the supports, those holding two or more at the start, and those an appearing
    object may come to rest on (read off the ground effects of the actions that make objects
    appear, ``appear_actions``). A target step is the plan's last, so what it makes appear
    (pieces) does not count. Terms that need two objects on one of the others are unreachable
    and dropped (:meth:`_Ctx.reachable`): the common support of two pushed objects is then
    one of a few candidates instead of any object - the grounded problem shrinks from about
    n^3 to n^2 operators.
    """
    if not inter or not OntologyFacts.of(list(inter)).clear_landing:
        return None
    world, state = scene.world, scene.state
    an = Analysis(state, world.supports)
    count: dict[str, int] = {}
    for i in range(len(ctx.scene_objs)):
        for j in bits(an.rests_on(i)):
            z = ctx.scene_objs[j]
            count[z] = count.get(z, 0) + 1
    multi = set(ctx.support) | {z for z, k in count.items() if k >= 2}
    hidden = {ctx.scene_objs[i] for i in bits(state.absent)}
    for ga in appear_actions:
        for _, ((name, *xs), add) in ga.effects:
            if add and name == "rests-on" and xs[0] in hidden:
                multi.add(xs[1])
    return multi


def _build_all(inst: _Instance, args, pieces, name, step) -> list[GroundAction]:
    """The instances of one argument tuple (one per ground choice)."""
    return inst.build(args, pieces, name, step)


def _literal(ctx: _Ctx, rel):
    """A goal literal over the fluents, as one literal (the fluents already imply what the
    relation needs: ``rests-on`` and ``beside`` only hold between touching present objects),
    so that the goal stays a conjunction of literals: a disjunctive goal would make Fast
    Downward's translator write an axiom, which LM-cut refuses."""
    names = ctx.names
    x, *rest = [names.pddl(a) for a in rel.args]
    if rel.name == "absent":
        f = ctx.ABS(x)
    else:
        (y,) = rest
        if rel.name == "on":
            f = ctx.on_bare(x, y)
        elif rel.name == "beside":
            f = ctx.bes_bare(x, y)
        elif rel.name == "touching":
            f = D.FALSE if x == y or {x, y} & ctx.piece_set else D.lit(("touching",) + ctx.canon(x, y))
        elif rel.name == "inside":
            f = D.lit(("inside", x, y)) if (x, y) in ctx.inside0 else D.FALSE
        else:
            raise InputError(f"goal: unknown relation {rel.name!r}")
    return f if rel.positive else D.not_(f)


@dataclass
class UPGrounded:
    """The grounded files read by UP's ``PDDLReader`` (the UP route of ``--encoding grounded``:
    no axioms, so the reader takes them as they are). ``problem`` is the UP problem; plans
    come back as ground action names, which :meth:`GroundedProblem.steps` maps."""

    problem: object
    read_seconds: float


def to_up(gp: GroundedProblem) -> UPGrounded:
    """``gp`` as a unified-planning problem, through UP's PDDL reader on its text."""
    import tempfile
    import time
    from pathlib import Path

    from unified_planning.io import PDDLReader

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="secplan-up-") as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(gp.domain_pddl())
        p.write_text(gp.problem_pddl())
        prob = PDDLReader().parse_problem(str(d), str(p))
    return UPGrounded(prob, time.perf_counter() - t0)
