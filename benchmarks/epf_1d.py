"""The EPF on 1-D signals (thesis Sec. 2.3.4): where the error is, and the readings of Sec. 2.2.2.

1. The readings table (issue 29): every reading of
   :data:`secplan.perception.epf.analysis.READINGS` on the nine settings of Sec. 2.3.4
   under the protocol below, with the Gaussian, bilateral and median baselines on the same
   draws, ``denoise``'s default with ``tau="auto"`` and with the best fixed tau per setting;
   and the 2-D figures beside it (the Table 2.1 protocol on the photographs: default and
   literal reading at tau 10 and 30, tau auto, best fixed tau).
2. Error by distance to the nearest step of the clean signal (bins 0, 1-2, 3-5, 6-10, >10
   samples) and how the EPF classed the samples of each bin (alternating line and sawtooth).
3. Protocol readings: OpenCV's 2-D bilateral on a one-row image, "variance of sigma = 10",
   an alternating line of 0/255, a unit sinusoid.

Protocol (the default): the three signals on 0..100, 1,000 samples; Gaussian noise sigma 10,
5 % salt and pepper at the signal's minimum and maximum (0 / 100), and both; EPF window 11,
tau 30; RMSE averaged over 100 noise draws per setting (numpy default_rng, seed 0 for the
readings table, the same draws for every filter).

Prints the tables and writes the ``epf-1d`` section of docs/benchmarks.md.

    .venv/bin/python benchmarks/epf_1d.py            # full run (a few minutes, 2 cores)
    .venv/bin/python benchmarks/epf_1d.py --quick    # 10 trials, one image, no report
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

BASELINES = ("Gaussian", "Bilateral", "Median")
TRIALS = 100  # noise draws per setting (issue 29's protocol)
#: the fixed taus the best-fixed-tau column searches (1-D and 2-D)
TAUS = tuple(range(10, 61, 5))
#: Table 2.2's RMSE per (signal, noise), EPF column. The reference copy of the thesis
#: withholds the table's values ("[Table 2.2 values are withheld from this copy; the
#: protocol above is complete.]", thesis.txt); with None the comparison columns say so.
THESIS_TABLE_2_2: dict[tuple[str, str], float] | None = None


def reading_filters(names: list[str]) -> dict[str, Callable[[np.ndarray], np.ndarray]]:
    """EPF N = 11, tau = 30 under each named reading, as ``signal -> filtered`` callables."""
    from secplan.perception.epf import analysis as A

    return {
        f"EPF {name}": (lambda x, r=A.READINGS[name]: A.epf_1d(x, 11, 30.0, r).out)
        for name in names
    }


def readings_table(trials: int, seed: int = 0) -> tuple[str, dict]:
    """Markdown: RMSE per setting for every reading, the baselines, tau auto and the best
    fixed tau of the default; and the raw numbers."""
    from secplan.perception.epf import analysis as A
    from secplan.perception.epf import denoise
    from secplan.perception.epf import quality as Q

    readings = reading_filters(list(A.READINGS))
    fixed = {f"tau {t}": (lambda x, t=t: denoise(x, 11, float(t))) for t in TAUS}
    filters = ({b: Q.FILTERS_1D[b] for b in BASELINES} | readings
               | {"default, tau auto": lambda x: denoise(x, 11, "auto")} | fixed)
    table = Q.run_1d(trials, seed=seed, filters=filters)
    names = list(readings)
    rows, raw = [], {}
    beats = {n: 0 for n in names}
    within = {n: 0 for n in names}
    for (signal, noise), scores in table.items():
        base = min(scores[b][0] for b in BASELINES)
        best_tau = min(fixed, key=lambda k: scores[k][0])
        thesis = None if THESIS_TABLE_2_2 is None else THESIS_TABLE_2_2.get((signal, noise))
        for n in names:
            beats[n] += scores[n][0] < base
            if thesis is not None:
                within[n] += scores[n][0] <= 1.2 * thesis and thesis <= 1.2 * scores[n][0]
        auto, best = scores["default, tau auto"][0], scores[best_tau][0]
        rows.append([signal, noise, scores["Original"][0]]
                    + [scores[b][0] for b in BASELINES]
                    + [f"**{scores[n][0]:.2f}**" if scores[n][0] == min(scores[m][0] for m in names)
                       else f"{scores[n][0]:.2f}" for n in names]
                    + ["withheld" if thesis is None else f"{thesis:.2f}",
                       auto, f"{best:.2f} ({best_tau})", f"{auto / best:.3f}"])
        raw[f"{signal} / {noise}"] = {k: v[0] for k, v in scores.items()}
    n_cells = len(table)
    rows.append(["", "**beats all 3 baselines**", "", "", "", ""]
                + [f"{beats[n]} / {n_cells}" for n in names] + ["", "", "", ""])
    rows.append(["", "**within 1.2 x of Table 2.2**", "", "", "", ""]
                + [("n/a" if THESIS_TABLE_2_2 is None else f"{within[n]} / {n_cells}")
                   for n in names] + ["", "", "", ""])
    header = (["signal", "noise", "noisy", *BASELINES]
              + [n.removeprefix("EPF ") for n in names]
              + ["Table 2.2 (thesis)", "default, tau auto", "default, best fixed tau",
                 "auto / best"])
    return Q.markdown_table(header, rows), {"rmse": raw, "beats_baselines": beats}



def noisy_photos(quick: bool):
    """``(name, image, noisy, EPF window)`` for the sample photographs (one with ``quick``),
    each corrupted by the 2-D protocol's noise from one seeded generator, in a fixed order."""
    from secplan.perception.epf import quality as Q

    images = Q.sample_images()
    names = ["astronaut"] if quick else [
        "astronaut", "chelsea", "coffee", "rocket", "immunohistochemistry"]
    rng = np.random.default_rng(0)
    for name in names:
        image = images[name]
        yield name, image, Q.corrupt_image(image, rng), Q.epf_window(image.shape)


def two_d_readings(quick: bool) -> str:
    """Markdown: the Table 2.1 protocol (one draw per photograph, sigma 5 + 4 % salt and
    pepper, subwindow size/150) for the default and the literal reading, tau auto and the
    best fixed tau: RMSE and PSNR per image."""
    from secplan.perception.epf import denoise
    from secplan.perception.epf import quality as Q
    from secplan.perception.epf.noise import estimate_noise

    rows = []
    for name, image, noisy, win in noisy_photos(quick):

        def score(tau, reading="delta-m"):
            out = denoise(noisy, win, tau, channel_axis=-1, reading=reading)
            return Q.rmse(image, out), Q.psnr(image, out)

        est = estimate_noise(noisy, win, channel_axis=-1)
        fixed = {t: score(float(t)) for t in TAUS}
        best = min(fixed, key=lambda t: fixed[t][0])
        auto = score(est.tau)
        cells = [score(10.0, "literal"), score(10.0), score(30.0, "literal"), score(30.0)]
        rows.append([name, f"{Q.rmse(image, noisy):.2f} / {Q.psnr(image, noisy):.2f}"]
                    + [f"{r:.2f} / {p:.2f}" for r, p in cells]
                    + [f"{est.sigma:.2f}", f"{est.tau:.1f}", f"{auto[0]:.2f} / {auto[1]:.2f}",
                       f"{fixed[best][0]:.2f} / {fixed[best][1]:.2f} ({best})",
                       f"{auto[0] / fixed[best][0]:.3f}"])
    return Q.markdown_table(
        ["image", "noisy", "literal, tau 10", "default, tau 10", "literal, tau 30",
         "default, tau 30", "estimated sigma", "tau auto", "default, tau auto",
         "default, best fixed tau", "auto / best (RMSE)"], rows)


def auto_generalisation(trials: int, seed: int = 7) -> str:
    """Markdown: tau auto against the best fixed tau at noise levels the rule was not set
    on (1-D, Gaussian sigma 3, 5, 20 and sigma 20 + 5 % salt and pepper)."""
    from secplan.perception.epf import denoise
    from secplan.perception.epf import quality as Q

    noises = {
        f"gaussian sigma {s:g}": (lambda x, rng, s=s: Q.add_gaussian(x, s, rng))
        for s in (3.0, 5.0, 20.0)
    } | {"both, sigma 20": lambda x, rng: Q.add_gaussian(Q.add_salt_pepper(x, 0.05, rng),
                                                         20.0, rng)}
    taus = (3, 5, 8, 10, 15, 20, 25, 30, 35, 40, 50, 60, 80)
    fixed = {t: (lambda x, t=t: denoise(x, 11, float(t))) for t in taus}
    table = Q.run_1d(trials, seed=seed, filters={"auto": lambda x: denoise(x, 11, "auto")}
                     | fixed, noises=noises)
    rows = []
    for (signal, noise), scores in table.items():
        best = min(taus, key=lambda t: scores[t][0])
        rows.append([signal, noise, scores["Original"][0], scores["auto"][0],
                     f"{scores[best][0]:.2f} ({best})",
                     f"{scores['auto'][0] / scores[best][0]:.3f}"])
    return Q.markdown_table(["signal", "noise", "noisy", "tau auto", "best fixed tau",
                             "auto / best"], rows)


def opencv_bilateral_row(x: np.ndarray) -> np.ndarray:
    """``cv2.bilateralFilter`` (d = -1, sigma_c = sigma_s = 30) on a one-row float image:
    how a user of OpenCV's 2-D filters would run the thesis's "bilateral filter" on a line."""
    import cv2

    row = np.ascontiguousarray(x, dtype=np.float32).reshape(1, -1)
    return cv2.bilateralFilter(row, -1, 30.0, 30.0).ravel().astype(np.float64)


def analysis_tables(trials: int, readings: list[str], seed: int = 5) -> list[str]:
    """Markdown: error by distance to the nearest step, and class counts, per reading."""
    from secplan.perception.epf import analysis as A
    from secplan.perception.epf import quality as Q

    blocks = []
    rng = np.random.default_rng(seed)
    for signal in ("alternating line", "sawtooth"):
        clean = Q.SIGNALS[signal]()
        for noise in ("gaussian", "s&p", "both"):
            draws = [Q.NOISES_1D[noise](clean, rng) for _ in range(trials)]
            median = [Q.FILTERS_1D["Median"](d) for d in draws]
            tm = A.error_by_edge_distance(clean, median)
            rows = []
            for name in readings:
                res = [A.epf_1d(d, 11, 30.0, A.READINGS[name]) for d in draws]
                t = A.error_by_edge_distance(clean, [r.out for r in res], res)
                for b, (lo, hi) in enumerate(t.bins):
                    rows.append(
                        [
                            name if b == 0 else "",
                            A.bin_label(lo, hi),
                            int(t.samples[b]),
                            float(t.rmse[b]),
                            float(t.mse_share[b]),
                            f"{100 * t.mse_share[b] / t.mse:.0f} %",
                            float(tm.rmse[b]),
                        ]
                        + [f"{c:.2f}" for c in t.counts[b]]
                        + [f"{100 * t.noise_weight_share[b]:.0f} %"]
                    )
                rows.append(
                    ["", "**all**", int(t.samples.sum()), t.total_rmse, t.mse, "100 %",
                     tm.total_rmse] + [""] * (len(A.CLASSES) + 1)
                )
            blocks.append(
                f"**{signal}, {noise}** ({trials} trials, pooled MSE):\n\n"
                + Q.markdown_table(
                    ["reading", "distance", "samples", "RMSE in bin", "MSE share", "of MSE",
                     "median: RMSE in bin"]
                    + [f"#{c}" for c in A.CLASSES]
                    + ["weight from noise"],
                    rows,
                )
            )
    return blocks


def settings_table(
    table: Mapping[tuple[str, str], Mapping[str, tuple[float, float]]], columns: list[str]
) -> tuple[str, dict[str, int]]:
    """Markdown RMSE table (best per row in bold) and, per EPF column, the number of rows
    in which it beats all three baselines."""
    from secplan.perception.epf import quality as Q

    wins = {c: 0 for c in columns if c.startswith("EPF")}
    rows = []
    for (signal, noise), scores in table.items():
        best = min(columns, key=lambda c: scores[c][0])
        base = min(scores[b][0] for b in BASELINES if b in scores)
        for c in wins:
            wins[c] += scores[c][0] < base
        rows.append(
            [signal, noise]
            + [f"**{scores[c][0]:.2f}**" if c == best else f"{scores[c][0]:.2f}" for c in columns]
        )
    rows.append(["", "**beats all baselines**"] + [
        f"{wins[c]} / {len(table)}" if c in wins else "" for c in columns
    ])
    return Q.markdown_table(["signal", "noise"] + columns, rows), wins


def two_d_check(quick: bool) -> str:
    """Markdown: does the 1-D edge mechanism act on the 2-D protocol (Sec. 2.3.3)?

    For each photograph (one noise draw, sigma 5 + 4 % salt and pepper), at tau 10 (thesis)
    and 30: the share of the total weight Omega that comes from 'noise' classifications
    (``update="noise"`` weights over ``update="non-edge"`` weights, both with the border
    rule), the share of pixels with any weight, and PSNR with the border rule on and off.
    The pull across an edge needs a 'noise' classification in a subwindow that passed the
    edge test; where those carry little weight, no reading of the weight can matter.
    """
    from secplan.perception.epf import quality as Q
    from secplan.perception.epf import denoise

    rows = []
    for name, image, noisy, win in noisy_photos(quick):
        for tau in (10.0, 30.0):
            out, w_all = denoise(noisy, win, tau, channel_axis=-1, return_weight=True)
            _, w_noise = denoise(noisy, win, tau, channel_axis=-1, update="noise",
                                 return_weight=True)
            off = denoise(noisy, win, tau, channel_axis=-1, protect_border=False)
            rows.append([
                name, f"{tau:g}", Q.psnr(image, noisy), Q.psnr(image, out), Q.psnr(image, off),
                f"{100 * (w_all > 0).mean():.1f} %",
                f"{100 * w_noise.sum() / max(w_all.sum(), 1e-12):.1f} %",
            ])
    return Q.markdown_table(
        ["image", "tau", "noisy PSNR", "EPF PSNR", "EPF, no border rule", "pixels with weight",
         "weight from noise"],
        rows,
    )


def main(argv: list[str] | None = None) -> int:
    """Run the analysis, the readings and the protocol readings; print and (full) report."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="10 trials, no report")
    parser.add_argument("--trials", type=int, default=None, help="trials per setting")
    args = parser.parse_args(argv)

    from secplan.perception.epf import analysis as A
    from secplan.perception.epf import quality as Q

    trials = args.trials or (10 if args.quick else TRIALS)
    small = max(5, trials // 10)  # the slow OpenCV bilateral and the analysis
    started = time.time()
    default = A.DEFAULT_READING
    literal = A.DENOISE_READINGS["literal"]
    baselines = {b: Q.FILTERS_1D[b] for b in BASELINES}

    md_main, raw = readings_table(trials)
    md_2d_readings = two_d_readings(args.quick)
    md_auto = auto_generalisation(max(5, trials // 5))

    # the default, the readings the text admits that change the edges, and the best repair
    analysed = list(dict.fromkeys(
        [default, literal, "weight centre (A.5)", "border run", "weight delta_m"]))
    blocks_analysis = analysis_tables(small * 2, analysed)

    # protocol readings: baselines, the literal and the default EPF on the same draws
    pair = reading_filters(list(dict.fromkeys([default, literal])))
    pcols = ["Original", *BASELINES, *pair]
    protocols: list[tuple[str, str]] = []

    table = Q.run_1d(small, seed=1, filters=dict(baselines) | pair
                     | {"Bilateral (cv2, one row)": opencv_bilateral_row})
    md, _ = settings_table(table, pcols[:3] + ["Bilateral (cv2, one row)"] + pcols[3:])
    protocols.append((f"OpenCV's 2-D bilateral on a one-row image ({small} trials)", md))

    s = float(np.sqrt(10.0))
    var10 = {
        "gaussian var 10": lambda x, rng: Q.add_gaussian(x, s, rng),
        "both var 10": lambda x, rng: Q.add_gaussian(Q.add_salt_pepper(x, 0.05, rng), s, rng),
    }
    table = Q.run_1d(trials, seed=2, filters=dict(baselines) | pair, noises=var10)
    md, _ = settings_table(table, pcols)
    protocols.append((f"'variance of sigma = 10' read as variance: sigma = 3.16 ({trials} trials)",
                      md))

    table = run_signal(
        "line 0/255", lambda: 255.0 * Q.alternating_line() / Q.HIGH, trials, 3,
        dict(baselines) | pair,
        {
            "gaussian": Q.NOISES_1D["gaussian"],
            "s&p 0/255": lambda x, rng: Q.add_salt_pepper(x, 0.05, rng, low=0.0, high=255.0),
            "both 0/255": lambda x, rng: Q.add_gaussian(
                Q.add_salt_pepper(x, 0.05, rng, low=0.0, high=255.0), 10.0, rng),
        },
    )
    md, _ = settings_table(table, pcols)
    protocols.append((f"alternating line at 0 / 255 (8-bit full scale; {trials} trials)", md))

    table = run_signal(
        "sin(2 pi x / 250)", lambda: np.sin(2 * np.pi * np.arange(Q.SIGNAL_LENGTH) / 250.0),
        trials, 4, dict(baselines) | pair,
        {
            "gaussian": Q.NOISES_1D["gaussian"],
            "s&p -1/1": lambda x, rng: Q.add_salt_pepper(x, 0.05, rng, low=-1.0, high=1.0),
        },
    )
    md, _ = settings_table(table, pcols)
    protocols.append((f"the sinusoid as printed, amplitude 1 ({trials} trials)", md))

    md_2d = two_d_check(args.quick)

    elapsed = time.time() - started
    print(md_main, end="\n\n")
    print(md_2d_readings, end="\n\n")
    print(md_auto, end="\n\n")
    print(md_2d, end="\n\n")
    for block in blocks_analysis:
        print(block, end="\n\n")
    for title, md in protocols:
        print(title + "\n\n" + md, end="\n\n")
    print(f"{elapsed:.0f} s")
    if args.quick:
        return 0

    from _report import command_line, machine_line, write_results, write_section

    write_results("epf_1d", {"trials": trials, "default_reading": default, **raw})

    legend = "\n".join(f"* **EPF {n}**: {r.label()}" for n, r in A.READINGS.items())
    md = [
        "## EPF on 1-D signals: error at the edges and the readings of Sec. 2.2.2 "
        "(`benchmarks/epf_1d.py`)",
        "",
        f"Command: `{command_line()}`. Machine: {machine_line()}; {elapsed:.0f} s. "
        f"Discussion: docs/epf.md, *The default reading* and *The 1-D experiments*. "
        f"Default reading of `denoise` now: **{default}** (`reading=\"delta-m\"`); the "
        f"thesis's literal Eq. 2.9 is **{literal}** (`reading=\"literal\"`). Raw numbers: "
        "docs/results/epf_1d.json.",
        "",
        "Readings (`perception/epf/analysis.py`, `READINGS`; EPF N = 11, tau = 30 in all):",
        "",
        legend,
        "",
        f"### The readings table: RMSE per setting, {trials} noise draws, the same draws for "
        "every filter",
        "",
        "Signals 0..100, 1,000 samples; Gaussian noise sigma 10, salt and pepper on 5 % at 0 / "
        "100, and both; seed 0. Best reading per row in bold. *Table 2.2 (thesis)*: the "
        "reference copy of the thesis withholds the table's values, so no cell can be compared "
        "with it (the 'within 1.2 x' row says n/a). *default, tau auto*: `denoise(x, 11, "
        "\"auto\")`; *best fixed tau*: the best of tau = 10, 15, ..., 60 for that setting "
        "(default reading).",
        "",
        md_main,
        "",
        "### 2-D beside it: the Table 2.1 protocol on the photographs",
        "",
        "One noise draw per image (sigma 5 on every channel, 4 % salt and pepper on one "
        "channel), subwindow size / 150 (10 x 10); RMSE / PSNR (dB). Speed: section `epf` "
        "(`benchmarks/epf.py`).",
        "",
        md_2d_readings,
        "",
        f"### tau auto at other noise levels (1-D, {max(5, trials // 5)} draws, seed 7)",
        "",
        md_auto,
        "",
        "### Where the error is: distance to the nearest step",
        "",
        "Per bin: samples per signal, RMSE over the bin, its share of the MSE (the shares sum to "
        "the MSE), the median filter's RMSE in the same bin, the mean number of the 11 "
        "subwindows over a sample that classed it as each class, and the share of its weight "
        "Omega that came from 'noise' classifications.",
        "",
        *[b + "\n" for b in blocks_analysis],
        "### 2-D protocol (Sec. 2.3.3): does the mechanism act at tau = 10?",
        "",
        "One noise draw per photograph (sigma 5 + 4 % salt and pepper), subwindow 10 x 10. "
        "'weight from noise': share of Omega from subwindows that classed the pixel as noise "
        "(`update=\"noise\"` weights over the default's); 'pixels with weight': pixels that any "
        "subwindow updated.",
        "",
        md_2d,
        "",
        "### Protocol readings",
        "",
        *[f"**{t}**\n\n{m}\n" for t, m in protocols],
    ]
    path = write_section("epf-1d", "\n".join(md))
    print(f"wrote the 'epf-1d' section of {path}")
    return 0


def run_signal(
    name: str,
    make: Callable[[], np.ndarray],
    trials: int,
    seed: int,
    filters: Mapping[str, Callable[[np.ndarray], np.ndarray]],
    noises: Mapping[str, Callable[[np.ndarray, np.random.Generator], np.ndarray]],
) -> dict[tuple[str, str], dict[str, tuple[float, float]]]:
    """:func:`secplan.perception.epf.quality.run_1d` for one signal that is not in ``SIGNALS``."""
    from secplan.perception.epf import quality as Q

    return Q.run_1d(trials, seed=seed, filters=filters, noises=noises, signals={name: make})


if __name__ == "__main__":
    raise SystemExit(main())
