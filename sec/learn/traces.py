"""Play traces (:mod:`secplan.robot.play`) -> action instances.

A trace file has one episode a line. Every attempt holds its keyframes; the episode's
keyframes in order are one stream, and an *instance* is a stretch of it in which the hand
touches something (contact on -> off, the thesis's keyframes), with the hand-free keyframe
before and after it: the observed SEC of one action. An attempt whose hand touched nothing
makes no instance.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import networkx as nx
from secplan.sec.ontology import HAND
from secplan.sec.sem import from_graph
from secplan.sec.state import Analysis

from secplan.errors import InputError


@dataclass
class Instance:
    """One observed action: its keyframes (SEM graphs), the program the arm ran, the objects
    it was aimed at, and whether the arm reported success."""

    episode: int
    attempt: int
    program: tuple[str, ...]
    args: dict[str, str]
    ok: bool
    frames: list[nx.Graph]
    supports: tuple[str, ...]
    kinds: dict[str, str] = field(default_factory=dict)


def graph(fr: dict[str, Any], supports: Sequence[str], kinds: dict[str, str]) -> nx.Graph:
    """One keyframe of a trace as the SEM graph the matcher and engine read."""
    G = nx.Graph()
    sup = set(supports)
    for n in fr["present"]:
        G.add_node(n, support=n in sup, present=True, kind=kinds.get(n, n))
    for n in fr.get("absent", []):
        G.add_node(n, support=False, present=False, kind=kinds.get(n, n))
    for a, b in fr["touch"]:
        for x in (a, b):
            if x not in G:
                G.add_node(x, support=False, present=True, kind=HAND if x == HAND else kinds.get(x, x))
        G.add_edge(a, b, relation="T")
    G.graph["inside"] = dict(fr.get("inside", {}))
    return G


def state_of(G: nx.Graph):
    """(world, state, analysis) of a keyframe without the hand."""
    H = G.copy()
    if HAND in H:
        H.remove_node(HAND)
    world, st = from_graph(H)
    return world, st, Analysis(st, world.supports)


def hand_touches(G: nx.Graph) -> bool:
    return HAND in G and G.degree(HAND) > 0


def read_traces(paths: Sequence[str | Path]) -> list[dict[str, Any]]:
    """Every episode of the given trace files (a folder: its ``*.jsonl``); bad lines are an
    :class:`InputError` naming file and line."""
    episodes = []
    files: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            files += sorted(p.glob("*.jsonl"))
        elif p.exists():
            files.append(p)
        else:
            raise InputError("no such trace file or folder", where=str(p))
    if not files:
        raise InputError("no trace files (*.jsonl) found", where=", ".join(map(str, paths)))
    for f in files:
        with open(f, encoding="utf-8") as fh:
            for k, line in enumerate(fh, 1):
                if not line.strip():
                    continue
                where = f"{f}:{k}"
                try:
                    ep = json.loads(line)
                except ValueError as exc:
                    raise InputError(f"not JSON ({exc.msg})", where=where) from None
                if not isinstance(ep, dict) or not isinstance(ep.get("attempts"), list) \
                        or not isinstance(ep.get("supports"), list):
                    raise InputError("not a play episode (needs 'supports' and 'attempts')",
                                     where=where)
                for j, att in enumerate(ep["attempts"]):
                    if not isinstance(att, dict) or not isinstance(att.get("frames"), list) \
                            or not att["frames"] or "program" not in att:
                        raise InputError(f"attempt {j + 1}: needs 'program' and 'frames'", where=where)
                    for fr in att["frames"]:
                        if not isinstance(fr, dict) or "present" not in fr or "touch" not in fr:
                            raise InputError(f"attempt {j + 1}: a frame needs 'present' and "
                                             "'touch'", where=where)
                ep["_where"] = where
                episodes.append(ep)
    return episodes


def instances(episodes: Sequence[dict[str, Any]]) -> Iterator[Instance]:
    """Cut every episode's keyframe stream at hand contact on -> off."""
    for e, ep in enumerate(episodes):
        sup, kinds = tuple(ep["supports"]), dict(ep.get("kinds", {}))
        stream = [(k, graph(fr, sup, kinds)) for k, att in enumerate(ep["attempts"])
                  for fr in att["frames"]]
        i = 0
        while i < len(stream):
            if not hand_touches(stream[i][1]):
                i += 1
                continue
            start = i
            while i < len(stream) and hand_touches(stream[i][1]):
                i += 1
            if start == 0 or i >= len(stream):
                continue  # contact at the very start or end of a trace: no whole instance
            k = stream[start][0]
            att = ep["attempts"][k]
            frames = [G for _k, G in stream[start - 1:i + 1]]
            yield Instance(e, k, tuple(att["program"]), dict(att.get("args", {})),
                           bool(att.get("ok")), frames, sup, kinds)
