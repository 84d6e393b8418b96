"""``secplan ontology lint``: schema validation plus semantic checks of SEC templates.

Besides :func:`secplan.sec.ontology.check_action` (roles, keyframes, hand rows, flags), each
template is *run*: in its canonical scene (:func:`secplan.sec.canonical.canonical_scene`)
the action is applied by the same engine the planner uses, and main's structure afterwards must be one that the action's
``structure_post`` (Table 3.4) allows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from secplan.sec.canonical import canonical_scene
from secplan.sec.engine import try_action
from secplan.sec import yamlio
from secplan.sec.ontology import (
    ACTION_FIELDS,
    REQUIRED_FIELDS,
    Action,
    Ontology,
    _parse_action,
    check_action,
    check_action_at,
    load_ontology,
    merge_entry,
    name_clashes,
    new_action_message,
    schema_problems_at,
)
from secplan.sec.state import Analysis, structures_of_bits

from secplan.errors import InputError


def canonical_check(action: Action) -> str | None:
    """Apply ``action`` in its canonical scene; a message when the post structure is wrong."""
    try:
        scene = canonical_scene(action)
    except InputError as exc:  # the roles and first keyframe contradict each other
        return f"{action.id}: no canonical scene can be built from its roles ({exc})"
    world, state = scene.world, scene.state
    an = Analysis(state, world.supports)
    index = {r: scene.index(f"{r}_object") for r in action.args}
    out = try_action(action, world, state, an, dict(index))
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
    """Problems of already parsed actions (check_action, then the canonical run)."""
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


def lint_files(files: Sequence[str], base_overlays: Sequence[str] = (),
               base: str | None = None) -> dict[str, Any]:
    """Lint each file (merged onto the built-in ontology, or onto ``base`` - a complete
    ontology used in place of it); no files: that ontology itself.

    A file that cannot be read (missing, a folder, binary, not UTF-8, empty, invalid YAML)
    is an :class:`InputError` (exit 2): there is nothing to lint. Everything else is a
    problem in the report, all of them, each at its ``file:line:column``.
    """
    report: dict[str, Any] = {"files": []}
    if not files:
        onto = load_ontology(base_overlays, strict=False, base=base)
        report["files"].append({"file": base or "ontology/actions.yaml", "actions": len(onto),
                                "problems": lint_actions(list(onto))})
        return report
    under = load_ontology(base_overlays, strict=False, base=base)
    for f in files:
        report["files"].append(lint_file(f, under))
    return report


def lint_file(path: str, base: Ontology) -> dict[str, Any]:
    """Every problem of one ontology file merged onto ``base``: ``{file, actions, problems}``.

    Schema problems (with suggestions for misspelt fields), duplicate ids, new actions that
    lack fields (with a suggestion when the id is close to an existing one), numbers used
    twice, then the structural checks and the canonical run of every action whose entry
    passed the schema.
    """
    data, marks = yamlio.load_file_with_marks(path)
    if data is None:
        raise InputError("the file is empty; an ontology file is a mapping with an 'actions' "
                         "list", where=path)
    problems: list[dict[str, str]] = []

    def add(where: str, aid: str, message: str) -> None:
        problems.append({"where": where, "action": aid, "message": message})

    if not isinstance(data, dict):
        add(marks.value(()), "", "an ontology file must be a mapping with an 'actions' list, "
            f"got {type(data).__name__}")
        return {"file": path, "actions": 0, "problems": problems}
    bad: dict[int, set[str]] = {}  # entry index -> its fields with schema problems
    for p, where, message in schema_problems_at(data, path, marks):
        add(where, "", message)
        if len(p) >= 2 and p[0] == "actions" and isinstance(p[1], int):
            bad.setdefault(p[1], set()).update([p[2]] if len(p) >= 3 else [])
    entries = data.get("actions") if isinstance(data.get("actions"), list) else []
    first: dict[str, str] = {}
    parsed: dict[str, tuple[int, Action]] = {}  # id -> (entry index, the merged action)
    numbers = {a.number: a.id for a in base}
    count = 0
    for i, e in enumerate(entries):
        if not isinstance(e, dict) or not isinstance(e.get("id"), str):
            continue
        aid = e["id"]
        here = marks.value(("actions", i, "id"))
        if aid in first:
            add(here, aid, f"duplicate id {aid!r} (first at {first[aid]}); give each action "
                "once per file")
            continue
        first[aid] = here
        if "id" in bad.get(i, ()):
            continue
        count += 1
        # the fields with schema problems are reported above; the rest is still checked
        # (a bad field falls back to the built-in action's value, if any)
        # merged by the loader's own rule (field-deep, null deletes: merge_entry)
        merged = merge_entry(base.actions[aid].raw if aid in base.actions else None,
                             {k: v for k, v in e.items()
                              if k not in bad.get(i, ()) and k in ACTION_FIELDS})
        missing = [f for f in REQUIRED_FIELDS if f not in merged]
        if any(f in bad.get(i, ()) for f in missing):
            continue  # a required field with a schema problem: reported above
        if missing:
            add(here, aid, new_action_message(aid, missing, list(base.actions)))
            continue
        number = merged["number"]
        if number in numbers and numbers[number] != aid:
            add(marks.key(("actions", i, "number")) if "number" in e else here, aid,
                f"{aid}: number {number} is already used by {numbers[number]!r}")
        numbers[number] = aid
        try:
            action = _parse_action(merged, here)
        except InputError as exc:
            add(exc.where or here, aid, str(exc).removeprefix(f"{exc.where}: "))
            continue
        parsed[aid] = (i, action)
        found = check_action_at(action)
        for sub, message in found:
            add(_field_mark(marks, ("actions", i), sub, here), aid, message)
        if not found:  # the canonical run needs a structurally sound template
            message = canonical_check(action)
            if message:
                add(here, aid, message)
    # names a goal could read two ways, across the file and the actions it leaves alone
    untouched = [a for a in base if a.id not in parsed]
    for action, sub, message in name_clashes(untouched + [a for _, a in parsed.values()],
                                             [a.id for a in untouched]):
        if action.id in parsed:
            i = parsed[action.id][0]
            add(_field_mark(marks, ("actions", i), sub, action.source), action.id, message)
    problems.sort(key=lambda d: _line_col(d["where"]))
    # the same place and message can come from two checks (a bad number and its reuse)
    problems = [d for k, d in enumerate(problems) if d not in problems[:k]]
    return {"file": path, "actions": count, "problems": problems}


def _field_mark(marks: yamlio.Marks, entry: tuple, sub: tuple, default: str) -> str:
    """The mark of the deepest part of ``entry + sub`` written in the file (its key), or
    ``default`` (the entry's id) when the field is inherited from the built-in action."""
    for k in range(len(sub), 0, -1):
        path = entry + tuple(sub[:k])
        if marks.has(path):
            return marks.key(path)
    return default


def _line_col(where: str) -> tuple[int, int]:
    parts = where.rsplit(":", 2)
    try:
        return int(parts[-2]), int(parts[-1])
    except (ValueError, IndexError):
        return (0, 0)
