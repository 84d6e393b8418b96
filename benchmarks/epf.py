"""Speed of the Edge-Preserving Filter (thesis Table 2.3) against OpenCV's implementation.

Runs the Table 2.3 frame sizes (RGB, 10 x 10 subwindow, tau 10) through
``secplan.perception.epf.denoise`` and ``cv2.ximgproc.edgePreservingFilter`` in the same
run, prints frames per second and the ratio, checks that time grows linearly in pixels and
in subwindow area, measures peak memory and the first-call (compile / cache load) time, and
writes the ``epf`` section of docs/benchmarks.md.

    .venv/bin/python benchmarks/epf.py            # full run (about two minutes)
    .venv/bin/python benchmarks/epf.py --quick    # fewer repeats, no report
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

SIZES = [(240, 180), (320, 240), (480, 320), (640, 480), (800, 600), (1024, 768)]
THESIS_HZ = {  # Table 2.3: EPF CPU (one core, i7-3930K) and GPU (GTX580)
    (240, 180): (2.0, 80.4),
    (320, 240): (1.1, 48.0),
    (480, 320): (0.5, 23.8),
    (640, 480): (0.3, 12.4),
    (800, 600): (0.2, 7.7),
    (1024, 768): (0.1, 4.2),
}
WINDOWS = [3, 5, 7, 10, 14, 20]


def frame(width: int, height: int, seed: int = 0) -> np.ndarray:
    """A natural photograph (scikit-image's coffee) resized and corrupted as in Sec. 2.3.3."""
    import cv2
    from secplan.perception.epf.quality import corrupt_image
    from skimage import data

    image = cv2.resize(data.coffee(), (width, height), interpolation=cv2.INTER_AREA)
    return corrupt_image(image, np.random.default_rng(seed))


def seconds_per_call(fn, repeats: int) -> tuple[float, float]:
    """(median, minimum) wall time of ``repeats`` calls after one warm-up call."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), float(np.min(times))


def first_call_seconds(cache_dir: str | None) -> float:
    """Time of the first ``denoise`` call in a fresh interpreter (imports excluded)."""
    code = (
        "import time, numpy as np, numba\n"
        "from secplan.perception.epf import denoise\n"
        "x = np.zeros((48, 64, 3), np.uint8)\n"
        "t = time.perf_counter(); denoise(x, 10, 10, channel_axis=-1)\n"
        "print(time.perf_counter() - t)\n"
    )
    env = dict(os.environ)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return float(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats; no report")
    args = parser.parse_args(argv)

    import cv2
    import numba
    from rich.console import Console
    from rich.table import Table
    from secplan.perception.epf import denoise
    from secplan.perception.epf.quality import markdown_table
    from secplan.progress import counter

    console = Console()
    reps = 5 if args.quick else 30
    cv_reps = 1 if args.quick else 2
    load_before = os.getloadavg()[0]
    rows = []
    with counter("frame sizes", len(SIZES) + len(WINDOWS) + 2) as advance:
        for w, h in SIZES:
            img = frame(w, h)
            ours, ours_min = seconds_per_call(
                lambda img=img: denoise(img, 10, 10.0, channel_axis=-1), reps
            )
            theirs, _ = seconds_per_call(
                lambda img=img: cv2.ximgproc.edgePreservingFilter(img, 10, 10.0), cv_reps
            )
            rows.append((w, h, ours, ours_min, theirs))
            advance()

        img = frame(640, 480)
        window_rows = []
        for k in WINDOWS:
            _, t = seconds_per_call(lambda k=k: denoise(img, k, 10.0, channel_axis=-1), reps)
            window_rows.append((k, t))  # best of the repeats: the least disturbed by load
            advance()

        # the spreading step only visits subwindows without a colour edge: more pass at
        # a larger tau, so time the same frame where three quarters of them pass
        many_pass, _ = seconds_per_call(lambda: denoise(img, 10, 30.0, channel_axis=-1), reps)

        threads = numba.get_num_threads()
        numba.set_num_threads(1)
        one_core, _ = seconds_per_call(lambda: denoise(img, 10, 10.0, channel_axis=-1), reps)
        numba.set_num_threads(threads)
        advance()

        # peak memory of one call on a new size (the workspace is allocated inside it)
        big = frame(1024, 768)
        big = np.ascontiguousarray(big[:-2])  # a size not seen before: fresh buffers
        tracemalloc.start()
        denoise(big, 10, 10.0, channel_axis=-1)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        advance()

    with tempfile.TemporaryDirectory() as empty_cache:
        jit_cold = first_call_seconds(empty_cache)
    jit_warm = first_call_seconds(None)
    load_after = os.getloadavg()[0]

    table = Table(title="EPF, RGB, 10 x 10 subwindow, tau 10")
    for col in ("size", "secplan [Hz]", "OpenCV [Hz]", "ratio", "ns/pixel", "thesis CPU/GPU [Hz]"):
        table.add_column(col, justify="right")
    md_rows = []
    for w, h, ours, ours_min, theirs in rows:
        cpu, gpu = THESIS_HZ[(w, h)]
        ns = ours / (w * h) * 1e9
        table.add_row(
            f"{w}x{h}",
            f"{1 / ours:.1f}",
            f"{1 / theirs:.2f}",
            f"{theirs / ours:.0f}x",
            f"{ns:.0f}",
            f"{cpu} / {gpu}",
        )
        md_rows.append(
            (
                f"{w} x {h}",
                f"{1 / ours:.1f}",
                f"{1 / ours_min:.1f}",
                f"{1 / theirs:.2f}",
                f"{theirs / ours:.0f}x",
                f"{ns:.0f}",
                f"{cpu}",
                f"{gpu}",
            )
        )
    console.print(table)
    # time = fixed + per-unit * units: least-squares fits, against window area and pixels
    areas = np.array([k * k for k, _ in window_rows], dtype=float)
    wtimes = np.array([t for _, t in window_rows])
    w_slope, w_fixed = np.polyfit(areas, wtimes, 1)
    pixels = np.array([w * h for w, h, *_ in rows], dtype=float)
    ptimes = np.array([r[3] for r in rows])  # best of the repeats
    p_slope, p_fixed = np.polyfit(pixels, ptimes, 1)
    win_md = [
        (
            f"{k} x {k}",
            f"{t * 1e3:.1f}",
            f"{(w_fixed + w_slope * k * k) * 1e3:.1f}",
            f"{(t - (w_fixed + w_slope * k * k)) / t * 100:+.0f} %",
        )
        for k, t in window_rows
    ]
    pix_md = [
        (
            f"{w} x {h}",
            f"{t * 1e3:.1f}",
            f"{(p_fixed + p_slope * w * h) * 1e3:.1f}",
            f"{(t - (p_fixed + p_slope * w * h)) / t * 100:+.0f} %",
        )
        for (w, h, _, t, _) in rows
    ]
    for row in win_md:
        console.print("window", *row)
    t640 = rows[3][2]
    console.print(
        f"640x480: {1 / t640:.1f} Hz on {threads} threads, {1 / one_core:.1f} Hz on one, "
        f"{1 / many_pass:.1f} Hz at tau 30; "
        f"peak memory {peak / 2**20:.1f} MiB = {peak / big.nbytes:.1f} x the uint8 frame; "
        f"first call {jit_cold:.1f} s compiling, {jit_warm:.2f} s from the cache; "
        f"load average {load_before:.1f} -> {load_after:.1f}"
    )
    if args.quick:
        return 0

    from _report import machine_line, write_results, write_section

    md = [
        "## EPF speed (`benchmarks/epf.py`)",
        "",
        (
            f"Machine: {machine_line()}; numba {numba.__version__} on {threads} threads, "
            f"OpenCV {cv2.__version__}. The machine is shared: load average "
            f"{load_before:.1f} before, {load_after:.1f} after the run, so absolute rates vary "
            "between runs; the ratio is measured in the same run on the same frames."
        ),
        "",
        (
            f"RGB frames (scikit-image `coffee`, resized, corrupted as in Sec. 2.3.3), 10 x 10 "
            f"subwindow, tau 10. secplan: median (and best) of {reps} calls after a warm-up; "
            f"OpenCV `cv2.ximgproc.edgePreservingFilter`: median of {cv_reps}. Thesis: Table 2.3."
        ),
        "",
        markdown_table(
            [
                "size",
                "secplan [Hz]",
                "best [Hz]",
                "OpenCV [Hz]",
                "secplan / OpenCV",
                "ns per pixel",
                "thesis CPU [Hz]",
                "thesis GPU [Hz]",
            ],
            md_rows,
        ),
        "",
        (
            "Linearity, from the best of the repeats (the least disturbed by other load). "
            f"Frame size: time = {p_fixed * 1e3:.2f} ms + {p_slope * 1e9:.1f} ns per pixel; "
            f"subwindow at 640 x 480: time = {w_fixed * 1e3:.2f} ms + "
            f"{w_slope * 1e3:.3f} ms per window sample (the fixed part is the padding, "
            "pre-smoothing and box means, whose cost grows with the window's side, not its area)."
        ),
        "",
        markdown_table(["frame", "best ms", "linear fit ms", "residual"], pix_md),
        "",
        markdown_table(["subwindow", "best ms", "linear fit ms", "residual"], win_md),
        "",
        (
            f"- 640 x 480 on one thread: {1 / one_core:.1f} Hz ({one_core / t640:.2f}x the "
            f"{threads}-thread time)."
        ),
        (
            f"- 640 x 480 at tau 30, where about three quarters of the subwindows pass the "
            f"edge test and are spread (4 % at tau 10): {1 / many_pass:.1f} Hz median."
        ),
        (
            f"- Peak memory of one call on a new 1024 x 766 frame (tracemalloc, includes the "
            f"buffers kept for the next frame): {peak / 2**20:.1f} MiB, {peak / big.nbytes:.1f} "
            f"times the uint8 frame ({peak / (big.nbytes * 4):.1f} times it as float32)."
        ),
        (
            f"- First call in a fresh process: {jit_cold:.1f} s when numba compiles the kernels "
            f"(empty cache), {jit_warm:.2f} s when it loads them from its cache; not included "
            "above."
        ),
    ]
    path = write_section("epf", "\n".join(md))
    write_results("epf", {
        "threads": threads, "load_average": [load_before, load_after],
        "frames": [{"width": w, "height": h, "median_s": ours, "best_s": best, "opencv_s": theirs}
                   for w, h, ours, best, theirs in rows],
        "windows": [{"side": k, "best_s": t} for k, t in window_rows],
        "one_thread_640x480_s": one_core, "tau30_640x480_s": many_pass,
        "peak_bytes": peak, "jit_cold_s": jit_cold, "jit_warm_s": jit_warm,
    })
    console.print(f"wrote the 'epf' section of {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
