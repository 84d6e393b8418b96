"""Cell by cell: where a learned ontology differs from the shipped one, and how it scores
against the thesis's tables (Table 3.1's templates, Table 3.3's precondition cells).

Cells of an action: one per SEC row (the row's symbols; rows compared as unordered role
pairs, so ``tool-main`` equals ``main-tool``), one per structure of every role in
``structure_pre`` or ``structure_post``, its ``same_support`` pairs and
``changes_structure``. A template is *recovered exactly* when every row cell is equal and
no row is missing or extra; it is the *same template* (:func:`same_template`, the score
reported beside the exact one) when the two are equal after :func:`normal_form` and cell by
cell where a ``*`` matches any symbol (docs/learning.md, "When two templates are the same").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from secplan.sec.ontology import HAND, Action, Ontology

#: rows of a template as unordered role pairs -> symbols, one per keyframe
Rows = Mapping[frozenset, tuple[str, ...]]


def _rows(a: Action) -> dict[frozenset, tuple[str, ...]]:
    return {frozenset((r.a, r.b)): r.symbols for r in a.rows}


def _changed(before: tuple[str, ...], after: tuple[str, ...], hand: list[bool]) -> tuple[bool, bool]:
    """(a hand row changes, an object row changes) between two keyframes; ``*`` (any
    relation) on either side is no definite change."""
    diff = [x != y and "*" not in (x, y) for x, y in zip(before, after)]
    return (any(d and h for d, h in zip(diff, hand)), any(d and not h for d, h in zip(diff, hand)))


def normal_form(rows: Rows) -> dict[frozenset, tuple[str, ...]]:
    """``rows`` with every *release keyframe pair* merged: where the hand's release (a
    step in which only hand rows change, each from ``T`` to ``N``) directly follows a step
    in which only object rows change, the keyframe between them is dropped, so the object's
    last change and the release are one keyframe. Whether the hand lets go in the camera
    frame in which the object comes to rest or a frame later is the timing of the release,
    which a SEC does not keep (docs/learning.md, "When two templates are the same")."""
    pairs = sorted(rows, key=sorted)
    hand = [HAND in p for p in pairs]
    cols = [tuple(rows[p][k] for p in pairs) for k in range(len(rows[pairs[0]]))] if pairs else []
    k = 1
    while k + 1 < len(cols):
        h_in, o_in = _changed(cols[k - 1], cols[k], hand)
        h_out, o_out = _changed(cols[k], cols[k + 1], hand)
        release = all(x == y or (x, y) == ("T", "N")
                      for x, y, h in zip(cols[k], cols[k + 1], hand) if h)
        if o_in and not h_in and h_out and not o_out and release:
            del cols[k]
        else:
            k += 1
    return {p: tuple(c[i] for c in cols) for i, p in enumerate(pairs)}


def _cells_match(x: tuple[str, ...], y: tuple[str, ...]) -> bool:
    """Equal length and, keyframe by keyframe, equal symbols or a ``*`` on either side
    (``*``: any relation, so some observation fits both)."""
    return len(x) == len(y) and all(a == b or "*" in (a, b) for a, b in zip(x, y))


def same_template(a: Action, b: Action | None) -> bool:
    """The same template in the sense of docs/learning.md: the same rows (unordered role
    pairs) and, after :func:`normal_form` on both, every row's cells matching with ``*``
    as any symbol."""
    return b is not None and same_rows(_rows(a), _rows(b))


def same_rows(a: Rows, b: Rows) -> bool:
    """:func:`same_template` on rows (unordered role pairs -> symbols)."""
    x, y = normal_form(a), normal_form(b)
    return x.keys() == y.keys() and all(_cells_match(x[p], y[p]) for p in x)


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
    """Templates of Table 3.1's actions (by number) recovered exactly (``exact``) and the
    same template after the normal form and ``*`` as any symbol (``same``)."""
    by_number = {a.number: a for a in shipped}
    rows = []
    for t in table:
        a = by_number.get(int(t["nr"]))
        if a is None:
            continue
        la = learned.actions.get(a.id)
        rows.append({"nr": t["nr"], "action": a.id, "exact": template_exact(a, la),
                     "same": same_template(a, la)})
    n = sum(r["exact"] for r in rows)
    return {"rows": rows, "exact": n, "same": sum(r["same"] for r in rows), "total": len(rows)}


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
