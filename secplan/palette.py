"""One colour per object, the same in every picture secplan draws.

Recordings, storyboards, perception overlays and reports all colour objects through
:class:`Palette`, so an object keeps its colour from one picture to the next and a legend
means the same everywhere. Two rules, in order:

1. **A colour word in the name wins.** ``red_apple`` is red and ``green_apple`` green: the
   name is split into words (``_``, ``-``, spaces, digits, camelCase) and the first word found
   in :data:`COLOUR_WORDS` gives the colour. A person reading the picture should never see a
   red apple drawn green.
2. **Everything else gets a distinct colour-blind-safe colour.** The other objects take
   colours from :data:`SAFE` (Paul Tol's "muted" scheme, designed to stay distinguishable under
   the common colour-vision deficiencies), in name order, each time the one farthest from the
   colours already in use - so an unnamed object is not drawn in the same red as
   ``red_apple``. Past the scheme's size colours repeat with a lighter shade.

Supports (tables, counters) are drawn in a neutral grey unless their name has a colour word, so
they read as the background they are. Pieces made by cutting (``cucumber_piece2``,
:func:`secplan.sec.state.piece_name`) take their parent's colour, slightly lighter.

Colours are 8-bit RGB tuples; :func:`hex_colour`, :func:`ink` and :func:`line_colour` (a
light colour as a line on white) help drawing code.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

RGB = tuple[int, int, int]

#: Colour words recognised in object names, with the colour drawn for each. Chosen to be
#: unmistakable (a "red" region is clearly red to a reader and to a pixel test).
COLOUR_WORDS: Mapping[str, RGB] = {
    "red": (214, 39, 40),
    "green": (44, 160, 44),
    "blue": (31, 119, 180),
    "yellow": (235, 200, 20),
    "orange": (255, 127, 14),
    "purple": (148, 103, 189),
    "violet": (148, 103, 189),
    "pink": (240, 120, 190),
    "brown": (140, 86, 75),
    "black": (35, 35, 35),
    "white": (250, 250, 250),
    "grey": (128, 128, 128),
    "gray": (128, 128, 128),
    "cyan": (23, 190, 207),
    "magenta": (200, 40, 160),
}

#: Paul Tol's "muted" qualitative scheme (colour-blind safe), in the order colours are handed out.
SAFE: tuple[RGB, ...] = (
    (51, 34, 136),    # indigo
    (136, 204, 238),  # cyan
    (68, 170, 153),   # teal
    (17, 119, 51),    # green
    (153, 153, 51),   # olive
    (221, 204, 119),  # sand
    (204, 102, 119),  # rose
    (136, 34, 85),    # wine
    (170, 68, 153),   # purple
)

#: The colour of a support whose name has no colour word.
SUPPORT: RGB = (190, 190, 190)

_PIECE = re.compile(r"^(?P<parent>.+)_piece\d+$")
_WORD = re.compile(r"[A-Z]?[a-z]+|[A-Z]+(?![a-z])")


def words(name: str) -> list[str]:
    """The lower-case words of an object name (``redApple_2`` -> ``["red", "apple"]``)."""
    return [w.lower() for w in _WORD.findall(name)]


def colour_word(name: str) -> str | None:
    """The first colour word in ``name``, or None."""
    for w in words(name):
        if w in COLOUR_WORDS:
            return w
    return None


def _distance(a: RGB, b: RGB) -> float:
    """A cheap perceptual distance ("redmean" weighting of RGB differences)."""
    rm = (a[0] + b[0]) / 2
    dr, dg, db = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return ((2 + rm / 256) * dr * dr + 4 * dg * dg + (2 + (255 - rm) / 256) * db * db) ** 0.5


def lighter(c: RGB, amount: float = 0.35) -> RGB:
    """``c`` moved ``amount`` of the way to white."""
    return tuple(int(round(v + (255 - v) * amount)) for v in c)  # type: ignore[return-value]


def darker(c: RGB, amount: float = 0.35) -> RGB:
    """``c`` moved ``amount`` of the way to black (a light colour drawn as a thin line on
    white - sand, cyan - needs it to be seen)."""
    return tuple(int(round(v * (1 - amount))) for v in c)  # type: ignore[return-value]


def line_colour(c: RGB) -> RGB:
    """``c`` as a line or text on a white background: light colours darkened, others as they are.

    >>> line_colour((221, 204, 119)), line_colour((51, 34, 136))
    ((144, 133, 77), (51, 34, 136))
    """
    return darker(c) if ink(c) == (0, 0, 0) else c


def hex_colour(c: RGB) -> str:
    """``(214, 39, 40)`` -> ``"#d62728"``."""
    return "#{:02x}{:02x}{:02x}".format(*c)


def ink(c: RGB) -> RGB:
    """Black or white, whichever reads better on a background of colour ``c``."""
    luminance = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]
    return (0, 0, 0) if luminance > 140 else (255, 255, 255)


class Palette:
    """The colours of one scene's objects (build it once from every name the pictures show).

    ``Palette(names, supports)[name]`` gives the colour; a name not given at construction
    (a piece cut later, an object perception invented) still gets a stable colour: its parent's
    if it is a piece, else the next free one.
    """

    def __init__(self, names: Iterable[str], supports: Iterable[str] = ()) -> None:
        self.supports = frozenset(supports)
        self._colours: dict[str, RGB] = {}
        self._next = 0
        ordered = sorted(dict.fromkeys(names))
        for n in ordered:  # colour words and supports first: the free colours avoid them
            word = colour_word(n)
            if word is not None:
                self._colours[n] = COLOUR_WORDS[word]
            elif n in self.supports:
                self._colours[n] = SUPPORT
        for n in ordered:
            if n not in self._colours:
                self._colours[n] = self._piece(n) or self._free()

    def _piece(self, name: str) -> RGB | None:
        m = _PIECE.match(name)
        if m is None:
            return None
        return lighter(self[m.group("parent")], 0.3)

    def _free(self) -> RGB:
        """The unused colour farthest from those already taken (ties: scheme order)."""
        used = list(self._colours.values())
        round_, k = divmod(self._next, len(SAFE))
        self._next += 1
        shade = 0.0 if round_ == 0 else min(0.6, 0.25 * round_)
        pool = [lighter(c, shade) if shade else c for c in SAFE]
        taken = set(used)
        free = [c for c in pool if c not in taken] or pool
        if not used:
            return free[0]
        return max(free, key=lambda c: (min(_distance(c, u) for u in used), -pool.index(c)))

    def __getitem__(self, name: str) -> RGB:
        c = self._colours.get(name)
        if c is None:
            word = colour_word(name)
            c = COLOUR_WORDS[word] if word else (self._piece(name) or self._free())
            self._colours[name] = c
        return c

    def fix(self, name: str, colour: RGB) -> None:
        """Give ``name`` a colour of the drawing's own (e.g. the robot's hand, drawn black)."""
        self._colours[name] = colour

    def __contains__(self, name: str) -> bool:
        return name in self._colours

    def items(self) -> list[tuple[str, RGB]]:
        """``(name, colour)`` for the legend, in name order."""
        return sorted(self._colours.items())
