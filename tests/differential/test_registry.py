"""The registry of precondition and effect kinds (sec/kinds.py): every translation implements
every kind, and a kind without an implementation somewhere is reported."""

from __future__ import annotations

import pytest
from secplan.sec import kinds
from secplan.sec.engine import LAYERS
from secplan.sec.knowledge import CONDITIONS
from secplan.sec.kinds import KIND_NAMES, KINDS, REGISTRY, TRANSLATIONS, Kind, Registry


from differential.harness import load_translations as _load_all


def test_every_kind_has_an_implementation_in_every_translation():
    _load_all()
    assert REGISTRY.missing() == []
    for t in TRANSLATIONS:
        assert set(REGISTRY.table(t)) == set(KIND_NAMES)


def test_a_kind_without_implementations_is_reported():
    """The next new kind cannot be forgotten in one translation: implemented in the engine
    alone, it is missing in the three others."""
    new = Kind("same_colour", "layer2", "two roles' objects share a colour")
    reg = Registry(KINDS + (new,))
    for k in KIND_NAMES:
        for t in TRANSLATIONS:
            reg.implement(t, k, removed=None)(object())
    reg.implement("engine", "same_colour", removed=None)(object())
    assert reg.missing() == [("fastpath", "same_colour"), ("pddl", "same_colour"),
                             ("up", "same_colour")]


def test_registering_an_unknown_kind_or_translation_fails():
    reg = Registry()
    with pytest.raises(KeyError, match="unknown kind"):
        reg.implement("engine", "levitate", removed=None)
    with pytest.raises(KeyError, match="unknown translation"):
        reg.implement("val", "layer1", removed=None)(object())


def test_each_kind_says_what_it_means_and_each_implementation_too():
    _load_all()
    for k in KINDS:
        assert k.layer in LAYERS and len(k.meaning) > 30, k
        for t in TRANSLATIONS:
            impl = REGISTRY.table(t)[k.name]
            assert (impl.__doc__ or "").strip(), (t, k.name)


def test_the_kinds_cover_the_ontology_and_the_rules(ontology):
    """Every derived role kind the ontology uses and every knowledge condition is a kind."""
    role_kinds = {spec.kind for a in ontology for spec in a.roles.values()} - {"arg", "arg_or_support"}
    assert role_kinds <= set(kinds.BINDING_KINDS)
    assert set(CONDITIONS) == set(kinds.KNOWLEDGE_KINDS)
    assert any(a.same_support for a in ontology) and any(a.structure_pre for a in ontology)


def test_removed_swaps_the_implementation_and_restores_it():
    _load_all()
    table = REGISTRY.table("pddl")
    before, version = table["layer1"], REGISTRY.version
    with REGISTRY.removed("pddl", "layer1"):
        assert table["layer1"] is not before and not REGISTRY.is_default("pddl", "layer1")
    assert table["layer1"] is before and REGISTRY.is_default("pddl", "layer1")
    assert REGISTRY.version == version + 2
