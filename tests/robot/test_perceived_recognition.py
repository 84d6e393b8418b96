"""Perceived SECs: keyframes from the sim cell's cameras and geometry perception."""

from __future__ import annotations

import numpy as np
import pytest
from secplan.robot.primitives import compile_step
from secplan.robot.recognition import (
    canonical_binding,
    canonical_scene,
    perceived_keyframe,
    record_perceived,
)
from secplan.sec.matching import recognize, relation
from secplan.sec.ontology import HAND, load_ontology

pytest.importorskip("pybullet")
pytest.importorskip("open3d")


@pytest.fixture(scope="module")
def ontology():
    return load_ontology()


def _relations(G, names):
    return {(a, b): relation(G, a, b) for i, a in enumerate(names) for b in names[i + 1:]}


def test_a_perceived_keyframe_agrees_with_the_tracker_and_a_held_object_does_not_rest(ontology):
    from secplan.robot.sim import SimCell

    action = ontology.get("put_on_top")
    scene = canonical_scene(action)
    cell = SimCell(scene)
    try:
        rng = np.random.default_rng(3)
        names = sorted(scene.names) + [HAND]
        prims = compile_step(action, canonical_binding(action, scene), None)
        seen_lift = False
        for p in [None, *prims]:
            if p is not None:
                cell.execute(p)
            G = perceived_keyframe(cell, noise=1.0, rng=rng)
            assert _relations(G, names) == _relations(cell.observe(), names), p and p.label
            if p is not None and p.mode == "lift":  # in the hand, 15 cm up: touches only it
                seen_lift = True
                assert set(G.neighbors("main_object")) == {HAND}
        assert seen_lift
    finally:
        cell.close()


def test_an_executed_and_perceived_action_is_recognised(ontology):
    frames = record_perceived(ontology.get("push_apart"), noise=1.0, seed=0)
    ranked = recognize(frames, ontology)
    assert ranked and ranked[0].action.id == "push_apart"
