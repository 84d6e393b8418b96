"""Render a plan as a storyboard of scene graphs (SVG or PNG, needs matplotlib).

One panel per keyframe of the plan: the start scene and the scene after each action. The
drawing is made to be followed by eye across panels:

* **A fixed layout.** Every object is drawn at its level (supports at the bottom) above the
  object it rests on. An object that did not move keeps its place from the panel before; one
  whose resting place changed is drawn above its new support and outlined thick in orange
  (``moved``), so the eye finds what the step did.
* **Relation changes highlighted.** Touching relations are lines: unchanged grey, made by
  the step thick red, broken by the step dashed grey.
* **Colours and a legend.** Objects are filled with their :mod:`secplan.palette` colour (the
  same as in recordings and perception overlays); the legend explains lines, outlines and
  the support marker.
"""

from __future__ import annotations

import io
from pathlib import Path

from secplan.palette import Palette, hex_colour, ink
from secplan.sec.state import Analysis, State, World, bits

#: horizontal room one object takes in the layout
SPACING = 1.0


def _parent(an: Analysis, i: int) -> int | None:
    """The object ``i`` is drawn above: the lowest-numbered one it rests on (None for a
    support or an object that rests on nothing)."""
    below = an.rests_on(i)
    return (below & -below).bit_length() - 1 if below else None


def _free_x(x: float, taken: list[float]) -> float:
    """``x`` or the nearest position (right first) at least :data:`SPACING` from every taken one."""
    def free(c: float) -> bool:
        return all(abs(c - t) >= SPACING - 1e-9 for t in taken)

    for k in range(0, 4 * len(taken) + 2):
        for c in (x + k * SPACING / 2, x - k * SPACING / 2):
            if free(c):
                return c
    return max(taken) + SPACING


def layouts(world: World, states: list[State]) -> tuple[list[dict[int, tuple[float, float]]],
                                                         list[set[int]]]:
    """Positions per panel, and per panel the objects that moved since the panel before.

    Panel 0 is a forest: supports side by side, each object above the object it rests on.
    Panel k keeps an object's x where its level and parent are unchanged, else puts it above
    its new parent (the nearest free place at that level).
    """
    out: list[dict[int, tuple[float, float]]] = []
    moved: list[set[int]] = []
    prev: dict[int, tuple[float, float]] = {}
    prev_key: dict[int, tuple[int, int | None]] = {}
    for k, state in enumerate(states):
        an = Analysis(state, world.supports)
        present = [i for i in bits(an.present)]
        key = {i: (an.level[i], _parent(an, i)) for i in present}
        # supports first, then by level, so a parent is decided before its children
        order = sorted(present, key=lambda i: (an.level[i] if an.level[i] >= 0 else 99, i))
        stable: set[int] = set()  # same level, same parent, and the parent stayed put too
        for i in order:
            p = key[i][1]
            if i in prev and prev_key.get(i) == key[i] and (p is None or p in stable):
                stable.add(i)
        pos: dict[int, tuple[float, float]] = {}
        rows: dict[float, list[float]] = {}
        for i in order:  # what stayed put keeps its place ...
            if i in stable:
                pos[i] = prev[i]
                rows.setdefault(prev[i][1], []).append(prev[i][0])
        changed: set[int] = set()
        for i in order:  # ... and what moved goes above its new parent, at the nearest free x
            if i in stable:
                continue
            y = float(an.level[i]) if an.level[i] >= 0 else -1.0
            p = key[i][1]
            if p is not None and p in pos:
                x = pos[p][0]
            elif world.is_support(i):
                x = float(len([s for s in pos if world.is_support(s)])) * 3 * SPACING
            else:
                x = max([q[0] for q in pos.values()] + [-SPACING]) + SPACING
            x = _free_x(x, rows.get(y, []))
            if k > 0:
                changed.add(i)
            rows.setdefault(y, []).append(x)
            pos[i] = (x, y)
        out.append(pos)
        moved.append(changed)
        prev, prev_key = pos, key
    return out, moved


def _touching(state: State) -> set[tuple[int, int]]:
    return {(i, j) for i in range(len(state.adj)) for j in bits(state.adj[i]) if i < j}


def render_plan(scene, result, path: str) -> Path:
    """Draw ``result`` (a solved :class:`~secplan.sec.planner.PlanResult`) to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    from secplan.atomic import write_bytes

    world = scene.world
    frames = [(scene.state, "start", None)]
    for k, step in enumerate(result.plan, 1):
        frames.append((step.after, f"{k}. {step.label()}", step.before))
    positions, moved = layouts(world, [f[0] for f in frames])
    names_all = sorted({n for state, _t, _b in frames for n in world.all_names(state)})
    palette = Palette(names_all, supports=[world.names[i] for i in bits(world.supports)])
    xs = [x for pos in positions for x, _y in pos.values()] or [0.0]
    ys = [y for pos in positions for _x, y in pos.values()] or [0.0]
    x0, x1 = min(xs) - 0.8, max(xs) + 0.8
    y0, y1 = min(ys) - 0.7, max(ys) + 0.8
    width = max(2.6, 0.75 * (x1 - x0))
    fig, axes = plt.subplots(1, len(frames), figsize=(width * len(frames), 3.6), squeeze=False)
    for ax, (state, title, before), pos, mv in zip(axes[0], frames, positions, moved):
        names = world.all_names(state)
        now = _touching(state)
        was = _touching(before) if before is not None else now
        for i, j in sorted(now | was):
            if i not in pos or j not in pos:
                continue
            (xa, ya), (xb, yb) = pos[i], pos[j]
            if (i, j) in now and (i, j) not in was:
                ax.plot([xa, xb], [ya, yb], color="crimson", lw=3, zorder=1)
            elif (i, j) in now:
                ax.plot([xa, xb], [ya, yb], color="0.35", lw=1.2, zorder=1)
            else:
                ax.plot([xa, xb], [ya, yb], color="0.55", lw=1.4, ls="--", zorder=1)
        for i, (x, y) in pos.items():
            colour = palette[names[i]]
            support = world.is_support(i)
            ax.scatter([x], [y], s=1100, marker="s" if support else "o", color=hex_colour(colour),
                       edgecolors="darkorange" if i in mv else "0.2",
                       linewidths=3.5 if i in mv else 1.0, zorder=2)
            ax.text(x, y, names[i].replace("_", "\n"), ha="center", va="center", fontsize=6.5,
                    color=hex_colour(ink(colour)), zorder=3)
        ax.set_title(title, fontsize=8)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.axis("off")
    handles = [Line2D([], [], color="0.35", lw=1.2, label="touching"),
               Line2D([], [], color="crimson", lw=3, label="made by the step"),
               Line2D([], [], color="0.55", lw=1.4, ls="--", label="broken by the step"),
               Line2D([], [], marker="o", ls="", markersize=10, markerfacecolor="white",
                      markeredgecolor="darkorange", markeredgewidth=2.5, label="moved by the step"),
               Line2D([], [], marker="s", ls="", markersize=10, markerfacecolor="0.75",
                      markeredgecolor="0.2", label="support")]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=7, frameon=False)
    fig.suptitle(f"{scene.name}: {result.goal}", fontsize=10)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    buf = io.BytesIO()
    fmt = "svg" if path.lower().endswith(".svg") else "png"
    fig.savefig(buf, format=fmt, dpi=110)
    plt.close(fig)
    write_bytes(path, buf.getvalue())
    return Path(path)
