"""Benchmark: what ``secplan run --record DIR`` costs, and how big its files are.

For each thesis scenario on the kinematic cell (and the drop run, ``--inject drop:red_apple``
on board_onto_plate, which adds a failed frame and a replan card) this measures in one run:

* the loop in process (``run_loop``) with and without a recorder - median wall time of
  ``--repeats`` runs, frames, the run time the recording took on the loop's thread per frame
  (drawing, and at the end waiting for the worker) and the worker thread's CPU time per frame
  (PNG, GIF frame and thumbnail of each frame; it runs beside the loop);
* the command as a user runs it (``secplan run SCENE [--record DIR]``, a fresh process each,
  plain and recorded alternating, median of ``--repeats`` after one untimed run of each): the
  wall time with and without ``--record`` and what recording adds (target: < 20 %), and the
  same for the process's CPU time (user + system), which other work on the machine disturbs
  less than wall time;
* the size of ``run.gif`` (target < 2 MB for a 4-action run) and of the folder.

The commands run with Python's bytecode cache on (``PYTHONDONTWRITEBYTECODE`` removed from
their environment), as an installed secplan runs: otherwise each start compiles secplan's
sources again, which costs both variants the same ~0.15 s and would hide what recording adds.
The table's head line gives the load average while it ran: on a shared machine the wall-time
figures move with it.

    .venv/bin/python benchmarks/recording.py            # writes the recording section
    .venv/bin/python benchmarks/recording.py --quick    # smoke run: one scenario, nothing written
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _report import command_line, machine_line, write_results, write_section
from secplan.robot.faults import parse_fault
from secplan.robot.kinematic import KinematicCell
from secplan.robot.loop import run_loop
from secplan.robot.record import Recorder
from secplan.sec.ontology import load_ontology
from secplan.sec.scene import load_scene

CASES = [("board_onto_plate", None), ("board_onto_plate", "drop:red_apple"), ("cut_cucumber", None),
         ("pour_into_bowl", None), ("push_apple_to_pedestal", None)]


def in_process(name: str, inject: str | None, onto, repeats: int) -> dict:
    plain, recorded, share, worker, frames, pixels, gif, folder = [], [], [], [], 0, 0, 0, 0
    for record in [False, True] * repeats:
        scene = load_scene(ROOT / "examples" / f"{name}.yaml")
        cell = KinematicCell(scene)
        fault = parse_fault(inject, scene.names) if inject else None
        with tempfile.TemporaryDirectory() as d:
            rec = Recorder(Path(d) / "rec" if record else None)
            t = time.perf_counter()
            res = run_loop(cell, scene.goal, onto, fault=fault, recorder=rec)
            wall = time.perf_counter() - t
            assert res.status == "done", (name, inject, res.reason)
            if record:
                recorded.append(wall)
                share.append(rec.seconds)
                worker.append(rec.worker_seconds)
                frames = rec.n
                pixels = rec.frames[0].size[0] * rec.frames[0].size[1]
                gif = (Path(d) / "rec" / "run.gif").stat().st_size
                folder = sum(p.stat().st_size for p in (Path(d) / "rec").iterdir())
            else:
                plain.append(wall)
    return {"plain_s": statistics.median(plain), "recorded_s": statistics.median(recorded),
            "recording_s": statistics.median(share), "worker_cpu_s": statistics.median(worker),
            "frames": frames, "pixels": pixels, "gif_bytes": gif, "folder_bytes": folder}


def command(name: str, inject: str | None, repeats: int) -> dict:
    """Median wall and CPU time of the command without and with ``--record``."""
    exe = Path(sys.executable).with_name("secplan")
    base = [str(exe), "run", str(ROOT / "examples" / f"{name}.yaml"), "--json"]
    if inject:
        base += ["--inject", inject]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    times: dict[bool, tuple[list[float], list[float]]] = {False: ([], []), True: ([], [])}
    for k in range(repeats + 1):  # the first round is untimed: it writes the bytecode cache
        for record in (False, True):
            with tempfile.TemporaryDirectory() as d:
                argv = base + (["--record", str(Path(d) / "rec")] if record else [])
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t = time.perf_counter()
                subprocess.run(argv, check=True, capture_output=True, env=env)
                wall = time.perf_counter() - t
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                if k:
                    times[record][0].append(wall)
                    times[record][1].append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    return {"command_plain_s": statistics.median(times[False][0]),
            "command_recorded_s": statistics.median(times[True][0]),
            "command_plain_cpu_s": statistics.median(times[False][1]),
            "command_recorded_cpu_s": statistics.median(times[True][1])}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="smoke run: the drop run once; nothing written")
    args = ap.parse_args()
    cases = CASES[1:2] if args.quick else CASES
    repeats = 1 if args.quick else args.repeats
    onto = load_ontology()
    rows, raw = [], []
    load0 = os.getloadavg()[0]
    for name, inject in cases:
        p = in_process(name, inject, onto, repeats)
        c = command(name, inject, repeats)
        label = name + (f" --inject {inject}" if inject else "")
        added = c["command_recorded_s"] / c["command_plain_s"] - 1
        added_cpu = c["command_recorded_cpu_s"] / c["command_plain_cpu_s"] - 1
        raw.append({"case": label, **p, **c, "added": added, "added_cpu": added_cpu})
        per = max(p["frames"], 1)
        rows.append(
            f"| {label} | {p['frames']} | {p['plain_s'] * 1000:.0f} ms | "
            f"{p['recorded_s'] * 1000:.0f} ms | {p['recording_s'] / per * 1000:.1f} ms | "
            f"{p['worker_cpu_s'] / per * 1000:.1f} ms | {c['command_plain_s']:.2f} s | "
            f"{c['command_recorded_s']:.2f} s | **{added * 100:+.0f} %** | "
            f"{c['command_plain_cpu_s']:.2f} s | {c['command_recorded_cpu_s']:.2f} s | "
            f"{added_cpu * 100:+.0f} % | {p['gif_bytes'] / 1024:.0f} KiB | "
            f"{p['folder_bytes'] / 1024:.0f} KiB |")
    load1 = os.getloadavg()[0]
    md = [machine_line(), "", f"Command: `{command_line()}`", "",
          f"Load average (1 min) at the start and the end: {load0:.1f}, {load1:.1f} "
          f"(on {os.cpu_count()} cores; other work shares the machine).", "",
          "Kinematic cell, frames of "
          f"{raw[0]['pixels'] / 1000:.0f} k pixels. In process: `run_loop` without and with a recorder "
          f"(median of {repeats}); *on the loop* is the run time the recording took on the loop's "
          "thread per frame (drawing it; at the end, waiting for the worker), *worker* the CPU time "
          "of the worker thread per frame (its PNG, GIF frame and thumbnail). Command: `secplan run "
          "SCENE --json [--record DIR]`, a fresh process each, plain and recorded alternating "
          "(median of the same number), wall time and CPU time (user + system). Targets: recording "
          "adds < 20 % to the command's wall time; `run.gif` of a 4-action run < 2 MB.", "",
          "| run | frames | loop | loop recorded | on the loop per frame | worker per frame "
          "| command | command --record | added | CPU | CPU --record | added CPU | run.gif | folder |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|", *rows]
    text = "\n".join(md)
    print(text)
    if not args.quick:
        write_section("recording", text)
        write_results("recording", {"cases": raw})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
