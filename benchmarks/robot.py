"""Robot benchmark: the action-perception loop end to end, and action recognition.

Prints tables and writes the ``robot`` section of docs/benchmarks.md:

* scenario "board onto plate" end to end on the kinematic cell (target < 5 s) - wall time of
  the whole ``run_loop`` (median of repeats) and its per-stage timings (perception,
  planning, motion generation, simulation, matching); every thesis scenario likewise;
* action recognition: every ontology action executed in its canonical scene on the kinematic
  cell, the observed SEC ranked by :func:`secplan.sec.matching.recognize` (target >= 95 %):
  exact top-1 and top-1 up to actions with an identical SEC template.

* the same scenario in the pybullet cell (target < 60 s): wall time of ``run_loop`` with
  building the cell, split into perception (cameras + geometry module), planning, motion
  generation (DMP paths, IK, ruckig) and simulation (physics settling and trajectory
  playback), and the command ``secplan run ... --backend sim`` as a whole (a fresh process);
  every thesis scenario in the sim likewise.

Usage: ``python benchmarks/robot.py [--repeats N]``; ``--quick`` is the smoke run (board onto
plate once in each cell, recognition on the kinematic cell only; nothing written).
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


def time_sim(name: str, onto, repeats: int):
    """Median wall time of building the pybullet cell and running the loop, with stages."""
    from secplan.robot.sim import SimCell

    walls, stages, status = [], [], None
    for _ in range(repeats):
        scene = load_scene(ROOT / "examples" / f"{name}.yaml")
        t = time.perf_counter()
        cell = SimCell(scene)
        res = run_loop(cell, scene.goal, onto)
        walls.append(time.perf_counter() - t)
        s = cell.stats
        stages.append({"perception": s["camera"] + s["geometry"], "planning": res.timings.get("planning", 0.0),
                       "motion generation": s["dmp"] + s["ik"] + s["trajectory"],
                       "simulation": s["physics"], "matching": res.timings.get("matching", 0.0),
                       "motion_s": s["motion_s"]})
        status = res.status
        cell.close()
    i = walls.index(statistics.median_low(walls))
    return walls[i], stages[i], status


def time_cli(name: str) -> float:
    import subprocess

    exe = Path(sys.executable).with_name("secplan")
    t = time.perf_counter()
    subprocess.run([str(exe), "run", str(ROOT / "examples" / f"{name}.yaml"), "--backend", "sim",
                    "--json"], check=True, capture_output=True)
    return time.perf_counter() - t


def record_in_sim(action):
    """Like :func:`record_execution`, in the pybullet cell: (keyframes, error or None)."""
    from secplan.robot.backend import ExecutionError
    from secplan.robot.primitives import compile_step
    from secplan.robot.recognition import canonical_scene
    from secplan.robot.sim import SimCell

    _frames, roles = record_execution(action)  # the binding of the canonical scene
    cell = SimCell(canonical_scene(action))
    try:
        frames = [cell.observe()]
        for p in compile_step(action, roles, None):
            cell.execute(p)
            frames.append(cell.observe())
        return frames, None
    except ExecutionError as exc:
        return None, str(exc)
    finally:
        cell.close()


def recognition(onto, sim: bool = False):
    rows, exact, cls = [], 0, 0
    for a in onto:
        if sim:
            frames, err = record_in_sim(a)
            if frames is None:
                rows.append((a.id, f"not executed: {err}", False, False))
                continue
        else:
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
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: board onto plate once per cell, kinematic recognition; no report")
    args = ap.parse_args()
    scenarios = SCENARIOS[:1] if args.quick else SCENARIOS
    if args.quick:
        args.repeats = 1
    onto = load_ontology()
    kn = load_knowledge(ontology=onto)
    md = [machine_line(), "", "Command: `.venv/bin/python benchmarks/robot.py`", "",
          "### The loop end to end (kinematic cell)", "",
          "| scenario | status | wall (median) | target | " + " | ".join(STAGES) + " |",
          "|---|---|---|---|" + "---|" * len(STAGES)]
    for name in scenarios:
        for knowledge in ((None, kn) if name == "cut_cucumber" else (None,)):
            wall, med, status = time_scenario(name, onto, args.repeats, knowledge)
            label = name + (" --knowledge" if knowledge else "")
            target = "< 5 s" if name == "board_onto_plate" else ""
            md.append(f"| {label} | {status} | {wall * 1000:.1f} ms | {target} | "
                      + " | ".join(f"{med[k] * 1000:.1f} ms" for k in STAGES) + " |")
    md += ["", "### The loop end to end (pybullet cell, `--backend sim`)", "",
           "| scenario | status | wall (median) | target | perception | planning | motion generation "
           "| simulation | matching | simulated arm time |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name in scenarios:
        wall, st, status = time_sim(name, onto, max(1, args.repeats // 2))
        target = "< 60 s" if name == "board_onto_plate" else ""
        md.append(f"| {name} | {status} | {wall:.2f} s | {target} | {st['perception']:.2f} s | "
                  f"{st['planning'] * 1000:.1f} ms | {st['motion generation']:.2f} s | "
                  f"{st['simulation']:.2f} s | {st['matching'] * 1000:.1f} ms | {st['motion_s']:.1f} s |")
    cli = float("nan") if args.quick else time_cli("board_onto_plate")
    md += ["", f"`secplan run examples/board_onto_plate.yaml --backend sim` as a fresh process "
           f"(imports, cell, loop): {cli:.2f} s wall (target < 60 s).", "",
           "Motion generation = DMP rollouts + IK + ruckig; simulation = physics settling and "
           "playback of the trajectories; the simulated arm time is the summed duration of the "
           "ruckig trajectories (what the motions would take on the arm).", "",
           "### Action recognition on simulated executions (kinematic cell; self-consistency: keyframes "
           "from the cell's bookkeeping, see benchmarks/recognition.py for perceived SECs)", ""]
    rows, exact, cls = recognition(onto)
    n = len(rows)
    md += [f"- exact action ranked first: {exact}/{n} = {100 * exact / n:.1f} %",
           f"- ranked first up to actions with an identical SEC template: {cls}/{n} = "
           f"{100 * cls / n:.1f} % (target >= 95 %)", "",
           "| executed | ranked first | exact | up to equal template |", "|---|---|---|---|"]
    for aid, first, ok1, okc in rows:
        md.append(f"| {aid} | {first} | {'yes' if ok1 else 'no'} | {'yes' if okc else 'no'} |")
    if args.quick:
        print("\n".join(md))
        return 0
    rows, exact, cls = recognition(onto, sim=True)
    n = len(rows)
    md += ["", "### Action recognition on executions in the pybullet cell (self-consistency: keyframes from "
           "the physics tracker)", "",
           "Every action executed by the arm in its canonical scene (IK, ruckig, DMP paths, "
           "physics settling), keyframes from the cell's tracker:", "",
           f"- exact action ranked first: {exact}/{n} = {100 * exact / n:.1f} %",
           f"- ranked first up to actions with an identical SEC template: {cls}/{n} = "
           f"{100 * cls / n:.1f} % (target >= 95 %)", ""]
    bad = [r for r in rows if not r[3]]
    if bad:
        md += ["| executed | ranked first (misses only) |", "|---|---|"]
        md += [f"| {aid} | {first} |" for aid, first, _a, _b in bad]
    text = "\n".join(md)
    print(text)
    write_section("robot", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
