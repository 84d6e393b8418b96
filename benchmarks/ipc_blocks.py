"""IPC-2000 Blocksworld (track 1, 35 problems): secplan against Fast Downward A*+LM-cut.

Each problem of ``benchmarks/data/ipc-blocks`` is solved twice in the same run, on the same
machine: by secplan (in-process, :func:`secplan.plan` on the converted scene and its
relational goal ``on(x, y), ...``) and by Fast Downward A* with LM-cut (``astar(lmcut())``,
the driver up-fast-downward bundles) on the original 4-operator PDDL. The optimum is counted
in moves: one secplan action per pick-up + put-down (or unstack + stack) pair, i.e. the
4-operator plan length / 2; the optima come from ``benchmarks/data/ipc-blocks/optima.json``
(each with the optimal planner that proved it; ``--optima`` rewrites that file).

Every secplan plan is replayed through the engine (:func:`secplan.sec.engine.try_action`,
all layers, from the initial scene) and its final scene checked against the PDDL goal read
from the problem file; its length is compared with FD's and with the optimum.

Writes the ``ipc_blocks`` section of docs/benchmarks.md and ``docs/results/ipc_blocks.json``.

Usage::

    python benchmarks/ipc_blocks.py [--timeout S] [--fd-timeout S] [--problems A,B] [--no-fd]
                                    [--quick] [--no-write]
    python benchmarks/ipc_blocks.py --optima [--fd-timeout S]     # rewrite optima.json
    python benchmarks/ipc_blocks.py --convert DIR                 # scenes from DIR/*.pddl

``--timeout``: secplan's limit per problem (default 10 s); ``--fd-timeout``: FD's (default
120 s). ``--quick``: the 4-block problems only, 5 s / 20 s, FD skipped where it is not
installed, nothing written (CI runs it so the script cannot rot).
"""

from __future__ import annotations

import argparse
import inspect
import json
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

import _fd  # noqa: E402
from _report import command_line, machine_line, write_results, write_section  # noqa: E402
from secplan.errors import InputError  # noqa: E402

DATA = ROOT / "benchmarks" / "data" / "ipc-blocks"
OPTIMA = DATA / "optima.json"
DOMAIN = DATA / "domain.pddl"
SOURCE_NOTE = "Source: github.com/aibasel/downward-benchmarks, blocks/ (commit e21d49c)."


def problem_names(folder: Path = DATA) -> list[str]:
    """The problems of ``folder``, by blocks then index (4-0, 4-1, ..., 17-0)."""
    def order(p: Path) -> tuple[int, ...]:
        return tuple(int(x) for x in re.findall(r"\d+", p.stem))

    return [p.stem for p in sorted(folder.glob("probBLOCKS-*.pddl"), key=order)]


def load_optima() -> dict[str, int | None]:
    """Optimal plan lengths in moves (None where no optimal planner finished)."""
    if not OPTIMA.exists():
        return {}
    data = json.loads(OPTIMA.read_text())
    return {name: rec.get("moves") for name, rec in data["problems"].items()}


# ------------------------------------------------------------------------------ secplan
def plan_kwargs(blocks: int, timeout: float, max_nodes: int | None) -> tuple[dict, str]:
    """Explicit limits for :func:`secplan.plan` and the ranking in force.

    The depth limit is 2 x blocks, which never cuts an optimal plan (every block to the
    table, then every tower built: at most 2 moves per block). ``rank="length"`` is passed
    where the planner has the parameter; without it the ranking is (length, changes), whose
    plans are length-optimal too."""
    from secplan.sec.planner import plan

    kw = {"max_depth": 2 * blocks, "max_nodes": max_nodes, "timeout": timeout}
    if "rank" in inspect.signature(plan).parameters:
        kw["rank"] = "length"
        return kw, "length"
    return kw, "length,changes (the planner has no rank parameter)"


def replay(scene, steps, goal_pairs) -> list[str]:
    """Problems of a secplan plan: every step applied again through the engine from the
    initial scene (all layers) must give the step's successor, and the final scene must hold
    every ``(x, y)`` of the PDDL goal as ``x on y``. Empty when the plan is valid."""
    from secplan.sec.engine import try_action
    from secplan.sec.scene import describe
    from secplan.sec.state import Analysis

    world, state, out = scene.world, scene.state, []
    for k, step in enumerate(steps, 1):
        index = {n: i for i, n in enumerate(world.all_names(state))}
        args = {r: index[step.args[r]] for r in step.action.args}
        res = try_action(step.action, world, state, Analysis(state, world.supports), args)
        if not res.ok:
            return out + [f"step {k} {step.label()}: {res.denial}"]
        if res.state != step.after:
            out.append(f"step {k} {step.label()}: the engine gives another successor")
        state = res.state
    on = {tuple(p) for p in describe(world, state)["on"]}
    missing = [f"on({x}, {y})" for x, y in goal_pairs if (x, y) not in on]
    if missing:
        out.append("the final scene lacks " + ", ".join(missing))
    return out


def run_secplan(name: str, onto, timeout: float, max_nodes: int | None) -> dict:
    from secplan.sec.blocksworld import read_problem
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene

    problem = read_problem(DATA / f"{name}.pddl")
    scene = load_scene(DATA / f"{name}.yaml")
    kw, _rank = plan_kwargs(len(problem.blocks), timeout, max_nodes)
    t0 = time.perf_counter()
    r = plan(scene, scene.goal, onto, **kw)
    wall = time.perf_counter() - t0
    row = {"status": str(r.status), "limit": r.limit, "wall_s": wall, "expanded": r.expanded,
           "generated": r.generated, "optimal": r.optimal, "bound": r.bound, "length": None}
    if r.solved:
        row["length"] = len(r.plan)
        row["actions"] = sorted({s.action.id for s in r.plan})
        row["plan"] = [s.label() for s in r.plan]
        row["problems"] = replay(scene, r.plan, problem.goal)
    return row


def run_fd(name: str, timeout: float) -> dict:
    r = _fd.run(DOMAIN, DATA / f"{name}.pddl", timeout=timeout)
    if r.get("plan") is not None:
        r["plan"] = [" ".join(s) for s in r["plan"]]
    r["moves"] = r["length"] // 2 if r["status"] == "solved" else None
    return r


# ------------------------------------------------------------------------------ the table
def agreement(sp: dict, fd: dict | None, opt: int | None) -> str:
    """One word on the lengths: ``agree`` when everything known matches, otherwise what
    differs (``secplan +2``: two moves over the optimum, or over FD's where the optimum is
    unknown; ``FD only`` / ``neither``: who found a plan; ``invalid``: the replay failed)."""
    if sp.get("problems"):
        return "invalid"
    fd_moves = fd["moves"] if fd is not None and fd["status"] == "solved" else None
    notes = []
    if fd_moves is not None and opt is not None and fd_moves != opt:
        notes.append(f"FD {fd_moves - opt:+d} vs optimum")
    if sp["length"] is None:
        return "; ".join(["FD only" if fd_moves is not None else "neither", *notes])
    ref = opt if opt is not None else fd_moves
    if ref is None:
        return "secplan only"
    if sp["length"] != ref:
        notes.append(f"secplan {sp['length'] - ref:+d}" + ("" if opt is not None else " vs FD"))
    return "; ".join(notes) or "agree"


def fmt_s(x: float | None) -> str:
    return "-" if x is None else (f"{x:.2f}" if x < 100 else f"{x:.0f}")


def secplan_cell(sp: dict) -> str:
    if sp["length"] is not None:
        return str(sp["length"])
    return f"{sp['status']}" + (f" ({sp['limit']})" if sp.get("limit") else "")


def fd_cell(fd: dict | None) -> str:
    if fd is None:
        return "not run"
    if fd["status"] == "solved":
        return f"{fd['moves']} ({fd['length']})"
    return fd["status"]


def row_line(r: dict) -> str:
    sp, fd = r["secplan"], r["fd"]
    ratio = (f"{fd['wall_s'] / sp['wall_s']:.2f}x" if fd and fd["status"] == "solved"
             and sp["length"] is not None else "-")
    return (f"| {r['problem']} | {r['blocks']} | {r['optimum'] if r['optimum'] is not None else 'unknown'} | "
            f"{secplan_cell(sp)} | {sp['expanded']:,} | {fmt_s(sp['wall_s'])} | {fd_cell(fd)} | "
            f"{'-' if not fd or fd.get('expanded') is None else format(fd['expanded'], ',')} | "
            f"{fmt_s(fd['wall_s']) if fd else '-'} | {ratio} | {r['agreement']} |")


def summary(rows: list[dict], with_fd: bool) -> dict:
    sp_solved = [r for r in rows if r["secplan"]["length"] is not None and not r["secplan"].get("problems")]
    out = {"problems": len(rows), "secplan_solved": len(sp_solved),
           "secplan_optimal": sum(r["optimum"] is not None and r["secplan"]["length"] == r["optimum"]
                                  for r in sp_solved),
           "secplan_invalid": sum(bool(r["secplan"].get("problems")) for r in rows),
           "optimum_known": sum(r["optimum"] is not None for r in rows),
           "secplan_under_10s": sum(r["secplan"]["wall_s"] < 10 for r in sp_solved),
           "secplan_expanded_within_20x": sum(r["secplan"]["expanded"] <= 20 * r["secplan"]["length"]
                                              for r in sp_solved)}
    if with_fd:
        fd_solved = [r for r in rows if r["fd"] and r["fd"]["status"] == "solved"]
        both = [r for r in sp_solved if r in fd_solved]
        out.update({"fd_solved": len(fd_solved),
                    "fd_optimal": sum(r["optimum"] is not None and r["fd"]["moves"] == r["optimum"]
                                      for r in fd_solved),
                    "both_solved": len(both),
                    "both_secplan_wall_s": sum(r["secplan"]["wall_s"] for r in both),
                    "both_fd_wall_s": sum(r["fd"]["wall_s"] for r in both)})
        out["both_ratio_fd_over_secplan"] = (out["both_fd_wall_s"] / out["both_secplan_wall_s"]
                                             if both else None)
    return out


def summary_lines(s: dict, with_fd: bool) -> list[str]:
    lines = [f"- solved by secplan: **{s['secplan_solved']} of {s['problems']}** "
             f"(a valid plan, replayed through the engine; {s['secplan_invalid']} invalid)",
             f"- optimal (secplan's length = the optimum, known for {s['optimum_known']}): "
             f"**{s['secplan_optimal']}**",
             f"- secplan solved in < 10 s: {s['secplan_under_10s']}; expanded <= 20 x plan "
             f"length: {s['secplan_expanded_within_20x']}"]
    if with_fd:
        ratio = s["both_ratio_fd_over_secplan"]
        lines += [f"- solved by FD A*+LM-cut: **{s['fd_solved']} of {s['problems']}** "
                  f"({s['fd_optimal']} at the known optimum)",
                  f"- both solve {s['both_solved']}: summed wall secplan "
                  f"{s['both_secplan_wall_s']:.2f} s, FD {s['both_fd_wall_s']:.2f} s, "
                  f"FD / secplan = **{'-' if ratio is None else f'{ratio:.2f}x'}** "
                  "(target: >= 10x)"]
    return lines


# ------------------------------------------------------------------------------ optima
def write_optima(names: list[str], timeout: float) -> None:
    """Prove the optimum of each problem with an optimal planner and record it in optima.json
    (after each problem, atomically; other problems' entries are kept): SymK's bidirectional
    symbolic search (``sym_bd()``) within ``timeout``, FD A*+LM-cut (at most 60 s more) where
    SymK does not finish; a problem neither finishes is ``null``."""
    from secplan.atomic import write_text

    old = json.loads(OPTIMA.read_text())["problems"] if OPTIMA.exists() else {}
    for name in names:
        rec: dict = {"length_4op": None, "moves": None, "by": None,
                     "tried": f"symk {_fd.SYMK_BD} {timeout:g} s, fast-downward {_fd.LMCUT} "
                              f"{min(timeout, 60.0):g} s"}
        for planner, search, limit in (("symk", _fd.SYMK_BD, timeout),
                                       ("fast-downward", _fd.LMCUT, min(timeout, 60.0))):
            r = _fd.run(DOMAIN, DATA / f"{name}.pddl", search=search, timeout=limit,
                        planner=planner)
            print(f"  {name}: {planner} {search}: {r['status']} "
                  f"{r.get('length') if r['status'] == 'solved' else ''} ({r['wall_s'] or 0:.1f} s)",
                  flush=True)
            if r["status"] == "solved":
                rec = {"length_4op": r["length"], "moves": r["length"] // 2,
                       "by": f"{planner} --search {search!r} ({r['wall_s']:.1f} s wall)",
                       "machine": machine_line()}
                break
        old[name] = rec
        order = {n: k for k, n in enumerate(problem_names())}
        data = {"source": "computed by `python benchmarks/ipc_blocks.py --optima` with the "
                          "optimal planners up-symk (sym_bd) and up-fast-downward "
                          "(astar(lmcut())) bundle, on the 4-operator PDDL; moves = length_4op "
                          "/ 2; null: no planner finished within the limits in 'tried'",
                "problems": dict(sorted(old.items(), key=lambda kv: order.get(kv[0], 10**6)))}
        write_text(OPTIMA, json.dumps(data, indent=1) + "\n")
    print(f"wrote {OPTIMA.relative_to(ROOT)}")


# ------------------------------------------------------------------------------ main
def positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected seconds > 0, got {text!r}")
    return v


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--timeout", type=positive, default=None, metavar="S",
                    help="secplan's time limit per problem (default 10; quick 5)")
    ap.add_argument("--fd-timeout", type=positive, default=None, metavar="S",
                    help="Fast Downward's wall limit per problem (default 120; quick 20)")
    ap.add_argument("--max-nodes", type=int, default=None, metavar="N",
                    help="secplan's expanded-node limit (default: none, the time limit rules)")
    ap.add_argument("--problems", metavar="NAME[,NAME...]", help="only these problems")
    ap.add_argument("--no-fd", action="store_true", help="skip Fast Downward")
    ap.add_argument("--quick", action="store_true", help="the 4-block problems, short limits, "
                    "nothing written")
    ap.add_argument("--no-write", action="store_true", help="print only")
    ap.add_argument("--optima", action="store_true", help="prove the optima and rewrite optima.json")
    ap.add_argument("--convert", metavar="DIR", help="convert DIR/probBLOCKS-*.pddl to scenes in "
                    "benchmarks/data/ipc-blocks and stop")
    args = ap.parse_args(argv)
    try:
        return run(args)
    except InputError as exc:
        print(f"ipc_blocks.py: error: {exc}", file=sys.stderr)
        return 2


def run(args) -> int:
    if args.convert:
        from secplan.sec.blocksworld import convert_folder

        if not Path(args.convert).is_dir():
            raise InputError(f"--convert: {args.convert} is not a folder")
        out = convert_folder(args.convert, DATA, source_note=SOURCE_NOTE)
        print(f"wrote {len(out)} scenes to {DATA.relative_to(ROOT)}")
        return 0
    if args.max_nodes is not None and args.max_nodes < 1:
        raise InputError(f"--max-nodes: expected a positive number, got {args.max_nodes}")
    names = problem_names()
    if not names:
        raise InputError(f"{DATA}: no probBLOCKS-*.pddl files")
    if args.problems:
        wanted = [n.strip() for n in args.problems.split(",")]
        unknown = [n for n in wanted if n not in names]
        if unknown or not all(wanted):
            raise InputError(f"--problems: unknown problem {unknown[0] if unknown else ''!r}; "
                             f"choose from {names[0]} ... {names[-1]}")
        names = wanted
    elif args.quick:
        names = [n for n in names if n.startswith("probBLOCKS-4-")]
    timeout = args.timeout or (5.0 if args.quick else 10.0)
    fd_timeout = args.fd_timeout or (20.0 if args.quick else 120.0)
    if args.optima:
        write_optima(names, args.fd_timeout or 240.0)
        return 0
    with_fd = not args.no_fd and not (args.quick and _fd.driver() is None)
    write = not (args.quick or args.no_write)

    from secplan.progress import counter
    from secplan.sec.ontology import load_ontology

    onto = load_ontology()
    optima = load_optima()
    _kw, rank = plan_kwargs(1, timeout, args.max_nodes)
    head = ["| problem | blocks | optimum (moves) | secplan moves | secplan expanded | "
            "secplan wall s | FD moves (4-op) | FD expanded | FD wall s | FD / secplan wall | "
            "agreement |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    print(f"IPC-2000 Blocksworld: {len(names)} problems, secplan {timeout:g} s (ranking "
          f"{rank}), FD A*+LM-cut " + (f"{fd_timeout:g} s" if with_fd else "not run"))
    print("\n".join(head), flush=True)
    rows = []
    with counter("IPC Blocksworld", len(names)) as advance:
        for name in names:
            advance(0, item=name)
            sp = run_secplan(name, onto, timeout, args.max_nodes)
            fd = run_fd(name, fd_timeout) if with_fd else None
            blocks = int(re.findall(r"\d+", name)[0])
            row = {"problem": name, "blocks": blocks, "optimum": optima.get(name),
                   "secplan": sp, "fd": fd}
            row["agreement"] = agreement(sp, fd, row["optimum"])
            rows.append(row)
            print(row_line(row), flush=True)
            advance(1, item=name)
    s = summary(rows, with_fd)
    lines = summary_lines(s, with_fd)
    print("\n".join(lines))
    invalid = [(r["problem"], r["secplan"]["problems"]) for r in rows if r["secplan"].get("problems")]
    for name, probs in invalid:
        print(f"INVALID secplan plan on {name}: {'; '.join(probs)}", file=sys.stderr)
    if not write:
        return 1 if invalid else 0
    settings = {"secplan_timeout_s": timeout, "fd_timeout_s": fd_timeout if with_fd else None,
                "max_nodes": args.max_nodes, "rank": rank, "fd_search": _fd.LMCUT}
    write_results("ipc_blocks", {"settings": settings, "summary": s, "rows": rows})
    md = ["## IPC-2000 Blocksworld (`benchmarks/ipc_blocks.py`)", "",
          f"Machine: {machine_line()}.", f"Command: `{command_line()}`. Raw rows (plans "
          "included): `docs/results/ipc_blocks.json`.", "",
          "The 35 problems of IPC-2000 Blocksworld track 1 (`benchmarks/data/ipc-blocks`, "
          "from the downward-benchmarks collection), converted to scenes with relational "
          "goals. secplan: in-process `secplan.plan(scene, goal, ontology)`, ranking "
          f"{rank}, {timeout:g} s per problem, depth limit 2 x blocks (never below an "
          "optimum), every plan replayed through the engine and its final scene checked "
          "against the PDDL goal. FD: Fast Downward `--search \"astar(lmcut())\"` on the "
          "original 4-operator PDDL, " + (f"{fd_timeout:g} s wall per problem (driver, "
          "translation and search)" if with_fd else "not run") + ". Moves: one secplan "
          "action per pick-up + put-down (or unstack + stack) pair, so FD's moves are its "
          "plan length / 2 (in brackets). Optimum: `benchmarks/data/ipc-blocks/optima.json` "
          "(each proved by an optimal planner; `unknown` where none finished). Wall times "
          "are one run each.", "", *head, *map(row_line, rows), "", *lines]
    write_section("ipc_blocks", "\n".join(md))
    print("wrote docs/benchmarks.md (section ipc_blocks) and docs/results/ipc_blocks.json")
    return 1 if invalid else 0


if __name__ == "__main__":
    sys.exit(main())
