"""secplan's native planner as a unified-planning engine (``OneshotPlanner(name="secplan")``).

Register it once per UP environment::

    from unified_planning.shortcuts import OneshotPlanner, get_environment
    get_environment().factory.add_engine("secplan", "secplan.pddl.up_engine", "SecplanEngine")

(:func:`register` does the same and is idempotent.) The engine plans problems that
:func:`secplan.pddl.to_up` built: the native planner needs the scene and the SEC goal, which
the UP model compiles into level fluents and static facts it cannot be read back from, so
``to_up`` keeps them on the problem (``problem.secplan_origin``). Any other problem is
answered ``UNSUPPORTED_PROBLEM``. The plan comes back as a
:class:`~unified_planning.plans.SequentialPlan` of the model's actions (the target as
``goal_<id>``), which UP's validator checks on the model.

* ``OneshotPlannerMixin`` - A* (the native default): shortest plans. The status is
  ``SOLVED_SATISFICING``: the native ranking breaks ties between equally short plans by
  changed relations, not by the model's action costs, so cost-optimality is not claimed.
* ``AnytimePlannerMixin`` - the native ``--search anytime`` (weighted A* with a falling weight):
  each improving plan is reported ``INTERMEDIATE``, the last (proven optimal when the search
  finished) ``SOLVED_SATISFICING``.

Not provided: ``ReplannerMixin``; the execution loop (``secplan run``) replans by calling the
native planner on the perceived scene, which a UP replanner interface (initial-value updates
on a fixed problem) does not shorten.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import IO, Callable, Optional

import unified_planning as up
from unified_planning.engines import Credits, Engine, PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as S
from unified_planning.engines.mixins import AnytimePlannerMixin, OneshotPlannerMixin
from unified_planning.model import ProblemKind

NAME = "secplan"
CREDITS = Credits("secplan", "secplan authors", "", "", "", "The native SEC planner (thesis ch. 3).",
                  "Semantic Event Chain planner: A* over SEC scene states.")


def register(env=None) -> None:
    """Add the engine to ``env``'s factory (the global environment by default), once."""
    env = env or up.environment.get_environment()
    if NAME not in env.factory.engines:
        env.factory.add_engine(NAME, __name__, "SecplanEngine")


def _steps(task, res) -> list[tuple[str, ...]]:
    """The native plan as the model's steps: intermediate actions by id, the last as the target."""
    out = []
    for i, st in enumerate(res.plan):
        if i == len(res.plan) - 1:
            out.append((task.target,) + task.target_args)
        else:
            out.append((st.action.id,) + tuple(task.names.pddl(st.args[r]) for r in st.action.args))
    return out


class SecplanEngine(Engine, OneshotPlannerMixin, AnytimePlannerMixin):
    """The native planner behind UP's planner interfaces (see the module docstring)."""

    def __init__(self, **options) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        AnytimePlannerMixin.__init__(self)
        self.max_depth = int(options.get("max_depth", 30))

    @property
    def name(self) -> str:
        return NAME

    @staticmethod
    def supported_kind() -> ProblemKind:
        k = ProblemKind(version=2)
        k.set_problem_class("ACTION_BASED")
        k.set_typing("FLAT_TYPING")
        for c in ("NEGATIVE_CONDITIONS", "DISJUNCTIVE_CONDITIONS", "EQUALITIES",
                  "EXISTENTIAL_CONDITIONS", "UNIVERSAL_CONDITIONS"):
            k.set_conditions_kind(c)
        for e in ("CONDITIONAL_EFFECTS", "FORALL_EFFECTS"):
            k.set_effects_kind(e)
        k.set_quality_metrics("ACTIONS_COST")
        k.set_actions_cost_kind("STATIC_FLUENTS_IN_ACTIONS_COST")
        k.set_actions_cost_kind("INT_NUMBERS_IN_ACTIONS_COST")
        return k

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= SecplanEngine.supported_kind()

    @staticmethod
    def satisfies(optimality_guarantee) -> bool:
        return False  # shortest plans, but ties are not broken by the model's action costs

    @staticmethod
    def ensures(anytime_guarantee) -> bool:
        return anytime_guarantee == up.engines.AnytimeGuarantee.INCREASING_QUALITY

    @staticmethod
    def get_credits(**kwargs) -> Credits:
        return CREDITS

    def _origin(self, problem):
        return getattr(problem, "secplan_origin", None)

    def _result(self, problem, res, status=None) -> PlanGenerationResult:
        task = problem.secplan_origin[4]
        if res.solved:
            from secplan.pddl.up_model import plan_to_up

            return PlanGenerationResult(status or S.SOLVED_SATISFICING, plan_to_up(task, _steps(task, res)),
                                        self.name, {"expanded": str(res.expanded),
                                                    "seconds": f"{res.seconds:.3f}"})
        if res.status == "unsolvable":
            return PlanGenerationResult(S.UNSOLVABLE_PROVEN, None, self.name)
        return PlanGenerationResult(S.TIMEOUT if res.limit == "timeout" else S.UNSOLVABLE_INCOMPLETELY,
                                    None, self.name, {"limit": str(res.limit)})

    def _solve(self, problem, heuristic: Optional[Callable] = None, timeout: Optional[float] = None,
               output_stream: Optional[IO[str]] = None) -> PlanGenerationResult:
        origin = self._origin(problem)
        if origin is None:
            return PlanGenerationResult(S.UNSUPPORTED_PROBLEM, None, self.name,
                                        {"reason": "not built by secplan.pddl.to_up"})
        from secplan.sec.planner import plan

        scene, goal, onto, kn, _ = origin
        res = plan(scene, goal, onto, knowledge=kn, max_depth=self.max_depth, timeout=timeout)
        return self._result(problem, res)

    def _get_solutions(self, problem, timeout: Optional[float] = None,
                       output_stream: Optional[IO[str]] = None) -> Iterator[PlanGenerationResult]:
        origin = self._origin(problem)
        if origin is None:
            yield PlanGenerationResult(S.UNSUPPORTED_PROBLEM, None, self.name)
            return
        from secplan.sec.planner import plan

        scene, goal, onto, kn, _ = origin
        found = []
        res = plan(scene, goal, onto, knowledge=kn, max_depth=self.max_depth, timeout=timeout,
                   search="anytime", on_plan=found.append)
        for r in found[:-1] if res.solved else found:
            yield self._result(problem, r, S.INTERMEDIATE)
        yield self._result(problem, res)
