"""The native planner: the thesis scenarios, their variations, limits and ranking."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sec_strategies import scenes_with_goal  # type: ignore[import-not-found]
from secplan.sec.engine import try_action
from secplan.sec.generate import board_tower
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict
from secplan.sec.search import Status
from secplan.sec.state import Analysis

from secplan.errors import InputError


def labels(result):
    return [s.label() for s in result.plan]


# -- the four scenarios of thesis Sec. 3.3.3 ---------------------------------------------------
def test_push_apple_to_pedestal_is_immediate(example, ontology):
    r = plan(example("push_apple_to_pedestal"), "push_together(red_apple, pedestal)", ontology)
    assert labels(r) == ["push_together(red_apple, pedestal)"]
    assert ["pedestal", "red_apple"] in r.to_json()["final"]["beside"]


def test_board_onto_plate_clears_the_board_lower_id_first(example, ontology):
    r = plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology)
    assert labels(r) == ["put_on_top(red_apple, table)", "put_on_top(green_apple, table)",
                         "put_on_top(cutting_board, plate)"]
    assert ["cutting_board", "plate"] in r.to_json()["final"]["on"]


def test_pour_takes_the_apple_out_first(example, ontology):
    r = plan(example("pour_into_bowl"), "pour(bottle, bowl)", ontology)
    assert labels(r) == ["put_on_top(red_apple, table)", "pour(bottle, bowl)"]
    final = r.to_json()["final"]
    assert ["sauce", "bowl"] in final["on"] and final["absent"] == []


def test_cut_is_immediate_on_the_sec_level(example, ontology):
    r = plan(example("cut_cucumber"), "cut(cucumber, knife)", ontology)
    assert labels(r) == ["cut(cucumber, knife)"]
    assert ["cucumber", "cucumber_piece1"] in r.to_json()["final"]["beside"]


def test_cut_with_knowledge_clears_the_board_first(example, ontology, knowledge):
    r = plan(example("cut_cucumber"), "cut(cucumber, knife)", ontology, knowledge=knowledge)
    assert labels(r) == ["put_on_top(green_apple, table)", "put_on_top(cucumber, cutting_board)",
                         "cut(cucumber, knife)"]


def test_astar_and_bfs_agree_on_the_scenarios(example, ontology, knowledge):
    for name in ("push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber"):
        s = example(name)
        for kn in (None, knowledge):
            a = plan(s, s.goal, ontology, knowledge=kn, search="astar")
            b = plan(s, s.goal, ontology, knowledge=kn, search="bfs")
            assert labels(a) == labels(b)
            assert a.expanded <= b.expanded


# -- variations --------------------------------------------------------------------------------
def test_renumbering_changes_which_apple_goes_first(write, ontology):
    from secplan.sec.scene import load_scene

    s = load_scene(write("s.yaml", """
objects: [table, green_apple, red_apple, cutting_board, plate]
supports: [table]
relations: ["red_apple on cutting_board", "green_apple on cutting_board",
            "cutting_board on table", "plate on table"]
"""))
    r = plan(s, "put_on_top(cutting_board, plate)", ontology)
    assert labels(r)[0] == "put_on_top(green_apple, table)"


_tower = board_tower


@pytest.mark.parametrize("height", [1, 2, 3, 4])
def test_deeper_towers_are_unstacked_from_the_top(ontology, height):
    s = scene_from_dict(_tower(height))
    r = plan(s, "put_on_top(board, plate)", ontology)
    assert len(r.plan) == height + 1
    # the top block must go first, and every block leaves the tower exactly once
    moved = [st.args["main"] for st in r.plan[:-1]]
    assert sorted(moved) == sorted(f"block{i}" for i in range(height))
    assert moved[0] == f"block{height - 1}"


def test_clutter_does_not_change_the_plan_length(ontology):
    r = plan(scene_from_dict(_tower(2, clutter=6)), "put_on_top(board, plate)", ontology)
    assert len(r.plan) == 3


def test_blocked_container(ontology):
    s = scene_from_dict({"objects": ["table", "bowl", "lid", "jug"], "supports": ["table"],
                         "relations": ["bowl on table", "lid on bowl", "jug on table"],
                         "contains": {"jug": "milk"}})
    r = plan(s, "pour(jug, bowl)", ontology)
    assert labels(r) == ["put_on_top(lid, table)", "pour(jug, bowl)"]


def test_goal_already_satisfied_in_keyword_form(example, ontology):
    r = plan(example("push_apple_to_pedestal"),
             "push_together(main=red_apple, secondary=pedestal)", ontology)
    assert len(r.plan) == 1


def test_unsolvable_empty_bottle(ontology):
    s = scene_from_dict({"objects": ["table", "bowl", "bottle"], "supports": ["table"],
                         "relations": ["bowl on table", "bottle on table"]})
    r = plan(s, "pour(bottle, bowl)", ontology)
    assert r.status == "unsolvable" and r.plan == []


def test_unsolvable_cut_without_a_board(ontology, knowledge):
    s = scene_from_dict({"objects": ["table", "cucumber", "knife"], "supports": ["table"],
                         "relations": ["cucumber on table", "knife on table"]})
    assert plan(s, "cut(cucumber, knife)", ontology).solved
    r = plan(s, "cut(cucumber, knife)", ontology, knowledge=knowledge)
    assert r.status == "unsolvable"


def test_depth_limit_is_reported(ontology):
    r = plan(scene_from_dict(_tower(4)), "put_on_top(board, plate)", ontology, max_depth=3)
    assert r.status == "limit" and r.limit == "max-depth"


def test_node_limit_is_reported(ontology):
    r = plan(scene_from_dict(_tower(4, clutter=3)), "put_on_top(board, plate)", ontology,
             max_nodes=2, search="bfs")
    assert r.status == "limit" and r.limit == "max-nodes"


def test_all_solutions_are_ranked(example, ontology):
    r = plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology,
             all_solutions=True, max_depth=3, max_solutions=500)
    plans = [r.plan] + r.alternatives
    keys = [(len(p), sum(len(s.changed) for s in p)) for p in plans]
    assert keys == sorted(keys)
    assert labels(r) == ["put_on_top(red_apple, table)", "put_on_top(green_apple, table)",
                         "put_on_top(cutting_board, plate)"]
    assert len(plans) > 2  # other orders and destinations of the apples rank lower


def test_all_solutions_at_the_default_limits_start_with_the_best_plan(example, ontology):
    """With the CLI's defaults (depth 30, 50 plans) the listing holds the 50 best plans, not the
    first 50 a depth-first walk meets (those were 6-9 actions long)."""
    best = plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology)
    r = plan(example("board_onto_plate"), "put_on_top(cutting_board, plate)", ontology,
             all_solutions=True, max_solutions=50)
    assert labels(r) == labels(best)
    plans = [r.plan] + r.alternatives
    assert len(plans) == 50 and r.limit == "max-solutions"
    assert [len(p) for p in plans] == sorted(len(p) for p in plans)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes_with_goal(), st.integers(1, 6))
def test_a_shorter_listing_is_a_prefix_of_a_longer_one(case, k):
    """Best-first listing: the k best plans are the first k of any longer listing, and the
    first is the A* plan."""
    from secplan.sec.ontology import load_ontology

    onto = load_ontology()
    data, goal = case
    s = scene_from_dict(data)
    few = plan(s, goal, onto, all_solutions=True, max_depth=4, max_solutions=k)
    more = plan(s, goal, onto, all_solutions=True, max_depth=4, max_solutions=k + 5)
    key = lambda r: [[st_.label() for st_ in p] for p in ([r.plan] + r.alternatives) if p]  # noqa: E731
    assert key(few) == key(more)[:len(key(few))]
    if few.solved:
        assert labels(few) == labels(plan(s, goal, onto, max_depth=4))


@pytest.mark.parametrize("goal,match", [
    ("put_on_top(table, plate)", "support"),
    ("put_on_top(cutting_board)", "missing secondary"),
    ("put_on_top(cutting_board, plate, table)", "takes 2"),
    ("put_on_top(cutting_bord, plate)", "did you mean 'cutting_board'"),
    ("put_ontop(cutting_board, plate)", "did you mean 'put_on_top'"),
    ("put_on_top(cutting_board, cutting_board)", "both main and secondary"),
    ("put_on_top(main=cutting_board, tertiary=plate)", "no argument role 'tertiary'"),
    ("put_on_top cutting_board plate", "cannot read"),
])
def test_bad_goals(example, ontology, goal, match):
    with pytest.raises(InputError, match=match):
        plan(example("board_onto_plate"), goal, ontology)


# -- properties --------------------------------------------------------------------------------
def _replay(result, scene, ontology):
    """Re-simulate a plan step by step; every step must be applicable."""
    world, state = scene.world, scene.state
    for step in result.plan:
        names = world.all_names(state)
        args = {r: names.index(o) for r, o in step.args.items()}
        out = try_action(step.action, world, state, Analysis(state, world.supports), args)
        assert out.ok, (step.label(), out.denial)
        state = out.state
    return state


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes_with_goal())
def test_astar_returns_the_breadth_first_plan(case):
    from secplan.sec.ontology import load_ontology

    onto = load_ontology()
    data, goal = case
    s = scene_from_dict(data)
    a = plan(s, goal, onto, search="astar", max_depth=5)
    b = plan(s, goal, onto, search="bfs", max_depth=5)
    if a.status != b.status:
        # the heuristic knows static dead ends (a same_support pair naming a support: pushing
        # onto the table) that breadth-first search only meets at its depth limit
        assert (a.status, b.status) == (Status.UNSOLVABLE, Status.LIMIT), goal
        assert a.expanded <= 1
    assert labels(a) == labels(b)
    if a.solved:
        assert a.plan[-1].label() == goal.replace(" ", "").replace(",", ", ")
        final = _replay(a, s, onto)
        assert final == a.final


def test_front_door(example):
    import secplan

    onto = secplan.load_ontology()
    scene = secplan.load_scene(str(__import__("pathlib").Path(__file__).resolve().parents[2]
                                   / "examples" / "board_onto_plate.yaml"))
    result = secplan.plan(scene, "put_on_top(cutting_board, plate)", onto)
    assert len(result.plan) == 3


def test_pour_into_a_bowl_holding_two_things(ontology):
    s = scene_from_dict({"objects": ["table", "bowl", "apple", "pear", "bottle"],
                         "supports": ["table"],
                         "relations": ["bowl on table", "apple on bowl", "pear on bowl",
                                       "apple touches pear", "bottle on table"],
                         "contains": {"bottle": "sauce"}})
    r = plan(s, "pour(bottle, bowl)", ontology)
    assert labels(r) == ["put_on_top(apple, table)", "put_on_top(pear, table)", "pour(bottle, bowl)"]


def test_covered_object_is_uncovered_before_it_is_moved(ontology):
    s = scene_from_dict({"objects": ["table", "cup", "coin", "plate"], "supports": ["table"],
                         "relations": ["cup on table", "plate on table"],
                         "contains": {"cup": "coin"}})
    r = plan(s, "put_on_top(coin, plate)", ontology)
    assert labels(r) == ["uncover_pick_place(cup)", "put_on_top(coin, plate)"]


def test_hiding_is_a_goal_but_not_a_step(ontology):
    s = scene_from_dict({"objects": ["table", "cup", "coin"], "supports": ["table"],
                         "relations": ["cup on table", "coin on table"]})
    r = plan(s, "put_over(cup, coin)", ontology)
    assert labels(r) == ["put_over(cup, coin)"]
    assert r.to_json()["final"]["absent"] == ["coin"]


def test_push_apart_needs_a_neighbour_first(ontology):
    s = scene_from_dict({"objects": ["table", "a", "b"], "supports": ["table"],
                         "relations": ["a on table", "b on table"]})
    r = plan(s, "push_apart(a, b)", ontology)
    assert labels(r) == ["push_together(a, b)", "push_apart(a, b)"]


def test_knowledge_with_clutter_on_the_board(ontology, knowledge):
    s = scene_from_dict({"objects": ["table", "board", "cucumber", "knife", "apple", "pear", "cup"],
                         "supports": ["table"],
                         "relations": ["board on table", "cucumber on table", "knife on table",
                                       "apple on board", "pear on apple", "cup on table"],
                         "kinds": {"board": "cutting_board"}})
    r = plan(s, "cut(cucumber, knife)", ontology, knowledge=knowledge)
    assert labels(r) == ["put_on_top(pear, table)", "put_on_top(apple, table)",
                         "put_on_top(cucumber, board)", "cut(cucumber, knife)"]
