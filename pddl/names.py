"""Reversible names: scene object names -> valid PDDL identifiers and back.

PDDL identifiers are case-insensitive and must start with a letter; Fast Downward lower-cases
them. Scene names may mix case and use ``-``. :func:`name_map` lowers every name, keeps
``[a-z0-9_-]``, prefixes ``o`` where the name would not start with a letter or would be a PDDL
keyword, and numbers collisions (``apple`` and ``Apple`` become ``apple`` and ``apple-2``). The
map is deterministic in the scene's object order, so the scene alone rebuilds it; the problem
file also lists it as comments (``; name <pddl> <scene>``) for a human reader.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable

RESERVED = frozenset({
    "and", "or", "not", "imply", "exists", "forall", "when", "either", "object", "define",
    "domain", "problem", "increase", "decrease", "assign", "at", "over", "start", "end", "all",
    "total-cost", "number", "preference", "always", "sometime", "within",
})

_BAD = re.compile(r"[^a-z0-9_\-]")


def unique_names(names: Iterable[str], ident: Callable[[str], str], sep: str,
                 taken: Iterable[str] = ()) -> dict[str, str]:
    """``name -> identifier`` for ``names`` in order: ``ident(name)``, with ``<sep>2``,
    ``<sep>3``... appended where that is already used (by an earlier name or ``taken``).
    PDDL names join with ``-``; UP names, which may not hold ``-``, with ``_``.

    >>> unique_names(["a b", "a_b", "c"], lambda n: n.replace(" ", "_"), "-", taken=["c"])
    {'a b': 'a_b', 'a_b': 'a_b-2', 'c': 'c-2'}
    """
    out: dict[str, str] = {}
    used = set(taken)
    for name in names:
        base = ident(name)
        cand, k = base, 1
        while cand in used:
            k += 1
            cand = f"{base}{sep}{k}"
        used.add(cand)
        out[name] = cand
    return out


class NameMap:
    """Two-way map between original names and PDDL identifiers."""

    def __init__(self, names: Iterable[str], taken: Iterable[str] = ()) -> None:
        self.to_pddl = unique_names(names, sanitise, "-", {t.lower() for t in taken})
        self.to_scene = {v: k for k, v in self.to_pddl.items()}

    def pddl(self, name: str) -> str:
        return self.to_pddl[name]

    def scene(self, ident: str) -> str:
        """Original name of a PDDL identifier (case-insensitive, as planners lower-case)."""
        return self.to_scene[ident.lower()]

    def __contains__(self, ident: str) -> bool:
        return ident.lower() in self.to_scene


def sanitise(name: str) -> str:
    """A valid PDDL identifier for ``name`` (not yet made unique).

    >>> sanitise("Red-Apple"), sanitise("and"), sanitise("3d box")
    ('red-apple', 'oand', 'o3d_box')
    """
    s = _BAD.sub("_", str(name).lower())
    if not s or not s[0].isalpha() or s in RESERVED:
        s = "o" + s
    return s
