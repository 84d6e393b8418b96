"""Benchmark: what ``secplan run --record DIR`` costs, and how big its files are.

For each thesis scenario on the kinematic cell (and the drop run, ``--inject drop:red_apple``
on board_onto_plate, which adds a failed frame and a replan card) this measures in one run:

* the loop in process (``run_loop``) with and without a recorder - median wall time of
  ``--repeats`` runs, the recording's share, frames, time per frame;
* the command as a user runs it (``secplan run SCENE [--record DIR]``, a fresh process each,
  median of ``--repeats``): the wall time with and without ``--record`` and their ratio
  (target: recording adds < 20 %);
* the size of ``run.gif`` (target < 2 MB for a 4-action run) and of the folder.

Cost grows with the number of frames (one per movement primitive, plus start, end, a card
per plan and a frame per failed check) and with the frame's pixels; the table lists both.

    .venv/bin/python benchmarks/recording.py            # writes the recording section
    .venv/bin/python benchmarks/recording.py --quick    # smoke run: one scenario, nothing written
"""

from __future__ import annotations

import argparse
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
    plain, recorded, share, frames, pixels, gif, folder = [], [], [], 0, 0, 0, 0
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
                frames = rec.n
                pixels = rec.frames[0].size[0] * rec.frames[0].size[1]
                gif = (Path(d) / "rec" / "run.gif").stat().st_size
                folder = sum(p.stat().st_size for p in (Path(d) / "rec").iterdir())
            else:
                plain.append(wall)
    return {"plain_s": statistics.median(plain), "recorded_s": statistics.median(recorded),
            "recording_s": statistics.median(share), "frames": frames, "pixels": pixels,
            "gif_bytes": gif, "folder_bytes": folder}


def command(name: str, inject: str | None, repeats: int) -> tuple[float, float]:
    exe = Path(sys.executable).with_name("secplan")
    base = [str(exe), "run", str(ROOT / "examples" / f"{name}.yaml"), "--json"]
    if inject:
        base += ["--inject", inject]
    plain, recorded = [], []
    for _ in range(repeats):
        for record in (False, True):
            with tempfile.TemporaryDirectory() as d:
                argv = base + (["--record", str(Path(d) / "rec")] if record else [])
                t = time.perf_counter()
                subprocess.run(argv, check=True, capture_output=True)
                (recorded if record else plain).append(time.perf_counter() - t)
    return statistics.median(plain), statistics.median(recorded)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="smoke run: the drop run once; nothing written")
    args = ap.parse_args()
    cases = CASES[1:2] if args.quick else CASES
    repeats = 1 if args.quick else args.repeats
    onto = load_ontology()
    rows, raw = [], []
    for name, inject in cases:
        p = in_process(name, inject, onto, repeats)
        c_plain, c_rec = command(name, inject, repeats)
        label = name + (f" --inject {inject}" if inject else "")
        raw.append({"case": label, **p, "command_plain_s": c_plain, "command_recorded_s": c_rec})
        rows.append(
            f"| {label} | {p['frames']} | {p['pixels'] / 1000:.0f} k | {p['plain_s'] * 1000:.0f} ms | "
            f"{p['recorded_s'] * 1000:.0f} ms | {p['recording_s'] / max(p['frames'], 1) * 1000:.1f} ms | "
            f"{c_plain:.2f} s | {c_rec:.2f} s | +{(c_rec / c_plain - 1) * 100:.0f} % | "
            f"{p['gif_bytes'] / 1024:.0f} KiB | {p['folder_bytes'] / 1024:.0f} KiB |")
    md = [machine_line(), "", f"Command: `{command_line()}`", "",
          "Kinematic cell. In process: `run_loop` without and with a recorder (median of "
          f"{repeats}); command: `secplan run SCENE --json [--record DIR]`, a fresh process each "
          "(median of the same number). Targets: recording adds < 20 % to the command's wall time; "
          "`run.gif` of a 4-action run < 2 MB.", "",
          "| run | frames | pixels/frame | loop | loop recorded | drawing+encoding per frame "
          "| command | command --record | added | run.gif | folder |",
          "|---|---|---|---|---|---|---|---|---|---|---|", *rows]
    text = "\n".join(md)
    print(text)
    if not args.quick:
        write_section("recording", text)
        write_results("recording", {"cases": raw})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
