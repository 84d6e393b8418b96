"""The symbolic layer above the SEC planner (thesis Fig. 3.22, Sec. 3.3.3).

The thesis keeps object knowledge out of the SEC planner: a symbolic planner expands the goal
("to cut, the cucumber must first be on a cutting board") and hands targets to the SEC
planner, which fills in the rearrangements. Here:

1. :func:`compile_task` turns knowledge rules (:mod:`secplan.sec.knowledge`) and a goal (a
   target action, a sequence of stages, or a recipe expanded by :mod:`secplan.sec.recipes`)
   into a :class:`SymbolicTask`: action schemas over objects, their kinds and two relations,
   ``on(x, y)`` (x rests on y) and ``holds(x, y)`` (y rests on or is hidden in x). No axioms:
   the SEC level's structures are left to the SEC planner.
2. :func:`to_up` writes the task as a ``unified_planning.model.Problem``; any UP
   ``OneshotPlanner`` solves it (``fast-downward`` by default, ``pyperplan`` too).
   :func:`solve_native` is secplan's own breadth-first search on the same schemas (grounded
   here), for speed: it gives optimal symbolic plans in-process.
3. :func:`to_sec_goal`: each ``place(x, from, to)`` step becomes the target
   ``put_on_top(x, to)``, each stage step the stage itself; the result is the goal sequence the SEC
   planner plans (:func:`plan_symbolic`).

Schemas (``?`` marks a parameter):

* ``place(?x, ?from, ?to)`` - pre ``mover(?x) present(?x) on(?x, ?from) dest(?x, ?to)
  present(?to)``; eff ``on(?x, ?to) holds(?to, ?x)``, not ``on(?x, ?from) holds(?from, ?x)``.
  Movers and destinations are only the objects the rules or the goal's ``on`` literals make
  relevant, which keeps grounding small.
* ``stage<k>`` per goal stage, in order (``todo<k>``, ``done<k-1>`` -> ``done<k>``): a target
  stage takes one parameter per ``rests_on_kind`` / ``contains_kind`` rule on an argument role
  (``on(obj, ?y) ok_<rule>(?y)`` / ``holds(obj, ?y) ok_<rule>(?y)``); a failed ``kind`` rule
  gives the never-true ``never``. Pieces the target makes become present on what their
  parent rests on. A relation stage's positive ``on`` literals take effect; its other
  literals are left to the SEC level.
"""

from __future__ import annotations

import os
import re
import tempfile
import time
from collections import deque
from collections.abc import Iterable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from secplan.sec.goal import AnyGoal, Goal, GoalSequence, Relation, RelationGoal, Stage, stages_of
from secplan.sec.state import Analysis, bits, piece_name

from secplan.errors import InputError

Atom = tuple[str, ...]  # (fluent, term, ...); a term starting with '?' is a parameter

PLANNERS = ("fast-downward", "pyperplan", "native")


@dataclass(frozen=True)
class Schema:
    """A lifted action: parameters (type ``thing``), preconditions and effects as atoms."""

    name: str
    params: tuple[str, ...]
    pre: tuple[Atom, ...]
    add: tuple[Atom, ...]
    delete: tuple[Atom, ...]
    stage: int | None = None  # the goal stage this schema reaches; None for place
    text: str = ""  # the stage as written (how a stage step is shown)


@dataclass
class SymbolicTask:
    """A symbolic planning task: objects, fluents, initial atoms, schemas, goal."""

    objects: list[str]
    fluents: dict[str, int]
    init: set[Atom]
    schemas: list[Schema]
    goal: tuple[Atom, ...]
    stages: tuple[Stage, ...]
    notes: list[str] = field(default_factory=list)

    @property
    def statics(self) -> set[str]:
        """Fluents no schema changes."""
        changed = {a[0] for s in self.schemas for a in s.add + s.delete}
        return set(self.fluents) - changed


@dataclass(frozen=True)
class SymStep:
    """One step of a symbolic plan: a schema with its objects."""

    schema: Schema
    args: tuple[str, ...]

    def label(self) -> str:
        if self.schema.stage is not None:
            return self.schema.text
        return f"{self.schema.name}({', '.join(self.args)})" if self.args else self.schema.name

    def binding(self) -> dict[str, str]:
        return dict(zip(self.schema.params, self.args))


@dataclass
class SymbolicPlan:
    """What a symbolic planner returned: ``status`` solved | unsolvable | limit."""

    status: str
    steps: list[SymStep]
    planner: str
    seconds: float
    reason: str = ""

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def labels(self) -> list[str]:
        return [s.label() for s in self.steps]


def _ident(text: str) -> str:
    out = re.sub(r"\W", "_", text)
    return out if out[:1].isalpha() else f"x_{out}"


# ------------------------------------------------------------------------------ compile


def compile_task(scene, goal: AnyGoal, knowledge=None, *,
                 banned: Iterable[tuple[str, str]] = ()) -> SymbolicTask:
    """The symbolic task of reaching ``goal`` (its stages, in order) from ``scene`` under the
    knowledge rules. ``banned`` pairs ``(x, to)`` are placements the caller found impossible
    on the SEC level (the execution loop's symbolic replanning)."""
    world, state = scene.world, scene.state
    an = Analysis(state, world.supports)
    names = world.all_names(state)
    present = [i for i in range(len(names)) if not state.absent >> i & 1]
    kind = {names[i]: world.kind(state, i) for i in range(len(names))}
    objects = list(names)
    init: set[Atom] = set()
    for i in present:
        init.add(("present", names[i]))
        for j in bits(an.rests_on(i)):
            init.add(("on", names[i], names[j]))
            init.add(("holds", names[j], names[i]))
    for hidden, holder in state.inside:
        init.add(("holds", names[holder], names[hidden]))
    stages = stages_of(goal)
    rules = knowledge.rules if knowledge is not None else ()
    fluents = {"on": 2, "holds": 2, "present": 1, "mover": 1, "dest": 2, "never": 0}
    notes: list[str] = []
    movers: set[str] = set()
    dest_kinds: set[str] = set()
    dests: set[tuple[str, str]] = set()
    rule_ok = {}
    for r in rules:
        fl = f"ok_{_ident(r.id)}"
        rule_ok[r.id] = fl
        fluents[fl] = 1
        for n in objects:
            if kind.get(n, n) in r.kinds:  # as Rule.holds: by kind only
                init.add((fl, n))
    # pieces, named as the SEC planner will name them
    count: dict[str, int] = {}
    for parent in state.origin:
        count[names[parent]] = count.get(names[parent], 0) + 1
    schemas: list[Schema] = []
    for k, stage in enumerate(stages):
        fluents[f"todo{k}"] = 0
        fluents[f"done{k}"] = 0
        init.add((f"todo{k}",))
        pre: list[Atom] = [(f"todo{k}",)] + ([(f"done{k - 1}",)] if k else [])
        add: list[Atom] = [(f"done{k}",)]
        delete: list[Atom] = [(f"todo{k}",)]
        params: list[str] = []
        if isinstance(stage, RelationGoal):
            for lit_i, rel in enumerate(stage.relations):
                if rel.name == "on" and rel.positive:
                    x, y = rel.args
                    p = f"?from{lit_i}"
                    params.append(p)
                    pre.append(("on", x, p))
                    delete += [("on", x, p), ("holds", p, x)]
                    add += [("on", x, y), ("holds", y, x)]
                    movers.add(x)
                    dests.add((x, y))
            schemas.append(Schema(f"stage{k}", tuple(params), tuple(pre), tuple(add),
                                  tuple(delete), k, str(stage)))
            continue
        assert isinstance(stage, Goal)
        for r in rules:
            if stage.action.id not in r.actions or r.role not in stage.args:
                continue
            obj = stage.args[r.role]
            if r.condition == "kind":
                if kind.get(obj, obj) not in r.kinds:
                    pre.append(("never",))
                    notes.append(f"rule {r.id}: {r.role} {obj} is of kind {kind.get(obj, obj)!r}, "
                                 f"not {', '.join(r.kinds)} (kinds never change)")
                continue
            p = f"?{_ident(r.id)}"
            params.append(p)
            if r.condition == "rests_on_kind":
                pre += [("on", obj, p), (rule_ok[r.id], p)]
                movers.add(obj)
                dest_kinds.update(r.kinds)
            else:  # contains_kind: something of the kinds on top of or inside obj
                pre += [("holds", obj, p), (rule_ok[r.id], p)]
                for n in objects:
                    if kind.get(n, n) in r.kinds:
                        movers.add(n)
                        dests.add((n, obj))
        made = [stage.args[spec.of] for spec in stage.action.roles.values() if spec.kind == "new"]
        for parent in made:
            count[parent] = count.get(parent, 0) + 1
            piece = piece_name(parent, count[parent])
            objects.append(piece)
            kind[piece] = kind.get(parent, parent)
            for r in rules:
                if kind[piece] in r.kinds:
                    init.add((rule_ok[r.id], piece))
            p = f"?under_{_ident(parent)}"
            if p not in params:
                params.append(p)
                pre.append(("on", parent, p))
            add += [("present", piece), ("on", piece, p), ("holds", p, piece)]
        schemas.append(Schema(f"stage{k}", tuple(params), tuple(pre), tuple(add), tuple(delete), k,
                              str(stage)))
    banned_set = set(banned)
    for x in movers:
        init.add(("mover", x))
        for t in objects:
            if t != x and (kind.get(t, t) in dest_kinds or (x, t) in dests) \
                    and (x, t) not in banned_set:
                init.add(("dest", x, t))
    place = Schema("place", ("?x", "?from", "?to"),
                   (("mover", "?x"), ("present", "?x"), ("on", "?x", "?from"),
                    ("dest", "?x", "?to"), ("present", "?to")),
                   (("on", "?x", "?to"), ("holds", "?to", "?x")),
                   (("on", "?x", "?from"), ("holds", "?from", "?x")))
    goal_atoms = ((f"done{len(stages) - 1}",),)
    return SymbolicTask(objects, fluents, init, [place] + schemas, goal_atoms, tuple(stages), notes)


# ------------------------------------------------------------------------------ UP


def to_up(task: SymbolicTask):
    """The task as a ``unified_planning.model.Problem`` (flat typing, positive conditions)."""
    from unified_planning.model import Fluent, InstantaneousAction, Object, Problem
    from unified_planning.shortcuts import BoolType, UserType

    thing = UserType("thing")
    problem = Problem("secplan_symbolic")
    up_names = _up_names(task.objects)
    objs = {n: Object(up_names[n], thing) for n in task.objects}
    problem.add_objects(objs.values())
    fl = {}
    for name, arity in task.fluents.items():
        f = Fluent(name, BoolType(), **{f"a{i}": thing for i in range(arity)})
        fl[name] = f
        problem.add_fluent(f, default_initial_value=False)
    for s in task.schemas:
        act = InstantaneousAction(s.name, **{p[1:]: thing for p in s.params})
        par = {p: act.parameter(p[1:]) for p in s.params}

        def term(t: str, par=par):
            return par[t] if t.startswith("?") else objs[t]

        def expr(a: Atom, term=term):
            return fl[a[0]](*[term(t) for t in a[1:]])

        for a in s.pre:
            act.add_precondition(expr(a))
        for a in s.delete:
            if a not in s.add:
                act.add_effect(expr(a), False)
        for a in s.add:
            act.add_effect(expr(a), True)
        problem.add_action(act)
    for a in sorted(task.init):
        problem.set_initial_value(fl[a[0]](*[objs[t] for t in a[1:]]), True)
    for a in task.goal:
        problem.add_goal(fl[a[0]](*[objs[t] for t in a[1:]]))
    return problem


def _up_names(objects: Sequence[str]) -> dict[str, str]:
    from secplan.pddl.names import unique_names

    return unique_names(objects, _ident, "_")


@contextmanager
def _private_cwd():
    """Run in a fresh temporary folder: Fast Downward's driver writes ``output.sas`` into the
    working directory, so two runs side by side (pytest -n 2, two shells) read each other's
    translation."""
    old = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="secplan-sym-") as tmp:
        os.chdir(tmp)
        try:
            yield
        finally:
            os.chdir(old)


def solve_up(task: SymbolicTask, planner: str = "fast-downward",
             timeout: float | None = 60.0) -> SymbolicPlan:
    """Solve with the UP ``OneshotPlanner`` named ``planner`` (the ``pddl`` extra)."""
    try:
        from unified_planning.engines import PlanGenerationResultStatus as St
        from unified_planning.shortcuts import OneshotPlanner, get_environment
    except ImportError:
        from secplan.errors import MissingExtraError

        raise MissingExtraError("pddl", "unified_planning") from None

    get_environment().credits_stream = None
    t0 = time.perf_counter()
    problem = to_up(task)
    back = {v: k for k, v in _up_names(task.objects).items()}
    by_name = {s.name: s for s in task.schemas}
    with _private_cwd(), OneshotPlanner(name=planner) as engine:
        # pyperplan takes no timeout (UP warns and ignores it); the symbolic tasks are small
        res = engine.solve(problem, timeout=None if planner == "pyperplan" else timeout)
    secs = time.perf_counter() - t0
    if res.status in (St.SOLVED_SATISFICING, St.SOLVED_OPTIMALLY):
        steps = [SymStep(by_name[ai.action.name], tuple(back[str(p)] for p in ai.actual_parameters))
                 for ai in res.plan.actions]
        return SymbolicPlan("solved", steps, planner, secs)
    if res.status in (St.UNSOLVABLE_PROVEN, St.UNSOLVABLE_INCOMPLETELY):
        return SymbolicPlan("unsolvable", [], planner, secs, "; ".join(task.notes))
    return SymbolicPlan("limit", [], planner, secs, f"{planner}: {res.status.name}")


# ------------------------------------------------------------------------------ native


def ground(task: SymbolicTask) -> list[tuple[Schema, tuple[str, ...], frozenset, frozenset, frozenset]]:
    """Every ground action whose static preconditions hold: ``(schema, args, pre, add, del)``.

    Parameters are bound atom by atom along the preconditions: a static atom binds from the
    initial atoms, a dynamic one (only ``on`` binds here) from every object.
    """
    statics = task.statics
    order = {o: i for i, o in enumerate(task.objects)}
    # static facts in the scene's object order (a set's order depends on the hash seed):
    # ground actions, and so the native search's ties, follow the object order
    init = sorted(task.init, key=lambda a: (a[0], tuple(order.get(t, -1) for t in a[1:])))
    out = []
    for s in task.schemas:
        def rec(i: int, env: dict[str, str], s=s) -> Iterable[dict[str, str]]:
            if i == len(s.pre):
                if all(p in env for p in s.params):
                    yield env
                else:
                    free = [p for p in s.params if p not in env]
                    for o in task.objects:
                        yield from rec(i, {**env, free[0]: o})
                return
            atom = s.pre[i]
            terms = atom[1:]
            if atom[0] in statics:
                for fact in init:
                    if fact[0] != atom[0] or len(fact) != len(atom):
                        continue
                    new = dict(env)
                    ok = True
                    for t, v in zip(terms, fact[1:]):
                        if t.startswith("?"):
                            if new.setdefault(t, v) != v:
                                ok = False
                                break
                        elif t != v:
                            ok = False
                            break
                    if ok:
                        yield from rec(i + 1, new)
                return
            unbound = [t for t in terms if t.startswith("?") and t not in env]
            if not unbound:
                yield from rec(i + 1, env)
                return
            for o in task.objects:
                yield from rec(i, {**env, unbound[0]: o})

        def g(a: Atom, env: dict[str, str]) -> Atom:
            return (a[0],) + tuple(env.get(t, t) for t in a[1:])

        for env in rec(0, {}):
            pre = frozenset(g(a, env) for a in s.pre if a[0] not in statics)
            add = frozenset(g(a, env) for a in s.add)
            dele = frozenset(g(a, env) for a in s.delete) - add
            out.append((s, tuple(env[p] for p in s.params), pre, add, dele))
    return out


def solve_native(task: SymbolicTask, timeout: float | None = 60.0,
                 max_nodes: int = 1_000_000) -> SymbolicPlan:
    """Breadth-first search on the grounded task: a shortest symbolic plan (ties: the order
    of the ground actions, i.e. of the scene's objects)."""
    t0 = time.perf_counter()
    statics = task.statics
    acts = ground(task)
    start = frozenset(a for a in task.init if a[0] not in statics)
    goal = frozenset(task.goal)
    parent: dict[frozenset, tuple[frozenset, int] | None] = {start: None}
    queue = deque([start])
    found = start if goal <= start else None
    expanded = 0
    while queue and found is None:
        st = queue.popleft()
        expanded += 1
        if expanded > max_nodes or (timeout is not None and time.perf_counter() - t0 > timeout):
            return SymbolicPlan("limit", [], "native", time.perf_counter() - t0,
                                "native: max-nodes" if expanded > max_nodes else "native: timeout")
        for i, (_s, _args, pre, add, dele) in enumerate(acts):
            if pre <= st:
                nxt = (st - dele) | add
                if nxt not in parent:
                    parent[nxt] = (st, i)
                    if goal <= nxt:
                        found = nxt
                        break
                    queue.append(nxt)
    secs = time.perf_counter() - t0
    if found is None:
        return SymbolicPlan("unsolvable", [], "native", secs, "; ".join(task.notes))
    steps = []
    cur = found
    while parent[cur] is not None:
        prev, i = parent[cur]
        steps.append(SymStep(acts[i][0], acts[i][1]))
        cur = prev
    return SymbolicPlan("solved", steps[::-1], "native", secs)


def solve(task: SymbolicTask, planner: str = "fast-downward", timeout: float | None = 60.0) -> SymbolicPlan:
    """Solve with ``planner``: a UP engine name, or ``native``."""
    if planner == "native":
        return solve_native(task, timeout)
    if planner not in PLANNERS:
        raise InputError(f"--symbolic-planner: unknown planner {planner!r}; choose {', '.join(PLANNERS)}")
    return solve_up(task, planner, timeout)


def check_plan(task: SymbolicTask, steps: Sequence[SymStep]) -> bool:
    """Whether ``steps`` is a valid plan of ``task`` (every precondition holds, goal reached)."""
    state = set(task.init)
    for st in steps:
        env = st.binding()

        def g(a: Atom, env=env) -> Atom:
            return (a[0],) + tuple(env.get(t, t) for t in a[1:])

        if not all(g(a) in state for a in st.schema.pre):
            return False
        state -= {g(a) for a in st.schema.delete}
        state |= {g(a) for a in st.schema.add}
    return all(a in state for a in task.goal)


# ------------------------------------------------------------------------------ SEC goal


PLACE_ACTION = "put_on_top"  # the thesis's "pick and place": what a place step asks for


def to_sec_goal(task: SymbolicTask, steps: Sequence[SymStep], ontology=None) -> AnyGoal:
    """The SEC planner's goal, one stage per symbolic step: ``place(x, _, to)`` -> the target
    ``put_on_top(x, to)`` (the thesis's "pick and place the cucumber on top of the cutting
    board"; the relation ``on(x, to)`` where the ontology lacks put_on_top), a stage step ->
    the goal's own stage (the same object)."""
    place = None
    if ontology is not None:
        try:
            place = ontology.get(PLACE_ACTION)
        except InputError:
            place = None
    out: list[Stage] = []
    for st in steps:
        if st.schema.stage is None:
            x, _from, to = st.args
            if place is not None:
                out.append(Goal(place, dict(zip(place.args, (x, to)))))
            else:
                out.append(RelationGoal((Relation("on", (x, to)),)))
            continue
        out.append(task.stages[st.schema.stage])
    return out[0] if len(out) == 1 else GoalSequence(tuple(out))


def place_of(target: Stage) -> tuple[str, str] | None:
    """``(x, to)`` of a target made from a place step, else None."""
    if isinstance(target, Goal) and target.action.id == PLACE_ACTION:
        a = [target.args[r] for r in target.action.args]
        return a[0], a[1]
    if isinstance(target, RelationGoal) and len(target.relations) == 1 \
            and target.relations[0].name == "on":
        return target.relations[0].args  # type: ignore[return-value]
    return None


@dataclass
class SymbolicResult:
    """The symbolic layer's answer: the symbolic plan, the SEC goal and the SEC plan."""

    symbolic: SymbolicPlan
    sec_goal: AnyGoal | None
    sec: Any  # secplan.sec.planner.PlanResult, None when the symbolic level found no plan

    @property
    def solved(self) -> bool:
        return self.symbolic.solved and self.sec is not None and self.sec.solved

    def to_json(self) -> dict[str, Any]:
        sym = {"status": self.symbolic.status, "planner": self.symbolic.planner,
               "plan": self.symbolic.labels(), "seconds": round(self.symbolic.seconds, 6)}
        if self.symbolic.reason:
            sym["reason"] = self.symbolic.reason
        if self.sec_goal is not None:
            sym["targets"] = [str(s) for s in stages_of(self.sec_goal)]
        return sym


def plan_symbolic(scene, goal: AnyGoal, ontology, *, knowledge=None,
                  planner: str = "fast-downward", banned: Iterable[tuple[str, str]] = (),
                  sec_goal_only: bool = False, **sec_options) -> SymbolicResult:
    """Plan ``goal`` through the symbolic layer: the symbolic plan's targets go to the SEC
    planner (:func:`secplan.sec.planner.plan`, options ``sec_options``), which keeps the
    rules as a guard on the target actions, so the rearrangements between two targets
    cannot undo what the symbolic plan made hold (docs/symbolic.md)."""
    from secplan.sec.planner import plan

    timeout = sec_options.get("timeout", 60.0)
    task = compile_task(scene, goal, knowledge, banned=banned)
    sym = solve(task, planner, timeout)
    if not sym.solved:
        return SymbolicResult(sym, None, None)
    sec_goal = to_sec_goal(task, sym.steps, ontology)
    if sec_goal_only:
        return SymbolicResult(sym, sec_goal, None)
    sec = plan(scene, sec_goal, ontology, knowledge=knowledge, **sec_options)
    return SymbolicResult(sym, sec_goal, sec)


def placements(steps: Sequence[SymStep]) -> list[tuple[str, str]]:
    """The ``(x, to)`` pairs of a symbolic plan's place steps."""
    return [(s.args[0], s.args[2]) for s in steps if s.schema.stage is None]


__all__ = ["PLANNERS", "SymbolicTask", "compile_task", "to_up", "solve", "solve_up",
           "solve_native", "to_sec_goal", "plan_symbolic", "check_plan", "placements",
           "SymbolicResult", "SymbolicPlan", "SymStep", "place_of"]
