"""Render a plan as a storyboard of scene graphs (SVG or PNG, needs matplotlib).

One panel per keyframe of the plan: the start scene and the scene after each action. Every
object keeps its column in all panels and is drawn at its level (supports at the bottom);
touching relations are lines, those the step just made red, those it just broke dashed grey.
"""

from __future__ import annotations

import io
from pathlib import Path

from secplan.sec.state import Analysis, State, World, bits


def _layout(world: World, state: State, columns: dict[int, float]) -> dict[int, tuple[float, float]]:
    """Objects keep their column in every panel (``columns``); the row is the level."""
    an = Analysis(state, world.supports)
    return {i: (columns.get(i, 0.0), float(an.level[i])) for i in bits(an.present)}


def _columns(world: World, states: list[State]) -> dict[int, float]:
    """One fixed x position per object over the whole plan: supports in the middle, the other
    objects side by side in id order."""
    n = max(len(s.adj) for s in states)
    movers = [i for i in range(n) if not world.is_support(i)]
    width = 5.0
    step = width / max(1, len(movers) - 1) if len(movers) > 1 else 0.0
    cols = {i: -width / 2 + k * step if len(movers) > 1 else 0.0 for k, i in enumerate(movers)}
    for i in range(n):
        if world.is_support(i):
            cols[i] = 0.0
    return cols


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
    columns = _columns(world, [f[0] for f in frames])
    for ax, (state, title, before) in zip(axes[0], frames):
        names = world.all_names(state)
        pos = _layout(world, state, columns)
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
        ax.set_xlim(-3.2, 3.2)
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
