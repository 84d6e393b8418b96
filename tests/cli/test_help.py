"""Help texts: every option described, ``--ontology`` exactly where it acts, and the facts a
user needs (A* is the default, the plan-file format, where Fast Downward's driver is)."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from cli_commands import leaves
from secplan.cli.main import build_parser, main

EX = Path(__file__).resolve().parents[2] / "examples"
BOARD = str(EX / "board_onto_plate.yaml")
#: every command that loads the ontology, with arguments that make it get that far
ONTOLOGY_COMMANDS = {
    "plan": ["plan", BOARD, "-q"],
    "affordance": ["affordance", BOARD, "--main", "plate"],
    "demo": ["demo"],
    "run": ["run", BOARD],
    "validate": ["validate", BOARD, str(EX / "board_onto_plate.plan")],
    "crosscheck": ["crosscheck", BOARD],
    "pddl export": ["pddl", "export", BOARD, "-o", "{out}"],
    "ontology lint": ["ontology", "lint"],
    "ontology show": ["ontology", "show", "push"],
    "ontology table": ["ontology", "table"],
    "ontology list": ["ontology", "list"],
    "ontology diff": ["ontology", "diff", "{ok}"],
    "learn": ["learn", "{ok}"],
    "play": ["play", "--episodes", "1", "-o", "{out}"],
}


LEAVES = dict(leaves(build_parser()))


def _help(capsys, *argv: str) -> str:
    with pytest.raises(SystemExit) as e:
        main([*argv, "--help"])
    assert e.value.code == 0
    return " ".join(capsys.readouterr().out.split())  # argparse wraps lines


def test_every_option_of_every_command_is_described():
    bare = [(cmd, a.option_strings or [a.dest]) for cmd, p in LEAVES.items()
            for a in p._actions if not isinstance(a, argparse._HelpAction) and not a.help]
    assert bare == []


def test_ontology_appears_exactly_where_it_acts(capsys, tmp_path):
    """Where --ontology is offered, a broken overlay is read and refused (exit 2 naming the
    file); everywhere else the flag does not exist."""
    have = {cmd for cmd, p in LEAVES.items()
            if any("--ontology" in a.option_strings for a in p._actions)}
    assert have == set(ONTOLOGY_COMMANDS)
    broken = tmp_path / "broken.yaml"
    broken.write_text("actions:\n  - id: push\n    structure_pree: {}\n")
    ok = tmp_path / "ok.yaml"
    ok.write_text("actions:\n  - id: push\n    name: Shove\n")
    for cmd, argv in ONTOLOGY_COMMANDS.items():
        argv = [a.format(out=tmp_path / "out", ok=ok) for a in argv]
        assert main([*argv, "--ontology", str(broken)]) == 2, cmd
        err = capsys.readouterr().err
        assert "broken.yaml:3:5" in err and err.count("\n") == 1, (cmd, err)
    for cmd in sorted(set(LEAVES) - have):
        assert "--ontology" not in _help(capsys, *cmd.split()), cmd


def test_affordance_help_describes_its_options(capsys):
    text = _help(capsys, "affordance")
    for words in ("SCENE scene file (YAML)", "--main M the object the hand moves",
                  "--primary P the object main separates from",
                  "--secondary S the object main joins",
                  "--knowledge turn on knowledge rules", "--json machine-readable verdicts"):
        assert words in text, words


def test_plan_help_says_astar_is_the_default(capsys):
    text = _help(capsys, "plan")
    assert "with A* (default)" in text
    options = text.split("--search {astar,bfs,greedy,wastar,anytime}")[-1]
    assert options.startswith(" astar: A*") and "found fast (default)" in options[:120]


def test_validate_help_shows_the_plan_format_and_shipped_plans(capsys):
    text = _help(capsys, "validate")
    assert "plan file format" in text
    for words in ("(goal-put_on_top cutting_board plate)", "(goal-ACTION ...)", "(pass-stage",
                  "; a comment", "examples/board_onto_plate.plan"):
        assert words in text, words


def test_pddl_export_help_says_where_fast_downward_is(capsys):
    from secplan.pddl.planners import _driver

    text = _help(capsys, "pddl", "export")
    assert "Fast Downward is not on PATH" in text
    assert str(_driver("fast-downward-opt")) in text  # the very file the planners run


def test_ontology_diff_and_schema_help(capsys):
    text = _help(capsys, "ontology", "diff")
    assert "FIELD: OLD -> NEW" in text and "--json" in text
    text = _help(capsys, "ontology", "schema")
    assert "yaml-language-server" in text and "{actions,scene,knowledge}" in text


def _examples(text: str) -> list[str]:
    """The example lines of a help text: the indented lines under ``examples:`` (or
    ``example:``) up to the first blank line; a line ending in ``\\`` continues."""
    out: list[str] = []
    on = cont = False
    for line in text.splitlines():
        if line.strip() in ("examples:", "example:"):
            on = True
            continue
        if not on:
            continue
        if not line.strip() or not line.startswith(" "):
            break
        if not cont:
            out.append(line.strip())
        cont = line.rstrip().endswith("\\")
    return out


@pytest.mark.parametrize("cmd", sorted(LEAVES))
def test_every_command_has_examples_that_are_secplan_commands(cmd):
    """Every sub-command (enumerated from the parser, plugins included) shows a non-empty
    examples section, and each example is a ``secplan`` command line."""
    lines = _examples(LEAVES[cmd].format_help())
    assert lines, f"{cmd}: no examples in --help"
    assert [ln for ln in lines if ln.split()[0] != "secplan"] == [], cmd


def test_every_writing_command_documents_force():
    """The output rule's ``--force`` is offered, with its help, by every command that
    writes (docs/reliability.md, "Outputs")."""
    from secplan.outputs import FORCE_HELP, output_actions

    writing = [cmd for cmd, p in LEAVES.items() if output_actions(p)]
    assert {"plan", "pddl export", "report", "suite generate", "epf", "evo run",
            "perceive", "run", "geometry synth", "crosscheck", "evo render"} <= set(writing)
    for cmd in writing:
        force = [a for a in LEAVES[cmd]._actions if "--force" in a.option_strings]
        assert len(force) == 1 and force[0].help == FORCE_HELP, cmd
