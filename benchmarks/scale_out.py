"""Benchmark: the scale-out layer (secplan.scaleout) - speedup, per-task overhead, a big suite.

Three measurements, each on the real code path of ``secplan crosscheck``:

1. **Speedup**: the same suite cross-checked (native planner + Fast Downward, optimal) on a
   local Dask cluster of 1 and of 2 worker processes; wall time from the first submission
   to the last result (cluster start-up reported on its own).
2. **Per-task overhead** of the Dask path against ``--scheduler none``: problems are
   submitted one at a time to a 1-worker cluster; a task's overhead is its round trip in
   the driver minus the time the task itself measured. The same for ``none`` (a function
   call).
3. **Idle cost of the cluster**: CPU seconds an idle 2-worker local cluster spends in 20 s,
   with Dask's default settings and with secplan's (``secplan.scaleout.DASK_SETTINGS``).
4. **A big suite**: ``secplan suite generate`` writes N problems, then ``secplan crosscheck
   --suite --planners none --results FILE`` runs them on 2 workers (native plan, replayed in
   the native simulator); the resident memory of the driver and of the workers is sampled
   as the results file grows (memory must be flat in the number of problems).

    .venv/bin/python benchmarks/scale_out.py            # 60 problems, 10,000 problems
    .venv/bin/python benchmarks/scale_out.py --quick    # seconds: small sizes, nothing written
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
ROOT = Path(__file__).resolve().parent.parent


def _suite_refs(folder: Path):
    import yaml
    from secplan.pddl.batch import CaseRef

    man = yaml.safe_load((folder / "suite.yaml").read_text())
    return [CaseRef(Path(e["scene"]).stem, str(folder / e["scene"]), e["goal"], e["knowledge"])
            for e in man["problems"]]


def _generate(n: int, seed: int, max_objects: int, out: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "secplan", "suite", "generate", "--n", str(n),
                    "--seed", str(seed), "--max-objects", str(max_objects), "-o", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def speedup(refs, planners, timeout: float, repeats: int = 2) -> dict:
    """Wall seconds of the batch on 1 and 2 workers (after the cluster is up), each measured
    ``repeats`` times, alternating 1, 2, 1, 2...; the least of each is the figure (the 2 cores
    are shared with the driver, the scheduler and the planners' own processes, and one run
    varies by 10-20 %: min over repeats is the usual estimate of the machine's speed)."""
    from secplan.pddl.batch import check_task
    from secplan.scaleout import WorkItem, executor

    out: dict = {1: {"runs_s": []}, 2: {"runs_s": []}}
    answers = {}
    for _ in range(repeats):
        for jobs in (1, 2):
            t0 = time.perf_counter()
            with executor("local", jobs, dashboard=False) as ex:
                t_up = time.perf_counter() - t0
                tasks = [WorkItem(r.name, check_task, (r, tuple(planners), {"timeout": timeout}))
                         for r in refs]
                t1 = time.perf_counter()
                recs = list(ex.run(tasks))
                wall = time.perf_counter() - t1
            answers.setdefault(jobs, {r["task"]: (r.get("verdict"), r["native"]["length"] if "native" in r else None)
                                      for r in recs})
            out[jobs]["runs_s"].append(wall)
            out[jobs]["startup_s"] = t_up
            out[jobs]["errors"] = out[jobs].get("errors", 0) + sum(r["status"] != "ok" for r in recs)
    for jobs in (1, 2):
        out[jobs]["wall_s"] = min(out[jobs]["runs_s"])
    out["speedup"] = out[1]["wall_s"] / out[2]["wall_s"]
    out["same_answers"] = answers[1] == answers[2]
    return out


def overhead(refs, n: int) -> dict:
    """Per-task overhead (ms): round trip minus the task's own time, one task at a time."""
    from secplan.pddl.batch import check_task
    from secplan.scaleout import WorkItem, executor

    refs = refs[:n]
    res = {}
    for scheduler in ("none", "local"):
        with executor(scheduler, 1, dashboard=False) as ex:
            # a first task warms the worker's imports and caches (not counted)
            list(ex.run([WorkItem("warm", check_task, (refs[0], (), {}))]))
            over = []
            for r in refs:
                t0 = time.perf_counter()
                (rec,) = list(ex.run([WorkItem(r.name, check_task, (r, (), {}))]))
                trip = time.perf_counter() - t0
                inside = rec["seconds"]["native"] + rec["seconds"].get("replay", 0.0)
                over.append(1000 * (trip - inside))
        over.sort()
        res[scheduler] = {"median_ms": statistics.median(over),
                          "p90_ms": over[int(0.9 * (len(over) - 1))], "tasks": len(over)}
    res["dask_minus_none_median_ms"] = res["local"]["median_ms"] - res["none"]["median_ms"]
    return res


def _cpu_seconds() -> float:
    import psutil

    me = psutil.Process()
    return sum(p.cpu_times().user + p.cpu_times().system for p in [me, *me.children(recursive=True)])


def idle_cost(seconds: float) -> dict:
    """CPU seconds an idle 2-worker local cluster spends in ``seconds``: Dask's defaults
    against the settings secplan's executor uses."""
    import dask
    from distributed import Client, LocalCluster
    from secplan.scaleout import DASK_SETTINGS

    out = {}
    for name, cfg in (("dask defaults", {}), ("secplan settings", DASK_SETTINGS)):
        with dask.config.set(cfg):
            with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cl, \
                    Client(cl):
                time.sleep(2)
                c0 = _cpu_seconds()
                time.sleep(seconds)
                out[name] = (_cpu_seconds() - c0) / seconds
    return out


def big_suite(n: int, seed: int, max_objects: int, jobs: int, tmp: Path,
              checkpoints: list[int]) -> dict:
    """Generate and run an n-problem suite natively through the CLI; sample memory."""
    import psutil

    folder = tmp / "big"
    t_gen = _generate(n, seed, max_objects, folder)
    results = tmp / "big.jsonl"
    cmd = [sys.executable, "-m", "secplan", "crosscheck", "--suite", str(folder), "--planners",
           "none", "--scheduler", "local", "--jobs", str(jobs), "--results", str(results)]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    ps = psutil.Process(proc.pid)
    rows, marks = [], sorted(checkpoints)
    peak_driver = peak_worker = 0
    cpu = 0.0
    lines = 0
    pos = 0
    while proc.poll() is None:
        try:
            driver = ps.memory_info().rss
            workers = [c.memory_info().rss for c in ps.children(recursive=True)
                       if "spawn_main" in " ".join(c.cmdline())]
            cpu = max(cpu, ps.cpu_times().user + ps.cpu_times().system + sum(
                c.cpu_times().user + c.cpu_times().system for c in ps.children(recursive=True)))
        except psutil.Error:
            break
        peak_driver = max(peak_driver, driver)
        peak_worker = max([peak_worker, *workers])
        if results.exists():
            with open(results, "rb") as fh:
                fh.seek(pos)
                chunk = fh.read()
            lines += chunk.count(b"\n")
            pos += len(chunk)
        while marks and lines >= marks[0]:
            rows.append({"problems_done": marks.pop(0), "seconds": time.perf_counter() - t0,
                         "driver_rss_mib": driver / 2**20,
                         "worker_rss_mib": max(workers, default=0) / 2**20})
        time.sleep(0.5)
    # the loop also ends when the process is gone between poll() and the memory sample,
    # before poll() saw its exit status: wait() sets it
    err = proc.communicate()[1].decode()
    wall = time.perf_counter() - t0
    from secplan.scaleout import read_results

    recs = read_results(results)
    verdicts = {}
    for r in recs.values():
        key = r.get("verdict", r["status"]) if r["status"] == "ok" else "error"
        verdicts[key] = verdicts.get(key, 0) + 1
    return {"problems": n, "seed": seed, "max_objects": max_objects, "jobs": jobs,
            "generate_s": t_gen, "run_s": wall, "exit": proc.returncode,
            "stderr_tail": err[-300:] if proc.returncode not in (0,) else "",
            "results": len(recs), "verdicts": verdicts, "cpu_s": cpu,
            "peak_driver_rss_mib": peak_driver / 2**20, "peak_worker_rss_mib": peak_worker / 2**20,
            "memory": rows}


def report(res: dict, a) -> str:
    s, o, b = res["speedup"], res["overhead"], res["big"]
    lines = [f"`{res['command']}`", "",
             f"Machine load while it ran: load average {res['load_before']} before, "
             f"{res['load_after']} after (the 2 cores are shared with other work: wall times and "
             "the speedup are noisy).", "",
             f"**Speedup** - {len(res['suite'])} problems (`suite generate --n {a.n} --seed {a.seed} "
             f"--max-objects {a.max_objects}`), native + {','.join(a.planners)}, local cluster:", "",
             "| workers | cluster start s | batch wall s, least (each run) | errors |", "|---|---|---|---|"]
    for j in (1, 2):
        runs = ", ".join(f"{x:.1f}" for x in s[j].get("runs_s", [s[j]["wall_s"]]))
        lines.append(f"| {j} | {s[j]['startup_s']:.1f} | {s[j]['wall_s']:.1f} ({runs}) | {s[j]['errors']} |")
    lines += ["", f"Speedup 2 vs 1 worker: **{s['speedup']:.2f}x** (target >= 1.8x); the same "
              f"answers on both: {s['same_answers']}.", "",
              f"**Per-task overhead** - {o['local']['tasks']} problems one at a time, `--planners "
              "none`; round trip in the driver minus the task's own time:", "",
              "| scheduler | median ms | p90 ms |", "|---|---|---|",
              f"| none | {o['none']['median_ms']:.2f} | {o['none']['p90_ms']:.2f} |",
              f"| local (1 worker) | {o['local']['median_ms']:.2f} | {o['local']['p90_ms']:.2f} |",
              "", f"Dask minus none, median: **{o['dask_minus_none_median_ms']:.1f} ms** per task "
              "(target <= 50 ms).", "",
              "**Idle cost of a 2-worker local cluster** (share of one core spent by the driver, "
              "scheduler, nannies and workers while no task runs):", "",
              "| settings | share of a core |", "|---|---|",
              *[f"| {k} | {100 * v:.1f} % |" for k, v in res["idle"].items()], "",
              f"**{b['problems']:,} problems** (`suite generate --n {b['problems']} --seed {b['seed']} "
              f"--max-objects {b['max_objects']}`, then `crosscheck --suite --planners none "
              f"--jobs {b['jobs']} --results`): generated in {b['generate_s']:.0f} s, run in "
              f"{b['run_s']:.0f} s wall ({b['cpu_s']:.0f} s of CPU in the driver and workers), "
              f"{b['results']:,} results, verdicts {b['verdicts']}, exit {b['exit']}"
              + ("" if b["results"] >= b["problems"] else
                 f" - **stopped after {b['results']:,} of {b['problems']:,} problems** "
                 f"({b['results'] / max(b['run_s'], 1e-9) * 60:.0f} problems a minute at that load)")
              + ". "
              f"Target: generate + run < 600 s "
              f"({'met' if b['generate_s'] + b['run_s'] < 600 and b['results'] == b['problems'] else 'missed'}).", "",
              "| problems done | seconds | driver RSS MiB | largest worker RSS MiB |",
              "|---|---|---|---|"]
    for r in b["memory"]:
        lines.append(f"| {r['problems_done']:,} | {r['seconds']:.0f} | {r['driver_rss_mib']:.0f} | "
                     f"{r['worker_rss_mib']:.0f} |")
    lines += ["", f"Peak RSS: driver {b['peak_driver_rss_mib']:.0f} MiB, a worker "
              f"{b['peak_worker_rss_mib']:.0f} MiB (sampled every 0.5 s)."]
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes, seconds; writes nothing")
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--max-objects", type=int, default=8)
    ap.add_argument("--planners", default="fast-downward-opt")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--overhead-tasks", type=int, default=40)
    ap.add_argument("--big", type=int, default=10_000)
    ap.add_argument("--big-max-objects", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=2, help="runs of each worker count in the speedup part")
    ap.add_argument("--no-write", action="store_true")
    a = ap.parse_args()
    a.planners = [p for p in a.planners.split(",") if p and p != "none"]
    if a.quick:
        a.n, a.overhead_tasks, a.big, a.planners = 6, 6, 60, []
    from _report import command_line, machine_line, write_section

    res = {"command": command_line(), "load_before": " ".join(f"{x:.1f}" for x in os.getloadavg())}
    with tempfile.TemporaryDirectory(prefix="secplan-scale-") as tmp:
        tmp = Path(tmp)
        _generate(a.n, a.seed, a.max_objects, tmp / "suite")
        refs = _suite_refs(tmp / "suite")
        res["suite"] = [r.name for r in refs]
        res["speedup"] = speedup(refs, a.planners, a.timeout, 1 if a.quick else a.repeats)
        print(f"speedup {res['speedup']['speedup']:.2f}x", file=sys.stderr)
        res["overhead"] = overhead(refs, a.overhead_tasks)
        print(f"overhead {res['overhead']['dask_minus_none_median_ms']:.1f} ms", file=sys.stderr)
        res["idle"] = idle_cost(3.0 if a.quick else 20.0)
        marks = sorted({max(1, a.big * k // 10) for k in range(1, 11)})
        res["big"] = big_suite(a.big, a.seed, a.big_max_objects, 2, tmp, marks)
    res["load_after"] = " ".join(f"{x:.1f}" for x in os.getloadavg())
    md = report(res, a)
    print(md)
    if not a.quick and not a.no_write:
        from secplan.atomic import write_text

        write_section("scale-out", f"## scale-out\n\n{machine_line()}\n\n{md}")
        write_text(ROOT / "docs" / "results" / "scale_out.json",
                   json.dumps(res, indent=1, default=str) + "\n")
    return 0 if res["big"]["exit"] == 0 and res["speedup"]["same_answers"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
