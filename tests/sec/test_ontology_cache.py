"""The built-in ontology's cache (secplan.cache): a hit spares the parse and the schema check,
anything changed is a miss, an error is always found in the files themselves."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from secplan import cache
from secplan.errors import InputError
from secplan.sec import ontology, yamlio

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENV, str(folder))
    return folder


def _ids(onto) -> list[str]:
    return [a.id for a in onto]


def test_a_second_load_comes_from_the_cache(cache_dir, monkeypatch):
    first = ontology.load_ontology()
    (entry,) = cache_dir.iterdir()
    assert entry.name.startswith("ontology-") and entry.suffix == ".json"

    def no_parse(*args, **kwargs):
        raise AssertionError("parsed although cached")

    monkeypatch.setattr(yamlio, "loads", no_parse)
    monkeypatch.setattr(ontology, "schema_problems", no_parse)
    second = ontology.load_ontology()
    assert _ids(second) == _ids(first)
    assert [a.raw for a in second] == [a.raw for a in first]
    assert [a.source for a in second] == [a.source for a in first]


def test_a_damaged_entry_is_read_again_from_the_file(cache_dir):
    expected = _ids(ontology.load_ontology())
    (entry,) = cache_dir.iterdir()
    for damage in ("{not json", json.dumps({"actions": "nope"}), ""):
        entry.write_text(damage)
        assert _ids(ontology.load_ontology()) == expected
    assert json.loads(entry.read_text())["actions"]  # written again


def test_an_empty_setting_turns_the_cache_off(tmp_path, monkeypatch):
    monkeypatch.setenv(cache.ENV, "")
    monkeypatch.chdir(tmp_path)
    assert cache.folder() is None
    ontology.load_ontology()
    assert list(tmp_path.iterdir()) == []


def test_a_cache_that_cannot_be_written_is_no_error(tmp_path, monkeypatch):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    monkeypatch.setenv(cache.ENV, str(blocker / "cache"))
    assert len(ontology.load_ontology()) > 0


def test_the_key_changes_with_every_input():
    keys = {cache.key("ontology", "a", "b"), cache.key("ontology", "a", "c"),
            cache.key("ontology", "ab", ""), cache.key("other", "a", "b")}
    assert len(keys) == 4


def test_a_broken_builtin_is_reported_with_its_line_and_not_cached(cache_dir, tmp_path,
                                                                     monkeypatch):
    shipped = tmp_path / "shipped"
    shipped.mkdir()
    shutil.copy(ROOT / "ontology" / "actions.schema.json", shipped)
    text = (ROOT / "ontology" / "actions.yaml").read_text(encoding="utf-8")
    assert text.count("number: 1\n") == 1
    (shipped / "actions.yaml").write_text(text.replace("number: 1\n", "number: one\n"))
    monkeypatch.setattr(ontology.resources, "files", lambda package: shipped)
    with pytest.raises(InputError) as exc:
        ontology.load_ontology()
    line = text[:text.index("number: 1\n")].count("\n") + 1
    assert str(exc.value).startswith(f"ontology/actions.yaml:{line}:")
    assert "number" in str(exc.value)
    assert not cache_dir.exists() or list(cache_dir.iterdir()) == []
