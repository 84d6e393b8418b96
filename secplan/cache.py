"""An on-disk cache of data derived from files, keyed on the files' content.

One thing is kept here: the built-in ontology, parsed and checked against its JSON Schema
(:func:`secplan.sec.ontology.load_ontology`), which spares every ``secplan`` command the
schema check (jsonschema's import and run, about 0.1 s). An entry is a JSON file named by
the SHA-256 of everything it was derived from - the texts, the kind of entry and
:data:`FORMAT` - so an edited file or schema is a miss, never a stale hit; only data that
passed every check is stored, so an error is always found and reported from the files
themselves.

The folder: ``$SECPLAN_CACHE_DIR``, else ``$XDG_CACHE_HOME/secplan``, else
``~/.cache/secplan``; ``SECPLAN_CACHE_DIR=`` (empty) turns the cache off. A cache that
cannot be read or written is skipped without a word: it only ever saves time.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Any

#: bump when what an entry holds changes meaning (how YAML is read, what an entry stores)
FORMAT = 1
ENV = "SECPLAN_CACHE_DIR"


def folder() -> Path | None:
    """The cache folder, or None when ``SECPLAN_CACHE_DIR`` is set empty (cache off)."""
    env = os.environ.get(ENV)
    if env is not None:
        return Path(env) if env else None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "secplan"


def key(kind: str, *texts: str) -> str:
    """The entry name for data of ``kind`` derived from ``texts``."""
    h = hashlib.sha256(f"{kind}\0{FORMAT}".encode())
    for text in texts:
        data = text.encode("utf-8", errors="surrogatepass")
        h.update(b"\0%d\0" % len(data))
        h.update(data)
    return f"{kind}-{h.hexdigest()[:32]}.json"


def load(name: str) -> Any:
    """The data stored as ``name``, or None (no cache, no entry, an unreadable entry)."""
    where = folder()
    if where is None:
        return None
    try:
        return json.loads((where / name).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def save(name: str, data: Any) -> None:
    """Store ``data`` as ``name`` (atomically), unless JSON would not give it back equal."""
    where = folder()
    if where is None:
        return
    text = json.dumps(data, separators=(",", ":"))
    if json.loads(text) != data:  # e.g. non-string keys or tuples: not worth an entry
        return
    try:
        from secplan.atomic import write_text

        write_text(where / name, text)
    except Exception:  # noqa: BLE001 - a cache that cannot be written is no error
        pass
