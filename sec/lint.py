"""``secplan ontology lint``: schema validation plus semantic checks of SEC templates.

Besides :func:`secplan.sec.ontology.check_action` (roles, keyframes, hand rows, flags), each
template is *run*: in a canonical scene built from its roles (a table, every argument object
on it, touching where the first keyframe says so, a neighbour beside main when main must be in
structure 2, a hidden object where a role takes contents) the action is applied by the same
engine the planner uses, and main's structure afterwards must be one that the action's
``structure_post`` (Table 3.4) allows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from secplan.sec.engine import try_action
from secplan.sec.ontology import Action, check_action, load_ontology
from secplan.sec.state import Analysis, World, make_state, structures_of_bits

from secplan.errors import InputError


def canonical_check(action: Action) -> str | None:
    """Apply ``action`` in its canonical scene; a message when the post structure is wrong."""
    names = ["table"]
    index = {}
    for role in action.args:
        index[role] = len(names)
        names.append(f"{role}_object")
    pairs = [(0, i) for i in index.values()]
    for row in action.rows:
        if row.first == "T" and row.a in index and row.b in index:
            pairs.append((index[row.a], index[row.b]))
    main_pre = action.structure_pre.get("main", frozenset({1, 2, 3}))
    main_partner = any(index["main"] in p and 0 not in p for p in pairs)
    if 1 not in main_pre and 2 in main_pre and not main_partner:
        index["_beside"] = len(names)
        names.append("neighbour")
        pairs += [(0, index["_beside"]), (index["main"], index["_beside"])]
    inside = []
    absent = 0
    for role, b in action.roles.items():
        if b.kind == "contents" and b.of in index:
            k = len(names)
            names.append(f"{role}_inside")
            inside.append((k, index[b.of]))
            absent |= 1 << k
    state = make_state(len(names), pairs, absent, inside)
    world = World(tuple(names), tuple(names), 1)
    an = Analysis(state, world.supports)
    args = {r: index[r] for r in action.args}
    out = try_action(action, world, state, an, args)
    if out.denial is not None and out.denial.layer != "effect":
        return (f"{action.id}: not applicable in its canonical scene ({out.denial}); "
                "check the first keyframe and structure_pre")
    if out.denial is not None:
        return f"{action.id}: {out.denial.reason}"
    an2 = out.analysis
    have = an2.structures(index["main"], world.supports)
    allowed = action.structure_post
    bad = [s for s in structures_of_bits(have) if s not in allowed]
    if bad:
        return (f"{action.id}: after the last keyframe main is in structure "
                f"{', '.join(map(str, bad))}, which structure_post does not allow")
    return None


def lint_actions(actions: Sequence[Action]) -> list[dict[str, str]]:
    problems = []
    for a in actions:
        found = check_action(a)
        for msg in found:
            problems.append({"where": a.source, "action": a.id, "message": msg})
        if not found:  # the canonical run needs a structurally sound template
            msg = canonical_check(a)
            if msg:
                problems.append({"where": a.source, "action": a.id, "message": msg})
    return problems


def lint_files(files: Sequence[str], base_overlays: Sequence[str] = ()) -> dict[str, Any]:
    """Lint each file (merged onto the built-in ontology); no files: the built-in itself."""
    report: dict[str, Any] = {"files": []}
    if not files:
        onto = load_ontology(base_overlays, strict=False)
        report["files"].append({"file": "ontology/actions.yaml", "actions": len(onto),
                                "problems": lint_actions(list(onto))})
        return report
    for f in files:
        item: dict[str, Any] = {"file": f, "actions": 0, "problems": []}
        try:
            onto = load_ontology([*base_overlays, f], strict=False)
        except InputError as exc:
            item["problems"].append({"where": exc.where or f, "action": "",
                                     "message": str(exc).removeprefix(f"{exc.where}: ")})
            report["files"].append(item)
            continue
        ids = _ids(f)
        mine = [onto.actions[i] for i in ids if i in onto.actions]
        item["actions"] = len(mine)
        item["problems"] = lint_actions(mine)
        report["files"].append(item)
    return report


def _ids(path: str) -> list[str]:
    from secplan.sec import yamlio

    data = yamlio.load_file(path)
    return [e["id"] for e in data.get("actions", []) if isinstance(e, dict) and "id" in e]
