"""The EPF on the 2-D protocol (Sec. 2.3.3, tau = 10): where the error is, as for 1-D.

The 2-D counterpart of part 1 of ``benchmarks/epf_1d.py``: per photograph (one noise draw,
Gaussian sigma 5 + 4 % salt and pepper, subwindow size / 150 but at least 10 x 10), the
squared error of the EPF split by the chessboard distance of each pixel to the nearest edge
pixel of the clean image (a 4-neighbour differs by more than ``--jump``, Euclidean over
channels), next to the noisy input's and a 3 x 3 median's error in the same bins, and how the
subwindows over the pixels of each bin classed them (edge / noise moved / noise kept by the
border rule / neither) with the share of the weight that came from "noise". The EPF is
:func:`secplan.perception.epf.analysis.epf_2d`, which equals ``denoise`` (tested).

Prints the tables and writes the ``epf-2d-edges`` section of docs/benchmarks.md.

    .venv/bin/python benchmarks/epf_2d_edges.py            # five photographs, tau 10
    .venv/bin/python benchmarks/epf_2d_edges.py --quick    # one 128 x 128 crop, no report
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

#: chessboard distance bins; a pixel at distance >= 10 shares no 10 x 10 subwindow with an edge
BINS_2D = ((0, 0), (1, 2), (3, 5), (6, 9), (10, None))
IMAGES = ("astronaut", "chelsea", "coffee", "rocket", "immunohistochemistry")


def analyse(name: str, image: np.ndarray, tau: float, jump: float, seed: int) -> dict:
    """One photograph: the per-bin table as plain numbers."""
    from secplan.perception.epf import analysis as A
    from secplan.perception.epf import quality as Q

    rng = np.random.default_rng(seed)
    noisy = Q.corrupt_image(image, rng)
    win = Q.epf_window(image.shape)
    res = A.epf_2d(noisy, win, tau)
    epf = np.clip(np.rint(res.out), 0, 255)  # as denoise returns uint8
    median = Q._median_2d(noisy)
    t = A.error_by_edge_distance_2d(image, [epf], [res], BINS_2D, jump)
    t_med = A.error_by_edge_distance_2d(image, [median], None, BINS_2D, jump)
    t_noisy = A.error_by_edge_distance_2d(image, [noisy], None, BINS_2D, jump)
    rows = []
    for b, (lo, hi) in enumerate(BINS_2D):
        rows.append({
            "bin": A.bin_label(lo, hi), "pixels": float(t.samples[b] / t.samples.sum()),
            "rmse": float(t.rmse[b]), "mse_share": float(t.mse_share[b] / t.mse),
            "median_rmse": float(t_med.rmse[b]), "noisy_rmse": float(t_noisy.rmse[b]),
            "counts": [float(c) for c in t.counts[b]],
            "noise_weight_share": float(t.noise_weight_share[b]),
        })
    return {"image": name, "shape": list(image.shape), "window": list(win), "tau": tau,
            "jump": jump, "rmse": t.total_rmse, "median_rmse": t_med.total_rmse,
            "noisy_rmse": t_noisy.total_rmse, "psnr": Q.psnr(image, epf.astype(np.uint8)),
            "noisy_psnr": Q.psnr(image, noisy), "bins": rows}


def table(r: dict) -> str:
    from secplan.perception.epf import quality as Q

    n = r["window"][0] * r["window"][1]
    rows = []
    for b in r["bins"]:
        c = " / ".join(f"{x:.1f}" for x in b["counts"])
        share = b["noise_weight_share"]
        rows.append([b["bin"], f"{100 * b['pixels']:.1f} %", f"{b['rmse']:.2f}",
                     f"{100 * b['mse_share']:.0f} %", f"{b['median_rmse']:.2f}",
                     f"{b['noisy_rmse']:.2f}", c,
                     "-" if not np.isfinite(share) else f"{100 * share:.0f} %"])
    rows.append(["all", "100 %", f"{r['rmse']:.2f}", "100 %", f"{r['median_rmse']:.2f}",
                 f"{r['noisy_rmse']:.2f}", "", ""])
    head = (f"**{r['image']}** ({r['shape'][0]} x {r['shape'][1]}, subwindow "
            f"{r['window'][0]} x {r['window'][1]} = {n}; PSNR noisy {r['noisy_psnr']:.2f}, "
            f"EPF {r['psnr']:.2f})")
    return head + "\n\n" + Q.markdown_table(
        ["distance to edge", "pixels", "EPF RMSE in bin", "share of MSE", "median RMSE in bin",
         "noisy RMSE in bin", f"subwindows per pixel (of {n}): edge / noise moved / noise kept "
         "(border) / neither", "weight from noise"], rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tau", type=float, default=10.0)
    ap.add_argument("--jump", type=float, default=30.0,
                    help="colour difference to a 4-neighbour that makes a clean pixel an edge")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--quick", action="store_true", help="one 128 x 128 crop, no report")
    a = ap.parse_args(argv)
    from secplan.perception.epf import quality as Q

    started = time.time()
    images = Q.sample_images()
    results = []
    for name in IMAGES[:1] if a.quick else IMAGES:
        img = images[name]
        if a.quick:
            img = img[:128, :128]
        results.append(analyse(name, img, a.tau, a.jump, a.seed))
    elapsed = time.time() - started
    blocks = [table(r) for r in results]
    for b in blocks:
        print(b, end="\n\n")
    print(f"{elapsed:.0f} s")
    if a.quick:
        return 0
    from _report import command_line, machine_line, write_section
    from secplan.atomic import write_text

    md = ["## EPF on the 2-D protocol: error by distance to the edges (`benchmarks/epf_2d_edges.py`)",
          "", f"Command: `{command_line()}`. Machine: {machine_line()}; {elapsed:.0f} s. "
          f"tau {a.tau:g}; an edge pixel of the clean image differs from a 4-neighbour by more "
          f"than {a.jump:g}; distance: chessboard, in pixels. Discussion: docs/epf.md, "
          "*2-D at tau = 10*.", "", *[b + "\n" for b in blocks]]
    path = write_section("epf-2d-edges", "\n".join(md))
    write_text(ROOT / "docs" / "results" / "epf_2d_edges.json",
               json.dumps(results, indent=1) + "\n")
    print(f"wrote the 'epf-2d-edges' section of {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
