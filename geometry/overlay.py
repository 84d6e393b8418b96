"""A picture of what perception decided: segments, relations and supports, in two views (PNG).

``secplan perceive DIR --render overlay.png`` draws each object's points in its palette colour
(:class:`secplan.palette.Palette`: a colour word in the name wins, supports grey) with its name
beside it, seen from above (x, y) and from the front (x, z), and the relations perception
decided: "A on B" as an arrow from A down to B in the front view (where "on" is a vertical
matter), "A beside B" as a line between the two in the top view (where side by side shows).
The support is labelled as such. With a known scene (``--truth``, :mod:`.score`) the
relations are drawn by their outcome: right ones in dark grey, false positives red and
dashed, missed ones orange and dotted, each labelled - so a reader sees where perception
went wrong without reading the numbers.

:func:`render_overlay` returns an :class:`Overlay` that says where each object and each
relation ended up in pixels, so tests can look at the picture where a person would.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field

import numpy as np

from secplan.atomic import write_bytes
from secplan.palette import Palette, hex_colour

#: relation styles by outcome: colour, line style, label suffix
STYLES = {"tp": ("#333333", "-", ""), "unscored": ("#333333", "-", ""),
          "fp": ("#d62728", "--", " (false positive)"), "fn": ("#ff7f0e", ":", " (missed)")}
DPI = 100
SIZE = (12.0, 5.6)  # inches: two panels side by side


@dataclass
class Overlay:
    """Where things were drawn, in pixels of the PNG (column, row; row 0 at the top)."""

    width: int
    height: int
    top: dict[str, tuple[float, float]] = field(default_factory=dict)  # object centres, top view
    front: dict[str, tuple[float, float]] = field(default_factory=dict)  # object centres, front view
    boxes: dict[str, dict[str, tuple[float, float, float, float]]] = field(default_factory=dict)
    # view ("top", "front") -> object -> pixel box of its drawn points (col0, row0, col1, row1)
    labels: list[str] = field(default_factory=list)  # every text drawn beside an object
    relations: list[tuple[str, str, tuple[float, float], tuple[float, float]]] = field(
        default_factory=list)  # (relation, outcome tp|fp|fn|unscored, its line's pixel ends)


def _crop(pts: np.ndarray, centre: np.ndarray, half: float) -> np.ndarray:
    """The points of a support within ``half`` of the objects' centre in x and y."""
    keep = np.all(np.abs(pts[:, :2] - centre) < half, axis=1)
    return pts[keep] if keep.any() else pts


def _spacing(pts: np.ndarray) -> float:
    """The typical distance between neighbouring points (median nearest-neighbour distance
    of up to 2,000 of them), metres."""
    from scipy.spatial import cKDTree

    sample = pts[:: max(1, len(pts) // 2000)]
    if len(sample) < 2:
        return 0.003
    d, _ = cKDTree(pts).query(sample, k=2)
    return float(np.median(d[:, 1]))


def render_overlay(clouds: dict[str, np.ndarray], perception, path: str | os.PathLike[str], *,
                   score=None, title: str = "", max_points: int = 4000) -> Overlay:
    """Draw ``clouds`` (name -> N x 3 points, metres) and what ``perception``
    (:class:`~secplan.geometry.relations.Perception`) decided into the PNG ``path``;
    ``score`` (:class:`~secplan.geometry.score.RelationScore`) adds the missed relations and
    marks the false ones."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scene = perception.scene
    supports = set(scene["supports"])
    names = list(scene["objects"])
    palette = Palette(names, supports)
    objects = [n for n in names if n not in supports] or names
    every = np.vstack([clouds[n] for n in objects if n in clouds])
    centre = every[:, :2].mean(axis=0)
    span = float(np.max(every.max(axis=0) - every.min(axis=0)))
    half = max(span / 2 + 0.06, 0.1)
    rng = np.random.default_rng(0)
    pts_of: dict[str, np.ndarray] = {}
    for n in names:
        pts = clouds.get(n)
        if pts is None or not len(pts):
            continue
        if n in supports:
            pts = _crop(pts, centre, half)
        if len(pts) > max_points:
            pts = pts[rng.choice(len(pts), max_points, replace=False)]
        pts_of[n] = pts

    fig, (top, front) = plt.subplots(1, 2, figsize=SIZE, dpi=DPI)
    # markers as wide as the points are apart, so a segment reads as a solid region
    px_per_m = 0.4 * SIZE[0] * DPI / (2 * half)  # a panel is about 40 % of the figure wide
    side = {n: max(1.5, 1.6 * _spacing(p) * px_per_m) * 72 / DPI for n, p in pts_of.items()}
    views = ((top, (0, 1), "seen from above (x, y)", "y [m]"),
             (front, (0, 2), "seen from the front (x, z)", "z [m]"))
    out = Overlay(int(SIZE[0] * DPI), int(SIZE[1] * DPI))
    placed: dict[str, dict[str, np.ndarray]] = {"top": {}, "front": {}}
    for ax, (i, j), label, ylabel in views:
        key = "top" if j == 1 else "front"
        # supports first (underneath), then objects from the lowest up in the top view
        order = sorted(pts_of, key=lambda n: (n not in supports, float(np.median(pts_of[n][:, 2]))
                                              if key == "top" else -float(np.median(pts_of[n][:, 1]))))
        for n in order:
            p = pts_of[n]
            ax.scatter(p[:, i], p[:, j], s=side[n] ** 2, marker="s",
                       color=hex_colour(palette[n]), linewidths=0, zorder=1 if n in supports else 2)
            mid = np.median(p[:, [i, j]], axis=0) if n not in supports else None
            placed[key][n] = mid if mid is not None else np.array(
                [float(np.clip(centre[0], p[:, i].min(), p[:, i].max())), float(np.max(p[:, j]))])
        ax.set_title(label, fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_ylabel(ylabel)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(centre[0] - half, centre[0] + half)
        if key == "top":
            ax.set_ylim(centre[1] - half, centre[1] + half)
        else:
            lo = min(float(every[:, 2].min()), 0.0) - 0.03
            ax.set_ylim(lo, max(float(every[:, 2].max()) + 0.06, lo + 0.25 * half))
        ax.grid(True, alpha=0.25, zorder=0)

    def name_labels(ax, key: str, i: int, j: int) -> None:
        taken: list[tuple[float, float]] = []
        gap = 0.085 * half  # a label's height, in metres at this scale
        for n, p in sorted(pts_of.items(), key=lambda kv: -float(np.median(kv[1][:, j]))):
            if n in supports:
                x = centre[0] - half * 0.95
                y = float(np.max(p[:, j])) if key == "front" else centre[1] - half * 0.92
                text = f"{n} (support)"
                ax.text(x, y, text, fontsize=8, color="#555555", va="bottom", zorder=5)
            else:
                x, y = float(p[:, i].max()) + 0.008, float(np.median(p[:, j]))
                while any(abs(x - tx) < 0.25 * half and abs(y - ty) < gap for tx, ty in taken):
                    y -= gap / 3  # below the label in the way: stacked names stay readable
                taken.append((x, y))
                text = n
                ax.text(x, y, text, fontsize=8, va="center", zorder=5,
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": hex_colour(palette[n]),
                              "alpha": 0.85})
            out.labels.append(text)

    name_labels(top, "top", 0, 1)
    name_labels(front, "front", 0, 2)

    rels = [(r, "unscored" if score is None else score.status(r)) for r in scene["relations"]]
    if score is not None:
        rels += [(r, "fn") for r in score.overall.false_negatives]
    from matplotlib import patheffects

    halo = [patheffects.withStroke(linewidth=4, foreground="white")]  # readable on any colour
    drawn: list[tuple[str, str, object, np.ndarray, np.ndarray]] = []
    for rel, outcome in rels:
        a, kind, b = rel.split()
        colour, style, suffix = STYLES[outcome]
        key, ax = ("front", front) if kind == "on" else ("top", top)
        pa, pb = placed[key].get(a), placed[key].get(b)
        if pa is None or pb is None:
            continue
        if kind == "on" and b in supports:
            pb = np.array([pa[0], placed["front"][b][1]])  # straight down to the support's top
        if kind == "on":
            ax.annotate("", xy=pb, xytext=pa, zorder=4,
                        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 2.0, "ls": style,
                                    "shrinkA": 2, "shrinkB": 2, "path_effects": halo})
        else:
            ax.plot([pa[0], pb[0]], [pa[1], pb[1]], color=colour, lw=2.0, ls=style, zorder=4,
                    path_effects=halo)
        mid = (pa + pb) / 2
        ax.text(mid[0] + 0.004, mid[1] + 0.004, kind + suffix, fontsize=7, color=colour, zorder=6,
                path_effects=halo)
        drawn.append((rel, outcome, ax, pa, pb))

    heading = title or "perceived segments, relations and supports"
    if score is not None:
        s = score.overall.score
        heading += (f"  |  against {os.path.basename(score.source)}: precision {s.precision:.2f}, "
                    f"recall {s.recall:.2f}, F1 {s.f1:.2f}")
    fig.suptitle(heading, fontsize=10)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], marker="s", ls="", color=hex_colour(palette[n]), label=n)
               for n in names if n in pts_of]
    styles = [("tp", "relation (right)" if score is not None else "relation"),
              *((("fp", "false positive"), ("fn", "missed")) if score is not None else ())]
    handles += [Line2D([], [], color=STYLES[k][0], ls=STYLES[k][1], label=t) for k, t in styles]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 8), fontsize=8,
               frameon=False)
    fig.subplots_adjust(left=0.06, right=0.98, top=0.9, bottom=0.2, wspace=0.2)

    fig.canvas.draw()
    height = out.height

    def to_px(ax, xy) -> tuple[float, float]:
        x, y = ax.transData.transform(xy)
        return float(x), float(height - y)

    for key, ax, (i, j) in (("top", top, (0, 1)), ("front", front, (0, 2))):
        out.boxes[key] = {}
        for n, p in pts_of.items():
            (c0, r1), (c1, r0) = (to_px(ax, (p[:, i].min(), p[:, j].min())),
                                  to_px(ax, (p[:, i].max(), p[:, j].max())))
            out.boxes[key][n] = (c0, r0, c1, r1)
    for n, p in placed["top"].items():
        out.top[n] = to_px(top, p)
    for n, p in placed["front"].items():
        out.front[n] = to_px(front, p)
    for rel, outcome, ax, pa, pb in drawn:
        out.relations.append((rel, outcome, to_px(ax, pa), to_px(ax, pb)))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    plt.close(fig)
    write_bytes(path, buf.getvalue())
    return out
