"""The JSON Schemas shipped with secplan: action ontologies, scene files, knowledge rules.

The schemas serve editors (``# yaml-language-server: $schema=...``: hover help from every
field's ``description``, checks while typing) and ``secplan ontology schema``. The action
ontology's schema is also what :mod:`secplan.sec.ontology` validates with; the scene and
knowledge loaders check by hand (their messages name lines and suggest names), and the tests
hold the schemas to them: every shipped and test file the loaders accept passes its schema,
and every structural refusal of the loaders is a schema error too
(tests/sec/test_schemas.py).
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from secplan.errors import InputError

#: schema kind -> file in ontology/
SCHEMAS = {"actions": "actions.schema.json", "scene": "scene.schema.json",
           "knowledge": "knowledge.schema.json"}


def schema_path(kind: str = "actions") -> Path:
    """Path of the shipped schema of ``kind`` (actions, scene or knowledge)."""
    if kind not in SCHEMAS:
        raise InputError(f"unknown schema {kind!r}; choose {', '.join(SCHEMAS)}")
    return Path(str(resources.files("secplan.ontology").joinpath(SCHEMAS[kind])))


@cache
def schema(kind: str = "actions") -> dict[str, Any]:
    """The parsed schema of ``kind``."""
    return json.loads(schema_path(kind).read_text(encoding="utf-8"))


def errors(data: Any, kind: str) -> list[str]:
    """The schema errors of a loaded document, one line each (``path: message``)."""
    import jsonschema

    out = []
    for err in jsonschema.Draft202012Validator(schema(kind)).iter_errors(data):
        path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err.absolute_path)
        out.append(f"{path.lstrip('.') or 'document'}: {' '.join(err.message.split())[:200]}")
    return out
