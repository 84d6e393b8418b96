"""Point clouds -> scene file: touching, on/beside, support plane, ESEC poses, core format."""

import numpy as np
import pytest
import yaml

pytest.importorskip("open3d")

from secplan.geometry.ground_truth import relation_strings, scene_truth
from secplan.geometry.relations import dump_scene, perceive
from secplan.geometry.synthetic import camera_ring, make_scene, observe

from secplan.errors import InputError


def _seen(seed, groups, views=1):
    s = make_scene(seed, groups=groups)
    return s, observe(s, camera_ring(views, seed=seed), seed=seed)


@pytest.mark.parametrize("seed, groups", [(1, ["tower", "plate"]), (2, ["knife_on_board", "single", "near"])])
def test_relations_match_the_exact_geometry(seed, groups):
    s, clouds = _seen(seed, groups)
    p = perceive(clouds)
    assert p.scene["supports"] == ["table"]  # found by RANSAC: nobody named it
    assert set(p.scene["relations"]) == relation_strings(scene_truth(s))
    assert p.warnings == []


def test_esec_entries_cover_both_orders_with_unit_vectors():
    _, clouds = _seen(1, ["tower"])
    p = perceive(clouds)
    pairs = {(e["a"], e["b"]): e for e in p.scene["esec"]}
    for (a, b), e in pairs.items():
        assert (b, a) in pairs and e["relation"] == pairs[(b, a)]["relation"]
        assert e["relation"] in ("T", "N")
        for c in e["blocked"]:
            assert np.linalg.norm(c["direction"]) == pytest.approx(1.0, abs=1e-3)
        assert np.linalg.norm(e["free"]) == pytest.approx(1.0, abs=1e-3)
    ontable = [e for (a, b), e in pairs.items() if b == "table" and e["relation"] == "T"]
    assert ontable and all(e["free"][2] > 0.5 for e in ontable)


def test_yaml_quotes_relations_and_the_core_loads_it(tmp_path):
    _, clouds = _seen(1, ["plate"])
    text = perceive(clouds).to_yaml()
    assert all(line.startswith('- "') for line in text.split("relations:\n")[1].splitlines()[:2])
    data = yaml.safe_load(text)
    assert all(isinstance(r, str) and " on " in r or " beside " in r for r in data["relations"])
    scene_mod = pytest.importorskip("secplan.sec.scene")
    (tmp_path / "scene.yaml").write_text(text)
    loaded = scene_mod.load_scene(tmp_path / "scene.yaml")
    assert sorted(loaded.names) == sorted(data["objects"])


def test_named_supports_and_errors():
    _, clouds = _seen(3, ["single"])
    p = perceive(clouds, supports=["table"])
    assert p.scene["objects"][0] == "table"
    with pytest.raises(InputError, match="supports: 'shelf' not among"):
        perceive(clouds, supports=["shelf"])
    no_table = {k: v for k, v in clouds.items() if k != "table"}
    with pytest.raises(InputError, match="no support plane found"):
        perceive(no_table)
    with pytest.raises(InputError, match="object name '2cups'"):
        perceive({"2cups": clouds["table"]})
    with pytest.raises(InputError, match="radius"):
        perceive(clouds, radius=-1)


def test_support_plane_from_background_points():
    s, clouds = _seen(4, ["tower"])
    bg = clouds.pop("table")
    p = perceive(clouds, background=bg)
    assert p.scene["supports"] == ["table"]
    assert set(p.scene["relations"]) == relation_strings(scene_truth(s))


def test_dump_scene_is_plain_yaml():
    text = dump_scene({"objects": ["a", "b"], "supports": ["b"], "relations": ["a on b"]})
    assert yaml.safe_load(text)["relations"] == ["a on b"] and '"a on b"' in text
