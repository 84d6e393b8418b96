"""One studio server per test module, over a copy of the examples (tests may save files).

The copy also holds what the security tests try to reach: a symlink that leaves the root
(``escape.yaml`` -> a file outside it) and a secret file beside the root.
"""

from __future__ import annotations

import random
import shutil
from pathlib import Path

import httpx
import pytest

from secplan.sec.blocksworld import random_problem, scene_yaml

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def make_root(base: Path) -> Path:
    """``base/root`` with the example scenes, an overlay, and an escaping symlink."""
    root = base / "root"
    shutil.copytree(EXAMPLES, root, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    secret = base / "secret.yaml"
    secret.write_text("objects: [secret]\n")
    (root / "escape.yaml").symlink_to(secret)
    # Blocksworld scenes whose breadth-first search reports progress (every 1024 expansions):
    # seed 9 with 5 blocks expands about 2500 states, 7 blocks runs for many seconds
    for name, seed, n in (("blocks5.yaml", 9, 5), ("blocks7.yaml", 1, 7)):
        scene, goal = random_problem(random.Random(seed), n)
        (root / name).write_text(scene_yaml({**scene, "goal": goal}))
    (root / "my_actions.yaml").write_text(
        "actions:\n  - id: push_apart\n    name: Push apart (mine)\n")
    return root


@pytest.fixture(scope="module")
def studio_root(tmp_path_factory) -> Path:
    return make_root(tmp_path_factory.mktemp("studio"))


@pytest.fixture(scope="module")
def server(studio_root):
    from secplan.studio.server import start_in_thread

    handle = start_in_thread(str(studio_root), port=0)
    yield handle
    handle.stop()


@pytest.fixture
def client(server):
    """An httpx client that carries the token (as the page's cookie would)."""
    with httpx.Client(base_url=server.base, headers={"X-Studio-Token": server.token},
                      timeout=30) as c:
        yield c
