"""Plans in the IPC plan-file format, checked in the native simulator or on the PDDL side.

:func:`simulate_plan` reads ``(action arg ...)`` steps (as Fast Downward and SymK write them,
``goal-<id>`` for the target step, pieces as extra arguments), maps the PDDL names back to the
scene's, and runs every step through :func:`secplan.sec.engine.try_action` - the one simulator.
For a target goal a plan is valid when every step but the last is an afforded intermediate
action and the last is the goal's target action with the goal's objects, afforded in the state
the plan reached. For relational and sequence goals (:mod:`secplan.sec.goal`) the replay follows
the stages as the native planner does (:class:`StageWalk`): targets in order, relation stages
passed the moment they hold, and at the end the last stage done (``pass-stage`` steps are
bookkeeping and skipped).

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
from secplan.pddl.compile import PASS_STAGE, Problem, domain_pddl, problem_pddl, problem_names
from secplan.pddl.names import NameMap
from secplan.sec.engine import try_action
from secplan.sec.goal import AnyGoal, Goal, Relation, RelationGoal, Stage, parse_goal_spec, stages_of
from secplan.sec.ontology import Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, State, World, bits
from secplan.sec.task import RelationStage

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


def relations_unmet(goal: RelationGoal, world: World, state: State) -> list[Relation]:
    """The literals of ``goal`` that do not hold in ``state``, by the native semantics
    (:meth:`secplan.sec.task.RelationStage.literal_holds`); a piece not made yet is absent."""
    names = world.all_names(state)
    index = {name: i for i, name in enumerate(names)}
    an = Analysis(state, world.supports)
    beyond = len(names)  # any index past the state's objects: not made yet
    out = []
    for rel in goal.relations:
        objs = tuple(index.get(a, beyond + k) for k, a in enumerate(rel.args))
        if RelationStage.literal_holds(rel.name, objs, state, an, world.supports) != rel.positive:
            out.append(rel)
    return out


class StageWalk:
    """Where a plan stands in its goal's stages, replayed step by step (native semantics,
    :class:`secplan.sec.task.PlanningTask`): a relation stage is passed the moment it holds,
    target stages are taken in order. The last stage is never passed here: the caller checks
    it at the end of the plan (the last step is its target, or its relations hold)."""

    def __init__(self, goal: AnyGoal, world: World) -> None:
        self.stages = stages_of(goal)
        self.world = world
        self.k = 0

    @property
    def current(self) -> Stage:
        return self.stages[self.k]

    @property
    def at_last(self) -> bool:
        return self.k == len(self.stages) - 1

    def settle(self, state: State) -> list[int]:
        """Pass the relation stages (all but the last) that hold in ``state``; their indices."""
        passed = []
        while (not self.at_last and isinstance(self.current, RelationGoal)
               and not relations_unmet(self.current, self.world, state)):
            passed.append(self.k)
            self.k += 1
        return passed

    def is_target(self, action_id: str, objs: Sequence[str]) -> bool:
        """Whether a step is the current target stage's action with its objects."""
        st = self.current
        return isinstance(st, Goal) and action_id == st.action.id and \
            list(objs) == [st.args[r] for r in st.action.args]


def _parse_goal(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology) -> AnyGoal:
    if isinstance(goal, (str, list)):
        supports = {scene.world.names[i] for i in bits(scene.world.supports)}
        return parse_goal_spec(goal, ontology, scene.names, supports)
    return goal


def scene_names(scene: Scene, goal: AnyGoal) -> NameMap:
    """The name map :func:`secplan.pddl.compile.compile_problem` uses for this scene and goal."""
    return problem_names(scene, goal).names


def simulate_plan(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology,
                  steps: Sequence[Sequence[str]], knowledge=None) -> Validation:
    """Run IPC plan ``steps`` (``(name, arg, ...)``) through the native simulator.

    ``pass-stage`` steps are bookkeeping and skipped (the replay passes relation stages the
    moment they hold). A ``goal-<id>`` step must be the current target stage's action with its
    objects; a plain step that is the current target is taken as the target (for the last
    stage only as the plan's last step). Valid when every other step is an afforded
    intermediate action, the targets come in order, and at the end the last stage is done:
    its target was the last step, or its relations hold.
    """
    world = scene.world
    goal = _parse_goal(scene, goal, ontology)
    names = scene_names(scene, goal)
    labels: list[str] = []
    calls = []
    for k, (name, *args) in enumerate(steps, 1):
        if name.lower() == PASS_STAGE:
            continue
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
        calls.append((action, objs, is_goal))
    out = Validation(False, labels)
    state = scene.state
    walk = StageWalk(goal, world)
    walk.settle(state)
    if not calls and isinstance(walk.current, Goal):
        out.step, out.reason = 1, "empty plan: it must end with the target action"
        return out
    for k, (action, objs, is_goal) in enumerate(calls, 1):
        last = k == len(calls)
        target = walk.is_target(action.id, objs) and (last or not walk.at_last or is_goal)
        if is_goal and not target:
            st = walk.current
            if isinstance(st, RelationGoal):
                unmet = ", ".join(map(str, relations_unmet(st, world, state)))
                out.step, out.reason = k, f"stage {walk.k + 1} ({st}) does not hold yet: {unmet}"
            else:
                out.step, out.reason = k, f"the next target is {st}"
            return out
        if target and walk.at_last and not last:
            out.step, out.reason = k, f"the target {walk.current} ends the plan; steps follow it"
            return out
        if last and walk.at_last and isinstance(walk.current, Goal) and not target:
            out.step, out.reason = k, f"the last step must be the target {walk.current}"
            return out
        if not target and not action.intermediate:
            out.step, out.reason = k, f"{action.id} is not an intermediate action"
            return out
        present = world.all_names(state)
        if any(o not in present for o in objs):
            out.step, out.reason = k, "a piece cannot be an argument before it is made"
            return out
        args = {r: present.index(o) for r, o in zip(action.args, objs)}
        if len(set(args.values())) != len(args):
            out.step, out.reason = k, "roles need different objects"
            return out
        res = try_action(action, world, state, Analysis(state, world.supports), args, knowledge)
        if not res.ok:
            out.step, out.reason = k, str(res.denial)
            return out
        state = res.state
        if target and walk.at_last:  # the last stage's target, the last step (checked above)
            out.valid = True
            return out
        if target:
            walk.k += 1
        walk.settle(state)
    st = walk.current
    if not walk.at_last:
        out.step, out.reason = len(calls) + 1, f"the plan ends before stage {walk.k + 1}: {st}"
    elif isinstance(st, RelationGoal):
        unmet = relations_unmet(st, world, state)
        if unmet:
            out.step = len(calls) + 1
            out.reason = "the plan ends where " + ", ".join(map(str, unmet)) + " does not hold"
        else:
            out.valid = True
    else:
        out.step, out.reason = len(calls) + 1, f"the plan ends before the target {st}"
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
        dom.predicates[allow] = ("step",) + tuple(t for _, t in s.params)
        s2.params = s.params + (("?step", "step"),)
        s2.pre = F.conj(F.atom("at-step", "?step"), F.atom(allow, "?step", *[v for v, _ in s.params]), s.pre)
        s2.effects = list(s.effects) + [
            ((), F.TRUE, ("del", "at-step", ("?step",))),
            ((("?nxt", "step"),), F.atom("next-step", "?step", "?nxt"), ("add", "at-step", ("?nxt",)))]
        schemas.append(s2)
    dom.actions = schemas
    dom.types = dom.types + ("step",)
    text = domain_pddl(dom)
    prob = copy.copy(problem)
    prob.domain = dom
    prob.init = set(problem.init)
    stepnames = [f"k{i}" for i in range(len(steps) + 1)]
    prob.init.add(("at-step", stepnames[0]))
    for a, b in zip(stepnames, stepnames[1:]):
        prob.init.add(("next-step", a, b))
    for i, (name, *args) in enumerate(steps):
        prob.init.add((f"allow-{name}", stepnames[i], *args))
    prob.extra_objects = list(problem.extra_objects) + [("step", stepnames)]
    ptext = problem_pddl(prob)
    return text, ptext


def read_plan_file(path: str | Path) -> list[tuple[str, ...]]:
    """Steps of an IPC plan file (errors name the file and line)."""
    from secplan.pddl.planners import parse_plan_text

    p = Path(path)
    if not p.is_file():
        raise InputError(f"PLAN: no such file {str(path)!r}")
    return parse_plan_text(p.read_text(encoding="utf-8", errors="replace"), str(path))
