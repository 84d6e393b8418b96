"""HTML fragments of the scene pane: SEM matrix, SEM graph, affordance table, storyboard.

Server-rendered (htmx swaps them into the page), so every view is an endpoint a test can
call. Nothing here decides semantics: the matrix is :func:`secplan.sec.sem.sem_matrix`, the
verdicts and their reasons are :func:`secplan.sec.affordance.affordance` (which runs
:func:`secplan.sec.engine.try_action`), the positions are :func:`secplan.sec.render.layouts`
(the storyboard's fixed layout: an object that did not move keeps its place) and the colours
:class:`secplan.palette.Palette` (the same colour for an object in every picture secplan
draws). The drawing conventions are those of ``secplan plan --render``: touching pairs are
grey lines, a pair the step made is thick red, one it broke dashed, a moved object has an
orange outline, supports are squares.
"""

from __future__ import annotations

from html import escape

from secplan.palette import Palette, hex_colour, ink
from secplan.sec.render import layouts
from secplan.sec.state import State, World, bits

#: SVG units per layout unit
UNIT = 70.0
MARK = {"allowed": "X", "denied": "-", "needs_knowledge": "n"}


def _e(value: object) -> str:
    return escape(str(value), quote=True)


def sem_table(scene) -> str:
    """The SEM in the thesis's notation (Eq. 3.1): ids on the diagonal, T/N/A elsewhere."""
    from secplan.sec.sem import sem_matrix

    names = scene.names
    m = sem_matrix(scene.graph())
    head = "".join(f"<th title='{_e(n)}'>{i}</th>" for i, n in enumerate(names))
    rows = []
    for i, row in enumerate(m):
        cells = "".join(f"<td class='rel-{_e(c)}'>{_e(c)}</td>" for c in row)
        rows.append(f"<tr><th class='name'>{i} {_e(names[i])}</th>{cells}</tr>")
    rel = scene.relations()
    facts = [f"{a} on {b}" for a, b in rel["on"]] + [f"{a} beside {b}" for a, b in rel["beside"]]
    return (f"<table class='sem' id='sem-matrix'><tr><th></th>{head}</tr>{''.join(rows)}</table>"
            f"<p class='facts'>{_e('; '.join(facts) or 'no derived relations')}</p>")


def _touching(state: State) -> set[tuple[int, int]]:
    return {(i, j) for i in range(len(state.adj)) for j in bits(state.adj[i]) if i < j}


def _panel(world: World, state: State, before: State | None, pos: dict, moved: set,
           palette: Palette, box: tuple[float, float, float, float], title: str,
           index: int) -> str:
    """One keyframe as SVG (see the module docstring for what lines and outlines mean)."""
    x0, y0, x1, y1 = box
    w, h = (x1 - x0) * UNIT, (y1 - y0) * UNIT

    def at(p: tuple[float, float]) -> tuple[float, float]:
        return (p[0] - x0) * UNIT, (y1 - p[1]) * UNIT

    names = world.all_names(state)
    now = _touching(state)
    was = _touching(before) if before is not None else now
    parts = [f"<svg class='panel' data-step='{index}' viewBox='0 0 {w:.0f} {h + 24:.0f}' "
             f"width='{w:.0f}' height='{h + 24:.0f}' role='img' aria-label='{_e(title)}'>",
             f"<text x='4' y='14' class='title'>{_e(title)}</text><g transform='translate(0,20)'>"]
    for i, j in sorted(now | was):
        if i not in pos or j not in pos:
            continue
        (xa, ya), (xb, yb) = at(pos[i]), at(pos[j])
        cls = "made" if (i, j) in now and (i, j) not in was else (
            "touch" if (i, j) in now else "broken")
        parts.append(f"<line class='{cls}' x1='{xa:.1f}' y1='{ya:.1f}' x2='{xb:.1f}' "
                     f"y2='{yb:.1f}'><title>{_e(names[i])}-{_e(names[j])}</title></line>")
    for i, p in pos.items():
        x, y = at(p)
        colour = palette[names[i]]
        fill, text = hex_colour(colour), hex_colour(ink(colour))
        cls = "obj moved" if i in moved else "obj"
        shape = (f"<rect x='{x - 24:.1f}' y='{y - 18:.1f}' width='48' height='36' fill='{fill}'/>"
                 if world.is_support(i) else
                 f"<circle cx='{x:.1f}' cy='{y:.1f}' r='22' fill='{fill}'/>")
        label = "".join(f"<tspan x='{x:.1f}' dy='{0 if k == 0 else 9}'>{_e(part)}</tspan>"
                        for k, part in enumerate(names[i].split("_")))
        parts.append(f"<g class='{cls}' data-name='{_e(names[i])}'>{shape}"
                     f"<text x='{x:.1f}' y='{y - 2:.1f}' fill='{text}'>{label}</text></g>")
    parts.append("</g></svg>")
    return "".join(parts)


def storyboard(scene, steps: list | None = None, *, element_id: str = "storyboard") -> str:
    """Panels for the start and after each step (``steps``: :class:`~secplan.sec.planner.Step`
    s). With no steps it is one panel: the SEM as a graph."""
    steps = steps or []
    world = scene.world
    frames: list[tuple[State, str, State | None]] = [(scene.state, "start", None)]
    for k, step in enumerate(steps, 1):
        frames.append((step.after, f"{k}. {step.label()}", step.before))
    positions, moved = layouts(world, [f[0] for f in frames])
    names_all = sorted({n for state, _t, _b in frames for n in world.all_names(state)})
    palette = Palette(names_all, supports=[world.names[i] for i in bits(world.supports)])
    xs = [x for pos in positions for x, _y in pos.values()] or [0.0]
    ys = [y for pos in positions for _x, y in pos.values()] or [0.0]
    box = (min(xs) - 0.6, min(ys) - 0.5, max(xs) + 0.6, max(ys) + 0.5)
    panels = [_panel(world, st, before, pos, mv, palette, box, title, k)
              for k, ((st, title, before), pos, mv) in enumerate(zip(frames, positions, moved))]
    return (f"<div class='storyboard' id='{_e(element_id)}' data-steps='{len(panels)}'>"
            + "".join(panels) + "</div>")


def plan_view(scene, result) -> str:
    """A plan result: status line, numbered steps with the relations they changed, and the
    animated storyboard (the page's script steps through the panels)."""
    if not result.solved:
        why = f" ({result.limit})" if result.limit else ""
        return (f"<p class='plan-status' id='plan-status'>no plan: {_e(result.status)}{why} "
                f"after {result.expanded} expanded</p>")
    items = []
    for k, s in enumerate(result.plan, 1):
        changed = ", ".join(f"{c['objects']} {c['from']}->{c['to']}" for c in s.changed)
        items.append(f"<li data-step='{k}'><code>{_e(s.label())}</code> "
                     f"<span class='changed'>{_e(changed)}</span></li>")
    opt = "optimal" if result.optimal else "not proven optimal"
    head = (f"<p class='plan-status' id='plan-status'>plan of {len(result.plan)} step(s), "
            f"{result.changed_relations()} changed relations ({opt}, {result.rank}); "
            f"{result.expanded} expanded, {result.seconds * 1000:.1f} ms</p>")
    controls = ("<p><button type='button' class='play' onclick='studioPlay(this)'>play</button> "
                "<button type='button' onclick='studioStep(this, -1)'>&lt;</button> "
                "<button type='button' onclick='studioStep(this, 1)'>&gt;</button></p>")
    return (head + f"<ol class='plan' id='plan-steps'>{''.join(items)}</ol>" + controls
            + storyboard(scene, result.plan))


def affordance_table(scene, ontology, knowledge=None) -> str:
    """Actions x movable objects: X allowed, - denied, n needs knowledge (Table 3.8); a
    denied cell's reason (the layer and the failing precondition row) is its tooltip and is
    listed under the table for the selected object."""
    from secplan.sec.affordance import affordance
    from secplan.errors import InputError

    world, state = scene.world, scene.state
    names = scene.names
    mains = [n for i, n in enumerate(names)
             if not world.is_support(i) and not state.absent >> i & 1]
    per: dict[str, dict[str, object]] = {}
    for m in mains:
        try:
            per[m] = {v.action.id: v for v in affordance(scene, ontology, m, knowledge=knowledge)}
        except InputError as exc:  # an object that cannot be main: say so in its column
            per[m] = {"_error": str(exc)}
    head = "".join(f"<th>{_e(m)}</th>" for m in mains)
    rows = []
    for action in ontology:
        cells = []
        for m in mains:
            v = per[m].get(action.id)
            if v is None:
                cells.append("<td class='aff-error'>?</td>")
                continue
            tip = ("; ".join(v.primitives) if v.verdict == "allowed"
                   else f"[{v.layer}] " + "; ".join(v.reasons))
            cells.append(f"<td class='aff-{v.verdict}' data-main='{_e(m)}' "
                         f"data-action='{_e(action.id)}' title='{_e(tip)}'>{MARK[v.verdict]}</td>")
        rows.append(f"<tr><th class='name'>{action.number} {_e(action.id)}</th>{''.join(cells)}</tr>")
    reasons = []
    for m in mains:
        lines = []
        for action in ontology:
            v = per[m].get(action.id)
            if v is None or v.verdict == "allowed":
                continue
            lines.append(f"<li><b>{_e(action.id)}</b> {_e(v.verdict)} [{_e(v.layer)}] "
                         f"{_e('; '.join(v.reasons))}</li>")
        allowed = sum(1 for v in per[m].values() if getattr(v, "verdict", "") == "allowed")
        reasons.append(f"<details class='why' data-main='{_e(m)}'><summary>{_e(m)}: {allowed} "
                       f"allowed - why the others are not</summary><ul>{''.join(lines)}</ul>"
                       "</details>")
    return (f"<table class='affordance' id='affordance'><tr><th>action \\ main</th>{head}</tr>"
            f"{''.join(rows)}</table>{''.join(reasons)}")


def problems_list(problems: list) -> str:
    """The lint messages as a list (the same text ``secplan ontology lint`` prints)."""
    if not problems:
        return "<p class='ok' id='problems'>no problems</p>"
    items = "".join(f"<li data-line='{p.line}'>{_e(p.where)}: {_e(p.message)}</li>"
                    for p in problems)
    return f"<ul class='problems' id='problems'>{items}</ul>"

