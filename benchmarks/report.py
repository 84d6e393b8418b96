"""Speed of ``secplan report`` on big results files (issue 26, target: a 10,000-problem
results file renders in < 5 s).

Synthetic results files of 1,000, 3,000 and 10,000 problems are written first: records with
every field ``crosscheck --results`` writes (the native planner plus ``fast-downward-opt``
and ``symk-opt``, plans of 2-15 steps spelled out, about 8 % time-outs, 5 % unsolvable
problems, a few disagreements, the problem file and the time limit), drawn from a fixed
seed. Then ``secplan report FILE`` is timed as a fresh process (start-up included, what a
user waits for) three ways - the terminal text, ``--html``, ``--csv`` - ``--runs`` times
each after one warm-up, and the median wall time is reported, with the children's CPU time.

    .venv/bin/python benchmarks/report.py            # 1k/3k/10k, 3 runs; writes the report section
    .venv/bin/python benchmarks/report.py --quick    # 1k only, 1 run, nothing written
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _report import command_line, machine_line, write_results, write_section  # noqa: E402

TARGET_S = 5.0
SIZES = (1000, 3000, 10000)
FAMILIES = ("tower", "clutter", "container", "board", "unsolvable", "tray_towers", "nested")
PLANNERS = ("fast-downward-opt", "symk-opt")
LIMIT = 60.0


def _answer(rng: random.Random, length: int | None, scale: float, cost: int | None) -> dict:
    """One PDDL planner's entry: solved (a plan of ``length``), unsolvable or a time-out."""
    if rng.random() < 0.08:
        return {"status": "timeout", "length": None, "cost": None,
                "seconds": LIMIT + rng.uniform(0.1, 2.0), "expanded": None, "peak_kb": None,
                "plan": [], "message": f"no answer within {LIMIT:g} s"}
    seconds = 10 ** rng.uniform(-1.0, 1.5) * scale
    if length is None:
        return {"status": "unsolvable", "length": None, "cost": None, "seconds": seconds,
                "expanded": rng.randint(10, 10**5), "peak_kb": 40000, "plan": [], "message": ""}
    return {"status": "solved", "length": length, "cost": cost, "seconds": seconds,
            "expanded": rng.randint(length, 10**5), "peak_kb": rng.randint(30000, 90000),
            "plan": [f"put_on_top block{k} table" for k in range(length)], "message": "",
            "native_check": f"valid plan of {length} action(s)"}


def record(rng: random.Random, i: int) -> dict:
    """One synthetic problem's results-file record."""
    family = FAMILIES[i % len(FAMILIES)]
    objects = rng.randint(3, 40)
    name = f"{i:05d}-{family}-{objects}"
    length = None if family == "unsolvable" else rng.randint(2, 15)
    cost = None if length is None else length * 1000 + rng.randint(10, 90) * length
    native = {"status": "solved" if length else "unsolvable", "length": length,
              "seconds": 10 ** rng.uniform(-3, 0.5), "expanded": rng.randint(1, 5000),
              "plan": [f"put_on_top(block{k}, table)" for k in range(length or 0)], "cost": cost}
    planners = {p: _answer(rng, length, 1.0 + j, cost) for j, p in enumerate(PLANNERS)}
    verdict, problems = "agree", []
    if any(a["status"] == "timeout" for a in planners.values()):
        verdict = "undecided"
    if rng.random() < 0.01 and planners["symk-opt"]["status"] == "solved":
        planners["symk-opt"]["cost"] = cost + 1000
        verdict, problems = "disagree", [f"symk-opt optimal cost {cost + 1000} > native plan's cost {cost}"]
    return {"task": name, "index": i, "name": name, "goal": "put_on_top(block0, table)",
            "knowledge": False, "path": f"suite/{name}.yaml", "timeout": LIMIT, "status": "ok",
            "objects": objects, "native": native, "planners": planners,
            "native_on_pddl": "valid" if length else "skipped", "native_on_up": "skipped",
            "up_model": "", "verdict": verdict, "problems": problems,
            "seconds": {"compile": 0.01, "native": native["seconds"]}}


def write_results_file(path: Path, n: int, seed: int = 26) -> int:
    """Write ``n`` synthetic records to ``path``; return its size in bytes."""
    rng = random.Random(seed)
    with open(path, "w", encoding="utf-8") as fh:
        for i in range(n):
            fh.write(json.dumps(record(rng, i), separators=(",", ":")) + "\n")
    return path.stat().st_size


def secplan_command() -> list[str]:
    script = Path(sys.executable).parent / "secplan"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "secplan"]


def timed(argv: list[str]) -> tuple[float, float]:
    """Wall and CPU (user + system of the child) seconds of one run; it must exit 0."""
    before = os.times()
    t0 = time.perf_counter()
    done = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    after = os.times()
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} failed: {done.stderr.strip()}")
    return wall, (after.children_user - before.children_user) + (after.children_system - before.children_system)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="1,000 problems, one run, nothing written")
    ap.add_argument("--runs", type=int, default=3, help="timed runs per command (default 3)")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args()
    sizes = SIZES[:1] if args.quick else SIZES
    runs = 1 if args.quick else args.runs
    sp = secplan_command()
    rows = []
    load = os.getloadavg()[0]
    print(f"{'problems':>8} {'MB':>6} {'form':<6} {'median s':>8} {'max s':>7} {'CPU s':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            results = Path(tmp) / f"r{n}.jsonl"
            size = write_results_file(results, n)
            forms = {"text": [], "--html": ["--html", str(Path(tmp) / f"r{n}.html")],
                     "--csv": ["--csv", str(Path(tmp) / f"csv{n}")]}
            for form, extra in forms.items():
                argv = [*sp, "report", str(results), *extra, "--force"]
                timed(argv)  # warm-up: bytecode, file cache
                walls, cpus = zip(*(timed(argv) for _ in range(runs)))
                rows.append({"problems": n, "bytes": size, "form": form, "runs": runs,
                             "median_s": statistics.median(walls), "max_s": max(walls),
                             "cpu_median_s": statistics.median(cpus), "times_s": list(walls)})
                r = rows[-1]
                print(f"{n:>8} {size / 1e6:>6.1f} {form:<6} {r['median_s']:>8.2f} "
                      f"{r['max_s']:>7.2f} {r['cpu_median_s']:>7.2f}", flush=True)
            if n == max(sizes):
                html_kb = (Path(tmp) / f"r{n}.html").stat().st_size / 1000
    worst = max(r["median_s"] for r in rows if r["problems"] == max(sizes))
    verdict = (f"slowest median on {max(sizes):,} problems {worst:.2f} s: "
               f"{'met' if worst < TARGET_S else 'not met'} (target < {TARGET_S:g} s)")
    print(verdict)
    if args.quick or args.no_write:
        return 0
    md = ["## Report (`benchmarks/report.py`)", "",
          f"Machine: {machine_line()}; load average {load:.2f} at the start (a shared 2-core "
          "machine: other work was running).",
          f"Command: `{command_line()}`. Raw times: `docs/results/report.json`.", "",
          f"`secplan report` on synthetic results files (3 solvers, plans spelled out, about 8 % "
          f"time-outs; `benchmarks/report.py` `record`), each form run {runs} times as a fresh "
          "process after one warm-up; wall time from process start to exit, CPU the child's "
          f"user + system time. Issue 26's target: {verdict}. The HTML page of "
          f"{max(sizes):,} problems is {html_kb:.0f} kB.", "",
          "| problems | file MB | form | median s | max s | median CPU s |",
          "|---|---|---|---|---|---|"]
    md += [f"| {r['problems']:,} | {r['bytes'] / 1e6:.1f} | {r['form']} | {r['median_s']:.2f} | "
           f"{r['max_s']:.2f} | {r['cpu_median_s']:.2f} |" for r in rows]
    write_section("report", "\n".join(md) + "\n")
    write_results("report", {"rows": rows, "load_average": load, "target_s": TARGET_S})
    print("wrote the report section of docs/benchmarks.md and docs/results/report.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
