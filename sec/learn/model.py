"""Learned templates and conditions -> a complete ontology (the file ``secplan learn`` writes).

Each template named after an ontology action becomes an action entry with that action's id,
number, name, roles and movement program (the vocabulary the name brings) and the
*learned* SEC rows, structure pre- and postconditions, ``same_support`` and
``changes_structure``. Nothing else of the shipped ontology is kept: an action that play
never carried out is missing, so the planner cannot use it (``--ontology-base``). Templates
that no ontology action matches (``learned_k``) have no roles to write and are listed in
the report only. An entry that the ontology's own checks refuse, or that does not apply in
its canonical scene (``ontology lint``'s run: a condition learned from too few instances
can be stricter than that scene), is left out, with the reason in the report - so the
written file is always lint-clean.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml
from secplan.sec.learn.conditions import Conditions, check_failures, learn_conditions
from secplan.sec.learn.templates import Template, learn_templates
from secplan.sec.learn.traces import Instance
from secplan.sec.ontology import Ontology

def _marks(allowed: set[int]) -> list[str]:
    return ["yes" if s in allowed else "no" for s in (1, 2, 3)]

def entry(t: Template, c: Conditions) -> dict[str, Any] | None:
    """The ontology entry of a named template (None for ``learned_k``)."""
    a = t.action
    if a is None or not t.rows:
        return None
    raw = dict(a.raw)
    keep = ("id", "number", "name", "aliases", "type", "goal", "category", "example", "args",
            "roles", "intermediate", "needs_knowledge", "primitives", "role_aliases")
    out = {k: raw[k] for k in keep if k in raw}
    out["sec"] = {f"{x}-{y}": " ".join(sym) for (x, y), sym in t.rows.items()}
    out["structure_pre"] = {r: _marks(s) for r, s in sorted(c.structure_pre.items())}
    out["structure_post"] = _marks(c.structure_post or {1, 2, 3})
    out["changes_structure"] = c.changes_structure
    if c.same_support:
        out["same_support"] = [list(p) for p in c.same_support]
    return out

@dataclass
class Learned:
    """The result of :func:`learn`: templates, their conditions, the ontology entries and
    what was left out."""

    templates: list[Template]
    conditions: dict[str, Conditions]
    entries: list[dict[str, Any]]
    left_out: dict[str, str] = field(default_factory=dict)
    instances: int = 0
    failed: int = 0

    def ontology(self) -> Ontology:
        """The learned ontology as :class:`Ontology` (only the entries kept)."""
        from secplan.sec.ontology import _parse_action

        return Ontology([_parse_action(e, f"<learned {e['id']}>") for e in self.entries],
                        ["<learned>"])

    def yaml_text(self, source: str = "") -> str:
        head = ("# secplan action ontology learned from play (secplan learn; docs/learning.md)\n"
                + (f"# traces: {source}\n" if source else "")
                + f"# {len(self.entries)} action(s) from {self.instances} successful instance(s) "
                  f"and {self.failed} failed attempt(s)\n")
        return head + yaml.safe_dump({"version": 1, "actions": self.entries}, sort_keys=False,
                                     width=100)

def learn(insts: Sequence[Instance], ontology: Ontology) -> Learned:
    """Learn templates, conditions and ontology entries from the instances of play;
    ``ontology`` only names templates (:mod:`secplan.sec.learn.templates`)."""
    from secplan.sec.lint import canonical_check
    from secplan.sec.ontology import _parse_action, check_action

    templates = learn_templates(insts, ontology)
    failed = [i for i in insts if not i.ok]
    conds: dict[str, Conditions] = {}
    entries: list[dict[str, Any]] = []
    left: dict[str, str] = {}
    seen: set[str] = set()
    for t in templates:
        c = learn_conditions(t)
        conds[t.name] = c
        e = entry(t, c)
        if e is None:
            left[t.name] = "no ontology action matches: no roles to write"
            continue
        if t.name != e["id"]:  # matched an action whose program is another one
            left[t.name] = (f"matches {e['id']}, whose movement program differs: not "
                            f"written in its place")
            continue
        if e["id"] in seen:
            left[t.name] = f"{e['id']} is already learned"
            continue
        try:
            action = _parse_action(e, f"<learned {e['id']}>")
            problems = check_action(action)
        except Exception as exc:  # an entry the parser refuses
            action, problems = None, [str(exc)]
        if not problems:  # lint's canonical run: too few instances can make it too strict
            msg = canonical_check(action)
            problems = [msg] if msg else []
        if problems:
            left[t.name] = problems[0]
            continue
        check_failures(t, c, failed, action)
        seen.add(e["id"])
        entries.append(e)
    return Learned(templates, conds, entries, left, sum(1 for i in insts if i.ok), len(failed))
