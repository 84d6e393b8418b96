"""Start-up of the ``secplan`` command (issue 23, target: ``secplan plan`` on a thesis scene
in a median < 0.3 s wall, process start included).

Each command is run ``--runs`` times as a fresh process (after one warm-up run that is not
counted) and the median wall time is reported: ``secplan plan`` on the four thesis scenes of
``secplan demo``, the same plan with the ontology cache off (``SECPLAN_CACHE_DIR=``: what a
first run or an edited ontology costs), ``secplan --help`` (which loads every plugin's
parser), ``python -c "import secplan.cli"`` and ``python -c pass`` (the interpreter alone);
beside the wall time, the children's CPU time (user + system), which other load does not
inflate.
The children get ``PYTHONDONTWRITEBYTECODE`` removed, so that their bytecode is cached as
after any first run, and a fresh ontology cache folder, filled by the warm-up. The full run
also lists the largest imports of one plan (``python -X importtime``, self time).

    .venv/bin/python benchmarks/startup.py            # 10 runs each; writes the startup section
    .venv/bin/python benchmarks/startup.py --quick    # seconds: 2 runs, 3 commands, nothing written
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _report import command_line, machine_line, write_results, write_section  # noqa: E402

SCENES = ["push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber"]
TARGET_S = 0.3


def secplan_command() -> list[str]:
    """The ``secplan`` console script of this interpreter's environment (else ``-m secplan``)."""
    script = Path(sys.executable).parent / "secplan"
    return [str(script)] if script.is_file() else [sys.executable, "-m", "secplan"]


def commands(quick: bool) -> list[tuple[str, list[str], dict[str, str]]]:
    """``(label, argv, extra environment)`` of every measured command."""
    sp = secplan_command()
    out = [(f"secplan plan examples/{s}.yaml", sp + ["plan", f"examples/{s}.yaml"], {})
           for s in (SCENES[1:2] if quick else SCENES)]
    if not quick:
        out.append(("secplan plan examples/board_onto_plate.yaml, cache off",
                    sp + ["plan", "examples/board_onto_plate.yaml"], {"SECPLAN_CACHE_DIR": ""}))
        out.append(("secplan --help", sp + ["--help"], {}))
    out.append(('python -c "import secplan.cli"', [sys.executable, "-c", "import secplan.cli"], {}))
    if not quick:
        out.append(('python -c pass', [sys.executable, "-c", "pass"], {}))
    return out


def timed(argv: list[str], env: dict[str, str]) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of one run of ``argv``, start to exit: CPU is the child's user
    + system time, which other load on the machine does not inflate (output discarded; the
    run must exit 0)."""
    t = time.perf_counter()
    child = subprocess.Popen(argv, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - t
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited {child.returncode}")
    return seconds, usage.ru_utime + usage.ru_stime


def importtime(env: dict[str, str], top: int) -> list[tuple[int, int, str]]:
    """``(self us, cumulative us, module)`` of the ``top`` imports of one plan, by self time."""
    code = "from secplan.cli.main import main; main(['plan', 'examples/board_onto_plate.yaml'])"
    done = subprocess.run([sys.executable, "-X", "importtime", "-c", code], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    rows = []
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        own, cumulative, name = line[len("import time:"):].split("|")
        rows.append((int(own), int(cumulative), name.strip()))
    return sorted(rows, reverse=True)[:top]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="2 runs of 3 commands, nothing written")
    ap.add_argument("--runs", type=int, default=None, help="runs per command (default 10)")
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args(argv)
    runs = args.runs or (2 if args.quick else 10)
    started = time.perf_counter()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        base["SECPLAN_CACHE_DIR"] = cache
        print(f"{'command':<62} {'median s':>8} {'min s':>7} {'max s':>7} {'CPU s':>7}")
        for label, cmd, extra in commands(args.quick):
            env = {**base, **extra}
            timed(cmd, env)  # warm-up: bytecode and the ontology cache
            walls, cpus = zip(*(timed(cmd, env) for _ in range(runs)))
            rows.append({"command": label, "runs": runs, "median_s": statistics.median(walls),
                         "min_s": min(walls), "max_s": max(walls),
                         "cpu_median_s": statistics.median(cpus), "times_s": list(walls),
                         "cpu_s": list(cpus)})
            print(f"{label:<62} {rows[-1]['median_s']:>8.3f} {min(walls):>7.3f} "
                  f"{max(walls):>7.3f} {rows[-1]['cpu_median_s']:>7.3f}", flush=True)
        offenders = [] if args.quick else importtime(base, 12)
    plans = [r for r in rows if r["command"].startswith("secplan plan") and "cache off" not in
             r["command"]]
    worst = max(r["median_s"] for r in plans)
    verdict = (f"worst median of `secplan plan` on a thesis scene {worst:.3f} s: "
               f"{'met' if worst < TARGET_S else 'not met'} (target < {TARGET_S} s)")
    print(verdict)
    if args.quick or args.no_write:
        return 0

    md = ["## Start-up (`benchmarks/startup.py`)", "",
          f"Machine: {machine_line()}; load average {load:.2f} at the start.",
          f"Command: `{command_line()}` ({time.perf_counter() - started:.0f} s). Raw times: "
          "`docs/results/startup.json`.", "",
          f"Wall time of {runs} runs each, process start to exit, after one warm-up run "
          "(bytecode cached, the ontology cache filled; `cache off` runs with "
          "`SECPLAN_CACHE_DIR=`, as a first run does); CPU is the median user + system time of "
          "the same runs, which other load on the machine does not inflate. Issue 23's target: "
          + verdict + ".", "",
          "| command | median s | min s | max s | median CPU s |", "|---|---|---|---|---|"]
    md += [f"| `{r['command']}` | {r['median_s']:.3f} | {r['min_s']:.3f} | {r['max_s']:.3f} | "
           f"{r['cpu_median_s']:.3f} |" for r in rows]
    md += ["", "Largest imports of `secplan plan examples/board_onto_plate.yaml` "
           "(`python -X importtime`, one run, self time):", "",
           "| module | self ms | cumulative ms |", "|---|---|---|"]
    md += [f"| `{name}` | {own / 1000:.1f} | {cum / 1000:.1f} |" for own, cum, name in offenders]
    text = "\n".join(md) + "\n"
    write_section("startup", text)
    write_results("startup", {"rows": rows, "load_average": load,
                              "importtime": [{"module": n, "self_us": o, "cumulative_us": c}
                                             for o, c, n in offenders]})
    print("wrote the startup section of docs/benchmarks.md and docs/results/startup.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
