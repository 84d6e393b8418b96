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

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from secplan.robot.backend import ExecutionError, Unreachable
from secplan.robot.primitives import compile_step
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

    def to_json(self) -> dict[str, Any]:
        out = {"status": self.status, "executed": self.executed, "replans": self.replans,
               "final": self.final}
        if self.reason:
            out["reason"] = self.reason
        out["plans"] = self.plans
        out["timings"] = {k: round(v, 4) for k, v in self.timings.items()}
        return out


class Recorder:
    """``--record DIR``: per-step camera images, observed SECs, plans and a log."""

    def __init__(self, folder: str | Path | None) -> None:
        self.dir = Path(folder) if folder else None
        if self.dir is not None:  # a bad --record DIR fails now, before the run
            from secplan.atomic import prepare_dir

            prepare_dir(self.dir)
        self.lines: list[str] = []
        self.n = 0

    def log(self, line: str) -> None:
        self.lines.append(line)

    def image(self, cell, tag: str) -> None:
        if self.dir is None:
            return
        from secplan.robot.record import png_bytes

        from secplan.atomic import write_bytes

        self.n += 1
        write_bytes(self.dir / f"{self.n:03d}_{tag}.png", png_bytes(cell.snapshot()))

    def json(self, name: str, data: Any) -> None:
        if self.dir is None:
            return
        from secplan.atomic import write_text

        write_text(self.dir / name, json.dumps(data, indent=1) + "\n")

    def close(self) -> None:
        if self.dir is None:
            return
        from secplan.atomic import write_text

        write_text(self.dir / "log.txt", "\n".join(self.lines) + "\n")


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
             max_depth: int = 10, timeout: float = 60.0) -> RunResult:
    """Drive ``cell`` (a :class:`~secplan.robot.backend.Backend`) to ``goal``."""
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
    attempt = 0
    last_failure = None
    while True:
        say(f"planning (attempt {attempt + 1})")
        t = time.perf_counter()
        result = plan_goal(scene, goal, ontology, knowledge=knowledge, max_depth=max_depth,
                           timeout=timeout)
        t = _tick(tm, "planning", t)
        if not result.solved:
            res.status = "no_plan"
            why = f"the {result.limit} limit" if result.status == "limit" else "no sequence of afforded actions"
            res.reason = f"no plan for {result.goal} from the perceived scene ({why})"
            res.final = scene.relations()
            break
        labels = [s.label() for s in result.plan]
        res.plans.append(labels)
        rec.log(f"plan {attempt + 1}: " + " ; ".join(labels))
        rec.json(f"plan_{attempt + 1}.json", result.to_json())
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
                rec.log(f"before {step.label()}: the perceived scene differs from the plan's "
                        f"expectation; replanning")
                replan = True
                break
            say(f"executing {step.label()}")
            ok, reason = _execute_step(cell, step, scene, fault, rec, tm)
            res.executed.append({"action": step.label(), "ok": ok, **({"reason": reason} if reason else {})})
            if not ok and reason.startswith("unreachable"):
                return _escalate(res, cell, rec, "unreachable", f"{step.label()}: {reason}")
            if not ok and reason == last_failure:
                return _escalate(res, cell, rec, "failed",
                                 f"{step.label()} failed again after replanning: {reason}")
            if not ok:
                last_failure = reason
                rec.log(f"{step.label()} failed: {reason}; replanning")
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
            rec.log("the final scene differs from the plan's prediction; replanning")
        attempt += 1
        res.replans += 1
        if res.replans > max_replans:
            res.status = "failed"
            res.reason = f"gave up after {max_replans} replans"
            res.final = scene.relations()
            break
    rec.image(cell, "end")
    rec.log(f"status: {res.status}" + (f" ({res.reason})" if res.reason else ""))
    rec.close()
    return res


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
        rec.image(cell, f"{step.action.id}_{p.name}")
        m = prefix_ok(frames, step.action, step.roles, labels=labels)
        _tick(tm, "matching", t)
        if not m.ok:
            _dump(rec, step, frames)
            return False, f"observed SEC does not match {step.action.id}: {m.reason}"
    m = match(frames, step.action, step.roles, labels=labels)
    _dump(rec, step, frames)
    if not m.ok:
        return False, f"observed SEC does not match {step.action.id}: {m.reason}"
    rec.log(f"{step.label()}: observed SEC matches the template")
    return True, ""


def _dump(rec: Recorder, step, frames) -> None:
    rec.json(f"sec_{rec.n:03d}_{step.action.id}.json",
             [{"objects": list(G.nodes), "sem": sem_matrix(G)} for G in frames])
