"""Instances -> templates: name each successful instance with the SEC matcher, group the
instances by name and program, and learn each group's SEC template from its keyframes.

**Naming.** An instance's observed SEC is matched (:func:`secplan.sec.matching.match`)
against the ontology actions that run the same movement program (the motion the arm made:
most hand-only actions have equal templates, ``hand-main N T N``, and differ only in it),
with the argument roles bound to the objects the arm aimed at (the robot knows what it
reached for; derived roles are bound by the engine); the reading that leaves the fewest
observed changes unexplained names it. When none matches, the best reading of
:func:`~secplan.sec.matching.recognize` over all actions names it (a *variant*, reported but
not written); with none, the group is ``learned_k`` (k by first appearance).

**Rows.** Over the bound roles (the hand included) every pair of roles is a candidate row,
kept by :func:`_keep`: the hand with what it touched; a pair whose relation changes (an
object that appears or disappears: relative to main, or where it lands touching); two
argument roles; an argument role resting on its ``rests_on`` role. Rows are chosen on the
instances in which the two roles hold objects no other role holds, and a pair is a row when
it is one in most of them (an incidental contact in a few instances is not); where the row
always ends touching, an instance in which the pair touches all along does not decide it (it
fits the row with a ``*`` before the change). Each instance's keyframes, read on those rows, are
collapsed (consecutive equal columns are one keyframe); the template is the most common
collapsed sequence. The learned rows come from observation only: the matcher's template
decides the name and the binding, not the rows.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field

import networkx as nx
from secplan.sec.learn.traces import Instance, state_of
from secplan.sec.matching import recognize, relation
from secplan.sec.ontology import HAND, Action, Ontology


@dataclass
class Template:
    """One learned template: its name, the action it was named after (or None), the program,
    the instances (with their role bindings) and the learned rows."""

    name: str
    action: Action | None
    program: tuple[str, ...]
    members: list[tuple[Instance, dict[str, list[str]]]] = field(default_factory=list)
    rows: dict[tuple[str, str], tuple[str, ...]] = field(default_factory=dict)
    agree: int = 0  # instances whose collapsed keyframes equal the template

    @property
    def size(self) -> int:
        return len(self.members)


def _rel(G: nx.Graph, xs: Sequence[str], ys: Sequence[str]) -> str:
    """The relation of two roles' objects in one keyframe; ``*`` when they differ, ``?``
    when a role holds no object (the row says nothing about this instance)."""
    if not xs or not ys:
        return "?"
    rels = {relation(G, x, y) for x in xs for y in ys if x != y}
    return rels.pop() if len(rels) == 1 else ("*" if rels else "?")


def _roles(binding: dict[str, list[str]]) -> dict[str, list[str]]:
    out = {HAND: [HAND]}
    out.update({r: list(v) for r, v in binding.items() if v})
    return out


def _pair(r: str, s: str, frames: list[nx.Graph], roles: dict[str, list[str]]) -> tuple[str, str]:
    """Row orientation: an absent role first (``A``: it is inside/under the other), else the
    hand first, else the role order of the binding."""
    seq = [_rel(G, roles[r], roles[s]) for G in frames]
    absent_r = any(G.nodes.get(x, {}).get("present", True) is False or x not in G
                   for G in frames for x in roles[r])
    if s == HAND or (not absent_r and "A" in seq and r != HAND):
        return (s, r)
    return (r, s)


def _aimed(inst: Instance, action: Action) -> tuple[int, dict[str, list[str]]] | None:
    """Match ``inst`` against ``action`` with its argument roles bound to the objects the arm
    aimed at (derived roles by the engine, a new piece: the object that appears); the
    number of observed changes its rows leave unexplained, and the binding, or None."""
    from secplan.sec.engine import bind
    from secplan.sec.matching import changing_pairs, match

    if set(inst.args) != set(action.args):
        return None
    world, state, an = state_of(inst.frames[0])
    try:
        b = bind(action, world, state, an, {r: world.index(o) for r, o in inst.args.items()})
    except (KeyError, ValueError):
        return None
    if not isinstance(b, dict):
        return None
    appearing = iter(sorted({n for G in inst.frames[1:] for n in G.nodes
                             if n not in world.names and n != HAND}))
    names = {r: ([next(appearing, f"{r}_unseen")] if action.roles[r].kind == "new"
                 else [world.names[i] for i in objs if i < world.n]) for r, objs in b.items()}
    if not match(inst.frames, action, names).ok:
        return None
    covered = {frozenset((x, y)) for r in action.rows for x in ([HAND] if r.a == HAND else names.get(r.a, []))
               for y in ([HAND] if r.b == HAND else names.get(r.b, []))}
    return len(changing_pairs(inst.frames) - covered), names


def name_instance(inst: Instance, ontology: Ontology) -> tuple[Action | None, dict[str, list[str]]]:
    """The ontology action that best explains ``inst``: among the actions that run its
    program, the one whose template matches with the arguments the arm aimed at and leaves
    the fewest observed changes unexplained; failing that, the best reading of
    :func:`~secplan.sec.matching.recognize` over the whole ontology (a variant)."""
    same = [a for a in ontology if tuple(str(p) for p in a.primitives) == inst.program]
    best: tuple[int, int, Action, dict] | None = None
    for a in same:
        got = _aimed(inst, a)
        if got is not None and (best is None or (got[0], a.number) < best[:2]):
            best = (got[0], a.number, a, got[1])
    if best is not None:
        return best[2], best[3]
    try:
        found = recognize(inst.frames, ontology, top=1)
    except Exception:  # a keyframe the matcher cannot read: unnamed
        found = []
    if found:
        return found[0].action, found[0].binding
    return None, {}


def learn_templates(insts: Sequence[Instance], ontology: Ontology) -> list[Template]:
    """Group the successful instances into templates and learn their rows."""
    groups: dict[tuple, Template] = {}
    unnamed = 0
    for inst in insts:
        if not inst.ok:
            continue
        action, binding = name_instance(inst, ontology)
        if action is not None:
            key = (action.id, inst.program)
            name = action.id if tuple(str(p) for p in action.primitives) == inst.program \
                else f"{action.id}_variant"
        else:
            key = ("", inst.program)
            if key not in groups:
                unnamed += 1
            name = f"learned_{unnamed}"
            binding = {"main": sorted({n for G in inst.frames if HAND in G for n in G[HAND]})[:1]}
        t = groups.setdefault(key, Template(name, action, inst.program))
        t.members.append((inst, binding))
    for t in groups.values():
        _learn_rows(t)
    return sorted(groups.values(), key=lambda t: (t.action.number if t.action else 999, t.name))


def _keep(action: Action | None, r: str, s: str, seq: Sequence[str]) -> bool:
    """Whether the pair ``r``-``s`` with relations ``seq`` in one instance is a row (module
    docstring): the hand with what it touched; a pair that touches at some point and whose
    relation changes; a pair of two argument roles; an argument role touching its
    ``rests_on`` role all along."""
    if "?" in seq:
        return False
    if HAND in (r, s):
        return "T" in seq
    if "A" in seq:  # an object appears or disappears: relative to main, or where it lands
        return "main" in (r, s) or seq[-1] == "T"
    if len(set(seq)) > 1:
        return True
    if action is None:
        return False
    spec = action.roles
    args = [x for x in (r, s) if x in spec and spec[x].is_arg]
    if len(args) == 2:
        return True
    other = s if r in args else r
    return bool(args) and seq[0] == "T" and other in spec and spec[other].kind == "rests_on"


def _distinct(roles: dict[str, list[str]], r: str, s: str) -> bool:
    """``r`` and ``s`` hold objects no other role holds (an instance where the table is
    both main's and the tool's support says nothing about main and the tool's support)."""
    mine = set(roles[r]) | set(roles[s])
    return set(roles[r]).isdisjoint(roles[s]) and all(
        mine.isdisjoint(v) for k, v in roles.items() if k not in (r, s))


def _tool_held(col: tuple[str, ...], pairs: list[tuple[str, str]]) -> bool:
    """The hand holds the tool while it still touches its support: not a keyframe of the
    action (thesis Sec. 3.2.1: the tool "touches the hand all the time")."""
    d = dict(zip(pairs, col))
    return d.get((HAND, "tool")) == "T" and d.get(("tool", "tool_support")) == "T"


def _learn_rows(t: Template) -> None:
    role_names: list[str] = []
    for _inst, b in t.members:
        for r in _roles(b):
            if r not in role_names:
                role_names.append(r)
    kept: dict[frozenset, tuple[str, str]] = {}
    decided: set[frozenset] = set()
    for only_distinct in (True, False):
        votes: dict[frozenset, list[tuple[bool, str, bool]]] = {}  # keep, last, all T
        for inst, b in t.members:
            roles = _roles(b)
            for i, r in enumerate(role_names):
                for s in role_names[i + 1:]:
                    pair = frozenset((r, s))
                    if r not in roles or s not in roles or pair in decided:
                        continue
                    if only_distinct and not _distinct(roles, r, s):
                        continue
                    seq = [_rel(G, roles[r], roles[s]) for G in inst.frames]
                    if "?" in seq:
                        continue
                    keep = _keep(t.action, r, s, seq)
                    votes.setdefault(pair, []).append((keep, seq[-1], set(seq) == {"T"}))
                    if keep:
                        kept.setdefault(pair, _pair(r, s, inst.frames, roles))
        # a row must be one in most instances that decide it: a contact that happens in a
        # few of them (the knife lying against main's support) is incidental. Where the row
        # always ends touching, an instance touching all along does not decide it: it fits
        # the row with a `*` before the change (push_down's main may already touch ground)
        for pair, v in votes.items():
            decided.add(pair)
            ends_t = all(last == "T" for keep, last, _ in v if keep)
            v = [keep for keep, _, all_t in v if keep or not (ends_t and all_t)]
            if 2 * sum(v) <= len(v):
                kept.pop(pair, None)
    pairs = sorted(kept.values(), key=lambda p: (p[0] != HAND, role_names.index(p[0]),
                                                 role_names.index(p[1])))
    seqs: list[tuple[tuple[str, ...], ...]] = []
    for inst, b in t.members:
        roles = _roles(b)
        cols: list[tuple[str, ...]] = []
        raw = [tuple(_rel(G, roles[a], roles[c]) if a in roles and c in roles else "?"
                     for a, c in pairs) for G in inst.frames]
        raw = [col for k, col in enumerate(raw)
               if k in (0, len(raw) - 1) or not _tool_held(col, pairs)]
        for col in raw:
            if not cols or cols[-1] != col:
                cols.append(col)
        seqs.append(tuple(cols))
    if not seqs or not pairs:
        return
    shape = Counter(len(x) for x in seqs).most_common(1)[0][0]
    same = [x for x in seqs if len(x) == shape]
    cols = []
    for k in range(shape):
        col = []
        for p in range(len(pairs)):
            vals = {x[k][p] for x in same} - {"?"}
            if len(vals) == 1:
                col.append(vals.pop())
            elif k == shape - 1 or not vals:  # the effect: the most common outcome
                votes = Counter(x[k][p] for x in same if x[k][p] not in ("?", "*"))
                col.append(votes.most_common(1)[0][0] if votes else "N")
            else:
                col.append("*")
        cols.append(tuple(col))
    t.agree = sum(1 for x in same if all(
        c == v or c == "*" or v == "?" for tc, xc in zip(cols, x) for c, v in zip(tc, xc)))
    t.rows = {p: tuple(col[k] for col in cols) for k, p in enumerate(pairs)}
