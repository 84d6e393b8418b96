"""The action-perception loop (thesis Fig. 3.11): perceive, plan, execute, watch, replan.

1. **perceive** the scene (the backend's camera -> SEM with poses);
2. **plan** with the native SEC planner from the perceived scene;
3. for each action of the plan: perceive again and compare with what the plan expected
   before it (an external push shows here) - on a difference, replan; otherwise compile its
   movement primitives (:mod:`secplan.robot.primitives`) and execute them one by one, and
   **after each primitive observe the SEM** and check that the observed SEC so far can still
   become the action's template (:func:`secplan.sec.matching.prefix_ok`); at the end it must
   match fully (:func:`secplan.sec.matching.match`);
4. on a mismatch: the backend recovers (puts down what it holds, goes home) and the loop
   replans from the perceived scene; with no plan, or an unreachable target, or after
   ``max_replans`` replans, it stops and reports why (the error "escalated to the human").

The run is done when the plan's last action (the goal's target) matched and the perceived
scene equals the planner's predicted final scene.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from secplan.robot.backend import ExecutionError, Unreachable
from secplan.robot.primitives import compile_step
from secplan.robot.record import Recorder, relation_diff, relation_words
from secplan.sec.matching import match, prefix_ok
from secplan.sec.planner import plan as plan_goal
from secplan.sec.scene import describe
from secplan.sec.sem import sem_matrix


@dataclass
class RunResult:
    """What :func:`run_loop` did: ``status`` done | no_plan | unreachable | failed."""

    status: str
    executed: list[dict[str, Any]] = field(default_factory=list)
    replans: int = 0
    final: dict | None = None
    reason: str = ""
    timings: dict[str, float] = field(default_factory=dict)
    plans: list[list[str]] = field(default_factory=list)
    symbolic_plans: list[list[str]] = field(default_factory=list)  # layer symbolic only
    symbolic_replans: int = 0

    def to_json(self) -> dict[str, Any]:
        out = {"status": self.status, "executed": self.executed, "replans": self.replans,
               "final": self.final}
        if self.reason:
            out["reason"] = self.reason
        out["plans"] = self.plans
        if self.symbolic_plans:
            out["symbolic_plans"] = self.symbolic_plans
            out["symbolic_replans"] = self.symbolic_replans
        out["timings"] = {k: round(v, 4) for k, v in self.timings.items()}
        return out


def _tick(timings: dict, key: str, t0: float) -> float:
    t = time.perf_counter()
    timings[key] = timings.get(key, 0.0) + t - t0
    return t


def _escalate(res: RunResult, cell, rec: Recorder, status: str, reason: str) -> RunResult:
    """Stop the loop with ``status``: the cell puts down what it holds, the scene it then sees
    is the final one, and the error goes up to the human (Fig. 3.11)."""
    res.status = status
    res.reason = reason
    cell.recover()
    res.final = cell.perceive().relations()
    rec.close()
    return res


def run_loop(cell, goal: str, ontology, *, knowledge=None, fault=None, max_replans: int = 4,
             recorder: Recorder | None = None, progress: Callable[[str], None] | None = None,
             max_depth: int = 10, timeout: float = 60.0, layer: str = "merged",
             symbolic_planner: str = "fast-downward") -> RunResult:
    """Drive ``cell`` (a :class:`~secplan.robot.backend.Backend`) to ``goal``.

    ``layer="symbolic"`` plans through the symbolic layer (:mod:`secplan.pddl.symbolic`) and
    replans at the level that failed: a failed SEC step replans the SEC level for the current
    symbolic target; a target the SEC planner cannot reach replans the symbolic level from the
    perceived scene, without the placement that failed.
    """
    from secplan.robot import faults as fl

    rec = recorder or Recorder(None)
    res = RunResult("failed")
    tm = res.timings
    say = progress or (lambda s: None)
    if fault is not None:
        fl.arm(fault, cell)
    t = time.perf_counter()
    scene = cell.perceive()
    t = _tick(tm, "perception", t)
    rec.image(cell, "start")
    run = _Pursuit(cell, ontology, knowledge, fault, rec, res, say, max_depth, timeout, max_replans)
    if layer == "symbolic":
        status = _run_symbolic(run, scene, goal, symbolic_planner)
    else:
        status = run.pursue(scene, goal)
    if status == "escalated":
        return res
    rec.image(cell, "end")
    rec.log(f"status: {res.status}" + (f" ({res.reason})" if res.reason else ""))
    rec.close()
    return res


class _Pursuit:
    """The SEC level of the loop: plan one goal from the perceived scene, execute, replan."""

    def __init__(self, cell, ontology, knowledge, fault, rec: Recorder, res: RunResult, say,
                 max_depth: int, timeout: float, max_replans: int) -> None:
        self.cell, self.ontology, self.knowledge, self.fault = cell, ontology, knowledge, fault
        self.rec, self.res, self.say = rec, res, say
        self.max_depth, self.timeout, self.max_replans = max_depth, timeout, max_replans
        self.last_failure: str | None = None
        self.scene = None

    def pursue(self, scene, goal) -> str:
        """Reach ``goal`` (text or parsed) from ``scene``; sets ``res.status`` and returns it
        (``escalated`` when :func:`_escalate` already closed the run)."""
        cell, res, rec, fault, tm = self.cell, self.res, self.rec, self.fault, self.res.timings
        from secplan.robot import faults as fl

        why = ""  # the reason for the next plan (none for the first)
        while True:
            self.say(f"planning (attempt {len(res.plans) + 1})")
            t = time.perf_counter()
            result = plan_goal(scene, goal, self.ontology, knowledge=self.knowledge,
                               max_depth=self.max_depth, timeout=self.timeout)
            t = _tick(tm, "planning", t)
            if not result.solved:
                res.status = "no_plan"
                why = f"the {result.limit} limit" if result.status == "limit" else "no sequence of afforded actions"
                res.reason = f"no plan for {result.goal} from the perceived scene ({why})"
                res.final = scene.relations()
                break
            labels = [s.label() for s in result.plan]
            res.plans.append(labels)
            rec.log(f"plan {len(res.plans)}: " + " ; ".join(labels))
            rec.plan(len(res.plans), labels, why)
            rec.json(f"plan_{len(res.plans)}.json", result.to_json())
            replan = False
            for k, step in enumerate(result.plan):
                struck = None
                if fault is not None:
                    struck = fl.before_action(fault, cell, k, len(result.plan))
                    if struck:
                        rec.log(struck)
                t = time.perf_counter()
                if k > 0 or struck:
                    scene = cell.perceive()
                t = _tick(tm, "perception", t)
                expected = describe(result.world, step.before)
                if scene.relations() != expected:
                    why = f"before {step.label()}: the perceived scene differs from the plan's expectation"
                    rec.log(why + "; replanning")
                    rec.failed(cell, why, *relation_diff(expected, scene.relations()))
                    replan = True
                    break
                rec.step(k + 1, step.label())
                self.say(f"executing {step.label()}")
                ok, reason = _execute_step(cell, step, scene, fault, rec, tm)
                res.executed.append({"action": step.label(), "ok": ok, **({"reason": reason} if reason else {})})
                if not ok and reason.startswith("unreachable"):
                    _escalate(res, cell, rec, "unreachable", f"{step.label()}: {reason}")
                    return "escalated"
                if not ok and reason == self.last_failure:
                    _escalate(res, cell, rec, "failed",
                              f"{step.label()} failed again after replanning: {reason}")
                    return "escalated"
                if not ok:
                    self.last_failure = reason
                    why = f"{step.label()} failed: {reason}"
                    rec.log(why + "; replanning")
                    t = time.perf_counter()
                    cell.recover()
                    scene = cell.perceive()
                    _tick(tm, "perception", t)
                    replan = True
                    break
            if not replan:
                t = time.perf_counter()
                scene = cell.perceive()
                _tick(tm, "perception", t)
                final = scene.relations()
                res.final = final
                predicted = describe(result.world, result.final)
                if final == predicted:
                    res.status = "done"
                    break
                why = "the final scene differs from the plan's prediction"
                rec.log(why + "; replanning")
                rec.failed(cell, why, *relation_diff(predicted, final))
            res.replans += 1
            if res.replans > self.max_replans:
                res.status = "failed"
                res.reason = f"gave up after {self.max_replans} replans"
                res.final = scene.relations()
                break
        self.scene = scene
        return res.status


def _run_symbolic(run: _Pursuit, scene, goal: str, planner: str) -> str:
    """The symbolic level of the loop: plan the remaining stages symbolically, pursue each
    target on the SEC level; an unreachable target replans the symbolic level."""
    from secplan.pddl.symbolic import compile_task, place_of, solve, to_sec_goal
    from secplan.sec.goal import GoalSequence, resolve_goal, stages_of

    res, rec, tm = run.res, run.rec, run.res.timings
    remaining = list(stages_of(resolve_goal(scene, goal, run.ontology)))
    banned: set[tuple[str, str]] = set()
    while remaining:
        todo = remaining[0] if len(remaining) == 1 else GoalSequence(tuple(remaining))
        run.say("symbolic planning")
        t = time.perf_counter()
        task = compile_task(scene, todo, run.knowledge, banned=banned)
        sym = solve(task, planner, run.timeout)
        _tick(tm, "symbolic planning", t)
        if not sym.solved:
            res.status = "no_plan"
            res.reason = (f"no symbolic plan for {todo} from the perceived scene"
                          + (f" ({sym.reason})" if sym.reason else ""))
            res.final = scene.relations()
            return res.status
        res.symbolic_plans.append(sym.labels())
        rec.log(f"symbolic plan {len(res.symbolic_plans)}: " + " ; ".join(sym.labels()))
        targets = stages_of(to_sec_goal(task, sym.steps, run.ontology))
        replanned = False
        for target in targets:
            status = run.pursue(scene, target)
            if status == "escalated":
                return status
            scene = run.scene
            if status == "done":
                if remaining and target is remaining[0]:  # a stage of the goal, not a place
                    remaining.pop(0)
                continue
            if status == "no_plan":
                # the SEC level cannot reach this target: replan the symbolic level
                failed = place_of(target) if not any(target is r for r in remaining) else None
                if failed is None:
                    return status  # a stage of the goal itself: nothing to choose differently
                banned.add(failed)
                res.symbolic_replans += 1
                rec.log(f"{target} is out of the SEC planner's reach ({res.reason}); "
                        f"replanning the symbolic level without placing {failed[0]} on {failed[1]}")
                if res.symbolic_replans > run.max_replans:
                    res.status = "failed"
                    res.reason = f"gave up after {run.max_replans} symbolic replans"
                    return res.status
                res.status, res.reason = "failed", ""
                replanned = True
                break
            return status
        if not replanned and remaining:  # cannot happen: the plan's last step is the last stage
            res.status = "failed"
            res.reason = f"the symbolic plan ended with stages left: {'; '.join(map(str, remaining))}"
            return res.status
    res.status = "done"
    return res.status


def _execute_step(cell, step, scene, fault, rec: Recorder, tm: dict) -> tuple[bool, str]:
    """Execute one plan step primitive by primitive, matching the observed SEC as it grows."""
    from secplan.robot import faults as fl

    t = time.perf_counter()
    prims = compile_step(step.action, step.roles, scene.esec)
    t = _tick(tm, "motion generation", t)
    frames = [cell.observe()]
    labels = ["start"]
    for p in prims:
        t = time.perf_counter()
        try:
            cell.execute(p)
        except Unreachable as exc:
            _tick(tm, "simulation", t)
            return False, f"unreachable: {exc}"
        except ExecutionError as exc:
            _tick(tm, "simulation", t)
            return False, f"{p.label}: {exc}"
        if fault is not None:
            fl.after_primitive(fault, cell, p)
        t = _tick(tm, "simulation", t)
        frames.append(cell.observe())
        labels.append(p.label)
        rec.image(cell, f"{step.action.id}_{p.name}", primitive=p.label)
        m = prefix_ok(frames, step.action, step.roles, labels=labels)
        _tick(tm, "matching", t)
        if not m.ok:
            _mark_failure(rec, cell, m)
            _dump(rec, step, frames)
            return False, f"observed SEC does not match {step.action.id}: {m.reason}"
    m = match(frames, step.action, step.roles, labels=labels)
    _dump(rec, step, frames)
    if not m.ok:
        _mark_failure(rec, cell, m)
        return False, f"observed SEC does not match {step.action.id}: {m.reason}"
    rec.log(f"{step.label()}: observed SEC matches the template")
    return True, ""


def _mark_failure(rec: Recorder, cell, m) -> None:
    """The recording's failed frame for a SEC that does not match its template."""
    rec.failed(cell, f"observed SEC does not match {m.action}",
               [relation_words(a, b, e) for a, b, e, _o in m.differences],
               [relation_words(a, b, o) for a, b, _e, o in m.differences])


def _dump(rec: Recorder, step, frames) -> None:
    rec.json(f"sec_{rec.n:03d}_{step.action.id}.json",
             [{"objects": list(G.nodes), "sem": sem_matrix(G)} for G in frames])
