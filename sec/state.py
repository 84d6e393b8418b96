"""Compact scene state for the planner's inner loop.

A SEM is a networkx graph at the interface (:mod:`secplan.sec.sem`), but the search runs on
this encoding: one Python ``int`` bitmask of touching neighbours per object, a bitmask of
absent objects, the (hidden object, holder) pairs and the parent of every piece created
during planning. States are hashable tuples, so duplicate detection is a set look-up.

Which object rests on which is derived, never stored (docs/semantics.md, "levels"):
supports are level 0, every other present object's level is its distance from the supports
in the touching graph; it *rests on* its touching neighbours one level lower, is *beside*
those at its own level, and has *on top of it* those one level higher.

The three structures of thesis Fig. 3.9 around an object X follow from that:
1 - X touches only what it rests on; 2 - a neighbour beside X; 3 - a neighbour on top of X.
Every non-support neighbour that X does not rest on gives one subgraph (2 or 3); with none, X
has the single structure-1 subgraph. An object's *structure bits* hold bit ``1 << (k - 1)``
for every structure k among its subgraphs.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import NamedTuple

S1, S2, S3 = 1, 2, 4  # structure bits


def bits(mask: int) -> Iterator[int]:
    """Indices of the set bits of ``mask``, lowest first."""
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


def piece_name(parent: str, k: int) -> str:
    """The name of the ``k``-th piece made from object ``parent`` (1-based)."""
    return f"{parent}_piece{k}"


def structure_bits(structures: frozenset[int] | set[int]) -> int:
    """Structure numbers {1, 2, 3} -> bitmask."""
    out = 0
    for s in structures:
        out |= 1 << (s - 1)
    return out


def structures_of_bits(mask: int) -> list[int]:
    """Bitmask -> sorted structure numbers."""
    return [k for k in (1, 2, 3) if mask & (1 << (k - 1))]


class State(NamedTuple):
    """Hashable planning state. ``adj[i]`` is the bitmask of objects touching object ``i``."""

    adj: tuple[int, ...]
    absent: int
    inside: tuple[tuple[int, int], ...]  # sorted (hidden object, holder) pairs
    origin: tuple[int, ...]  # parent index of each piece appended during planning


@dataclass(frozen=True)
class World:
    """What does not change while planning: names, kinds and which objects are supports."""

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    supports: int  # bitmask

    @property
    def n(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)

    def piece_names(self, state: State) -> list[str]:
        """Names of pieces made during planning: ``<parent>_piece<k>``, counted per parent."""
        out: list[str] = []
        count: dict[int, int] = {}
        for parent in state.origin:
            count[parent] = count.get(parent, 0) + 1
            base = self.name(state, parent, _pieces=out)
            out.append(piece_name(base, count[parent]))
        return out

    def name(self, state: State, i: int, _pieces: list[str] | None = None) -> str:
        if i < self.n:
            return self.names[i]
        pieces = _pieces if _pieces is not None else self.piece_names(state)
        return pieces[i - self.n]

    def all_names(self, state: State) -> list[str]:
        return list(self.names) + self.piece_names(state)

    def kind(self, state: State, i: int) -> str:
        while i >= self.n:
            i = state.origin[i - self.n]
        return self.kinds[i]

    def kind_of(self, i: int) -> str:
        """Kind of scene object ``i`` (pieces: see :meth:`kind`)."""
        return self.kinds[i] if i < self.n else ""

    def is_support(self, i: int) -> bool:
        return bool(self.supports >> i & 1)


class Analysis:
    """Levels and structures of one state, computed once and shared by all checks."""

    __slots__ = ("layers", "level", "n", "present", "state")

    def __init__(self, state: State, supports: int) -> None:
        adj = state.adj
        n = len(adj)
        present = ((1 << n) - 1) & ~state.absent
        level = [-1] * n
        frontier = supports & present
        visited = frontier
        layers: list[int] = []
        depth = 0
        while frontier:
            layers.append(frontier)
            nxt = 0
            m = frontier
            while m:
                low = m & -m
                i = low.bit_length() - 1
                m ^= low
                level[i] = depth
                nxt |= adj[i]
            nxt &= present & ~visited
            visited |= nxt
            frontier = nxt
            depth += 1
        self.state = state
        self.level = level
        self.layers = layers
        self.present = present
        self.n = n

    @classmethod
    def moved(cls, parent: Analysis, state: State, i: int, depth: int) -> Analysis:
        """The analysis of ``state``, which differs from ``parent.state`` only in the contacts of
        object ``i``, when only ``i``'s level changes (to ``depth``).

        The caller guarantees it (docs/engine-speed.md): nothing rested on ``i`` before, so no
        other level depended on it, and ``i``'s new neighbours lie within one level of
        ``depth``, so none of them moves. Same result as ``Analysis(state, supports)`` without
        the BFS: a copy of the parent's levels with one entry changed.
        """
        an = cls.__new__(cls)
        level = parent.level.copy()
        layers = parent.layers.copy()
        bit = 1 << i
        old = level[i]
        level[i] = depth
        if old >= 0:
            layers[old] &= ~bit
        if depth == len(layers):
            layers.append(bit)
        else:
            layers[depth] |= bit
        while layers and not layers[-1]:
            layers.pop()
        an.state = state
        an.level = level
        an.layers = layers
        an.present = parent.present
        an.n = parent.n
        return an

    def layer(self, depth: int) -> int:
        return self.layers[depth] if 0 <= depth < len(self.layers) else 0

    def grounded(self) -> bool:
        """Every present object is connected to a support (nothing floats)."""
        reached = 0
        for m in self.layers:
            reached |= m
        return reached == self.present

    def rests_on(self, i: int) -> int:
        """Bitmask of the objects ``i`` rests on (touching neighbours one level lower)."""
        lv = self.level[i]
        if lv <= 0:
            return 0
        return self.state.adj[i] & self.layers[lv - 1]

    def beside(self, i: int) -> int:
        lv = self.level[i]
        return self.state.adj[i] & self.layer(lv) if lv >= 0 else 0

    def on_top(self, i: int) -> int:
        """Bitmask of the objects resting on ``i``."""
        lv = self.level[i]
        return self.state.adj[i] & self.layer(lv + 1) if lv >= 0 else 0

    def structures(self, i: int, supports: int) -> int:
        """Structure bits of object ``i`` (see module docstring); 0 for supports/absent."""
        lv = self.level[i]
        if lv <= 0:
            return 0
        nb = self.state.adj[i] & ~supports
        out = 0
        if nb & self.layer(lv):
            out |= S2
        if nb & self.layer(lv + 1):
            out |= S3
        return out or S1

    def ground(self, i: int) -> int:
        """Index of the support at the bottom of ``i``'s tower (lowest index on ties), or -1."""
        cur = 1 << i
        while cur:
            base = cur & self.layer(0)
            if base:
                return (base & -base).bit_length() - 1
            nxt = 0
            for j in bits(cur):
                nxt |= self.rests_on(j)
            cur = nxt
        return -1


def derived_relations(world: World, state: State) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """The one derivation of ``on`` and ``beside`` from touching relations and levels.

    ``on`` holds ``(i, j)`` where ``i`` touches ``j`` one level lower (``i`` rests on ``j``);
    ``beside`` holds ``(i, j)``, ``i < j``, where the two touch on the same level. The scene
    file writer, :func:`secplan.sec.scene.describe` and the SEM graph
    (:func:`secplan.sec.sem.to_graph`) all read their relations from here.
    """
    an = Analysis(state, world.supports)
    on, beside = [], []
    for i in range(len(state.adj)):
        on.extend((i, j) for j in bits(an.rests_on(i)))
        beside.extend((i, j) for j in bits(an.beside(i)) if i < j)
    return on, beside


def holders(state: State) -> dict[int, int]:
    """hidden object -> holder."""
    return dict(state.inside)


def touching_pairs(state: State) -> list[tuple[int, int]]:
    """All touching pairs (i < j)."""
    out = []
    for i, m in enumerate(state.adj):
        for j in bits(m >> (i + 1)):
            out.append((i, i + 1 + j))
    return out


def make_state(n: int, pairs: Sequence[tuple[int, int]], absent: int = 0,
               inside: Sequence[tuple[int, int]] = ()) -> State:
    """Build a :class:`State` from touching pairs."""
    adj = [0] * n
    for a, b in pairs:
        adj[a] |= 1 << b
        adj[b] |= 1 << a
    return State(tuple(adj), absent, tuple(sorted(inside)), ())
