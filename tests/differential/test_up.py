"""The UP model (pddl/up_model.py) in the differential test, on UP's SequentialSimulator, and
the drift issue 25 found: the model had no ``same_support``.

UP's simulator takes about half a second per grounded action (it walks the model's formulas
for each question), so the UP model gets small scenes (3-6 objects) and fewer cases than the
other translations: ``EXAMPLES`` x ``SAMPLE`` grounded actions, of which the model covers those
:func:`~secplan.pddl.up_model.to_up` does not hand to the derived-predicate PDDL.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from secplan.sec import kinds
from secplan.sec.engine import try_action
from secplan.sec.scene import scene_from_dict
from secplan.sec.state import Analysis

from differential.harness import Case, pddl_outcome, random_case, up_disagreements, up_outcome

SAMPLE = 3
EXAMPLES = int(os.environ.get("SECPLAN_DIFFERENTIAL_EXAMPLES", "12"))

#: the cucumber on a cup on the cutting board (issue 25)
DRIFT = {"name": "drift", "objects": ["table", "cutting_board", "cup", "cucumber", "apple"],
         "supports": ["table"],
         "relations": ["cutting_board on table", "cup on cutting_board", "cucumber on cup",
                       "apple on table"]}


def _drift_case(ontology) -> tuple[Case, object, tuple[int, int]]:
    scene = scene_from_dict(DRIFT)
    case = Case(scene, ontology, None, [], DRIFT)
    names = scene.world.names
    return case, ontology.get("push_together"), (names.index("cucumber"), names.index("cutting_board"))


def test_push_together_needs_the_same_support_in_every_translation(ontology):
    """The engine refuses ``push_together(cucumber, cutting_board)`` (the cucumber rests on the
    cup, the board on the table); so do the PDDL and - since issue 25 - the UP model on UP's
    simulator, which applied it before. Pushing the apple to the board still applies."""
    case, action, args = _drift_case(ontology)
    st_ = case.scene.state
    out = try_action(action, case.scene.world, st_, Analysis(st_, case.scene.world.supports),
                     dict(zip(action.args, args)))
    assert not out.ok and out.denial.layer == "layer2" and "same support" in out.denial.reason
    assert pddl_outcome(case, action, args)[0] == (False, None)
    (ok, _facts), notes = up_outcome(case, action, args)
    assert not ok and not notes
    apple = case.scene.world.names.index("apple")
    (ok, facts), _ = up_outcome(case, action, (apple, args[1]))
    assert ok and ("touching", "apple", "cutting_board") in facts


def test_without_same_support_the_up_model_drifts_again(ontology):
    """The failing case of issue 25, reproduced by removing the kind from the UP model: UP's
    simulator applies the push the engine refuses."""
    case, action, args = _drift_case(ontology)
    with kinds.REGISTRY.removed("up", "same_support"):
        (ok, _facts), _ = up_outcome(case, action, args)
    assert ok
    case.grounded = [(action, args)]
    found, checked = up_disagreements(case)
    assert checked == 1 and not found


def test_the_up_model_decides_a_target_step_with_its_effect_check(ontology):
    """A target step is the model's goal action (its precondition includes the effect
    check): ``take_down`` applies in the model exactly where the engine's does."""
    case, _, _ = _drift_case(ontology)
    names = case.scene.world.names
    take = ontology.get("take_down")
    assert not take.intermediate
    answers = []
    for main in ("cucumber", "cup", "apple"):
        args = (names.index(main),)
        st_ = case.scene.state
        want = try_action(take, case.scene.world, st_, Analysis(st_, case.scene.world.supports),
                          dict(zip(take.args, args))).ok
        (ok, _), notes = up_outcome(case, take, args)
        assert ok == want and not notes, main
        answers.append(ok)
    assert True in answers and False in answers


@settings(max_examples=EXAMPLES, deadline=None, derandomize=bool(os.environ.get("CI")),
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.randoms(use_true_random=False))
def test_the_up_model_agrees_with_the_engine(rng):
    case = random_case(rng, 3, 6, SAMPLE)
    found, _checked = up_disagreements(case)
    assert not found, f"{case}\n" + "\n".join(found[:10])
