"""The UP model against the native planner and the derived-predicate PDDL, and top-k vs SymK.

On a generated suite (``sec/generate.py``, the families of ``secplan suite generate``):

* part ``check``: per problem the cross-check (native, Fast Downward ``astar(blind())`` on the
  derived-predicate files, trace check) plus UP's ``SequentialPlanValidator`` on the UP model
  (``native_on_up``: valid | invalid | fallback) and how often the locality check passes;
* part ``topk``: the k best native plans (``secplan plan --all``) against SymK's top-k on the
  same files (``topk_case``), on ``--topk-n`` problems that have at least k plans: tower and
  clutter problems of 4..``--topk-max-objects`` objects drawn in order from
  ``iter_suite(seed=--seed)``, keeping those where the native planner finds k plans within 8
  actions (the k-plan problems of the general suite are few: small scenes have 1-3 plans, and
  a third of its small problems are unsolvable). The filter reads the native side only; SymK
  then has to return the same k lengths and costs.

Both parts stop at ``--budget`` seconds and report how many problems they ran. Results go to
``docs/results/up_model_<part>.json`` (written after every problem, so a killed run keeps what it
did) and the section ``up_model_<part>`` of docs/benchmarks.md.

    python benchmarks/up_model.py --part check --n 300 --budget 540
    python benchmarks/up_model.py --part topk --topk-n 60 --budget 2400
    python benchmarks/up_model.py --quick --no-write
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--part", choices=("check", "topk", "both"), default="both")
    ap.add_argument("--n", type=int, default=300, help="problems generated (seed --seed)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-objects", type=int, default=16)
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per planner and problem")
    ap.add_argument("--k", type=int, default=5)
    ap.add_argument("--topk-max-objects", type=int, default=4)
    ap.add_argument("--topk-n", type=int, default=60, help="top-k problems (with at least k native plans)")
    ap.add_argument("--budget", type=float, default=540.0, help="seconds per part")
    ap.add_argument("--quick", action="store_true",
                    help="2 small problems per part (a minute or two: Fast Downward and SymK start slowly)")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--resume", action="store_true",
                    help="keep the rows of docs/results/up_model_<part>.json and go on after them")
    a = ap.parse_args(argv)
    if a.quick:
        a.n, a.max_objects, a.topk_max_objects, a.budget, a.k, a.timeout, a.topk_n = 5, 4, 4, 60.0, 3, 30.0, 2
    from secplan.pddl.crosscheck import Case, check_case, topk_case
    from secplan.sec.generate import suite

    problems = suite(a.n, a.seed, a.max_objects)
    cases = [Case(name, g.scene, g.goal, g.knowledge) for name, g in problems]
    parts = ("check", "topk") if a.part == "both" else (a.part,)
    for part in parts:
        rows: list[dict] = []
        res_file = ROOT / "docs" / "results" / f"up_model_{part}.json"
        if a.resume and res_file.exists():
            rows = json.loads(res_file.read_text())
        done = {r["name"] for r in rows}
        t0 = time.perf_counter()
        todo = cases if part == "check" else topk_problems(a)
        if a.quick:
            todo = todo[:2]
        for c in todo:
            if c.name in done:
                continue
            if time.perf_counter() - t0 > a.budget:
                break
            tc = time.perf_counter()
            if part == "check":
                r = check_case(c, ["fast-downward-opt"], timeout=a.timeout, check_up=True)
                rows.append({"name": r.name, "objects": r.objects, "native": r.native["status"],
                             "length": r.native["length"],
                             "fd": r.planners["fast-downward-opt"]["status"],
                             "fd_length": r.planners["fast-downward-opt"]["length"],
                             "native_on_pddl": r.native_on_pddl, "native_on_up": r.native_on_up,
                             "up_model": r.up_model, "verdict": r.verdict, "problems": r.problems,
                             "seconds": {k: round(v, 3) for k, v in r.seconds.items()}})
            else:
                r = topk_case(c, a.k, timeout=a.timeout)
                rows.append(asdict(r))
            rows[-1]["wall"] = round(time.perf_counter() - tc, 2)
            print(json.dumps(rows[-1]), flush=True)
            if not a.no_write:
                from secplan.atomic import write_text

                write_text(res_file, json.dumps(rows, indent=1))
        wall = sum(r.get("wall", 0.0) for r in rows)
        md = report(part, rows, len(todo), wall, a)
        print(md)
        if not a.no_write:
            from _report import command_line, machine_line, write_section

            write_section(f"up_model_{part}", md + f"\n\n`{command_line()}` - {machine_line()}")
    return 0


def topk_problems(a) -> list:
    """The first ``a.topk_n`` tower/clutter problems of 4..``a.topk_max_objects`` objects
    (``iter_suite(seed=a.seed)``) where the native planner finds ``a.k`` plans within 8 actions."""
    from secplan.pddl.crosscheck import Case
    from secplan.sec.generate import iter_suite
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan
    from secplan.sec.scene import scene_from_dict

    onto, out = load_ontology(), []
    for name, g in iter_suite(200 * a.topk_n, a.seed, families=("tower", "clutter"),
                              objects=(4, max(4, a.topk_max_objects))):
        scene = scene_from_dict(g.scene, source=name)
        r = plan(scene, g.goal, onto, max_depth=8, timeout=a.timeout, all_solutions=True, max_solutions=a.k)
        if r.solved and 1 + len(r.alternatives) >= a.k:
            out.append(Case(name, g.scene, g.goal, g.knowledge))
            if len(out) == a.topk_n:
                break
    return out


def _med_max(xs: list) -> str:
    """``median / max`` of the numbers in ``xs`` (``None`` skipped), or ``-`` when there are none."""
    import statistics

    xs = sorted(x for x in xs if x is not None)
    return f"{statistics.median(xs):.2f} / {xs[-1]:.2f}" if xs else "-"


def report(part: str, rows: list[dict], planned: int, wall: float, a) -> str:
    """The markdown section of one part."""
    count = lambda pred: sum(1 for r in rows if pred(r))  # noqa: E731
    if part == "check":
        lines = [f"### UP model: native vs derived-PDDL Fast Downward vs UP validator ({len(rows)} of "
                 f"{planned} problems, {wall:.0f} s of problem time)", "",
                 f"Suite `suite({a.n}, seed={a.seed}, max_objects={a.max_objects})`, in order"
                 + (f"; the run stopped at its time budget after {len(rows)} problems (the rest not run)."
                    if len(rows) < planned else "; every problem ran."), "",
                 "| measure | problems |", "|---|---|",
                 f"| agree / disagree / undecided | {count(lambda r: r['verdict'] == 'agree')} / "
                 f"{count(lambda r: r['verdict'] == 'disagree')} / {count(lambda r: r['verdict'] == 'undecided')} |",
                 f"| locality check passes (UP model built) | {count(lambda r: r['up_model'] == 'local')} |",
                 f"| native plan valid under UP's validator | {count(lambda r: r['native_on_up'] == 'valid')} |",
                 f"| native plan invalid under UP's validator | {count(lambda r: r['native_on_up'] == 'invalid')} |",
                 f"| native plan valid under FD's trace check | {count(lambda r: r['native_on_pddl'] == 'valid')} |",
                 f"| native solved / unsolvable | {count(lambda r: r['native'] == 'solved')} / "
                 f"{count(lambda r: r['native'] == 'unsolvable')} |",
                 f"| UP validator seconds, median / max | {_med_max([r['seconds'].get('up_validate') for r in rows])} |"]
        reasons = sorted({r["up_model"] for r in rows if r["up_model"] not in ("local", "")})
        if reasons:
            lines += ["", "Fallback reasons: " + "; ".join(reasons)]
        return "\n".join(lines)
    decided = [r for r in rows if r["verdict"] != "undecided"]
    return "\n".join([
        f"### Top-k: native `plan --all` vs SymK top-{a.k} ({len(rows)} of {planned} problems with "
        f"4-{max(4, a.topk_max_objects)} objects and >= {a.k} native plans, {wall:.0f} s of problem time)", "",
        f"Tower and clutter problems of `iter_suite(seed={a.seed})` in order, kept where the native "
        f"planner finds {a.k} plans within 8 actions (`topk_problems`).", "",
        "| measure | problems |", "|---|---|",
        f"| agree (lengths and costs of the k best equal) | {count(lambda r: r['verdict'] == 'agree')} |",
        f"| disagree | {count(lambda r: r['verdict'] == 'disagree')} |",
        f"| undecided | {count(lambda r: r['verdict'] == 'undecided')} |",
        f"| agree with k plans on both sides | {count(lambda r: r['verdict'] == 'agree' and len(r['symk_lengths']) == a.k)} |",
        f"| agree with no plan on either side (unsolvable) | {count(lambda r: r['verdict'] == 'agree' and not r['native_lengths'])} |",
        f"| SymK plans dropped as outside the native plan space (total) | "
        f"{sum(r['symk_raw'] - len(r['symk_lengths']) for r in decided)} |"])


if __name__ == "__main__":
    raise SystemExit(main())
