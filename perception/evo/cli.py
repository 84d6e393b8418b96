"""``secplan evo render|run|eval``: synthetic data sets, odometry and evaluation.

``register`` only builds parsers; numpy, OpenCV, numba and evo are imported inside the
handlers so the core CLI starts without the perception extra.
"""

from __future__ import annotations

import argparse
import json
import sys

EXAMPLES = """\
examples:
  secplan evo render --scenario urban -o /tmp/urban            # ~1500 frames, 480x480
  secplan evo render --scenario line -o /tmp/line --frames 60 --noise 5
  secplan evo run /tmp/urban -o /tmp/urban/traj.txt --cloud /tmp/urban/cloud.ply
  secplan evo run /tmp/line -o /tmp/line/traj.txt --pixel-sigma 0.3 --derotate
  secplan evo run /tmp/line -o /tmp/line/lk.txt --no-refine    # frame-to-frame LK only
  secplan evo run /tmp/urban /tmp/line -o trajs/ --jobs 2 --results evo.jsonl  # trajs/NAME.txt
  secplan evo run /tmp/urban -o /tmp/urban/fused.txt --map-heading fused   # map with the filter heading
  secplan evo eval /tmp/urban/traj.txt /tmp/urban/groundtruth.txt --json
scenarios: urban, indoor, line, liftoff, square, square_fixed, circle, circle_fixed
"""


def register(subparsers, common) -> None:
    """Add ``secplan evo`` and its sub-commands."""
    p = subparsers.add_parser(
        "evo",
        help="Embedded Visual Odometry: render synthetic omnidirectional data, run, evaluate",
        description="Embedded Visual Odometry (thesis Sec. 2.2.3) for a catadioptric camera fused with an IMU.",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="evo_command", metavar="ACTION")
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])

    r = sub.add_parser("render", help="render a synthetic data set with ground truth", epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("--scenario", required=True, help="urban, indoor, line, liftoff, square, square_fixed, circle, circle_fixed")
    from secplan.outputs import add_output, reads

    add_output(r, "-o", "--output", kind="dir", files=_render_files, required=True, metavar="DIR", help="folder to write (images/, groundtruth.txt, imu.txt, times.txt, camera.yaml)")
    r.add_argument("--frames", type=int, default=None, help="render only the first N frames")
    r.add_argument("--noise", type=float, default=0.0, metavar="SIGMA", help="Gaussian image noise (grey levels)")
    r.add_argument("--salt-pepper", type=float, default=0.0, metavar="FRAC", help="fraction of pixels set to 0 or 255")
    r.add_argument("--no-imu-noise", action="store_true", help="write exact IMU readings")
    r.add_argument("--seed", type=int, default=1, help="random seed of the noise (default 1)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=_render)

    u = sub.add_parser("run", help="run EVO (+ IMU EKF) on a data set, write a TUM trajectory", epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    reads(u.add_argument("dataset", metavar="DIR", nargs="+", help="a data set folder; several: one "
                         "task each on the scale-out layer (docs/scale-out.md)"), _dataset_files)
    add_output(u, "-o", "--output", kind="dir", files=_per_dataset(".txt"), required=True,
               metavar="TRAJ", help="TUM trajectory file to "
               "write; with several DIRs a folder for NAME.txt files")
    u.add_argument("--no-imu", action="store_true", help="vision only (constant-velocity prediction)")
    add_output(u, "--cloud", kind="dir", files=_per_dataset(".ply"), metavar="PLY",
               help="also write the triangulated point cloud (with several DIRs a folder for "
               "NAME.ply files)")
    u.add_argument("--epf", action="store_true", help="denoise every frame with the EPF first (needs the epf plugin)")
    u.add_argument("--pixel-sigma", type=float, default=None, metavar="PX", help="tracking noise the odometry assumes (default 0.4 px, chosen on urban tuning worlds; docs/evo.md)")
    u.add_argument("--derotate", action="store_true", help="turn the previous image with the predicted turn before tracking (docs/evo.md)")
    u.add_argument("--map-heading", choices=("visual", "fused"), default="visual", help="heading the map is built with in EVO+IMU: the visual one (default) or the filter's, which locks onto the gyro bias (docs/evo.md)")
    u.add_argument("--refine", action=argparse.BooleanOptionalAction, default=None, help="align each track with its first view, warped by the geometry, after LK (default: on; docs/evo.md)")
    u.add_argument("--json", action="store_true", help="print the run summary as JSON")
    u.add_argument("--quiet", action="store_true", help="no progress bar")
    from secplan.scaleout import add_options

    add_options(u)
    u.set_defaults(func=_run)

    e = sub.add_parser("eval", help="APE/RPE/final displacement of a trajectory against ground truth", epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    e.add_argument("trajectory", metavar="TRAJ", help="TUM trajectory to evaluate")
    e.add_argument("groundtruth", metavar="GT", help="ground-truth TUM trajectory")
    e.add_argument("--rpe-delta", type=float, default=1.0, metavar="M", help="RPE pair distance in metres (default 1)")
    e.add_argument("--align", action="store_true", help="SE(3)-align before the APE (default: none, as in the thesis)")
    e.add_argument("--json", action="store_true", help="print JSON with ape_rmse, rpe_rmse, final_displacement, path_length (m)")
    e.set_defaults(func=_eval)


DATASET_FILES = ("camera.yaml", "times.txt", "imu.txt", "groundtruth.txt")


def _dataset_files(folder):
    """The files of a data set folder that ``evo run`` reads (the output rule's inputs)."""
    files = [folder / n for n in DATASET_FILES]
    images = folder / "images"
    if images.is_dir():
        files += sorted(images.iterdir())
    return files


def _render_files(args, out: str) -> list[str]:
    """What ``evo render -o DIR`` writes: its four tables and the images already there."""
    from pathlib import Path

    return [str(p) for p in _dataset_files(Path(out))]


def _per_dataset(suffix: str):
    """``evo run -o``/``--cloud``: the file itself, or FOLDER/NAME.SUFFIX per data set."""
    def files(args, out: str) -> list[str]:
        from pathlib import Path

        if len(args.dataset) == 1:
            return [out]
        return [str(Path(out) / f"{Path(d).name}{suffix}") for d in args.dataset]

    return files


def _render(args) -> int:
    from .synthetic import render_sequence
    from .scenarios import ImuNoise

    out = render_sequence(
        args.scenario,
        args.output,
        frames=args.frames,
        noise_sigma=args.noise,
        salt_pepper=args.salt_pepper,
        imu_noise=None if args.no_imu_noise else ImuNoise(),
        seed=args.seed,
        progress=not args.quiet and sys.stderr.isatty(),
    )
    import yaml

    meta = yaml.safe_load((out / "camera.yaml").read_text())
    print(f"wrote {meta['frames']} frames of '{meta['scenario']}' ({meta['path_length']:.1f} m) to {out}")
    return 0


def _run(args) -> int:
    from secplan.errors import InputError

    from . import run
    from .odometry import EvoConfig

    if args.pixel_sigma is not None and not (0.0 < args.pixel_sigma <= 10.0):
        raise InputError(f"--pixel-sigma: must be in (0, 10] px, got {args.pixel_sigma}")
    opts = {"derotate": args.derotate}
    if args.refine is not None:
        opts["refine"] = args.refine
    if args.pixel_sigma is not None:
        opts["pixel_sigma"] = args.pixel_sigma
    if len(args.dataset) > 1:
        return _run_many(args, opts)
    pre = None
    if args.epf:
        pre = _epf_preprocess()
    res = run(args.dataset[0], args.output, use_imu=not args.no_imu, cloud=args.cloud, progress=not args.quiet and sys.stderr.isatty(), preprocess=pre, config=EvoConfig(**opts), map_heading=args.map_heading)
    summary = _summary(res, args.output)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"{summary['frames']} frames, {summary['fps']} frames/s (odometry), {summary['points']} points -> {args.output}")
        for k, v in summary["ms_per_stage"].items():
            print(f"  {k:<20} {v:7.2f} ms")
        if res.degraded:
            print(f"warning: {len(res.degraded)} degraded frames (IMU carried the pose), first: frame {res.degraded[0][0]}: {res.degraded[0][1]}", file=sys.stderr)
    return 0


def _summary(res, trajectory) -> dict:
    return {
        "frames": len(res.times),
        "degraded_frames": len(res.degraded),
        "degraded": [{"frame": k, "reason": why} for k, why in res.degraded[:50]],
        "fps": round(res.fps, 1),
        "ms_per_stage": {k: round(1000 * float(v.mean()), 2) for k, v in res.timings.items()},
        "points": len(res.cloud),
        "trajectory": str(trajectory),
    }


def evo_task(dataset: str, out: str, cloud: str | None, use_imu: bool, epf: bool, opts: dict,
             map_heading: str) -> dict:
    """One recording of a batch, on a worker: run EVO, write its trajectory, return the
    summary ``evo run --json`` prints; bad input is this recording's error record."""
    from secplan.errors import InputError

    from . import run
    from .odometry import EvoConfig

    try:
        res = run(dataset, out, use_imu=use_imu, cloud=cloud, progress=False,
                  preprocess=_epf_preprocess() if epf else None, config=EvoConfig(**opts),
                  map_heading=map_heading)
    except InputError as exc:
        return {"status": "error", "error": f"{dataset}: {exc}" if dataset not in str(exc) else str(exc)}
    return _summary(res, out)


def _run_many(args, opts: dict) -> int:
    """Several recordings: one task each; OUT/NAME.txt (and CLOUD/NAME.ply)."""
    from pathlib import Path

    from secplan.atomic import prepare_dir
    from secplan.errors import InputError
    from secplan.scaleout import Counts, WorkItem, batch_results, run_cli_batch

    from .odometry import EvoConfig

    EvoConfig(**opts)
    results = batch_results(args)
    names = [Path(d).name for d in args.dataset]
    if len(set(names)) != len(names):
        raise InputError("DIR: two data sets with the same folder name; their outputs would collide")
    if args.epf:
        _epf_preprocess()  # the plugin is there, or a one-line error now
    prepare_dir(args.output)
    if args.cloud:
        prepare_dir(args.cloud)
    tasks = [WorkItem(n, evo_task, (d, str(Path(args.output) / f"{n}.txt"),
                                str(Path(args.cloud) / f"{n}.ply") if args.cloud else None,
                                not args.no_imu, args.epf, opts, args.map_heading))
             for d, n in zip(args.dataset, names)]
    counts = Counts()
    summaries = {}
    for rec in run_cli_batch(tasks, args, results, label="evo", counts=counts,
                             progress=not args.quiet):
        if rec["status"] == "ok":
            summaries[rec["task"]] = {k: v for k, v in rec.items() if k not in ("task", "status")}
    if args.json:
        print(json.dumps(summaries, indent=2))
    else:
        for name, sm in summaries.items():
            print(f"{name}: {sm['frames']} frames, {sm['fps']} frames/s, {sm['points']} points -> {sm['trajectory']}")
        print(f"ran {counts.done + counts.skipped} of {len(tasks)} data sets into {args.output}")
    return 2 if counts.failed else 0


def _epf_preprocess():
    """The EPF of Sec. 2.2.2 as a frame filter, if that plugin is installed: the perception
    plugin ``epf`` of the entry-point group ``secplan.perception``, whose call ``denoise(image,
    window, tau)`` filters a frame; looked up by name so that EVO does not import it directly."""
    from secplan.plugins import PERCEPTION, names, perception_plugin

    from secplan.errors import InputError

    if "epf" not in names(PERCEPTION):
        raise InputError("--epf: the EPF perception plugin (entry point 'epf' in group "
                         "secplan.perception) is not installed")
    try:
        denoise = perception_plugin("epf", flag="--epf").denoise
    except ImportError as exc:
        raise InputError(f"--epf: the EPF perception plugin cannot be loaded: {exc}") from None
    import numpy as np

    # thesis Sec. 2.3.3 settings: subwindow image size / 150 but at least 10 x 10 px, tau = 10
    def pre(img):
        out = denoise(img.astype(np.float64), max(10, img.shape[0] // 150), 10.0)
        return np.clip(np.round(out), 0, 255).astype(np.uint8)

    return pre


def _eval(args) -> int:
    from . import evaluate

    m = evaluate(args.trajectory, args.groundtruth, rpe_delta=args.rpe_delta, align=args.align)
    if args.json:
        print(json.dumps(m, indent=2))
    else:
        print(f"path length          {m['path_length']:.3f} m")
        pct = m["ape_percent_of_length"]
        print(f"APE RMSE             {m['ape_rmse']:.3f} m" + (f"  ({pct:.2f}% of length)" if pct is not None else ""))
        rpe = "n/a (path too short)" if m["rpe_rmse"] is None else f"{m['rpe_rmse']:.3f} m"
        print(f"RPE RMSE ({m['rpe_delta_m']:g} m)       {rpe}")
        print(f"final displacement   {m['final_displacement']:.3f} m")
    return 0
