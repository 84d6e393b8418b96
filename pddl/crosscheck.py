"""Cross-check the native planner against PDDL planners on the same problems.

For every problem (scene + goal, knowledge rules on or off):

1. the native planner (:func:`secplan.sec.planner.plan`, breadth-first-equivalent A*) plans;
2. the problem is compiled (:mod:`secplan.pddl.compile`) and every PDDL planner runs on the
   files (wall time includes its translation);
3. every PDDL plan is run through the native simulator (:func:`simulate_plan`);
4. the native plan is checked on the PDDL semantics: Fast Downward must find a plan for the
   problem restricted to exactly the native steps (:func:`trace_problem`);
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
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from secplan.atomic import write_text
from secplan.errors import InputError

DEFAULT_PLANNERS = ("fast-downward-opt",)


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


def check_case(case: Case, planners: Sequence[str], *, overlays: Sequence[str] = (),
               knowledge_file: str | None = None, timeout: float = 120.0,
               max_depth: int = 30, trace_timeout: float | None = None) -> CaseResult:
    """Run the whole cross-check on one problem (see module docstring); ``trace_timeout``
    bounds the native plan's trace check (default: ``timeout``; on big scenes translating the
    domain takes longer than searching the one-plan problem)."""
    from secplan.pddl.compile import compile_problem, domain_pddl, problem_pddl, real_length
    from secplan.pddl.planners import OPTIMAL, run_planner
    from secplan.pddl.validate import simulate_plan, trace_problem
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    onto = load_ontology(list(overlays))
    kn = load_knowledge(knowledge_file, ontology=onto) if case.knowledge else None
    scene = scene_from_dict(case.scene, source=case.name)
    t0 = time.perf_counter()
    res = plan(scene, case.goal, onto, knowledge=kn, max_depth=max_depth, timeout=timeout)
    t_native = time.perf_counter() - t0
    native = {"status": res.status, "length": len(res.plan) if res.solved else None,
              "seconds": t_native, "expanded": res.expanded,
              "plan": [s.label() for s in res.plan]}
    out = CaseResult(case.name, len(scene.names), case.goal, case.knowledge, native)
    t0 = time.perf_counter()
    prob = compile_problem(scene, case.goal, onto, kn)
    dom_text, prob_text = domain_pddl(prob.domain), problem_pddl(prob)
    out.seconds["compile"] = time.perf_counter() - t0
    out.seconds["native"] = t_native
    undecided = res.status == "limit"
    with tempfile.TemporaryDirectory(prefix="secplan-x-") as tmp:
        d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
        d.write_text(dom_text)
        p.write_text(prob_text)
        for name in planners:
            r = run_planner(name, d, p, timeout=timeout)
            length = real_length(r.plan) if r.status == "solved" else None
            info = {"status": r.status, "length": length,
                    "cost": plan_cost(prob, r.plan) if r.status == "solved" else None,
                    "seconds": r.seconds + out.seconds["compile"],
                    "expanded": r.expanded, "peak_kb": r.peak_kb, "plan": [" ".join(s) for s in r.plan],
                    "message": r.message}
            if r.status == "solved":
                v = simulate_plan(scene, case.goal, onto, r.plan, kn)
                info["native_check"] = v.message()
                if not v.valid:
                    out.problems.append(f"{name} plan fails in the native simulator: {v.message()}")
                if res.status == "unsolvable":
                    out.problems.append(f"{name} solved a problem the native planner proved unsolvable")
                elif res.solved and OPTIMAL[name] and length != len(res.plan):
                    out.problems.append(f"{name} optimal length {length} != native {len(res.plan)}")
            elif r.status == "unsolvable":
                if res.solved:
                    out.problems.append(f"{name} says unsolvable; native found {len(res.plan)} steps")
            elif r.status in ("timeout", "error"):
                undecided = True
                if r.status == "error":
                    out.problems.append(f"{name} failed: {r.message}")
            out.planners[name] = info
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
                for name, info in out.planners.items():
                    if OPTIMAL[name] and info["cost"] is not None and info["cost"] > out.native["cost"]:
                        out.problems.append(f"{name} optimal cost {info['cost']} > native plan's cost "
                                            f"{out.native['cost']}")
            elif tr.status == "unsolvable":
                out.native_on_pddl = "invalid"
                out.problems.append("the native plan is not a plan of the PDDL problem")
            else:
                out.native_on_pddl = "undecided"
                undecided = True
    if any("failed:" in p for p in out.problems) and all("failed:" in p for p in out.problems):
        out.verdict = "undecided"
    elif out.problems:
        out.verdict = "disagree"
    elif undecided:
        out.verdict = "undecided"
    return out


def crosscheck(cases: Sequence[Case], planners: Sequence[str], *, jobs: int = 1,
               progress: Callable[[CaseResult], None] | None = None,
               scheduler: str | None = None, **kw: Any) -> list[CaseResult]:
    """Check every case; results in the order of ``cases``.

    Where the problems run is the scale-out layer's business (:mod:`secplan.pddl.batch`,
    :mod:`secplan.scaleout`): ``scheduler`` ``none`` (in this process), ``local`` (a Dask
    cluster of ``jobs`` processes) or a Dask scheduler's address; by default ``none`` for
    ``jobs == 1`` and ``local`` otherwise. The other keywords (``results``, ``resume``,
    ``bar``, planner options) go through to :func:`secplan.pddl.batch.run_cases`.
    """
    from secplan.pddl.batch import run_cases

    if jobs is not None and jobs < 1:
        raise InputError(f"jobs: expected a positive number, got {jobs}")
    if scheduler is None:
        scheduler = "none" if jobs == 1 else "local"
    return run_cases(cases, planners, scheduler=scheduler, jobs=jobs, progress=progress, **kw)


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
