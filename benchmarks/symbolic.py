"""The symbolic layer (docs/symbolic.md) against the merged planner, and its planners.

(a) On the knowledge problems of the cross-check suite (``secplan suite generate``: every
    problem generated for the knowledge rules - board, no-board and some container ones),
    planning time of the merged layer (rules folded into the SEC search) against the symbolic
    layer (symbolic plan + SEC plan of its targets), with the native symbolic search and with
    Fast Downward through unified-planning; plan lengths compared. Issue target: symbolic +
    SEC < 2x merged.
(b) The symbolic tasks of the same problems solved by the native breadth-first search and by
    pyperplan through unified-planning, in the same run, best of 3 (quick: 1) (both start from the same
    :class:`~secplan.pddl.symbolic.SymbolicTask`; pyperplan's time includes building the UP
    problem). Issue target: native >= 10x faster.

Usage: ``python benchmarks/symbolic.py [--quick] [--n N] [--seed S] [--no-write]``; writes the
"symbolic" section of docs/benchmarks.md and docs/results/symbolic.json.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))


def problems(n: int, seed: int):
    """The knowledge problems of ``suite(n, seed)``: ``(name, scene, goal)``."""
    from secplan.sec.generate import suite
    from secplan.sec.scene import scene_from_dict

    out = []
    for name, g in suite(n, seed):
        if g.knowledge:
            out.append((name, scene_from_dict(dict(g.scene)), g.goal))
    return out


def timed(fn):
    t0 = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - t0


def best_of(k: int, fn):
    """The value and the least seconds of ``k`` runs (the one least disturbed by other load)."""
    runs = [timed(fn) for _ in range(k)]
    return runs[0][0], min(t for _v, t in runs)


def run(n: int, seed: int, with_fd: bool, repeats: int) -> list[dict]:
    from secplan.pddl.symbolic import compile_task, plan_symbolic, solve_native, solve_up
    from secplan.sec.goal import resolve_goal
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan

    onto = load_ontology()
    kn = load_knowledge(ontology=onto)
    rows = []
    for name, scene, goal_text in problems(n, seed):
        goal = resolve_goal(scene, goal_text, onto)
        merged, t_merged = timed(lambda: plan(scene, goal, onto, knowledge=kn, timeout=60))
        sym, t_sym = timed(lambda: plan_symbolic(scene, goal, onto, knowledge=kn,
                                                 planner="native", timeout=60))
        row = {"problem": name, "objects": len(scene.names), "goal": goal_text,
               "merged": {"status": str(merged.status), "length": len(merged.plan),
                          "seconds": t_merged},
               "symbolic_native": {"status": "solved" if sym.solved else
                                   (sym.sec.status if sym.sec is not None else sym.symbolic.status),
                                   "length": len(sym.sec.plan) if sym.solved else 0,
                                   "seconds": t_sym, "symbolic_seconds": sym.symbolic.seconds,
                                   "symbolic_plan": sym.symbolic.labels()}}
        if with_fd:
            fd, t_fd = timed(lambda: plan_symbolic(scene, goal, onto, knowledge=kn,
                                                   planner="fast-downward", timeout=60))
            row["symbolic_fd"] = {"status": "solved" if fd.solved else fd.symbolic.status,
                                  "length": len(fd.sec.plan) if fd.solved else 0,
                                  "seconds": t_fd}
        task = compile_task(scene, goal, kn)
        nat, t_nat = best_of(repeats, lambda: solve_native(task))
        pyp, t_pyp = best_of(repeats, lambda: solve_up(task, "pyperplan"))
        row["native_vs_pyperplan"] = {
            "native": {"status": nat.status, "length": len(nat.steps), "seconds": t_nat},
            "pyperplan": {"status": pyp.status, "length": len(pyp.steps), "seconds": t_pyp}}
        rows.append(row)
        print(f"{name:<28} {row['objects']:>3} merged {t_merged * 1000:8.1f} ms "
              f"symbolic {t_sym * 1000:8.1f} ms  native {t_nat * 1000:6.2f} ms "
              f"pyperplan {t_pyp * 1000:7.1f} ms", flush=True)
    return rows


def tables(rows: list[dict], with_fd: bool) -> str:
    by_n: dict[int, list[dict]] = {}
    for r in rows:
        by_n.setdefault(r["objects"], []).append(r)
    head = "| objects | problems | merged median ms | symbolic (native) + SEC median ms | ratio |"
    sep = "|---:|---:|---:|---:|---:|"
    if with_fd:
        head += " symbolic (FD) + SEC median ms |"
        sep += "---:|"
    lines = [head, sep]
    for n in sorted(by_n):
        rs = by_n[n]
        m = statistics.median(r["merged"]["seconds"] for r in rs) * 1000
        s = statistics.median(r["symbolic_native"]["seconds"] for r in rs) * 1000
        line = f"| {n} | {len(rs)} | {m:.1f} | {s:.1f} | {s / m:.2f} |"
        if with_fd:
            line += f" {statistics.median(r['symbolic_fd']['seconds'] for r in rs) * 1000:.1f} |"
        lines.append(line)
    tm = sum(r["merged"]["seconds"] for r in rows)
    ts = sum(r["symbolic_native"]["seconds"] for r in rows)
    line = f"| all | {len(rows)} | total {tm * 1000:.0f} | total {ts * 1000:.0f} | {ts / tm:.2f} |"
    if with_fd:
        line += f" total {sum(r['symbolic_fd']['seconds'] for r in rows) * 1000:.0f} |"
    lines.append(line)
    same = sum(r["merged"]["status"] == r["symbolic_native"]["status"]
               and r["merged"]["length"] == r["symbolic_native"]["length"] for r in rows)
    diff = [r for r in rows if not (r["merged"]["status"] == r["symbolic_native"]["status"]
                                    and r["merged"]["length"] == r["symbolic_native"]["length"])]
    lines.append("")
    lines.append(f"Same status and plan length in both layers: {same} of {len(rows)}"
                 + (f"; different: {', '.join(r['problem'] for r in diff)} (docs/semantics.md, "
                    "'Two layers')" if diff else "") + ".")
    if with_fd:
        fd_same = sum(r["symbolic_fd"]["status"] == r["symbolic_native"]["status"]
                      and r["symbolic_fd"]["length"] == r["symbolic_native"]["length"] for r in rows)
        lines.append(f"Symbolic layer with Fast Downward and with the native search: same SEC "
                     f"plan length on {fd_same} of {len(rows)}.")
    lines.append("")
    nat = [r["native_vs_pyperplan"] for r in rows]
    ratios = [p["pyperplan"]["seconds"] / p["native"]["seconds"] for p in nat]
    agree = sum(p["native"]["status"] == p["pyperplan"]["status"] and
                (p["native"]["length"] == p["pyperplan"]["length"] or p["native"]["status"] != "solved")
                for p in nat)
    lines += ["| symbolic tasks | native median ms | pyperplan median ms | ratio (median of "
              "per-task) | ratio min | native total ms | pyperplan total ms |",
              "|---:|---:|---:|---:|---:|---:|---:|",
              f"| {len(nat)} | {statistics.median(p['native']['seconds'] for p in nat) * 1000:.2f} | "
              f"{statistics.median(p['pyperplan']['seconds'] for p in nat) * 1000:.1f} | "
              f"{statistics.median(ratios):.0f}x | {min(ratios):.0f}x | "
              f"{sum(p['native']['seconds'] for p in nat) * 1000:.1f} | "
              f"{sum(p['pyperplan']['seconds'] for p in nat) * 1000:.0f} |",
              "",
              f"Native and pyperplan agree (status, and symbolic plan length where solved) on "
              f"{agree} of {len(nat)} tasks."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="suite of 25, no Fast Downward column")
    ap.add_argument("--n", type=int, default=None, help="suite size (default 300; quick 25)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-write", action="store_true", help="print only")
    a = ap.parse_args(argv)
    n = a.n or (25 if a.quick else 300)
    with_fd = not a.quick
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    repeats = 1 if a.quick else 3
    rows = run(n, a.seed, with_fd, repeats)
    md = tables(rows, with_fd)
    print(md)
    if a.no_write:
        return 0
    from _report import command_line, machine_line, write_section

    from secplan.atomic import write_text

    intro = (f"`{command_line()}` on {machine_line()}. The knowledge problems of "
             f"`suite({n}, seed={a.seed})` (the cross-check suite, docs/generators.md), each "
             "planned once per layer; times are wall-clock of the whole call (symbolic layer: "
             "compile + symbolic plan + SEC plan). In the second table each symbolic task is "
             f"solved {repeats} time(s) by each planner and the least time kept. "
             "Raw: docs/results/symbolic.json.\n\n")
    write_section("symbolic", "## The symbolic layer (benchmarks/symbolic.py)\n\n" + intro + md + "\n")
    write_text(ROOT / "docs" / "results" / "symbolic.json",
               json.dumps({"n": n, "seed": a.seed, "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
