"""Opening and saving the files the studio edits: versions, backups, changed-on-disk refusal.

A file is opened with its *version* (the SHA-256 of its bytes). Saving sends the version the
editor started from; when the file on disk no longer has it (someone else saved it, a
``git checkout``), the save is refused with a unified diff from the disk's text to the
editor's, and the user may save again with ``force``. A save first keeps the old text as
``NAME.bak`` beside the file, then replaces the file atomically (:mod:`secplan.atomic`): a
reader never sees half a file, and a failed write leaves the old one.

The studio's purpose is to edit the files it is given, so unlike the batch commands
(:mod:`secplan.outputs`: no command writes over its input) it writes over the file the user
saves - only that one, only on the user's save, and only under the root
(:func:`secplan.studio.security.resolve_under`).
"""

from __future__ import annotations

import difflib
import hashlib
from dataclasses import dataclass
from pathlib import Path

from secplan.atomic import write_text
from secplan.errors import InputError
from secplan.sec import yamlio

#: the files the studio lists and opens
SUFFIXES = (".yaml", ".yml")
#: at most this many files are listed (a huge folder should not stall the first page)
MAX_LISTED = 500


def version_of(text: str) -> str:
    """The version of a file's text: SHA-256 of its UTF-8 bytes, hex."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def read(path: Path, shown: str) -> tuple[str, str]:
    """The text and version of the file at ``path`` (``shown``: its name in messages)."""
    try:
        text = yamlio.read_text(path)
    except InputError as exc:
        raise InputError(str(exc).split(": ", 1)[-1], where=shown) from None
    return text, version_of(text)


def kind_of(text: str) -> str:
    """``"ontology"`` for an overlay (a top-level ``actions:``), ``"scene"`` for a scene (a
    top-level ``objects:``, ``sem:`` or ``relations:``), else ``"other"`` (knowledge rules,
    recipes: edited and linted as YAML only)."""
    for line in text.splitlines():
        if line.startswith("actions:"):
            return "ontology"
        if line.startswith(("objects:", "sem:", "relations:")):
            return "scene"
    return "other"


def listing(root: Path) -> list[str]:
    """The YAML files under ``root`` (relative, POSIX, sorted), not following links out
    and skipping hidden folders and backups."""
    base = root.resolve()
    out: list[str] = []
    for p in sorted(base.rglob("*")):
        rel = p.relative_to(base)
        if any(part.startswith(".") for part in rel.parts):
            continue
        if p.suffix not in SUFFIXES or not p.is_file():
            continue
        try:
            real = p.resolve()
        except OSError:
            continue
        if real != base and base not in real.parents:
            continue  # a link that leaves the root is neither listed nor served
        out.append(rel.as_posix())
        if len(out) >= MAX_LISTED:
            break
    return out


@dataclass
class SaveResult:
    """What a save did: ``saved`` with the new version, or ``conflict`` with a diff."""

    saved: bool
    version: str
    diff: str = ""
    backup: str | None = None


def save(path: Path, shown: str, text: str, opened: str, *, force: bool = False) -> SaveResult:
    """Save ``text`` over ``path`` if the disk still holds version ``opened`` (or ``force``).

    A conflict leaves the file untouched and returns the diff from the disk's text to
    ``text``. The old content is kept as ``NAME.bak`` before the atomic replace."""
    if path.exists():
        disk, now = read(path, shown)
    else:
        disk, now = "", version_of("")
    if now != opened and not force:
        diff = "".join(difflib.unified_diff(
            disk.splitlines(keepends=True), text.splitlines(keepends=True),
            fromfile=f"{shown} (on disk now)", tofile=f"{shown} (editor)"))
        return SaveResult(False, now, diff)
    backup = None
    if path.exists():
        backup_path = path.with_name(path.name + ".bak")
        write_text(backup_path, disk)
        backup = backup_path.name
    write_text(path, text)
    return SaveResult(True, version_of(text), backup=backup)
