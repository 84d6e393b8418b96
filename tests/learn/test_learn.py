"""Segmentation, templates, conditions and ``secplan learn`` on real play traces."""

from __future__ import annotations

from pathlib import Path

import pytest

from secplan.cli.main import main
from secplan.sec.learn.model import learn
from secplan.sec.learn.traces import hand_touches, instances, read_traces
from secplan.sec.ontology import load_ontology

EX = Path(__file__).resolve().parents[2] / "examples"


def test_an_instance_runs_from_hand_free_to_hand_free(traces):
    insts = list(instances(read_traces([traces])))
    assert insts
    for inst in insts:
        assert not hand_touches(inst.frames[0]) and not hand_touches(inst.frames[-1])
        assert all(hand_touches(G) for G in inst.frames[1:-1])


def test_hand_only_templates_are_learned_from_what_was_seen(traces, ontology):
    res = learn(list(instances(read_traces([traces]))), ontology)
    learned = res.ontology()
    assert len(learned) >= 5
    for a in learned:
        hand = [r for r in a.rows if r.a == "hand" and r.b == "main"]
        assert hand and hand[0].symbols[0] == "N" and hand[0].symbols[-1] == "N"
        assert "T" in hand[0].symbols
        # every structure it allows was seen before some successful instance
        assert all(s <= {1, 2, 3} for s in a.structure_pre.values())


def test_learn_writes_an_ontology_that_plans_alone(traces, tmp_path, capsys):
    out = tmp_path / "learned.yaml"
    assert main(["learn", str(traces), "-o", str(out), "--compare"]) == 0
    text = capsys.readouterr().out
    assert "differences from the shipped ontology" in text
    assert main(["ontology", "lint", "--ontology-base", str(out)]) == 0
    assert "no problems" in capsys.readouterr().out
    onto = load_ontology(base=out)
    assert set(onto.actions) < set(load_ontology().actions)  # only what play carried out
    # the learned ontology alone: an action it lacks is unknown to the planner
    missing = sorted(set(load_ontology().actions) - set(onto.actions))
    if missing:
        assert main(["ontology", "show", missing[0], "--ontology-base", str(out)]) == 2
        assert "unknown action" in capsys.readouterr().err


@pytest.mark.parametrize(("line", "message"), [
    ("not json", "not JSON"),
    ('{"supports": ["table"]}', "not a play episode"),
    ('{"supports": ["table"], "attempts": [{"program": [], "frames": [{}]}]}', "a frame needs"),
])
def test_a_bad_trace_line_is_one_line_exit_2(tmp_path, capsys, line, message):
    bad = tmp_path / "bad.jsonl"
    bad.write_text(line + "\n")
    assert main(["learn", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{bad}:1" in err and message in err


def test_plan_with_a_base_that_lacks_the_goal_is_refused(tmp_path, capsys):
    base = tmp_path / "tiny.yaml"
    entry = load_ontology().get("punch").raw
    import yaml

    base.write_text(yaml.safe_dump({"version": 1, "actions": [dict(entry)]}))
    assert main(["plan", str(EX / "board_onto_plate.yaml"), "--ontology-base", str(base)]) == 2
    assert "unknown action" in capsys.readouterr().err


def test_table_3_3_reads_yes_no_either_way(ontology):
    from secplan.sec.learn.compare import table_3_3

    row = [[30, "Grasp", [True, True, False], ["na", "na", "na"]]]
    same = table_3_3(ontology, ontology, row)
    assert same["equal"] == 6
    words = table_3_3(ontology, ontology, [[30, "Grasp", ["yes", "yes", "no"], ["na"] * 3]])
    assert words["equal"] == 6
    wrong = table_3_3(ontology, ontology, [[30, "Grasp", ["no", "yes", "no"], ["na"] * 3]])
    assert wrong["equal"] == 5


def test_a_bad_ontology_base_names_its_line(tmp_path, capsys):
    bad = tmp_path / "base.yaml"
    bad.write_text("version: 1\nactions:\n  - id: punch\n    number: 1\n")
    assert main(["plan", str(EX / "board_onto_plate.yaml"), "--ontology-base", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{bad}:3" in err and "lacks field" in err
