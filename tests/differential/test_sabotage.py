"""The sabotage check: the differential test has teeth.

For every (translation, kind) pair, the kind's implementation in that translation is removed
through the registry - :meth:`secplan.sec.kinds.Registry.removed` swaps in the stand-in the
translation registered with it: a check that always holds, a role that binds nothing, an
effect that writes nothing - and the differential test's own machinery (the same random
cases, :func:`~differential.harness.disagreements`) runs on random cases until it finds a
counterexample. The test fails when ``LIMIT`` cases find none: that kind would go unnoticed
if a translation lost it.

The UP model is checked as in ``test_up.py`` (scenes of 3-6 objects, UP's simulator), but UP's
simulator takes half a second per grounded action, too slow to wait for random hits. So its
cases keep, of 30 random grounded actions, those whose answer *the kind decides in the
engine* (the engine without the kind answers otherwise): the sabotaged UP model must then
disagree with the engine on at least one of ``UP_LIMIT`` such cases.

The cases are drawn from ``random.Random("<translation>/<kind>/<k>")`` for k = 0, 1, ... (the
same generators as the hypothesis tests), so a run is reproducible and a failure names the
first case to look at.

How to run one pair by hand: ``pytest tests/differential/test_sabotage.py -k "pddl and
same_support"``.
"""

from __future__ import annotations

import random

import pytest
from secplan.sec import kinds
from secplan.sec.kinds import KIND_NAMES

from differential import harness as H

LIMIT = 200  # cases per pair (engine, fast path, PDDL); the worst pair needs about 50
UP_LIMIT = 12  # cases per pair for the UP model, each of up to UP_SAMPLE grounded actions
UP_SAMPLE = 3
UP_SCAN = 300  # random cases looked at (by the engine alone) to find them


def _decided_by(case: H.Case, kind: str) -> list:
    """The case's grounded actions whose engine answer changes without ``kind``."""
    want = [H.engine_outcome(case, a, args) for a, args in case.grounded]
    with kinds.REGISTRY.removed("engine", kind):
        got = []
        for a, args in case.grounded:
            try:
                got.append(H.engine_outcome(case, a, args))
            except Exception:  # noqa: BLE001 - the engine without the kind may raise: it decides
                got.append(None)
    return [g for g, w, o in zip(case.grounded, want, got) if w != o]


def _up_counterexample(kind: str) -> tuple[int, list[str]] | None:
    used = 0
    for k in range(UP_SCAN):
        case = H.random_case(random.Random(f"up/{kind}/{k}"), 3, 6, 30)
        case.grounded = _decided_by(case, kind)[:UP_SAMPLE]
        if not case.grounded:
            continue
        with kinds.REGISTRY.removed("up", kind):
            found, checked = H.up_disagreements(case)
        if found:
            return k, found
        used += checked > 0
        if used >= UP_LIMIT:
            return None
    return None


def _first_counterexample(translation: str, kind: str) -> tuple[int, list[str]] | None:
    for k in range(LIMIT):
        case = H.random_case(random.Random(f"{translation}/{kind}/{k}"), 3, 12, 8)
        found = H.disagreements(case)
        if found:
            return k, found
    return None


@pytest.mark.parametrize("kind", KIND_NAMES)
@pytest.mark.parametrize("translation", kinds.TRANSLATIONS)
def test_removing_a_kind_from_a_translation_is_noticed(translation, kind):
    H.load_translations()
    if translation == "up":
        hit = _up_counterexample(kind)
    else:
        with kinds.REGISTRY.removed(translation, kind):
            hit = _first_counterexample(translation, kind)
    assert hit is not None, f"{translation} without {kind}: no disagreement in " \
                            f"{UP_LIMIT if translation == 'up' else LIMIT} random cases"
    if translation != "engine":  # the engine is the reference: everything else disagrees
        assert any(d.startswith(translation) or d.startswith("raised") for d in hit[1]), hit
