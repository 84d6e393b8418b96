"""Scoring perceived relations against a known scene (geometry/score.py): no clouds needed."""

from __future__ import annotations

import pytest

from secplan.errors import InputError
from secplan.geometry.score import canonical, load_known, score_relations

SCENE = """\
objects: [table, cup, box, plate, bowl]
supports: [table]
relations: ["box on table", "cup on box", "plate on table", "bowl touches plate", "bowl on table"]
"""


def perceived(relations, objects=("table", "cup", "box", "plate", "bowl")):
    return {"objects": list(objects), "supports": ["table"], "relations": list(relations)}


def test_a_scene_file_gives_its_derived_relations(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE)
    known = load_known(path)
    # "bowl touches plate": both on the table, so beside (levels, docs/scene-format.md)
    assert known.relations == {"box on table", "cup on box", "plate on table", "bowl on table",
                               "bowl beside plate"}
    assert known.supports == ("table",)


def test_the_synth_truth_file_is_read_too(tmp_path):
    path = tmp_path / "truth.yaml"
    path.write_text("seed: 1\nobjects: [table, a, b]\nvisible: [table, a]\nsupports: [table]\n"
                    "relations: ['a on table', 'b beside a']\n")
    known = load_known(path)
    assert known.objects == ("table", "a") and "a beside b" in known.relations


def test_scores_per_kind_list_every_mistake(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE)
    # the box read as standing on the cup (wrong way round: touching is still right),
    # bowl beside plate missed, an invented cup beside plate
    got = ["box on table", "box on cup", "plate on table", "bowl on table", "cup beside plate"]
    s = score_relations(perceived(got), load_known(path))
    on, beside, touching = (s.kinds[k].score for k in ("on", "beside", "touching"))
    assert (on.tp, on.fp, on.fn) == (3, 1, 1)
    assert (beside.tp, beside.fp, beside.fn) == (0, 1, 1)
    assert (touching.tp, touching.fp, touching.fn) == (4, 1, 1)
    assert s.kinds["on"].false_positives == ("box on cup",)
    assert s.kinds["on"].false_negatives == ("cup on box",)
    assert s.overall.score.precision == pytest.approx(3 / 5)
    assert s.overall.score.recall == pytest.approx(3 / 5)
    text = "\n".join(s.lines())
    assert "missed (beside): bowl beside plate" in text
    assert "false positive (on): box on cup" in text
    assert s.status("box on cup") == "fp" and s.status("cup on box") == "fn"
    assert s.status("box on table") == "tp"
    assert s.as_dict()["kinds"]["touching"]["f1"] == pytest.approx(0.8)


def test_objects_missing_from_the_clouds_are_listed_not_scored(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(SCENE)
    s = score_relations(perceived(["box on table", "plate on table", "bowl on table",
                                   "bowl beside plate", "mug on table"],
                                  ("table", "box", "plate", "bowl", "mug")), load_known(path))
    assert s.not_perceived == ("cup",) and s.unknown == ("mug",)
    assert s.overall.score.fp == 0 and s.overall.score.fn == 0  # cup on box: not scored


def test_beside_compares_in_either_order():
    assert canonical(["b beside a", "a on b"]) == {"a beside b", "a on b"}


@pytest.mark.parametrize("text, message", [
    ("seed: 1\nobjects: [a]\nrelations: ['a under b']\n", "expected 'A on B' or 'A beside B'"),
    ("seed: 1\nrelations: oops\n", "needs 'relations:' and 'objects:'"),
    ("objects: [a]\nsupports: [table]\n", "table"),
])
def test_a_bad_known_scene_is_one_line(tmp_path, text, message):
    path = tmp_path / "t.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        load_known(path)
    assert message in str(err.value) and "\n" not in str(err.value)
