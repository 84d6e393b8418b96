"""The precondition and effect kinds of an SEC action, and which translation implements each.

What an action allows is stated once, in the ontology's YAML, and given meaning by the
reference engine (:mod:`secplan.sec.engine`). Four translations interpret it:

* ``engine``   - :func:`secplan.sec.engine.try_action`, the reference (its meaning is the
  owner's; the thesis decides where the engine is wrong);
* ``fastpath`` - :class:`secplan.sec.task.PlanningTask`'s expansion (the engine's
  ``successor`` with the fast path's table, and the bitmask "pivot" specialisation);
* ``pddl``     - the derived-predicate domain of :mod:`secplan.pddl.compile`;
* ``up``       - the unified-planning model of :mod:`secplan.pddl.up_model`.

This module owns the **list** of kinds (:data:`KINDS`, each with its meaning) and the
**registry** (:data:`REGISTRY`): every translation registers one implementation per kind
(:meth:`Registry.implement`) and looks its checks up here when it builds or runs them (a
live table per translation, :meth:`Registry.table`). ``tests/differential/test_registry.py``
fails when a kind lacks an implementation in any translation, so a new kind cannot be
forgotten in one of them; ``tests/differential`` removes one implementation at a time
(:meth:`Registry.removed`) to prove the differential test notices (docs/differential.md).

Adding a kind: add a :class:`Kind` to :data:`KINDS` with its meaning, implement it in the
engine first, then in each translation (the registry test lists what is missing), and give
each implementation a ``removed`` stand-in (what the translation does without it: a check
that always holds, a role that binds nothing, an effect that writes nothing).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

TRANSLATIONS = ("engine", "fastpath", "pddl", "up")

@dataclass(frozen=True)
class Kind:
    """One precondition or effect kind: its name (as the YAML or the engine says it), the
    engine layer it belongs to (:data:`secplan.sec.engine.LAYERS`) and what it means."""

    name: str
    layer: str
    meaning: str


KINDS: tuple[Kind, ...] = (
    Kind("arguments", "binding",
         "every argument role's object is present and distinct from the other arguments; a "
         "support only where the role is ``arg_or_support`` (supports are never moved)"),
    Kind("rests_on", "binding",
         "derived role ``rests_on: R``: the objects R's objects rest on (touching, one level "
         "lower); binding fails when there are none"),
    Kind("ground", "binding",
         "derived role ``ground: R``: the support at the bottom of each R object's tower (the "
         "lowest-index one where several qualify); fails when an R object has none"),
    Kind("contents", "binding",
         "derived role ``contents: R``: the objects hidden inside R's objects; fails when "
         "nothing is hidden there"),
    Kind("new", "binding",
         "derived role ``new: R``: one new piece of R, the next object index (named "
         "``<R>_piece<k>``), absent until the effect makes it appear"),
    Kind("touching", "binding",
         "derived role ``touching: R``, bound last: every object touching R's objects that no "
         "other role holds"),
    Kind("layer1", "layer1",
         "the role rows' first keyframe (thesis Sec. 3.2.5): ``T`` both present and touching, "
         "``N`` both present and not touching, ``A`` the row's first role absent, ``*`` "
         "anything; for every pair of distinct objects of the two roles"),
    Kind("structure_pre", "layer2",
         "the relation table (Table 3.3, Fig. 3.9): every present non-support object of a role "
         "in ``structure_pre`` has only allowed structures (1 alone, 2 something beside, 3 "
         "something on top); supports have no structure and pass"),
    Kind("same_support", "layer2",
         "each ``same_support`` pair [A, B]: every object of A and every other object of B "
         "rest on a common object (a push moves along a support); an empty role holds"),
    Kind("kind", "knowledge",
         "knowledge rule ``kind``: the role's objects are of one of the listed kinds"),
    Kind("rests_on_kind", "knowledge",
         "knowledge rule ``rests_on_kind``: each object of the role rests on an object of one "
         "of the listed kinds"),
    Kind("contains_kind", "knowledge",
         "knowledge rule ``contains_kind``: each object of the role has an object of one of "
         "the listed kinds on top of it or hidden inside it"),
    Kind("effect", "effect",
         "the template's last keyframe is written, rows in order (a later row overrides): "
         "``T``/``N`` set the touching relation, ``A`` hides the row's first role inside its "
         "second (it loses every contact), a row ending in ``T``/``N`` makes an absent first "
         "role appear"),
    Kind("effect_grounded", "effect",
         "the effect check: the outcome leaves every present object on a support (nothing "
         "floats)"),
    Kind("effect_structure", "effect",
         "the effect check: main ends in a structure its Table 3.4 row (``structure_post``) "
         "allows (the table vetoes impossible outcomes)"),
)

KIND_NAMES: tuple[str, ...] = tuple(k.name for k in KINDS)
#: the derived role kinds, in the order the engine binds them (``touching`` last: it takes
#: what no other role holds)
BINDING_KINDS = ("rests_on", "ground", "contents", "new", "touching")
#: the knowledge rule conditions (the fields of a rule in ``ontology/knowledge.yaml``)
KNOWLEDGE_KINDS = ("rests_on_kind", "kind", "contains_kind")


class Registry:
    """Implementations of every kind, per translation.

    :meth:`table` gives a translation's live ``kind -> implementation`` dict: translations
    look their checks up in it (once per built action or per call), so swapping an entry
    (:meth:`removed`) changes what the translation does.
    """

    def __init__(self, kinds: tuple[Kind, ...] = KINDS,
                 translations: tuple[str, ...] = TRANSLATIONS) -> None:
        self.kinds = {k.name: k for k in kinds}
        self.translations = translations
        self._impl: dict[str, dict[str, Any]] = {t: {} for t in translations}
        self._removed: dict[str, dict[str, Any]] = {t: {} for t in translations}
        self._default: dict[str, dict[str, Any]] = {t: {} for t in translations}
        self.version = 0  # bumped on every swap, for translations that cache what they built

    def implement(self, translations: str | tuple[str, ...], kind: str, *,
                  removed: Any) -> Callable[[Any], Any]:
        """Decorator: register the decorated object as ``kind``'s implementation in each of
        ``translations``; ``removed`` is what the translation uses without it (the sabotage
        stand-in: a check that holds, a role that binds nothing, an effect that writes
        nothing)."""
        if kind not in self.kinds:
            raise KeyError(f"unknown kind {kind!r} (known: {', '.join(self.kinds)})")
        names = (translations,) if isinstance(translations, str) else translations

        def register(impl: Any) -> Any:
            for t in names:
                if t not in self._impl:
                    raise KeyError(f"unknown translation {t!r}")
                self._impl[t][kind] = impl
                self._default[t][kind] = impl
                self._removed[t][kind] = removed
            return impl
        return register

    def table(self, translation: str) -> dict[str, Any]:
        """The live ``kind -> implementation`` table of ``translation``."""
        return self._impl[translation]

    def is_default(self, translation: str, kind: str) -> bool:
        """Is ``kind``'s implementation in ``translation`` the registered one (not swapped)?"""
        return self._impl[translation].get(kind) is self._default[translation].get(kind)

    def missing(self) -> list[tuple[str, str]]:
        """``(translation, kind)`` pairs without an implementation (once every translation
        has been imported: each registers when its module loads)."""
        return [(t, k) for t in self.translations for k in self.kinds if k not in self._impl[t]]

    @contextmanager
    def removed(self, translation: str, kind: str) -> Iterator[None]:
        """Within the block, ``translation`` works without ``kind`` (its ``removed`` stand-in
        replaces the implementation): the sabotage check of the differential test."""
        table = self._impl[translation]
        saved = table[kind]
        table[kind] = self._removed[translation][kind]
        self.version += 1
        try:
            yield
        finally:
            table[kind] = saved
            self.version += 1


REGISTRY = Registry()
implement = REGISTRY.implement


def table(translation: str) -> dict[str, Any]:
    """:meth:`Registry.table` of :data:`REGISTRY`."""
    return REGISTRY.table(translation)

