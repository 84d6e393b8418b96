"""``secplan ontology diff``: what an overlay changes, action by action, field by field."""

from __future__ import annotations

import json

from secplan.cli.main import main
from secplan.sec.ontology import load_ontology
from secplan.sec.ontology_diff import diff_ontologies
from overlay_data import SLIDE_UNDER  # type: ignore[import-not-found]

NEW_ACTION = SLIDE_UNDER


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_text_lists_each_changed_field_old_to_new(capsys, write):
    mine = write("mine.yaml", "actions:\n  - id: put_on_top\n"
                 "    structure_pre: {main: [yes, yes, yes], secondary: null}\n"
                 "    intermediate: false\n" + NEW_ACTION)
    code, out, err = run(capsys, "ontology", "diff", mine)
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert lines[0] == f"~ put_on_top (23) changed at {mine}:2:9"
    assert "    structure_pre.main: [yes, yes, no] -> [yes, yes, yes]" in lines
    assert "    structure_pre.secondary: [yes, yes, no] -> (none)" in lines
    assert "    intermediate: true -> false" in lines
    assert not any("aliases" in ln or "sec." in ln for ln in lines)  # unchanged fields stay out
    assert f"+ slide_under (40) added at {mine}:5:9" in lines
    assert lines[-1] == f"{mine}: 1 added, 1 changed, 0 removed action(s)"


def test_json_and_a_base(capsys, write):
    base = write("base.yaml", "actions:\n  - id: push\n    name: Shove\n")
    mine = write("mine.yaml", "actions:\n  - id: push\n    name: Nudge\n"
                 "    sec: {hand-main: N T T N, main-main_support: T T T T}\n")
    code, out, _ = run(capsys, "ontology", "diff", base, mine, "--json")
    data = json.loads(out)
    assert code == 0 and data["summary"] == {"added": 0, "changed": 1, "removed": 0}
    assert data["old"] == ["ontology/actions.yaml", str(base)]
    assert data["new"] == ["ontology/actions.yaml", str(base), str(mine)]
    (push,) = data["actions"]
    got = {f["field"]: (f["old"], f["new"]) for f in push["fields"]}
    assert got["name"] == ("Shove", "Nudge")  # against the base, not the built-in 'Push'
    assert got["sec.hand-main"] == ("N T N", "N T T N")
    assert set(got) == {"name", "sec.hand-main", "sec.main-main_support"}


def test_values_are_compared_as_loaded(capsys, write):
    """true/false marks equal yes/no; an overlay restating the built-in changes nothing."""
    same = write("same.yaml", "actions:\n  - id: put_on_top\n"
                 "    structure_pre: {main: [true, true, false]}\n    intermediate: true\n")
    code, out, _ = run(capsys, "ontology", "diff", same)
    assert code == 0 and out.splitlines() == [f"{same}: 0 added, 0 changed, 0 removed action(s)"]


def test_removed_actions_are_listed(write):
    """The comparison is symmetric: reversed, an added action is a removed one."""
    mine = write("mine.yaml", "actions:\n" + NEW_ACTION)
    old, new = load_ontology(), load_ontology([mine])
    (added,) = diff_ontologies(old, new)
    (removed,) = diff_ontologies(new, old)
    assert (added["change"], removed["change"]) == ("added", "removed")
    assert added["id"] == removed["id"] == "slide_under"


def test_bad_input(capsys, write, tmp_path):
    code, _, err = run(capsys, "ontology", "diff", tmp_path / "nothing.yaml")
    assert code == 2 and "nothing.yaml: no such file" in err and err.count("\n") == 1
    bad = write("bad.yaml", "actions:\n  - id: push\n    structure_pree: {}\n")
    code, _, err = run(capsys, "ontology", "diff", bad)
    assert code == 2 and "bad.yaml:3:5" in err and "did you mean 'structure_pre'" in err
    code, _, err = run(capsys, "ontology", "diff", bad, bad, bad)
    assert code == 2 and "give [BASE] OVERLAY" in err
