"""The differential test's machinery: random cases, and each translation's answer for a
grounded action (docs/differential.md).

A **case** is a random scene (3-12 objects, the supports and hidden contents included: piles,
stacks, side-by-side contacts, containers), a random ontology overlay (structure tables,
``same_support`` pairs and ``intermediate`` flags changed on a few actions), optional
knowledge rules (the shipped ones and random rules on intermediate actions) and a sample of
grounded actions. Every translation answers for each grounded action: does it apply, and
which scene follows (touching, absent and inside facts, by object name):

* ``engine``   - :func:`secplan.sec.engine.try_action`;
* ``fastpath`` - :meth:`secplan.sec.task.PlanningTask.steps` (every intermediate step of the
  scene at once) and :class:`secplan.sec.task.TargetStage` for target steps;
* ``pddl``     - the domain and problem *text* read back and simulated (``pddl_sim``): the
  schema's precondition, and ``settled`` in the successor (the effect check);
* ``up``       - the UP model (:func:`secplan.pddl.up_model.to_up`) on UP's sequential
  simulator.

Everything is drawn from one :class:`random.Random`, so hypothesis (``st.randoms()``) and the
sabotage check (a seeded generator) share the generators.
"""

from __future__ import annotations

import itertools
import os
import random
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from secplan.pddl.compile import compile_domain, compile_problem, domain_pddl, problem_pddl
from secplan.sec import kinds
from secplan.sec.engine import try_action
from secplan.sec.goal import Goal, resolve_goal
from secplan.sec.heuristic import OntologyFacts
from secplan.sec.knowledge import Knowledge, Rule, load_knowledge
from secplan.sec.ontology import Action, Ontology, load_ontology
from secplan.sec.scene import Scene, scene_from_dict
from secplan.sec.state import Analysis, State
from secplan.sec.task import PlanningTask, TargetStage

from differential.pddl_sim import Simulator, read_domain, read_problem

KIND_POOL = ("cutting_board", "knife", "sauce", "dough", "cup", "plate", "lid", "bowl")
Facts = frozenset  # of ("touching", a, b) / ("absent", a) / ("inside", a, b), scene names


# -- random cases ---------------------------------------------------------------------------------
def random_scene(rng: random.Random, lo: int = 3, hi: int = 12) -> dict[str, Any]:
    """A scene dict with ``lo``..``hi`` objects (supports and hidden contents counted)."""
    n = rng.randint(lo, hi)
    supports = ["table"] + (["counter"] if n >= 5 and rng.random() < 0.25 else [])
    placed: list[str] = []
    parent: dict[str, str] = {}
    hidden: dict[str, list[str]] = {}
    count = len(supports)
    k = 0
    while count < n:
        k += 1
        name = f"o{k}"
        count += 1
        if placed and rng.random() < 0.2:
            hidden.setdefault(rng.choice(placed), []).append(name)
            continue
        stack = placed and rng.random() < 0.5
        parent[name] = rng.choice(placed) if stack else rng.choice(supports)
        placed.append(name)
    relations = [f"{o} on {p}" for o, p in parent.items()]
    for a, b in itertools.combinations(placed, 2):
        if parent[a] == parent[b] and rng.random() < 0.35:
            relations.append(f"{a} touches {b}")
    contents = [c for cs in hidden.values() for c in cs]
    kinds_ = {o: rng.choice(KIND_POOL) for o in placed + contents if rng.random() < 0.6}
    return {"name": "differential", "objects": supports + placed, "supports": supports,
            "relations": relations, "contains": hidden, "kinds": kinds_}


def _subset(rng: random.Random) -> frozenset[int]:
    return frozenset(s for s in (1, 2, 3) if rng.random() < 0.6)


#: a new intermediate action whose outcome always leaves main on nothing: every translation
#: must refuse it (the effect check); the UP model's locality argument accepts it
LIFT_OFF = """\
  - id: lift_off
    number: 41
    name: Lift off
    type: release_determined
    args: [main]
    roles: {main: arg, primary: {touching: main}}
    sec:
      hand-main: N T N
      main-primary: T N N
    structure_pre: {main: [yes, yes, no]}
    structure_post: [yes, yes, yes]
    changes_structure: true
    intermediate: true
"""
_EXTRA: list[Action] = []


def extra_actions() -> list[Action]:
    """New actions a random overlay may add: ``slide_under`` (tests/overlay_data.py) and
    :data:`LIFT_OFF`, read through an overlay file as a user's would be."""
    if not _EXTRA:
        from overlay_data import SLIDE_UNDER

        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "new_actions.yaml"
            path.write_text("version: 1\nactions:\n" + SLIDE_UNDER + LIFT_OFF, encoding="utf-8")
            onto = load_ontology([path])
        _EXTRA.extend(onto.get(a) for a in ("slide_under", "lift_off"))
    return _EXTRA


def random_overlay(rng: random.Random, base: Ontology, changes: int = 3) -> tuple[Ontology, list[str]]:
    """``base`` with up to ``changes`` random changes (an in-memory overlay) and their notes;
    now and then with the :func:`extra_actions` added."""
    actions = {a.id: a for a in base}
    notes = []
    for a in extra_actions():
        if rng.random() < 0.3:
            actions[a.id] = a
            notes.append(f"+{a.id}")
    candidates = [a.id for a in base if a.changes_structure]
    inter = [a.id for a in base.intermediate()]
    for _ in range(rng.randint(0, changes)):
        # half the changes hit an intermediate action: every scene's steps show them
        a = actions[rng.choice(inter if rng.random() < 0.5 else candidates)]
        what = rng.choice(("pre", "post", "same", "intermediate"))
        if what == "pre" and a.structure_pre:
            role = rng.choice(sorted(a.structure_pre))
            a = replace(a, structure_pre={**a.structure_pre, role: _subset(rng)})
        elif what == "post":
            a = replace(a, structure_post=_subset(rng))
        elif what == "same" and len(a.args) >= 2:
            a = replace(a, same_support=() if a.same_support else ((a.args[0], a.args[1]),))
        elif what == "intermediate" and not any(r.kind == "new" for r in a.roles.values()):
            a = replace(a, intermediate=not a.intermediate)
        else:
            continue
        notes.append(f"{a.id}.{what}")
        actions[a.id] = a
    return Ontology(actions.values()), notes


def random_knowledge(rng: random.Random, onto: Ontology) -> Knowledge | None:
    """None, or the shipped rules plus 0-2 random rules on intermediate actions."""
    if rng.random() < 0.4:
        return None
    rules = list(load_knowledge(None, ontology=onto).rules) if rng.random() < 0.5 else []
    inter = onto.intermediate()
    for k in range(rng.randint(0 if rules else 1, 2)):
        a = rng.choice(inter)
        role = rng.choice(sorted(a.roles))
        cond = rng.choice(kinds.KNOWLEDGE_KINDS)
        rules.append(Rule(f"random{k}", (a.id,), role, cond,
                          tuple(rng.sample(KIND_POOL, rng.randint(1, 3))), "a random rule"))
    return Knowledge(rules)


@dataclass
class Case:
    scene: Scene
    ontology: Ontology
    knowledge: Knowledge | None
    notes: list[str]
    data: dict[str, Any]
    grounded: list[tuple[Action, tuple[int, ...]]] = field(default_factory=list)
    problems: dict = field(default_factory=dict, repr=False)  # PDDL problems, read back

    def __str__(self) -> str:
        return f"scene {self.data}, overlay {self.notes}, knowledge {self.knowledge and [r.id for r in self.knowledge.rules]}"


_BASE: list[Ontology] = []
#: how many random overlays (with their knowledge rules) the cases draw from; the pool is
#: drawn once per process from POOL_SEED (``SECPLAN_DIFFERENTIAL_SEED`` overrides it), so the
#: PDDL domain of each is compiled, written and read back once, not once per case
POOL_SIZE = 24
POOL_SEED = int(os.environ.get("SECPLAN_DIFFERENTIAL_SEED", "2025"))
_POOL: dict[int, list[tuple[Ontology, Knowledge | None, list[str]]]] = {}


def base_ontology() -> Ontology:
    if not _BASE:
        _BASE.append(load_ontology())
    return _BASE[0]


def overlay_pool(seed: int = POOL_SEED) -> list[tuple[Ontology, Knowledge | None, list[str]]]:
    """:data:`POOL_SIZE` random overlays and rule sets; the first is the shipped ontology
    with no rules."""
    pool = _POOL.get(seed)
    if pool is None:
        rng = random.Random(seed)
        pool = [(base_ontology(), None, [])]
        while len(pool) < POOL_SIZE:
            onto, notes = random_overlay(rng, base_ontology())
            pool.append((onto, random_knowledge(rng, onto), notes))
        _POOL[seed] = pool
    return pool


def random_case(rng: random.Random, lo: int = 3, hi: int = 12, sample: int = 8) -> Case:
    """A random case with ``sample`` grounded actions: up to half of them ones the engine
    applies, the rest refused ones spread over the reasons (the layer and the start of the
    engine's sentence), so that each check is the only one refusing some of them."""
    data = random_scene(rng, lo, hi)
    onto, kn, notes = rng.choice(overlay_pool())
    scene = scene_from_dict(data)
    case = Case(scene, onto, kn, notes, data)
    n = len(scene.state.adj)
    actions = list(onto)
    st, world = scene.state, scene.world
    an = Analysis(st, world.supports)
    good: list = []
    refused: dict[str, list] = {}
    for _ in range(sample * 30):
        a = rng.choice(actions)
        if len(a.args) > n:
            continue
        args = tuple(rng.sample(range(n), len(a.args)))
        try:
            out = try_action(a, world, st, an, _roles(a, args), kn)
        except Exception:  # noqa: BLE001 - a sabotaged engine may raise: disagreements says so
            good.append((a, args))
            continue
        if out.ok:
            good.append((a, args))
        else:
            refused.setdefault(_reason_key(out.denial), []).append((a, args))
    pick = good[: sample // 2]
    buckets = list(refused.values())
    rng.shuffle(buckets)
    while len(pick) < sample and any(buckets):
        for b in buckets:
            if b and len(pick) < sample:
                pick.append(b.pop())
    case.grounded = pick
    return case


_MARKS = ("support and cannot", "is absent", "is also", "rests on nothing", "no support under",
          "nothing is inside", "must be", "is in structure", "same support", "would rest on nothing",
          "would end in")


def _reason_key(d) -> str:
    """The kind of refusal, without object names: the layer and the engine's phrase (with the
    row for layer 1, the rule for knowledge)."""
    for mark in _MARKS:
        if mark in d.reason:
            return f"{d.layer}:{mark}:{d.reason.split()[0] if d.layer == 'layer1' else ''}"
    return f"{d.layer}:{d.reason.split('(rule ')[-1].split(':')[0]}"


# -- each translation's answer ---------------------------------------------------------------------
def facts_of(scene: Scene, state: State) -> Facts:
    """The dynamic facts of ``state`` by object name."""
    names = scene.world.all_names(state)
    out = set()
    for i, m in enumerate(state.adj):
        for j in range(len(state.adj)):
            if m >> j & 1:
                out.add(("touching", names[i], names[j]))
        if state.absent >> i & 1:
            out.add(("absent", names[i]))
    out |= {("inside", names[h], names[g]) for h, g in state.inside}
    return frozenset(out)


Answer = tuple[bool, Facts | None]


def _roles(a: Action, args: Sequence[int]) -> dict[str, int]:
    return dict(zip(a.args, args))


def engine_outcome(case: Case, a: Action, args: Sequence[int]) -> Answer:
    st = case.scene.state
    out = try_action(a, case.scene.world, st, Analysis(st, case.scene.world.supports),
                     _roles(a, args), case.knowledge)
    return (True, facts_of(case.scene, out.state)) if out.ok else (False, None)


def engine_steps(case: Case) -> dict[tuple[str, tuple[int, ...]], Facts]:
    """Every applicable grounded intermediate action and its successor (engine)."""
    st, world = case.scene.state, case.scene.world
    an = Analysis(st, world.supports)
    out = {}
    for a in case.ontology.intermediate():
        for args in itertools.permutations(range(len(st.adj)), len(a.args)):
            o = try_action(a, world, st, an, _roles(a, args), case.knowledge)
            if o.ok:
                out[(a.id, args)] = facts_of(case.scene, o.state)
    return out


def _any_goal(case: Case):
    names = case.scene.world.names
    return resolve_goal(case.scene, f"not touching({names[0]}, {names[-1]})", case.ontology)


def fastpath_steps(case: Case) -> dict[tuple[str, tuple[int, ...]], Facts]:
    """Every intermediate step :meth:`PlanningTask.steps` yields, and its successor."""
    task = PlanningTask(case.ontology, case.scene.world, case.scene.state, _any_goal(case),
                        case.knowledge)
    by_number = {a.number: a.id for a in case.ontology}
    out = {}
    for key, _changed, new, _info in task.steps(case.scene.state):
        out[(by_number[key[1]], (key[0], *key[2:]))] = facts_of(case.scene, new)
    return out


def fastpath_target(case: Case, a: Action, args: Sequence[int]) -> Answer:
    world, st = case.scene.world, case.scene.state
    facts = OntologyFacts.of(case.ontology.intermediate())
    got = TargetStage(facts, world, a, _roles(a, args), case.knowledge).step(
        st, Analysis(st, world.supports))
    return (False, None) if got is None else (True, facts_of(case.scene, got[3]))


# -- the PDDL, written and read back ------------------------------------------------------------------
_DOMAINS: dict[tuple, Any] = {}


def _onto_key(onto: Ontology, kn: Knowledge | None) -> tuple:
    acts = tuple((a.id, tuple(sorted((r, tuple(sorted(v))) for r, v in a.structure_pre.items())),
                  tuple(sorted(a.structure_post)), a.same_support, a.intermediate) for a in onto)
    return acts, kn.rules if kn is not None else None, kinds.REGISTRY.version


def pddl_domain(case: Case):
    """(compiled domain, read-back text) for the case's ontology and rules, cached."""
    key = _onto_key(case.ontology, case.knowledge)
    hit = _DOMAINS.get(key)
    if hit is None:
        if len(_DOMAINS) > 64:
            _DOMAINS.clear()
        d = compile_domain(case.ontology, case.knowledge)
        hit = _DOMAINS[key] = (d, read_domain(domain_pddl(d)))
    return hit


def _pddl_facts(problem, facts) -> Facts:
    scene_name = problem.names.scene
    return frozenset((f[0], *map(scene_name, f[1:])) for f in facts
                     if f[0] in ("touching", "absent", "inside"))


def pddl_outcome(case: Case, a: Action, args: Sequence[int],
                 wrong_pieces: bool = True) -> tuple[Answer, list[str]]:
    """The PDDL's answer (intermediate schema for intermediate actions, else the target step
    ``goal-<id>``), and problems found on the side: a target step that applies with other
    objects as its new pieces."""
    domain, text = pddl_domain(case)
    names = case.scene.world.names
    notes: list[str] = []
    if a.intermediate:
        goal, schema = _any_goal(case), a.id
    else:
        goal, schema = Goal(a, {r: names[x] for r, x in zip(a.args, args)}), f"goal-{a.id}"
    pkey = (id(domain), schema, tuple(args) if not a.intermediate else ())
    if pkey not in case.problems:
        problem = compile_problem(case.scene, goal, case.ontology, case.knowledge, domain=domain)
        case.problems[pkey] = (problem, read_problem(problem_pddl(problem)))
    problem, ptext = case.problems[pkey]
    sim = Simulator(text, ptext)
    pargs = [problem.names.pddl(names[x]) for x in args]
    if not a.intermediate:
        pargs += list(problem.target_args[len(a.args):])  # the pieces
    schema = schema.lower()
    ok = sim.applicable(ptext.init, schema, pargs)
    succ = sim.apply(ptext.init, schema, pargs) if ok else None
    if ok and not sim.holds(succ, ("atom", "settled", ())):
        ok, succ = False, None
    if wrong_pieces and not a.intermediate and len(pargs) > len(a.args):
        for k in range(len(a.args), len(pargs)):
            for o in ptext.objects["obj"]:
                if o in pargs:
                    continue
                bad = pargs[:k] + [o] + pargs[k + 1:]
                if sim.applicable(ptext.init, schema, bad) and \
                        sim.holds(sim.apply(ptext.init, schema, bad), ("atom", "settled", ())):
                    notes.append(f"pddl: {schema}{tuple(bad)} applies with {o} as a new piece")
    if not ok:
        return (False, None), notes
    return (True, _pddl_facts(problem, succ)), notes


# -- comparing -------------------------------------------------------------------------------------
def _show(case: Case, a: Action, args: Sequence[int]) -> str:
    return f"{a.id}({', '.join(case.scene.world.all_names(case.scene.state)[x] for x in args)})"


def _diff(want: Answer, got: Answer) -> str:
    if want[0] != got[0]:
        return f"applies: engine {want[0]}, here {got[0]}"
    if want[1] != got[1]:
        return (f"successor differs: only engine {sorted(want[1] - got[1])}, "
                f"only here {sorted(got[1] - want[1])}")
    return ""


def disagreements(case: Case, translations: Sequence[str] = ("engine", "fastpath", "pddl")) -> list[str]:
    """Every disagreement with the engine on the case (its sample, and for the fast path every
    intermediate step of the scene). With ``engine`` left out the engine's answers are still
    the reference; with it in, nothing more is checked (it is the reference)."""
    try:
        return _disagreements(case, translations)
    except Exception as exc:  # noqa: BLE001 - a translation that raises disagrees
        return [f"raised {type(exc).__name__}: {exc}"]


def _disagreements(case: Case, translations: Sequence[str]) -> list[str]:
    out: list[str] = []
    if "fastpath" in translations:
        want, got = engine_steps(case), fastpath_steps(case)
        for key in sorted(set(want) | set(got)):
            if want.get(key) != got.get(key):
                a = case.ontology.get(key[0])
                w = (key in want, want.get(key))
                g = (key in got, got.get(key))
                out.append(f"fastpath {_show(case, a, key[1])}: {_diff(w, g)}")
    for a, args in case.grounded:
        want = engine_outcome(case, a, args)
        if "fastpath" in translations and not a.intermediate:
            d = _diff(want, fastpath_target(case, a, args))
            if d:
                out.append(f"fastpath target {_show(case, a, args)}: {d}")
        if "pddl" in translations:
            got, notes = pddl_outcome(case, a, args)
            out += notes
            d = _diff(want, got)
            if d:
                out.append(f"pddl {_show(case, a, args)}: {d}")
    return out


# -- the UP model on UP's simulator ----------------------------------------------------------------
def up_outcome(case: Case, a: Action, args: Sequence[int]) -> tuple[Answer, list[str]] | None:
    """The UP model's answer on UP's ``SequentialSimulator`` (``None`` where the model does
    not cover the case: :func:`~secplan.pddl.up_model.to_up` falls back). An intermediate
    action is asked on the model of that action alone (with any target); a target step is the
    model's ``goal_<id>`` action, whose precondition includes the effect check - and it must
    refuse other objects as its new pieces."""
    from secplan.pddl.up_model import UPTask, to_up
    from unified_planning.engines.sequential_simulator import UPSequentialSimulator

    names = case.scene.world.names
    if a.intermediate:
        goal = Goal(a, {r: names[x] for r, x in zip(a.args, args)}) if not any(
            case.scene.world.supports >> x & 1 for x in args[:1]) else None
        if goal is None:  # a support as main: any target will do, e.g. the action on others
            movable = [i for i in range(len(names)) if not case.scene.world.supports >> i & 1]
            if len(movable) < len(a.args):
                return None
            goal = Goal(a, {r: names[x] for r, x in zip(a.args, movable)})
    else:
        goal = Goal(a, {r: names[x] for r, x in zip(a.args, args)})
    task = to_up(case.scene, goal, case.ontology, case.knowledge,
                 actions=[a.id] if a.intermediate else [])
    if not isinstance(task, UPTask):
        return None
    prob = task.problem
    sim = UPSequentialSimulator(prob)
    init = sim.get_initial_state()
    objs = {o.name: o for o in prob.all_objects}
    pname = task.names.pddl
    notes: list[str] = []
    if not a.intermediate:
        ua = prob.action(task.target.replace("-", "_"))
        targs = [objs[t] for t in task.target_args]
        ok = sim.is_applicable(init, ua, targs)
        for k in range(len(a.args), len(targs)):  # other objects as the new pieces
            for o in prob.all_objects:
                bad = targs[:k] + [o] + targs[k + 1:]
                if o not in targs and sim.is_applicable(init, ua, bad):
                    notes.append(f"up: {ua.name}{tuple(x.name for x in bad)} applies with "
                                 f"{o.name} as a new piece")
        return (ok, None), notes
    if a.id in task.omitted:  # nothing is hidden: the model leaves the action out
        return (False, None), notes
    ua = prob.action(a.id)
    params = [objs[pname(names[x])] for x in args]
    if not sim.is_applicable(init, ua, params):
        return (False, None), notes
    new = sim.apply(init, ua, params)
    fl = {f.name: f for f in prob.fluents}
    scene_name = task.names.scene
    facts = set()
    for o in prob.all_objects:
        if new.get_value(fl["absent"](o)).bool_constant_value():
            facts.add(("absent", scene_name(o.name)))
        for p in prob.all_objects:
            for rel in ("touching", "inside"):
                if new.get_value(fl[rel](o, p)).bool_constant_value():
                    facts.add((rel, scene_name(o.name), scene_name(p.name)))
    return (True, frozenset(facts)), notes


def up_disagreements(case: Case) -> tuple[list[str], int]:
    """Disagreements of the UP model with the engine on the case's sample, and how many
    grounded actions the model covered. A target step is compared on applicability (the
    model's goal action only adds ``done``)."""
    return _outcome_disagreements(case, "up", up_outcome, with_notes=True)


def _outcome_disagreements(case: Case, label: str, outcome, *,
                           with_notes: bool = False) -> tuple[list[str], int]:
    """Disagreements with the engine of one translation's ``outcome(case, action, args)``
    (an answer, or ``(answer, notes)`` with ``with_notes``; ``None`` where it does not cover
    the step) on the case's sample, and how many grounded actions it covered. A target step
    is compared on applicability only; a translation that raises disagrees."""
    out: list[str] = []
    checked = 0
    for a, args in case.grounded:
        try:
            got = outcome(case, a, args)
        except Exception as exc:  # noqa: BLE001 - a translation that raises disagrees
            out.append(f"{label} {_show(case, a, args)} raised {type(exc).__name__}: {exc}")
            continue
        if got is None:
            continue
        checked += 1
        if with_notes:
            got, notes = got
            out += notes
        want = engine_outcome(case, a, args)
        d = _diff(want, got) if a.intermediate else (
            "" if want[0] == got[0] else f"applies: engine {want[0]}, here {got[0]}")
        if d:
            out.append(f"{label} {_show(case, a, args)}: {d}")
    return out, checked


# -- the grounded encoding (pddl/grounded.py), simulated on its ground actions -----------------------
def grounded_outcome(case: Case, a: Action, args: Sequence[int]) -> Answer | None:
    """The grounded encoding's answer: an instance of the step applies and its effects do not
    refuse (``None`` where the encoding does not cover the case: ``NotGroundable``). An
    intermediate action is asked on the problem with a relational goal (no target instance),
    a target step on the problem with that target; a target step is compared on applicability
    only (its instance adds ``done``)."""
    from secplan.pddl.grounded import REFUSED, NotGroundable, compile_grounded

    names = case.scene.world.names
    goal = _any_goal(case) if a.intermediate else Goal(a, {r: names[x] for r, x in zip(a.args, args)})
    key = ("grounded", a.id if not a.intermediate else "", tuple(args) if not a.intermediate else ())
    if key not in case.problems:
        try:
            case.problems[key] = compile_grounded(case.scene, goal, case.ontology, case.knowledge)
        except NotGroundable:
            case.problems[key] = None
    gp = case.problems[key]
    if gp is None:
        return None
    step = ((a.id if a.intermediate else "goal-" + a.id),) + tuple(gp.names.pddl(names[x]) for x in args)
    nexts = [gp.apply(gp.init, g) for g in gp.actions
             if g.step[:len(step)] == step and gp.applicable(gp.init, g)]
    nexts = [f for f in nexts if REFUSED not in f]
    if not nexts:
        return (False, None)
    if not a.intermediate:
        return (True, None)
    scene_name = gp.names.scene
    out = set()
    for f in nexts[0]:
        if f[0] == "touching":
            x, y = scene_name(f[1]), scene_name(f[2])
            out |= {("touching", x, y), ("touching", y, x)}
        elif f[0] in ("absent", "inside"):
            out.add((f[0], *map(scene_name, f[1:])))
    return (True, frozenset(out))


def grounded_disagreements(case: Case) -> tuple[list[str], int]:
    """Disagreements of the grounded encoding with the engine on the case's sample, and how
    many grounded actions it covered."""
    return _outcome_disagreements(case, "grounded", grounded_outcome)


#: the modules whose import registers each translation's implementations
IMPLEMENTERS = {
    "engine": ("secplan.sec.engine", "secplan.sec.knowledge"),
    "fastpath": ("secplan.sec.engine", "secplan.sec.knowledge", "secplan.sec.task"),
    "pddl": ("secplan.pddl.compile",),
    "up": ("secplan.pddl.up_model",),
}


def load_translations() -> None:
    """Import every module that registers implementations (:data:`IMPLEMENTERS`)."""
    import importlib

    for modules in IMPLEMENTERS.values():
        for m in modules:
            importlib.import_module(m)
