"""Strict data: ambiguous or impossible files are refused, and every command that loads a
file says the same thing about it (the check lives in the loader, not in one command)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from secplan.cli.main import main
from secplan.errors import InputError
from secplan.sec import yamlio
from secplan.sec.scene import load_scene

EX = Path(__file__).resolve().parents[2] / "examples"
BOARD = EX / "board_onto_plate.yaml"
CUC = EX / "cut_cucumber.yaml"

BASE = ("objects: [table, bottle, jar, cup]\nsupports: [table]\n"
        'relations: ["bottle on table", "jar on table", "cup on table"]\n')

SCENES = {
    "two_holders": (BASE + "contains: {bottle: sauce, jar: sauce}\n",
                    r"contains\.jar: 'sauce' is contained in 'bottle' and in 'jar'"),
    "twice_in_one": (BASE + "contains: {bottle: [sauce, sauce]}\n",
                     r"contains\.bottle: 'sauce' is contained twice"),
    "duplicate_key": (BASE + 'relations: ["cup on table"]\n',
                      r":4:1: invalid YAML: duplicate key 'relations' \(first at line 3\)"),
    "duplicate_holder": (BASE + "contains:\n  bottle: sauce\n  bottle: sauce\n",
                         r":6:3: invalid YAML: duplicate key 'bottle' \(first at line 5\)"),
    "newline_name": ('objects: [table, "cup\\n"]\nsupports: [table]\n'
                     'relations: ["cup on table"]\n', r"invalid object name 'cup\\n'"),
    "tab_in_name": ('objects: [table, "cu\\tp"]\nsupports: [table]\nrelations: ["cu\\tp on table"]\n',
                    r"invalid object name"),
    "nan_position": (BASE + "positions: {cup: [.nan, 0, 0]}\n",
                     r"positions\.cup: \[nan, 0\.0, 0\.0\] holds NaN or infinity"),
    "inf_position": (BASE + "positions: {cup: [0, -.inf, 0]}\n", r"holds NaN or infinity"),
    "huge_position": (BASE + "positions: {cup: [0, 1.0e+400, 0]}\n", r"holds NaN or infinity"),
    "negative_size": (BASE + "sizes: {cup: [0.1, -0.1, 0.1]}\n",
                      r"sizes\.cup: .*a size is never negative"),
    "zero_size": (BASE + "sizes: {cup: [0, 0, 0]}\n", r"not zero along every axis"),
}


@pytest.mark.parametrize("name", SCENES)
@pytest.mark.parametrize("command", [
    ["scene", "check", "{s}"], ["scene", "show", "{s}"], ["plan", "{s}", "--goal", "on(cup, jar)"],
    ["affordance", "{s}", "--main", "cup"], ["pddl", "export", "{s}", "--goal", "on(cup, jar)", "-o", "{o}"],
])
def test_every_command_refuses_a_scene_alike(tmp_path, capsys, name, command):
    text, pattern = SCENES[name]
    scene = tmp_path / "s.yaml"
    scene.write_text(text)
    code = main([a.format(s=scene, o=tmp_path / "out") for a in command])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("secplan") and "error: " in err
    assert __import__("re").search(pattern, err), err
    with pytest.raises(InputError) as exc:  # the library says exactly the same
        load_scene(scene)
    assert str(exc.value) in err


def test_a_flat_size_and_finite_positions_load(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(BASE + "positions: {cup: [0.1, 0.2, 0]}\nsizes: {cup: [0.1, 0.1, 0]}\n")
    assert load_scene(scene).sizes["cup"] == [0.1, 0.1, 0.0]


OVERLAYS = {
    "version_2": ("version: 2\nactions: []\n", r":1:10: version: 2 is not supported"),
    "alias_is_an_id": ("actions:\n  - id: put_on_top\n    aliases: [take_down]\n",
                       r"alias 'take_down' is already the id of 'take_down'"),
    "alias_of_another": ("actions:\n  - id: take_down\n    aliases: [pick_and_place]\n",
                         r"alias 'pick_and_place' is already the (name|alias) of 'put_on_top'"),
    "alias_is_relation": ("actions:\n  - id: take_down\n    aliases: [beside]\n",
                          r"alias 'beside' is a relation name"),
    "id_is_relation": ("actions:\n  - id: take_down\n    number: 90\n", None),
    "newline_id": ('actions:\n  - id: "put_on_top\\n"\n', r"'put_on_top\\n' is not a name"),
    "self_binding": ("actions:\n  - id: take_down\n    roles:\n      primary: {rests_on: primary}\n",
                     r"role 'primary' is bound as \{rests_on: primary\}, to its own object"),
    "duplicate_role": ("actions:\n  - id: put_on_top\n    roles: {main: arg, main: arg}\n",
                       r"duplicate key 'main' \(first at line 3, column \d+\)"),
}


def _relation_id_overlay() -> str:
    """A new action named ``on`` (a relation word): a copy of take_down under that id."""
    import yaml

    from secplan.sec.ontology import load_ontology

    raw = dict(load_ontology().get("take_down").raw)
    raw.update(id="on", number=990, name="on", aliases=[])
    return yaml.safe_dump({"actions": [raw]}, sort_keys=False)


@pytest.mark.parametrize("name", OVERLAYS)
def test_lint_and_every_loading_command_agree_on_an_overlay(tmp_path, capsys, name):
    text, pattern = OVERLAYS[name]
    if name == "id_is_relation":
        text, pattern = _relation_id_overlay(), r"on: the id is a relation name"
    overlay = tmp_path / "o.yaml"
    overlay.write_text(text)
    code = main(["ontology", "lint", str(overlay)])
    out, err = capsys.readouterr()
    lint = out + err
    assert code in (1, 2) and __import__("re").search(pattern, lint), lint
    for argv in (["plan", str(BOARD), "-q"], ["affordance", str(BOARD), "--main", "red_apple"],
                 ["pddl", "export", str(BOARD), "-o", str(tmp_path / "out")]):
        code = main([*argv, "--ontology", str(overlay)])
        err = capsys.readouterr().err
        assert code == 2 and err.count("\n") == 1, err
        assert __import__("re").search(pattern, err), err
        message = err.split(": error: ", 1)[1].strip()
        assert message.split(": ", 1)[1] in lint or message.rsplit(": ", 1)[-1] in lint


KNOWLEDGE = {
    "duplicate_rule": ("rules:\n  - {id: r, actions: [cut], kind: knife}\n"
                       "  - {id: r, actions: [cut], kind: knife}\n",
                       r":3:10: rules\[1\]\.id: duplicate rule id 'r' \(first at .*:2:10\)"),
    "newline_rule": ('rules:\n  - {id: "r\\n", actions: [cut], kind: knife}\n',
                     r"invalid rule id 'r\\n'"),
    "newline_action": ('rules:\n  - {id: r, actions: ["cut\\n"], kind: knife}\n',
                       r"actions\[0\]: 'cut\\n' has leading or trailing space"),
    "version_2": ("version: 2\nrules: []\n", r"version: 2 is not supported"),
    "duplicate_field": ("rules:\n  - id: r\n    actions: [cut]\n    kind: knife\n    kind: fork\n",
                        r":5:5: invalid YAML: duplicate key 'kind'"),
}


@pytest.mark.parametrize("name", KNOWLEDGE)
@pytest.mark.parametrize("command", [["plan", str(CUC), "-q"], ["validate", str(CUC),
                                     str(EX / "cut_cucumber_knowledge.plan")],
                                     ["pddl", "export", str(CUC), "-o", "{out}"]])
def test_knowledge_files_are_refused_alike(tmp_path, capsys, name, command):
    text, pattern = KNOWLEDGE[name]
    rules = tmp_path / "k.yaml"
    rules.write_text(text)
    argv = [a.format(out=tmp_path / "out") for a in command] + ["--knowledge-file", str(rules)]
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1, err
    assert __import__("re").search(pattern, err), err


def test_affordance_refuses_one_object_in_two_roles(capsys):
    code = main(["affordance", str(BOARD), "--main", "red_apple", "--secondary", "red_apple"])
    err = capsys.readouterr().err
    assert code == 2 and "--secondary: 'red_apple' is also main" in err
    code = main(["affordance", str(EX / "push_apple_to_pedestal.yaml"), "--main", "green_apple",
                 "--primary", "pedestal", "--secondary", "pedestal"])
    assert code == 2 and "--secondary: 'pedestal' is also primary" in capsys.readouterr().err


@pytest.mark.parametrize("fault", ["drop:table", "push:table", "unreachable:table"])
def test_a_fault_on_a_support_is_refused(capsys, fault):
    code = main(["run", str(BOARD), "--inject", fault])
    err = capsys.readouterr().err
    assert code == 2 and "--inject: " in err and "'table' is a support" in err


def test_an_exponential_recipe_is_refused_at_once(tmp_path, capsys):
    import time

    lines = ["recipes:", "  r0:", "    steps:", "      - put_on_top(red_apple, table)"]
    for i in range(1, 60):
        lines += [f"  r{i}:", "    steps:", f"      - r{i - 1}", f"      - r{i - 1}"]
    recipes = tmp_path / "r.yaml"
    recipes.write_text("\n".join(lines) + "\n")
    t0 = time.perf_counter()
    code = main(["plan", str(BOARD), "--recipes", str(recipes), "--recipe", "r59", "-q"])
    assert time.perf_counter() - t0 < 2
    err = capsys.readouterr().err
    assert code == 2 and "r59 expands to 576,460,752,303,423,488 target actions" in err


def test_a_goal_sequence_is_bounded(capsys):
    goal = "; ".join(["on(red_apple, table)"] * 1001)
    code = main(["plan", str(BOARD), "--goal", goal, "-q"])
    assert code == 2 and "1,001 stages, more than 1,000" in capsys.readouterr().err


@given(st.lists(st.sampled_from(["a", "b", "c", "'a'", "on", "'on'", "1", "'1'"]),
                min_size=1, max_size=6))
@settings(max_examples=60, deadline=None)
def test_duplicate_keys_are_found_by_both_loaders(keys):
    """Whatever the keys, the document loads exactly when no key repeats (as the value it
    constructs to), and both loaders say so alike."""
    text = "".join(f"{k}: {i}\n" for i, k in enumerate(keys))
    # a key is its text, typed: '1' (a string) and 1 (a number) differ, 'on' and on do not
    plain = [(k.strip("'"), k.isdigit()) for k in keys]
    fast = yamlio._parse_fast(text, None)
    try:
        data = yamlio.loads(text, "k.yaml")
    except InputError as exc:
        assert "duplicate key" in str(exc)
        assert len(set(plain)) < len(plain)
        assert fast == (False, None)
        return
    assert len(set(plain)) == len(plain)
    assert fast == (True, data)
