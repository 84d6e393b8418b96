"""The cross-check as a batch of tasks on the scale-out layer (:mod:`secplan.scaleout`).

One task is one problem: :func:`check_task` runs :func:`secplan.pddl.crosscheck.check_case`
(or, with no PDDL planner, :func:`check_native`) where the scheduler puts it and returns the
:class:`~secplan.pddl.crosscheck.CaseResult` as a dict - one line of the results file.

A suite's problems travel as :class:`CaseRef` (a file name, not the scene): the worker reads
the scene, so the driver never holds a whole suite's scenes, and a problem that cannot be
read is that problem's error record, not the end of the run. :func:`crosscheck` and
:func:`iter_crosscheck` are the entry points for a list of problems (:mod:`.crosscheck`
checks one and knows nothing of batches, so the two modules import one way only).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from secplan.errors import InputError
from secplan.pddl.crosscheck import Case, CaseResult
from secplan.scaleout import WorkItem, read_results, run_batch


@dataclass(frozen=True)
class CaseRef:
    """A problem of a suite on disk: the worker loads the scene file."""

    name: str
    path: str
    goal: str
    knowledge: bool = False

    def load(self) -> Case:
        from secplan.sec import yamlio

        data = yamlio.load_file(self.path)
        if not isinstance(data, dict):
            raise InputError("a scene file must be a mapping", where=self.path)
        return Case(self.name, data, self.goal, self.knowledge)


@functools.lru_cache(maxsize=8)
def _ontology(overlays: tuple[str, ...], knowledge_file: str | None):
    """The ontology and knowledge rules, loaded once per worker process (loading takes a
    quarter of a second, longer than planning most suite problems)."""
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology

    onto = load_ontology(list(overlays))
    return onto, load_knowledge(knowledge_file, ontology=onto)


def check_native(case: Case, *, overlays: Sequence[str] = (), knowledge_file: str | None = None,
                 timeout: float = 120.0, max_depth: int = 30, **_: Any) -> CaseResult:
    """``--planners none``: the native planner only, its plan replayed step by step in the
    native simulator (:func:`secplan.pddl.validate.simulate_plan`, the check every PDDL plan
    gets). A plan the simulator refuses is a disagreement; a search limit is undecided."""
    from secplan.pddl.compile import compile_problem
    from secplan.pddl.crosscheck import _plan_to_pddl, native_result
    from secplan.pddl.validate import simulate_plan

    onto, rules = _ontology(tuple(overlays), knowledge_file)
    kn = rules if case.knowledge else None
    scene, res, out = native_result(case, onto, kn, max_depth=max_depth, timeout=timeout)
    out.seconds["native"] = out.native["seconds"]
    if res.solved:
        t0 = time.perf_counter()
        steps = _plan_to_pddl(res, compile_problem(scene, case.goal, onto, kn), scene.state)
        v = simulate_plan(scene, case.goal, onto, steps, kn)
        out.seconds["replay"] = time.perf_counter() - t0
        out.native["native_check"] = v.message()
        out.native_on_pddl = "replayed" if v.valid else "invalid"
        if not v.valid:
            out.problems.append(f"the native plan fails in the native simulator: {v.message()}")
            out.verdict = "disagree"
    elif res.status == "limit":
        out.verdict = "undecided"
    return out


def check_task(case: Case | CaseRef, planners: tuple[str, ...], kw: dict) -> dict:
    """One problem, on a worker: the cross-check's result as a dict (a results-file line)."""
    from secplan.pddl.crosscheck import check_case

    if isinstance(case, CaseRef):
        case = case.load()
    r = check_case(case, planners, **kw) if planners else check_native(case, **kw)
    return asdict(r)


_FIELDS = tuple(f.name for f in fields(CaseResult))


def to_result(rec: dict) -> CaseResult:
    """A results-file record as a :class:`CaseResult`; an error record (the task raised, or
    killed every worker that ran it) has verdict ``error`` and the reason as its problem."""
    if rec.get("status") == "error":
        return CaseResult(rec.get("name", rec["task"]), rec.get("objects", 0), rec.get("goal", ""),
                          bool(rec.get("knowledge")),
                          {"status": "error", "length": None, "seconds": 0.0, "plan": []},
                          verdict="error", problems=[str(rec.get("error", "unknown error"))])
    return CaseResult(**{k: rec[k] for k in _FIELDS if k in rec})


def outcome(rec: dict) -> str:
    """Progress-bar class of a record: done (agree), failed (disagree, error), undecided."""
    if rec.get("status") == "error" or rec.get("verdict") == "disagree":
        return "failed"
    return "undecided" if rec.get("verdict") == "undecided" else "done"


def task_keys(cases: Sequence[Case | CaseRef]) -> list[str]:
    """Results-file keys: the problem names, ``#2``, ``#3``... added to repeated names."""
    seen: dict[str, int] = {}
    keys = []
    for c in cases:
        seen[c.name] = seen.get(c.name, 0) + 1
        keys.append(c.name if seen[c.name] == 1 else f"{c.name}#{seen[c.name]}")
    return keys


def iter_cases(cases: Sequence[Case | CaseRef], planners: Sequence[str], *,
               scheduler: str = "none", jobs: int | None = None, results: str | None = None,
               resume: str | None = None, bar: bool = False, processes: bool = True,
               dashboard: bool = True, progress: Callable[[CaseResult], None] | None = None,
               **kw: Any) -> Iterator[tuple[int, CaseResult]]:
    """Cross-check ``cases`` on ``scheduler``: ``(index in cases, result)`` as each finishes.

    With ``resume``, problems whose record in that file is ``ok`` are taken from it, not run
    again (the file must come from the same planners), and come first. Nothing here keeps
    the results: a caller that keeps only a summary (the CLI, :class:`~secplan.pddl.report.Summary`)
    holds no per-problem result however big the suite.
    """
    planners = tuple(planners)
    keys = task_keys(cases)
    old: dict[str, dict] = {}
    if resume is not None:
        old = read_results(resume, where="--resume")
        for key, rec in old.items():
            if rec["status"] == "ok" and tuple(rec.get("planners", {})) != planners:
                raise InputError(f"--resume: {resume} was run with planners "
                                 f"{','.join(rec.get('planners', {})) or 'none'}, not "
                                 f"{','.join(planners) or 'none'} (problem {key})")
    done = {k for k, r in old.items() if r["status"] == "ok"}
    todo = sum(k not in done for k in keys)
    from secplan.scaleout import fit

    scheduler, jobs = fit(scheduler, jobs, todo)
    tasks = (WorkItem(k, check_task, (c, planners, kw),
                  {"index": i, "name": c.name, "goal": c.goal, "knowledge": c.knowledge})
             for i, (k, c) in enumerate(zip(keys, cases)))
    for i, k in enumerate(keys):
        if k in done:
            yield i, to_result(old[k])
    del old  # the resumed records are out; only new ones are read from here on
    for rec in run_batch(tasks, scheduler=scheduler, jobs=jobs, results=results, resume=resume,
                         outcome=outcome, total=len(cases), label="cross-checking",
                         progress=bar, processes=processes, dashboard=dashboard):
        r = to_result(rec)
        if progress is not None:
            progress(r)
        yield rec["index"], r  # every record carries its task's index (WorkItem meta)


def crosscheck(cases: Sequence[Case], planners: Sequence[str], *, jobs: int = 1,
               progress: Callable[[CaseResult], None] | None = None,
               scheduler: str | None = None, **kw: Any) -> list[CaseResult]:
    """Check every case; results in the order of ``cases``.

    Where the problems run is the scale-out layer's business (:mod:`secplan.scaleout`):
    ``scheduler`` ``none`` (in this process), ``local`` (a Dask cluster of ``jobs`` processes)
    or a Dask scheduler's address; by default ``none`` for ``jobs == 1`` and ``local``
    otherwise. The other keywords (``results``, ``resume``, ``bar``, planner options) go
    through to :func:`iter_cases`.
    """
    out: list[CaseResult | None] = [None] * len(cases)
    for i, r in iter_crosscheck(cases, planners, jobs=jobs, progress=progress,
                                scheduler=scheduler, **kw):
        out[i] = r
    return out  # type: ignore[return-value] - every index is filled


def iter_crosscheck(cases: Sequence[Case], planners: Sequence[str], *, jobs: int = 1,
                    progress: Callable[[CaseResult], None] | None = None,
                    scheduler: str | None = None, **kw: Any) -> Iterator[tuple[int, CaseResult]]:
    """:func:`crosscheck` one problem at a time: ``(index in cases, result)`` as each
    finishes, for callers that keep a summary instead of every result (a suite of 100,000
    problems)."""
    if jobs is not None and jobs < 1:
        raise InputError(f"jobs: expected a positive number, got {jobs}")
    if scheduler is None:
        scheduler = "none" if jobs == 1 else "local"
    return iter_cases(cases, planners, scheduler=scheduler, jobs=jobs, progress=progress, **kw)


# --- writing a suite: streaming, the scene files optionally on workers -------------------

#: problems per scene-writing task (a task per file would cost more in scheduling than in work)
SCENES_PER_TASK = 250


def _dump(data) -> str:
    import yaml

    return yaml.safe_dump(data, sort_keys=False)


def write_scenes(folder: str, items: list[tuple[str, dict]]) -> dict:
    """A work item's function: write one scene file per ``(name, scene with goal)`` into
    ``folder`` (atomic writes; on a cluster ``folder`` must be on a file system the workers
    share)."""
    from secplan.atomic import write_text

    for name, scene in items:
        write_text(Path(folder) / f"{name}.yaml", _dump(scene))
    return {"files": len(items)}


def write_suite_streaming(n: int, seed: int, folder: str | Path, *, max_objects: int,
                          families=None, objects=None, scheduler: str = "none",
                          jobs: int | None = None, advance: Callable[[int], None] | None = None,
                          processes: bool = True, dashboard: bool = True) -> int:
    """Write the suite :func:`secplan.sec.generate.iter_suite` draws - one scene file per
    problem plus the manifest ``suite.yaml`` - holding one problem (in-process) or a window of
    scene chunks (on Dask) in memory.

    The problems are drawn here, in order (one random stream: the suite is its seed); the
    scene files are written in-process or by tasks of :data:`SCENES_PER_TASK` problems; the
    manifest ``suite.yaml`` is streamed into a temporary file that replaces the old one
    only when every scene file is written. ``advance(k)`` is called as ``k`` more problems
    are written. Returns the number of problems.
    """
    import yaml

    from secplan.atomic import atomic_open
    from secplan.sec.generate import iter_suite

    problems = iter_suite(n, seed, max_objects, families=families, objects=objects)
    head: dict[str, Any] = {"seed": seed}
    if families is not None:
        head["families"] = list(families)
    if objects is not None:
        head["objects"] = list(objects)
    folder = str(folder)
    count = 0
    with atomic_open(Path(folder) / "suite.yaml", "w", encoding="utf-8") as manifest:
        manifest.write(yaml.safe_dump(head, sort_keys=False) + "problems:\n")

        def scenes() -> Iterator[tuple[str, dict]]:
            nonlocal count
            for name, g in problems:
                scene = dict(g.scene)
                scene["goal"] = g.goal
                entry = {"scene": f"{name}.yaml", "goal": g.goal, "knowledge": g.knowledge}
                manifest.write(yaml.safe_dump([entry], sort_keys=False))
                count += 1
                yield name, scene

        if scheduler == "none":
            for name, scene in scenes():
                write_scenes(folder, [(name, scene)])
                if advance is not None:
                    advance(1)
        else:
            def chunks() -> Iterator[WorkItem]:
                batch: list = []
                for item in scenes():
                    batch.append(item)
                    if len(batch) == SCENES_PER_TASK:
                        yield WorkItem(batch[0][0], write_scenes, (folder, batch))
                        batch = []
                if batch:
                    yield WorkItem(batch[0][0], write_scenes, (folder, batch))

            for rec in run_batch(chunks(), scheduler=scheduler, jobs=jobs, progress=False,
                                 processes=processes, dashboard=dashboard):
                if rec["status"] != "ok":
                    raise InputError(f"-o: writing scenes from {rec['task']} failed: "
                                     f"{rec.get('error')}")
                if advance is not None:
                    advance(rec["files"])
    return count
