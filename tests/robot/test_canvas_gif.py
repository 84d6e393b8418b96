"""The recording's drawing and encoding pieces: the run palette, the GIF built frame by frame,
the PNG writer. Each is checked against Pillow decoding what was written."""

from __future__ import annotations

import io

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image, ImageSequence
from secplan.robot import canvas
from secplan.robot.frames import png_bytes
from secplan.robot.gif import GifFrames

PALETTE = bytes(np.random.default_rng(0).integers(0, 256, 768, dtype=np.uint8))


@st.composite
def frame_runs(draw):
    """A few frames of one small size, each a copy of the one before with a patch changed
    (or nothing changed), and how long each is shown."""
    h, w = draw(st.integers(1, 24)), draw(st.integers(1, 24))
    first = np.array(draw(st.lists(st.integers(0, 255), min_size=h * w, max_size=h * w)),
                     np.uint8).reshape(h, w)
    frames = [first]
    for _ in range(draw(st.integers(0, 5))):
        a = frames[-1].copy()
        if draw(st.booleans()):
            y0, x0 = draw(st.integers(0, h - 1)), draw(st.integers(0, w - 1))
            y1, x1 = draw(st.integers(y0 + 1, h)), draw(st.integers(x0 + 1, w))
            a[y0:y1, x0:x1] = draw(st.integers(0, 255))
        frames.append(a)
    seconds = draw(st.lists(st.sampled_from([0.1, 0.35, 2.0]), min_size=len(frames),
                            max_size=len(frames)))
    return frames, seconds


@settings(max_examples=60, deadline=None)
@given(frame_runs())
def test_gif_frames_decode_to_what_was_added(run):
    frames, seconds = run
    gif = GifFrames()
    for a, s in zip(frames, seconds):
        gif.add(a, s)
    data = gif.gif(PALETTE)
    gif.close()
    # what a viewer shows: frames identical to the one before merge, their times add up
    shown: list[tuple[np.ndarray, int]] = []
    for a, s in zip(frames, seconds):
        if shown and (shown[-1][0] == a).all():
            shown[-1] = (a, shown[-1][1] + round(s * 100))
        else:
            shown.append((a, round(s * 100)))
    pal = np.frombuffer(PALETTE, np.uint8).reshape(256, 3)
    im = Image.open(io.BytesIO(data))
    decoded = [(np.asarray(f.convert("RGB")), f.info["duration"]) for f in ImageSequence.Iterator(im)]
    assert len(decoded) == len(shown)
    for (rgb, ms), (a, cs) in zip(decoded, shown):
        assert (rgb == pal[a]).all()
        assert ms == cs * 10


def test_gif_rejects_a_frame_of_another_size():
    gif = GifFrames()
    gif.add(np.zeros((4, 4), np.uint8), 0.1)
    try:
        gif.add(np.zeros((4, 5), np.uint8), 0.1)
    except ValueError as exc:
        assert "4 x 5" in str(exc) or "5 x 4" in str(exc)
    else:
        raise AssertionError("a frame of another size was accepted")


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 40), st.integers(1, 40), st.sampled_from(["P", "RGB"]), st.integers(0, 2**32 - 1))
def test_png_bytes_decode_to_the_image(h, w, mode, seed):
    rng = np.random.default_rng(seed)
    if mode == "P":
        a = rng.integers(0, 256, (h, w), dtype=np.uint8)
        im = Image.frombuffer("P", (w, h), a.tobytes(), "raw", "P", 0, 1)
        im.putpalette(PALETTE)
    else:
        im = Image.fromarray(rng.integers(0, 256, (h, w, 3), dtype=np.uint8))
    back = Image.open(io.BytesIO(png_bytes(im)))
    assert back.mode == mode and back.size == (w, h)
    assert (np.asarray(back.convert("RGB")) == np.asarray(im.convert("RGB"))).all()


def test_inks_keep_indices_and_fall_back_to_the_nearest_when_full():
    inks = canvas.Inks()
    assert inks((1, 2, 3)) == 0 and inks((4, 5, 6)) == 1 and inks((1, 2, 3)) == 0
    for k in range(254):
        inks((k, 100, 200))
    assert len(inks.colours) == 256
    assert inks((0, 101, 199)) == inks((0, 100, 200))  # full: the nearest colour there is
    assert len(inks.palette()) == 768


def test_flat_camera_image_is_indexed_exactly_and_a_photo_approximately():
    rng = np.random.default_rng(1)
    flat = np.full((40, 60, 3), 255, np.uint8)
    flat[10:30, 5:25] = (214, 39, 40)
    flat[0:5] = (60, 60, 60)
    inks = canvas.Inks()
    idx = inks.camera(flat)
    assert (inks.rgb()[idx] == flat).all()
    photo = rng.integers(0, 256, (40, 60, 3), dtype=np.uint8)
    inks = canvas.Inks()
    idx = inks.camera(photo)
    assert len(inks.colours) <= canvas.CAMERA_COLOURS
    err = np.abs(inks.rgb()[idx].astype(int) - photo).mean()
    assert err < 40  # 64 colours for random noise: close, not exact
    idx2 = inks.camera(photo)  # the same picture again: its colours are in the palette
    assert len(inks.colours) <= canvas.CAMERA_COLOURS and (idx2 == idx).all()
    shifted = np.clip(photo.astype(int) + 3, 0, 255).astype(np.uint8)  # nearly the same colours
    idx3 = inks.camera(shifted)
    assert len(inks.colours) < 1.5 * canvas.CAMERA_COLOURS  # mostly the ones already there
    assert np.abs(inks.rgb()[idx3].astype(int) - shifted).mean() < err + canvas.NEAR


def test_text_drawn_from_glyphs_matches_pillow_drawing_the_string():
    """Text composed of cached glyphs and pieces (digits alone) is what Pillow draws for the
    whole string, but for the shading, which has :data:`canvas.LEVELS` steps."""
    from PIL import ImageDraw

    step = 255 / (canvas.LEVELS - 1)
    for s, size in (("step 12/30  put_on_top(red_apple, table)", 15),
                    ("primitive: move(table, place_on)  t = 4.56 s  plan 2", 12),
                    ("why: jumpy (j) Wq_", 14)):
        inks = canvas.Inks()
        a = np.zeros((24, 420), np.uint8)
        canvas.text(a, inks, (2, 2), s, size, (255, 255, 255), (0, 0, 0))
        ours = inks.rgb()[a][..., 0].astype(int)
        ref = Image.new("L", (420, 24), 0)
        ImageDraw.Draw(ref).text((2, 2), s, fill=255, font=canvas.font(size))
        theirs = np.asarray(ref).astype(int)
        assert (theirs > 0).sum() > 300
        off = np.abs(ours - theirs) > step  # more than one shade apart
        assert off.sum() <= 0.01 * (theirs > 0).sum(), (s, off.sum())
