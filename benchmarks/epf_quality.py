"""Denoising quality of the EPF with the thesis's protocols (Sec. 2.3.3, 2.3.4, Table 2.7).

* 1-D (Sec. 2.3.4): alternating line, sawtooth, sinusoid of 1000 samples; Gaussian noise
  sigma 10, salt and pepper on 5 %, or both; 1000 trials each; EPF N = 11, tau = 30 beside
  Gaussian, bilateral and median filters with the thesis's parameters.
* 2-D (Sec. 2.3.3): scikit-image's colour photographs with Gaussian noise sigma 5 per
  channel plus salt and pepper on one channel of 4 % of the pixels; EPF subwindow = size /
  150 (at least 10 x 10), tau 10, beside OpenCV's EPF, Gaussian, bilateral, median and
  non-local means.
* Table 2.7: Gaussian noise sigma 10, 30, 50, 100.

Prints the tables, renders the pictures (Figs. 2.10-2.15 analogues) to docs/img/epf/ and
writes the ``epf-quality`` section of docs/benchmarks.md.

    .venv/bin/python benchmarks/epf_quality.py            # full run (several minutes)
    .venv/bin/python benchmarks/epf_quality.py --quick    # 20 trials, 2 images, no report
"""

from __future__ import annotations

import argparse
import io
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
IMG = ROOT / "docs" / "img" / "epf"

TAUS_2D = [5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0]
TAUS_SIGMA = [10.0, 20.0, 30.0, 50.0, 80.0, 120.0, 200.0]
THESIS_TABLE_2_1 = {  # Berkeley data set: (RMSE, PSNR)
    "Original": (17.95, 23.31),
    "EPF": (7.06, 31.05),
    "Bilateral": (10.41, 27.75),
    "Gaussian": (14.59, 25.08),
    "Median": (14.04, 25.63),
    "NLM": (11.40, 26.86),
}
THESIS_TABLE_2_7 = {
    10: ("33.5-34.8", 30.7),
    30: ("27.8-29.2", 23.0),
    50: ("25.1-26.8", 19.9),
    100: ("21.6-23.6", 15.5),
}


def save_png(fig, name: str) -> Path:
    """Render a matplotlib figure to docs/img/epf/NAME atomically."""
    from secplan.atomic import write_bytes

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    path = IMG / name
    write_bytes(path, buffer.getvalue())
    return path


# ------------------------------------------------------------------------------ pictures


def figure_parameters(plt) -> list[Path]:
    """Figs. 2.10 and 2.11: one line with an edge at 25 and an outlier at 10."""
    from secplan.perception.epf import denoise

    rng = np.random.default_rng(7)
    clean = np.where(np.arange(50) < 25, 5.0, 17.0)
    noisy = clean + rng.normal(0.0, 1.0, clean.size)
    noisy[10] += 8.0
    paths = []
    for name, title, runs in [
        (
            "fig2_10_window.png",
            "subwindow size N (tau = 10)",
            [(f"N = {n}", {"window": n, "tau": 10.0}) for n in (3, 9, 29)],
        ),
        (
            "fig2_11_tau.png",
            "threshold tau (N = 9)",
            [(f"tau = {t:g}", {"window": 9, "tau": t}) for t in (10.0, 15.0, 30.0)],
        ),
    ]:
        fig, axes = plt.subplots(1, 3, figsize=(13, 3.2), sharey=True)
        for ax, (label, kw) in zip(axes, runs):
            ax.plot(noisy, "o-", ms=3, lw=0.8, color="0.5", label="data")
            ax.plot(denoise(noisy, kw["window"], kw["tau"]), "-", lw=2, color="C0", label="EPF")
            ax.set_title(label)
            ax.set_xlabel("sample")
        axes[0].legend()
        fig.suptitle(f"Effect of the {title}: edge at 25, outlier at 10")
        paths.append(save_png(fig, name))
        plt.close(fig)
    return paths


def figure_signals(plt) -> list[Path]:
    """Figs. 2.13-2.15: each 1-D signal under the three noises, the first 400 samples."""
    from secplan.perception.epf import quality as Q

    rng = np.random.default_rng(11)
    paths = []
    for signal_name, make in Q.SIGNALS.items():
        clean = make()
        fig, axes = plt.subplots(3, 1, figsize=(12, 8.5), sharex=True)
        for ax, (noise_name, corrupt) in zip(axes, Q.NOISES_1D.items()):
            noisy = corrupt(clean, rng)
            span = slice(0, 400)
            ax.plot(noisy[span], ".", ms=2.5, color="0.6", label="noisy")
            ax.plot(clean[span], "-", lw=1, color="k", label="original")
            for i, (fname, apply) in enumerate(Q.FILTERS_1D.items()):
                ax.plot(
                    apply(noisy)[span],
                    "-",
                    lw=2 if fname == "EPF" else 1,
                    color=f"C{i}",
                    label=fname,
                )
            ax.set_title(noise_name)
        axes[0].legend(ncol=6, fontsize=8)
        axes[-1].set_xlabel("sample")
        fig.suptitle(f"{signal_name}: EPF (N = 11, tau = 30) and classic filters")
        slug = signal_name.replace(" ", "_")
        paths.append(save_png(fig, f"fig2_13_15_{slug}.png"))
        plt.close(fig)
    return paths


def figure_images(plt, image: np.ndarray) -> list[Path]:
    """Fig. 2.12: noisy, bilateral, NLM, EPF (and OpenCV's EPF) on a crop; weights; and
    where our EPF and OpenCV's differ."""
    from secplan.perception.epf import quality as Q
    from secplan.perception.epf import denoise

    rng = np.random.default_rng(5)
    noisy = Q.corrupt_image(image, rng)
    window = Q.epf_window(image.shape)
    results = {
        "original": image,
        "noisy (sigma 5 + 4 % s&p)": noisy,
        "bilateral": Q.FILTERS_2D["Bilateral"](noisy),
        "NLM": Q.FILTERS_2D["NLM"](noisy),
        "median 3": Q.FILTERS_2D["Median"](noisy),
        "EPF tau 10 (thesis)": denoise(noisy, window, 10.0, channel_axis=-1),
        "EPF tau 30": denoise(noisy, window, 30.0, channel_axis=-1),
        "OpenCV EPF tau 10": Q.FILTERS_2D["OpenCV EPF"](noisy),
    }
    crop = (slice(30, 230), slice(150, 350))
    fig, axes = plt.subplots(2, 4, figsize=(14, 7.4))
    for ax, (name, im) in zip(axes.ravel(), results.items()):
        ax.imshow(im[crop])
        score = "" if name == "original" else f"\nPSNR {Q.psnr(image, im):.2f} dB"
        ax.set_title(name + score, fontsize=9)
        ax.axis("off")
    paths = [save_png(fig, "fig2_12_compare.png")]
    plt.close(fig)

    _, weight10 = denoise(noisy, window, 10.0, channel_axis=-1, return_weight=True)
    _, weight30 = denoise(noisy, window, 30.0, channel_axis=-1, return_weight=True)
    ours = denoise(noisy, window, 10.0, channel_axis=-1, protect_border=False)
    diff = np.abs(ours.astype(int) - results["OpenCV EPF tau 10"].astype(int)).max(axis=2)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    panels = [
        ("log(1 + EPF weight), tau 10: black = left alone", np.log1p(weight10), None),
        ("log(1 + EPF weight), tau 30", np.log1p(weight30), None),
        (f"|ours - OpenCV| (tau 10, no border rule), clipped at 20; max {diff.max()}", diff, 20),
    ]
    for ax, (title, im, vmax) in zip(axes, panels):
        shown = ax.imshow(im, cmap="magma", vmin=0, vmax=vmax)
        ax.set_title(title, fontsize=9)
        ax.axis("off")
        fig.colorbar(shown, ax=ax, fraction=0.046)
    paths.append(save_png(fig, "weights_and_opencv_difference.png"))
    plt.close(fig)
    return paths


# ----------------------------------------------------------------------------- the runs


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="20 trials, 2 images, no report")
    args = parser.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from rich.console import Console
    from secplan.perception.epf import quality as Q
    from secplan.perception.epf import denoise
    from secplan.progress import counter

    console = Console()
    trials = 20 if args.quick else 1000
    images = Q.sample_images()
    names = ["astronaut", "chelsea", "coffee", "rocket", "immunohistochemistry"]
    if args.quick:
        names = names[:2]
    images = {n: images[n] for n in names}
    repeats = 1 if args.quick else 2
    started = time.time()

    with counter("1-D protocol", 15 * trials) as advance:
        table_1d = Q.run_1d(trials, seed=0, progress=advance)
        # the same with salt at 255 (8-bit full scale) instead of the signal's maximum
        full_scale = {
            "s&p 0/255": lambda x, rng: Q.add_salt_pepper(x, 0.05, rng, low=0.0, high=255.0),
            "both 0/255": lambda x, rng: Q.add_gaussian(
                Q.add_salt_pepper(x, 0.05, rng, low=0.0, high=255.0), 10.0, rng
            ),
        }
        table_1d_255 = Q.run_1d(trials, seed=1, noises=full_scale, progress=advance)

    filters_2d = dict(Q.FILTERS_2D)
    filters_2d["EPF tau 30"] = lambda im: denoise(
        im, Q.epf_window(im.shape), 30.0, channel_axis=-1
    )
    with counter("2-D protocol", len(images) * repeats) as advance:
        table_2d = Q.run_2d(
            images,
            Q.corrupt_image,
            filters_2d,
            repeats=repeats,
            seed=0,
            progress=advance,
        )

    with counter("tau sweep", len(images)) as advance:
        sweep = {tau: [] for tau in TAUS_2D}
        rng = np.random.default_rng(3)
        for im in images.values():
            noisy = Q.corrupt_image(im, rng)
            for tau in TAUS_2D:
                out = denoise(noisy, Q.epf_window(im.shape), tau, channel_axis=-1)
                sweep[tau].append(Q.psnr(im, out))
            advance()

    with counter("Gaussian sigma (Table 2.7)", 4) as advance:
        table_sigma = {}
        tuned_tau = {}
        pick = images["astronaut"]
        for sigma in (10.0, 30.0, 50.0, 100.0):

            def corrupt(im, rng, s=sigma):
                return Q.corrupt_image(im, rng, sigma=s, salt_pepper=0.0)

            noisy = corrupt(pick, np.random.default_rng(99))
            best = max(
                TAUS_SIGMA,
                key=lambda t: Q.psnr(
                    pick, denoise(noisy, Q.epf_window(pick.shape), t, channel_axis=-1)
                ),
            )
            tuned_tau[sigma] = best
            filters = {k: v for k, v in Q.FILTERS_2D.items() if k != "OpenCV EPF"}
            filters["EPF tau tuned"] = lambda im, t=best: denoise(
                im, Q.epf_window(im.shape), t, channel_axis=-1
            )
            table_sigma[sigma] = Q.run_2d(images, corrupt, filters, repeats=1, seed=int(sigma))
            advance()

    elapsed = time.time() - started
    pictures = []
    if not args.quick:
        pictures += figure_parameters(plt)
        pictures += figure_signals(plt)
        pictures += figure_images(plt, Q.sample_images()["astronaut"])

    # ---------------------------------------------------------------------- tables
    f1 = ["Original"] + list(Q.FILTERS_1D)
    rows_1d = []
    for (signal, noise), scores in list(table_1d.items()) + list(table_1d_255.items()):
        best = max(f1[1:], key=lambda f: scores[f][1])
        rows_1d.append(
            [signal, noise]
            + [
                f"**{scores[f][0]:.2f} / {scores[f][1]:.2f}**"
                if f == best
                else f"{scores[f][0]:.2f} / {scores[f][1]:.2f}"
                for f in f1
            ]
        )
    md_1d = Q.markdown_table(["signal", "noise"] + [f"{f} RMSE / PSNR" for f in f1], rows_1d)

    order_2d = [
        "Original",
        "EPF",
        "EPF tau 30",
        "OpenCV EPF",
        "Bilateral",
        "Gaussian",
        "Median",
        "NLM",
    ]
    rows_2d = []
    for f in order_2d:
        thesis = THESIS_TABLE_2_1.get(f)
        rows_2d.append(
            [
                {"EPF": "EPF (tau 10, thesis)", "OpenCV EPF": "OpenCV EPF (tau 10)"}.get(f, f),
                table_2d[f][0],
                table_2d[f][1],
                f"{thesis[0]:.2f} / {thesis[1]:.2f}" if thesis else "-",
            ]
        )
    md_2d = Q.markdown_table(
        ["filter", "RMSE", "PSNR [dB]", "thesis Berkeley RMSE / PSNR"], rows_2d
    )
    md_sweep = Q.markdown_table(
        ["tau"] + [f"{t:g}" for t in TAUS_2D],
        [["EPF PSNR [dB]"] + [float(np.mean(sweep[t])) for t in TAUS_2D]],
    )
    sigma_filters = ["Original", "EPF", "EPF tau tuned", "Bilateral", "Gaussian", "Median", "NLM"]
    rows_sigma = []
    for sigma, scores in table_sigma.items():
        recent, thesis_epf = THESIS_TABLE_2_7[int(sigma)]
        rows_sigma.append(
            [f"{sigma:g}"]
            + [scores[f][1] for f in sigma_filters]
            + [f"{tuned_tau[sigma]:g}", thesis_epf, recent]
        )
    md_sigma = Q.markdown_table(
        [
            "sigma",
            "noisy",
            "EPF tau 10",
            "EPF tau tuned",
            "Bilateral",
            "Gaussian",
            "Median",
            "NLM",
            "tuned tau",
            "thesis EPF",
            "thesis: recent methods",
        ],
        rows_sigma,
    )

    for block in (md_1d, md_2d, md_sweep, md_sigma):
        print(block, end="\n\n")
    console.print(f"{elapsed:.0f} s; pictures: {', '.join(p.name for p in pictures)}")
    if args.quick:
        return 0

    from _report import machine_line, write_section

    rel = lambda p: p.relative_to(ROOT / "docs").as_posix()
    md = [
        "## EPF denoising quality (`benchmarks/epf_quality.py`)",
        "",
        f"Machine: {machine_line()}; {elapsed:.0f} s. Protocols and choices: docs/epf.md.",
        "",
        f"### 1-D signals (Sec. 2.3.4): mean RMSE / PSNR [dB] over {trials} trials",
        "",
        (
            "EPF N = 11, tau = 30; Gaussian 7 taps, sigma 3; bilateral sigma_c = sigma_s = 30; "
            "median 9 taps. Signals span 0..100; Gaussian noise sigma 10; salt and pepper on 5 % "
            "of the samples set to the signal's minimum or maximum (0 / 100), and in the last "
            "rows to 0 / 255. Best filter in bold (by PSNR). The thesis's own Table 2.2 values "
            "are not available to compare with."
        ),
        "",
        md_1d,
        "",
        (
            f"### Colour images (Sec. 2.3.3): {len(images)} scikit-image photographs "
            f"({', '.join(images)}), {repeats} noise draws each"
        ),
        "",
        (
            "Gaussian sigma 5 per channel plus salt and pepper on one channel of 4 % of the "
            "pixels. EPF subwindow 10 x 10 (size / 150, at least 10), tau 10 as in the thesis; "
            "'EPF tau 30' is the best tau of the sweep below. The thesis's numbers are on the "
            "Berkeley images and are not reproduced here (see docs/epf.md)."
        ),
        "",
        md_2d,
        "",
        "EPF PSNR against tau on the same images (one noise draw each):",
        "",
        md_sweep,
        "",
        "### Gaussian noise only (Table 2.7), PSNR [dB]",
        "",
        (
            "Same images, one draw. 'EPF tau tuned': the best tau from "
            f"{', '.join(f'{t:g}' for t in TAUS_SIGMA)} on one noisy astronaut, then used on all "
            "images. The classic filters keep the Sec. 2.3.3 parameters. The thesis columns are "
            "Berkeley numbers from Table 2.7, for orientation only."
        ),
        "",
        md_sigma,
        "",
        "Pictures: " + ", ".join(f"[{p.name}]({rel(p)})" for p in pictures),
    ]
    path = write_section("epf-quality", "\n".join(md))
    console.print(f"wrote the 'epf-quality' section of {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
