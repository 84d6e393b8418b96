"""What an ontology overlay changes: two ontologies compared action by action, field by field.

``secplan ontology diff [BASE] OVERLAY`` loads the ontology without and with ``OVERLAY``
(both on top of the built-in one, ``BASE`` and any ``--ontology`` files) and lists the
actions added, removed and changed; for a changed action every field that differs with its
old and new value. Mapping fields (``roles``, ``sec``, ``structure_pre``) are compared key by
key (and ``role_aliases``), as overlays merge them (:func:`secplan.sec.ontology.merge_entry`), so a diff line names
exactly what one overlay line can set: ``structure_pre.secondary``, ``sec.hand-main``.

Values are compared in their loaded meaning, not as written: ``[yes, yes, no]`` and
``[true, true, false]`` are the same marks, an unwritten ``intermediate`` is its default.
"""

from __future__ import annotations

from typing import Any

from secplan.sec.ontology import MERGED_FIELDS, Action, Ontology

#: the order fields are listed in (the order of actions.yaml)
FIELD_ORDER = ("number", "name", "aliases", "type", "goal", "category", "example", "args",
               "roles", "sec", "structure_pre", "structure_post", "changes_structure",
               "intermediate", "needs_knowledge", "primitives", "same_support", "role_aliases")


def _marks(structures: frozenset[int]) -> list[str]:
    return ["yes" if k in structures else "no" for k in (1, 2, 3)]


def action_fields(a: Action) -> dict[str, Any]:
    """The fields of a loaded action as plain data, in the YAML's own notation."""
    return {
        "number": a.number, "name": a.name, "aliases": list(a.aliases), "type": a.type,
        "goal": a.goal, "category": a.category, "example": a.example, "args": list(a.args),
        "roles": {r: (b.kind if b.of is None else {b.kind: b.of}) for r, b in a.roles.items()},
        "sec": {f"{r.a}-{r.b}": " ".join(r.symbols) for r in a.rows},
        "structure_pre": {r: _marks(v) for r, v in a.structure_pre.items()},
        "structure_post": _marks(a.structure_post),
        "changes_structure": a.changes_structure, "intermediate": a.intermediate,
        "needs_knowledge": a.needs_knowledge, "primitives": [str(p) for p in a.primitives],
        "same_support": [list(pair) for pair in a.same_support],
        "role_aliases": dict(a.role_aliases),
    }


def field_changes(old: Action, new: Action) -> list[dict[str, Any]]:
    """``[{field, old, new}]`` for every field of ``new`` that differs from ``old``; a key
    of a mapping field present on one side only has ``None`` on the other."""
    a, b = action_fields(old), action_fields(new)
    out: list[dict[str, Any]] = []
    for f in FIELD_ORDER:
        if a[f] == b[f]:
            continue
        if f in MERGED_FIELDS:
            for k in list(a[f]) + [k for k in b[f] if k not in a[f]]:
                if a[f].get(k) != b[f].get(k):
                    out.append({"field": f"{f}.{k}", "old": a[f].get(k), "new": b[f].get(k)})
        else:
            out.append({"field": f, "old": a[f], "new": b[f]})
    return out


def diff_ontologies(old: Ontology, new: Ontology) -> list[dict[str, Any]]:
    """Every action that differs, by number: ``{id, number, change, source, fields}`` with
    ``change`` one of added, removed, changed; ``fields`` lists the changes of a changed
    action (empty for added and removed ones, whose fields are all new or all gone)."""
    out = []
    ids = list(old.actions) + [i for i in new.actions if i not in old.actions]
    for aid in ids:
        o, n = old.actions.get(aid), new.actions.get(aid)
        if o is None and n is not None:
            out.append({"id": aid, "number": n.number, "change": "added", "source": n.source,
                        "fields": []})
        elif n is None and o is not None:
            out.append({"id": aid, "number": o.number, "change": "removed", "source": o.source,
                        "fields": []})
        elif o is not None and n is not None:
            changes = field_changes(o, n)
            if changes:
                out.append({"id": aid, "number": n.number, "change": "changed",
                            "source": n.source, "fields": changes})
    return sorted(out, key=lambda d: (d["number"], d["id"]))


def show(value: Any) -> str:
    """A field value as it would be written in YAML (flow style), ``(none)`` for absent."""
    if value is None:
        return "(none)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return value if value and value.strip() == value else repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(show(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {show(v)}" for k, v in value.items()) + "}"
    return str(value)
