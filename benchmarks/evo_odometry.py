"""Benchmark of EVO on the synthetic scenarios (thesis Table 2.4, 2.5, 2.6).

For every scenario the frames are rendered once (in memory) and four estimators run on the
same images and IMU readings:

* EVO+IMU - the pipeline of Fig. 2.7 (odometry + EKF),
* EVO - vision only (constant-velocity prediction, scale from the initial velocity),
* mono - OpenCV essential-matrix odometry on a dewarped forward pinhole view, each step
  scaled to the ground-truth step length (a help the others do not get),
* IMU - dead reckoning.

Metrics come from the ``evo`` package (APE/RPE translation RMSE, no alignment) plus the
final displacement. The urban run also gives the per-stage timing table (Table 2.6).
Trajectory plots go to docs/img/evo/, tables to the ``evo`` section of docs/benchmarks.md.

    .venv/bin/python benchmarks/evo_odometry.py                 # all scenarios (~10 min on 2 cores)
    .venv/bin/python benchmarks/evo_odometry.py --scenarios line circle --no-write
    .venv/bin/python benchmarks/evo_odometry.py --quick   # smoke run: 1 s of 'line', nothing written
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))  # _report (already there when run as a script)

from _report import command_line, machine_line, write_results, write_section
from secplan.perception.evo.baselines import imu_dead_reckoning, monocular_essential
from secplan.perception.evo.camera import cylindrical_maps, default_camera, dewarp
from secplan.perception.evo.dataset import Dataset
from secplan.perception.evo.evaluation import evaluate_arrays
from secplan.perception.evo.pipeline import run_frames
from secplan.perception.evo.synthetic import Renderer
from secplan.perception.evo.scenarios import (
    SCENARIOS,
    ImuNoise,
    make_scenario,
    synthesize_imu,
    true_motion,
)
from secplan.progress import counter

IMG_DIR = ROOT / "docs" / "img" / "evo"
METHODS = ("EVO+IMU", "EVO", "mono", "IMU")


def render_in_memory(name: str, seed: int = 1, duration: float | None = None):
    sc = make_scenario(name, seed=seed, duration=duration)
    cam = default_camera()
    times = sc.frame_times()
    pos, rot = sc.trajectory.pose(times)
    rend = Renderer(sc.world, cam)
    frames = []
    t0 = time.perf_counter()
    with counter(f"render {name}", len(times)) as advance:
        for k in range(len(times)):
            frames.append(rend.render(pos[k], rot[k]))
            advance()
    render_s = time.perf_counter() - t0
    imu = synthesize_imu(sc.trajectory, sc.imu_rate, ImuNoise(), seed=seed + 2000)
    v0 = true_motion(sc.trajectory, np.array([0.0]))[1][0]
    ds = Dataset(Path(f"<{name}>"), cam, np.arange(len(times)), times, imu, rot[0], pos[0], v0, {"scenario": name})
    return sc, ds, frames, (times, pos, rot), render_s


def stream(ds, frames):
    return ((k, float(t), frames[k], "") for k, t in enumerate(ds.frame_times))


def run_all(name: str, duration: float | None = None):
    sc, ds, frames, gt, render_s = render_in_memory(name, duration=duration)
    est, extra = {}, {}
    r = run_frames(ds, stream(ds, frames), len(frames), use_imu=True, progress=sys.stderr.isatty())
    est["EVO+IMU"] = (r.times, r.positions, r.rotations)
    extra["EVO+IMU"] = {"fps": r.fps, "degraded": len(r.degraded), "timings": r.timings, "points": len(r.cloud)}
    r2 = run_frames(ds, stream(ds, frames), len(frames), use_imu=False, progress=sys.stderr.isatty())
    est["EVO"] = (r2.times, r2.positions, r2.rotations)
    extra["EVO"] = {"fps": r2.fps, "degraded": len(r2.degraded)}
    t, p, R, info = monocular_essential(ds, gt[1], frames=stream(ds, frames))
    est["mono"] = (t, p, R)
    extra["mono"] = info
    est["IMU"] = imu_dead_reckoning(ds)
    metrics = {m: evaluate_arrays(est[m], gt, rpe_delta=1.0) for m in METHODS}
    return sc, gt, est, metrics, extra, render_s, frames


def plot(name: str, gt, est, metrics) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 5.2), dpi=110)
    ax.plot(gt[1][:, 0], gt[1][:, 1], "k-", lw=2.2, label="ground truth")
    style = {"EVO+IMU": "C2-", "EVO": "C0--", "mono": "C3-.", "IMU": "C7:"}
    lim = np.ptp(gt[1][:, :2], axis=0).max() + 2.0
    for m in METHODS:
        p = est[m][1]
        if np.abs(p[:, :2] - gt[1][:, :2]).max() > 3 * lim:  # do not let a diverged peer squash the plot
            p = p[np.abs(p[:, :2] - gt[1][0, :2]).max(axis=1) < 1.5 * lim]
        ax.plot(p[:, 0], p[:, 1], style[m], lw=1.3, label=f"{m} (APE {metrics[m]['ape_rmse']:.2f} m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{name}: {SCENARIOS[name]}", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    IMG_DIR.mkdir(parents=True, exist_ok=True)
    out = IMG_DIR / f"trajectory_{name}.png"
    from secplan.atomic import atomic_open

    with atomic_open(out, "wb") as fh:
        fig.savefig(fh, format="png", bbox_inches="tight")
    plt.close(fig)
    return out


def frame_picture(name: str, frame: np.ndarray) -> Path:
    """One omnidirectional frame beside its cylindrical panorama (Fig. 2.8)."""
    import cv2

    from secplan.atomic import write_bytes

    cam = default_camera()
    pano = dewarp(frame, cylindrical_maps(cam, 960, 240))
    canvas = np.zeros((480, 480 + 960), np.uint8)
    canvas[:, :480] = frame
    canvas[120:360, 480:] = pano
    _ok, buf = cv2.imencode(".png", canvas)
    out = IMG_DIR / f"frame_{name}.png"
    IMG_DIR.mkdir(parents=True, exist_ok=True)
    write_bytes(out, buf.tobytes())
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenarios", nargs="+", default=list(SCENARIOS), choices=list(SCENARIOS))
    ap.add_argument("--no-write", action="store_true", help="print only; leave docs/ alone")
    ap.add_argument("--quick", action="store_true",
                    help="smoke run: the first second of 'line' only; implies --no-write")
    args = ap.parse_args(argv)
    duration = None
    if args.quick:
        args.scenarios, args.no_write, duration = ["line"], True, 1.0
    rows, timing, notes = [], None, []
    raw: dict[str, dict] = {}
    for name in args.scenarios:
        t0 = time.perf_counter()
        _sc, gt, est, metrics, extra, render_s, frames = run_all(name, duration)
        wall = time.perf_counter() - t0
        L = metrics["EVO+IMU"]["path_length"]
        for m in METHODS:
            mm = metrics[m]
            rows.append((name, len(frames), L, m, mm["ape_rmse"], 100 * mm["ape_rmse"] / L, mm["rpe_rmse"], mm["final_displacement"]))
        ratio = metrics["EVO+IMU"]["ape_rmse"] / max(metrics["mono"]["ape_rmse"], 1e-12)
        raw[name] = {"frames": len(frames), "path_length_m": float(L), "wall_s": wall,
                     "render_s": render_s, "evo_over_mono_ape": float(ratio),
                     "methods": {m: {k: (None if v is None else float(v)) for k, v in metrics[m].items()
                                     if v is None or np.isscalar(v)} for m in METHODS},
                     "evo_imu_fps": float(extra["EVO+IMU"]["fps"]),
                     "degraded_frames": int(extra["EVO+IMU"]["degraded"]),
                     "mono_failed_frames": int(extra["mono"]["failed_frames"])}
        notes.append(
            f"| {name} | {ratio:.2f} | {100 * metrics['EVO+IMU']['ape_rmse'] / L:.2f} % | {extra['EVO+IMU']['fps']:.1f} | "
            f"{extra['EVO+IMU']['degraded']} | {extra['mono']['failed_frames']} | {render_s:.0f} s | {wall:.0f} s |"
        )
        if name == "urban" or (timing is None and name == args.scenarios[-1]):
            timing = (name, extra["EVO+IMU"]["timings"])
        if not args.no_write:
            plot(name, gt, est, metrics)
            if name in ("urban", "indoor"):
                frame_picture(name, frames[len(frames) // 3])
        print(f"{name}: " + ", ".join(f"{m} APE {metrics[m]['ape_rmse']:.3f} m" for m in METHODS) + f", EVO+IMU {extra['EVO+IMU']['fps']:.1f} frames/s, {wall:.0f} s", flush=True)
        del frames

    md = [
        "## EVO: embedded visual odometry on synthetic omnidirectional flights",
        "",
        f"`{command_line()}` on {machine_line()}; raw figures: docs/results/evo.json. 480x480 px frames at 30 Hz ray cast through the",
        "hyperbolic-mirror model, IMU at 200 Hz with white noise and bias (accelerometer 0.05 m/s^2,",
        "gyroscope 0.003 rad/s). APE/RPE: translation RMSE from the `evo` package, no alignment;",
        "RPE over 1 m of path. mono = OpenCV essential matrix on a dewarped 90 deg forward view, **scaled",
        "with the ground-truth step length**; IMU = dead reckoning.",
        "",
        "| scenario | frames | length [m] | method | APE RMSE [m] | APE / length | RPE RMSE [m] | final displacement [m] |",
        "|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    for name, n, L, m, ape, pct, rpe, fin in rows:
        rpe_s = "n/a" if rpe is None else f"{rpe:.3f}"
        md.append(f"| {name} | {n} | {L:.1f} | {m} | {ape:.3f} | {pct:.2f} % | {rpe_s} | {fin:.3f} |")
    md += [
        "",
        "| scenario | EVO+IMU APE / mono APE | EVO+IMU APE / length | EVO+IMU frames/s | degraded frames | mono failed frames | render | wall |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
        *notes,
        "",
        "Targets (issue 6): urban EVO+IMU APE at most half of mono's and at most 1 % of the path;",
        ">= 30 frames/s. Thesis Table 2.4: EVO 10.66 m on its 400 m urban canyon (2.7 %), SVO 19.13 m.",
    ]
    if timing is not None:
        name, tm = timing
        md += [
            "",
            f"Per-stage time of EVO+IMU on '{name}' (cf. thesis Table 2.6; mean +- sd per frame):",
            "",
            "| stage | time [ms] |",
            "|---|---:|",
        ]
        total = np.sum([v for v in tm.values()], axis=0)
        for stage, v in tm.items():
            md.append(f"| {stage} | {1000 * v.mean():.2f} +- {1000 * v.std():.2f} |")
        md.append(f"| total | {1000 * total.mean():.2f} +- {1000 * total.std():.2f} ({1 / total.mean():.1f} frames/s) |")
    md += ["", "Trajectory plots: " + ", ".join(f"[{n}](img/evo/trajectory_{n}.png)" for n in args.scenarios)]
    text = "\n".join(md)
    print(text)
    if not args.no_write:
        if timing is not None:
            raw[timing[0]]["stage_ms_mean"] = {k: 1000 * float(v.mean()) for k, v in timing[1].items()}
        write_results("evo", {"scenarios": raw})
        write_section("evo", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
