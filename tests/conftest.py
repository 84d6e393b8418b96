"""Shared fixtures (the repository's examples, the ontology) and the no-skip rule.

In CI (``CI`` set) or with ``SECPLAN_NO_SKIP=1`` a run in which any test skipped fails: in the
full install nothing may skip, or a missing extra would hide a broken feature.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
REFERENCE = ROOT / "tests" / "data" / "thesis_tables.yaml"


def pytest_sessionfinish(session, exitstatus):
    if not (os.environ.get("CI") or os.environ.get("SECPLAN_NO_SKIP")):
        return
    if hasattr(session.config, "workerinput"):  # an xdist worker: the controller decides
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter is not None else []
    if skipped and exitstatus == 0:
        reporter.write_line(f"{len(skipped)} test(s) skipped; in the full install none may "
                            "(unset CI / SECPLAN_NO_SKIP to allow)", red=True)
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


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
