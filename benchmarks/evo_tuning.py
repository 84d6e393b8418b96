"""The EVO tuning protocol of docs/evo.md: urban worlds the benchmark never renders.

Settings of the odometry are chosen on these worlds, six IMU noise draws each, and the
benchmark (`benchmarks/evo_odometry.py`, world seed 1, IMU seed 2001) is run only after a choice.
For every world the frames are rendered once (in memory, about 40 s), then EVO+IMU runs
once per IMU draw, two runs at a time. Prints the APE (no alignment), its share of the path,
the end heading error and the scale per run, and the mean and worst per world and overall.
Results are printed only; docs/evo.md quotes them with the command that produced them.

    .venv/bin/python benchmarks/evo_tuning.py                     # the defaults, worlds 2 3 4 (~8 min on 2 cores)
    .venv/bin/python benchmarks/evo_tuning.py --set refine=false --set pixel_sigma=0.5 --map-heading fused
    .venv/bin/python benchmarks/evo_tuning.py --worlds 2 --set vo_floor_rot=0.005
    .venv/bin/python benchmarks/evo_tuning.py --quick   # smoke run: 2 s of world 2, two IMU draws
"""

from __future__ import annotations

import argparse
import dataclasses
import multiprocessing
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))  # the benchmark's renderer (already there when run as a script)

from secplan.perception.evo.ekf import EkfNoise
from secplan.perception.evo.evaluation import error_budget
from secplan.perception.evo.odometry import EvoConfig
from secplan.perception.evo.pipeline import MAP_HEADINGS, run_frames
from secplan.perception.evo.scenarios import ImuNoise, synthesize_imu

from secplan.errors import InputError

# the IMU noise seeds of each tuning world (docs/evo.md, sessions 2-4)
IMU_SEEDS = {2: range(7002, 7008), 3: range(8001, 8007), 4: range(9001, 9007)}

import evo_odometry as _bench

_world: dict = {}  # filled in the parent before the pool forks: frames and ground truth


def parse_settings(items: list[str]) -> tuple[dict, dict]:
    """``key=value`` pairs into EvoConfig and EkfNoise keyword arguments (typed by field).

    Raises ValueError naming the pair that is not a field or not of its field's type.
    """
    fields = {f.name: ("cfg", f.type) for f in dataclasses.fields(EvoConfig)}
    fields.update({f.name: ("noise", f.type) for f in dataclasses.fields(EkfNoise)})
    out: dict = {"cfg": {}, "noise": {}}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or key not in fields:
            raise ValueError(f"--set {item}: expected FIELD=VALUE with a field of EvoConfig or EkfNoise")
        where, kind = fields[key]
        kind = str(kind)
        try:
            if kind.startswith("bool"):
                if raw.lower() not in ("true", "false", "1", "0"):
                    raise ValueError(raw)
                value = raw.lower() in ("true", "1")
            elif kind.startswith("int"):
                value = None if raw.lower() == "none" else int(raw)
            else:
                value = float(raw)
        except ValueError:
            raise ValueError(f"--set {item}: {raw!r} is not a {kind}") from None
        out[where][key] = value
    return out["cfg"], out["noise"]


def one_run(job: tuple) -> dict:
    """EVO+IMU on the rendered world with one IMU noise draw."""
    seed, cfg, noise, map_heading = job
    sc, ds, frames = _world["sc"], _world["ds"], _world["frames"]
    _times, gp, gR = _world["gt"]
    ds.imu = synthesize_imu(sc.trajectory, sc.imu_rate, ImuNoise(), seed=seed)
    stream = ((k, float(t), frames[k], "") for k, t in enumerate(ds.frame_times))
    t0 = time.perf_counter()
    r = run_frames(ds, stream, len(frames), config=EvoConfig(**cfg), noise=EkfNoise(**noise), map_heading=map_heading)
    b = error_budget(r.positions, r.rotations, gp, gR)
    length = float(np.sum(np.linalg.norm(np.diff(gp, axis=0), axis=1)))
    return {"seed": seed, "ape": b["ape_rmse"], "pct": 100 * b["ape_rmse"] / length, "heading": b["heading_error_deg"], "scale": b["scale"], "wall": time.perf_counter() - t0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", nargs="+", type=int, default=sorted(IMU_SEEDS), choices=sorted(IMU_SEEDS))
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE", help="an EvoConfig or EkfNoise field (repeatable)")
    ap.add_argument("--map-heading", choices=MAP_HEADINGS, default="visual")
    ap.add_argument("--jobs", type=int, default=2, help="runs at a time (default 2)")
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: the first 2 s of world 2, two IMU draws (figures not comparable)")
    args = ap.parse_args(argv)
    duration, draws = (2.0, 2) if args.quick else (None, None)
    if args.quick:
        args.worlds = [2]
    try:
        cfg, noise = parse_settings(args.set)
        EvoConfig(**cfg)  # refuse a bad setting before anything is rendered
    except (ValueError, InputError) as exc:
        ap.error(str(exc))  # one line, exit 2
    print(f"settings: EvoConfig {cfg or 'defaults'}, EkfNoise {noise or 'defaults'}, map heading {args.map_heading}", flush=True)
    everything = []
    for w in args.worlds:
        sc, ds, frames, gt, render_s = _bench.render_in_memory("urban", seed=w, duration=duration)
        _world.update(sc=sc, ds=ds, frames=frames, gt=gt)
        jobs = [(s, cfg, noise, args.map_heading) for s in list(IMU_SEEDS[w])[:draws]]
        with multiprocessing.get_context("fork").Pool(args.jobs) as pool:
            rows = pool.map(one_run, jobs)
        print(f"world {w} (rendered in {render_s:.0f} s):", flush=True)
        for r in rows:
            print(f"  IMU {r['seed']}: APE {r['ape']:.2f} m ({r['pct']:.2f} %), end heading {r['heading']:+.2f} deg, scale {r['scale']:.3f}, {r['wall']:.0f} s", flush=True)
        apes = [r["ape"] for r in rows]
        print(f"  mean {np.mean(apes):.2f} m, worst {max(apes):.2f} m", flush=True)
        everything += rows
        _world.clear()
        del frames
    apes = [r["ape"] for r in everything]
    worst = max(everything, key=lambda r: r["ape"])
    print(f"all {len(apes)} runs: mean {np.mean(apes):.2f} m, worst {worst['ape']:.2f} m ({worst['pct']:.2f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
