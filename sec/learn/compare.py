"""Cell by cell: where a learned ontology differs from the shipped one, and how it scores
against the thesis's tables (Table 3.1's templates, Table 3.3's precondition cells).

Cells of an action: one per SEC row (the row's symbols; rows compared as unordered role
pairs, so ``tool-main`` equals ``main-tool``), one per structure of every role in
``structure_pre`` or ``structure_post``, its ``same_support`` pairs and
``changes_structure``. A template is *recovered exactly* when every row cell is equal and
no row is missing or extra.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from secplan.sec.ontology import Action, Ontology


def _rows(a: Action) -> dict[frozenset, tuple[str, ...]]:
    return {frozenset((r.a, r.b)): r.symbols for r in a.rows}


def _mark(allowed: frozenset[int] | None, s: int) -> str:
    if allowed is None:
        return "na"
    return "yes" if s in allowed else "no"


@dataclass(frozen=True)
class Cell:
    """One cell that differs: action, field, shipped value, learned value."""

    action: str
    field: str
    shipped: str
    learned: str

    def __str__(self) -> str:
        return f"{self.action}.{self.field}: shipped {self.shipped}, learned {self.learned}"


def cells(a: Action | None) -> dict[str, str]:
    """Every cell of an action as ``field -> value`` (an empty dict for a missing action)."""
    if a is None:
        return {}
    out: dict[str, str] = {}
    for pair, sym in _rows(a).items():
        out["sec[" + "-".join(sorted(pair)) + "]"] = " ".join(sym)
    for role, allowed in a.structure_pre.items():
        for s in (1, 2, 3):
            out[f"structure_pre[{role}][{s}]"] = _mark(allowed, s)
    for s in (1, 2, 3):
        out[f"structure_post[{s}]"] = _mark(a.structure_post, s)
    out["same_support"] = ", ".join("-".join(sorted(p)) for p in sorted(a.same_support)) or "-"
    out["changes_structure"] = str(a.changes_structure).lower()
    return out


def diff(shipped: Ontology, learned: Ontology) -> list[Cell]:
    """Every differing cell, in shipped-ontology order (learned-only actions last)."""
    out: list[Cell] = []
    for a in shipped:
        la = learned.actions.get(a.id)
        if la is None:
            out.append(Cell(a.id, "*", "present", "missing (never carried out in play)"))
            continue
        old, new = cells(a), cells(la)
        for k in list(old) + [k for k in new if k not in old]:
            if old.get(k, "-") != new.get(k, "-"):
                out.append(Cell(a.id, k, old.get(k, "-"), new.get(k, "-")))
    for la in learned:
        if la.id not in shipped.actions:
            out.append(Cell(la.id, "*", "missing", "present"))
    return out


def template_exact(shipped: Action, learned: Action | None) -> bool:
    """Equal SEC rows (as unordered role pairs)."""
    return learned is not None and _rows(shipped) == _rows(learned)


def table_3_1(shipped: Ontology, learned: Ontology, table: Sequence[Mapping[str, Any]]) -> dict:
    """Templates of Table 3.1's actions (by number) recovered exactly."""
    by_number = {a.number: a for a in shipped}
    rows = []
    for t in table:
        a = by_number.get(int(t["nr"]))
        if a is None:
            continue
        rows.append({"nr": t["nr"], "action": a.id,
                     "exact": template_exact(a, learned.actions.get(a.id))})
    n = sum(r["exact"] for r in rows)
    return {"rows": rows, "exact": n, "total": len(rows)}


def _word(mark: Any) -> str:
    """A Table 3.3 mark as written (YAML 1.1 reads a bare yes/no as a boolean)."""
    if isinstance(mark, bool):
        return "yes" if mark else "no"
    return str(mark)


def table_3_3(learned: Ontology, shipped: Ontology, table: Sequence[Sequence[Any]]) -> dict:
    """Table 3.3's cells (main and the second argument, structures 1-3) against the learned
    ontology: a cell is equal when the learned mark (``na`` where the role has no structure
    condition) is the thesis's."""
    by_number = {a.number: a for a in shipped}
    rows = []
    equal = total = 0
    for nr, name, main, second in table:
        a = by_number.get(int(nr))
        la = learned.actions.get(a.id) if a is not None else None
        got: list[str] = []
        want = [_word(x) for x in list(main) + list(second)]
        if la is None:
            got = ["missing"] * 6
        else:
            roles = [la.args[0], la.args[1] if len(la.args) > 1 else None]
            for role in roles:
                allowed = la.structure_pre.get(role) if role else None
                got += [_mark(allowed, s) for s in (1, 2, 3)]
        ok = [g == w for g, w in zip(got, want)]
        equal += sum(ok)
        total += len(ok)
        rows.append({"nr": nr, "name": name, "action": a.id if a else None, "thesis": want,
                     "learned": got, "equal": sum(ok)})
    return {"rows": rows, "equal": equal, "total": total}
