"""Semantic Event Matrices as networkx graphs (thesis Sec. 3.2.2-3.2.4).

A SEM is an undirected ``networkx.Graph``: one node per object with attributes ``id``,
``kind``, ``support`` and ``present``; one edge per touching pair with ``relation="T"``, and
``on=(upper, lower)`` or ``beside=True`` as derived from the levels. Enriched SECs (Eq. 3.2)
add pose vectors: ``G.graph["esec"][(a, b)] = {"relation", "blocked", "free"}`` for every
pair perception reported, and the same dict under ``G.edges[a, b]["esec"][(a, b)]`` for
touching pairs (ordered: the vectors are directions in which ``a`` cannot move).
A SEC is a list of such graphs, one per keyframe.

Functions take a graph and return plain data (networkx style); internally they run on the
planner's compact state so that there is one implementation of the semantics.

>>> import networkx as nx
>>> G = nx.Graph()
>>> G.add_node("table", support=True); G.add_node("plate"); G.add_node("apple")
>>> G.add_edges_from([("table", "plate"), ("plate", "apple")])
>>> [s["structure"] for s in subgraphs(G, "plate")]
[3]
>>> rests_on(G, "apple")
['plate']
"""

from __future__ import annotations

from typing import Any

import networkx as nx
from secplan.sec.state import Analysis, State, World, bits, derived_relations, make_state

from secplan.errors import InputError


def to_graph(scene, state: State | None = None) -> nx.Graph:
    """The SEM of a scene (or of another state of it) as a networkx graph."""
    st = state if state is not None else scene.state
    world: World = scene.world
    an = Analysis(st, world.supports)
    names = world.all_names(st)
    G = nx.Graph(name=getattr(scene, "name", ""))
    for i, name in enumerate(names):
        attrs: dict[str, Any] = {
            "id": i, "kind": world.kind(st, i), "support": world.is_support(i),
            "present": not (st.absent >> i & 1), "level": an.level[i],
        }
        if name in getattr(scene, "positions", {}):
            attrs["position"] = scene.positions[name]
        if name in getattr(scene, "sizes", {}):
            attrs["size"] = scene.sizes[name]
        G.add_node(name, **attrs)
    on, beside = derived_relations(world, st)
    for i, j in on:
        G.add_edge(names[i], names[j], relation="T", on=(names[i], names[j]))
    for i, j in beside:
        G.add_edge(names[i], names[j], relation="T", beside=True)
    for i in range(len(st.adj)):  # objects no support holds up touch with neither on nor beside
        for j in bits(st.adj[i]):
            if i < j and not G.has_edge(names[i], names[j]):
                G.add_edge(names[i], names[j], relation="T")
    esec = {}
    for e in getattr(scene, "esec", []) or []:
        a, b = str(e["a"]), str(e["b"])
        pose = {k: v for k, v in e.items() if k not in ("a", "b")}
        esec[(a, b)] = pose
        if G.has_edge(a, b):  # touching pairs carry their pose vectors on the edge too
            G.edges[a, b].setdefault("esec", {})[(a, b)] = pose
    G.graph["esec"] = esec
    G.graph["inside"] = {names[h]: names[o] for h, o in st.inside}
    return G


def from_graph(G: nx.Graph) -> tuple[World, State]:
    """Compact (world, state) of a SEM graph; node order gives the ids."""
    names = list(G.nodes)
    if not names:
        raise InputError("the SEM graph has no nodes")
    index = {n: i for i, n in enumerate(names)}
    supports = 0
    absent = 0
    kinds = []
    for n, data in G.nodes(data=True):
        if data.get("support"):
            supports |= 1 << index[n]
        if data.get("present") is False:
            absent |= 1 << index[n]
        kinds.append(str(data.get("kind", n)))
    if not supports:
        raise InputError("the SEM graph marks no node as support (support=True)")
    pairs = [(index[a], index[b]) for a, b, d in G.edges(data=True)
             if d.get("relation", "T") == "T"]
    for a, b in pairs:
        if a == b:
            raise InputError(f"{names[a]!r} touches itself")
    inside = [(index[h], index[o]) for h, o in G.graph.get("inside", {}).items()]
    state = make_state(len(names), pairs, absent, inside)
    return World(tuple(str(n) for n in names), tuple(kinds), supports), state


def sem_matrix(G: nx.Graph) -> list[list[Any]]:
    """Thesis notation: the id on the diagonal, T / N / A elsewhere (Eq. 3.1)."""
    names = list(G.nodes)
    present = {n: G.nodes[n].get("present", True) for n in names}
    out = []
    for i, a in enumerate(names):
        row: list[Any] = []
        for j, b in enumerate(names):
            if i == j:
                row.append(i)
            elif not (present[a] and present[b]):
                row.append("A")
            else:
                row.append("T" if G.has_edge(a, b) else "N")
        out.append(row)
    return out


def levels(G: nx.Graph) -> dict[str, int]:
    """Level of every node: supports 0, else distance from the supports (-1: unsupported)."""
    world, state = from_graph(G)
    an = Analysis(state, world.supports)
    return {name: an.level[i] for i, name in enumerate(world.names)}


def rests_on(G: nx.Graph, x: str) -> list[str]:
    """The objects ``x`` rests on (its touching neighbours one level lower)."""
    world, state = from_graph(G)
    an = Analysis(state, world.supports)
    return [world.names[j] for j in bits(an.rests_on(world.index(x)))]


def subgraphs(G: nx.Graph, x: str) -> list[dict[str, Any]]:
    """Decompose the scene around ``x`` into the structures of Fig. 3.9.

    One subgraph per non-support neighbour that ``x`` does not rest on: structure 2 when the
    neighbour is beside ``x``, 3 when it is on top of ``x``; with none, the single structure-1
    subgraph of ``x`` and what it rests on. Each item: ``{"structure", "main", "support",
    "other"}`` (``support`` lists what ``x`` rests on; ``other`` is None for structure 1).
    """
    if x not in G:
        raise InputError(f"unknown object {x!r}")
    world, state = from_graph(G)
    an = Analysis(state, world.supports)
    i = world.index(x)
    if world.is_support(i):
        raise InputError(f"{x!r} is a support; structures are defined for the objects on supports")
    if an.level[i] < 0:
        raise InputError(f"{x!r} is absent or rests on nothing")
    below = [world.names[j] for j in bits(an.rests_on(i))]
    out = []
    for j in bits(an.beside(i) & ~world.supports):
        out.append({"structure": 2, "main": x, "support": below, "other": world.names[j]})
    for j in bits(an.on_top(i)):
        out.append({"structure": 3, "main": x, "support": below, "other": world.names[j]})
    if not out:
        out.append({"structure": 1, "main": x, "support": below, "other": None})
    return sorted(out, key=lambda s: (s["structure"], str(s["other"])))


def changed_relations(before: nx.Graph, after: nx.Graph) -> list[tuple[str, str, str, str]]:
    """Pairs whose relation differs between two keyframes: ``(a, b, old, new)``."""
    names = sorted(set(before.nodes) | set(after.nodes))

    def rel(G: nx.Graph, a: str, b: str) -> str:
        if a not in G or b not in G or not G.nodes[a].get("present", True) \
                or not G.nodes[b].get("present", True):
            return "A"
        return "T" if G.has_edge(a, b) else "N"

    out = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            r0, r1 = rel(before, a, b), rel(after, a, b)
            if r0 != r1:
                out.append((a, b, r0, r1))
    return out
