"""The ontology data: every action of the thesis, its tables, overlays and validation."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from secplan.sec.ontology import load_ontology

from secplan.errors import InputError
from overlay_data import SLIDE_UNDER  # type: ignore[import-not-found]

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "thesis_tables.yaml"

ISSUE_IDS = ["punch", "flick", "poke", "chop", "bore", "cut", "scratch", "scissor_cut", "squash", "draw", "push", "stir", "knead", "rub", "lever", "scoop", "take_down", "push_down", "rip_off", "break_off", "uncover_pick_place", "uncover_push", "put_on_top", "push_on_top", "put_over", "push_over", "push_apart", "push_together", "push_from_to", "grasp", "pour", "fill"]


def test_all_actions_with_stable_ids(ontology):
    assert [a.id for a in ontology] == ISSUE_IDS
    assert [a.number for a in ontology] == list(range(1, 33))


@pytest.mark.parametrize("alias,aid", [
    ("Pick and place", "put_on_top"), ("Take Down", "take_down"), ("Push/pull-without-grasp", "push"),
    ("Scissor-cut/pinch", "scissor_cut"), ("Turn/bore", "bore"), ("unload", "pour"),
    ("Push from x to y", "push_from_to"), ("pipetting", "fill"),
])
def test_thesis_names_are_aliases(ontology, alias, aid):
    assert ontology.get(alias).id == aid


def test_unknown_action_suggests_nearest(ontology):
    with pytest.raises(InputError, match="did you mean 'put_on_top'"):
        ontology.get("put_ontop")


def _reference():
    return yaml.safe_load(REFERENCE.read_text())


def _marks(triple):
    return {i + 1 for i, m in enumerate(triple) if m is True or m == "yes"}


def test_structure_preconditions_match_table_3_3(ontology):
    for nr, name, main, secondary in _reference()["structure_preconditions"]:
        a = next(x for x in ontology if x.number == nr)
        assert a.structure_pre["main"] == _marks(main), a.id
        others = [r for r in a.structure_pre if r != "main"]
        if all(m == "na" for m in secondary):
            assert others == [], a.id
        else:
            assert len(others) == 1, a.id
            assert a.structure_pre[others[0]] == _marks(secondary), a.id


def test_structure_postconditions_match_table_3_4(ontology):
    for nr, name, post in _reference()["structure_postconditions"]:
        a = next(x for x in ontology if x.number == nr)
        assert a.structure_post == _marks(post), a.id


def test_type_and_goal_match_table_3_1(ontology):
    types = {1: "hand_only", 2: "separation", 3: "release_determined"}
    goals = {"r": "rearrange", "d": "destroy", "t": "take_down", "b": "break", "c": "construct",
             "h": "hide", "d/r": "destroy/rearrange"}
    for row in _reference()["atomic_actions"]:
        a = next(x for x in ontology if x.number == row["nr"])
        assert a.type == types[row["type"]], a.id
        assert a.goal == goals[row["goal"]], a.id


def test_pick_and_place_template_is_fig_3_6(ontology):
    rows = {f"{r.a}-{r.b}": " ".join(r.symbols) for r in ontology.get("put_on_top").rows}
    assert rows == {"hand-main": "N T T T N", "main-primary": "T T N N N",
                    "main-secondary": "N N N T T"}


def test_only_structure_changing_actions_are_intermediate(ontology):
    for a in ontology:
        if a.intermediate:
            assert a.changes_structure, a.id
    assert {a.id for a in ontology.intermediate()} == {
        "put_on_top", "push_on_top", "push_apart", "push_together", "uncover_pick_place",
        "uncover_push", "pour"}


def test_needs_knowledge_flags(ontology):
    # thesis Sec. 3.3.2: stirring and levering need object knowledge; kneading (with cutting
    # and scooping) "on the touching relations level" does not (docs/semantics.md, "Knead")
    assert {a.id for a in ontology if a.needs_knowledge} == {"stir", "lever"}


def test_overlay_merges_fields_by_id(write):
    path = write("mine.yaml", "actions:\n  - id: push\n    structure_pre: {main: [yes, yes, yes]}\n")
    onto = load_ontology([path])
    assert onto.get("push").structure_pre["main"] == {1, 2, 3}
    assert onto.get("push").name == "Push"  # untouched fields stay
    assert load_ontology().get("push").structure_pre["main"] == {1, 2}


def test_overlay_adds_action(write):
    path = write("mine.yaml", "actions:\n" + SLIDE_UNDER)
    onto = load_ontology([path])
    assert len(onto) == 33
    assert onto.get("slide_under").intermediate  # defaults to changes_structure


def test_overlay_new_action_must_be_complete(write):
    path = write("mine.yaml", "actions:\n  - id: wiggle\n    number: 50\n")
    with pytest.raises(InputError, match="lacks field"):
        load_ontology([path])


@pytest.mark.parametrize("text,match", [
    ("actions:\n  - id: push\n    sec: {hand-main: N X N}\n", r"sec.hand-main"),
    ("actions:\n  - id: Push\n", r"id"),
    ("actions:\n  - id: push\n    colour: red\n", r"colour"),
    ("actions: [1, 2]\n", r"actions\[0\]"),
    ("nothing: here\n", r"actions"),
])
def test_schema_errors_name_the_field(write, text, match):
    path = write("bad.yaml", text)
    with pytest.raises(InputError, match=match):
        load_ontology([path])


def test_semantic_errors_are_found(write):
    path = write("bad.yaml", "actions:\n  - id: push\n    sec: {hand-main: T T N, main-main_support: T T T}\n")
    with pytest.raises(InputError, match="hand touches nothing at the start"):
        load_ontology([path])


def test_duplicate_numbers_rejected(write):
    path = write("bad.yaml", "actions:\n  - id: push\n    number: 1\n")
    with pytest.raises(InputError, match="share number 1"):
        load_ontology([path])
