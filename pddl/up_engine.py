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

* ``ReplannerMixin`` - ``Replanner(problem, name="secplan")`` holds the problem and its scene;
  ``update_initial_value`` on the scene's own fluents (``touching``, ``absent``, ``inside``)
  changes the scene (what perception saw after a failed step), and ``resolve`` plans natively
  on it. The level and ground fluents are derived from the touching relations, so they are not
  set by hand (a ``UPUsageError`` says so); when ``replanner.problem`` is read after updates,
  its levels are rewritten from the new relations (``up_model.initial_facts``), so a plan
  ``resolve`` returns validates on it. Goals and actions are fixed by the SEC goal the problem
  was built for: ``add_goal``/``remove_goal``/``add_action``/``remove_action`` raise
  ``UPUsageError`` (build a new problem with ``to_up`` for another goal). ``secplan run``
  itself replans by calling the native planner on the perceived scene; this is the same
  replanning for UP users.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import IO, Callable, Optional

import unified_planning as up
from unified_planning.engines import Credits, Engine, PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as S
from unified_planning.engines.mixins import AnytimePlannerMixin, OneshotPlannerMixin, ReplannerMixin
from unified_planning.exceptions import UPUsageError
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


class SecplanEngine(Engine, OneshotPlannerMixin, AnytimePlannerMixin, ReplannerMixin):
    """The native planner behind UP's planner interfaces (see the module docstring)."""

    def __init__(self, problem=None, error_on_failed_checks: bool = True, **options) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        AnytimePlannerMixin.__init__(self)
        self.max_depth = int(options.get("max_depth", 30))
        if problem is not None:  # Replanner(problem, name="secplan")
            origin = self._origin(problem)
            if origin is None:
                raise UPUsageError("secplan replans only problems built by secplan.pddl.to_up")
            from dataclasses import replace

            ReplannerMixin.__init__(self, problem, error_on_failed_checks)
            self._scene, self._goal, self._onto, self._kn, task = origin
            # the model's names and actions over the held copy (whose initial state changes)
            self._held = replace(task, problem=self._problem)
            st = self._scene.state
            self._adj, self._absent, self._inside = list(st.adj), st.absent, set(st.inside)
            self._stale = False  # the held initial state lags the updates (rewritten on use)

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

    def _result(self, task, res, status=None) -> PlanGenerationResult:
        """The native result ``res`` as UP's, the plan over ``task``'s model."""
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
        return self._result(origin[4], res)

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
            yield self._result(origin[4], r, S.INTERMEDIATE)
        yield self._result(origin[4], res)

    # -- ReplannerMixin ----------------------------------------------------------------------------
    @property
    def problem(self):
        """The held problem, with the initial state of the scene as updated so far."""
        self._sync()
        return self._problem

    def _index(self, fnode) -> int:
        names, ident = self._held.names, fnode.object().name
        name = names.scene(ident) if ident in names else None
        if name is None or name not in self._scene.world.names:
            raise UPUsageError(f"{fnode}: not an object of the scene (pieces made by the target "
                               "cannot be changed)")
        return self._scene.world.names.index(name)

    def _update_initial_value(self, fluent, value) -> None:
        fn = fluent if hasattr(fluent, "fluent") else fluent()
        name = fn.fluent().name
        v = value if isinstance(value, bool) else bool(value.constant_value())
        args = [self._index(a) for a in fn.args]
        if name == "touching":
            i, j = args
            if i == j:
                raise UPUsageError(f"{fn}: an object does not touch itself")
            for a, b in ((i, j), (j, i)):
                self._adj[a] = self._adj[a] | 1 << b if v else self._adj[a] & ~(1 << b)
        elif name == "absent":
            self._absent = self._absent | 1 << args[0] if v else self._absent & ~(1 << args[0])
        elif name == "inside":
            if v and not self._scene.state.inside and self._held.omitted:
                raise UPUsageError(f"{fn}: the problem was built for a scene with nothing hidden "
                                   "and omits the actions on contents; build it again with to_up")
            (self._inside.add if v else self._inside.discard)(tuple(args))
        else:
            raise UPUsageError(f"{fn}: {name} is derived from the touching relations and the "
                               "supports; update touching(...) instead")
        self._stale = True

    def _current_scene(self):
        from dataclasses import replace

        from secplan.sec.state import State

        st = State(tuple(self._adj), self._absent, tuple(sorted(self._inside)), ())
        return replace(self._scene, state=st)

    def _sync(self) -> None:
        """Rewrite the held problem's initial state fluents from the current scene, once after
        any number of updates (a perceived change is several ``touching`` updates)."""
        if not self._stale:
            return
        from secplan.pddl.up_model import initial_facts

        scene, prob = self._current_scene(), self._problem
        objs = [prob.object(self._held.names.pddl(n)) for n in scene.world.names]
        true = {(f"lvl{f}" if isinstance(f, int) else f, *args)
                for f, *args in initial_facts(scene.state, scene.world)}
        for fl in prob.fluents:
            if fl.name == "done":
                continue
            for combo in itertools.product(range(len(objs)), repeat=fl.arity):
                prob.set_initial_value(fl(*(objs[i] for i in combo)), (fl.name, *combo) in true)
        self._stale = False

    def _resolve(self, timeout: Optional[float] = None,
                 output_stream: Optional[IO[str]] = None) -> PlanGenerationResult:
        from secplan.sec.planner import plan

        res = plan(self._current_scene(), self._goal, self._onto, knowledge=self._kn,
                   max_depth=self.max_depth, timeout=timeout)
        return self._result(self._held, res)

    def _fixed(self, what: str):
        raise UPUsageError(f"secplan's replanner keeps the SEC goal the problem was built for; "
                           f"{what} is not supported (build a new problem with secplan.pddl.to_up)")

    def _add_goal(self, goal) -> None:
        self._fixed("add_goal")

    def _remove_goal(self, goal) -> None:
        self._fixed("remove_goal")

    def _add_action(self, action) -> None:
        self._fixed("add_action")

    def _remove_action(self, name: str) -> None:
        self._fixed("remove_action")
