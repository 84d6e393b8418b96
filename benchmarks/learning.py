"""Learning benchmark (issue 28): the ontology learned from kinematic play, scored.

1. **play** ``--episodes`` episodes in the kinematic cell (:mod:`secplan.robot.play`, seeds
   drawn from ``--seed`` into 10**9..2*10**9: apart from every seed a test or benchmark
   plans on) and **learn** from them (:func:`secplan.sec.learn.model.learn`);
2. **Table 3.1**: the templates of its 26 actions recovered exactly (every SEC row equal to
   the shipped template's, rows as unordered role pairs), and the same template after the
   normal form both sides get (:func:`secplan.sec.learn.compare.same_template`: the release
   merged with the last object change, ``*`` matches any symbol; docs/learning.md);
3. **Table 3.3**: its 180 precondition cells (main and the second argument, structures 1-3,
   ``/work/shared/reference/tables.yaml`` or ``--tables``) equal to the learned marks;
4. **soundness on a held-out suite**: on every state of ``--held-out`` generated problems
   (suite seed ``HELD_OUT_SEED``), every learned action with every argument assignment that
   its learned precondition allows - how many the shipped ontology forbids (target 0);
5. **plans**: the learned ontology alone (``--ontology-base``) against the shipped one on
   the four thesis scenarios and a generated suite (seed ``SUITE_SEED``): equal plans
   (same actions, same arguments) / both without a plan / different;
6. **macq** (the peer, when installed: ``pip install -e '.[learn]'``): its Observer on the same
   instances, scored on Table 3.3 the same way (``benchmarks/_macq_peer.py``);
7. **learning curve**: 2, 3 and 6 on the first k episodes.

Writes the ``learning`` section of docs/benchmarks.md and docs/results/learning.json (not
with ``--quick``/``--no-write``).

    .venv/bin/python benchmarks/learning.py                      # 300 episodes (a few minutes)
    .venv/bin/python benchmarks/learning.py --quick              # smoke run, nothing written
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import yaml  # noqa: E402
from _report import command_line, machine_line, write_section  # noqa: E402
from secplan.atomic import write_text  # noqa: E402
from secplan.sec.ontology import load_ontology  # noqa: E402

RESULTS = ROOT / "docs" / "results" / "learning.json"
TABLES = Path("/work/shared/reference/tables.yaml")
SCENARIOS = ["push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber"]
PLAY_SEED = 28
SUITE_SEED = 2028
HELD_OUT_SEED = 3028
CURVE = (25, 50, 100, 200, 300, 400)


def score(insts, shipped, tables):
    """Learned result, Table 3.1 and Table 3.3 scores for a list of instances."""
    from secplan.sec.learn.compare import table_3_1, table_3_3
    from secplan.sec.learn.model import learn

    res = learn(insts, shipped)
    onto = res.ontology()
    t31 = table_3_1(shipped, onto, tables["atomic_actions"])
    t33 = table_3_3(onto, shipped, tables["structure_preconditions"])
    return res, onto, t31, t33


def macq_score(res, shipped, tables) -> dict | None:
    """macq's Observer on the same instances, Table 3.3 (None without macq)."""
    import _macq_peer

    if not _macq_peer.available():
        return None
    pre = _macq_peer.observer_model(res.templates)
    return _macq_peer.table_3_3(pre, shipped, tables["structure_preconditions"])


def held_out(learned, shipped, n: int) -> dict:
    """Argument assignments the learned ontology allows and the shipped one forbids, on the
    start states of ``n`` generated problems (none of them seen in play)."""
    from secplan.sec.engine import try_action
    from secplan.sec.generate import suite
    from secplan.sec.scene import scene_from_dict
    from secplan.sec.state import Analysis

    allowed = violations = 0
    examples = []
    for name, g in suite(n, HELD_OUT_SEED):
        s = scene_from_dict(g.scene, source=name)
        world, st = s.world, s.state
        an = Analysis(st, world.supports)
        present = [i for i in range(world.n) if not st.absent >> i & 1]
        for la in learned:
            truth = shipped.get(la.id)
            for combo in itertools.permutations(present, len(la.args)):
                args = dict(zip(la.args, combo))
                if not try_action(la, world, st, an, args, simulate=False, explain=False).ok:
                    continue
                allowed += 1
                if not try_action(truth, world, st, an, args, simulate=False, explain=False).ok:
                    violations += 1
                    if len(examples) < 5:
                        examples.append(f"{name}: {la.id}"
                                        f"({', '.join(world.names[i] for i in combo)})")
    return {"problems": n, "allowed": allowed, "violations": violations, "examples": examples}


def plans(learned_path: Path, shipped, n_suite: int, timeout: float) -> dict:
    """Plans of the learned ontology alone against the shipped one's."""
    from secplan.sec.generate import suite
    from secplan.sec.planner import plan
    from secplan.sec.scene import load_scene, scene_from_dict

    learned = load_ontology(base=learned_path)

    def one(scene, goal) -> tuple[str, str]:
        out = []
        for onto in (shipped, learned):
            try:
                r = plan(scene, goal, onto, timeout=timeout)
                out.append(" ; ".join(s.label() for s in r.plan) if r.solved else f"<{r.status}>")
            except Exception as exc:  # a goal the learned ontology lacks an action for
                out.append(f"<{type(exc).__name__}: {str(exc)[:60]}>")
        return out[0], out[1]

    rows = []
    for name in SCENARIOS:
        s = load_scene(ROOT / "examples" / f"{name}.yaml")
        a, b = one(s, s.goal)
        rows.append({"problem": name, "shipped": a, "learned": b, "equal": a == b})
    scen_equal = sum(r["equal"] for r in rows)
    suite_rows = []
    for name, g in suite(n_suite, SUITE_SEED):
        s = scene_from_dict(g.scene, source=name)
        a, b = one(s, g.goal)
        suite_rows.append({"problem": name, "shipped": a, "learned": b, "equal": a == b})
    return {"scenarios": rows, "scenarios_equal": scen_equal,
            "suite": suite_rows, "suite_equal": sum(r["equal"] for r in suite_rows)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--episodes", type=int, default=300)
    ap.add_argument("--seed", type=int, default=PLAY_SEED, help="play seed")
    ap.add_argument("--steps", type=int, default=8)
    ap.add_argument("--suite", type=int, default=200, help="generated planning problems")
    ap.add_argument("--held-out", type=int, default=40, help="held-out problems for soundness")
    ap.add_argument("--tables", type=Path, default=TABLES)
    ap.add_argument("--quick", action="store_true", help="smoke run: tiny sizes, nothing written")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    if args.quick:
        args.episodes, args.steps, args.suite, args.held_out = 8, 4, 4, 2
    from secplan.robot.play import episode_seeds, play
    from secplan.sec.learn.compare import diff
    from secplan.sec.learn.traces import instances

    tables = yaml.safe_load(args.tables.read_text(encoding="utf-8"))
    shipped = load_ontology()
    t0 = time.perf_counter()
    episodes = [json.loads(s) for s in play(episode_seeds(args.seed, args.episodes), shipped,
                                            steps=args.steps, tries=6)]
    t_play = time.perf_counter() - t0
    t0 = time.perf_counter()
    insts = list(instances(episodes))
    res, onto, t31, t33 = score(insts, shipped, tables)
    t_learn = time.perf_counter() - t0
    print(f"play {args.episodes} episodes: {t_play:.1f} s; learn: {t_learn:.1f} s; "
          f"{res.instances} successful instances, {res.failed} failed attempts")
    print(f"Table 3.1 templates exact: {t31['exact']}/{t31['total']}; the same template "
          f"(normal form, * as any): {t31['same']}/{t31['total']}")
    print(f"Table 3.3 cells equal: {t33['equal']}/{t33['total']}")
    mq = macq_score(res, shipped, tables)
    print("macq Observer, Table 3.3 cells equal: "
          + (f"{mq['equal']}/{mq['total']}" if mq else "not run (pip install -e '.[learn]')"))
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "learned.yaml"
        path.write_text(res.yaml_text(), encoding="utf-8")
        pl = plans(path, shipped, args.suite, timeout=10.0)
        learned_yaml = path.read_text(encoding="utf-8")
    print(f"plans equal: thesis scenarios {pl['scenarios_equal']}/{len(SCENARIOS)}, "
          f"suite {pl['suite_equal']}/{args.suite}")
    ho = held_out(onto, shipped, args.held_out)
    print(f"held-out soundness: {ho['violations']} of {ho['allowed']} allowed assignments "
          f"forbidden by the shipped ontology ({args.held_out} problems)")
    curve = []
    by_episode = {}
    for inst in insts:
        by_episode.setdefault(inst.episode, []).append(inst)
    for k in [c for c in CURVE if c < args.episodes] + [args.episodes]:
        sub = [i for e in range(k) for i in by_episode.get(e, [])]
        r_k, _o, a, b = score(sub, shipped, tables)
        m = macq_score(r_k, shipped, tables)
        curve.append({"episodes": k, "templates_exact": a["exact"], "templates_same": a["same"],
                      "templates": a["total"],
                      "cells_equal": b["equal"], "cells": b["total"],
                      "macq_cells_equal": m["equal"] if m else None})
        print(f"  curve {k:>4} episodes: templates {a['exact']}/{a['total']} exact, "
              f"{a['same']}/{a['total']} same, "
              f"cells {b['equal']}/{b['total']}"
              + (f", macq cells {m['equal']}/{m['total']}" if m else ""))
    if args.quick or args.no_write:
        return 0
    cells = [vars(c) for c in diff(shipped, onto)]
    raw = {"episodes": args.episodes, "seed": args.seed, "steps": args.steps,
           "play_s": t_play, "learn_s": t_learn, "instances": res.instances,
           "failed": res.failed, "table_3_1": t31, "table_3_3": t33, "plans": pl,
           "held_out": ho, "curve": curve, "macq": mq, "differences": cells,
           "left_out": res.left_out,
           "templates": [{"template": t.name, "instances": t.size, "agree": t.agree,
                          "failed": res.conditions[t.name].failures,
                          "unexplained": res.conditions[t.name].unexplained}
                         for t in res.templates],
           "learned_ontology": learned_yaml}
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    write_text(RESULTS, json.dumps(raw, indent=1) + "\n")
    write_section("learning", markdown(raw, args))
    return 0


def recognition_row() -> str:
    """The learned templates' recognition of perceived executions, from the last run of
    benchmarks/recognition.py (docs/results/recognition.json), as a row of the table."""
    path = ROOT / "docs" / "results" / "recognition.json"
    try:
        rec = json.loads(path.read_text(encoding="utf-8"))
        rows, learn = rec["rows"], rec["learned"]
        n = len(rows)
        exact = sum(r["learned"]["predicted"] == r["action"] for r in rows)
        tied = sum(r["learned"]["predicted"] == r["action"] or r["action"] in r["learned"]["ties"]
                   for r in rows)
    except (OSError, ValueError, KeyError, TypeError):
        return "| recognition of perceived executions, learned templates | not run | >= 90 % exact |"
    return (f"| recognition of perceived executions, learned templates (section `recognition`: "
            f"{learn['episodes']} episodes, play seed {learn['seed']}) | exact {exact}/{n}, up to "
            f"identical templates {tied}/{n} (exact at most {learn['exact_bound']['learned']}/{n} "
            "from a SEC) | >= 90 % exact |")


def markdown(raw: dict, args) -> str:
    t31, t33, pl, ho = raw["table_3_1"], raw["table_3_3"], raw["plans"], raw["held_out"]
    pct = lambda a, b: f"{100 * a / b:.0f} %" if b else "-"  # noqa: E731
    md = ["## Learning the ontology from play (`benchmarks/learning.py`)", "",
          f"Machine: {machine_line()} (shared with other jobs: timings are rough).",
          f"Command: `{command_line()}`. Raw results and the learned ontology: "
          "`docs/results/learning.json`. Method: docs/learning.md.", "",
          f"Kinematic play: {raw['episodes']} episodes (play seed {raw['seed']}, up to "
          f"{raw['steps']} actions an episode), {raw['play_s']:.0f} s; learning "
          f"{raw['learn_s']:.0f} s; {raw['instances']} successful instances, {raw['failed']} "
          "failed attempts.", "",
          "| measure | result | target |", "|---|---|---|",
          f"| Table 3.1 templates: the same template (normal form, `*` as any; "
          f"docs/learning.md) | {t31['same']}/{t31['total']} "
          f"({pct(t31['same'], t31['total'])}) | >= 90 % |",
          f"| Table 3.1 templates: every symbol equal (no normal form) | "
          f"{t31['exact']}/{t31['total']} ({pct(t31['exact'], t31['total'])}) | - |",
          f"| Table 3.3 precondition cells equal | {t33['equal']}/{t33['total']} "
          f"({pct(t33['equal'], t33['total'])}) | >= 90 % |",
          f"| held-out suite ({ho['problems']} problems): learned allows, shipped forbids | "
          f"{ho['violations']} of {ho['allowed']} | 0 |",
          f"| plans equal, thesis scenarios | {pl['scenarios_equal']}/{len(pl['scenarios'])} | 4/4 |",
          f"| plans equal, generated suite (seed {SUITE_SEED}) | {pl['suite_equal']}/"
          f"{len(pl['suite'])} ({pct(pl['suite_equal'], len(pl['suite']))}) | >= 95 % |",
          "| pybullet play, perceived keyframes | not run | >= 80 % |",
          recognition_row(),
          "| macq Observer on the same instances, Table 3.3 cells equal | "
          + (f"{raw['macq']['equal']}/{raw['macq']['total']} "
             f"({pct(raw['macq']['equal'], raw['macq']['total'])})" if raw["macq"] else "not run")
          + f" (secplan: {t33['equal']}/{t33['total']}) | secplan ahead |", "",
          "macq (0.3.11, `pip install -e '.[learn]'`): the same successful instances as one-step "
          "state traces with role-relative fluents (structures of each argument role, touching "
          "role pairs; `benchmarks/_macq_peer.py`); Observer learns a STRIPS precondition (a "
          "conjunction of true fluents), scored on the same cells. ARMS, LOCM and SLAF need "
          "inputs these traces do not have and were not run; macq learns no SEC templates, so "
          "Table 3.1 has no macq column.", "",
          "### Learning curve", "",
          "| episodes | templates the same | templates symbol-equal | Table 3.3 cells equal "
          "| macq Observer cells equal |",
          "|---|---|---|---|---|"]
    for c in raw["curve"]:
        md.append(f"| {c['episodes']} | {c['templates_same']}/{c['templates']} | "
                  f"{c['templates_exact']}/{c['templates']} | "
                  f"{c['cells_equal']}/{c['cells']} | "
                  f"{c['macq_cells_equal'] if c['macq_cells_equal'] is not None else '-'} |")
    md += ["", "### Templates not recovered exactly", "",
           "(*same*: equal after the normal form; the others differ in rows or symbols.)", ""]
    for r in t31["rows"]:
        if not r["exact"]:
            d = [f"`{c['field']}` shipped {c['shipped']}, learned {c['learned']}"
                 for c in raw["differences"] if c["action"] == r["action"] and c["field"].startswith(("sec", "*"))]
            md.append(f"- {r['nr']} {r['action']} ({'same' if r['same'] else 'differs'}): "
                      + "; ".join(d))
    md += ["", "### Thesis scenarios", "", "| scenario | shipped | learned |", "|---|---|---|"]
    for r in pl["scenarios"]:
        md.append(f"| {r['problem']} | {r['shipped']} | {r['learned']} |")
    bad = [r for r in pl["suite"] if not r["equal"]]
    if bad:
        md += ["", f"Suite problems whose plans differ (first 10 of {len(bad)}):", ""]
        md += [f"- {r['problem']}: shipped `{r['shipped'][:80]}`, learned `{r['learned'][:80]}`"
               for r in bad[:10]]
    return "\n".join(md) + "\n"


if __name__ == "__main__":
    raise SystemExit(main())
