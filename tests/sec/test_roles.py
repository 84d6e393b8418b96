"""Object roles follow the thesis (Sec. 3.2.1, Table 3.2), and pushes keep to their support.

The facts come from tests/data/thesis_tables.yaml (typed from the thesis): the role
definitions by how a role's relation to main changes, and Table 3.2's categories with their
example actions. docs/semantics.md, "Roles" and "Pushes", has the decisions.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest
import yaml
from secplan.sec.affordance import affordance
from secplan.sec.engine import try_action
from secplan.sec.goal import parse_goal
from secplan.sec.ontology import DeprecatedRoleWarning, load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import load_scene, scene_from_dict
from secplan.sec.state import Analysis

from secplan.errors import InputError

DATA = Path(__file__).resolve().parents[1] / "data"
FACTS = yaml.safe_load((DATA / "thesis_tables.yaml").read_text(encoding="utf-8"))

#: Table 3.2 example name -> secplan action id (the thesis's names are aliases)
EXAMPLE_IDS = {"push": "push", "punch": "punch", "flick": "flick", "push apart": "push_apart",
               "cut": "cut", "chop": "chop", "push together": "push_together",
               "push from a to b": "push_from_to", "pick and place": "put_on_top",
               "break off": "break_off", "put on top": "put_on_top", "pick apart": "take_down",
               "pipetting": "fill", "pour": "pour", "drop": "pour"}

#: where secplan's templates do not hold a role Table 3.2's sub-category lists, and why
#: (docs/semantics.md, "Roles"); the test fails when a deviation appears or goes away
DEVIATIONS = {
    ("cut", "primary"): "the part cut off is a new piece that stays beside main (Table 3.4: "
                        "structure 2 after the cut); nothing separates from main",
    ("chop", "primary"): "as cut: the SEC level has no object for the part before it exists",
    ("push_from_to", "primary"): "a and b are places on the support, not objects: Table "
                                 "3.3/3.4 give main structure 1 before and after",
    ("push_from_to", "secondary"): "as primary: place b is not an object",
    ("break_off", "primary"): "the part broken off is a new piece of main (role piece)",
    ("break_off", "secondary"): "the piece lands on the ground (role ground)",
    ("take_down", "secondary"): "the ground under main's pile (role ground) is where main goes: "
                                "Table 3.2's 'primary support == secondary'",
}


def _by_number(ontology, nr):
    return next(a for a in ontology if a.number == nr)


def _role_change(action, role):
    """(first, last) relation of ``role`` to main over the template, or None."""
    for row in action.rows:
        if {row.a, row.b} == {"main", role}:
            return row.first, row.last
    return None


def _table_roles(action) -> set[str]:
    """The roles of ``action`` as Table 3.2 counts them: main, main support (a role bound
    as what main rests on, touching main in every keyframe), primary, secondary, load and
    container."""
    out = {"main"}
    for role, b in action.roles.items():
        if role in ("primary", "secondary", "load", "container"):
            out.add(role)
        if b.kind == "rests_on" and b.of == "main" and _role_change(action, role) is not None \
                and all(s == "T" for row in action.rows if {row.a, row.b} == {"main", role}
                        for s in row.symbols):
            out.add("main_support")
    return out


@pytest.mark.parametrize("nr", range(1, 31))
def test_roles_follow_sec_3_2_1_and_table_3_2(ontology, nr):
    action = _by_number(ontology, nr)
    defs = FACTS["object_roles"]
    # Sec. 3.2.1: a role that starts touching main and ends apart is the primary, one that
    # starts apart and ends touching (or covered by main: A) the secondary - the load
    # excepted, which the thesis defines by its own relations
    for role in action.roles:
        change = _role_change(action, role)
        if role in ("main", "load") or change is None:
            continue
        first, last = change
        if (first, last) == (defs["primary"]["start"], defs["primary"]["end"]):
            assert role == "primary", f"{action.id}: {role} separates from main"
        if first == defs["secondary"]["start"] and last in (defs["secondary"]["end"], "A"):
            assert role == "secondary", f"{action.id}: {role} joins main"
    for role in ("primary", "secondary"):
        if role in action.roles:
            first, last = _role_change(action, role)
            if role == "primary":
                assert (first, last) == ("T", "N"), action.id
            else:
                assert first == "N" and last in ("T", "A"), action.id
    # Table 3.2: an action the table lists as an example has its category, and the roles of
    # its sub-category (deviations named above)
    for cat in FACTS["action_categories"]:
        ids = {EXAMPLE_IDS[e] for e in cat["examples"]}
        if action.id not in ids:
            continue
        assert action.category == cat["category"], action.id
        lacking = {r for r in cat["roles"] if r not in _table_roles(action)}
        assert lacking == {r for (aid, r) in DEVIATIONS if aid == action.id}, action.id


def test_every_deviation_names_a_listed_example():
    listed = {EXAMPLE_IDS[e] for cat in FACTS["action_categories"] for e in cat["examples"]}
    assert {aid for aid, _ in DEVIATIONS} <= listed


def test_push_apart_separates_from_its_primary(ontology):
    a = ontology.get("push_apart")
    assert a.args == ("main", "primary") and a.structure_pre["primary"] == {1, 2, 3}
    assert ontology.get("push_together").args == ("main", "secondary")


# -- deprecated role names --------------------------------------------------------------------
def test_old_role_name_in_an_overlay_warns_and_maps(write):
    path = write("old.yaml", """actions:
  - id: push_apart
    sec:
      hand-main:              N T N
      main-secondary:         T T N
      main-main_support:      T T T
      secondary-main_support: T T T
    structure_pre: {main: [no, yes, no], secondary: [yes, no, no]}
""")
    with pytest.warns(DeprecatedRoleWarning, match="'secondary' is now 'primary'"):
        onto = load_ontology([path])
    a = onto.get("push_apart")
    assert a.structure_pre["primary"] == {1}
    assert {f"{r.a}-{r.b}" for r in a.rows} == {"hand-main", "main-primary", "main-main_support",
                                                "primary-main_support"}


def test_builtin_ontology_uses_no_deprecated_name():
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecatedRoleWarning)
        load_ontology()


def test_old_role_keyword_in_a_goal_warns_and_maps(ontology):
    names = ["table", "a", "b"]
    with pytest.warns(DeprecatedRoleWarning):
        g = parse_goal("push_apart(main=a, secondary=b)", ontology, names)
    assert g.args == {"main": "a", "primary": "b"}
    with pytest.raises(InputError, match="no argument role 'tertiary'"):
        parse_goal("push_apart(main=a, tertiary=b)", ontology, names)


def _touching_scene():
    """A cup touching a box on the table; a pedestal elsewhere (issue 18)."""
    return scene_from_dict({"objects": ["table", "cup", "box", "red_pedestal"],
                            "supports": ["table"],
                            "relations": ["cup on table", "box on table", "red_pedestal on table",
                                          "cup beside box"]}, source="<touching>")


def test_affordance_takes_the_thesis_columns(ontology):
    v = {x.action.id: x for x in affordance(_touching_scene(), ontology, "cup", primary="box",
                                            secondary="red_pedestal")}
    assert v["push_apart"].verdict == "allowed"
    assert v["push_apart"].bindings == [{"main": "cup", "primary": "box"}]
    # the secondary is what main joins: put_on_top's destination, push_together's partner
    assert v["put_on_top"].bindings == [{"main": "cup", "secondary": "red_pedestal"}]
    assert v["push_together"].verdict == "denied"  # the cup is beside the box (structure 2)


def test_affordance_old_secondary_flag_still_means_push_aparts_primary(ontology):
    with pytest.warns(DeprecatedRoleWarning, match="--secondary"):
        v = {x.action.id: x for x in affordance(_touching_scene(), ontology, "cup",
                                                secondary="box")}
    assert v["push_apart"].bindings == [{"main": "cup", "primary": "box"}]


def test_affordance_primary_that_main_does_not_touch_is_denied(ontology):
    v = {x.action.id: x for x in affordance(_touching_scene(), ontology, "cup",
                                            primary="red_pedestal")}
    assert v["push_apart"].verdict == "denied" and v["push_apart"].layer == "layer1"


# -- pushes keep to their support ---------------------------------------------------------------
PUSHES = ["push_apart", "push_together", "push_on_top", "push_over", "uncover_push"]


@pytest.mark.parametrize("aid", PUSHES)
def test_pushes_name_a_same_support_pair(ontology, aid):
    pairs = ontology.get(aid).same_support
    assert pairs and all("main" in p for p in pairs)


def test_push_together_onto_the_support_of_mains_support_is_denied(ontology):
    # cucumber on a cup on the board: the board touches the cup, but lies below it
    s = scene_from_dict({"objects": ["table", "board", "cup", "cucumber"], "supports": ["table"],
                         "relations": ["board on table", "cup on board", "cucumber on cup"]},
                        source="<stack>")
    w, st = s.world, s.state
    a = ontology.get("push_together")
    out = try_action(a, w, st, Analysis(st, w.supports),
                     {"main": s.index("cucumber"), "secondary": s.index("board")})
    assert out.denial is not None and out.denial.layer == "layer2"
    assert "same support" in out.denial.reason
    # beside it on the same support, the push is fine
    s2 = scene_from_dict({"objects": ["table", "board", "cup"], "supports": ["table"],
                          "relations": ["board on table", "cup on table"]}, source="<flat>")
    out2 = try_action(a, s2.world, s2.state, Analysis(s2.state, s2.world.supports),
                      {"main": s2.index("cup"), "secondary": s2.index("board")})
    assert out2.ok


def test_issue_scene_no_longer_pushes_through_the_cup(ontology, knowledge):
    scene = load_scene(DATA / "cup_on_board.yaml")
    r = plan(scene, "cut(cucumber, knife)", ontology, knowledge=knowledge)
    steps = [s.label() for s in r.plan]
    assert steps[-1] == "cut(cucumber, knife)"
    assert not any(s.startswith("push_together(cucumber") for s in steps), steps
    # the board is cleared instead: cup and apple leave it, the cucumber goes onto it
    assert "put_on_top(cucumber, cutting_board)" in steps and len(steps) == 4


def test_lint_names_an_undeclared_same_support_role(write):
    path = write("bad.yaml", "actions:\n  - id: push_together\n    same_support: [[main, other]]\n")
    with pytest.raises(InputError, match="same_support names undeclared role 'other'"):
        load_ontology([path])
