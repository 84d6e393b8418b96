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
import re
from collections.abc import Iterator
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


def _ecma_regex(pattern: str) -> re.Pattern[str]:
    """``pattern`` as JSON Schema means it (ECMA-262): ``$`` matches only at the very end.
    Python's ``$`` also matches before a final newline, so ``"put_on_top\\n"`` would pass
    ``^[a-z_]+$`` - a name with a trailing newline accepted silently."""
    if pattern.endswith("$") and not pattern.endswith("\\$"):
        pattern = pattern[:-1] + r"\Z"
    return _compiled(pattern)


@cache
def _compiled(pattern: str) -> re.Pattern[str]:
    return re.compile(pattern)


def _pattern(validator, pattern: str, instance: Any, _schema: dict) -> Iterator[Any]:
    from jsonschema.exceptions import ValidationError

    if validator.is_type(instance, "string") and not _ecma_regex(pattern).search(instance):
        yield ValidationError(f"{instance!r} does not match {pattern!r}")


@cache
def _validator_class() -> Any:
    import jsonschema

    return jsonschema.validators.extend(jsonschema.Draft202012Validator, {"pattern": _pattern})


def validator(kind: str = "actions", document: dict[str, Any] | None = None) -> Any:
    """A Draft 2020-12 validator of ``kind``'s schema (or ``document``) whose ``pattern``
    has JSON Schema's meaning (:func:`_ecma_regex`); every check against a shipped schema
    goes through it, so the loaders, ``ontology lint`` and the tests agree."""
    return _validator_class()(schema(kind) if document is None else document)


def errors(data: Any, kind: str) -> list[str]:
    """The schema errors of a loaded document, one line each (``path: message``)."""
    out = []
    for err in validator(kind).iter_errors(data):
        path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err.absolute_path)
        out.append(f"{path.lstrip('.') or 'document'}: {' '.join(err.message.split())[:200]}")
    return out
