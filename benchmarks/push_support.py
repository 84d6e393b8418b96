"""Which plans change when pushes keep to their support (issue 18, docs/semantics.md "Pushes").

Plans every problem twice in the same run: with the built-in ontology, whose pushing actions
carry ``same_support`` role pairs, and with an overlay that clears those pairs (the semantics
before the field existed: a pushed object only had to touch main's support). Problems: the
thesis scenarios of examples/ (each with and without the knowledge rules), issue 18's scene
(tests/data/cup_on_board.yaml) and a generated suite (``secplan.sec.generate.suite``). Prints
and writes the ``push_support`` section of docs/benchmarks.md and docs/results/push_support.json.

    .venv/bin/python benchmarks/push_support.py            # thesis scenarios + 100 generated
    .venv/bin/python benchmarks/push_support.py --quick    # seconds: scenarios + 8 generated, no report
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

SCENARIOS = ["push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber",
             "kitchen_tray"]


def without_same_support(ontology) -> str:
    """An overlay that clears every action's ``same_support`` pairs (YAML text)."""
    ids = [a.id for a in ontology if a.same_support]
    return "actions:\n" + "".join(f"  - id: {i}\n    same_support: []\n" for i in ids)


def problems(n: int, seed: int, max_objects: int):
    """``(name, scene, goal, knowledge?)`` for the scenarios, issue 18's scene and the suite."""
    from secplan.sec.generate import suite
    from secplan.sec.scene import load_scene, scene_from_dict

    out = []
    for name in SCENARIOS:
        scene = load_scene(ROOT / "examples" / f"{name}.yaml")
        for kn in (False, True):
            out.append((name + (" --knowledge" if kn else ""), scene, scene.goal, kn))
    issue = load_scene(ROOT / "tests" / "data" / "cup_on_board.yaml")
    out.append(("cup_on_board --knowledge", issue, issue.goal, True))
    for name, g in suite(n, seed, max_objects):
        out.append((name, scene_from_dict(g.scene), g.goal, g.knowledge))
    return out


def run(n: int, seed: int, max_objects: int, timeout: float) -> dict:
    from secplan.sec.knowledge import load_knowledge
    from secplan.sec.ontology import load_ontology
    from secplan.sec.planner import plan

    after = load_ontology()
    with tempfile.TemporaryDirectory() as tmp:
        overlay = Path(tmp) / "no_same_support.yaml"
        overlay.write_text(without_same_support(after), encoding="utf-8")
        before = load_ontology([overlay])
    kn_after, kn_before = load_knowledge(ontology=after), load_knowledge(ontology=before)
    rows = []
    t0 = time.perf_counter()
    for name, scene, goal, kn in problems(n, seed, max_objects):
        res = {}
        for label, onto, k in (("before", before, kn_before), ("after", after, kn_after)):
            r = plan(scene, goal, onto, knowledge=k if kn else None, max_depth=12,
                     timeout=timeout)
            res[label] = {"status": str(r.status.value), "plan": [s.label() for s in r.plan]}
        rows.append({"name": name, "objects": len(scene.names), "goal": str(goal), **res})
    return {"n": n, "seed": seed, "max_objects": max_objects, "timeout": timeout,
            "seconds": round(time.perf_counter() - t0, 1), "problems": rows}


def report(data: dict, command: str) -> str:
    from _report import machine_line

    rows = data["problems"]
    changed = [r for r in rows if r["before"] != r["after"]]
    status = [r for r in changed if r["before"]["status"] != r["after"]["status"]]
    longer = [r for r in changed if r not in status
              and len(r["after"]["plan"]) > len(r["before"]["plan"])]
    lines = ["## Pushes along their support (issue 18)", "",
             f"`{command}` ({machine_line()}; {data['seconds']} s)", "",
             "Every problem planned with the pushes' `same_support` pairs (after) and without "
             "them (before, an overlay clearing the field); depth limit 12, "
             f"{data['timeout']:g} s per plan.", "",
             f"- problems: {len(rows)} ({len(rows) - data['n']} scenario runs, {data['n']} "
             f"generated with seed {data['seed']}, up to {data['max_objects']} objects)",
             f"- plans changed: {len(changed)}; of these the status changed in {len(status)}, "
             f"the plan got longer in {len(longer)}", ""]
    if changed:
        lines += ["| problem | goal | before | after |", "|---|---|---|---|"]
        for r in changed:
            def cell(x):
                return (f"{x['status']}: " if x["status"] != "solved" else "") + \
                    ("; ".join(x["plan"]) or "-")
            lines.append(f"| {r['name']} | `{r['goal']}` | {cell(r['before'])} | "
                         f"{cell(r['after'])} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100, help="generated problems")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-objects", type=int, default=9)
    ap.add_argument("--timeout", type=float, default=10.0, help="seconds per plan")
    ap.add_argument("--quick", action="store_true",
                    help="8 generated problems up to 6 objects; print only, no report")
    a = ap.parse_args()
    if a.quick:
        a.n, a.max_objects, a.timeout = 8, 6, 5.0
    from _report import command_line, write_section
    from secplan.atomic import write_text

    data = run(a.n, a.seed, a.max_objects, a.timeout)
    md = report(data, command_line())
    print(md)
    if a.quick:
        return 0
    write_section("push_support", md)
    write_text(ROOT / "docs" / "results" / "push_support.json", json.dumps(data, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
