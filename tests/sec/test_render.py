"""Storyboards: a layout the eye can follow (what did not move stays put), palette colours, a
legend; checked on the drawing's numbers and on the SVG it writes."""

from __future__ import annotations

import re

from conftest import EXAMPLES
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.palette import Palette, hex_colour
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.render import SPACING, _parent, layouts, render_plan
from secplan.sec.scene import load_scene
from secplan.sec.state import Analysis, bits

_ONTO = load_ontology()
SCENES = ["board_onto_plate", "cut_cucumber", "pour_into_bowl", "push_apple_to_pedestal", "kitchen_tray"]


def _panels(name: str):
    scene = load_scene(EXAMPLES / f"{name}.yaml")
    result = plan(scene, scene.goal, _ONTO)
    assert result.solved
    states = [scene.state] + [s.after for s in result.plan]
    return scene, result, states


@settings(max_examples=len(SCENES), deadline=None)
@given(st.sampled_from(SCENES))
def test_what_did_not_move_stays_put_and_nothing_overlaps(name):
    scene, _result, states = _panels(name)
    world = scene.world
    positions, moved = layouts(world, states)
    for k in range(1, len(states)):
        a, b = Analysis(states[k - 1], world.supports), Analysis(states[k], world.supports)
        for i in bits(b.present):
            same = i in positions[k - 1] and (a.level[i], _parent(a, i)) == (b.level[i], _parent(b, i))
            chain, p = same, _parent(b, i)
            while chain and p is not None:  # and everything under it stayed too
                chain = (a.level[p], _parent(a, p)) == (b.level[p], _parent(b, p))
                p = _parent(b, p)
            if chain:
                assert positions[k][i] == positions[k - 1][i]
                assert i not in moved[k]
            else:
                assert i in moved[k]
    for pos in positions:  # no two objects share a place
        spots = sorted(pos.values())
        for (x0, y0), (x1, y1) in zip(spots, spots[1:]):
            assert y0 != y1 or abs(x1 - x0) >= SPACING - 1e-9


def test_each_object_is_drawn_above_what_it_rests_on_where_it_moved():
    scene, _r, states = _panels("board_onto_plate")
    positions, moved = layouts(scene.world, states)
    names = scene.world.names
    last = positions[-1]
    board, plate = names.index("cutting_board"), names.index("plate")
    assert board in moved[-1]
    assert last[board][1] == last[plate][1] + 1  # one level above the plate ...
    assert abs(last[board][0] - last[plate][0]) < SPACING  # ... and over it


def test_svg_has_the_legend_and_palette_colours(tmp_path):
    scene, result, _states = _panels("board_onto_plate")
    out = tmp_path / "plan.svg"
    render_plan(scene, result, str(out))
    svg = out.read_text()
    for label in ("touching", "made by the step", "broken by the step", "moved by the step", "support"):
        assert label in svg
    palette = Palette(scene.world.names, supports=["table"])
    fills = set(re.findall(r"fill:\s*(#[0-9a-f]{6})", svg))
    for name in ("red_apple", "green_apple", "cutting_board", "plate"):
        assert hex_colour(palette[name]) in fills, name
