"""The generated PDDL: what the files contain, and that Fast Downward solves them like the native planner."""

from __future__ import annotations

import re

import pytest
from secplan.pddl.compile import compile_domain, compile_problem, domain_pddl, problem_pddl

from secplan.errors import InputError

SCENARIOS = ["push_apple_to_pedestal", "board_onto_plate", "pour_into_bowl", "cut_cucumber"]


def test_domain_has_one_step_schema_per_intermediate_action_and_a_target_per_action(ontology):
    d = compile_domain(ontology)
    steps = sorted(s.name for s in d.actions if not s.is_goal)
    assert steps == sorted(a.id for a in ontology.intermediate())
    assert len([s for s in d.actions if s.is_goal]) == len(ontology)
    text = domain_pddl(d)
    assert text.count("(:action ") == len(d.actions)
    assert ":derived-predicates" in text and "(:derived (settled)" in text
    # balanced parentheses: a reader would reject the file otherwise
    depth = 0
    for ch in re.sub(r";[^\n]*", "", text):
        depth += {"(": 1, ")": -1}.get(ch, 0)
        assert depth >= 0
    assert depth == 0


def test_problem_facts_mirror_the_scene(example, ontology):
    s = example("pour_into_bowl")
    p = compile_problem(s, "pour(bottle, bowl)", ontology)
    assert ("inside", "sauce", "bottle") in p.init and ("absent", "sauce") in p.init
    assert ("touching", "bowl", "red_apple") in p.init and ("touching", "red_apple", "bowl") in p.init
    assert ("support", "table") in p.init and ("target-pour", "bottle", "bowl") in p.init
    text = problem_pddl(p)
    assert "(:goal (and (done) (settled)))" in text


def test_target_that_makes_a_piece_gets_a_fresh_absent_object(example, ontology):
    p = compile_problem(example("cut_cucumber"), "cut(cucumber, knife)", ontology)
    assert p.pieces == ["cucumber_piece1"]
    assert ("absent", "cucumber_piece1") in p.init and ("fresh1", "cucumber_piece1") in p.init


def test_knowledge_rules_add_kind_predicates(example, ontology, knowledge):
    p = compile_problem(example("cut_cucumber"), "cut(cucumber, knife)", ontology, knowledge)
    assert ("kind-cutting_board", "cutting_board") in p.init
    assert ("kind-knife", "knife") in p.init
    assert "kind-cutting_board" in domain_pddl(p.domain)


def test_bad_goal_is_an_input_error(example, ontology):
    with pytest.raises(InputError, match="unknown object"):
        compile_problem(example("cut_cucumber"), "cut(cucumber, sword)", ontology)


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("with_rules", [False, True])
def test_fast_downward_finds_the_native_optimal_length(name, with_rules, example, ontology,
                                                       knowledge, tmp_path):
    pytest.importorskip("up_fast_downward")
    from secplan.pddl.planners import run_planner
    from secplan.pddl.validate import simulate_plan
    from secplan.sec.planner import plan

    scene = example(name)
    kn = knowledge if with_rules else None
    native = plan(scene, scene.goal, ontology, knowledge=kn)
    p = compile_problem(scene, scene.goal, ontology, kn)
    (tmp_path / "d.pddl").write_text(domain_pddl(p.domain))
    (tmp_path / "p.pddl").write_text(problem_pddl(p))
    r = run_planner("fast-downward-opt", tmp_path / "d.pddl", tmp_path / "p.pddl", timeout=120)
    assert r.status == "solved", r.message
    assert r.length == len(native.plan)
    assert simulate_plan(scene, scene.goal, ontology, r.plan, kn).valid
