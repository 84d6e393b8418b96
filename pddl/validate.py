"""Plans in the IPC plan-file format, checked in the native simulator or on the PDDL side.

:func:`simulate_plan` reads ``(action arg ...)`` steps (as Fast Downward and SymK write them,
``goal-<id>`` for the target step, pieces as extra arguments), maps the PDDL names back to the
scene's, and runs every step through :func:`secplan.sec.engine.try_action` - the one simulator.
A plan is valid when every step but the last is an afforded intermediate action and the last is
the goal's target action with the goal's objects, afforded in the state the plan reached.

:func:`trace_problem` builds the opposite check: a copy of the PDDL domain and problem in which
only the given plan's steps, in order, are allowed. A PDDL planner finds a plan for it exactly
when the plan is valid on the PDDL semantics (used to validate the native plan by Fast Downward).
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from secplan.pddl import formula as F
from secplan.pddl.compile import OBJ, Problem, domain_pddl, problem_pddl
from secplan.pddl.names import NameMap
from secplan.sec.engine import try_action
from secplan.sec.goal import Goal, parse_goal
from secplan.sec.ontology import Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, bits

from secplan.errors import InputError


@dataclass
class Validation:
    """Outcome of :func:`simulate_plan`; ``step`` is 1-based, ``None`` when valid."""

    valid: bool
    steps: list[str]
    step: int | None = None
    reason: str = ""

    def message(self) -> str:
        if self.valid:
            return f"valid plan of {len(self.steps)} action(s)"
        label = self.steps[self.step - 1] if self.step and self.step <= len(self.steps) else "end"
        return f"invalid at step {self.step} {label}: {self.reason}"


def scene_names(scene: Scene, goal: Goal) -> NameMap:
    """The name map :func:`secplan.pddl.compile.compile_problem` uses for this scene and goal."""
    names = list(scene.world.names)
    count: dict[str, int] = {}
    for spec in goal.action.roles.values():
        if spec.kind == "new" and spec.of in goal.args:
            parent = goal.args[spec.of]
            count[parent] = count.get(parent, 0) + 1
            names.append(f"{parent}_piece{count[parent]}")
    return NameMap(names)


def simulate_plan(scene: Scene, goal: str | Goal, ontology: Ontology,
                  steps: Sequence[Sequence[str]], knowledge=None) -> Validation:
    """Run IPC plan ``steps`` (``(name, arg, ...)``) through the native simulator."""
    world = scene.world
    if isinstance(goal, str):
        supports = {world.names[i] for i in bits(world.supports)}
        goal = parse_goal(goal, ontology, scene.names, supports)
    names = scene_names(scene, goal)
    labels: list[str] = []
    calls = []
    for k, (name, *args) in enumerate(steps, 1):
        is_goal = name.startswith("goal-")
        aid = name[5:] if is_goal else name
        if aid not in ontology:
            raise InputError(f"plan step {k}: unknown action {name!r}")
        action = ontology.get(aid)
        if len(args) < len(action.args):
            raise InputError(f"plan step {k}: {action.id} takes {len(action.args)} argument(s), "
                             f"got {len(args)}")
        objs = []
        for a in args[: len(action.args)]:
            if a not in names:
                raise InputError(f"plan step {k}: unknown object {a!r}")
            objs.append(names.scene(a))
        labels.append(f"{action.id}({', '.join(objs)})")
        calls.append((action, objs))
    out = Validation(False, labels)
    if not calls:
        out.step, out.reason = 1, "empty plan: it must end with the target action"
        return out
    state = scene.state
    for k, (action, objs) in enumerate(calls, 1):
        last = k == len(calls)
        if last:
            want = [goal.args[r] for r in goal.action.args]
            if action.id != goal.action.id or objs != want:
                out.step, out.reason = k, f"the last step must be the target {goal}"
                return out
        elif not action.intermediate:
            out.step, out.reason = k, f"{action.id} is not an intermediate action"
            return out
        if any(o not in world.names for o in objs):
            out.step, out.reason = k, "a piece cannot be an argument before it is made"
            return out
        args = {r: world.names.index(o) for r, o in zip(action.args, objs)}
        if len(set(args.values())) != len(args):
            out.step, out.reason = k, "roles need different objects"
            return out
        res = try_action(action, world, state, Analysis(state, world.supports), args, knowledge)
        if not res.ok:
            out.step, out.reason = k, str(res.denial)
            return out
        state = res.state
    out.valid = True
    return out


def trace_problem(problem: Problem, steps: Sequence[Sequence[str]]) -> tuple[str, str]:
    """(domain text, problem text) allowing exactly ``steps`` in order (PDDL names)."""
    dom = copy.copy(problem.domain)
    dom.predicates = dict(dom.predicates)
    dom.predicates["at-step"] = ("step",)
    dom.predicates["next-step"] = ("step", "step")
    schemas = []
    for s in dom.actions:
        s2 = copy.copy(s)
        allow = f"allow-{s.name}"
        dom.predicates[allow] = ("step",) + (OBJ,) * len(s.params)
        s2.params = s.params + (("?step", "step"),)
        s2.pre = F.conj(F.atom("at-step", "?step"), F.atom(allow, "?step", *[v for v, _ in s.params]), s.pre)
        s2.effects = list(s.effects) + [
            ((), F.TRUE, ("del", "at-step", ("?step",))),
            ((("?nxt", "step"),), F.atom("next-step", "?step", "?nxt"), ("add", "at-step", ("?nxt",)))]
        schemas.append(s2)
    dom.actions = schemas
    text = domain_pddl(dom).replace(f"(:types {OBJ} lvl)", f"(:types {OBJ} lvl step)")
    prob = copy.copy(problem)
    prob.domain = dom
    prob.init = set(problem.init)
    stepnames = [f"k{i}" for i in range(len(steps) + 1)]
    prob.init.add(("at-step", stepnames[0]))
    for a, b in zip(stepnames, stepnames[1:]):
        prob.init.add(("next-step", a, b))
    for i, (name, *args) in enumerate(steps):
        prob.init.add((f"allow-{name}", stepnames[i], *args))
    ptext = problem_pddl(prob).replace(" - lvl)", f" - lvl {' '.join(stepnames)} - step)")
    return text, ptext


def read_plan_file(path: str | Path) -> list[tuple[str, ...]]:
    """Steps of an IPC plan file (errors name the file and line)."""
    from secplan.pddl.planners import parse_plan_text

    p = Path(path)
    if not p.is_file():
        raise InputError(f"PLAN: no such file {str(path)!r}")
    return parse_plan_text(p.read_text(encoding="utf-8", errors="replace"), str(path))
