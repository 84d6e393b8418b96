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

from secplan import readers
from secplan.pddl import formula as F
from secplan.pddl.compile import PASS_STAGE, Problem, domain_pddl, problem_pddl, problem_names
from secplan.pddl.names import NameMap
from secplan.sec.engine import try_action
from secplan.sec.goal import AnyGoal, Goal, Relation, RelationGoal, Stage, resolve_goal, stages_of
from secplan.sec.ontology import Ontology
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, State, World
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


def scene_names(scene: Scene, goal: AnyGoal) -> NameMap:
    """The name map :func:`secplan.pddl.compile.compile_problem` uses for this scene and goal."""
    return problem_names(scene, goal).names


def simulate_plan(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology,
                  steps: Sequence[Sequence[str]], knowledge=None) -> Validation:
    """Run IPC plan ``steps`` (``(name, arg, ...)``) through the native simulator.

    A plan is accepted only if it is a plan of the problem ``pddl export`` writes
    (:func:`secplan.pddl.compile.compile_problem`), step for step:

    * an intermediate step names an intermediate action and exactly its arguments;
    * a target is reached only by a ``goal-<id>`` step of the current target stage, with
      exactly the arguments of the exported step (the goal's objects, the pieces it makes
      and, in a sequence, the stage and the next stage); a ``goal-`` step anywhere else, a
      wrong piece, or a plain step where the target should be is refused;
    * in a sequence a relation stage is left only by a ``pass-stage STAGE NEXT`` step taken
      while its relations hold (the native planner passes it the moment it holds:
      :class:`StageWalk`; ``crosscheck`` writes native plans with those steps);
    * at the end the last stage is done: its ``goal-`` step was the last step, or its
      relations hold.

    Every step is simulated by :func:`secplan.sec.engine.try_action`, so a step the SEC
    semantics does not afford fails with its layer and reason.
    """
    from secplan.pddl.compile import compile_problem

    world = scene.world
    goal = resolve_goal(scene, goal, ontology)
    problem = compile_problem(scene, goal, ontology, knowledge)
    names = problem.names
    stages = problem.stages
    labels: list[str] = []
    calls: list[tuple[int, str, object, list[str], tuple[str, ...]]] = []
    for k, (name, *args) in enumerate(steps, 1):
        if name.lower() == PASS_STAGE:
            calls.append((len(labels) + 1, PASS_STAGE, None, [], tuple(a.lower() for a in args)))
            continue
        is_goal = name.lower().startswith("goal-")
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
        calls.append((len(labels), "goal" if is_goal else "step", action, objs,
                      tuple(a.lower() for a in args)))
    out = Validation(False, labels)
    state = scene.state
    k = 0  # the current stage
    n_real = len(labels)

    def fail(step: int, reason: str) -> Validation:
        out.step, out.reason = step, reason
        return out

    for step, kind, action, objs, args in calls:
        cur = stages[k] if k < len(stages) else None
        last_stage = k == len(stages) - 1
        if kind == PASS_STAGE:
            if cur is None or not isinstance(cur.goal, RelationGoal) or last_stage:
                return fail(step, "pass-stage: the current stage is not a relation stage "
                            "that a later stage follows")
            want = (str(cur.obj).lower(), str(stages[k + 1].obj).lower())
            if args != want:
                return fail(step, f"pass-stage: expected 'pass-stage {want[0]} {want[1]}', "
                            f"got {' '.join(args) or 'no arguments'!r}")
            unmet = relations_unmet(cur.goal, world, state)
            if unmet:
                return fail(step, f"pass-stage: stage {k + 1} ({cur.goal}) does not hold yet: "
                            + ", ".join(map(str, unmet)))
            k += 1
            continue
        if kind == "goal":
            if cur is None:
                return fail(step, f"the target {stages[-1].goal} ends the plan; steps follow it")
            if isinstance(cur.goal, RelationGoal):
                unmet = relations_unmet(cur.goal, world, state)
                if unmet:
                    return fail(step, f"stage {k + 1} ({cur.goal}) does not hold yet: "
                                + ", ".join(map(str, unmet)))
                return fail(step, f"stage {k + 1} ({cur.goal}) holds but is left only by a "
                            "pass-stage step")
            if action.id != cur.goal.action.id or \
                    list(objs) != [cur.goal.args[r] for r in cur.goal.action.args]:
                return fail(step, f"the next target is {cur.goal}")
            want = tuple(a.lower() for a in cur.step_args)
            if args != want:
                return fail(step, f"the target step of the exported problem is "
                            f"'(goal-{action.id} {' '.join(want)})', got "
                            f"'(goal-{action.id} {' '.join(args)})'")
        else:
            if cur is not None and isinstance(cur.goal, Goal) and step == n_real and last_stage:
                same = action.id == cur.goal.action.id and \
                    list(objs) == [cur.goal.args[r] for r in cur.goal.action.args]
                return fail(step, f"the last step must be the target {cur.goal}, written "
                            f"'(goal-{cur.goal.action.id} {' '.join(cur.step_args).lower()})'"
                            + (" (this step lacks the 'goal-' prefix)" if same else ""))
            if not action.intermediate:
                return fail(step, f"{action.id} is not an intermediate action")
            if len(args) != len(action.args):
                return fail(step, f"{action.id} takes {len(action.args)} argument(s), got "
                            f"{len(args)}")
        present = world.all_names(state)
        if any(o not in present for o in objs):
            return fail(step, "a piece cannot be an argument before it is made")
        bound = {r: present.index(o) for r, o in zip(action.args, objs)}
        if len(set(bound.values())) != len(bound):
            return fail(step, "roles need different objects")
        res = try_action(action, world, state, Analysis(state, world.supports), bound, knowledge)
        if not res.ok:
            return fail(step, str(res.denial))
        state = res.state
        if kind == "goal":
            k += 1
        elif cur is None:
            return fail(step, f"the target {stages[-1].goal} ends the plan; steps follow it")
    end = n_real + 1
    if k == len(stages):
        if calls and calls[-1][1] == "goal":
            out.valid = True
            return out
        return fail(end, "steps follow the last target")  # pragma: no cover (caught above)
    st = stages[k].goal
    if k < len(stages) - 1:
        if isinstance(st, RelationGoal):
            return fail(end, f"the plan ends in stage {k + 1} ({st}); a relation stage is left "
                        f"only by a 'pass-stage {stages[k].obj} {stages[k + 1].obj}' step")
        return fail(end, f"the plan ends before stage {k + 1}: {st}")
    if isinstance(st, RelationGoal):
        unmet = relations_unmet(st, world, state)
        if unmet:
            return fail(end, "the plan ends where " + ", ".join(map(str, unmet)) + " does not hold")
        out.valid = True
        return out
    if not calls:
        return fail(1, f"empty plan: it must end with the target step goal-{st.action.id}")
    return fail(end, f"the plan ends before the target {st}")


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
    if not p.exists():
        raise InputError(f"PLAN: no such file {str(path)!r}")
    data = readers.read_bytes(p, "text", what="a plan file")
    return parse_plan_text(data.decode("utf-8", errors="replace"), str(path))
