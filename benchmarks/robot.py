"""Robot benchmark: the action-perception loop end to end, and action recognition.

Prints tables and writes the ``robot`` section of docs/benchmarks.md:

* scenario "board onto plate" end to end on the kinematic cell (target < 5 s) - wall time of
  the whole ``run_loop`` (median of repeats) and its per-stage timings (perception,
  planning, motion generation, simulation, matching); every thesis scenario likewise;
* action recognition: every ontology action executed in its canonical scene on the kinematic
  cell, the observed SEC ranked by :func:`secplan.sec.matching.recognize` (target >= 95 %):
  exact top-1 and top-1 up to actions with an identical SEC template.

The pybullet cell (target < 60 s) is not implemented yet; the table says so.

Usage: ``python benchmarks/robot.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _report import machine_line, write_section
from secplan.robot.kinematic import KinematicCell
from secplan.robot.loop import run_loop
from secplan.robot.recognition import record_execution
from secplan.sec.knowledge import load_knowledge
from secplan.sec.matching import recognize
from secplan.sec.ontology import load_ontology
from secplan.sec.scene import load_scene

SCENARIOS = ["board_onto_plate", "cut_cucumber", "pour_into_bowl", "push_apple_to_pedestal"]
STAGES = ["perception", "planning", "motion generation", "simulation", "matching"]


def time_scenario(name: str, onto, repeats: int, knowledge=None):
    walls, stages, status = [], [], None
    for _ in range(repeats):
        scene = load_scene(ROOT / "examples" / f"{name}.yaml")
        t = time.perf_counter()
        res = run_loop(KinematicCell(scene), scene.goal, onto, knowledge=knowledge)
        walls.append(time.perf_counter() - t)
        stages.append(res.timings)
        status = res.status
    med = {k: statistics.median(s.get(k, 0.0) for s in stages) for k in STAGES}
    return statistics.median(walls), med, status


def recognition(onto):
    rows, exact, cls = [], 0, 0
    for a in onto:
        frames, _roles = record_execution(a)
        ranked = recognize(frames, onto)
        first = ranked[0] if ranked else None
        ok1 = first is not None and first.action.id == a.id
        okc = first is not None and (ok1 or a.id in first.ties)
        exact += ok1
        cls += okc
        rows.append((a.id, first.label if first else "-", ok1, okc))
    return rows, exact, cls


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    onto = load_ontology()
    kn = load_knowledge(ontology=onto)
    md = [machine_line(), "", "Command: `.venv/bin/python benchmarks/robot.py`", "",
          "### The loop end to end (kinematic cell)", "",
          "| scenario | status | wall (median) | target | " + " | ".join(STAGES) + " |",
          "|---|---|---|---|" + "---|" * len(STAGES)]
    for name in SCENARIOS:
        for knowledge in ((None, kn) if name == "cut_cucumber" else (None,)):
            wall, med, status = time_scenario(name, onto, args.repeats, knowledge)
            label = name + (" --knowledge" if knowledge else "")
            target = "< 5 s" if name == "board_onto_plate" else ""
            md.append(f"| {label} | {status} | {wall * 1000:.1f} ms | {target} | "
                      + " | ".join(f"{med[k] * 1000:.1f} ms" for k in STAGES) + " |")
    md += ["", "pybullet cell (target < 60 s): not implemented in this version, no figure.", "",
           "### Action recognition on simulated executions (kinematic cell)", ""]
    rows, exact, cls = recognition(onto)
    n = len(rows)
    md += [f"- exact action ranked first: {exact}/{n} = {100 * exact / n:.1f} %",
           f"- ranked first up to actions with an identical SEC template: {cls}/{n} = "
           f"{100 * cls / n:.1f} % (target >= 95 %)", "",
           "| executed | ranked first | exact | up to equal template |", "|---|---|---|---|"]
    for aid, first, ok1, okc in rows:
        md.append(f"| {aid} | {first} | {'yes' if ok1 else 'no'} | {'yes' if okc else 'no'} |")
    text = "\n".join(md)
    print(text)
    write_section("robot", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
