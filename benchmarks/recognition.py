"""Recognition benchmark: actions executed by the simulated arm, recognised from *perceived* SECs.

For every ontology action (or ``--actions``) and every noise seed: the pybullet cell's KUKA
arm executes the action's movement primitives in its canonical scene
(:func:`secplan.robot.recognition.canonical_scene`); before and after every primitive the
three RGB-D cameras are rendered, their depth gets Kinect/Xtion-like noise (``--noise``
scales it, 3 % dropouts) and is back-projected into per-object clouds, and
:func:`secplan.geometry.perceive` turns the clouds into touching relations - one perceived
keyframe (:func:`secplan.robot.recognition.perceived_keyframe`). The perceived SEC is then
ranked by :func:`secplan.sec.matching.recognize` against the whole ontology; the first
reading is the prediction ("none" when no action matches, "failed" when the arm or the
perception gave up).

Unlike the self-consistency figure of ``benchmarks/robot.py`` (keyframes from the cell's
bookkeeping), nothing here hands the matcher the relations: they are measured.

The same perceived SECs are also ranked against the **learned** ontology alone (issue 28;
docs/learning.md): learned from ``--learn-episodes`` episodes of kinematic play, play seed
``--learn-seed`` (episode seeds 10**9..2*10**9, the scenes of the generators; the recognised
executions run in the canonical scenes, which play never draws), with the settings of
``benchmarks/learning.py``, so it is the ontology that benchmark scores. An action play never
carried out is not in it and cannot be ranked first.

Prints a summary and a confusion matrix; writes the ``recognition`` section of
docs/benchmarks.md and docs/results/recognition.json (not with ``--quick``/``--no-write``).

    .venv/bin/python benchmarks/recognition.py                  # all actions, seed 0 (~5 min on 2 cores)
    .venv/bin/python benchmarks/recognition.py --seeds 0 1 --noise 2
    .venv/bin/python benchmarks/recognition.py --quick          # smoke run: one action, nothing written
    .venv/bin/python benchmarks/recognition.py --learn-episodes 0   # the shipped ontology only
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from _report import command_line, machine_line, write_section
from secplan.sec.ontology import load_ontology

RESULTS = ROOT / "docs" / "results" / "recognition.json"
QUICK_ACTIONS = ["push_apart"]
#: play of the learned ontology: benchmarks/learning.py's defaults
LEARN_SEED, LEARN_EPISODES, LEARN_STEPS, LEARN_TRIES = 28, 300, 8, 6

#: the learned ontology the workers rank against too (set before the pool forks)
LEARNED = None


def learned_ontology(episodes: int, seed: int, shipped):
    """The ontology learned from ``episodes`` episodes of kinematic play (play seed ``seed``)."""
    from secplan.robot.play import episode_seeds, play
    from secplan.sec.learn.model import learn
    from secplan.sec.learn.traces import instances

    eps = [json.loads(line) for line in play(episode_seeds(seed, episodes), shipped,
                                             steps=LEARN_STEPS, tries=LEARN_TRIES)]
    return learn(list(instances(eps)), shipped).ontology()


def _ranked(frames, onto) -> dict:
    from secplan.sec.matching import recognize

    ranked = recognize(frames, onto)
    first = ranked[0] if ranked else None
    return {"predicted": first.action.id if first else "none",
            "label": first.label if first else None, "ties": list(first.ties) if first else []}


def one(job: tuple) -> dict:
    """Execute, perceive and recognise one action with one noise seed."""
    from secplan.robot.backend import ExecutionError
    from secplan.robot.recognition import record_perceived

    from secplan.errors import InputError

    aid, seed, noise = job
    onto = load_ontology()
    t = time.perf_counter()
    row = {"action": aid, "seed": seed}
    try:
        frames = record_perceived(onto.get(aid), noise=noise, seed=seed)
    except (ExecutionError, InputError) as exc:
        row.update(predicted="failed", label=None, ties=[], reason=str(exc))
        if LEARNED is not None:
            row["learned"] = {"predicted": "failed", "label": None, "ties": []}
    else:
        row.update(_ranked(frames, onto), keyframes=len(frames))
        if LEARNED is not None:
            row["learned"] = _ranked(frames, LEARNED)
    row["seconds"] = round(time.perf_counter() - t, 2)
    return row


def confusion(rows: list[dict], order: list[str]) -> tuple[list[str], dict]:
    """Predicted columns (those that occur, in ontology order, then none/failed) and counts."""
    seen = {r["predicted"] for r in rows}
    cols = [a for a in order if a in seen] + [c for c in ("none", "failed") if c in seen]
    counts: dict = {}
    for r in rows:
        counts[(r["action"], r["predicted"])] = counts.get((r["action"], r["predicted"]), 0) + 1
    return cols, counts


def report(rows: list[dict], order: list[str], number: dict, args) -> str:
    n = len(rows)
    exact = sum(r["predicted"] == r["action"] for r in rows)
    tied = sum(r["predicted"] == r["action"] or r["action"] in r["ties"] for r in rows)
    failed = sum(r["predicted"] == "failed" for r in rows)
    md = [f"{machine_line()}", "", f"Command: `{command_line()}`", "",
          f"Actions executed by the pybullet cell's arm in their canonical scenes, every keyframe "
          f"perceived through the three RGB-D cameras (depth noise {args.noise:g} x Xtion, 3 % "
          f"dropouts) and `secplan.geometry.perceive`; seeds {', '.join(map(str, args.seeds))}.", "",
          f"- exact action ranked first: {exact}/{n} = {100 * exact / n:.1f} %",
          f"- ranked first up to actions with an identical SEC template: {tied}/{n} = "
          f"{100 * tied / n:.1f} %",
          f"- not executed or not perceived (failed): {failed}/{n}", ""]
    cols, counts = confusion(rows, order)
    md += ["Confusion matrix (rows: executed action; columns: the action ranked first, by "
           "ontology number; `none`: no action matched):", "",
           "| executed \\ ranked first | " + " | ".join(
               str(number[c]) if c in number else c for c in cols) + " |",
           "|---|" + "---:|" * len(cols)]
    for a in order:
        if not any(r["action"] == a for r in rows):
            continue
        cells = [str(counts.get((a, c), "")) for c in cols]
        md.append(f"| {number[a]} {a} | " + " | ".join(cells) + " |")
    misses = [r for r in rows if r["predicted"] != r["action"]]
    if misses:
        md += ["", "| executed | seed | ranked first | tied with the executed action | reason |",
               "|---|---|---|---|---|"]
        for r in misses:
            md.append(f"| {r['action']} | {r['seed']} | {r['label'] or r['predicted']} | "
                      f"{'yes' if r['action'] in r['ties'] else 'no'} | {r.get('reason', '')} |")
    return "\n".join(md)


def _scores(rows: list[dict], key=lambda r: r) -> tuple[int, int]:
    """(executed action ranked first, ranked first up to an identical template)."""
    exact = sum(key(r)["predicted"] == r["action"] for r in rows)
    tied = sum(key(r)["predicted"] == r["action"] or r["action"] in key(r)["ties"] for r in rows)
    return exact, tied


def exact_bound(rows: list[dict], onto) -> int:
    """The most executions any SEC matcher can rank first exactly against ``onto``: one per
    set of executed actions whose templates are identical (rows as unordered role pairs)."""
    keys = set()
    for r in rows:
        a = onto.actions.get(r["action"])
        if a is not None:
            keys.add(frozenset((frozenset((x.a, x.b)), x.symbols) for x in a.rows))
    return len(keys)


def side_by_side(rows: list[dict], learned_ids: set[str], number: dict, learn: dict,
                 bounds: tuple[int, int]) -> str:
    """The shipped and the learned ontology on the same perceived SECs."""
    n = len(rows)
    have = [r for r in rows if r["action"] in learned_ids]
    pct = lambda a, b: f"{100 * a / b:.1f} %" if b else "-"  # noqa: E731
    se, st = _scores(rows)
    le, lt = _scores(rows, key=lambda r: r["learned"])
    he, ht = _scores(have, key=lambda r: r["learned"])
    hse, hst = _scores(have)
    md = ["### Shipped and learned templates side by side", "",
          f"The learned ontology: {len(learned_ids)} actions learned from {learn['episodes']} "
          f"episodes of kinematic play (play seed {learn['seed']}, {learn['steps']} steps, "
          f"{learn['tries']} tries: the settings of `benchmarks/learning.py`), ranked alone; the same "
          "perceived SECs as above.", "",
          "| executions | ontology | exact action ranked first | ranked first up to an "
          "identical template |", "|---|---|---|---|",
          f"| all {n} | shipped | {se}/{n} = {pct(se, n)} | {st}/{n} = {pct(st, n)} |",
          f"| all {n} | learned | {le}/{n} = {pct(le, n)} | {lt}/{n} = {pct(lt, n)} |",
          f"| the {len(have)} whose action was learned | shipped | {hse}/{len(have)} = "
          f"{pct(hse, len(have))} | {hst}/{len(have)} = {pct(hst, len(have))} |",
          f"| the {len(have)} whose action was learned | learned | {he}/{len(have)} = "
          f"{pct(he, len(have))} | {ht}/{len(have)} = {pct(ht, len(have))} |", "",
          f"At most {bounds[0]}/{n} (shipped) and {bounds[1]}/{n} (learned) executions can be "
          "ranked first exactly by any SEC matcher: one per set of executed actions with "
          "identical templates.", "",
          "Hand-only actions share one template (`hand-main N T N`) in both ontologies, so "
          "*exact* cannot tell them apart from a SEC (thesis Sec. 3.2.2: scratching \"is "
          "indistinguishable from the pushing action on the SEC domain\"); the last column "
          "counts a first rank tied with the executed action.", "",
          "| executed | shipped: ranked first | learned: ranked first | learned tied with "
          "the executed action |", "|---|---|---|---|"]
    for r in rows:
        lr = r["learned"]
        ok_s = r["predicted"] == r["action"] or r["action"] in r["ties"]
        ok_l = lr["predicted"] == r["action"] or r["action"] in lr["ties"]
        if ok_s and ok_l:
            continue
        why = "" if r["action"] in learned_ids else " (not learned)"
        md.append(f"| {number[r['action']]} {r['action']}{why} | {r['label'] or r['predicted']} "
                  f"| {lr['label'] or lr['predicted']} | {'yes' if ok_l else 'no'} |")
    if md[-1].startswith("|---"):
        md.append("| (every execution ranked first, up to ties, by both) | | | |")
    return "\n".join(md)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--actions", nargs="+", metavar="ID", help="ontology action ids (default: all)")
    ap.add_argument("--seeds", nargs="+", type=int, default=[0], help="noise seeds (default 0)")
    ap.add_argument("--noise", type=float, default=1.0, help="depth noise scale, 1 = Xtion-like")
    ap.add_argument("--jobs", type=int, default=2, help="executions at a time (default 2)")
    ap.add_argument("--learn-episodes", type=int, default=LEARN_EPISODES,
                    help=f"play episodes of the learned ontology (default {LEARN_EPISODES}; 0: "
                         "the shipped ontology only)")
    ap.add_argument("--learn-seed", type=int, default=LEARN_SEED,
                    help=f"play seed of the learned ontology (default {LEARN_SEED})")
    ap.add_argument("--no-write", action="store_true", help="print only")
    ap.add_argument("--quick", action="store_true", help="smoke run: one action; implies --no-write")
    args = ap.parse_args(argv)
    onto = load_ontology()
    order = [a.id for a in onto]
    number = {a.id: a.number for a in onto}
    if args.quick:
        args.actions, args.seeds, args.no_write, args.jobs = QUICK_ACTIONS, [0], True, 1
        args.learn_episodes = min(args.learn_episodes, 8)
    actions = args.actions or order
    unknown = [a for a in actions if a not in number]
    if unknown:
        ap.error(f"--actions: unknown action {unknown[0]!r}")
    if not (args.noise >= 0):
        ap.error("--noise: must be >= 0")
    if args.learn_episodes < 0:
        ap.error("--learn-episodes: must be >= 0")
    global LEARNED
    learn = {"episodes": args.learn_episodes, "seed": args.learn_seed, "steps": LEARN_STEPS,
             "tries": LEARN_TRIES}
    if args.learn_episodes:
        t = time.perf_counter()
        LEARNED = learned_ontology(args.learn_episodes, args.learn_seed, onto)
        learn.update(actions=[a.id for a in LEARNED], seconds=round(time.perf_counter() - t, 1))
    jobs = [(a, s, args.noise) for a in actions for s in args.seeds]
    t = time.perf_counter()
    if args.jobs > 1:
        with multiprocessing.get_context("fork").Pool(args.jobs) as pool:
            rows = pool.map(one, jobs, chunksize=1)
    else:
        rows = [one(j) for j in jobs]
    wall = time.perf_counter() - t
    md = report(rows, order, number, args) + f"\n\nWall time {wall:.0f} s ({args.jobs} job(s))."
    if LEARNED is not None:
        bounds = (exact_bound(rows, onto), exact_bound(rows, LEARNED))
        learn["exact_bound"] = {"shipped": bounds[0], "learned": bounds[1]}
        md += ("\n\n" + side_by_side(rows, set(learn["actions"]), number, learn, bounds)
               + f"\n\nLearning the ontology (play and learn): {learn['seconds']:.0f} s.")
    print(md)
    if not args.no_write:
        from secplan.atomic import write_text

        write_section("recognition", "## recognition\n\n" + md)
        write_text(RESULTS, json.dumps({"command": command_line(), "machine": machine_line(),
                                        "noise": args.noise, "learned": learn if LEARNED else None,
                                        "rows": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
