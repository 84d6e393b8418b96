"""Recipes (thesis Sec. 3.2.5, ``sec/recipes.py``): linting, expansion order, terms, and
``plan --recipe`` on the core's own layer (the symbolic layer: tests/pddl/test_symbolic_recipes.py)."""

from __future__ import annotations


import pytest
from conftest import EXAMPLES
from secplan.sec.recipes import expand, load_recipes, recipe_goal
from secplan.sec.scene import load_scene

from secplan.cli.main import main
from secplan.errors import InputError


def _cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _write(tmp_path, text: str):
    p = tmp_path / "recipes.yaml"
    p.write_text(text)
    return p


def test_shipped_recipes_lint_and_nest_three_levels(ontology):
    rec = load_recipes(ontology=ontology)
    assert rec.depth("prepare_dinner") == 3
    assert rec.depth("cut_fruit") == 1


def test_three_level_expansion_order(ontology, tmp_path):
    rec = load_recipes(_write(tmp_path, """
recipes:
  inner:
    params: [x]
    steps: ["cut(x, knife)", "put_on_top(x_piece1, bowl)"]
  middle:
    params: [y]
    steps:
      - push_apart(y, plate)
      - inner(y)
      - put_on_top(y, plate)
  outer:
    steps:
      - put_on_top(cup, table)
      - middle(apple)
      - middle(pear)
"""), ontology=ontology)
    assert rec.depth("outer") == 3
    steps = [f"{a}({', '.join(t)})" for a, t in expand(rec, "outer")]
    assert steps == ["put_on_top(cup, table)",
                     "push_apart(apple, plate)", "cut(apple, knife)",
                     "put_on_top(apple_piece1, bowl)", "put_on_top(apple, plate)",
                     "push_apart(pear, plate)", "cut(pear, knife)",
                     "put_on_top(pear_piece1, bowl)", "put_on_top(pear, plate)"]


def test_recipe_terms_resolve_by_name_or_single_kind(ontology, tmp_path):
    from secplan.sec.scene import scene_from_dict

    scene = scene_from_dict({"objects": ["table", "fruit1", "knife", "bowl", "mug1", "mug2"],
                             "supports": ["table"], "kinds": {"fruit1": "apple", "mug1": "mug",
                                                              "mug2": "mug"},
                             "relations": ["fruit1 on table", "knife on table", "bowl on table",
                                           "mug1 on table", "mug2 on table"]})
    rec = load_recipes(ontology=ontology)
    assert recipe_goal(rec, "make_fruit_salad(apple)", scene) == \
        "cut(fruit1, knife); put_on_top(fruit1_piece1, bowl)"
    with pytest.raises(InputError, match="kind 'mug' names 2 scene objects"):
        recipe_goal(rec, "make_fruit_salad(mug)", scene)
    with pytest.raises(InputError, match="did you mean 'apple'"):
        recipe_goal(rec, "make_fruit_salad(appel)", scene)


BAD = [
    ("recipes:\n  r:\n    steps: ['cutt(apple, knife)']\n", 3, "unknown action or recipe 'cutt' (did you mean 'cut'?)"),
    ("recipes:\n  r:\n    steps:\n      - cut(apple)\n", 4, "cut takes 2 argument(s)"),
    ("recipes:\n  r:\n    steps: [s(a)]\n  s:\n    params: [x, y]\n    steps: [cut(x, y)]\n", 3,
     "recipe s takes 2 argument(s)"),
    ("recipes:\n  a:\n    steps: [b]\n  b:\n    steps:\n      - cut(x, knife)\n      - a\n", 7,
     "recipe cycle: a -> b -> a"),
    ("recipes:\n  r:\n    steps: [cut(apple, knife)]\n", 3, "quote the step"),
    ("recipes:\n  a:\n    steps: [a]\n", 3, "recipe cycle: a -> a"),
    ("recipes:\n  r:\n    step: ['cut(a, b)']\n", 3, "unknown field 'step' (did you mean 'steps'?)"),
    ("recipes:\n  r:\n    steps: [make_fruit_slad(apple)]\n  make_fruit_salad:\n    params: [f]\n"
     "    steps: [cut(f, knife)]\n", 3, "(did you mean 'make_fruit_salad'?)"),
    ("recipes:\n  cut:\n    steps: [push_apart(a, b)]\n", 2, "has the name of an ontology action"),
]


@pytest.mark.parametrize("text,line,message", BAD)
def test_recipe_lint_errors_exit_2_with_the_line(capsys, tmp_path, text, line, message):
    path = _write(tmp_path, text)
    code, out, err = _cli(capsys, "plan", EXAMPLES / "fruit_salad.yaml", "--recipe", "r",
                          "--recipes", path)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    assert f"{path}:{line}:" in lines[0] and message in lines[0]


def test_unknown_recipe_name_suggests(capsys):
    code, _out, err = _cli(capsys, "plan", EXAMPLES / "fruit_salad.yaml", "--recipe",
                           "prepare_diner")
    assert code == 2 and "did you mean 'prepare_dinner'" in err


def test_recipe_and_goal_together_are_refused(capsys):
    code, _out, err = _cli(capsys, "plan", EXAMPLES / "fruit_salad.yaml", "--recipe",
                           "prepare_dinner", "--goal", "cut(apple, knife)")
    assert code == 2 and "--recipe" in err


def test_recipe_goal_of_the_fruit_salad_scene(ontology):
    scene = load_scene(EXAMPLES / "fruit_salad.yaml")
    assert recipe_goal(load_recipes(ontology=ontology), "prepare_dinner", scene) == scene.goal
