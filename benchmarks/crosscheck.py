"""Benchmark: native SEC planner vs PDDL planners on a generated suite, by object count.

For every problem of ``secplan.sec.generate.suite(N, SEED, MAX_OBJECTS)`` this measures, in the
same run: the native planner's wall time, expanded states and peak Python memory
(tracemalloc, in a second run so it does not slow the timed one); Fast Downward (A*, blind)
wall time including secplan's PDDL compilation and FD's translator, expanded states and peak
memory; SymK (``sym_bd``) the same on problems up to ``--symk-max-objects`` objects; pyperplan
is reported as unable to read the domain. Writes the ``crosscheck`` section of
docs/benchmarks.md.

    .venv/bin/python benchmarks/crosscheck.py --n 60 --seed 3 --max-objects 12 --jobs 2
    .venv/bin/python benchmarks/crosscheck.py --n 300 --scheduler tcp://head:8786 --results r.jsonl
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def measure(args):
    name, g, symk_max, timeout = args
    from secplan.pddl.compile import compile_problem, domain_pddl, problem_pddl
    from secplan.pddl.planners import run_planner
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    onto = load_ontology()
    kn = load_knowledge(ontology=onto) if g.knowledge else None
    scene = scene_from_dict(g.scene)
    t0 = time.perf_counter()
    res = plan(scene, g.goal, onto, knowledge=kn, max_depth=30, timeout=timeout)
    t_native = time.perf_counter() - t0
    tracemalloc.start()
    plan(scene, g.goal, onto, knowledge=kn, max_depth=30, timeout=timeout)
    peak = tracemalloc.get_traced_memory()[1] // 1024
    tracemalloc.stop()
    row = {"name": name, "n": len(scene.names), "native": {
        "status": res.status, "length": len(res.plan) if res.solved else None,
        "seconds": t_native, "expanded": res.expanded, "peak_kb": peak}}
    t0 = time.perf_counter()
    prob = compile_problem(scene, g.goal, onto, kn)
    with tempfile.TemporaryDirectory() as tmp:
        d, p = Path(tmp) / "d.pddl", Path(tmp) / "p.pddl"
        d.write_text(domain_pddl(prob.domain))
        p.write_text(problem_pddl(prob))
        t_compile = time.perf_counter() - t0
        for planner in ("fast-downward-opt", "symk-opt", "pyperplan"):
            if planner == "symk-opt" and row["n"] > symk_max:
                continue
            r = run_planner(planner, d, p, timeout=timeout)
            row[planner] = {"status": r.status, "length": r.length, "seconds": r.seconds + t_compile,
                            "expanded": r.expanded, "peak_kb": r.peak_kb}
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--max-objects", type=int, default=12)
    ap.add_argument("--symk-max-objects", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: 3 problems of at most 4 objects, 30 s timeout; nothing written")
    ap.add_argument("--scheduler", default="local",
                    help="where problems run: local (a Dask cluster of --jobs processes), "
                    "tcp://HOST:8786, or none (docs/scale-out.md)")
    ap.add_argument("--results", metavar="FILE.jsonl", help="stream the rows to FILE as they finish")
    a = ap.parse_args()
    if a.quick:
        a.n, a.max_objects, a.symk_max_objects, a.timeout = 3, 4, 3, 30.0
        a.scheduler = "none"  # the smoke run checks the script, not a cluster start-up
    from secplan.scaleout import WorkItem, run_batch
    from secplan.sec.generate import suite

    problems = suite(a.n, a.seed, a.max_objects)
    tasks = [WorkItem(name, measure, ((name, g, a.symk_max_objects, a.timeout),))
             for name, g in problems]
    order = {name: k for k, (name, _) in enumerate(problems)}
    recs = list(run_batch(tasks, scheduler=a.scheduler, jobs=a.jobs, results=a.results,
                          total=len(tasks), label="benchmark", dashboard=False))
    bad = [r for r in recs if r["status"] != "ok"]
    if bad:
        print(f"{len(bad)} problems failed: {bad[0]['task']}: {bad[0]['error']}", file=sys.stderr)
        return 1
    rows = sorted(recs, key=lambda r: order[r["task"]])
    md = report(rows, a)
    print(md)
    if a.quick:
        return 0
    from _report import machine_line, write_section

    write_section("crosscheck", f"## crosscheck\n\n{machine_line()}\n\n{md}")
    return 0


def _med(xs):
    return statistics.median(xs) if xs else float("nan")


def report(rows, a) -> str:
    lines = [f"`python benchmarks/crosscheck.py --n {a.n} --seed {a.seed} --max-objects {a.max_objects} "
             f"--symk-max-objects {a.symk_max_objects} --timeout {a.timeout:g} --jobs {a.jobs}`", "",
             "Times are wall seconds per problem (PDDL planners: secplan's compilation + the "
             "planner's translator + search); ratios are PDDL/native per problem, median over the "
             "group. `native<=FD` is the share of problems where the native total time is at most "
             "Fast Downward's.", "",
             "| objects | problems | native s (median) | FD-opt s (median) | FD/native | native<=FD | "
             "native expanded | FD expanded | native peak KiB | FD peak KiB | equal length | FD timeouts |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    groups: dict[int, list] = {}
    for r in rows:
        groups.setdefault(r["n"], []).append(r)
    tot_le = tot = 0
    for n in sorted(groups):
        rs = groups[n]
        fd = [r for r in rs if r["fast-downward-opt"]["status"] in ("solved", "unsolvable")]
        ratio = [r["fast-downward-opt"]["seconds"] / max(r["native"]["seconds"], 1e-6) for r in fd]
        le = sum(r["native"]["seconds"] <= r["fast-downward-opt"]["seconds"] for r in rs)
        tot_le += le
        tot += len(rs)
        eq = sum(r["native"]["length"] == r["fast-downward-opt"]["length"] for r in fd)
        lines.append(
            f"| {n} | {len(rs)} | {_med([r['native']['seconds'] for r in rs]):.3f} | "
            f"{_med([r['fast-downward-opt']['seconds'] for r in rs]):.2f} | {_med(ratio):.0f}x | "
            f"{le}/{len(rs)} | {_med([r['native']['expanded'] for r in rs]):.0f} | "
            f"{_med([r['fast-downward-opt']['expanded'] or 0 for r in fd]):.0f} | "
            f"{_med([r['native']['peak_kb'] for r in rs]):.0f} | "
            f"{_med([r['fast-downward-opt']['peak_kb'] or 0 for r in fd]):.0f} | {eq}/{len(fd)} | "
            f"{len(rs) - len(fd)} |")
    lines += ["", f"Native total time at most Fast Downward's on {tot_le}/{tot} problems.", ""]
    sk = [r for r in rows if "symk-opt" in r]
    if sk:
        ok = [r for r in sk if r["symk-opt"]["status"] in ("solved", "unsolvable")]
        eq = sum(r["symk-opt"]["length"] == r["native"]["length"] for r in ok)
        ratio = [r["symk-opt"]["seconds"] / max(r["native"]["seconds"], 1e-6) for r in ok]
        lines.append(f"SymK (`sym_bd`), problems up to {a.symk_max_objects} objects: {len(ok)}/{len(sk)} "
                     f"finished within {a.timeout:g} s, equal length on {eq}/{len(ok)}, median "
                     f"SymK/native time {_med(ratio):.0f}x, median SymK peak "
                     f"{_med([r['symk-opt']['peak_kb'] or 0 for r in ok]):.0f} KiB.")
    lines.append("pyperplan: " + (rows[0]["pyperplan"]["status"] if rows else "-") +
                 " (it reads STRIPS only; the domain needs derived predicates and conditional effects).")
    return "\n".join(lines)


if __name__ == "__main__":
    raise SystemExit(main())
