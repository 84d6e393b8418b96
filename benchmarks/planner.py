"""Planner benchmark: thesis scenarios and generated scenes of 4-16 objects.

Prints tables and writes the ``planner`` section of docs/benchmarks.md:

* the four thesis scenarios: planning time (median of repeats) against the 20 ms target;
* generated problems (``secplan.sec.generate``: towers, clutter, blocked containers, boards)
  grouped by object count: time to a first plan (greedy best-first) and to the optimal plan
  (A*), expanded states, generation rate, peak memory (tracemalloc, separate run), and the
  optimal A* against breadth-first search on the same problems as a ratio;
* raw successor generation rate (states generated per second) of breadth-first search;
* a 12-object scene needing 6 actions, solved optimally (target < 1 s).

Usage: ``python benchmarks/planner.py [--seeds N] [--quick]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _report import machine_line, write_section
from secplan.sec.generate import generate_problem
from secplan.sec.knowledge import load_knowledge
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene, scene_from_dict

SCENARIOS = [("push_apple_to_pedestal", False), ("board_onto_plate", False),
             ("pour_into_bowl", False), ("cut_cucumber", False), ("cut_cucumber", True)]
FAMILIES = ("tower", "clutter", "container", "board")


def timed(fn, repeats: int = 5) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=4, help="problems per family and size")
    ap.add_argument("--quick", action="store_true", help="fewer sizes, for a smoke run")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args()
    onto = load_ontology()
    rules = load_knowledge(ontology=onto)
    md: list[str] = ["## Planner (`benchmarks/planner.py`)", "", f"Machine: {machine_line()}.",
                     f"Command: `python benchmarks/planner.py --seeds {args.seeds}"
                     f"{' --quick' if args.quick else ''}`.", ""]

    # -- thesis scenarios --------------------------------------------------------------------
    md += ["### Thesis scenarios (target: < 20 ms each)", "",
           "| scenario | plan length | A* ms (median of 20) | BFS ms | expanded A* / BFS |",
           "|---|---|---|---|---|"]
    print("thesis scenarios")
    for name, kn in SCENARIOS:
        s = load_scene(ROOT / "examples" / f"{name}.yaml")
        k = rules if kn else None
        ta, ra = timed(lambda: plan(s, s.goal, onto, knowledge=k), 20)
        tb, rb = timed(lambda: plan(s, s.goal, onto, knowledge=k, search="bfs"), 20)
        assert [x.label() for x in ra.plan] == [x.label() for x in rb.plan]
        label = name + (" + knowledge" if kn else "")
        print(f"  {label:<32} {len(ra.plan)} actions  A* {ta * 1e3:7.2f} ms  BFS {tb * 1e3:7.2f} ms")
        md.append(f"| {label} | {len(ra.plan)} | {ta * 1e3:.2f} | {tb * 1e3:.2f} | "
                  f"{ra.expanded} / {rb.expanded} |")

    # -- generated problems ------------------------------------------------------------------
    sizes = [4, 6, 8, 10, 12] if args.quick else list(range(4, 17, 2))
    md += ["", "### Generated problems by object count", "",
           f"{args.seeds} problems per family ({', '.join(FAMILIES)}) and size; limits: depth 10, "
           "60 s. Times are medians over the solved problems; *first* = greedy best-first, "
           "*optimal* = A*; BFS runs the same problems with a 20 s budget and the ratio is "
           "BFS time / A* time over the problems both solved.", "",
           "| objects | problems | solved | plan length (max) | first ms | optimal ms | "
           "expanded (median) | generated/s (A*) | peak MiB (max) | BFS / A* time |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    print("generated problems")
    try:
        from rich.progress import Progress
    except ImportError:  # pragma: no cover
        Progress = None
    total = len(sizes) * len(FAMILIES) * args.seeds
    bar = Progress(transient=True) if Progress else None
    if bar:
        bar.start()
        tid = bar.add_task("planning", total=total)
    for n in sizes:
        firsts, opts, exp, rates, mems, ratios, lengths = [], [], [], [], [], [], []
        count = solved = 0
        for fam in FAMILIES:
            for seed in range(args.seeds):
                if bar:
                    bar.advance(tid)
                try:
                    g = generate_problem(1000 * n + seed, n, fam)
                except ValueError:
                    continue
                s = scene_from_dict(g.scene)
                k = rules if g.knowledge else None
                count += 1
                t = time.perf_counter()
                rf = plan(s, g.goal, onto, knowledge=k, search="greedy", timeout=60)
                tf = time.perf_counter() - t
                t = time.perf_counter()
                ro = plan(s, g.goal, onto, knowledge=k, timeout=60)
                to = time.perf_counter() - t
                if not ro.solved:
                    continue
                solved += 1
                lengths.append(len(ro.plan))
                if rf.solved:
                    firsts.append(tf)
                opts.append(to)
                exp.append(ro.expanded)
                rates.append(ro.generated / to if to > 0 else 0.0)
                tracemalloc.start()
                plan(s, g.goal, onto, knowledge=k, timeout=60)
                mems.append(tracemalloc.get_traced_memory()[1] / 2**20)
                tracemalloc.stop()
                t = time.perf_counter()
                rb = plan(s, g.goal, onto, knowledge=k, search="bfs", timeout=20)
                tb = time.perf_counter() - t
                if rb.solved:
                    assert [x.label() for x in rb.plan] == [x.label() for x in ro.plan], g
                    ratios.append(tb / to)
        med = lambda xs: statistics.median(xs) if xs else float("nan")
        row = (f"| {n} | {count} | {solved} | {max(lengths) if lengths else '-'} | "
               f"{med(firsts) * 1e3:.1f} | {med(opts) * 1e3:.1f} | {med(exp):.0f} | "
               f"{med(rates):,.0f} | {max(mems) if mems else float('nan'):.1f} | "
               f"{med(ratios):.1f}x ({len(ratios)} solved by BFS) |")
        md.append(row)
        if bar:
            bar.console.print(row)
        else:
            print(row)
    if bar:
        bar.stop()

    # -- raw generation rate -----------------------------------------------------------------
    md += ["", "### Successor generation rate (target: >= 50,000 states generated per second)", "",
           "Breadth-first search, 3,000 expansions, on towers with clutter:", "",
           "| objects | generated | seconds | generated/s |", "|---|---|---|---|"]
    print("generation rate")
    for height, clutter in [(3, 3), (5, 4), (6, 7)]:
        s = scene_from_dict(board_tower(height, clutter))
        t = time.perf_counter()
        r = plan(s, "put_on_top(board, plate)", onto, search="bfs", max_nodes=3000, timeout=120)
        dt = time.perf_counter() - t
        print(f"  {len(s.names)} objects: {r.generated} generated in {dt:.2f} s = {r.generated / dt:,.0f}/s")
        md.append(f"| {len(s.names)} | {r.generated} | {dt:.2f} | {r.generated / dt:,.0f} |")

    # -- the 12-object, 6-action scene ------------------------------------------------------
    s = scene_from_dict(board_tower(5, 4))
    t_opt, r = timed(lambda: plan(s, "put_on_top(board, plate)", onto), 5)
    md += ["", "### 12 objects, 6 actions (target: optimal in < 1 s)", "",
           "A tower of 5 blocks on a board, 4 cups around, goal `put_on_top(board, plate)`:", "",
           f"- A*: {len(r.plan)} actions in {t_opt * 1e3:.1f} ms (median of 5), "
           f"{r.expanded} expanded, {r.generated} generated."]
    t = time.perf_counter()
    rb = plan(s, "put_on_top(board, plate)", onto, search="bfs", timeout=60)
    tb = time.perf_counter() - t
    md.append(f"- BFS: status {rb.status}{' (' + rb.limit + ')' if rb.limit else ''} after "
              f"{tb:.1f} s, {rb.expanded} expanded.")
    print(f"12 objects / {len(r.plan)} actions: A* {t_opt * 1e3:.1f} ms; BFS {rb.status} {tb:.1f} s")
    text = "\n".join(md) + "\n"
    print()
    print(text)
    if not args.no_write:
        write_section("planner", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
