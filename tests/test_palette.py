"""The palette: colour words win, other objects get distinct safe colours, stable by name."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from secplan.palette import COLOUR_WORDS, SAFE, SUPPORT, Palette, colour_word, ink

_plain = st.text("abdfhjkmqstuvxz", min_size=2, max_size=8)  # letters that spell no colour word


def test_colour_word_in_name_gives_that_colour():
    p = Palette(["red_apple", "green_apple", "cup", "table"], supports=["table"])
    assert p["red_apple"] == COLOUR_WORDS["red"]
    assert p["green_apple"] == COLOUR_WORDS["green"]
    assert p["table"] == SUPPORT
    assert p["cup"] in SAFE


def test_words_split_on_case_digits_and_separators():
    assert colour_word("bigRedCup2") == "red"
    assert colour_word("cup-blue") == "blue"
    assert colour_word("redcup") is None  # no word boundary: not a colour word
    assert colour_word("shredder") is None


@given(st.lists(_plain, min_size=1, max_size=len(SAFE), unique=True))
def test_plain_names_get_distinct_colours(names):
    p = Palette(names)
    colours = [p[n] for n in names]
    assert len(set(colours)) == len(names)


@given(st.lists(_plain, min_size=1, max_size=12, unique=True), st.randoms())
def test_colours_do_not_depend_on_the_order_names_are_given(names, rnd):
    shuffled = list(names)
    rnd.shuffle(shuffled)
    assert Palette(names).items() == Palette(shuffled).items()


def test_free_colours_avoid_a_colour_word_already_in_use():
    p = Palette(["red_apple", "box"])
    # the first free colour is the safe colour farthest from red, not a red
    assert p["box"] != COLOUR_WORDS["red"]
    assert p["box"][0] < 200 or p["box"][1] > 100


def test_pieces_take_their_parents_colour_lighter():
    p = Palette(["cucumber", "board"])
    piece = p["cucumber_piece1"]
    assert piece != p["cucumber"]
    assert all(a >= b for a, b in zip(piece, p["cucumber"]))


def test_ink_contrasts():
    assert ink((250, 250, 250)) == (0, 0, 0)
    assert ink((30, 30, 30)) == (255, 255, 255)
