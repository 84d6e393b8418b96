"""Small play traces shared by the learning tests (a few seconds of kinematic play)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from secplan.sec.ontology import load_ontology

#: play seeds of the tests: apart from every seed a test or benchmark plans on (those are
#: small numbers; episode seeds are drawn from 10**9 upwards, docs/learning.md)
SEED = 2801


@pytest.fixture(scope="session")
def ontology():
    return load_ontology()


@pytest.fixture(scope="session")
def traces(tmp_path_factory, ontology) -> Path:
    """``episodes.jsonl`` of 12 short episodes."""
    from secplan.robot.play import episode_seeds, play

    path = tmp_path_factory.mktemp("play") / "episodes.jsonl"
    lines = list(play(episode_seeds(SEED, 12), ontology, steps=5, tries=5))
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="session")
def episodes(traces) -> list[dict]:
    return [json.loads(s) for s in traces.read_text().splitlines()]
