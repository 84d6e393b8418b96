"""The cactus plot as inline SVG: problems decided (y) against time (x, log scale), one line
per solver, time-outs marked at the time limit.

Hand-written SVG, not matplotlib: the page must open offline and stay small, a 10,000-problem
run must draw in well under a second, and tests read the drawing back as XML. Each solver's
line is a ``<polyline class="cactus" data-solver=...>`` with one step per decided problem; its
time-outs are one ``<g class="timeouts">`` marker at the limit's x, never a point of the line.
Colours come from :class:`secplan.palette.Palette` like every other picture.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from secplan.palette import Palette, hex_colour, line_colour

WIDTH, HEIGHT = 720, 420
LEFT, RIGHT, TOP, BOTTOM = 64, 100, 24, 48


@dataclass(frozen=True)
class Axes:
    """The plot's coordinate map: seconds (log) and problem counts to SVG pixels."""

    t_min: float
    t_max: float
    n_max: int

    def x(self, seconds: float) -> float:
        lo, hi = math.log10(self.t_min), math.log10(self.t_max)
        t = min(max(seconds, self.t_min), self.t_max)
        return LEFT + (math.log10(t) - lo) / (hi - lo) * (WIDTH - LEFT - RIGHT)

    def y(self, count: float) -> float:
        return HEIGHT - BOTTOM - count / max(self.n_max, 1) * (HEIGHT - TOP - BOTTOM)


def axes_for(times: Mapping[str, Sequence[float]], limit: float, n: int) -> Axes:
    """Axes that hold every decided time and the limit (with room for its marker)."""
    every = [t for ts in times.values() for t in ts if t > 0]
    lo = min(every) if every else limit / 1000
    lo = 10 ** math.floor(math.log10(max(min(lo, limit / 10), 1e-4)))
    hi = max([limit, *every]) * 1.6
    return Axes(lo, hi, max(n, 1))


def nice_step(n: int) -> int:
    """A tick step of 1, 2 or 5 times a power of ten giving at most ten ticks up to ``n``.

    >>> nice_step(7), nice_step(40), nice_step(10000)
    (1, 5, 1000)
    """
    k = 1
    while True:
        for m in (1, 2, 5):
            if n / (m * k) <= 10:
                return m * k
        k *= 10


def _fmt(v: float) -> str:
    return f"{v:.1f}"


def step_points(ax: Axes, ts: Sequence[float]) -> list[str]:
    """The vertices of a cactus line through sorted times ``ts``: up one problem at each time.

    Steps that fall on the same pixel column (a tenth of a pixel) are one vertical segment:
    a 10,000-problem line then has a vertex pair per column, not per problem, and looks the
    same. The line still ends at ``len(ts)`` problems."""
    if not ts:
        return []
    pts = [f"{_fmt(ax.x(ts[0]))},{_fmt(ax.y(0))}"]
    j, n = 0, len(ts)
    while j < n:
        x = _fmt(ax.x(ts[j]))
        k = j
        while k + 1 < n and _fmt(ax.x(ts[k + 1])) == x:
            k += 1
        if j:
            pts.append(f"{x},{_fmt(ax.y(j))}")
        pts.append(f"{x},{_fmt(ax.y(k + 1))}")
        j = k + 1
    return pts


def _spread(ys: dict[str, float], gap: float) -> dict[str, float]:
    """Move label heights apart so that no two are closer than ``gap`` (pixels), keeping
    their order: two solvers with about the same coverage get readable time-out labels."""
    out: dict[str, float] = {}
    last = None
    for name, y in sorted(ys.items(), key=lambda kv: kv[1]):
        y = y if last is None else max(y, last + gap)
        out[name] = last = y
    return out


def cactus_svg(times: Mapping[str, Sequence[float]], timeouts: Mapping[str, int], limit: float,
               n: int, *, title: str = "problems decided within time t") -> str:
    """The cactus plot of ``times`` (per solver, its sorted decision times), ``timeouts``
    (per solver, how many ran out of time) under time limit ``limit`` over ``n`` problems."""
    ax = axes_for(times, limit, n)
    pal = Palette(list(times))
    esc = html.escape
    out = [f'<svg class="cactus-plot" width="{WIDTH}" height="{HEIGHT}" '
           f'viewBox="0 0 {WIDTH} {HEIGHT}" role="img" font-family="sans-serif" font-size="11">',
           f"<title>{esc(title)}</title>",
           f'<rect x="0" y="0" width="{WIDTH}" height="{HEIGHT}" fill="white"/>']
    x0, x1, y0, y1 = LEFT, WIDTH - RIGHT, HEIGHT - BOTTOM, TOP
    # decades on x, a few counts on y
    k = math.ceil(math.log10(ax.t_min))
    while 10 ** k <= ax.t_max:
        x = ax.x(10 ** k)
        out.append(f'<line x1="{_fmt(x)}" y1="{y0}" x2="{_fmt(x)}" y2="{y1}" stroke="#e4e4e4"/>')
        out.append(f'<text x="{_fmt(x)}" y="{y0 + 16}" text-anchor="middle">{10.0 ** k:g}</text>')
        k += 1
    step = nice_step(n)
    c = 0
    while c <= n:
        y = ax.y(c)
        out.append(f'<line x1="{x0}" y1="{_fmt(y)}" x2="{x1}" y2="{_fmt(y)}" stroke="#f0f0f0"/>')
        out.append(f'<text x="{x0 - 6}" y="{_fmt(y + 4)}" text-anchor="end">{c}</text>')
        c += step
    out.append(f'<line x1="{x0}" y1="{y0}" x2="{x1}" y2="{y0}" stroke="black"/>')
    out.append(f'<line x1="{x0}" y1="{y0}" x2="{x0}" y2="{y1}" stroke="black"/>')
    out.append(f'<text x="{(x0 + x1) / 2}" y="{HEIGHT - 10}" text-anchor="middle">'
               "time t [s, log scale]</text>")
    out.append(f'<text transform="translate(16 {(y0 + y1) / 2}) rotate(-90)" '
               'text-anchor="middle">problems decided</text>')
    xl = ax.x(limit)
    out.append(f'<line class="limit" data-seconds="{limit:g}" x1="{_fmt(xl)}" y1="{y0}" '
               f'x2="{_fmt(xl)}" y2="{y1}" stroke="#555" stroke-dasharray="4 3"/>')
    out.append(f'<text x="{_fmt(xl)}" y="{y1 - 6}" text-anchor="middle" fill="#555">'
               f"time limit {limit:g} s</text>")
    label_y = _spread({s: ax.y(len(ts)) - 6 for s, ts in times.items() if timeouts.get(s)}, 13)
    out.append(f'<rect x="{x0 + 6}" y="{y1 + 4}" width="190" height="{18 * len(times) + 6}" '
               'fill="white" fill-opacity="0.85" stroke="#ddd"/>')
    for i, (solver, ts) in enumerate(times.items()):
        colour = hex_colour(line_colour(pal[solver]))
        pts = step_points(ax, ts)
        if pts:
            out.append(f'<polyline class="cactus" data-solver="{esc(solver)}" '
                       f'data-decided="{len(ts)}" fill="none" stroke="{colour}" stroke-width="1.8" '
                       f'points="{" ".join(pts)}"/>')
        k_out = timeouts.get(solver, 0)
        if k_out:
            y = ax.y(len(ts))
            out.append(f'<g class="timeouts" data-solver="{esc(solver)}" data-count="{k_out}" '
                       f'data-seconds="{limit:g}">'
                       f'<path d="M{_fmt(xl - 5)},{_fmt(y - 5)} L{_fmt(xl + 5)},{_fmt(y + 5)} '
                       f'M{_fmt(xl - 5)},{_fmt(y + 5)} L{_fmt(xl + 5)},{_fmt(y - 5)}" '
                       f'stroke="{colour}" stroke-width="2.2"/>'
                       f'<text x="{_fmt(xl + 8)}" y="{_fmt(label_y[solver])}" fill="{colour}">'
                       f"{k_out} time-out{'s' if k_out != 1 else ''}</text></g>")
        ly = y1 + 16 + 18 * i  # top left: the lines rise to the right, that corner is free
        lx = x0 + 12
        out.append(f'<g class="legend" data-solver="{esc(solver)}">'
                   f'<line x1="{lx}" y1="{ly}" x2="{lx + 20}" y2="{ly}" stroke="{colour}" '
                   f'stroke-width="2.5"/><text x="{lx + 25}" y="{ly + 4}">{esc(solver)} '
                   f"({len(ts)})</text></g>")
    out.append("</svg>")
    return "\n".join(out)
