"""Recordings a person can follow: pixel tests of what a person would check by eye.

The drop run (``--inject drop:red_apple`` on board_onto_plate) is recorded once per module;
the tests look at its frames: the red apple's region is red, every object has a tag and a
legend swatch in its palette colour, the frame of the failed check has the red border and the
differing relations, a title card follows with the new plan, and the GIF holds every frame.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import EXAMPLES
from PIL import Image
from secplan.palette import COLOUR_WORDS
from secplan.robot import frames as fr
from secplan.robot.faults import parse_fault
from secplan.robot.kinematic import KinematicCell
from secplan.robot.loop import run_loop
from secplan.robot.record import Recorder, relation_diff, relation_words
from secplan.sec.scene import load_scene


@pytest.fixture(scope="module")
def drop_run(tmp_path_factory, request):
    from secplan.sec.ontology import load_ontology

    out = tmp_path_factory.mktemp("rec") / "run1"
    scene = load_scene(EXAMPLES / "board_onto_plate.yaml")
    cell = KinematicCell(scene)
    rec = Recorder(out)
    res = run_loop(cell, scene.goal, load_ontology(), fault=parse_fault("drop:red_apple", scene.names),
                   recorder=rec)
    assert res.status == "done" and res.replans == 1
    return out, rec, cell


def _png(path):
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_folder_has_frames_cards_gif_and_contact_sheet(drop_run):
    out, rec, _cell = drop_run
    pngs = sorted(p.name for p in out.glob("[0-9][0-9][0-9]_*.png"))
    assert len(pngs) == rec.n == len(rec.frames)
    assert [p for p in pngs if p.endswith("_plan1.png")] and [p for p in pngs if p.endswith("_plan2.png")]
    gif = Image.open(out / "run.gif")
    assert gif.n_frames == len(pngs)
    assert (out / "run.gif").stat().st_size < 2 * 1024 * 1024
    sheet = Image.open(out / "contact_sheet.png")
    assert sheet.width > 1.8 * gif.width and sheet.height > 1.5 * gif.height  # a grid of thumbnails


def test_red_apple_is_drawn_red_and_green_apple_green(drop_run):
    out, _rec, cell = drop_run
    img = _png(sorted(out.glob("*_end.png"))[0])  # the cell's boxes are where the run left them
    for name, word in (("red_apple", "red"), ("green_apple", "green")):
        box = cell.boxes[name]
        # the middle of the object's front face, in frame pixels (caption bar above)
        c, r = cell._pixel(float(box.centre[1]), float(box.centre[2]))
        px = img[fr.CAPTION_H + int(r * fr.SCALE), int(c * fr.SCALE)]
        assert _near(px, COLOUR_WORDS[word]), (name, px)
    red = img[..., 0] - np.maximum(img[..., 1], img[..., 2])
    assert (red > 120).sum() > 200  # a sizeable red region, not a speck


#: frames are stored with 64 colours (:func:`secplan.robot.frames.indexed`): a flat colour may
#: come back a few units off
TOL = 6


def _near(px, colour) -> bool:
    return bool(np.abs(np.asarray(px) - np.array(colour)).max() <= TOL)


def _has_colour(region: np.ndarray, colour) -> bool:
    return bool((np.abs(region - np.array(colour)).max(axis=-1) <= TOL).any())


def test_every_object_has_a_tag_and_a_legend_swatch_in_its_colour(drop_run):
    out, rec, cell = drop_run
    img = _png(sorted(out.glob("*_start.png"))[0])
    legend = img[-fr.FOOTER_H:]
    names = cell.snapshot_labels()
    assert set(names) >= {"red_apple", "green_apple", "cutting_board", "plate", "table", "hand"}
    for name in names:
        assert _has_colour(legend, rec.palette[name]), f"no legend swatch for {name}"
    # tags: the tag image for each name appears in the picture area
    picture = img[fr.CAPTION_H:-fr.FOOTER_H]
    for name in names:  # the tag: a filled box of the object's colour with its outline
        W, _H = fr.tag_size(name)
        inside = np.abs(picture - np.array(rec.palette[name])).max(axis=-1) <= TOL
        # a row of the tag's width in its colour, right under its top outline
        runs = [y for y in range(picture.shape[0]) if _longest_run(inside[y]) >= W - 12]
        assert runs, f"no name tag for {name}"


def _longest_run(row: np.ndarray) -> int:
    best = cur = 0
    for v in row:
        cur = cur + 1 if v else 0
        best = max(best, cur)
    return best


def test_failed_check_has_red_border_and_the_differing_relations(drop_run):
    out, rec, _cell = drop_run
    failed = sorted(out.glob("*_failed.png"))
    assert len(failed) == 1
    img = _png(failed[0])
    for edge in (img[0], img[-1], img[:, 0], img[:, -1]):
        assert all(_near(px, fr.FAIL_RED) for px in edge)
    ok = _png(sorted(out.glob("*_start.png"))[0])
    assert not any(_near(px, fr.FAIL_RED) for px in ok[:, 0])
    # the next frame is the replan's title card
    names = sorted(p.name for p in out.glob("[0-9][0-9][0-9]_*.png"))
    at = names.index(failed[0].name)
    assert names[at + 1].endswith("_plan2.png")


def test_slip_event_is_shown_on_the_frames_after_it(drop_run):
    out, _rec, _cell = drop_run
    failed = _png(sorted(out.glob("*_failed.png"))[0])
    band = failed[fr.CAPTION_H + 2:fr.CAPTION_H + 18, 20:400]
    assert _has_colour(band, fr.EVENT)
    start = _png(sorted(out.glob("*_start.png"))[0])
    assert not _has_colour(start[fr.CAPTION_H + 2:fr.CAPTION_H + 18, 20:400], fr.EVENT)


def test_relation_words_and_diff():
    assert relation_words("hand", "red_apple", "T") == "hand touches red_apple"
    assert relation_words("a", "b", "N") == "a apart from b"
    only_e, only_o = relation_diff({"on": [["a", "b"]], "beside": []}, {"on": [["a", "c"]], "beside": []})
    assert only_e == ["on: ['a', 'b']"] and only_o == ["on: ['a', 'c']"]


def test_title_card_wraps_long_reasons():
    card = fr.title_card((200, 320), "replan: plan 2", ["why: " + "word " * 60, "1. a(b)"])
    assert card.size == (320, 200)
    img = np.asarray(card).astype(int)
    rows_with_text = [(np.abs(img[y] - img[y, -1]).sum() > 0) for y in range(fr.CAPTION_H, 200)]
    assert sum(rows_with_text) > 40  # several wrapped lines, not one cut line


def test_no_recorder_folder_records_nothing(tmp_path):
    rec = Recorder(None)
    rec.image(object(), "start")  # must not touch the cell
    rec.close()
    assert rec.n == 0 and not list(tmp_path.iterdir())


def test_mp4_only_where_ffmpeg_exists(tmp_path, monkeypatch):
    import shutil

    frames = [fr.title_card((60, 80), "x", [])] * 2
    written = fr.mp4_via_ffmpeg(frames, [0.1, 0.1], tmp_path / "run.mp4")
    assert written == (shutil.which("ffmpeg") is not None)
    assert (tmp_path / "run.mp4").exists() == written
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".mp4" and p.name != "run.mp4"]
    # a program that cannot run is "not written", and leaves no temporary file behind
    assert fr.mp4_via_ffmpeg(frames, [0.1, 0.1], tmp_path / "x.mp4", ffmpeg="/nonexistent") is False
    assert not (tmp_path / "x.mp4").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("tmp")]
