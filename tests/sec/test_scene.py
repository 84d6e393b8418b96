"""Scene files: both notations, derived relations, and every kind of bad input."""

from __future__ import annotations

import pytest
from secplan.sec.scene import load_scene, scene_from_dict, scene_to_dict

from secplan.errors import InputError

BOARD_RELATIONS = """
objects: [table, red_apple, green_apple, cutting_board, plate]
supports: [table]
relations:
  - "red_apple on cutting_board"
  - "green_apple on cutting_board"
  - "cutting_board on table"
  - "plate on table"
"""


def test_matrix_and_relations_forms_agree(example, write):
    a = example("board_onto_plate")
    b = load_scene(write("b.yaml", BOARD_RELATIONS))
    assert a.state == b.state
    assert a.relations() == b.relations()


def test_derived_relations_of_the_pour_scene(example):
    rel = example("pour_into_bowl").relations()
    assert rel == {"on": [["bottle", "table"], ["bowl", "table"], ["red_apple", "bowl"]],
                   "beside": [], "absent": ["sauce"]}


def test_beside_is_same_level(example):
    rel = example("push_apple_to_pedestal").relations()
    assert rel["beside"] == [["green_apple", "pedestal"]]


def test_round_trip_through_relations_form(example):
    for name in ("board_onto_plate", "pour_into_bowl", "cut_cucumber"):
        s = example(name)
        again = scene_from_dict(scene_to_dict(s))
        assert again.state == s.state and again.world == s.world


def test_bare_on_key_is_not_a_boolean(write):
    # YAML 1.1 reads a bare `on` key as True; our loader keeps it a string, so the field is
    # reported as unknown instead of silently becoming True
    with pytest.raises(InputError, match="unknown field 'on'"):
        load_scene(write("s.yaml", "objects: [table, cup]\nsupports: [table]\non: [cup, table]\n"))


def test_relation_that_yaml_made_a_mapping(write):
    with pytest.raises(InputError, match=r"relations\[0\]: expected a string"):
        load_scene(write("s.yaml", "objects: [table, cup]\nsupports: [table]\nrelations:\n  - cup: on table\n"))


@pytest.mark.parametrize("body,match", [
    ("objects: [table, a]\nsupports: [table]\nsem:\n  - [0, T]\n  - [N, 1]\n", "not symmetric"),
    ("objects: [table, a]\nsupports: [table]\nsem:\n  - [0, T, N]\n  - [T, 1]\n", "square"),
    ("objects: [table, a]\nsupports: [table]\nsem:\n  - [0, T]\n", "2 objects"),
    ("objects: [table, a]\nsupports: [table]\nsem:\n  - [0, T]\n  - [T, 7]\n", "diagonal holds the object id 1"),
    ("objects: [table, a]\nsupports: [table]\nsem:\n  - [0, X]\n  - [X, 1]\n", "expected T, N or A"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a on tabel']\n", "did you mean 'table'"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a on a']\n", "cannot rest on itself"),
    ("objects: [table, a, b]\nsupports: [table]\nrelations: ['a on b', 'b on a']\n", "touch.* no support"),
    ("objects: [table, a, b]\nsupports: [table]\nrelations: ['a on table', 'b on table', 'a on b']\n", "contradicts"),
    ("objects: [table, a, b]\nsupports: [table]\nrelations: ['a on table', 'b on a', 'a beside b']\n", "contradicts"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['table on a']\n", "support 'table' cannot rest"),
    ("objects: [table, a]\nsupports: []\n", "at least one support"),
    ("objects: [table, a, a]\nsupports: [table]\n", "duplicate"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a under table']\n", "cannot read"),
    ("objects: [table, 'a b']\nsupports: [table]\n", "invalid object name"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nabsent: [a]\n", "absent and cannot touch"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\nsem: []\n", "either 'sem' or 'relations'"),
    ("objects: [table, a]\nsupports: [table]\nrelatons: []\n", "did you mean 'relations'"),
    ("- just\n- a list\n", "must be a mapping"),
    ("objects: [table, a]\nsupports: [table]\nrelations: ['a on table']\npositions: {a: [1, 2]}\n", "three numbers"),
])
def test_bad_scenes_name_the_problem(write, body, match):
    with pytest.raises(InputError, match=match):
        load_scene(write("bad.yaml", body))


def test_malformed_yaml_gives_line_and_column(write):
    p = write("bad.yaml", "objects: [table, a\nsupports: [table]\n")
    with pytest.raises(InputError) as err:
        load_scene(p)
    assert f"{p}:" in str(err.value) and "invalid YAML" in str(err.value)
    assert str(err.value).split(":")[1].isdigit()


def test_alias_bomb_is_refused(write):
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        prev = f"*a{i - 1}"
        lines.append(f"a{i}: &a{i} [{', '.join([prev] * 10)}]")
    with pytest.raises(InputError, match="alias"):
        load_scene(write("bomb.yaml", "\n".join(lines) + "\n"))


def test_huge_file_is_refused(write):
    p = write("huge.yaml", "objects: [table]\n" + "#" * (6 * 1024 * 1024) + "\n")
    with pytest.raises(InputError, match="larger than"):
        load_scene(p)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        load_scene(tmp_path / "nope.yaml")


def test_contains_hides_the_content(write):
    s = load_scene(write("s.yaml", "objects: [table, bottle]\nsupports: [table]\n"
                                   "relations: ['bottle on table']\ncontains: {bottle: sauce}\n"))
    assert s.names == ["table", "bottle", "sauce"]
    assert s.relations()["absent"] == ["sauce"]


def test_kinds_default_to_names(write):
    s = load_scene(write("s.yaml", "objects: [table, board_1]\nsupports: [table]\n"
                                   "relations: ['board_1 on table']\nkinds: {board_1: cutting_board}\n"))
    assert s.world.kinds == ("table", "cutting_board")
