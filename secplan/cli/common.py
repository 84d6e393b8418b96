"""Helpers shared by the core sub-commands: loading inputs, JSON output, atomic writes."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from secplan.atomic import write_text


def ontology_from(args: argparse.Namespace):
    """The built-in ontology with the ``--ontology`` overlays of the command line."""
    from secplan.sec.ontology import load_ontology

    return load_ontology(getattr(args, "ontology", None) or [])


def knowledge_from(args: argparse.Namespace, ontology):
    """``--knowledge`` (default rules) / ``--knowledge FILE`` / absent (None)."""
    value = getattr(args, "knowledge", None)
    if value is None:
        return None
    from secplan.sec.knowledge import load_knowledge

    return load_knowledge(None if value == "default" else value, ontology=ontology)


def add_knowledge_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--knowledge", nargs="?", const="default", metavar="FILE", default=None,
                   help="turn on knowledge rules (Fig. 3.22): the shipped defaults, or FILE")


def emit_json(data: Any, output: str | None = None) -> None:
    """Print JSON (or write it atomically to ``output``)."""
    text = json.dumps(data, indent=2, sort_keys=False) + "\n"
    if output:
        write_text(output, text)
    else:
        sys.stdout.write(text)


def formatter() -> type:
    return argparse.RawDescriptionHelpFormatter
