"""The grounded, axiom-free encoding (pddl/grounded.py) in the differential test: on the same
random cases (scenes, ontology overlays, knowledge rules) its ground actions, simulated on
the grounded facts, agree with the engine on every sampled grounded action it covers -
applicable or not, and on the scene that follows.

Grounding costs about a second per case at ten objects, so this test draws fewer cases than
``test_differential.py`` (``EXAMPLES`` x ``SAMPLE`` grounded actions, scenes of 3-9 objects);
cases whose overlay makes an action non-local are not covered (``NotGroundable``: the encoding
refuses them, ``crosscheck`` falls back to the derived files). The one-resident limit that
prunes unreachable terms (``one_resident_limit``) is on in every case whose overlay keeps
clear landing; ``test_a_case_that_needs_the_limits_exceptions`` shows the test notices when the
limit forgets objects that hold two.
"""

from __future__ import annotations

import os
import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.pddl import grounded as G
from secplan.sec.scene import scene_from_dict

from differential.harness import Case, base_ontology, grounded_disagreements, random_case

SAMPLE = 8
EXAMPLES = int(os.environ.get("SECPLAN_DIFFERENTIAL_EXAMPLES", "30"))


@settings(max_examples=EXAMPLES, deadline=None, derandomize=bool(os.environ.get("CI")),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.randoms(use_true_random=False))
def test_the_grounded_encoding_agrees_with_the_engine(rng):
    case = random_case(rng, 3, 9, SAMPLE)
    found, _checked = grounded_disagreements(case)
    assert not found, f"{case}\n" + "\n".join(found[:10])


def test_the_grounded_encoding_covers_most_random_cases():
    """Not a vacuous pass: most sampled actions are answered by the encoding."""
    checked = total = 0
    for k in range(6):
        case = random_case(random.Random(f"grounded-cover/{k}"), 3, 8, SAMPLE)
        found, n = grounded_disagreements(case)
        assert not found
        checked, total = checked + n, total + len(case.grounded)
    assert checked >= total // 2


#: two cups on a tray (the tray holds two at the start) beside each other
TRAY = {"name": "tray", "objects": ["table", "tray", "cup", "mug"], "supports": ["table"],
        "relations": ["tray on table", "cup on tray", "mug on tray"]}


def test_a_case_that_needs_the_limits_exceptions(monkeypatch):
    """Pushing the cup to the mug on the tray needs the tray in the one-resident limit's
    exceptions (it holds two at the start); with a limit that knows only the supports the
    encoding refuses the push, and the differential check says so."""
    onto = base_ontology()
    scene = scene_from_dict(TRAY)
    names = scene.world.names
    push = onto.get("push_together")
    case = Case(scene, onto, None, [], TRAY, [(push, (names.index("cup"), names.index("mug")))])
    found, checked = grounded_disagreements(case)
    assert checked == 1 and not found
    real = G.one_resident_limit
    monkeypatch.setattr(G, "one_resident_limit",
                        lambda ctx, *a: None if real(ctx, *a) is None else set(ctx.support))
    case.problems.clear()
    found, checked = grounded_disagreements(case)
    assert checked == 1 and found == ["grounded push_together(cup, mug): applies: engine True, here False"]
