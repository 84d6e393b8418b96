"""UP engines on the UP model (:mod:`secplan.pddl.up_model`), through ``OneshotPlanner``.

``secplan crosscheck --planners up:NAME`` runs these beside the direct Fast Downward / SymK
runs on the derived-predicate files. The names and what runs:

* ``up:fast-downward-opt`` - UP's ``fast-downward`` engine with ``astar(blind())``: optimal.
  UP's own ``fast-downward-opt`` is ``astar(lmcut())``, and LM-cut rejects the axioms Fast
  Downward's translator makes from the model's negated disjunctions.
* ``up:fast-downward`` - the same engine with ``lazy_greedy([ff()])`` (satisficing).
* ``up:symk-opt`` - ``symk-opt`` (``sym_bd()``, optimal); ``up:symk`` - ``symk``.
* ``up:pyperplan`` - ``pyperplan``: STRIPS only, so it refuses the model's conditional
  effects (reported ``unsupported``).
* ``up:secplan`` - the native planner registered as a UP engine (:mod:`secplan.pddl.up_engine`).

A time-out of ``OneshotPlanner.solve(timeout=...)`` is ``timeout`` (undecided).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from secplan.errors import InputError

TRANSLATE = ["--invariant-generation-max-candidates", "0"]
UP_PLANNERS = {  # name -> (UP engine name, params, optimal)
    "up:fast-downward-opt": ("fast-downward", {"fast_downward_search_config": "astar(blind())",
                                               "fast_downward_translate_options": TRANSLATE}, True),
    "up:fast-downward": ("fast-downward", {"fast_downward_search_config":
                                           "lazy_greedy([ff()], preferred=[ff()])",
                                           "fast_downward_translate_options": TRANSLATE}, False),
    "up:symk-opt": ("symk-opt", {"symk_translate_options": TRANSLATE}, True),
    "up:symk": ("symk", {"symk_translate_options": TRANSLATE}, False),
    "up:pyperplan": ("pyperplan", {}, True),
    "up:secplan": ("secplan", {}, True),
}


@dataclass
class UPResult:
    """One UP engine run: status is solved | unsolvable | unsupported | timeout | error."""

    planner: str
    status: str
    plan: list[tuple[str, ...]] = field(default_factory=list)
    seconds: float = 0.0
    message: str = ""


def run_up_planner(name: str, task, timeout: float = 120.0, search: str | None = None) -> UPResult:
    """Run UP engine ``name`` (a key of :data:`UP_PLANNERS`) on a :class:`UPTask` (or any
    object with a UP ``problem``); ``search`` replaces Fast Downward's search configuration
    (the grounded encoding, which has no axioms, takes ``astar(lmcut())``)."""
    if name not in UP_PLANNERS:
        raise InputError(f"planner: unknown planner {name!r}; choose from {', '.join(UP_PLANNERS)}")
    import unified_planning.shortcuts as up
    from unified_planning.engines import PlanGenerationResultStatus as S

    from secplan.pddl.up_model import plan_from_up

    engine, params, _ = UP_PLANNERS[name]
    if search is not None and "fast_downward_search_config" in params:
        params = {**params, "fast_downward_search_config": search}
    env = up.get_environment()
    env.credits_stream = None
    if engine == "secplan":
        from secplan.pddl.up_engine import register

        register(env)
    t0 = time.perf_counter()
    try:
        with up.OneshotPlanner(name=engine, params=params or None) as planner:
            if not planner.supports(task.problem.kind):
                return UPResult(name, "unsupported", seconds=time.perf_counter() - t0,
                                message=f"{engine} does not support the model's problem kind")
            res = planner.solve(task.problem, timeout=timeout)
    except Exception as exc:  # noqa: BLE001 - an engine that refuses the problem decides nothing
        msg = " ".join(str(exc).split())[:300]
        status = "unsupported" if "does not support" in msg or "cannot establish" in msg.lower() else "error"
        return UPResult(name, status, seconds=time.perf_counter() - t0, message=msg)
    seconds = time.perf_counter() - t0
    st = res.status
    if st in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY):
        return UPResult(name, "solved", plan_from_up(res.plan), seconds)
    if st == S.UNSOLVABLE_PROVEN:
        return UPResult(name, "unsolvable", seconds=seconds)
    if st == S.TIMEOUT:
        return UPResult(name, "timeout", seconds=seconds)
    if st == S.UNSUPPORTED_PROBLEM:
        return UPResult(name, "unsupported", seconds=seconds, message=str(st))
    if st == S.UNSOLVABLE_INCOMPLETELY:
        return UPResult(name, "timeout", seconds=seconds, message="unsolvable (incompletely)")
    tail = " | ".join(str(m.message) for m in res.log_messages or [])[-300:]
    return UPResult(name, "error", seconds=seconds, message=f"{st.name}: {tail}")
