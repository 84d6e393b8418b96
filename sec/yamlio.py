"""Safe YAML reading for every user-facing file (scenes, ontologies, knowledge rules).

Three dangers are handled here, once, for all loaders:

* arbitrary objects: only ``yaml.SafeLoader`` (plain data) is used;
* resource bombs: files above :data:`MAX_BYTES` and documents with more than
  :data:`MAX_ALIASES` alias references ("billion laughs") are refused before they expand;
* YAML 1.1 booleans: a bare ``on``/``off``/``yes``/``no`` *key* becomes ``True``/``False`` in
  PyYAML. Mapping keys are kept as the strings the user typed, so ``on: [...]`` means the
  relation, not a boolean.

Errors are :class:`secplan.errors.InputError` naming ``file:line:column``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from secplan.errors import InputError

MAX_BYTES = 5 * 1024 * 1024
MAX_ALIASES = 1000


class _Loader(yaml.SafeLoader):
    """SafeLoader that counts alias expansions and keeps YAML-1.1 bool keys as strings."""

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self._aliases = 0

    def compose_node(self, parent, index):  # type: ignore[override]
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                mark = self.peek_event().start_mark
                raise yaml.constructor.ConstructorError(
                    None, None, f"more than {MAX_ALIASES} alias references (alias bomb?)", mark
                )
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):  # type: ignore[override]
        # keys written as plain scalars are kept verbatim (no on->True)
        for key_node, _ in node.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.tag == "tag:yaml.org,2002:bool":
                key_node.tag = "tag:yaml.org,2002:str"
        return super().construct_mapping(node, deep=deep)


def loads(text: str, source: str = "<string>") -> Any:
    """Parse YAML text safely; errors name ``source:line:column``."""
    if len(text.encode("utf-8", errors="replace")) > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // (1024 * 1024)} MiB", where=source)
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        problem = exc.problem or exc.context or "invalid YAML"
        raise InputError(f"invalid YAML: {problem}", where=where) from None
    except yaml.YAMLError as exc:
        raise InputError(f"invalid YAML: {exc}", where=source) from None


def load_file(path: str | os.PathLike[str]) -> Any:
    """Read and parse a YAML file safely."""
    p = Path(path)
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise InputError("no such file", where=str(p)) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", where=str(p)) from None
    if p.is_dir():
        raise InputError("is a folder, expected a YAML file", where=str(p))
    if size > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // (1024 * 1024)} MiB", where=str(p))
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", where=str(p)) from None
    return loads(text, source=str(p))


def line_of(path: str, text_key: str) -> str:
    """Best effort ``path:line`` of the first line mentioning ``text_key`` (for messages)."""
    try:
        for i, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
            if text_key in line:
                return f"{path}:{i}"
    except OSError:
        pass
    return path
