"""Benchmark of the geometric reasoning and the relations on synthetic scenes with ground truth.

Run:  .venv/bin/python benchmarks/geometry.py [--scenes N] [--quick]
      .venv/bin/python benchmarks/geometry.py --relations 200 227   (relations only, other seeds)
      .venv/bin/python benchmarks/geometry.py --speed   (the speed table only, nothing written)

Writes the ``geometry`` section of docs/benchmarks.md and pictures under docs/img/geometry/.
For each setting of noise (scale of the Xtion-like model; 1 = Xtion) and point density
(camera resolution scale; 1 = 640 x 480) it renders random scenes, runs the reasoning on
every ordered pair of objects within the 0.1 m radius that both show up in the clouds, and
scores it against the exact geometry (strict / relaxed as in the thesis, docs/geometry.md),
then runs ``perceive`` on the scene and scores its relations (precision, recall, F1). The
thesis's own direction source (A's normals) and the plain displacement are compared with
the default (hybrid) on the same pairs at Xtion noise. Timings are medians of repeated runs.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _report import machine_line, write_results, write_section
from rich.console import Console
from secplan.geometry.ground_truth import relation_strings, scene_truth
from secplan.geometry.metrics import SetScore, score_pair, score_sets
from secplan.geometry.pointcloud_io import voxel_downsample
from secplan.geometry.reasoning import METHODS, blocked_directions, prepare_cloud
from secplan.geometry.relations import DEFAULT_VOXEL, perceive
from secplan.geometry.synthetic import camera_ring, make_scene, observe
from secplan.progress import counter

IMG = ROOT / "docs" / "img" / "geometry"
MIN_POINTS = 30


def evaluate(seed: int, noise: float, density: float, views: int, methods, stats, cats) -> None:
    """Score one scene; add to ``stats[method]`` and the per-template counters ``cats``."""
    scene = make_scene(seed, n_groups=5)
    cams = [c.scaled(density) for c in camera_ring(views, seed=seed)]
    clouds = {k: v for k, v in observe(scene, cams, noise=noise, seed=seed).items() if len(v) >= MIN_POINTS}
    prepared = {k: prepare_cloud(voxel_downsample(v, DEFAULT_VOXEL)) for k, v in clouds.items()}
    truth = scene_truth(scene)
    for (a, b), t in truth.items():
        if a not in prepared or b not in prepared:
            stats["_"]["unseen"] += 1
            continue
        template = scene.groups[a] if scene.groups[a] != "table" else scene.groups[b]
        for m in methods:
            r = blocked_directions(prepared[a], prepared[b], method=m)
            st = stats[m]
            if not r.within_radius:
                st["outside"] += 1
                continue
            sc = score_pair(r, t)
            kind = "touching" if t.touching else "near"
            for key in ("all", kind):
                st[f"{key}:n"] += 1
                st[f"{key}:strict"] += sc.strict
                st[f"{key}:relaxed"] += sc.relaxed
                st[f"{key}:share"] += sc.free_share
            if m == "hybrid":
                cats[template]["n"] += 1
                cats[template]["strict"] += sc.strict
                cats[template]["relaxed"] += sc.relaxed
    p = perceive(clouds)
    true = {r for r in relation_strings(truth) if r.split()[0] in clouds and r.split()[2] in clouds}
    stats["_rel"][0] = stats["_rel"][0] + score_sets(p.scene["relations"], true)


def pct(c: Counter, key: str, what: str) -> str:
    n = c[f"{key}:n"]
    return f"{100.0 * c[f'{key}:{what}'] / n:.1f}%" if n else "-"


def _clock():
    return time.perf_counter(), time.process_time()


def _since(start) -> tuple[float, float]:
    w, c = _clock()
    return w - start[0], c - start[1]


def time_pair(repeats: int = 30) -> tuple[float, float, float, float]:
    """Median ms per pair of 5,000-point clouds, raw and prepared: (wall, cpu) each."""
    rng = np.random.default_rng(0)

    def box(x0, h):
        n = 2500
        front = np.c_[x0 + 0.1 * rng.random(n), np.zeros(n), h * rng.random(n)]
        top = np.c_[x0 + 0.1 * rng.random(n), 0.1 * rng.random(n), np.full(n, h)]
        pts = np.vstack([front, top])
        return pts + rng.normal(0, 0.0019, pts.shape)

    a, b = box(0.0, 0.08), box(0.1, 0.06)
    raw, prep = [], []
    for _ in range(repeats):
        t = _clock()
        blocked_directions(a, b)
        raw.append(_since(t))
        ca, cb = prepare_cloud(a), prepare_cloud(b)
        t = _clock()
        blocked_directions(ca, cb)
        prep.append(_since(t))
    r, p = 1e3 * np.median(raw, axis=0), 1e3 * np.median(prep, axis=0)
    return float(r[0]), float(r[1]), float(p[0]), float(p[1])


def measure_speed() -> dict:
    """The speed table's timings (and the load average before them), the same for the full
    run and ``--speed``."""
    import os

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    raw_w, raw_c, prep_w, prep_c = time_pair()
    n_obj, scene_w, scene_c, _ = time_scene()
    return {"load": load, "raw": (raw_w, raw_c), "prepared": (prep_w, prep_c),
            "objects": n_obj, "scene": (scene_w, scene_c)}


def speed_lines(sp: dict) -> list[str]:
    """The speed table (with its targets) of :func:`measure_speed`'s timings."""
    import os

    (raw_w, raw_c), (prep_w, prep_c), (scene_w, scene_c) = sp["raw"], sp["prepared"], sp["scene"]
    return ["Speed (median; wall clock and the process's CPU time, which is what one free core "
            f"would take; load average {sp['load']:.1f} on {os.cpu_count()} cores while measuring):\n",
            "| task | wall | CPU | target |",
            "|---|---|---|---|",
            f"| one pair, 5,000 + 5,000 points, from raw arrays (validation, KD-trees, noise) "
            f"| {raw_w:.1f} ms | {raw_c:.1f} ms | <= 20 ms |",
            f"| one pair, 5,000 + 5,000 points, prepared clouds | {prep_w:.1f} ms | {prep_c:.1f} ms | <= 20 ms |",
            f"| {sp['objects']} objects + table, clouds to scene dict | {scene_w:.3f} s | {scene_c:.3f} s | < 0.5 s |\n"]


def speed_report() -> int:
    """``--speed``: the speed table alone, printed; a quick way to compare commits or
    machines without the accuracy runs (minutes)."""
    print(f"geometry speed on {machine_line()}\n")
    print("\n".join(speed_lines(measure_speed())))
    return 0


def time_scene(repeats: int = 5) -> tuple[int, float, float, dict]:
    """Objects in the timing scene and median seconds for clouds -> scene dict."""
    scene = make_scene(11, groups=["tower", "plate", "beside", "near", "knife_on_board"])
    clouds = observe(scene, camera_ring(1), seed=11)
    n = len([k for k in clouds if k != "table"])
    times = []
    for _ in range(repeats):
        t = _clock()
        p = perceive(clouds)
        times.append(_since(t))
    w, c = np.median(times, axis=0)
    return n, float(w), float(c), {"clouds": clouds, "perception": p}


def pictures(console: Console) -> list[str]:
    """Render a few scenes with their arrows; return the markdown image lines."""
    try:
        from secplan.geometry.render import render_scene
    except ImportError:  # pragma: no cover
        return []
    lines = []
    for seed, groups, title in [
        (3, ["plate", "beside", "tower"], "apple on plate, box beside ball, tower"),
        (7, ["holder", "knife_on_board", "near"], "knife in a holder, knife on a board, two near objects"),
    ]:
        scene = make_scene(seed, groups=groups)
        clouds = observe(scene, camera_ring(1, seed=seed), seed=seed)
        p = perceive(clouds)
        name = f"scene_{seed}.png"
        render_scene(clouds, p, IMG / name, title=title)
        lines.append(f"![{title}](img/geometry/{name})")
        console.print(f"wrote docs/img/geometry/{name}")
    return lines


def relation_report(first: int, last: int, *, noise: float = 1.0, views: int = 1) -> int:
    """Print relation precision / recall / F1 over seeds ``first..last`` and every miss.

    For developing the relation rules on scenes other than the benchmark's (seeds 100 and
    up); writes nothing.
    """
    total = SetScore(0, 0, 0)
    for seed in range(first, last + 1):
        scene = make_scene(seed, n_groups=5)
        clouds = {k: v for k, v in observe(scene, camera_ring(views, seed=seed), noise=noise, seed=seed).items()
                  if len(v) >= MIN_POINTS}
        truth = scene_truth(scene)
        true = {r for r in relation_strings(truth) if r.split()[0] in clouds and r.split()[2] in clouds}
        got = set(perceive(clouds).scene["relations"])
        total = total + score_sets(got, true)
        for r in sorted(true - got):
            print(f"seed {seed}: missed {r!r}")
        for r in sorted(got - true):
            print(f"seed {seed}: extra  {r!r}")
    print(f"seeds {first}-{last}, noise {noise:g}, {views} view(s): relation P {total.precision:.3f} "
          f"R {total.recall:.3f} F1 {total.f1:.3f} (tp {total.tp}, fp {total.fp}, fn {total.fn})")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, default=6, help="scenes per setting (default 6)")
    ap.add_argument("--quick", action="store_true", help="two scenes per setting, no pictures")
    ap.add_argument("--relations", type=int, nargs=2, metavar=("FIRST", "LAST"),
                    help="only score the relations on seeds FIRST..LAST and list the misses")
    ap.add_argument("--speed", action="store_true",
                    help="only the speed table (pair and scene timings); nothing written")
    args = ap.parse_args(argv)
    if args.relations:
        return relation_report(*args.relations)
    if args.speed:
        return speed_report()
    n_scenes = 2 if args.quick else args.scenes
    console = Console(stderr=True)
    settings = [  # (noise, density, views, methods)
        (0.0, 1.0, 1, ("hybrid",)),
        (0.5, 1.0, 1, ("hybrid",)),
        (1.0, 1.0, 1, METHODS),
        (2.0, 1.0, 1, ("hybrid",)),
        (1.0, 0.5, 1, ("hybrid",)),
        (1.0, 0.25, 1, ("hybrid",)),
        (1.0, 1.0, 2, ("hybrid",)),
    ]
    rows = []
    cats_xtion = None
    peers = None
    with counter("scenes", len(settings) * n_scenes) as advance:
        for noise, density, views, methods in settings:
            stats = defaultdict(Counter)
            stats["_rel"] = [SetScore(0, 0, 0)]
            cats = defaultdict(Counter)
            for seed in range(n_scenes):
                evaluate(100 + seed, noise, density, views, methods, stats, cats)
                advance()
            h = stats["hybrid"]
            rel = stats["_rel"][0]
            rows.append((noise, density, views, h, rel))
            if len(methods) > 1:
                peers, cats_xtion = stats, cats

    sp = measure_speed()
    img_lines = [] if args.quick else pictures(console)

    md = [f"## geometry\n\n`benchmarks/geometry.py --scenes {n_scenes}` on {machine_line()}.\n"]
    md.append("Scenes of 5 random templates each on a table, seen by a 640 x 480 depth camera from "
              "1 m; noise 1 = Xtion-like (sigma 1.9 mm at 1 m), density = resolution scale. "
              "Pairs: ordered object pairs within 0.1 m that both appear in the clouds. "
              "strict / relaxed: the thesis's protocol (docs/geometry.md). Relations: "
              "precision / recall / F1 of the scene file's relation strings.\n")
    md.append("| noise | density | views | pairs | strict | relaxed | strict (touching) | relaxed (touching) "
              "| free space kept | relation P | R | F1 |")
    md.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for noise, density, views, h, rel in rows:
        share = h["all:share"] / h["all:n"] if h["all:n"] else 0.0
        md.append(f"| {noise:g} | {density:g} | {views} | {h['all:n']} | {pct(h, 'all', 'strict')} | "
                  f"{pct(h, 'all', 'relaxed')} | {pct(h, 'touching', 'strict')} | {pct(h, 'touching', 'relaxed')} | "
                  f"{100 * share:.0f}% | {rel.precision:.3f} | {rel.recall:.3f} | {rel.f1:.3f} |")
    if peers is not None:
        md.append("\nDirection sources on the same pairs (noise 1, density 1, one view); "
                  "`normals` is the thesis's algorithm as published:\n")
        md.append("| method | strict | relaxed | strict (touching) | relaxed (touching) | strict (near) | relaxed (near) |")
        md.append("|---|---|---|---|---|---|---|")
        for m in METHODS:
            c = peers[m]
            md.append(f"| {m} | {pct(c, 'all', 'strict')} | {pct(c, 'all', 'relaxed')} | "
                      f"{pct(c, 'touching', 'strict')} | {pct(c, 'touching', 'relaxed')} | "
                      f"{pct(c, 'near', 'strict')} | {pct(c, 'near', 'relaxed')} |")
        base = peers["normals"]
        hyb = peers["hybrid"]
        if base["all:strict"]:
            md.append(f"\nhybrid / thesis normals, strict success: "
                      f"{hyb['all:strict'] / base['all:strict']:.2f}x; relaxed: "
                      f"{hyb['all:relaxed'] / max(base['all:relaxed'], 1):.2f}x.\n")
    if cats_xtion:
        md.append("By template (hybrid, noise 1, density 1, one view):\n")
        md.append("| template | pairs | strict | relaxed |")
        md.append("|---|---|---|---|")
        for t, c in sorted(cats_xtion.items()):
            md.append(f"| {t} | {c['n']} | {100 * c['strict'] / c['n']:.1f}% | {100 * c['relaxed'] / c['n']:.1f}% |")
    md.append("")
    md.extend(speed_lines(sp))
    md.extend(img_lines)
    text = "\n".join(md) + "\n"
    print(text)
    if not args.quick:
        write_section("geometry", text)
        write_results("geometry", {
            "scenes_per_setting": n_scenes, "load_average": sp["load"],
            "settings": [{"noise": noise, "density": density, "views": views,
                          "pairs": h["all:n"], "strict": h["all:strict"], "relaxed": h["all:relaxed"],
                          "relation_precision": rel.precision, "relation_recall": rel.recall,
                          "relation_f1": rel.f1} for noise, density, views, h, rel in rows],
            "pair_ms": {"raw_wall": sp["raw"][0], "raw_cpu": sp["raw"][1],
                        "prepared_wall": sp["prepared"][0], "prepared_cpu": sp["prepared"][1]},
            "scene_s": {"objects": sp["objects"], "wall": sp["scene"][0], "cpu": sp["scene"][1]},
        })
        console.print("wrote the geometry section of docs/benchmarks.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
