"""Helpers shared by the core sub-commands: loading inputs, JSON output, atomic writes."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from secplan.atomic import write_text


def ontology_from(args: argparse.Namespace):
    """The built-in ontology (or ``--ontology-base FILE`` in its place) with the
    ``--ontology`` overlays of the command line."""
    from secplan.sec.ontology import load_ontology

    return load_ontology(getattr(args, "ontology", None) or [],
                         base=getattr(args, "ontology_base", None))


def knowledge_from(args: argparse.Namespace, ontology):
    """``--knowledge`` (default rules) / ``--knowledge-file FILE`` / absent (None)."""
    value = getattr(args, "knowledge", None)
    if value is None:
        return None
    from secplan.sec.knowledge import load_knowledge

    return load_knowledge(None if value == "default" else value, ontology=ontology)


def add_knowledge_option(p: argparse.ArgumentParser) -> None:
    """Add ``--knowledge`` (a plain switch: the shipped rules) and ``--knowledge-file FILE``.

    Both set ``args.knowledge`` (``None``, ``"default"`` or the file). The switch takes no
    value, so it can never swallow the positional argument after it (``validate SCENE
    --knowledge PLAN`` used to read PLAN as the rules file); ``--knowledge=FILE`` still
    works because :func:`split_knowledge_equals` rewrites it before parsing.
    """
    group = p.add_mutually_exclusive_group()
    group.add_argument("--knowledge", action="store_const", const="default", default=None,
                       help="turn on knowledge rules (Fig. 3.22): the shipped defaults")
    group.add_argument("--knowledge-file", dest="knowledge", metavar="FILE", default=None,
                       help="turn on the knowledge rules of FILE (also --knowledge=FILE)")


def split_knowledge_equals(argv: list[str]) -> list[str]:
    """``--knowledge=FILE`` -> ``--knowledge-file FILE`` (up to a ``--`` separator)."""
    out: list[str] = []
    for k, tok in enumerate(argv):
        if tok == "--":
            return out + argv[k:]
        if tok.startswith("--knowledge="):
            out += ["--knowledge-file", tok.split("=", 1)[1]]
        else:
            out.append(tok)
    return out


def emit_json(data: Any, output: str | None = None) -> None:
    """Print JSON (or write it atomically to ``output``)."""
    text = json.dumps(data, indent=2, sort_keys=False) + "\n"
    if output:
        write_text(output, text)
    else:
        sys.stdout.write(text)


def formatter() -> type:
    return argparse.RawDescriptionHelpFormatter
