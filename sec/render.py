"""Render a plan as a storyboard of scene graphs (SVG or PNG, needs matplotlib).

One panel per keyframe of the plan: the start scene and the scene after each action. Objects
are drawn by level (supports at the bottom), touching relations as lines; relations that the
step just made are red, relations it just broke are dashed grey.
"""

from __future__ import annotations

import io
from pathlib import Path

from secplan.sec.state import Analysis, State, World, bits


def _layout(world: World, state: State) -> dict[int, tuple[float, float]]:
    an = Analysis(state, world.supports)
    by_level: dict[int, list[int]] = {}
    for i in bits(an.present):
        by_level.setdefault(an.level[i], []).append(i)
    pos = {}
    for lv, objs in by_level.items():
        for k, i in enumerate(sorted(objs)):
            pos[i] = (k - (len(objs) - 1) / 2, float(lv))
    return pos


def render_plan(scene, result, path: str) -> Path:
    """Draw ``result`` (a solved :class:`~secplan.sec.planner.PlanResult`) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from secplan.atomic import write_bytes

    world = scene.world
    frames = [(scene.state, "start", None)]
    for step in result.plan:
        frames.append((step.after, step.label(), step.before))
    fig, axes = plt.subplots(1, len(frames), figsize=(3.2 * len(frames), 3.4), squeeze=False)
    for ax, (state, title, before) in zip(axes[0], frames):
        names = world.all_names(state)
        pos = _layout(world, state)
        for i in range(len(state.adj)):
            for j in bits(state.adj[i] >> (i + 1)):
                j += i + 1
                new = before is not None and not (i < len(before.adj) and j < len(before.adj)
                                                  and before.adj[i] >> j & 1)
                (x0, y0), (x1, y1) = pos[i], pos[j]
                ax.plot([x0, x1], [y0, y1], color="crimson" if new else "0.3",
                        lw=2.5 if new else 1.2, zorder=1)
        if before is not None:
            for i in range(len(before.adj)):
                for j in bits(before.adj[i] >> (i + 1)):
                    j += i + 1
                    if not (state.adj[i] >> j & 1) and i in pos and j in pos:
                        (x0, y0), (x1, y1) = pos[i], pos[j]
                        ax.plot([x0, x1], [y0, y1], color="0.6", lw=1.2, ls="--", zorder=1)
        for i, (x, y) in pos.items():
            support = world.is_support(i)
            ax.scatter([x], [y], s=900, marker="s" if support else "o",
                       color="0.85" if support else "#9ecae1", edgecolors="0.2", zorder=2)
            ax.text(x, y, names[i].replace("_", "\n"), ha="center", va="center", fontsize=7,
                    zorder=3)
        ax.set_title(title, fontsize=8)
        ax.set_xlim(-3, 3)
        ax.set_ylim(-0.8, max([y for _, y in pos.values()] + [2]) + 0.8)
        ax.axis("off")
    fig.suptitle(f"{scene.name}: {result.goal}", fontsize=10)
    fig.tight_layout()
    buf = io.BytesIO()
    fmt = "svg" if path.lower().endswith(".svg") else "png"
    fig.savefig(buf, format=fmt, dpi=110)
    plt.close(fig)
    write_bytes(path, buf.getvalue())
    return Path(path)
