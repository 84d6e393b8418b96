"""Scene affordance: the three layers for a chosen main object (thesis Sec. 3.2.5)."""

from __future__ import annotations

import pytest
from secplan.sec.affordance import affordance

from secplan.errors import InputError


def verdicts(scene, ontology, **kw):
    return {v.action.id: v for v in affordance(scene, ontology, **kw)}


def test_board_with_apples_cannot_be_picked(example, ontology):
    v = verdicts(example("board_onto_plate"), ontology, main="cutting_board")
    assert v["put_on_top"].verdict == "denied"
    assert v["put_on_top"].layer == "layer2"
    assert "structure 3" in v["put_on_top"].reasons[0]
    assert v["punch"].verdict == "allowed"       # punching allows a tower (Table 3.3)
    assert v["push"].verdict == "denied"         # pushing a tower does not


def test_apple_affords_pick_and_place_with_primitives(example, ontology):
    v = verdicts(example("board_onto_plate"), ontology, main="red_apple", secondary="plate")
    pp = v["put_on_top"]
    assert pp.verdict == "allowed"
    assert pp.bindings == [{"main": "red_apple", "secondary": "plate"}]
    assert pp.primitives[:2] == ["move(red_apple, approach)", "grasp(red_apple)"]
    assert "move(plate, place_on)" in pp.primitives


def test_secondaries_are_enumerated(example, ontology):
    v = verdicts(example("board_onto_plate"), ontology, main="red_apple")
    dest = sorted(b["secondary"] for b in v["put_on_top"].bindings)
    # anything free on top, but not the board the apple already lies on
    assert "table" in dest and "plate" in dest and "cutting_board" not in dest


def test_needs_knowledge_until_a_rule_covers_it(example, ontology, knowledge):
    s = example("pour_into_bowl")
    assert verdicts(s, ontology, main="bowl")["stir"].verdict == "needs_knowledge"
    with_rules = verdicts(s, ontology, main="bowl", knowledge=knowledge)["stir"]
    assert with_rules.verdict == "denied"


def test_primary_must_touch_main(example, ontology):
    v = verdicts(example("board_onto_plate"), ontology, main="red_apple", primary="plate")
    assert v["put_on_top"].verdict == "denied"
    assert "is not what main red_apple separates from" in v["put_on_top"].reasons[0]


def test_every_action_gets_a_verdict(example, ontology):
    v = affordance(example("cut_cucumber"), ontology, main="cucumber")
    assert len(v) == len(ontology)
    assert {x.verdict for x in v} <= {"allowed", "denied", "needs_knowledge"}
    cut = next(x for x in v if x.action.id == "cut")
    assert cut.verdict == "allowed" and {"main": "cucumber", "tool": "knife"} in cut.bindings


@pytest.mark.parametrize("kw,match", [({"main": "table"}, "support"),
                                      ({"main": "sauce"}, "absent"),
                                      ({"main": "bowel"}, "did you mean 'bowl'")])
def test_bad_main(example, ontology, kw, match):
    with pytest.raises(InputError, match=match):
        affordance(example("pour_into_bowl"), ontology, **kw)


def test_knead_is_decided_on_the_sec_level(ontology, knowledge):
    """Sec. 3.3.2: kneading's preconditions "can be ensured" on the touching relations level
    (docs/semantics.md, "Knead and friends"); the knead_dough rule is optional knowledge."""
    from secplan.sec.scene import scene_from_dict

    s = scene_from_dict({"objects": ["table", "dough", "ball", "box"], "supports": ["table"],
                         "relations": ["dough on table", "ball on table", "box on ball"]},
                        source="<knead>")
    assert verdicts(s, ontology, main="dough")["knead"].verdict == "allowed"
    # Table 3.3: knead allows structures 1 and 2, not a tower
    tower = verdicts(s, ontology, main="ball")["knead"]
    assert tower.verdict == "denied" and tower.layer == "layer2"
    # with the knowledge rules only dough is kneaded
    assert verdicts(s, ontology, main="dough", knowledge=knowledge)["knead"].verdict == "allowed"
    other = verdicts(s, ontology, main="box", knowledge=knowledge)["knead"]
    assert other.verdict == "denied" and other.layer == "knowledge"
    # stirring stays undecidable without a rule
    assert verdicts(s, ontology, main="dough")["stir"].verdict == "needs_knowledge"
