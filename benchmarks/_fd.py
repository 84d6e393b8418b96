"""Fast Downward as a benchmark peer: one run of its driver on PDDL files, with a wall timeout.

The driver is the one ``up-fast-downward`` bundles (``up_fast_downward/downward/
fast-downward.py``, the ``[pddl]`` extra); the run goes through the same process-group
runner as secplan's PDDL plugin (``secplan.pddl.planners``), so a timeout kills the
translator and the search, not just the driver.

>>> parse_output("[t=0.1s] Plan length: 12 step(s).\\n[t=0.1s] Expanded 17 state(s).\\n"
...              "[t=0.1s] Search time: 0.002587s\\n[t=0.1s] Total time: 0.006833s\\n")
{'length': 12, 'expanded': 17, 'search_s': 0.002587, 'total_s': 0.006833, 'peak_kb': None}
"""

from __future__ import annotations

import re
import sys
import tempfile
import time
from pathlib import Path

LMCUT = "astar(lmcut())"


SYMK_BD = "sym_bd()"  # SymK's symbolic bidirectional search (optimal), for optima only
DRIVERS = {"fast-downward": ("up_fast_downward", "downward"), "symk": ("up_symk", "symk")}


def driver(planner: str = "fast-downward") -> Path | None:
    """The bundled driver script of ``planner`` (``fast-downward`` from up-fast-downward,
    ``symk`` from up-symk), or ``None`` without the ``[pddl]`` extra."""
    import importlib

    package, folder = DRIVERS[planner]
    try:
        mod = importlib.import_module(package)
    except ImportError:
        return None
    path = Path(mod.__file__).parent / folder / "fast-downward.py"
    return path if path.exists() else None


def _last(pattern: str, text: str, cast=float):
    found = re.findall(pattern, text)
    return cast(found[-1]) if found else None


def parse_output(text: str) -> dict:
    """What the search log says: plan length, expanded states (the last count: the whole
    search), search and total time of the search component (s), peak memory (KB)."""
    return {"length": _last(r"Plan length: (\d+) step", text, int),
            "expanded": _last(r"Expanded (\d+) state", text, int),
            "search_s": _last(r"Search time: ([\d.]+)s", text),
            "total_s": _last(r"Total time: ([\d.]+)s", text),
            "peak_kb": _last(r"Peak memory: (\d+) KB", text, int)}


def run(domain: str | Path, problem: str | Path, *, search: str = LMCUT,
        timeout: float = 120.0, memory: str = "4G", planner: str = "fast-downward") -> dict:
    """Run Fast Downward on ``domain`` / ``problem`` with ``--search search``.

    Returns ``status`` (``solved``, ``unsolvable``, ``timeout``, ``memory``, ``error`` or
    ``missing`` without the extra), ``wall_s`` (the whole driver run: translation,
    preprocessing and search, process start included), and on a plan ``plan`` (the steps as
    tuples) with the figures of :func:`parse_output`."""
    from secplan.pddl.planners import _run_group, parse_plan_text

    drv = driver(planner)
    if drv is None:
        return {"status": "missing", "wall_s": None, "message": f"{planner} is not installed"}
    with tempfile.TemporaryDirectory(prefix="secplan-fd-") as tmp:
        plan_file = Path(tmp) / "plan"
        cmd = [sys.executable, str(drv), "--plan-file", str(plan_file),
               "--overall-memory-limit", memory,
               str(Path(domain).resolve()), str(Path(problem).resolve()), "--search", search]
        t0 = time.perf_counter()
        code, out = _run_group(cmd, tmp, timeout)
        wall = time.perf_counter() - t0
        if code is None:
            return {"status": "timeout", "wall_s": wall}
        res = {"status": "error", "wall_s": wall, **parse_output(out)}
        if plan_file.exists():
            res["status"] = "solved"
            res["plan"] = parse_plan_text(plan_file.read_text(), str(plan_file))
            res["length"] = len(res["plan"])
        elif code in (11, 12) or "Search stopped without finding a solution" in out:
            res["status"] = "unsolvable"
        elif code in (22, 24, 102):  # the driver's out-of-memory exit codes
            res["status"] = "memory"
        else:
            tail = [ln for ln in out.splitlines() if ln.strip()][-2:]
            res["message"] = f"exit code {code}: " + " | ".join(tail)
        return res
