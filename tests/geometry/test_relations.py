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


def test_an_object_whose_lower_part_is_hidden_still_rests_on_the_table():
    # one camera, seed 204: mug4 stands behind crate4, which hides its lower two thirds;
    # nothing visible holds it up, so gravity puts it on the table (docs/geometry.md)
    s = make_scene(204, n_groups=5)
    clouds = {k: v for k, v in observe(s, camera_ring(1, seed=204), seed=204).items() if len(v) >= 30}
    assert float(np.percentile(clouds["mug4"][:, 2], 2.0)) > 0.04  # its foot is out of sight
    p = perceive(clouds)
    true = {r for r in relation_strings(scene_truth(s)) if r.split()[0] in clouds and r.split()[2] in clouds}
    assert "mug4 on table" in p.scene["relations"]
    assert set(p.scene["relations"]) == true


def _grid(n, x0, x1, y0, y1, z):
    g = np.stack(np.meshgrid(np.linspace(x0, x1, n), np.linspace(y0, y1, n)), -1).reshape(-1, 2)
    return np.c_[g, np.full(len(g), z)]


def _cap(centre, r, z_min, n=1500):
    """The part of a sphere above height ``z_min`` (what shows of a ball behind a box)."""
    rng = np.random.default_rng(0)
    v = rng.normal(size=(n * 4, 3))
    v = v / np.linalg.norm(v, axis=1, keepdims=True) * r + np.asarray(centre)
    return v[v[:, 2] >= z_min][:n]


def test_gravity_completion_ignores_the_size_of_a_hidden_gap():
    table = _grid(61, -0.3, 0.3, -0.3, 0.3, 0.0)
    ball = _cap((0.0, 0.0, 0.04), 0.04, 0.055)  # 5.5 cm of the ball hidden below its top
    p = perceive({"table": table, "ball": ball})
    assert p.scene["relations"] == ["ball on table"]
    assert all(e["relation"] == "T" for e in p.scene["esec"])


def _wall(x0, x1, y, z0, z1, n=25):
    """A vertical rectangle at ``y`` from ``x0`` to ``x1``, heights ``z0`` to ``z1``."""
    g = _grid(n, x0, x1, z0, z1, y)
    return g[:, [0, 2, 1]]


def test_an_object_standing_in_a_slot_rests_in_its_holder():
    # a knife block (walls 11 cm high, a 1.2 cm slot between them) and a knife whose blade
    # disappears into the slot: its lowest visible points lie below the block's top
    table = _grid(61, -0.3, 0.3, -0.3, 0.3, 0.0)
    block = np.vstack([_grid(25, -0.05, 0.05, -0.036, -0.006, 0.11), _grid(25, -0.05, 0.05, 0.006, 0.036, 0.11),
                       _wall(-0.05, 0.05, -0.036, 0.0, 0.11)])
    knife = np.vstack([_wall(-0.015, 0.015, -0.001, 0.09, 0.21, 20), _wall(-0.015, 0.015, 0.001, 0.09, 0.21, 20)])
    p = perceive({"table": table, "block": block, "knife": knife})
    assert "knife on block" in p.scene["relations"]
    assert "knife on table" not in p.scene["relations"]


def test_height_evidence_decides_on_and_beside():
    from secplan.geometry.reasoning import PairDirections, prepare_cloud
    from secplan.geometry.relations import classify

    table = prepare_cloud(_grid(41, -0.2, 0.2, -0.2, 0.2, 0.0))
    crate = prepare_cloud(np.vstack([_grid(15, 0.0, 0.06, 0.0, 0.06, 0.06), _wall(0.0, 0.06, 0.0, 0.0, 0.06, 15)]))
    mug_rim = prepare_cloud(_wall(0.0, 0.06, 0.07, 0.045, 0.1, 15))  # its foot hidden behind the crate

    def touching(axis):
        return PairDirections((), np.array([0, 0, 1.0]), 90.0, 0.001, np.asarray(axis, float), 0.001, 0.002, 50)

    sideways = touching([1.0, 0, 0])
    assert classify(sideways, mug_rim, table) == "beside"
    assert classify(sideways, mug_rim, table, b_is_support=True) == "on"  # nothing stands beside a table top
    down = touching([0, 0, -1.0])
    assert classify(down, crate, table) == "on"
    # downward directions, but the mug's lowest points lie below the crate's top: not on it
    assert classify(down, mug_rim, crate) == "beside"


def _disk(centre, r, z, n=400):
    rng = np.random.default_rng(1)
    rho, phi = r * np.sqrt(rng.random(n)), 2 * np.pi * rng.random(n)
    return np.c_[centre[0] + rho * np.cos(phi), centre[1] + rho * np.sin(phi), np.full(n, z)]


@pytest.mark.parametrize("gap, touching", [(0.0, True), (0.02, False)])
def test_a_side_contact_hidden_behind_a_crate_comes_from_the_outlines(gap, touching):
    # the camera (at -y) sees the crate's front and top and only the rim of the mug behind it
    table = _grid(61, -0.3, 0.3, -0.3, 0.3, 0.0)
    crate = np.vstack([_grid(25, 0.0, 0.08, 0.0, 0.08, 0.11), _wall(0.0, 0.08, 0.0, 0.0, 0.11)])
    mug = _disk((0.04, 0.08 + 0.035 + gap), 0.035, 0.08)
    p = perceive({"table": table, "crate": crate, "mug": mug})
    rel = set(p.scene["relations"])
    assert {"crate on table", "mug on table"} <= rel
    assert ("crate beside mug" in rel) == touching
    entry = next(e for e in p.scene["esec"] if (e["a"], e["b"]) == ("crate", "mug"))
    assert entry["relation"] == ("T" if touching else "N")
