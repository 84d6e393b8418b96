"""Planner benchmark: the thesis scenarios and kitchen-scale scenes, against Fast Downward.

Prints tables and writes the ``planner`` section of docs/benchmarks.md (and the raw rows to
``docs/results/planner.json``):

1. the four thesis scenarios (target: < 5 ms each), A* against breadth-first search;
2. the tray family of the issue "planner at kitchen scale" (``tray_towers(T, H, C)``: T towers
   of H blocks on a tray, C cups; goal ``put_on_top(tray, plate)``, optimal T*H + 1): optimal
   A* time, expanded nodes per plan step, generation rate, peak memory per stored state, the
   anytime search's first plan and the time it proves optimality, and Fast Downward
   (``fast-downward-opt``) on the same PDDL in the same run, as a time ratio where it decides;
3. cost against plan length at a fixed object count (``board_tower``: a tower on a board,
   clutter around, 30 objects);
4. the generated scale suite (``secplan.sec.generate.SCALE_FAMILIES``, 10-40 objects) by size:
   solved, times, expanded per step, Fast Downward where it decides, and every native plan
   checked on the PDDL side (Fast Downward's trace check, ``secplan.pddl.validate``);
5. successor generation rate at 16 and 30 objects (breadth-first and A*).

Usage: ``python benchmarks/planner.py [--quick] [--seeds N] [--fd-timeout S] [--no-write]``.
``--quick`` runs small sizes only (seconds; CI runs it so the script cannot rot).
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

from _report import command_line, machine_line, write_results, write_section  # noqa: E402
from secplan.sec.generate import SCALE_FAMILIES, board_tower, generate_problem, tray_towers  # noqa: E402
from secplan.sec.knowledge import load_knowledge  # noqa: E402
from secplan.sec.ontology import load_ontology  # noqa: E402
from secplan.sec.planner import plan  # noqa: E402
from secplan.sec.scene import load_scene, scene_from_dict  # noqa: E402

SCENARIOS = [("push_apple_to_pedestal", False), ("board_onto_plate", False),
             ("pour_into_bowl", False), ("cut_cucumber", False), ("cut_cucumber", True)]
TRAY = [(1, 1, 0), (1, 2, 2), (1, 3, 2), (2, 2, 0), (2, 2, 2), (2, 2, 4), (2, 3, 4), (3, 2, 6),
        (3, 3, 8), (4, 3, 12), (5, 4, 15), (6, 4, 18)]  # Fast Downward decides the small ones
TRAY_QUICK = [(1, 2, 2), (3, 3, 8)]
LENGTHS = [4, 8, 12, 16, 20]  # board_tower heights at 30 objects
BINS = [(10, 19), (20, 29), (30, 40)]


def timed(fn, repeats: int = 5) -> tuple[float, object]:
    """Median wall time of ``repeats`` calls and the last result."""
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def peak_mib(fn) -> float:
    """Peak Python heap (tracemalloc) of one call, in MiB."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def fast_downward(scene_dict: dict, goal: str, knowledge: bool, timeout: float) -> dict:
    """The cross-check of one problem (native plan, Fast Downward, the native plan's trace
    check on the PDDL side): :func:`secplan.pddl.crosscheck.check_case`."""
    from secplan.pddl.crosscheck import Case, check_case

    r = check_case(Case("bench", scene_dict, goal, knowledge), ["fast-downward-opt"],
                   timeout=timeout, max_depth=40, trace_timeout=max(timeout, 300.0))
    fd = r.planners["fast-downward-opt"]
    return {"status": fd["status"], "length": fd["length"], "seconds": fd["seconds"],
            "native_on_pddl": r.native_on_pddl, "verdict": r.verdict, "problems": r.problems}


def ratio(fd: dict, native_s: float) -> str:
    if fd["status"] != "solved":
        return f"{fd['status']} (> {fd['seconds']:.0f} s)" if fd["status"] == "timeout" else fd["status"]
    return f"{fd['seconds']:.1f} s = {fd['seconds'] / native_s:,.0f}x"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes only, for a smoke run")
    ap.add_argument("--seeds", type=int, default=2, help="suite problems per family and size bin")
    ap.add_argument("--fd-timeout", type=float, default=None, metavar="S",
                    help="Fast Downward's budget per problem (default 60, quick 3)")
    ap.add_argument("--no-fd", action="store_true", help="skip Fast Downward (no [pddl] extra)")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args()
    fd_timeout = args.fd_timeout or (3.0 if args.quick else 60.0)
    reps = 3 if args.quick else 20
    onto = load_ontology()
    rules = load_knowledge(ontology=onto)
    raw: dict[str, list] = {"scenarios": [], "tray": [], "length": [], "suite": [], "rate": []}
    md = ["## Planner (`benchmarks/planner.py`)", "",
          f"Machine: {machine_line()}.", f"Command: `{command_line()}`. Raw rows: "
          "`docs/results/planner.json`.", ""]

    # -- 1. thesis scenarios -------------------------------------------------------------------
    md += ["### Thesis scenarios (target: < 5 ms each)", "",
           f"| scenario | plan length | A* ms (median of {reps}) | BFS ms | expanded A* / BFS |",
           "|---|---|---|---|---|"]
    print("thesis scenarios")
    for name, kn in SCENARIOS:
        s = load_scene(ROOT / "examples" / f"{name}.yaml")
        k = rules if kn else None
        ta, ra = timed(lambda: plan(s, s.goal, onto, knowledge=k), reps)
        tb, rb = timed(lambda: plan(s, s.goal, onto, knowledge=k, search="bfs"), reps)
        assert [x.label() for x in ra.plan] == [x.label() for x in rb.plan]
        label = name + (" + knowledge" if kn else "")
        print(f"  {label:<32} {len(ra.plan)} actions  A* {ta * 1e3:7.2f} ms  BFS {tb * 1e3:7.2f} ms")
        md.append(f"| {label} | {len(ra.plan)} | {ta * 1e3:.2f} | {tb * 1e3:.2f} | "
                  f"{ra.expanded} / {rb.expanded} |")
        raw["scenarios"].append({"scenario": label, "length": len(ra.plan), "astar_s": ta, "bfs_s": tb})

    # -- 2. the tray family --------------------------------------------------------------------
    md += ["", "### The tray family (issue targets: 20 objects optimal < 1 s, 27 objects < 5 s, "
           "38 objects anytime within 10 % < 5 s and optimal < 60 s; expanded <= 3 x plan length)",
           "", "`tray_towers(T, H, C)`, goal `put_on_top(tray, plate)`. *A\\** is the default "
           "search (optimal); *anytime* is `--search anytime` (first plan, and the time the "
           "plan was proven optimal); memory is the peak Python heap of the A* run (tracemalloc) "
           "over the states it stored. Fast Downward: `fast-downward-opt` (A*, blind) on the "
           f"exported PDDL, {fd_timeout:g} s budget, time including translation; the ratio is "
           "its time over native A*'s.", "",
           "| T x H + C | objects | optimal | A* s | expanded | expanded / length | generated | "
           "generated/s | peak MiB | bytes / stored state | anytime first (length, s) | "
           "anytime optimal s | Fast Downward | native plan on PDDL |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    print("tray family")
    for towers, height, cups in (TRAY_QUICK if args.quick else TRAY):
        data = tray_towers(towers, height, cups)
        s = scene_from_dict(data)
        goal = "put_on_top(tray, plate)"
        depth = towers * height + 5
        t_opt, r = timed(lambda: plan(s, goal, onto, max_depth=depth, timeout=120), 1 if towers > 3 else 3)
        assert r.solved and len(r.plan) == towers * height + 1, (towers, height, r.status)
        mib = peak_mib(lambda: plan(s, goal, onto, max_depth=depth, timeout=120))
        firsts = []
        ra = plan(s, goal, onto, search="anytime", max_depth=depth, timeout=120,
                  on_plan=lambda p: firsts.append((p.seconds, len(p.plan))))
        first_s, first_len = firsts[0]
        proven = ra.seconds if ra.optimal else None
        fd = ({"status": "skipped", "seconds": 0, "native_on_pddl": "skipped"} if args.no_fd
              else fast_downward(data, goal, False, fd_timeout))
        row = {"towers": towers, "height": height, "cups": cups, "objects": len(s.names),
               "length": len(r.plan), "astar_s": t_opt, "expanded": r.expanded,
               "generated": r.generated, "stored": r.stored, "peak_mib": mib,
               "anytime_first_s": first_s, "anytime_first_length": first_len,
               "anytime_optimal_s": proven, "fd": fd}
        raw["tray"].append(row)
        line = (f"| {towers} x {height} + {cups} | {len(s.names)} | {len(r.plan)} | {t_opt:.3f} | "
                f"{r.expanded} | {r.expanded / len(r.plan):.2f} | {r.generated:,} | "
                f"{r.generated / t_opt:,.0f} | {mib:.1f} | {mib * 2**20 / max(1, r.stored):,.0f} | "
                f"{first_len}, {first_s:.3f} | {proven if proven is None else f'{proven:.3f}'} | "
                f"{'-' if args.no_fd else ratio(fd, t_opt)} | {fd['native_on_pddl']} |")
        md.append(line)
        print(" ", line)

    # -- 3. plan length at a fixed object count ------------------------------------------------
    md += ["", "### Cost against plan length (30 objects)", "",
           "`board_tower(height, 27 - height)`: a tower on a board, clutter on the table; goal "
           "`put_on_top(board, plate)`, optimal height + 1.", "",
           "| height | optimal | A* s | expanded | generated | generated/s |", "|---|---|---|---|---|---|"]
    print("plan length")
    for height in (LENGTHS[:2] if args.quick else LENGTHS):
        s = scene_from_dict(board_tower(height, 27 - height))
        t_opt, r = timed(lambda: plan(s, "put_on_top(board, plate)", onto, max_depth=height + 5), 3)
        assert r.solved and len(r.plan) == height + 1
        md.append(f"| {height} | {len(r.plan)} | {t_opt:.3f} | {r.expanded} | {r.generated:,} | "
                  f"{r.generated / t_opt:,.0f} |")
        raw["length"].append({"height": height, "length": len(r.plan), "astar_s": t_opt,
                              "expanded": r.expanded, "generated": r.generated})
        print(" ", md[-1])

    # -- 4. generated scale suite --------------------------------------------------------------
    seeds = 1 if args.quick else args.seeds
    bins = BINS[:1] if args.quick else BINS
    md += ["", "### Generated scale suite", "",
           f"`generate_problem(seed, n, family)` for the families {', '.join(SCALE_FAMILIES)}, "
           f"{seeds} problem(s) per family and object-count bin (n drawn in the bin). Native: "
           "A* (timeout 60 s). Fast Downward and the trace check as above; *FD / native* is the "
           "median time ratio over the problems FD solved.", "",
           "| objects | problems | solved | plan length (median, max) | A* s (median, max) | "
           "expanded / length (max) | FD solved | FD / native | native plans valid on PDDL |",
           "|---|---|---|---|---|---|---|---|---|"]
    print("generated suite")
    import random

    for low, high in bins:
        rows = []
        for fam in SCALE_FAMILIES:
            for seed in range(seeds):
                n = random.Random(f"{fam}-{low}-{seed}").randint(low, high)
                g = generate_problem(10_000 * low + seed, n, fam)
                s = scene_from_dict(g.scene)
                k = rules if g.knowledge else None
                t = time.perf_counter()
                r = plan(s, g.goal, onto, knowledge=k, max_depth=40, timeout=60)
                dt = time.perf_counter() - t
                fd = ({"status": "skipped", "native_on_pddl": "skipped", "seconds": 0}
                      if args.no_fd else fast_downward(g.scene, g.goal, g.knowledge, fd_timeout))
                rows.append({"family": fam, "objects": len(s.names), "goal": g.goal,
                             "status": str(r.status), "length": len(r.plan), "seconds": dt,
                             "expanded": r.expanded, "fd": fd})
        raw["suite"] += rows
        ok = [x for x in rows if x["status"] == "solved"]
        lens = [x["length"] for x in ok]
        secs = [x["seconds"] for x in ok]
        per = [x["expanded"] / max(1, x["length"]) for x in ok]
        fds = [x for x in ok if x["fd"]["status"] == "solved"]
        fd_ratio = statistics.median(x["fd"]["seconds"] / x["seconds"] for x in fds) if fds else None
        valid = sum(1 for x in ok if x["fd"]["native_on_pddl"] == "valid")
        md.append(f"| {low}-{high} | {len(rows)} | {len(ok)} | "
                  f"{statistics.median(lens) if lens else '-'}, {max(lens) if lens else '-'} | "
                  f"{statistics.median(secs) if secs else float('nan'):.3f}, "
                  f"{max(secs) if secs else float('nan'):.3f} | {max(per) if per else float('nan'):.2f} | "
                  f"{len(fds)} of {len(ok)} | {'-' if fd_ratio is None else f'{fd_ratio:,.0f}x'} | "
                  f"{'-' if args.no_fd else f'{valid} of {len(ok)}'} |")
        print(" ", md[-1])

    # -- 5. generation rate --------------------------------------------------------------------
    md += ["", "### Successor generation rate (issue target: >= 250,000 generated/s at 16 objects)",
           "", "`board_tower(height, clutter)`, 3,000 expansions (BFS; 300 with --quick) or to "
           "the optimum (A*, which "
           "evaluates the heuristic lazily); one core. `benchmarks/successor_rate.py` has the "
           "engine's own table.", "",
           "| objects | search | generated | seconds | generated/s |", "|---|---|---|---|---|"]
    print("generation rate")
    for height, clutter in [(6, 7), (10, 17)]:
        s = scene_from_dict(board_tower(height, clutter))
        for search, nodes in (("bfs", 300 if args.quick else 3000), ("astar", None)):
            t = time.perf_counter()
            r = plan(s, "put_on_top(board, plate)", onto, search=search, max_nodes=nodes,
                     max_depth=height + 5, timeout=120)
            dt = time.perf_counter() - t
            md.append(f"| {len(s.names)} | {search} | {r.generated:,} | {dt:.2f} | "
                      f"{r.generated / dt:,.0f} |")
            raw["rate"].append({"objects": len(s.names), "search": search,
                                "generated": r.generated, "seconds": dt})
            print(" ", md[-1])
        if args.quick:
            break

    text = "\n".join(md) + "\n"
    print()
    print(text)
    if not args.no_write:
        write_section("planner", text)
        write_results("planner", raw)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
