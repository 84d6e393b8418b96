"""SEC-template matching and action recognition (thesis Secs. 3.2.5-3.2.6, Fig. 3.11).

An *observed SEC* is a list of keyframes, each a SEM graph (:mod:`secplan.sec.sem`): one node
per object that is seen, an edge per touching pair. The robot knows when it touches something,
so a keyframe may hold a node ``"hand"`` with edges to what the hand touches (no such
node: the hand touches nothing). An object that
is not a node (or has ``present=False``) is absent, ``A``.

**Matching** an observed SEC against an action's template under a role binding expands every
template row ``x-y`` into the object pairs the roles are bound to and walks the keyframes:

* the first observed keyframe must equal the template's first column (the precondition);
* each later keyframe must sit at the same place in the template or further on: exactly on a
  template column, or *between* two neighbouring columns (every relation equal to one of the
  two: the events of one template step need not happen in the same instant - the hand
  touches the knife before the knife leaves its holder);
* the last keyframe must be the template's last column (the effect).

Observations never go back. By default every template keyframe must be observed exactly at
least once (``max_skipped=0``); a camera that looks rarely can allow skips. ``*`` matches
anything. Of all placements the one that skips the fewest template keyframes, then puts the
fewest observations between two of them, is kept (it ranks recognition).

**Recognition** ranks the ontology's actions for an observed SEC: every action with every
binding of its argument roles to the objects of the first keyframe (derived roles are bound
by the SEC engine, new pieces are the objects that appear later) is matched; among matching
readings the ones whose rows cover every pair that changes in the observation come first,
then those that skip no template keyframe. Actions whose
templates are equal (most hand-only actions: ``hand-main N T N``) cannot be told apart on the
SEC level; :func:`recognize` returns them tied, in ontology order, and says so
(:attr:`Candidate.ties`).

>>> import networkx as nx
>>> from secplan.sec.ontology import load_ontology
>>> onto = load_ontology()
>>> k0 = keyframe(["table", "cup", "box"], [("table", "cup"), ("table", "box")], supports=["table"])
>>> k1 = keyframe(["table", "cup", "box", "hand"], [("table", "cup"), ("table", "box"), ("hand", "cup")], supports=["table"])
>>> k2 = keyframe(["table", "cup", "box", "hand"], [("table", "box"), ("hand", "cup")], supports=["table"])
>>> k3 = keyframe(["table", "cup", "box", "hand"], [("table", "box"), ("hand", "cup"), ("cup", "box")], supports=["table"])
>>> k4 = keyframe(["table", "cup", "box"], [("table", "box"), ("cup", "box")], supports=["table"])
>>> roles = {"main": ["cup"], "secondary": ["box"], "primary": ["table"]}
>>> match([k0, k1, k2, k3, k4], onto.get("put_on_top"), roles).ok
True
>>> recognize([k0, k1, k2, k3, k4], onto)[0].label
'put_on_top(cup, box)'
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import networkx as nx
from secplan.sec.ontology import HAND, Action, Ontology

from secplan.errors import InputError

__all__ = ["Candidate", "Match", "changing_pairs", "keyframe", "match", "prefix_ok", "recognize", "relation"]


def keyframe(objects: Iterable[str], touching: Iterable[tuple[str, str]], *,
             supports: Iterable[str] = (), absent: Iterable[str] = ()) -> nx.Graph:
    """Build one keyframe SEM graph from object names and touching pairs (a convenience)."""
    G = nx.Graph()
    sup = set(supports)
    gone = set(absent)
    for name in objects:
        G.add_node(name, support=name in sup, present=name not in gone)
    for a, b in touching:
        if a not in G or b not in G:
            raise InputError(f"touching pair ({a}, {b}) names an object not in the keyframe")
        G.add_edge(a, b, relation="T")
    return G


def relation(G: nx.Graph, a: str, b: str) -> str:
    """``T``, ``N`` or ``A`` (either object absent) of a pair in one keyframe.

    The hand is always present: a keyframe without a ``"hand"`` node has the hand touching
    nothing.
    """
    if HAND in (a, b):
        other = b if a == HAND else a
        if other not in G or G.nodes[other].get("present", True) is False:
            return "A"
        return "T" if G.has_edge(HAND, other) else "N"
    if a not in G or b not in G or G.nodes[a].get("present", True) is False \
            or G.nodes[b].get("present", True) is False:
        return "A"
    return "T" if G.has_edge(a, b) and G.edges[a, b].get("relation", "T") == "T" else "N"


@dataclass
class Match:
    """Outcome of :func:`match`.

    ``positions`` holds, per observed keyframe, the smallest template place it can take
    (``2k``: on column k; ``2k+1``: between columns k and k+1). On failure ``keyframe`` is
    the index of the first keyframe that does not fit and ``reason`` says which rows differ.
    """

    ok: bool
    action: str
    keyframe: int | None = None
    reason: str = ""
    positions: list[int] = field(default_factory=list)
    rows: int = 0  # expanded object-pair rows that were checked
    columns: int = 0  # template keyframes
    #: on failure, the rows that differ: (object a, object b, expected, observed) symbols
    differences: list[tuple[str, str, str, str]] = field(default_factory=list)

    @property
    def skipped(self) -> int:
        """Template keyframes that no observed keyframe sat on exactly."""
        return self.columns - len({p // 2 for p in self.positions if p % 2 == 0})

    @property
    def between(self) -> int:
        """Observed keyframes that sat between two template keyframes."""
        return sum(p % 2 for p in self.positions)


def _expand(action: Action, binding: Mapping[str, Sequence[str]]) -> list[tuple[str, str, str, tuple[str, ...]]]:
    """Template rows as (row label, object a, object b, symbols) for the bound objects.

    A role that the template marks absent in a keyframe (``A`` in a row where it comes
    first) is absent in all its rows there: fill's ``load-container ... N`` next to
    ``load-main ... A`` reads as ``A`` (an absent object touches nothing and is seen nowhere).
    """
    hidden = [{r.a for r in action.rows if r.symbols[k] == "A"} for k in range(action.keyframes)]
    out = []
    for row in action.rows:
        symbols = tuple("A" if s == "N" and (row.a in hidden[k] or row.b in hidden[k]) else s
                        for k, s in enumerate(row.symbols))
        xs = [HAND] if row.a == HAND else list(binding.get(row.a, ()))
        ys = [HAND] if row.b == HAND else list(binding.get(row.b, ()))
        for x in xs:
            for y in ys:
                if x != y:
                    out.append((f"{row.a}-{row.b}", x, y, symbols))
    return out


def _fits(obs: Sequence[str], rows, pos: int) -> bool:
    k, between = divmod(pos, 2)
    for o, (_l, _a, _b, sym) in zip(obs, rows):
        if between:
            if o != sym[k] and o != sym[k + 1] and "*" not in (sym[k], sym[k + 1]):
                return False
        elif o != sym[k] and sym[k] != "*":
            return False
    return True


def _differences(obs: Sequence[str], rows, col: int) -> list[tuple[str, str, str, str, str]]:
    """The rows whose observation differs from template column ``col``:
    (row label, a, b, expected, observed)."""
    return [(label, a, b, sym[col], o)
            for o, (label, a, b, sym) in zip(obs, rows) if sym[col] != "*" and o != sym[col]]


def _failed(i: int, name: str, obs: Sequence[str], rows, col: int, path: list[int], n: int,
            K: int, action: Action, prefix: str = "") -> Match:
    diff = _differences(obs, rows, col)
    text = "; ".join(f"{label} ({a}-{b}) expected {e}, observed {o}"
                     for label, a, b, e, o in diff) or "out of order"
    return Match(False, action.id, i, f"{name}: {prefix}{text}", path, n, K,
                 [(a, b, e, o) for _label, a, b, e, o in diff])


def _walk(sec: Sequence[nx.Graph], action: Action, binding: Mapping[str, Sequence[str]],
          complete: bool, labels: Sequence[str] | None, max_skipped: int) -> Match:
    """Best monotone placement of the keyframes on the template (dynamic programming).

    Cost of a placement: template keyframes no observation sat on (skipped), then
    observations between two template keyframes; lower is better.
    """
    if not isinstance(action, Action):
        raise InputError(f"action: expected an ontology Action, got {type(action).__name__}")
    if not sec:
        raise InputError("sec: an observed SEC needs at least one keyframe")
    for i, G in enumerate(sec):
        if not isinstance(G, nx.Graph):
            raise InputError(f"sec[{i}]: expected a networkx Graph, got {type(G).__name__}")
    if max_skipped < 0:
        raise InputError(f"max_skipped: must be >= 0, got {max_skipped}")
    rows = _expand(action, binding)
    K = action.keyframes
    last = 2 * (K - 1)
    n = len(rows)

    def name(i: int) -> str:
        return labels[i] if labels and i < len(labels) else f"keyframe {i}"

    # best[p] = (visited columns, between frames, path) of the best placement ending at p
    best: dict[int, tuple[int, int, list[int]]] = {}
    for i, G in enumerate(sec):
        obs = [relation(G, a, b) for _l, a, b, _s in rows]
        nxt: dict[int, tuple[int, int, list[int]]] = {}
        if i == 0:
            if _fits(obs, rows, 0):
                nxt[0] = (1, 0, [0])
        else:
            for q in range(min(best), last + 1):
                if not _fits(obs, rows, q):
                    continue
                for p, (vis, btw, path) in best.items():
                    if p > q:
                        continue
                    # a jump may skip at most max_skipped template keyframes in all
                    cand = (vis + (q % 2 == 0 and q != p), btw + q % 2, path + [q])
                    skipped_so_far = q // 2 + 1 - cand[0]
                    if skipped_so_far > max_skipped:
                        continue
                    old = nxt.get(q)
                    if old is None or (cand[0], -cand[1]) > (old[0], -old[1]):
                        nxt[q] = cand
        if not nxt:
            path = min(best.values(), key=lambda v: (-v[0], v[1]))[2] if best else []
            col = 0 if i == 0 else min(path[-1] // 2 + 1, K - 1)
            return _failed(i, name(i), obs, rows, col, path, n, K, action)
        best = nxt
    if complete:
        if last not in best:
            obs = [relation(sec[-1], a, b) for _l, a, b, _s in rows]
            path = min(best.values(), key=lambda v: (-v[0], v[1]))[2]
            return _failed(len(sec) - 1, name(len(sec) - 1), obs, rows, K - 1, path, n, K,
                           action, "the effect is not reached: ")
        return Match(True, action.id, None, "", best[last][2], n, K)
    path = min(best.values(), key=lambda v: (-v[0], v[1]))[2]
    return Match(True, action.id, None, "", path, n, K)


def match(sec: Sequence[nx.Graph], action: Action, binding: Mapping[str, Sequence[str]], *,
          labels: Sequence[str] | None = None, max_skipped: int = 0) -> Match:
    """Does the observed SEC match ``action``'s template under ``binding`` (role -> objects)?

    ``labels`` names the keyframes in messages (e.g. the primitive after which each was
    taken). ``max_skipped``: how many template keyframes may go unobserved (default 0: every
    event of the template must be seen; a camera that looks rarely may need more).
    """
    return _walk(sec, action, binding, True, labels, max_skipped)


def prefix_ok(sec: Sequence[nx.Graph], action: Action, binding: Mapping[str, Sequence[str]], *,
              labels: Sequence[str] | None = None, max_skipped: int = 0) -> Match:
    """Could the observed keyframes so far still become ``action``? (The loop asks after
    every movement primitive; the effect need not be reached yet.)"""
    return _walk(sec, action, binding, False, labels, max_skipped)


@dataclass
class Candidate:
    """One ranked reading of an observed SEC: an action with the roles bound to objects."""

    action: Action
    binding: dict[str, list[str]]
    match: Match
    ties: list[str] = field(default_factory=list)  # other actions with an equal template
    unexplained: int = 0  # observed changing pairs that no row of the template covers

    @property
    def label(self) -> str:
        return f"{self.action.id}({', '.join(self.binding[r][0] for r in self.action.args)})"

    @property
    def explained(self) -> int:
        """Relation changes of the template's rows under this binding (ranking key)."""
        return sum(sum(1 for s0, s1 in zip(s, s[1:]) if s0 != s1 and "*" not in (s0, s1))
                   for _l, _a, _b, s in _expand(self.action, self.binding))


def _first_frame_state(G: nx.Graph):
    from secplan.sec.sem import from_graph

    H = G.copy()
    if HAND in H:
        H.remove_node(HAND)
    return from_graph(H)


def _template_key(action: Action) -> tuple:
    return tuple(sorted((r.a, r.b, r.symbols) for r in action.rows)), tuple(sorted(action.roles))


def _rank(c: Candidate) -> tuple:
    """Fewest observed changes left unexplained, then fewest skipped template keyframes,
    then fewest in-between observations, then the template that explains the most relation
    changes, then the one with more rows (more specific), then ontology number."""
    return (c.unexplained, c.match.skipped, c.match.between, -c.explained, -c.match.rows,
            c.action.number)


def changing_pairs(sec: Sequence[nx.Graph]) -> set[frozenset]:
    """Object pairs (the hand included) whose relation changes somewhere in the SEC."""
    names = sorted({n for G in sec for n in G.nodes} | {HAND})
    out = set()
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if len({relation(G, a, b) for G in sec}) > 1:
                out.add(frozenset((a, b)))
    return out


def recognize(sec: Sequence[nx.Graph], ontology: Ontology, *, top: int | None = None,
              max_skipped: int = 0) -> list[Candidate]:
    """Rank the ontology's actions for an observed SEC; only matching readings are returned.

    Order (:func:`_rank`): readings that leave the fewest observed relation changes
    unexplained by their template rows, then skip the fewest template keyframes, then have the
    fewest observations between two template keyframes, then whose template explains the
    most relation changes, then ontology number. Each action appears once (its best binding).
    """
    from secplan.sec.engine import bind
    from secplan.sec.state import Analysis

    if not sec:
        raise InputError("sec: an observed SEC needs at least one keyframe")
    world, state = _first_frame_state(sec[0])
    an = Analysis(state, world.supports)
    first = set(world.names)
    appearing = sorted({n for G in sec[1:] for n in G.nodes if n not in first and n != HAND})
    present = [i for i in range(world.n) if not state.absent >> i & 1]
    changed = changing_pairs(sec)
    keys: dict[tuple, list[str]] = {}
    for action in ontology:
        keys.setdefault(_template_key(action), []).append(action.id)
    found: list[Candidate] = []
    for action in ontology:
        best: Candidate | None = None
        for combo in itertools.permutations(present, len(action.args)):
            ok_sup = all(not world.is_support(x) or action.roles[r].kind == "arg_or_support"
                         for r, x in zip(action.args, combo))
            if not ok_sup:
                continue
            b = bind(action, world, state, an, dict(zip(action.args, combo)))
            if not isinstance(b, dict):
                continue
            names: dict[str, list[str]] = {}
            pieces = iter(appearing)
            for role, objs in b.items():
                if action.roles[role].kind == "new":
                    names[role] = [next(pieces, f"{role}_unseen")]
                else:
                    names[role] = [world.names[i] for i in objs if i < world.n]
            m = match(sec, action, names, max_skipped=max_skipped)
            if not m.ok:
                continue
            covered = {frozenset((a, b)) for _l, a, b, _s in _expand(action, names)}
            cand = Candidate(action, names, m, unexplained=len(changed - covered))
            if best is None or _rank(cand) < _rank(best):
                best = cand
        if best is not None:
            best.ties = [a for a in keys[_template_key(action)] if a != action.id]
            found.append(best)
    found.sort(key=_rank)
    return found[:top] if top else found
