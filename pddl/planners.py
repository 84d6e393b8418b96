"""Run PDDL planners on generated files and read their plans (IPC plan-file format).

The planners are the ones the unified-planning integrations ship (``up_fast_downward``,
``up_symk``): their driver scripts are called directly on ``domain.pddl``/``problem.pddl``
because the domain uses derived predicates, which UP 1.3 cannot represent (docs/pddl.md).

* ``fast-downward-opt`` - A* with the blind heuristic: optimal; UP's default ``astar(lmcut())``
  rejects axioms.
* ``fast-downward`` - greedy search with the FF heuristic (satisficing, LAMA-first also
  rejects nothing but is slower to start); plans are validated, lengths not compared.
* ``symk-opt`` - SymK's bidirectional symbolic search ``sym_bd()``: optimal.
* ``pyperplan`` - cannot read the domain (no derived predicates, no conditional effects);
  reported as ``unsupported``.

Translator invariant synthesis is switched off (it took minutes on these domains and only
finds mutexes that blind and symbolic search do not need).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from secplan.errors import InputError

OPTIMAL = {"fast-downward-opt": True, "fast-downward": False, "symk-opt": True, "pyperplan": True}
PLANNERS = tuple(OPTIMAL)
#: the optimal search on the grounded encoding (no axioms): A* with LM-cut, or - where an
#: instance has conditional effects, which this Fast Downward's LM-cut refuses - h^max
GROUNDED_SEARCH = {"fast-downward-opt": ["--search", "astar(lmcut())"]}
GROUNDED_SEARCH_CONDITIONAL = {"fast-downward-opt": ["--search", "astar(hmax())"]}
TRANSLATE = ["--translate-options", "--invariant-generation-max-candidates", "0"]


@dataclass
class PlannerResult:
    """One planner run: status is solved | unsolvable | unsupported | error | timeout."""

    planner: str
    status: str
    plan: list[tuple[str, ...]] = field(default_factory=list)  # (action, arg, ...) lower-case
    seconds: float = 0.0
    expanded: int | None = None
    peak_kb: int | None = None
    message: str = ""

    @property
    def length(self) -> int | None:
        return len(self.plan) if self.status == "solved" else None


def _driver(planner: str) -> Path:
    if planner.startswith("fast-downward"):
        import up_fast_downward

        return Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    import up_symk

    return Path(up_symk.__file__).parent / "symk" / "fast-downward.py"


def _search(planner: str) -> list[str]:
    return {
        "fast-downward-opt": ["--search", "astar(blind())"],
        "fast-downward": ["--search", "lazy_greedy([ff()], preferred=[ff()])"],
        "symk-opt": ["--search", "sym_bd()"],
    }[planner]


def parse_plan_text(text: str, source: str = "<plan>") -> list[tuple[str, ...]]:
    """Steps of an IPC plan file: ``(action arg ...)`` per line, ``;`` starts a comment."""
    steps = []
    for k, line in enumerate(text.splitlines(), 1):
        line = line.split(";", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"\(\s*([^()\s]+)((?:\s+[^()\s]+)*)\s*\)", line)
        if not m:
            raise InputError(f"cannot read step {line!r}; expected '(action arg ...)'",
                             where=f"{source}:{k}")
        steps.append((m.group(1).lower(),) + tuple(a.lower() for a in m.group(2).split()))
    return steps


def run_planner(planner: str, domain_file: str | Path, problem_file: str | Path,
                timeout: float = 300.0, search: list[str] | None = None) -> PlannerResult:
    """Run ``planner`` on the files; wall time includes the planner's own translation.
    ``search`` replaces the planner's search options (the grounded encoding, which has no
    axioms, runs ``astar(lmcut())``: :data:`GROUNDED_SEARCH`)."""
    if planner not in OPTIMAL:
        raise InputError(f"planner: unknown planner {planner!r}; choose from {', '.join(PLANNERS)}")
    if planner == "pyperplan":
        return PlannerResult(planner, "unsupported",
                             message="pyperplan reads STRIPS only: no derived predicates or "
                                     "conditional effects")
    with tempfile.TemporaryDirectory(prefix="secplan-") as tmp:
        plan_file = Path(tmp) / "plan"
        cmd = [sys.executable, str(_driver(planner)), "--plan-file", str(plan_file),
               str(Path(domain_file).resolve()), str(Path(problem_file).resolve()),
               *TRANSLATE, "--search-options", *(search or _search(planner))]
        t0 = time.perf_counter()
        code, out = _run_group(cmd, tmp, timeout)
        if code is None:
            return PlannerResult(planner, "timeout", seconds=time.perf_counter() - t0)
        seconds = time.perf_counter() - t0
        expanded = _last_int(r"Expanded (\d+) state", out)
        peak = _max_int(r"Peak memory: (\d+) KB", out)
        tpeak = _max_int(r"Translator peak memory: (\d+) KB", out)
        if tpeak is not None:
            peak = max(peak or 0, tpeak)
        res = PlannerResult(planner, "error", seconds=seconds, expanded=expanded, peak_kb=peak)
        if plan_file.exists():
            res.status = "solved"
            res.plan = parse_plan_text(plan_file.read_text(), str(plan_file))
        elif code in (11, 12) or "Search stopped without finding a solution" in out \
                or "No solution" in out or "unsolvable" in out.lower():
            res.status = "unsolvable"
        else:
            tail = [ln for ln in out.splitlines() if ln.strip()][-3:]
            res.message = f"exit code {code}: " + " | ".join(tail)
        return res


def _run_group(cmd: list[str], cwd: str, timeout: float) -> tuple[int | None, str]:
    """Run a planner in its own process group; on timeout kill the whole group.

    The driver scripts start the translator and the search as child processes; killing only
    the driver (what ``subprocess.run(timeout=...)`` does) leaves the search running as an
    orphan that keeps a core busy. Returns ``(exit code, stdout + stderr)``, or ``(None, "")``
    on timeout.
    """
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env={**os.environ, "PYTHONHASHSEED": "0"}, start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill_group(proc.pid)
        proc.communicate()
        return None, ""
    except BaseException:  # Ctrl-C or a cancelled worker: leave no planner behind
        _kill_group(proc.pid)
        raise
    return proc.returncode, out


def _kill_group(pid: int) -> None:
    import signal

    try:
        os.killpg(pid, signal.SIGKILL)
    except ProcessLookupError:  # the group has already gone
        pass


def _last_int(pattern: str, text: str) -> int | None:
    found = re.findall(pattern, text)
    return int(found[-1]) if found else None


def _max_int(pattern: str, text: str) -> int | None:
    found = re.findall(pattern, text)
    return max(int(x) for x in found) if found else None
