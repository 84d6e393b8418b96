"""Shared fixtures: paths to the repository's examples and the thesis reference tables."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
REFERENCE = ROOT.parent / "shared" / "reference" / "tables.yaml"


@pytest.fixture(scope="session")
def ontology():
    from secplan.sec.ontology import load_ontology

    return load_ontology()


@pytest.fixture(scope="session")
def knowledge(ontology):
    from secplan.sec.knowledge import load_knowledge

    return load_knowledge(ontology=ontology)


@pytest.fixture
def example():
    from secplan.sec.scene import load_scene

    return lambda name: load_scene(EXAMPLES / f"{name}.yaml")


@pytest.fixture
def write(tmp_path):
    """Write a text file into the test's folder and return its path."""

    def _write(name: str, text: str) -> Path:
        p = tmp_path / name
        p.write_text(text, encoding="utf-8")
        return p

    return _write
