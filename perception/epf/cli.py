"""``secplan epf``: run the Edge-Preserving Filter on images, arrays, signals and folders.

``register`` only builds the parser; OpenCV, numba and rich are imported when the command
runs, so ``secplan --help`` stays fast and works without the perception extra.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from secplan.errors import InputError

EXAMPLES = """\
examples:
  secplan epf noisy.png -o clean.png --window 10 --tau 10
  secplan epf noisy.png -o clean.png --tau auto      # tau from a robust noise estimate
  secplan epf noisy.png -o clean.png --reading literal   # the thesis's Eq. 2.9 as printed
  secplan epf frames/ -o frames_epf/                 # every image, array and table in a folder
  secplan epf frames/ -o frames_epf/ --jobs 2 --results epf.jsonl   # on a local Dask cluster
  secplan epf frames/ -o frames_epf/ --scheduler tcp://head:8786 --resume epf.jsonl
  secplan epf gyro.csv -o gyro_epf.csv --window 11 --tau 30      # one signal per column
  secplan epf imu.csv --window 11 --tau 30 --channel-axis 1      # columns filtered jointly
  secplan epf volume.npy -o volume_epf.npy --window 5,5,5 --tau 20

Inputs: PNG, JPEG, TIFF, BMP images (8 or 16 bit; an alpha channel is kept as it is),
.npy arrays of any dimension, .csv tables (one row per sample; a header row is kept).
A run that changes fewer than 0.1 % of the samples (or changes them by less than a tenth
of the estimated noise) says so on stderr, with the noise estimate and a suggested tau.
Without -o the result goes beside the input as NAME.epf.SUFFIX. An output never replaces
its input unless --overwrite-input is given.
"""


def register(subparsers, common) -> None:
    """Add the ``epf`` sub-command."""
    p = subparsers.add_parser(
        "epf",
        help="denoise images, volumes and signals with the Edge-Preserving Filter",
        description=(
            "Remove Gaussian and salt-and-pepper noise while keeping edges, with the "
            "Edge-Preserving Filter of thesis Sec. 2.2.2 (sliding subwindows, threshold tau)."
        ),
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("input", metavar="IN", help="file or folder to filter")
    from secplan.outputs import add_output

    add_output(p, "-o", "--output", kind="claimed", override="overwrite_input", metavar="OUT",
               help="output file (or folder)")
    p.add_argument(
        "--window",
        default="10",
        metavar="K[,K...]",
        help="subwindow size, one number for all axes or one per axis (default 10)",
    )
    p.add_argument(
        "--tau",
        type=parse_tau,
        default=10.0,
        metavar="TAU|auto",
        help="edge/noise threshold in data units (default 10); 'auto' picks it from a robust "
        "noise estimate of each input (docs/epf.md, 'Choosing tau')",
    )
    p.add_argument(
        "--reading",
        choices=("delta-m", "literal", "centre"),
        default="delta-m",
        help="the distance in the weight (tau - d)^2: 'delta-m' (default), the subwindow's mean "
        "distance, which reproduces the thesis's 1-D results; 'literal', each sample's own "
        "distance: the thesis's literal Eq. 2.9 (the default before); 'centre', the centre "
        "sample's distance (App. A.5)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="print what the run did as JSON: tau used, noise estimate, share of samples changed",
    )
    p.add_argument(
        "--sigma",
        type=float,
        default=0.3,
        help="Gaussian pre-smoothing sigma (default 0.3; 0 = off)",
    )
    p.add_argument(
        "--smoothing-size", type=int, default=5, help="Gaussian pre-smoothing taps (default 5)"
    )
    p.add_argument(
        "--channel-axis",
        type=int,
        default=None,
        metavar="AXIS",
        help="axis of the channels in a .npy array; 1 for a .csv whose columns are channels "
        "of one signal (images: automatic)",
    )
    p.add_argument(
        "--update",
        choices=("non-edge", "noise"),
        default="non-edge",
        help="smooth every sample of an edge-free subwindow (default) or only its noise",
    )
    p.add_argument(
        "--no-border-rule",
        action="store_true",
        help="also smooth noise on the subwindow border (the thesis does not)",
    )
    p.add_argument(
        "--overwrite-input",
        action="store_true",
        help="allow an output path that is the input itself",
    )
    from secplan.scaleout import add_options

    add_options(p)  # a folder: one task per file (docs/scale-out.md)
    p.set_defaults(func=run)


def parse_tau(text: str) -> float | str:
    """``"auto"`` or a number (range checked by the filter, which names ``tau``)."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number or 'auto', got {text!r}") from None


def parse_window(text: str) -> list[int]:
    """``"10"`` -> ``[10]``, ``"11,1"`` -> ``[11, 1]``; InputError naming --window."""
    try:
        sizes = [int(part) for part in text.split(",")]
    except ValueError:
        raise InputError(f"--window: expected integers separated by commas, got {text!r}") from None
    if any(k < 1 for k in sizes):
        raise InputError(f"--window: sizes must be at least 1, got {text!r}")
    return sizes


def run(args: argparse.Namespace) -> int:
    """Filter one file or every supported file of a folder."""
    from secplan.perception.epf import io as epf_io

    source = Path(args.input)
    window = parse_window(args.window)
    if source.is_dir():
        jobs = _folder_jobs(source, args, epf_io)
    elif source.exists():
        jobs = [(source, _single_target(source, args, epf_io))]
    else:
        raise InputError("no such file or folder", where=str(source))
    for src, dst in jobs:
        if _same_file(src, dst) and not args.overwrite_input:
            raise InputError(f"-o: {dst} is the input itself; pass --overwrite-input to replace it")
    from secplan.outputs import claim

    claim("-o", [dst for _, dst in jobs], override=args.overwrite_input)
    from secplan.atomic import check_writable

    checked: set[Path] = set()
    for _, dst in jobs:  # a bad -o fails now, before any file is read or filtered
        if dst.parent not in checked:
            check_writable(dst)
            checked.add(dst.parent)
    if len(jobs) == 1 and not source.is_dir():
        import sys

        src, dst = jobs[0]
        shape, seconds, report = _filter_file_report(src, dst, window, args, epf_io)
        if report["warning"]:
            print(f"secplan: warning: {report['warning']}", file=sys.stderr)
        if args.json:
            from secplan.cli.common import emit_json

            emit_json(report)
        else:
            auto = " auto" if report["tau_auto"] else ""
            print(
                f"{src} -> {dst} ({'x'.join(map(str, shape))}, {seconds * 1e3:.0f} ms, "
                f"tau{auto} {report['tau']:.3g}, {100 * report['changed_fraction']:.1f} % "
                f"of the samples changed)"
            )
        return 0
    return _filter_folder(jobs, window, args, epf_io)


def _single_target(source: Path, args, epf_io) -> Path:
    epf_io.kind_of(source)
    if args.output is None:
        return source.with_name(f"{source.stem}.epf{source.suffix}")
    target = Path(args.output)
    if target.is_dir():
        target = target / source.name
    if epf_io.kind_of(source) != epf_io.kind_of(target):
        raise InputError(
            f"-o: cannot write {epf_io.kind_of(source)} data as {target.suffix or 'a file without suffix'}"
        )
    return target


def _folder_jobs(source: Path, args, epf_io) -> list[tuple[Path, Path]]:
    if args.output is None:
        raise InputError("-o: a folder input needs an output folder (-o OUT)")
    target = Path(args.output)
    if target.exists() and not target.is_dir():
        raise InputError(f"-o: {target} is a file; a folder input needs an output folder")
    files = sorted(
        f
        for f in source.iterdir()
        if f.is_file() and not f.name.startswith(".") and f.suffix.lower() in epf_io.SUFFIXES
    )
    if not files:
        raise InputError(
            f"holds no files to filter ({', '.join(epf_io.SUFFIXES)})", where=str(source)
        )
    return [(f, target / f.name) for f in files]


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (b.exists() and a.samefile(b))
    except OSError:
        return False


_TASK_OPTIONS = ("tau", "sigma", "smoothing_size", "channel_axis", "update", "no_border_rule",
                 "reading")


def epf_task(src: str, dst: str, window: list[int], options: dict) -> dict:
    """One file of a folder, on a worker: filter and write it; bad input is this file's
    error record (the message names the file), not the end of the batch."""
    from secplan.perception.epf import io as epf_io

    try:
        shape, seconds, report = _filter_file_report(Path(src), Path(dst), window,
                                                     argparse.Namespace(**options), epf_io)
    except InputError as exc:
        return {"status": "error", "error": str(exc)}
    record = {"output": dst, "shape": list(shape), "seconds": seconds, "tau": report["tau"],
              "changed_fraction": report["changed_fraction"],
              "noise_sigma": report["noise"]["sigma"]}
    if report["warning"]:
        record["warnings"] = [report["warning"]]
    return record


def _filter_folder(jobs, window, args, epf_io) -> int:
    import sys

    from secplan.scaleout import Counts, WorkItem, batch_results, run_cli_batch

    results = batch_results(args)
    options = {k: getattr(args, k) for k in _TASK_OPTIONS}
    tasks = [WorkItem(src.name, epf_task, (str(src), str(dst), window, options)) for src, dst in jobs]
    counts = Counts()
    records = list(run_cli_batch(tasks, args, results, label="epf", counts=counts))
    done = counts.done + counts.skipped
    if args.json:
        from secplan.cli.common import emit_json

        emit_json({"files": records, "filtered": done, "total": len(jobs)})
    else:
        print(f"filtered {done} of {len(jobs)} files into {Path(args.output)}", file=sys.stdout)
    return 2 if counts.failed else 0


def _filter_file_report(src: Path, dst: Path, window, args, epf_io):
    """Read, filter and write one file: the data shape, the filter's seconds, and what the run did: the ``tau`` used, the noise estimate, the
    share of samples changed and the no-op warning (None when the run did its work)."""
    from secplan.perception.epf import denoise
    from secplan.perception.epf import noise as epf_noise

    loaded = epf_io.read(src)
    data = loaded.data
    options = {
        "smoothing_sigma": args.sigma,
        "smoothing_size": args.smoothing_size,
        "update": args.update,
        "protect_border": not args.no_border_rule,
        "reading": getattr(args, "reading", "delta-m"),
    }
    try:
        part, sizes, channel_axis, assemble = _what_to_filter(loaded, window, args.channel_axis)
        estimate = epf_noise.estimate_noise(part, sizes, channel_axis=channel_axis)
        tau = estimate.tau if args.tau == "auto" else args.tau
        start = time.perf_counter()
        filtered = denoise(part, sizes, tau, channel_axis=channel_axis, **options)
        seconds = time.perf_counter() - start
    except InputError as exc:
        raise InputError(str(exc), where=str(src)) from None
    epf_io.write(dst, assemble(filtered), loaded)
    changed = epf_noise.changed_fraction(part, filtered)
    report = {
        "input": str(src),
        "output": str(dst),
        "shape": list(data.shape),
        "seconds": seconds,
        "tau": float(tau),
        "tau_auto": args.tau == "auto",
        "reading": options["reading"],
        "changed_fraction": changed,
        "rms_change": epf_noise.rms_change(part, filtered),
        "noise": estimate.as_dict(),
    }
    report["warning"] = epf_noise.no_op_warning(
        float(tau), changed, report["rms_change"], estimate
    )
    return data.shape, seconds, report


def _what_to_filter(loaded, window, channel_axis):
    """``(data, window, channel_axis, assemble)``: the part of a file the filter sees (an
    image without its alpha channel; a table's columns as separate signals unless they are
    channels) and how to put the result back into the file's layout."""
    data = loaded.data
    sizes = window[0] if len(window) == 1 else window
    if loaded.kind == "image":
        if data.ndim == 2:
            return data, sizes, None, lambda out: out
        if data.shape[-1] in (2, 4):  # colour (or gray) plus alpha: the alpha stays as it is
            def with_alpha(out):
                full = data.copy()
                full[..., :-1] = out
                return full

            return data[..., :-1], sizes, -1, with_alpha
        return data, sizes, -1, lambda out: out
    if loaded.kind == "table":
        if channel_axis is None:  # every column its own signal: no window across columns
            return data, ((window[0], 1) if len(window) == 1 else window), None, lambda o: o
        if channel_axis not in (1, -1):
            raise InputError(
                "--channel-axis: for a .csv table only 1 makes sense (the columns are the "
                "channels)"
            )
        return data, sizes, 1, lambda out: out
    return data, sizes, channel_axis, lambda out: out
