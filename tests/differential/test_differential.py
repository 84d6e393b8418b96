"""The differential test (docs/differential.md): on random scenes, ontology overlays and
knowledge rules, the engine, the fast path and the exported PDDL (read back and simulated)
agree on every sampled grounded action - applicable or not, and on the scene that follows -
and the fast path agrees with the engine on every grounded intermediate action of the scene.

Each hypothesis example is one random case with ``SAMPLE`` grounded actions: the two tests
check 2 x 125 x 8 = 2,000 grounded actions in all three translations (and every intermediate
step of 250 scenes in the engine and the fast path). The UP model: ``test_up.py``. That the
test has teeth: ``test_sabotage.py``. With ``CI`` set the examples are derandomized (the
same random draws on every run); otherwise each run draws new ones.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from differential.harness import disagreements, random_case

SAMPLE = 8
EXAMPLES = int(os.environ.get("SECPLAN_DIFFERENTIAL_EXAMPLES", "125"))  # per test
RUN = settings(max_examples=EXAMPLES, deadline=None, derandomize=bool(os.environ.get("CI")),
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _check(rng, lo: int, hi: int) -> None:
    case = random_case(rng, lo, hi, SAMPLE)
    assert len(case.grounded) == SAMPLE
    found = disagreements(case)
    assert not found, f"{case}\n" + "\n".join(found[:10])


@RUN
@given(st.randoms(use_true_random=False))
def test_translations_agree_on_small_scenes(rng):
    _check(rng, 3, 7)


@RUN
@given(st.randoms(use_true_random=False))
def test_translations_agree_on_larger_scenes(rng):
    _check(rng, 8, 12)
