"""The editor's server side: lint with the core's messages, atomic save, backup, conflicts."""

from __future__ import annotations

import os
from pathlib import Path

from secplan.sec.lint import lint_files
from secplan.studio.files import save, version_of
from secplan.studio.lint import Linter, entries

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "ontology" / "actions.yaml"


def _cli_lines(path: Path, shown: str) -> list[str]:
    """What ``secplan ontology lint PATH`` prints per problem, with the file named ``shown``."""
    report = lint_files([str(path)])
    return [f"{p['where']}: {p['message']}".replace(str(path), shown)
            for f in report["files"] for p in f["problems"]]


def _typo(text: str) -> str:
    """The shipped ontology with a misspelt field in put_on_top's entry."""
    start = text.index("  - id: put_on_top")
    k = text.index("    structure_post:", start)
    return text[:k] + "    structure_psot:" + text[k + len("    structure_post:"):]


def test_quick_and_full_lint_give_the_cli_s_messages_for_a_typo(tmp_path):
    text = _typo(SHIPPED.read_text())
    f = tmp_path / "actions.yaml"
    f.write_text(text)
    want = _cli_lines(f, "ontology/actions.yaml")
    assert want and any("structure_psot" in w for w in want)
    linter = Linter()
    try:
        quick = linter.lint(text, "ontology/actions.yaml", "ontology", quick=True)
        full = linter.lint(text, "ontology/actions.yaml", "ontology", quick=False)
    finally:
        linter.close()
    assert [f"{p.where}: {p.message}" for p in full] == want
    assert [f"{p.where}: {p.message}" for p in quick] == want
    line = text[:text.index("structure_psot")].count("\n") + 1
    assert any(p.line == line for p in quick)


def test_quick_lint_reuses_unchanged_entries_and_shifts_their_lines():
    text = SHIPPED.read_text()
    linter = Linter()
    try:
        assert linter.lint(text, "a.yaml", "ontology") == []
        bad = _typo(text)
        # one line more before the typo: the problem moves down one line
        shifted = bad.replace("actions:\n", "actions:\n  # a new comment\n", 1)
        p1 = linter.lint(bad, "a.yaml", "ontology")
        p2 = linter.lint(shifted, "a.yaml", "ontology")
    finally:
        linter.close()
    assert len(p1) == len(p2) == 1 and p2[0].line == p1[0].line + 1
    assert p2[0].where == f"a.yaml:{p2[0].line}:{p2[0].column}"


def test_whole_file_checks_are_the_full_pass(tmp_path):
    text = "actions:\n  - id: push_apart\n    name: A\n  - id: push_apart\n    name: B\n"
    f = tmp_path / "o.yaml"
    f.write_text(text)
    linter = Linter()
    try:
        full = linter.lint(text, "o.yaml", "ontology", quick=False)
    finally:
        linter.close()
    assert [f"{p.where}: {p.message}" for p in full] == _cli_lines(f, "o.yaml")
    assert any("duplicate id" in p.message for p in full)


def test_a_scene_is_linted_by_the_scene_loader():
    text = (ROOT / "examples" / "board_onto_plate.yaml").read_text()
    linter = Linter()
    try:
        assert linter.lint(text, "s.yaml", "scene") == []
        bad = linter.lint(text.replace("[0, N, N, T, T]", "[0, N, N, T, X]"), "s.yaml", "scene")
    finally:
        linter.close()
    assert len(bad) == 1 and bad[0].where.startswith("s.yaml:") and bad[0].line == 8


def test_entries_split_the_actions_list():
    lines = ["version: 1", "actions:", "  # c", "  - id: a", "    x: 1", "  - id: b", "other: 2"]
    assert entries(lines) == (3, [(3, 5), (5, 6)])
    assert entries(["objects: [a]"]) is None


def test_save_is_atomic_keeps_a_backup_and_refuses_a_changed_file(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("objects: [a]\n")
    opened = version_of("objects: [a]\n")
    inode = os.stat(f).st_ino
    res = save(f, "s.yaml", "objects: [a, b]\n", opened)
    assert res.saved and f.read_text() == "objects: [a, b]\n"
    assert os.stat(f).st_ino != inode  # replaced by a rename, not written in place
    assert (tmp_path / "s.yaml.bak").read_text() == "objects: [a]\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml", "s.yaml.bak"]
    # the editor still has the first version: the file changed since, so it is refused
    conflict = save(f, "s.yaml", "objects: [c]\n", opened)
    assert not conflict.saved and f.read_text() == "objects: [a, b]\n"
    assert "-objects: [a, b]" in conflict.diff and "+objects: [c]" in conflict.diff
    forced = save(f, "s.yaml", "objects: [c]\n", opened, force=True)
    assert forced.saved and f.read_text() == "objects: [c]\n"


def test_save_over_http_conflict_and_success(client, studio_root):
    d = client.get("/api/file", params={"path": "kitchen_tray.yaml"}).json()
    (studio_root / "kitchen_tray.yaml").write_text(d["text"] + "# changed elsewhere\n")
    r = client.post("/api/save", json={"path": "kitchen_tray.yaml", "text": d["text"],
                                       "version": d["version"]})
    assert r.status_code == 409 and "-# changed elsewhere" in r.json()["diff"]
    r = client.post("/api/save", json={"path": "kitchen_tray.yaml", "text": d["text"],
                                       "version": d["version"], "force": True})
    assert r.status_code == 200 and r.json()["backup"] == "kitchen_tray.yaml.bak"
    assert (studio_root / "kitchen_tray.yaml").read_text() == d["text"]


def test_views_answer_for_every_example_scene(client):
    for f in client.get("/api/files").json()["files"]:
        if f["kind"] != "scene" or f["path"] == "escape.yaml":
            continue
        for view in ("/view/scene", "/view/plan"):
            r = client.get(view, params={"path": f["path"]})
            assert r.status_code == 200 and "Traceback" not in r.text, (view, f)
