"""Score perceived relations against a known scene: precision, recall and F1 per relation kind.

``secplan perceive DIR --truth SCENE.yaml`` compares the relations perception decided with
those of a scene whose relations are known, so a user sees where perception went wrong:

* **kinds**: ``on`` (ordered: "A on B"), ``beside`` (unordered, names sorted as the scene
  files write them), ``touching`` (unordered pairs, on or beside: a pair perception found
  touching but read the wrong way is right here and wrong under ``on``/``beside``), and
  **overall**: the ``on`` and ``beside`` strings together - the scene file's relations, what
  the planner reads, as :mod:`benchmarks/geometry.py <secplan.geometry.metrics>` scores them.
* **which objects count**: only relations between objects that are in both the clouds and the
  known scene are scored; an object missing from the clouds (hidden, not segmented) cannot be
  perception's mistake about a relation, and is listed instead, as is an object perception
  saw that the known scene lacks.
* **the known scene**: a scene file (:func:`secplan.sec.scene.load_scene`; its on/beside are
  derived from the touching relations and levels, docs/scene-format.md) or the ``truth.yaml``
  of ``secplan geometry synth`` (``relations``, ``objects``, ``visible``).

The counts are :class:`secplan.geometry.metrics.SetScore` (precision of an empty prediction
against an empty truth is 1).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from secplan import readers
from secplan.errors import InputError

from .metrics import SetScore, score_sets

KINDS = ("on", "beside", "touching")
#: fields that mark a ``geometry synth`` truth.yaml (a scene file has none of them)
SYNTH_FIELDS = frozenset({"seed", "visible", "templates", "views", "noise"})


@dataclass(frozen=True)
class Known:
    """A known scene's objects, supports and relation strings ("A on B", "A beside B")."""

    objects: tuple[str, ...]
    supports: tuple[str, ...]
    relations: frozenset[str]
    source: str = ""


def _relation(text: object, where: str) -> tuple[str, str, str]:
    parts = str(text).split()
    if len(parts) != 3 or parts[1] not in ("on", "beside"):
        raise InputError(f"expected 'A on B' or 'A beside B', got {text!r}", where=where)
    return parts[0], parts[1], parts[2]


def canonical(relations: Iterable[str], where: str = "relations") -> frozenset[str]:
    """Relation strings with ``beside`` pairs sorted, so both spellings compare equal."""
    out = set()
    for k, text in enumerate(relations):
        a, kind, b = _relation(text, f"{where}[{k}]")
        if kind == "beside":
            a, b = sorted((a, b))
        out.add(f"{a} {kind} {b}")
    return frozenset(out)


def load_known(path: str | Path) -> Known:
    """The known scene of ``--truth``: a scene file or a ``geometry synth`` truth.yaml."""
    from secplan.sec import yamlio

    where = str(path)
    if not Path(path).is_file():
        reason = str(readers.why_not(path, "a scene or truth.yaml file"))[len(where) + 2:]
        raise InputError(f"--truth: {reason}", where=where)
    data = yamlio.load_file(path)
    if isinstance(data, dict) and SYNTH_FIELDS & set(data):
        rels = data.get("relations")
        objs = data.get("visible") or data.get("objects")
        if not isinstance(rels, list) or not isinstance(objs, list):
            raise InputError("a synth truth file needs 'relations:' and 'objects:' lists",
                             where=where)
        return Known(tuple(map(str, objs)), tuple(map(str, data.get("supports") or [])),
                     canonical(rels, f"{where}: relations"), where)
    from secplan.sec.scene import load_scene

    scene = load_scene(path)
    names = scene.names
    derived = scene.relations()
    rels = [f"{a} on {b}" for a, b in derived["on"]]
    rels += [f"{a} beside {b}" for a, b in derived["beside"]]
    absent = set(derived["absent"])
    supports = tuple(n for i, n in enumerate(names) if scene.world.is_support(i))
    return Known(tuple(n for n in names if n not in absent), supports, canonical(rels), where)


def _pairs(relations: Iterable[str]) -> set[frozenset[str]]:
    return {frozenset(r.split()[::2]) for r in relations}


def _by_kind(relations: frozenset[str], kind: str) -> set:
    if kind == "touching":
        return _pairs(relations)
    return {r for r in relations if r.split()[1] == kind}


def _show(item) -> str:
    return " touching ".join(sorted(item)) if isinstance(item, frozenset) else str(item)


@dataclass(frozen=True)
class KindScore:
    """One kind's counts and the relations behind the false positives and negatives."""

    kind: str
    score: SetScore
    false_positives: tuple[str, ...]
    false_negatives: tuple[str, ...]

    def as_dict(self) -> dict:
        s = self.score
        return {"tp": s.tp, "fp": s.fp, "fn": s.fn, "precision": round(s.precision, 4),
                "recall": round(s.recall, 4), "f1": round(s.f1, 4),
                "false_positives": list(self.false_positives),
                "false_negatives": list(self.false_negatives)}


@dataclass(frozen=True)
class RelationScore:
    """Perceived relations against a known scene (see the module docstring)."""

    kinds: dict[str, KindScore]
    overall: KindScore
    scored_objects: tuple[str, ...]
    not_perceived: tuple[str, ...]  # in the known scene, not in the clouds
    unknown: tuple[str, ...]  # in the clouds, not in the known scene
    source: str = ""

    def status(self, relation: str) -> str:
        """``tp``, ``fp`` (perceived, not true), ``fn`` (true, missed) or ``unscored``."""
        if relation in self.overall.false_positives:
            return "fp"
        if relation in self.overall.false_negatives:
            return "fn"
        a, _, b = relation.split()
        return "tp" if {a, b} <= set(self.scored_objects) else "unscored"

    def as_dict(self) -> dict:
        return {"truth": self.source, "kinds": {k: v.as_dict() for k, v in self.kinds.items()},
                "overall": self.overall.as_dict(), "scored_objects": list(self.scored_objects),
                "not_perceived": list(self.not_perceived), "unknown": list(self.unknown)}

    def lines(self) -> list[str]:
        """The score as text: a table of the kinds, then every mistake."""
        out = [f"relations against {self.source}: {len(self.scored_objects)} objects scored"]
        out.append(f"  {'kind':<9} {'tp':>4} {'fp':>4} {'fn':>4} {'precision':>9} {'recall':>7} {'F1':>6}")
        for ks in [*self.kinds.values(), self.overall]:
            s = ks.score
            out.append(f"  {ks.kind:<9} {s.tp:>4} {s.fp:>4} {s.fn:>4} {s.precision:>9.3f} "
                       f"{s.recall:>7.3f} {s.f1:>6.3f}")
        for ks in self.kinds.values():
            for r in ks.false_positives:
                out.append(f"  false positive ({ks.kind}): {r}")
            for r in ks.false_negatives:
                out.append(f"  missed ({ks.kind}): {r}")
        if self.not_perceived:
            out.append(f"  not in the clouds (not scored): {', '.join(self.not_perceived)}")
        if self.unknown:
            out.append(f"  not in the known scene (not scored): {', '.join(self.unknown)}")
        return out


def _kind_score(kind: str, predicted: set, true: set) -> KindScore:
    return KindScore(kind, score_sets(predicted, true),
                     tuple(sorted(_show(x) for x in predicted - true)),
                     tuple(sorted(_show(x) for x in true - predicted)))


def score_relations(perceived: dict, known: Known) -> RelationScore:
    """Score the relations of a perceived scene dict (``Perception.scene``) against ``known``."""
    seen = list(perceived["objects"])
    both = [n for n in seen if n in set(known.objects)]
    keep = set(both)

    def scored(rels: Iterable[str]) -> frozenset[str]:
        return frozenset(r for r in rels if set(r.split()[::2]) <= keep)

    mine = scored(canonical(perceived["relations"], "perceived relations"))
    true = scored(known.relations)
    kinds = {k: _kind_score(k, _by_kind(mine, k), _by_kind(true, k)) for k in KINDS}
    return RelationScore(kinds, _kind_score("overall", set(mine), set(true)), tuple(both),
                         tuple(n for n in known.objects if n not in set(seen)),
                         tuple(n for n in seen if n not in set(known.objects)), known.source)
