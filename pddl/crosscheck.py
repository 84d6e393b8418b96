"""Cross-check the native planner against PDDL planners on the same problems.

For every problem (scene + goal, knowledge rules on or off):

1. the native planner (:func:`secplan.sec.planner.plan`, breadth-first-equivalent A*) plans;
2. the problem is compiled (:mod:`secplan.pddl.compile`) and every PDDL planner runs on the
   files (wall time includes its translation);
3. every PDDL plan is run through the native simulator (:func:`simulate_plan`);
4. the native plan is checked on the PDDL semantics: Fast Downward must find a plan for the
   problem restricted to exactly the native steps (:func:`trace_problem`); and, where the
   locality check passes, by UP's ``SequentialPlanValidator`` on the UP model
   (:mod:`secplan.pddl.up_model`, an independent second encoding: ``native_on_up``);
   ``up:`` planners run on that model through ``OneshotPlanner``;
5. optimal planners must report the native length (real actions: ``pass-stage`` steps of
   sequence goals are bookkeeping and not counted); unsolvable must be unsolvable for all;
6. an optimal planner's plan cost (``1000 + action number`` per step, the domain's metric) may
   be lower than the native plan's - the native ranking breaks ties between equally short plans
   by more than action numbers - but never higher, since the native plan is a plan of the PDDL
   problem too.

A disagreement is any failure of 3-6. A planner timeout or a native search limit leaves the
problem *undecided* (reported, not a disagreement).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from secplan.atomic import write_text
from secplan.errors import InputError

@dataclass
class Case:
    """One problem: a scene (dict, relations form) and a goal."""

    name: str
    scene: dict
    goal: str
    knowledge: bool = False


@dataclass
class CaseResult:
    name: str
    objects: int
    goal: str
    knowledge: bool
    native: dict
    planners: dict[str, dict] = field(default_factory=dict)
    native_on_pddl: str = "skipped"  # valid | invalid | skipped | undecided
    native_on_up: str = "skipped"  # valid | invalid | fallback | skipped (UP's plan validator)
    up_model: str = ""  # "local" when the UP model was built, else the fallback's reason
    encoding: str = "derived"  # the PDDL encoding checked: derived | grounded | derived (fallback: ...)
    verdict: str = "agree"  # agree | disagree | undecided
    problems: list[str] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)  # compile, native


def goal_text(spec: Any, where: str = "goal") -> str:
    """A scene file's ``goal:`` as one goal string (a :class:`Case` keeps its goal a string):
    a list of stages is joined with ``;``, a stage that is a list of relations with ``,``."""
    if isinstance(spec, str):
        return spec
    if isinstance(spec, list) and spec:
        parts = []
        for stage in spec:
            if isinstance(stage, str):
                parts.append(stage)
            elif isinstance(stage, list) and stage and all(isinstance(r, str) for r in stage):
                parts.append(", ".join(stage))
            else:
                raise InputError(f"{where}: a stage is a string or a list of relation strings, "
                                 f"got {stage!r}")
        return "; ".join(parts)
    raise InputError(f"{where}: a goal is a string or a list of stages, got {spec!r}")


def _plan_to_pddl(result, problem, initial=None) -> list[tuple[str, ...]]:
    """The native plan as PDDL steps of ``problem``: target steps as ``goal-<id>`` with their
    full arguments, and ``pass-stage`` where a relation stage of a sequence holds.

    Which native steps are the targets follows the native stage semantics
    (:class:`secplan.pddl.validate.StageWalk`, the last stage's target being the last step);
    ``initial`` is the scene state, needed only when the plan is empty.
    """
    from secplan.pddl.compile import PASS_STAGE
    from secplan.pddl.validate import StageWalk
    from secplan.sec.goal import GoalSequence

    stages = problem.stages
    goal = stages[0].goal if len(stages) == 1 else GoalSequence(tuple(s.goal for s in stages))
    walk = StageWalk(goal, result.world)
    steps: list[tuple[str, ...]] = []

    def settle(state) -> None:
        for k in walk.settle(state):
            steps.append((PASS_STAGE, stages[k].obj, stages[k + 1].obj))

    state = result.plan[0].before if result.plan else initial
    if state is not None:
        settle(state)
    for i, st in enumerate(result.plan):
        objs = [st.args[r] for r in st.action.args]
        last = i == len(result.plan) - 1
        if walk.is_target(st.action.id, objs) and (last or not walk.at_last):
            cs = stages[walk.k]
            steps.append((cs.schema.name,) + cs.step_args)
            if not walk.at_last:
                walk.k += 1
        else:
            steps.append((st.action.id,) + tuple(problem.names.pddl(o) for o in objs))
        settle(st.after)
    return steps


def plan_cost(problem, steps: Sequence[Sequence[str]]) -> int:
    """Cost of a PDDL plan (``(schema, arg, ...)`` steps) under the domain's metric."""
    from secplan.pddl.compile import schema_cost

    return sum(schema_cost(problem.domain.schema(step[0])) for step in steps)


def is_optimal(name: str) -> bool:
    """Does planner ``name`` (direct or ``up:``) return shortest plans?"""
    from secplan.pddl.planners import OPTIMAL
    from secplan.pddl.up_planners import UP_PLANNERS

    return UP_PLANNERS[name][2] if name.startswith("up:") else OPTIMAL[name]


def _run_up(name: str, task, timeout: float):
    """A ``up:`` planner on the UP model, as a :class:`PlannerResult` (``fallback`` without it)."""
    from secplan.pddl.planners import PlannerResult
    from secplan.pddl.up_planners import run_up_planner

    if task is None:
        return PlannerResult(name, "fallback")
    r = run_up_planner(name, task, timeout=timeout)
    return PlannerResult(name, r.status, r.plan, r.seconds, message=r.message)


def native_result(case: Case, onto, kn, *, max_depth: int, timeout: float):
    """The native planner on ``case``: ``(scene, plan result, CaseResult)`` with the native
    record (status, length, seconds, expanded, plan) filled in; every check starts here."""
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    scene = scene_from_dict(case.scene, source=case.name)
    t0 = time.perf_counter()
    res = plan(scene, case.goal, onto, knowledge=kn, max_depth=max_depth, timeout=timeout)
    t_native = time.perf_counter() - t0
    native = {"status": res.status, "length": len(res.plan) if res.solved else None,
              "seconds": t_native, "expanded": res.expanded,
              "plan": [s.label() for s in res.plan]}
    return scene, res, CaseResult(case.name, len(scene.names), case.goal, case.knowledge, native)


def _costs_against_native(out: CaseResult) -> None:
    """An optimal planner's plan may not cost more than the native plan (a valid plan of the
    same problem): record each that does."""
    for name, info in out.planners.items():
        if is_optimal(name) and info["cost"] is not None and info["cost"] > out.native["cost"]:
            out.problems.append(f"{name} optimal cost {info['cost']} > native plan's cost "
                                f"{out.native['cost']}")


def _verdict(out: CaseResult, undecided: bool) -> CaseResult:
    """Set ``out.verdict``: only planner failures -> undecided; any other problem ->
    disagree; no problem but a time-out -> undecided; else it stays agree."""
    if out.problems and all("failed:" in p for p in out.problems):
        out.verdict = "undecided"
    elif out.problems:
        out.verdict = "disagree"
    elif undecided:
        out.verdict = "undecided"
    return out


def _judge(out: CaseResult, name: str, r, info: dict, res, v) -> bool:
    """Record planner ``name``'s answer ``r`` (``info``: its row; ``v``: its plan replayed in
    the native simulator, None when it found none) against the native result ``res``: the
    problems it shows go to ``out.problems``. Returns whether the answer leaves the problem
    undecided (a time-out or an error). Both encodings judge through this one function."""
    out.planners[name] = info
    if r.status == "solved":
        info["native_check"] = v.message()
        if not v.valid:
            out.problems.append(f"{name} plan fails in the native simulator: {v.message()}")
        if res.status == "unsolvable":
            out.problems.append(f"{name} solved a problem the native planner proved unsolvable")
        elif res.solved and is_optimal(name) and info["length"] != len(res.plan):
            out.problems.append(f"{name} optimal length {info['length']} != native {len(res.plan)}")
    elif r.status == "unsolvable":
        if res.solved:
            out.problems.append(f"{name} says unsolvable; native found {len(res.plan)} steps")
    elif r.status in ("timeout", "error"):
        if r.status == "error":
            out.problems.append(f"{name} failed: {r.message}")
        return True
    return False


def check_case(case: Case, planners: Sequence[str], *, overlays: Sequence[str] = (),
               knowledge_file: str | None = None, timeout: float = 120.0,
               max_depth: int = 30, trace_timeout: float | None = None,
               check_up: bool = False, encoding: str = "derived") -> CaseResult:
    """Run the whole cross-check on one problem (see module docstring); ``trace_timeout``
    bounds the native plan's trace check (default: ``timeout``; on big scenes translating the
    domain takes longer than searching the one-plan problem); ``check_up`` validates the
    native plan with UP's validator on the UP model (``native_on_up``)."""
    from secplan.pddl.compile import compile_problem, domain_pddl, problem_pddl, real_length
    from secplan.pddl.planners import run_planner
    from secplan.pddl.validate import simulate_plan, trace_problem
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology

    onto = load_ontology(list(overlays))
    kn = load_knowledge(knowledge_file, ontology=onto) if case.knowledge else None
    scene, res, out = native_result(case, onto, kn, max_depth=max_depth, timeout=timeout)
    t_native = out.native["seconds"]
    # the UP model's own checks (--up-check, the secplan engine, which plans on the model's
    # scene) stay on the UP model; everything else runs on the grounded files
    if encoding == "grounded" and not check_up and "up:secplan" not in planners:
        from secplan.pddl.grounded import CompileTimeout, NotGroundable, compile_grounded

        t0 = time.perf_counter()
        try:
            gp = compile_grounded(scene, case.goal, onto, kn, deadline=time.monotonic() + timeout)
        except NotGroundable as e:
            out.encoding = f"derived (fallback: {e})"
        except CompileTimeout:  # the grounding counts against the planners' time
            out.encoding = "grounded"
            out.seconds["compile"] = time.perf_counter() - t0
            for name in planners:
                out.planners[name] = {"status": "timeout", "length": None, "cost": None,
                                      "seconds": out.seconds["compile"], "plan": [],
                                      "message": "grounding took longer than --timeout"}
            out.verdict = "undecided"
            return out
        else:
            out.seconds["compile"] = time.perf_counter() - t0
            return check_grounded(out, scene, case, res, gp, planners, onto, kn, timeout)
    elif encoding not in ("derived", "grounded"):
        raise InputError(f"encoding: expected derived or grounded, got {encoding!r}")
    t0 = time.perf_counter()
    prob = compile_problem(scene, case.goal, onto, kn)
    dom_text, prob_text = domain_pddl(prob.domain), problem_pddl(prob)
    out.seconds["compile"] = time.perf_counter() - t0
    out.seconds["native"] = t_native
    undecided = res.status == "limit"
    up_task = None
    up_engines = any(p.startswith("up:") for p in planners)
    if check_up or up_engines:
        from secplan.pddl.up_model import Fallback, to_up

        t0 = time.perf_counter()
        # UP engines need every action; the validator only the plan's own (see to_up)
        used = None if up_engines else {s.action.id for s in res.plan}
        up_task = to_up(scene, case.goal, onto, kn, actions=used)
        out.seconds["up_model"] = time.perf_counter() - t0
        if isinstance(up_task, Fallback):
            out.up_model, out.native_on_up, up_task = up_task.reason, "fallback", None
        else:
            out.up_model = "local"
    if up_task is not None and check_up and res.solved:
        from secplan.pddl.up_model import validate_plan

        t0 = time.perf_counter()
        steps = _plan_to_pddl(res, prob, scene.state)
        ok = validate_plan(up_task, steps)
        out.seconds["up_validate"] = time.perf_counter() - t0
        out.native_on_up = "valid" if ok else "invalid"
        if not ok:
            out.problems.append("UP's plan validator rejects the native plan on the UP model")
    with tempfile.TemporaryDirectory(prefix="secplan-x-") as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(dom_text)
        p.write_text(prob_text)
        for name in planners:
            if name.startswith("up:"):
                r = _run_up(name, up_task, timeout)
            else:
                r = run_planner(name, d, p, timeout=timeout)
            if r.status == "fallback":
                out.planners[name] = {"status": "fallback", "length": None, "cost": None,
                                      "seconds": 0.0, "plan": [], "message": out.up_model}
                continue
            length = real_length(r.plan) if r.status == "solved" else None
            info = {"status": r.status, "length": length,
                    "cost": plan_cost(prob, r.plan) if r.status == "solved" else None,
                    "seconds": r.seconds + out.seconds["up_model" if name.startswith("up:") else "compile"],
                    "expanded": r.expanded, "peak_kb": r.peak_kb, "plan": [" ".join(s) for s in r.plan],
                    "message": r.message}
            v = simulate_plan(scene, case.goal, onto, r.plan, kn) if r.status == "solved" else None
            undecided |= _judge(out, name, r, info, res, v)
        if res.solved:
            steps = _plan_to_pddl(res, prob, scene.state)
            out.native["cost"] = plan_cost(prob, steps)
            td, tp = trace_problem(prob, steps)
            d.write_text(td)
            p.write_text(tp)
            tr = run_planner("fast-downward-opt", d, p,
                             timeout=timeout if trace_timeout is None else trace_timeout)
            if tr.status == "solved":
                out.native_on_pddl = "valid"
                _costs_against_native(out)
            elif tr.status == "unsolvable":
                out.native_on_pddl = "invalid"
                out.problems.append("the native plan is not a plan of the PDDL problem")
            else:
                out.native_on_pddl = "undecided"
                undecided = True
    return _verdict(out, undecided)


def native_steps(res, goal, gp) -> list[tuple[str, ...]]:
    """A native plan of a single-target or relational goal as steps of the grounded problem
    ``gp`` (PDDL names; the target as its ``goal-<id>`` step with the pieces it makes)."""
    from secplan.sec.goal import Goal

    steps = []
    for i, st in enumerate(res.plan):
        if isinstance(goal, Goal) and i == len(res.plan) - 1:
            steps.append(next(a.step for a in gp.actions if a.is_goal))
        else:
            steps.append((st.action.id,) + tuple(gp.names.pddl(st.args[r]) for r in st.action.args))
    return steps


def check_grounded(out: CaseResult, scene, case: Case, res, gp, planners, onto, kn,
                   timeout: float) -> CaseResult:
    """Checks 2-6 of the module docstring on the grounded files ``gp``
    (:mod:`secplan.pddl.grounded`): Fast Downward's optimal search is ``astar(lmcut())``
    (``astar(hmax())`` where an instance has conditional effects: ``GroundedProblem.search``); the native plan is checked on the
    grounded semantics by its ground actions (``GroundedProblem.validate``)."""
    from secplan.pddl.planners import run_planner
    from secplan.pddl.validate import simulate_plan
    from secplan.sec.goal import resolve_goal

    out.encoding = "grounded" + (" (conditional effects: astar(hmax()))" if gp.conditional else "")
    out.seconds["native"] = out.native["seconds"]
    undecided = res.status == "limit"
    goal = resolve_goal(scene, case.goal, onto)
    with tempfile.TemporaryDirectory(prefix="secplan-g-") as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(gp.domain_pddl())
        p.write_text(gp.problem_pddl())
        up_problem = None
        for name in planners:
            left = max(1.0, timeout - out.seconds["compile"])  # grounding counts against it
            if name.startswith("up:"):  # UP's reader on the grounded text, then the engine
                from secplan.pddl.grounded import to_up
                from secplan.pddl.planners import PlannerResult
                from secplan.pddl.up_planners import run_up_planner

                if up_problem is None:
                    up_problem = to_up(gp)
                    out.seconds["up_read"] = up_problem.read_seconds
                search = gp.search("fast-downward-opt") if name == "up:fast-downward-opt" else None
                u = run_up_planner(name, up_problem, timeout=max(1.0, left - up_problem.read_seconds),
                                   search=search[1] if search else None)
                r = PlannerResult(name, u.status, u.plan, u.seconds + up_problem.read_seconds,
                                  message=u.message)
            else:
                r = run_planner(name, d, p, timeout=left, search=gp.search(name))
            steps = gp.steps(r.plan) if r.status == "solved" else []
            info = {"status": r.status, "length": len(steps) if r.status == "solved" else None,
                    "cost": sum(gp.action(st[0]).cost for st in r.plan) if r.status == "solved" else None,
                    "seconds": r.seconds + out.seconds["compile"], "expanded": r.expanded,
                    "peak_kb": r.peak_kb, "plan": [" ".join(s) for s in steps], "message": r.message}
            v = simulate_plan(scene, case.goal, onto, steps, kn) if r.status == "solved" else None
            undecided |= _judge(out, name, r, info, res, v)
    if res.solved:
        steps = native_steps(res, goal, gp)
        out.native["cost"] = sum(gp.cost_of(st) for st in steps)
        ok, why = gp.validate(steps)
        out.native_on_pddl = "valid" if ok else "invalid"
        if not ok:
            out.problems.append(f"the native plan is not a plan of the grounded problem: {why}")
        _costs_against_native(out)
    return _verdict(out, undecided)


def write_reproduction(case: Case, result: CaseResult, folder: str | Path) -> Path:
    """A minimal reproduction of a disagreement: scene, goal and every plan."""
    import yaml
    from secplan.pddl.names import sanitise

    out = Path(folder) / sanitise(case.name)
    scene = dict(case.scene)
    scene["goal"] = case.goal
    write_text(out / "scene.yaml", yaml.safe_dump(scene, sort_keys=False))
    lines = [f"goal: {case.goal}", f"knowledge: {case.knowledge}", *result.problems]
    write_text(out / "README.txt", "\n".join(lines) + "\n")
    write_text(out / "native.plan", "\n".join(result.native["plan"]) + "\n")
    for name, info in result.planners.items():
        write_text(out / f"{name}.plan", "\n".join(f"({s})" for s in info["plan"]) + "\n")
    return out


def results_json(results: Sequence[CaseResult]) -> str:
    return json.dumps([asdict(r) for r in results], indent=2)


# -- top-k --------------------------------------------------------------------------------------
@dataclass
class TopKResult:
    """The k best native plans (``secplan plan --all``) against SymK's top-k on the same files.

    ``native_lengths`` / ``symk_lengths`` are the lengths of the k shortest plans, and the
    costs those of the k cheapest under the domain's metric, best first. ``symk_raw`` counts
    the plans SymK returned before the filter (see :func:`topk_case`).
    """

    name: str
    k: int
    native_lengths: list[int] = field(default_factory=list)
    native_costs: list[int] = field(default_factory=list)
    symk_lengths: list[int] = field(default_factory=list)
    symk_costs: list[int] = field(default_factory=list)
    symk_raw: int = 0
    verdict: str = "agree"  # agree | disagree | undecided
    message: str = ""
    seconds: dict[str, float] = field(default_factory=dict)


def _native_space(scene, goal, onto, kn, steps) -> bool:
    """Is the PDDL plan ``steps`` a plan the native enumeration can return? It must not pass
    through a state where the target already applies (natively the plan ends there) and must
    not visit an SEC state twice (``all_plans`` detects loops on the scene state; the PDDL
    state also holds the last action's main, so SymK's loopless plans may repeat one)."""
    from secplan.sec.engine import try_action
    from secplan.sec.goal import resolve_goal
    from secplan.sec.task import PlanningTask

    from secplan.pddl.compile import problem_names

    world = scene.world
    g = resolve_goal(scene, goal, onto)
    task = PlanningTask(onto, world, scene.state, g, kn)
    names = problem_names(scene, g).names
    state = scene.state
    seen = {state}
    for step in steps[:-1]:
        an = task.analysis(state)
        if task.stages[0].step(state, an) is not None:
            return False
        action = onto.get(step[0])
        args = {r: world.index(names.scene(x)) for r, x in zip(action.args, step[1:])}
        out = try_action(action, world, state, an, args, kn)
        if not out.ok:
            return False
        state = out.state
        if state in seen:
            return False
        seen.add(state)
    return True


def topk_case(case: Case, k: int, *, overlays: Sequence[str] = (), knowledge_file: str | None = None,
              timeout: float = 120.0, max_depth: int = 8, symk_plans: int | None = None) -> TopKResult:
    """Compare the k best native plans with SymK's top-k on the derived-predicate files.

    The two plan spaces differ in two ways the native planner decides by itself: a native plan
    ends where the target first applies, and a native plan never repeats a scene state. SymK's
    loopless top-k (``symk_bd(simple=true, plan_selection=top_k(...))``) may return plans
    outside that space, so SymK is asked for ``symk_plans`` plans (default ``20 k``) and its
    plans that leave the native space (:func:`_native_space`) are dropped; the first k left
    are compared. Since SymK returns plans cheapest first, they are the k cheapest plans of
    the native space. Native costs are those of the k cheapest native plans (every native plan
    up to the k-th best length is enumerated). The native enumeration stops at ``max_depth``
    actions: where it finds fewer than k plans, SymK's longer plans are not compared. Undecided when SymK times out, or when fewer than
    k plans survive the filter although SymK returned as many as it was asked for.
    """
    from secplan.pddl.compile import action_cost, compile_problem, domain_pddl, problem_pddl, real_length
    from secplan.pddl.planners import TRANSLATE, _driver, _run_group, parse_plan_text
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    onto = load_ontology(list(overlays))
    kn = load_knowledge(knowledge_file, ontology=onto) if case.knowledge else None
    scene = scene_from_dict(case.scene, source=case.name)
    out = TopKResult(case.name, k)
    t0 = time.perf_counter()
    # A* first: an unsolvable problem has no plans, and enumerating them would not end
    res = plan(scene, case.goal, onto, knowledge=kn, max_depth=30, timeout=timeout)
    if res.solved:
        res = plan(scene, case.goal, onto, knowledge=kn, max_depth=max_depth, timeout=timeout,
                   all_solutions=True, max_solutions=k)
    plans = ([res.plan] + res.alternatives) if res.solved else []
    out.native_lengths = sorted(len(p) for p in plans)[:k]
    if plans:
        bound = max(out.native_lengths)
        every = plan(scene, case.goal, onto, knowledge=kn, max_depth=bound, timeout=timeout,
                     all_solutions=True, max_solutions=100_000)
        allp = [every.plan] + every.alternatives if every.solved else []
        out.native_costs = sorted(sum(action_cost(s.action) for s in p) for p in allp)[:k]
        if every.limit not in (None, "max-depth"):
            out.verdict, out.message = "undecided", f"native enumeration hit {every.limit}"
    elif res.status == "limit":
        out.verdict, out.message = "undecided", f"native search hit {res.limit}"
    out.seconds["native"] = time.perf_counter() - t0
    prob = compile_problem(scene, case.goal, onto, kn)
    ask = symk_plans or 20 * k
    search = f"symk_bd(simple=true,plan_selection=top_k(num_plans={ask},dump_plans=false))"
    with tempfile.TemporaryDirectory(prefix="secplan-topk-") as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(domain_pddl(prob.domain))
        p.write_text(problem_pddl(prob))
        cmd = [sys.executable, str(_driver("symk-opt")), "--plan-file", str(Path(tmp) / "plan"),
               str(d), str(p), *TRANSLATE, "--search-options", "--search", search]
        t0 = time.perf_counter()
        code, _ = _run_group(cmd, tmp, timeout)
        out.seconds["symk"] = time.perf_counter() - t0
        if code is None:
            out.verdict, out.message = "undecided", f"SymK did not finish within {timeout:g} s"
            return out
        files = sorted(Path(tmp).glob("plan.*"), key=lambda f: int(f.suffix[1:]))
        raw = [parse_plan_text(f.read_text(), str(f)) for f in files]
    out.symk_raw = len(raw)
    kept = [st for st in raw if _native_space(scene, case.goal, onto, kn, st)]
    if len(out.native_lengths) < k:
        kept = [st for st in kept if real_length(st) <= max_depth]
    kept = kept[:k]
    out.symk_lengths = sorted(real_length(st) for st in kept)
    out.symk_costs = sorted(plan_cost(prob, st) for st in kept)
    if out.verdict == "undecided":
        return out
    if len(kept) < min(k, len(out.native_lengths) or k) and len(raw) >= ask:
        out.verdict, out.message = "undecided", f"only {len(kept)} of SymK's {len(raw)} plans are native-space plans"
    elif out.symk_lengths != out.native_lengths or out.symk_costs != out.native_costs:
        out.verdict = "disagree"
        out.message = (f"lengths {out.native_lengths} vs SymK {out.symk_lengths}; costs "
                       f"{out.native_costs} vs SymK {out.symk_costs}")
    return out
