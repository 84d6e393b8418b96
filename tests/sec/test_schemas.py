"""The shipped JSON Schemas (ontology/*.schema.json) agree with the loaders.

The scene and knowledge loaders check by hand; the schemas serve editors. They must never
refuse a file a loader accepts (every shipped example, every corpus file that loads, mutated
examples that still load), and every structural refusal of a loader - a wrong type, a
missing field, a malformed name, relation or SEM entry - must be a schema error too. What only
the whole file decides (an unknown object, a floating object, an asymmetric SEM) is the
loader's alone. Every field of every schema has a description (editors' hover help).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from secplan.errors import InputError
from secplan.sec import yamlio
from secplan.sec.goal import parse_goal_spec
from secplan.sec.knowledge import load_knowledge
from secplan.sec.ontology import load_ontology
from secplan.sec.scene import load_scene
from secplan.sec.schemas import SCHEMAS, errors, schema, schema_path

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "tests" / "bad_input" / "cases"
EXAMPLES = sorted((ROOT / "examples").glob("*.yaml"))
CORPUS_SCENES = sorted(CASES.glob("*/scene.yaml"))
CORPUS_RULES = sorted(CASES.glob("*/rules.yaml"))
#: loader refusals that need the whole file (references, shape against the object count)
SEMANTIC = re.compile(r"unknown object|duplicate name|cannot contain itself|cannot rest on|"
                      r"is absent and cannot|not symmetric|the diagonal holds|rows for \d+ objects|"
                      r"sem row \d+: \d+ entries|touch\(es\) no support|contradicts the scene|"
                      r"unknown action|has no role|"
                      # across fields or beyond JSON (NaN): the loaders say it, a schema cannot
                      r"is contained (in|twice)|NaN or infinity|not zero along every axis|"
                      r"never negative|duplicate rule id")


def _fields(node, path=""):
    """Every property schema of a schema document, with its JSON path."""
    if isinstance(node, dict):
        for name, sub in node.get("properties", {}).items():
            yield f"{path}.{name}", sub
        for key, sub in node.items():
            if isinstance(sub, (dict, list)):
                yield from _fields(sub, f"{path}/{key}")
    elif isinstance(node, list):
        for i, sub in enumerate(node):
            yield from _fields(sub, f"{path}[{i}]")


@pytest.mark.parametrize("kind", sorted(SCHEMAS))
def test_every_field_has_a_description(kind):
    """Every property has a description, its own or (a $ref) its definition's."""
    doc = schema(kind)
    assert doc.get("description")
    fields = list(_fields(doc))
    assert len(fields) >= 5

    def described(sub: dict) -> bool:
        if sub.get("description"):
            return True
        ref = sub.get("$ref", "")
        return bool(ref) and bool(doc["$defs"][ref.rsplit("/", 1)[1]].get("description"))

    missing = [p for p, sub in fields if not described(sub)]
    assert missing == [], f"{kind}: fields without a description: {missing}"


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_examples_pass_the_scene_schema(path):
    load_scene(path)
    assert errors(yamlio.load_file(path), "scene") == []


def test_shipped_ontology_and_rules_pass_their_schemas():
    assert errors(yamlio.load_file(ROOT / "ontology" / "actions.yaml"), "actions") == []
    assert errors(yamlio.load_file(ROOT / "ontology" / "knowledge.yaml"), "knowledge") == []


def _scene_verdict(path: Path) -> str | None:
    """None when the scene loads (and its goal parses), else the loader's message."""
    try:
        scene = load_scene(path)
        if scene.goal:
            parse_goal_spec(scene.goal, load_ontology(), scene.names)
    except InputError as exc:
        return str(exc)
    return None


def _rules_verdict(path: Path) -> str | None:
    try:
        load_knowledge(path, ontology=load_ontology())
    except InputError as exc:
        return str(exc)
    return None


@pytest.mark.parametrize("kind,paths,verdict", [
    ("scene", CORPUS_SCENES, _scene_verdict), ("knowledge", CORPUS_RULES, _rules_verdict)])
def test_the_corpus_agrees_with_the_schema(kind, paths, verdict):
    """Corpus files: loaded -> schema-valid; refused for their structure -> schema errors."""
    counts = {"accepted": 0, "structural": 0, "semantic": 0}
    for path in paths:
        try:
            data = yamlio.load_file(path)
        except InputError:
            continue  # not YAML (bombs, binary, ...): nothing for a schema to say
        message = verdict(path)
        found = errors(data, kind)
        if message is None:
            counts["accepted"] += 1
            assert found == [], f"{path.parent.name}: loads, but the schema says {found}"
        elif SEMANTIC.search(message):
            counts["semantic"] += 1
        else:
            counts["structural"] += 1
            assert found, f"{path.parent.name}: the loader refuses it ({message}), the schema not"
    assert counts["structural"] >= 8 and counts["semantic"] >= 2, counts


def test_generated_suite_scenes_pass(tmp_path):
    """The scenes 'secplan suite generate' writes (every family) pass the scene schema."""
    from secplan.cli.main import main

    assert main(["suite", "generate", "--n", "9", "--seed", "3", "-o", str(tmp_path)]) == 0
    scenes = [p for p in tmp_path.glob("*.yaml") if p.name != "suite.yaml"]
    assert len(scenes) == 9
    for p in scenes:
        assert errors(yamlio.load_file(p), "scene") == [], p.name


FUZZ = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _mutants(path: Path):
    import sys

    sys.path.insert(0, str(ROOT / "tests" / "bad_input"))
    from test_fuzz import mutated

    return mutated(path.read_bytes())


@FUZZ
@given(_mutants(ROOT / "examples" / "cut_cucumber.yaml"))
def test_mutated_scenes_that_load_pass_the_schema(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("fuzz") / "scene.yaml"
    p.write_bytes(data)
    if _scene_verdict(p) is None:
        assert errors(yamlio.load_file(p), "scene") == []


@FUZZ
@given(_mutants(ROOT / "ontology" / "knowledge.yaml"))
def test_mutated_rules_that_load_pass_the_schema(tmp_path_factory, data):
    p = tmp_path_factory.mktemp("fuzz") / "rules.yaml"
    p.write_bytes(data)
    if _rules_verdict(p) is None:
        assert errors(yamlio.load_file(p), "knowledge") == []


@pytest.mark.parametrize("kind", sorted(SCHEMAS))
def test_schema_print(capsys, kind):
    from secplan.cli.main import main

    assert main(["ontology", "schema", kind, "--print"]) == 0
    assert json.loads(capsys.readouterr().out) == schema(kind)
    assert main(["ontology", "schema", kind]) == 0
    assert capsys.readouterr().out.strip() == str(schema_path(kind))


def test_schema_print_defaults_to_actions(capsys):
    from secplan.cli.main import main

    assert main(["ontology", "schema", "--print"]) == 0
    assert json.loads(capsys.readouterr().out)["title"] == "secplan action ontology"
