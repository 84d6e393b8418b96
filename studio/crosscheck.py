"""The cross-check view: the native plan beside a PDDL planner's, each checked in the other's
semantics, and the exported domain and problem with the lines that matter highlighted.

Everything is the pddl plugin's (``secplan[pddl]``): :func:`secplan.pddl.crosscheck.check_case`
plans natively and with the PDDL planner, runs the planner's plan through the native
simulator (:func:`secplan.pddl.validate.simulate_plan`: valid, or the step where it fails and
why) and checks that the native plan is a plan of the PDDL problem (Fast Downward on the
problem restricted to exactly its steps); :mod:`secplan.pddl.compile` writes the files. The
studio only lays them out. Without the plugin the view says which extra to install; the core
never imports it.
"""

from __future__ import annotations

import re
from html import escape

PLANNER = "fast-downward-opt"


def _steps_table(title: str, steps: list[str], failed_at: int | None, reason: str,
                 verdict: str) -> str:
    rows = []
    for k, s in enumerate(steps, 1):
        if failed_at is None:
            mark = "ok"
        elif k < failed_at:
            mark = "ok"
        elif k == failed_at:
            mark = f"fails: {reason}"
        else:
            mark = "not reached"
        rows.append(f"<tr><td>{k}</td><td><code>{escape(s)}</code></td>"
                    f"<td class='check'>{escape(mark)}</td></tr>")
    return (f"<div class='xplan'><h4>{escape(title)}</h4><p class='xverdict'>{escape(verdict)}</p>"
            f"<table><tr><th>#</th><th>step</th><th>check</th></tr>{''.join(rows)}</table></div>")


def _highlighted(text: str, actions: set[str], section: str) -> str:
    """``text`` as lines, highlighting the ``(:action`` blocks named in ``actions`` and the
    ``section`` block (``(:goal``) - what a reader compares with the plans."""
    out = []
    inside = False
    depth = 0
    for line in text.splitlines():
        m = re.match(r"\s*\(:action\s+(\S+)", line)
        if m or line.strip().startswith(section):
            inside = bool(m and m.group(1) in actions) or line.strip().startswith(section)
            depth = 0
        if inside:
            depth += line.count("(") - line.count(")")
        cls = " class='hl'" if inside else ""
        out.append(f"<span{cls}>{escape(line)}</span>")
        if inside and depth <= 0:
            inside = False
    return "<pre class='pddl'>" + "\n".join(out) + "</pre>"


def crosscheck_html(scene_data: dict, name: str, goal: str, overlays: list[str],
                    timeout: float = 60.0) -> str:
    """The cross-check of one scene (its YAML data) as an HTML fragment."""
    try:
        from secplan.pddl.compile import compile_problem, domain_pddl, problem_pddl
        from secplan.pddl.crosscheck import Case, check_case, goal_text
        from secplan.pddl.validate import simulate_plan
    except ImportError as exc:
        return ("<p class='error'>the cross-check needs the 'pddl' extra (missing "
                f"{escape(exc.name or str(exc))}): pip install 'secplan[pddl]'</p>")
    from secplan.sec.ontology import load_ontology
    from secplan.sec.scene import scene_from_dict

    goal = goal_text(goal)
    result = check_case(Case(name, scene_data, goal), [PLANNER], overlays=overlays,
                        timeout=timeout)
    onto = load_ontology(overlays)
    scene = scene_from_dict(scene_data, source=name)
    prob = compile_problem(scene, goal, onto, None)
    parts = [f"<p id='xcheck-verdict'>verdict: <b>{escape(result.verdict)}</b>"
             + (" - " + escape("; ".join(result.problems)) if result.problems else "") + "</p>",
             "<div class='xplans'>"]
    native = result.native
    on_pddl = {"valid": "a plan of the PDDL problem (Fast Downward on exactly these steps)",
               "invalid": "NOT a plan of the PDDL problem", "undecided": "undecided (time limit)",
               "skipped": "not checked"}.get(result.native_on_pddl, result.native_on_pddl)
    parts.append(_steps_table(f"native ({native['status']}, {native['length']} steps)",
                              native["plan"], None, "", "in PDDL semantics: " + on_pddl))
    actions: set[str] = set()
    for pname, info in result.planners.items():
        steps = info.get("plan") or []
        actions |= {s.split()[0] for s in steps}
        failed, reason = None, ""
        verdict = info.get("native_check") or info.get("status", "")
        if info.get("status") == "solved":
            v = simulate_plan(scene, goal, onto, [tuple(s.split()) for s in steps])
            failed, reason = v.step, v.reason
            verdict = "in native semantics: " + v.message()
        parts.append(_steps_table(f"{pname} ({info.get('status')}, {info.get('length')} steps)",
                                  steps, failed, reason, verdict))
    parts.append("</div><h4>domain</h4>"
                 + _highlighted(domain_pddl(prob.domain), actions, "(:goal")
                 + "<h4>problem</h4>" + _highlighted(problem_pddl(prob), set(), "(:goal"))
    return "".join(parts)
