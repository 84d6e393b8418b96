"""Pictures of perceived scenes: the clouds, and arrows for blocked and free directions (PNG).

Each object's points are drawn in its own colour. For every touching pair (A, B) a red
arrow leaves A's centre along A's largest blocked cone (the thesis's figures show "only
the largest cluster ... with a red arrow"), and a green arrow shows A's free approach
direction against its support; arrows start on top of the object. Needs matplotlib (the ``render`` extra).
"""

from __future__ import annotations

import io
import os

import numpy as np

from secplan.atomic import write_bytes


def render_scene(clouds: dict[str, np.ndarray], perception, path: str | os.PathLike[str], *,
                 title: str = "", max_points: int = 6000, arrow: float = 0.09) -> None:
    """Draw ``clouds`` and the ESEC arrows of ``perception`` into the PNG ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(7.5, 6.0), dpi=110)
    ax = fig.add_subplot(projection="3d")
    rng = np.random.default_rng(0)
    palette = [plt.get_cmap("tab20")(i) for i in range(20) if i not in (4, 5, 6, 7)]  # no red, green
    supports = set(perception.scene["supports"])
    for i, (name, pts) in enumerate(sorted(clouds.items())):
        if name in supports:
            pts = pts[np.all(np.abs(pts[:, :2] - _centre_xy(clouds, supports)) < 0.45, axis=1)]
        if len(pts) > max_points:
            pts = pts[rng.choice(len(pts), max_points, replace=False)]
        c = "0.75" if name in supports else palette[i % len(palette)]
        ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=0.3, color=c, depthshade=False)
    pos = perception.scene["positions"]
    size = perception.scene["sizes"]
    for e in perception.scene["esec"]:
        a, b = e["a"], e["b"]
        if e["relation"] != "T" or a in supports or not e["blocked"]:
            continue
        p = np.array(pos[a]) + [0.0, 0.0, size[a][2] / 2]  # start on top, where it shows
        d = np.array(e["blocked"][0]["direction"]) * arrow
        ax.quiver(*p, *d, color="red", linewidth=1.5, arrow_length_ratio=0.25)
        if b in supports:
            f = np.array(e["free"]) * arrow
            ax.quiver(*p, *f, color="green", linewidth=1.5, arrow_length_ratio=0.25)
    for name, p in pos.items():
        if name not in supports:
            ax.text(p[0], p[1], p[2] + 0.05, name, fontsize=6)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=35, azim=-70)
    _equal_axes(ax, clouds, supports)
    ax.set_title(title or "red: largest blocked cone, green: free approach direction", fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    write_bytes(path, buf.getvalue())


def _centre_xy(clouds, supports) -> np.ndarray:
    others = [p for n, p in clouds.items() if n not in supports]
    return np.vstack(others)[:, :2].mean(axis=0) if others else np.zeros(2)


def _equal_axes(ax, clouds, supports) -> None:
    pts = np.vstack([p for n, p in clouds.items() if n not in supports] or list(clouds.values()))
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 0.05) + 0.03
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(max(mid[2] - half, -0.02), mid[2] + half)
