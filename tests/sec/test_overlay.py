"""Overlay merging (docs/ontology.md, "Overlays"): field-deep, lists and scalars replace,
``null`` deletes; the loader and ``ontology lint`` merge by the same rule."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from secplan.errors import InputError
from secplan.sec.affordance import affordance
from secplan.sec.lint import lint_files
from secplan.sec.ontology import MERGED_FIELDS, load_ontology, merge_entry
from secplan.sec.scene import scene_from_dict

#: the plate carries a cup: the plate is in structure 3, which put_on_top's secondary forbids
LOADED_PLATE = scene_from_dict({
    "objects": ["table", "board", "plate", "cup"], "supports": ["table"],
    "relations": ["board on table", "plate on table", "cup on plate"]})


def _put_on_top_verdict(onto) -> str:
    (v,) = [v for v in affordance(LOADED_PLATE, onto, "board", secondary="plate")
            if v.action.id == "put_on_top"]
    return v.verdict


def test_writing_main_keeps_secondary(write):
    """The bug the rule fixes: an overlay that sets structure_pre.main used to drop
    structure_pre.secondary, so put_on_top accepted a loaded secondary."""
    path = write("mine.yaml", "actions:\n  - id: put_on_top\n"
                 "    structure_pre: {main: [yes, yes, yes]}\n")
    onto = load_ontology([path])
    a = onto.get("put_on_top")
    assert a.structure_pre["main"] == {1, 2, 3}
    assert a.structure_pre["secondary"] == {1, 2}  # kept from the built-in
    assert _put_on_top_verdict(load_ontology()) == "denied"
    assert _put_on_top_verdict(onto) == "denied"


def test_null_deletes_a_key(write):
    path = write("mine.yaml", "actions:\n  - id: put_on_top\n    structure_pre: {secondary: null}\n")
    onto = load_ontology([path])
    assert set(onto.get("put_on_top").structure_pre) == {"main"}
    assert _put_on_top_verdict(onto) == "allowed"  # no precondition on the secondary left


def test_sec_rows_merge_and_bindings_replace(write):
    path = write("mine.yaml", """actions:
  - id: put_on_top
    roles: {primary: {rests_on: main}}
    sec:
      main-primary: T T N N N
""")
    a = load_ontology([path], strict=False).get("put_on_top")
    base = load_ontology().get("put_on_top")
    assert (a.roles["primary"].kind, a.roles["primary"].of) == ("rests_on", "main")  # replaced
    assert set(a.roles) == set(base.roles)
    rows = {f"{r.a}-{r.b}": " ".join(r.symbols) for r in a.rows}
    assert rows["main-primary"] == "T T N N N"
    assert rows["hand-main"] == "N T T T N" and rows["main-secondary"] == "N N N T T"


def test_lists_and_scalars_replace(write):
    path = write("mine.yaml", "actions:\n  - id: put_on_top\n    aliases: [stack]\n    name: Stack\n")
    a = load_ontology([path]).get("put_on_top")
    assert a.aliases == ("stack",) and a.name == "Stack"
    assert a.structure_post == load_ontology().get("put_on_top").structure_post


def test_null_on_an_optional_field_restores_its_default(write):
    path = write("mine.yaml", "actions:\n  - id: put_on_top\n    aliases: null\n    intermediate: null\n")
    a = load_ontology([path]).get("put_on_top")
    assert a.aliases == () and a.intermediate is True  # default: changes_structure


def test_a_required_field_cannot_be_deleted(write):
    """null deletes optional fields and keys of the merged mappings only: the schema refuses
    it for a required field, at its line, in the loader and in lint."""
    path = write("mine.yaml", "actions:\n  - id: push\n    number: null\n")
    with pytest.raises(InputError, match=r"mine\.yaml:3:13: actions\[0\]\.number: expected a "
                       r"whole number, got nothing \(null\)"):
        load_ontology([path])
    report = lint_files([str(path)])
    (prob,) = report["files"][0]["problems"]
    assert prob["where"].endswith("mine.yaml:3:13") and "whole number" in prob["message"]


def test_lint_merges_like_the_loader(write):
    """A partial structure_pre is clean in lint, and a deletion that breaks the template is
    found by lint at the overlay's line (the loader's merge, not a replace)."""
    ok = write("ok.yaml", "actions:\n  - id: put_on_top\n    structure_pre: {main: [yes, yes, yes]}\n")
    assert lint_files([str(ok)])["files"][0]["problems"] == []
    bad = write("bad.yaml", "actions:\n  - id: put_on_top\n    roles: {secondary: null}\n")
    problems = lint_files([str(bad)])["files"][0]["problems"]
    assert problems and all(p["where"].startswith(str(bad)) for p in problems)
    assert any("secondary" in p["message"] for p in problems)
    with pytest.raises(InputError, match="secondary"):
        load_ontology([bad])


def test_a_null_in_a_new_action_is_absent(write):
    path = write("mine.yaml", "actions:\n  - id: wiggle\n    number: 50\n    aliases: null\n")
    with pytest.raises(InputError, match="new action 'wiggle' lacks field"):
        load_ontology([path])


keys = st.sampled_from(["a", "b", "c", "d"])
values = st.one_of(st.none(), st.integers(0, 3), st.lists(st.integers(0, 3), max_size=2))
maps = st.dictionaries(keys, values, max_size=4)
fields = st.sampled_from(["number", "args", *MERGED_FIELDS])
entries = st.dictionaries(fields, st.one_of(values, maps), max_size=4)


@given(entries, entries)
def test_merge_rule(base, overlay):
    """The rule as properties: unwritten fields stay; null deletes; a mapping field of
    MERGED_FIELDS merges key by key; every other written value replaces."""
    base = {k: ({kk: vv for kk, vv in v.items() if vv is not None} if isinstance(v, dict) else v)
            for k, v in base.items() if v is not None}  # a loaded base holds no nulls
    out = merge_entry(base, overlay)
    for k, v in base.items():
        if k not in overlay:
            assert out[k] == v
    for k, v in overlay.items():
        if v is None:
            assert k not in out
        elif k in MERGED_FIELDS and isinstance(v, dict):
            old = base.get(k) if isinstance(base.get(k), dict) else {}
            for kk in set(old) | set(v):
                if kk in v and v[kk] is None or kk not in v and kk not in old:
                    assert kk not in out[k]
                elif kk in v:
                    assert out[k][kk] == v[kk]
                else:
                    assert out[k][kk] == old[kk]
        else:
            assert out[k] == v
    assert merge_entry(base, {}) == base and base == merge_entry(None, base)


def test_the_documented_overlay(tmp_path):
    """docs/ontology.md's example overlay lints clean and does what the page says."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "ontology.md").read_text()
    block = text.split("So this overlay", 1)[1].split("```yaml\n", 1)[1].split("```", 1)[0]
    path = tmp_path / "doc.yaml"
    path.write_text(block)
    assert lint_files([str(path)])["files"][0]["problems"] == []
    onto, base = load_ontology([path]), load_ontology()
    cut, put = onto.get("cut"), onto.get("put_on_top")
    assert cut.args == ("main",) and "tool" not in cut.roles and "tool" not in cut.structure_pre
    assert put.structure_pre["main"] == {1, 2, 3}
    assert put.structure_pre["secondary"] == base.get("put_on_top").structure_pre["secondary"]
    assert cut.structure_post == base.get("cut").structure_post
