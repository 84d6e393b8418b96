"""Relational goals at scale: random Blocksworld with kitchen clutter and kitchen relation goals.

Prints tables and writes the ``relational`` section of docs/benchmarks.md (raw rows in
``docs/results/relational.json``):

1. uniformly random Blocksworld (Slaney & Thiebaux's sampler, :mod:`secplan.sec.blocksworld`)
   with kitchen clutter (one thing per five blocks), complete ``on`` goals, by number of blocks:
   A* under ``--rank length`` (solved optimally, wall time, expanded per plan step);
2. the same at 100 blocks (and every size with ``--search anytime``): the first plan's time and
   length, the best plan and the proven lower bound after the time limit, their ratio;
3. the ``kitchen_goals`` family (scale-family scenes of 20-40 objects with random 2-5-literal
   relation goals, negations included, solvable by construction): solved, optimal, median and
   95th percentile wall time, by object count;
4. the shipped ``kitchen_tray`` scene: the relational goal ``on(tray, plate)`` against the target
   action ``put_on_top(tray, plate)``.

Usage: ``python benchmarks/relational.py [--quick] [--no-write] [--timeout S]``. ``--quick``
runs a few small problems (seconds; CI runs it so the script cannot rot).
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _report import command_line, machine_line, write_results, write_section  # noqa: E402
from secplan.progress import counter  # noqa: E402
from secplan.sec.blocksworld import random_problem  # noqa: E402
from secplan.sec.generate import generate_problem  # noqa: E402
from secplan.sec.ontology import load_ontology  # noqa: E402
from secplan.sec.planner import plan  # noqa: E402
from secplan.sec.scene import load_scene, scene_from_dict  # noqa: E402

BLOCKS = [(10, 10), (20, 20), (30, 10), (50, 10)]  # (blocks, problems)
BLOCKS_QUICK = [(8, 2)]
ANYTIME = [(50, 3), (100, 5)]
ANYTIME_QUICK = [(20, 1)]
GOAL_SIZES = [(20, 34), (30, 33), (40, 33)]  # (objects, problems): 100 problems
GOAL_SIZES_QUICK = [(12, 3)]


def pct(values: list[float], q: float) -> float:
    """The ``q``-quantile (0..1) of ``values`` by nearest rank."""
    s = sorted(values)
    return s[min(len(s) - 1, max(0, round(q * (len(s) - 1))))]


def random_blocks(sizes, label: str, show: bool):
    """``(blocks, seed, scene dict, goal)`` for every problem of ``sizes`` (``(blocks,
    problems)`` pairs), with a progress bar: the same problems for every table."""
    with counter(label, sum(k for _, k in sizes), enabled=show) as bar:
        for n, k in sizes:
            for seed in range(k):
                data, goal = random_problem(random.Random(10_000 * n + seed), n, clutter=n // 5)
                yield n, seed, data, goal
                bar()


def blocks_rows(sizes, timeout: float, onto, show: bool) -> list[dict]:
    rows = []
    for n, seed, data, goal in random_blocks(sizes, "random blocks (A*)", show):
        t = time.perf_counter()
        r = plan(scene_from_dict(data), goal, onto, rank="length", timeout=timeout)
        wall = time.perf_counter() - t
        rows.append({"blocks": n, "objects": len(data["objects"]), "seed": seed,
                     "status": str(r.status), "optimal": r.optimal, "length": len(r.plan),
                     "bound": r.bound, "expanded": r.expanded, "generated": r.generated,
                     "wall_s": round(wall, 4)})
    return rows


def anytime_rows(sizes, timeout: float, onto, show: bool) -> list[dict]:
    rows = []
    for n, seed, data, goal in random_blocks(sizes, "random blocks (anytime)", show):
        r = plan(scene_from_dict(data), goal, onto, search="anytime", rank="length",
                 timeout=timeout)
        first = r.improvements[0] if r.improvements else None
        rows.append({"blocks": n, "objects": len(data["objects"]), "seed": seed,
                     "status": str(r.status), "optimal": r.optimal,
                     "first_s": first[0] if first else None,
                     "first_length": first[1] if first else None,
                     "length": len(r.plan) if r.solved else None, "bound": r.bound,
                     "expanded": r.expanded})
    return rows


def goal_rows(sizes, timeout: float, onto, show: bool) -> list[dict]:
    rows = []
    total = sum(k for _, k in sizes)
    with counter("kitchen relation goals", total, enabled=show) as bar:
        for n, k in sizes:
            for seed in range(k):
                g = generate_problem(random.Random(7_000 * n + seed), n, "kitchen_goals")
                s = scene_from_dict(g.scene)
                t = time.perf_counter()
                r = plan(s, g.goal, onto, timeout=timeout)
                wall = time.perf_counter() - t
                rows.append({"objects": n, "seed": seed, "goal": g.goal, "status": str(r.status),
                             "optimal": r.optimal, "rank": r.rank, "length": len(r.plan),
                             "expanded": r.expanded, "wall_s": round(wall, 4)})
                bar()
    return rows


def tray_rows(onto, repeats: int) -> list[dict]:
    s = load_scene(ROOT / "examples" / "kitchen_tray.yaml")
    out = []
    for goal in ("on(tray, plate)", "put_on_top(tray, plate)"):
        times = []
        r = None
        for _ in range(repeats):
            t = time.perf_counter()
            r = plan(s, goal, onto, timeout=60)
            times.append(time.perf_counter() - t)
        out.append({"goal": goal, "status": str(r.status), "optimal": r.optimal, "rank": r.rank,
                    "length": len(r.plan), "expanded": r.expanded,
                    "wall_s": round(statistics.median(times), 4)})
    return out


def blocks_table(rows: list[dict]) -> list[str]:
    lines = ["| blocks | objects | problems | solved optimally | median s | max s | "
             "expanded / plan step (max) | generated / s |", "|---|---|---|---|---|---|---|---|"]
    for n in sorted({r["blocks"] for r in rows}):
        rs = [r for r in rows if r["blocks"] == n]
        ok = [r for r in rs if r["optimal"]]
        walls = [r["wall_s"] for r in rs]
        per = max((r["expanded"] / max(1, r["length"]) for r in ok), default=0)
        rate = sum(r["generated"] for r in rs) / max(1e-9, sum(walls))
        lines.append(f"| {n} | {rs[0]['objects']} | {len(rs)} | {len(ok)} | "
                     f"{statistics.median(walls):.2f} | {max(walls):.2f} | {per:.1f} | "
                     f"{rate:,.0f} |")
    return lines


def anytime_table(rows: list[dict]) -> list[str]:
    lines = ["| blocks | objects | seed | first plan s | first length | best length | "
             "proven bound | best / bound | optimal |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ratio = (f"{r['length'] / r['bound']:.3f}" if r["length"] and r["bound"] else "-")
        first = f"{r['first_s']:.2f}" if r["first_s"] is not None else "none"
        lines.append(f"| {r['blocks']} | {r['objects']} | {r['seed']} | {first} | "
                     f"{r['first_length'] or '-'} | {r['length'] or '-'} | {r['bound']} | "
                     f"{ratio} | {'yes' if r['optimal'] else 'no'} |")
    return lines


def goal_table(rows: list[dict]) -> list[str]:
    lines = ["| objects | problems | solved | optimal | median s | p95 s | max s | "
             "median expanded / step |", "|---|---|---|---|---|---|---|---|"]
    groups = [(n, [r for r in rows if r["objects"] == n]) for n in sorted({r["objects"] for r in rows})]
    groups.append(("all", rows))
    for n, rs in groups:
        walls = [r["wall_s"] for r in rs]
        per = statistics.median(r["expanded"] / max(1, r["length"]) for r in rs)
        lines.append(f"| {n} | {len(rs)} | {sum(r['status'] == 'solved' for r in rs)} | "
                     f"{sum(r['optimal'] for r in rs)} | {statistics.median(walls):.3f} | "
                     f"{pct(walls, 0.95):.3f} | {max(walls):.3f} | {per:.1f} |")
    return lines


def tray_table(rows: list[dict]) -> list[str]:
    lines = ["| goal | rank | status | length | expanded | median s |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| `{r['goal']}` | {r['rank']} | {r['status']} | {r['length']} | "
                     f"{r['expanded']} | {r['wall_s']:.3f} |")
    ratio = rows[0]["wall_s"] / max(1e-9, rows[1]["wall_s"])
    lines.append("")
    lines.append(f"`on(tray, plate)` takes {ratio:.2f}x the time of `put_on_top(tray, plate)` "
                 "(target: at most 2x).")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="a few small problems, for a smoke run")
    ap.add_argument("--no-write", action="store_true", help="print only")
    ap.add_argument("--timeout", type=float, default=10.0, metavar="S",
                    help="seconds per A* problem (default 10)")
    ap.add_argument("--anytime-timeout", type=float, default=10.0, metavar="S",
                    help="seconds per anytime problem (default 10)")
    a = ap.parse_args()
    if a.timeout <= 0 or a.anytime_timeout <= 0:
        print("relational.py: --timeout and --anytime-timeout must be positive", file=sys.stderr)
        return 2
    onto = load_ontology()
    show = sys.stderr.isatty()
    t0 = time.perf_counter()
    blocks = blocks_rows(BLOCKS_QUICK if a.quick else BLOCKS, a.timeout, onto, show)
    anytime = anytime_rows(ANYTIME_QUICK if a.quick else ANYTIME, a.anytime_timeout, onto, show)
    goals = goal_rows(GOAL_SIZES_QUICK if a.quick else GOAL_SIZES, a.timeout, onto, show)
    tray = tray_rows(onto, 1 if a.quick else 5)
    md = [f"Machine: {machine_line()}; command: `{command_line()}`; "
          f"{time.perf_counter() - t0:.0f} s in all.", "",
          "Random Blocksworld with kitchen clutter (one cup, plate or board per five blocks), "
          "complete goals, A* under `--rank length`, "
          f"{a.timeout:g} s per problem:", "", *blocks_table(blocks), "",
          f"First plan and proven bound (`--search anytime`, {a.anytime_timeout:g} s):", "",
          *anytime_table(anytime), "",
          "Kitchen relation goals (`kitchen_goals`: 2-5 literals, negations included), "
          "default ranking (`auto`: length for relations):", "", *goal_table(goals), "",
          "The shipped kitchen tray, relation goal against target action:", "",
          *tray_table(tray)]
    text = "\n".join(md)
    print(text)
    if not a.quick and not a.no_write:
        write_section("relational", text)
        write_results("relational", {"blocks": blocks, "anytime": anytime, "goals": goals,
                                     "tray": tray})
    return 0


if __name__ == "__main__":
    sys.exit(main())
