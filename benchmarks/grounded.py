"""Benchmark: the grounded, axiom-free PDDL encoding (``--encoding grounded``).

Two parts, each its own section of docs/benchmarks.md:

* ``--part suite`` (section ``grounded_suite``): the cross-check of ``secplan crosscheck
  --encoding grounded`` (:func:`secplan.pddl.crosscheck.check_case`) on
  ``suite(N, SEED, objects=LOW-HIGH)`` over every generator family that takes that many
  objects (relational-goal families included). A problem is *decided* when the native planner
  and Fast Downward's ``astar(lmcut())`` on the grounded files (grounding included) both
  finish within ``--timeout``; the table counts decided, agreeing and disagreeing problems, and
  whether every plan was valid both ways. Rows stream to ``docs/results/grounded_suite.jsonl``
  (``--resume`` continues a run; ``--budget S`` stops after S seconds of problem time).
* ``--part ipc`` (section ``grounded_ipc``): Fast Downward ``astar(lmcut())`` on the grounded
  encoding of the IPC Blocksworld problems (benchmarks/data/ipc-blocks, converted scenes) against
  the same Fast Downward on the 4-operator IPC encoding, in the same run: wall times (driver
  runs, translation included; the grounded time includes secplan's grounding) and their ratio.

    .venv/bin/python benchmarks/grounded.py --part suite --n 300 --seed 1 --objects 10-40 --budget 3000
    .venv/bin/python benchmarks/grounded.py --part ipc --max-blocks 10
    .venv/bin/python benchmarks/grounded.py --quick        # smoke run, nothing written
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _fd  # noqa: E402
from _report import command_line, machine_line, write_section  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "docs" / "results" / "grounded_suite.jsonl"
DATA = ROOT / "benchmarks" / "data" / "ipc-blocks"


#: families whose scenes stay small whatever is asked (``board`` at most 9 objects,
#: ``unsolvable`` at most 5: docs/generators.md), left out of suites of 10 or more objects
SMALL = {"board": 9, "unsolvable": 5}


def families_for(lo: int, hi: int) -> list[str]:
    """Every generator family whose object range meets ``lo..hi``."""
    from secplan.sec.generate import ALL_FAMILIES, object_range

    return [f for f in ALL_FAMILIES if object_range(f)[0] <= hi and object_range(f)[1] >= lo
            and SMALL.get(f, hi) >= lo]


def suite_rows(n: int, seed: int, lo: int, hi: int, timeout: float, budget: float | None,
               results: Path | None, resume: bool, quick: bool = False) -> list[dict]:
    from secplan.pddl.crosscheck import Case, check_case
    from secplan.sec.generate import suite

    fams = ["tower", "clutter"] if quick else families_for(lo, hi)
    done: dict[str, dict] = {}
    if resume and results is not None and results.exists():
        for line in results.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                done[r["name"]] = r
    rows = []
    spent = sum(r.get("wall_s", 0.0) for r in done.values())
    for name, g in suite(n, seed, families=fams, objects=(lo, hi)):
        if name in done:
            rows.append(done[name])
            continue
        if budget is not None and spent > budget:
            break
        t0 = time.perf_counter()
        r = check_case(Case(name, g.scene, g.goal, g.knowledge), ["fast-downward-opt"],
                       timeout=timeout, encoding="grounded")
        wall = time.perf_counter() - t0
        spent += wall
        fd = r.planners.get("fast-downward-opt", {})
        row = {"name": name, "objects": r.objects, "goal": r.goal, "verdict": r.verdict,
               "encoding": r.encoding, "native": {k: r.native.get(k) for k in ("status", "length", "seconds")},
               "fd": {k: fd.get(k) for k in ("status", "length", "seconds", "native_check")},
               "native_on_pddl": r.native_on_pddl, "problems": r.problems, "wall_s": wall,
               "compile_s": r.seconds.get("compile")}
        rows.append(row)
        print(f"{name:28} {r.objects:3} {r.verdict:9} native {row['native']['status']} "
              f"{row['native']['length']} ({row['native']['seconds']:.1f}s)  fd {fd.get('status')} "
              f"{fd.get('length')} ({(fd.get('seconds') or 0):.1f}s)  {r.encoding[:40]}", flush=True)
        if results is not None:
            with results.open("a") as fh:
                fh.write(json.dumps(row) + "\n")
    return rows


def decided(row: dict, timeout: float) -> bool:
    nat, fd = row["native"], row["fd"]
    return (nat["status"] in ("solved", "unsolvable") and fd.get("status") in ("solved", "unsolvable")
            and (nat["seconds"] or 0) <= timeout and (fd.get("seconds") or 0) <= timeout
            and row["encoding"].startswith("grounded"))


def suite_markdown(rows: list[dict], timeout: float, planned: int, lo: int, hi: int) -> str:
    dec = [r for r in rows if decided(r, timeout)]
    agree = [r for r in dec if r["verdict"] == "agree"]
    bad = [r for r in rows if r["verdict"] == "disagree"]
    fallback = [r for r in rows if not r["encoding"].startswith("grounded")]
    solved = [r for r in dec if r["fd"].get("status") == "solved"]
    fd_valid = sum(1 for r in solved if str(r["fd"].get("native_check", "")).startswith("valid"))
    nat_valid = sum(1 for r in dec if r["native"]["status"] == "solved" and r["native_on_pddl"] == "valid")
    nat_solved = sum(1 for r in dec if r["native"]["status"] == "solved")
    by_n: dict[tuple[int, int], list[dict]] = {}
    for r in rows:
        b = (r["objects"] // 10 * 10, r["objects"] // 10 * 10 + 9)
        by_n.setdefault(b, []).append(r)
    md = [f"`{command_line()}`", "", machine_line(), "",
          f"Suite of {planned} problems with {lo}-{hi} objects, {len(rows)} run "
          f"(`--budget` stops a run early; `--resume` continues it); timeout {timeout:g} s for the "
          "native planner and for Fast Downward `astar(lmcut())` on the grounded files "
          "(grounding included). Shared 2-core machine: wall times are noisy.", "",
          "| measure | value |", "|---|---|",
          f"| decided (both finish within {timeout:g} s) | {len(dec)} of {len(rows)} "
          f"({100 * len(dec) / max(1, len(rows)):.0f} %) |",
          f"| agree on length where both decide | {len(agree)} of {len(dec)} |",
          f"| disagree | {len(bad)} |",
          f"| FD plans valid in the native simulator | {fd_valid} of {len(solved)} |",
          f"| native plans valid in the grounded problem | {nat_valid} of {nat_solved} |",
          f"| fell back to the derived encoding | {len(fallback)} |", "",
          "| objects | problems | decided | median grounding s | median FD s (decided) |",
          "|---|---|---|---|---|"]
    for (a, b), rs in sorted(by_n.items()):
        d = [r for r in rs if decided(r, timeout)]
        comp = [r["compile_s"] for r in rs if r.get("compile_s") is not None]
        fds = [r["fd"]["seconds"] for r in d if r["fd"].get("seconds") is not None]
        md.append(f"| {a}-{b} | {len(rs)} | {len(d)} | "
                  f"{statistics.median(comp) if comp else float('nan'):.1f} | "
                  f"{statistics.median(fds) if fds else float('nan'):.1f} |")
    return "\n".join(md)


def ipc_rows(max_blocks: int, timeout: float, quick: bool = False) -> list[dict]:
    import tempfile

    from secplan.pddl.grounded import compile_grounded
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import load_scene

    onto = load_ontology()
    names = sorted((p.stem for p in DATA.glob("probBLOCKS-*.yaml")),
                   key=lambda s: tuple(int(x) for x in s.split("-")[1:]))
    names = [s for s in names if int(s.split("-")[1]) <= (4 if quick else max_blocks)]
    rows = []
    for name in names:
        four = _fd.run(DATA / "domain.pddl", DATA / f"{name}.pddl", timeout=timeout)
        scene = load_scene(DATA / f"{name}.yaml")
        t0 = time.perf_counter()
        gp = compile_grounded(scene, scene.goal, onto)
        with tempfile.TemporaryDirectory() as tmp:
            d, p = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
            d.write_text(gp.domain_pddl())
            p.write_text(gp.problem_pddl())
            t_compile = time.perf_counter() - t0
            gr = _fd.run(d, p, timeout=max(1.0, timeout - t_compile))
        g_wall = t_compile + (gr["wall_s"] or 0.0)
        row = {"name": name, "blocks": int(name.split("-")[1]),
               "four_op": {"status": four["status"], "wall_s": four["wall_s"],
                           "moves": four["length"] // 2 if four["status"] == "solved" else None},
               "grounded": {"status": gr["status"], "wall_s": g_wall, "compile_s": t_compile,
                            "length": gr.get("length"), "actions": len(gp.actions)}}
        row["ratio"] = g_wall / four["wall_s"] if four["status"] == "solved" and gr["status"] == "solved" else None
        rows.append(row)
        print(f"{name:18} 4-op {four['status']} {row['four_op']['moves']} ({four['wall_s']:.2f}s)  grounded "
              f"{gr['status']} {gr.get('length')} ({g_wall:.2f}s, grounding {t_compile:.2f}s)  "
              f"ratio {row['ratio'] if row['ratio'] is None else round(row['ratio'], 2)}", flush=True)
    return rows


def ipc_markdown(rows: list[dict], timeout: float) -> str:
    md = [f"`{command_line()}`", "", machine_line(), "",
          f"Fast Downward `astar(lmcut())`, the same run, timeout {timeout:g} s; wall time of the "
          "driver (translation included), and for the grounded encoding secplan's grounding too. "
          "Shared 2-core machine. Moves: the 4-operator plan length / 2 (pick-up + stack).", "",
          "| problem | 4-op moves | 4-op s | grounded length | grounded s (grounding) | ratio |",
          "|---|---|---|---|---|---|"]
    for r in rows:
        f, g = r["four_op"], r["grounded"]
        md.append(f"| {r['name']} | {f['moves']} | {f['wall_s']:.2f} | {g['length']} | "
                  f"{g['wall_s']:.2f} ({g['compile_s']:.2f}) | "
                  f"{'-' if r['ratio'] is None else format(r['ratio'], '.2f')} |")
    ratios = [r["ratio"] for r in rows if r["ratio"] is not None]
    if ratios:
        md += ["", f"Ratio grounded / 4-operator: median {statistics.median(ratios):.2f}, "
               f"max {max(ratios):.2f}, over {len(ratios)} problems solved by both; "
               f"within 3x on {sum(1 for x in ratios if x <= 3)} of {len(ratios)}."]
    return "\n".join(md)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--part", choices=("suite", "ipc", "both"), default="both")
    ap.add_argument("--n", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--objects", default="10-40", metavar="LOW-HIGH")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--budget", type=float, default=None, metavar="S",
                    help="stop the suite after S seconds of problem time")
    ap.add_argument("--resume", action="store_true", help="continue the suite's results file")
    ap.add_argument("--max-blocks", type=int, default=10)
    ap.add_argument("--quick", action="store_true", help="smoke run: 2 small problems, the "
                    "4-block IPC problems; nothing written")
    a = ap.parse_args(argv)
    lo, hi = (int(x) for x in a.objects.split("-"))
    if a.quick:
        suite_rows(2, a.seed, 3, 4, 30.0, None, None, False, quick=True)
        ipc_rows(4, 30.0, quick=True)
        return 0
    if a.part in ("suite", "both"):
        RESULTS.parent.mkdir(parents=True, exist_ok=True)
        if not a.resume and RESULTS.exists():
            RESULTS.unlink()
        rows = suite_rows(a.n, a.seed, lo, hi, a.timeout, a.budget, RESULTS, a.resume)
        write_section("grounded_suite", suite_markdown(rows, a.timeout, a.n, lo, hi))
    if a.part in ("ipc", "both"):
        rows = ipc_rows(a.max_blocks, a.timeout)
        from _report import write_results

        write_results("grounded_ipc", {"rows": rows})
        write_section("grounded_ipc", ipc_markdown(rows, a.timeout))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
