"""Blocksworld as SEC scenes: the IPC problems converted, and uniformly random states.

Blocksworld maps onto the ontology directly: blocks are objects, the table is the support,
``A on B`` is a touching relation one level up, and a Blocksworld move (pick-up + put-down,
or unstack + stack, in the classical 4-operator encoding) is one ``put_on_top`` of the
ontology. The optimum in secplan's actions is therefore the 4-operator plan length / 2.

Two halves:

* **IPC problems.** :func:`parse_problem` reads exactly the form of the IPC-2000
  Blocksworld (track 1, untyped) problem files - ``:objects``, an ``:init`` of ``ON``,
  ``ONTABLE``, ``CLEAR`` and ``HANDEMPTY`` and a ``:goal`` conjunction of ``ON`` (and
  ``ONTABLE``) - and checks that the initial state is a proper Blocksworld state;
  :func:`problem_scene` turns it into a scene dict (relations form, names lower-cased, the
  relational goal ``on(a, b), on(c, table), ...``), :func:`scene_yaml` into a scene file.
* **Random states** (Slaney & Thiebaux 2001). :func:`count_states` counts the states of
  ``n`` labelled blocks, :func:`state_from_index` maps every number below that count to a
  different state, :func:`random_state` draws one uniformly, and :func:`random_problem`
  builds a scene (with optional kitchen clutter) and the complete ``on`` goal of a second
  uniformly drawn state.

>>> count_states(3), count_states(4)
(13, 73)
>>> sorted(state_from_index(["a", "b"], 2).items())
[('a', 'b'), ('b', 'table')]
"""

from __future__ import annotations

import random
import re
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from secplan import readers
from secplan.errors import InputError

TABLE = "table"
CLUTTER_KINDS = ("cup", "plate", "cutting_board")
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")


# ------------------------------------------------------------------------------ IPC problems
@dataclass(frozen=True)
class BlocksProblem:
    """One Blocksworld problem: ``on[x]`` is what block ``x`` rests on (``"table"`` or a
    block) in the initial state; ``goal`` is the goal conjunction as ``(x, y)`` pairs, ``y``
    ``"table"`` for ``ONTABLE``. Names are lower-cased; ``blocks`` keep the file's order."""

    name: str
    blocks: tuple[str, ...]
    on: dict[str, str]
    goal: tuple[tuple[str, str], ...]

    def towers(self) -> list[list[str]]:
        """The initial towers, bottom first, ordered by their bottom block's position."""
        return towers_of(self.on, self.blocks)


def _tokens(text: str) -> list[str]:
    text = re.sub(r";[^\n]*", " ", text)
    return text.replace("(", " ( ").replace(")", " ) ").split()


def _sexpr(tokens: list[str], where: str) -> list:
    """The one s-expression of ``tokens`` as nested lists."""
    stack: list[list] = [[]]
    for tok in tokens:
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise InputError("unbalanced ')'", where=where)
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    if len(stack) != 1:
        raise InputError("unbalanced '(': the file ends inside an expression", where=where)
    if len(stack[0]) != 1 or not isinstance(stack[0][0], list):
        raise InputError("expected one (define (problem ...) ...) expression", where=where)
    return stack[0][0]


def _atom(expr: Any, where: str) -> tuple[str, tuple[str, ...]]:
    if not isinstance(expr, list) or not expr or not all(isinstance(t, str) for t in expr):
        raise InputError(f"expected a ground atom like (ON A B), got {_show(expr)}", where=where)
    return expr[0].lower(), tuple(t.lower() for t in expr[1:])


def _show(expr: Any) -> str:
    return "(" + " ".join(_show(e) for e in expr) + ")" if isinstance(expr, list) else str(expr)


def parse_problem(text: str, source: str = "<problem>") -> BlocksProblem:
    """Read an IPC-2000 Blocksworld problem (the 4-operator domain ``BLOCKS``).

    Raises :class:`~secplan.errors.InputError` naming ``source`` and the section for anything
    outside that form or an initial state that is not a Blocksworld state (a block on two
    things, two blocks on one, a cycle, ``CLEAR`` wrong, no ``HANDEMPTY``)."""
    expr = _sexpr(_tokens(text), source)
    if not expr or str(expr[0]).lower() != "define":
        raise InputError("expected (define (problem NAME) ...)", where=source)
    name = None
    sections: dict[str, list] = {}
    for part in expr[1:]:
        if not isinstance(part, list) or not part or not isinstance(part[0], str):
            raise InputError(f"unexpected {_show(part)} in define", where=source)
        head = part[0].lower()
        if head == "problem" and len(part) == 2 and isinstance(part[1], str):
            name = part[1]
        elif head in (":domain", ":objects", ":init", ":goal"):
            sections[head] = part[1:]
        else:
            raise InputError(f"unexpected section {part[0]} (this reader takes :domain, "
                             ":objects, :init and :goal)", where=source)
    for need in (":objects", ":init", ":goal"):
        if need not in sections:
            raise InputError(f"{need}: missing", where=source)
    if name is None:
        raise InputError("(problem NAME): missing", where=source)
    if ":domain" in sections and [str(t).lower() for t in sections[":domain"]] != ["blocks"]:
        raise InputError(f":domain: expected BLOCKS, got {_show(sections[':domain'])}", where=source)

    blocks: list[str] = []
    for tok in sections[":objects"]:
        if not isinstance(tok, str) or tok == "-" or not _NAME.match(tok):
            raise InputError(f":objects: {_show(tok)} is not a block name (untyped names only)",
                             where=source)
        b = tok.lower()
        if b == TABLE or b in blocks:
            raise InputError(f":objects: {tok} " + ("is reserved for the support" if b == TABLE
                                                    else "is listed twice"), where=source)
        blocks.append(b)
    known = set(blocks)

    def check(args: tuple[str, ...], arity: int, pred: str, sec: str) -> None:
        if len(args) != arity:
            raise InputError(f"{sec}: {pred.upper()} takes {arity} block(s), got {len(args)}",
                             where=source)
        for a in args:
            if a not in known:
                raise InputError(f"{sec}: {a} is not in :objects", where=source)

    on: dict[str, str] = {}
    clear: set[str] = set()
    handempty = False
    for item in sections[":init"]:
        pred, args = _atom(item, f"{source}: :init")
        if pred == "handempty":
            check(args, 0, pred, ":init")
            handempty = True
            continue
        if pred not in ("on", "ontable", "clear"):
            raise InputError(f":init: unexpected {pred.upper()} (this reader takes ON, ONTABLE, "
                             "CLEAR, HANDEMPTY)", where=source)
        check(args, {"on": 2, "ontable": 1, "clear": 1}[pred], pred, ":init")
        if pred == "clear":
            clear.add(args[0])
            continue
        x, below = args[0], (args[1] if pred == "on" else TABLE)
        if x == below:
            raise InputError(f":init: {x} cannot rest on itself", where=source)
        if x in on and on[x] != below:
            raise InputError(f":init: {x} rests on both {on[x]} and {below}", where=source)
        on[x] = below
    if not handempty:
        raise InputError(":init: HANDEMPTY missing (a problem starts with the hand empty)",
                         where=source)
    for b in blocks:
        if b not in on:
            raise InputError(f":init: {b} rests on nothing (no ON or ONTABLE)", where=source)
    under: dict[str, str] = {}
    for x, y in on.items():
        if y != TABLE:
            if y in under:
                raise InputError(f":init: both {under[y]} and {x} rest on {y}", where=source)
            under[y] = x
    for b in blocks:
        seen, y = {b}, on[b]
        while y != TABLE:
            if y in seen:
                raise InputError(f":init: the blocks under {b} form a cycle", where=source)
            seen.add(y)
            y = on[y]
        if (b in clear) != (b not in under):
            raise InputError(f":init: CLEAR {b} is " + ("given but " + under[b] + " rests on it"
                                                         if b in clear else "missing"), where=source)

    goal_expr = sections[":goal"]
    if len(goal_expr) != 1:
        raise InputError(":goal: expected one (AND ...) or one atom", where=source)
    g = goal_expr[0]
    conj = g[1:] if isinstance(g, list) and g and str(g[0]).lower() == "and" else [g]
    goal: list[tuple[str, str]] = []
    for item in conj:
        pred, args = _atom(item, f"{source}: :goal")
        if pred not in ("on", "ontable"):
            raise InputError(f":goal: unexpected {pred.upper()} (this reader takes ON and "
                             "ONTABLE)", where=source)
        check(args, 2 if pred == "on" else 1, pred, ":goal")
        goal.append((args[0], args[1] if pred == "on" else TABLE))
    return BlocksProblem(name, tuple(blocks), on, tuple(goal))


def read_problem(path: str | Path) -> BlocksProblem:
    """:func:`parse_problem` of a file; an unreadable file is an :class:`InputError`."""
    return parse_problem(readers.read_text(path, "text", what="a PDDL problem file"), str(path))


def towers_of(on: dict[str, str], blocks: Sequence[str] | None = None) -> list[list[str]]:
    """Towers (bottom first) of an ``on`` map, in the order of their bottom blocks."""
    order = list(blocks) if blocks is not None else list(on)
    above = {y: x for x, y in on.items() if y != TABLE}
    out = []
    for b in order:
        if on[b] == TABLE:
            t = [b]
            while t[-1] in above:
                t.append(above[t[-1]])
            out.append(t)
    return out


def goal_text(goal: Sequence[tuple[str, str]]) -> str:
    """The relational goal ``on(a, b), on(c, table)`` of ``(x, y)`` pairs."""
    return ", ".join(f"on({x}, {y})" for x, y in goal)


def problem_scene(problem: BlocksProblem, name: str | None = None) -> dict[str, Any]:
    """The scene dict of an IPC problem (``name`` defaults to the problem's own):
    ``objects`` [table, blocks in the file's order],
    ``supports`` [table], one relation per block (``"c on table"``, ``"a on b"``, tower by
    tower, bottom first) and ``goal`` the relational goal of the problem's conjunction."""
    rel = [f"{b} on {below}" for t in problem.towers() for b, below in zip(t, [TABLE, *t])]
    out: dict[str, Any] = {"name": name or problem.name}
    out.update({"objects": [TABLE, *problem.blocks], "supports": [TABLE], "relations": rel,
                "goal": goal_text(problem.goal)})
    return out


def scene_yaml(scene: dict[str, Any], comment: str = "") -> str:
    """A scene dict of this module as a readable scene file (relations quoted, one a line)."""
    import json

    lines = [f"# {ln}".rstrip() for ln in comment.splitlines()]
    for key in ("name", "description"):
        if key in scene:
            lines.append(f"{key}: {json.dumps(scene[key])}")
    lines.append(f"objects: [{', '.join(scene['objects'])}]")
    lines.append(f"supports: [{', '.join(scene['supports'])}]")
    lines.append("relations:")
    lines += [f'  - "{r}"' for r in scene["relations"]]
    if "goal" in scene:
        lines.append(f"goal: {json.dumps(scene['goal'])}")
    return "\n".join(lines) + "\n"


def convert_folder(src: str | Path, dst: str | Path, names: Sequence[str] | None = None,
                   source_note: str = "") -> list[Path]:
    """Convert ``src/<name>.pddl`` (every ``probBLOCKS-*.pddl`` when ``names`` is None) to
    ``dst/<name>.yaml``; every file is parsed before any is written, writes are atomic."""
    from secplan.atomic import write_text

    src, dst = Path(src), Path(dst)
    files = [src / f"{n}.pddl" for n in names] if names is not None else \
        sorted(src.glob("probBLOCKS-*.pddl"), key=_problem_order)
    if not files:
        raise InputError("no probBLOCKS-*.pddl files", where=str(src))
    problems = [(f, read_problem(f)) for f in files]
    out = []
    for f, p in problems:
        note = (f"IPC-2000 Blocksworld (track 1) {f.stem}, converted from {f.name} by "
                f"secplan.sec.blocksworld.\n{source_note}").rstrip()
        text = scene_yaml(problem_scene(p, f.stem), note)
        target = dst / f"{f.stem}.yaml"
        write_text(target, text)
        out.append(target)
    return out


def _problem_order(path: Path) -> tuple[int, int]:
    m = re.search(r"(\d+)-(\d+)$", path.stem)
    return (int(m.group(1)), int(m.group(2))) if m else (10**9, 0)


# ----------------------------------------------------------------- uniformly random states
#
# Slaney & Thiebaux, "Blocks World revisited", Artificial Intelligence 125 (2001) 119-153,
# Sec. 2: a state is built from n "floating" towers (initially one block each) and k towers
# already on the table ("grounded"): take a floating tower and either put it on the table or
# put it on top of one of the other n - 1 + k towers. g(n, k), the number of states that can
# be completed from such a situation, satisfies g(0, k) = 1 and
#     g(n, k) = g(n - 1, k + 1) + (n - 1 + k) g(n - 1, k),
# and g(n, 0) is the number of Blocksworld states of n blocks (1, 3, 13, 73, 501, ...).
# Choosing "table" with probability g(n-1, k+1) / g(n, k) and each tower otherwise with
# probability g(n-1, k) / g(n, k) makes every state equally likely.


@lru_cache(maxsize=None)
def _g(n: int, k: int) -> int:
    row = [1] * (n + k + 1)  # g(0, j) for j = 0..n+k
    for m in range(1, n + 1):  # row becomes g(m, j) for j = 0..n+k-m
        row = [row[j + 1] + (m - 1 + j) * row[j] for j in range(n + k + 1 - m)]
    return row[k]


def count_states(n: int) -> int:
    """The number of Blocksworld states of ``n`` labelled blocks (exact; OEIS A000262)."""
    if not isinstance(n, int) or n < 0:
        raise ValueError(f"n: expected a whole number >= 0, got {n!r}")
    return _g(n, 0)


def state_from_index(blocks: Sequence[str], index: int) -> dict[str, str]:
    """The ``index``-th state (0 <= index < count_states(len(blocks))) as an ``on`` map
    ``{block: "table" or the block under it}``: a bijection onto the states, read as the
    mixed-radix digits of Slaney & Thiebaux's construction (the floating tower of the first
    remaining block goes to the table, or onto the j-th other tower)."""
    n = len(blocks)
    if len(set(blocks)) != n:
        raise ValueError("blocks: names must be distinct")
    total = _g(n, 0)
    if not isinstance(index, int) or not 0 <= index < total:
        raise ValueError(f"index: expected 0..{total - 1}, got {index!r}")
    floating: list[list[str]] = [[b] for b in blocks]
    grounded: list[list[str]] = []
    on: dict[str, str] = {}
    while floating:
        m, k = len(floating), len(grounded)
        x = floating.pop(0)
        to_table = _g(m - 1, k + 1)
        if index < to_table:
            on[x[0]] = TABLE
            grounded.append(x)
            continue
        j, index = divmod(index - to_table, _g(m - 1, k))
        target = (floating + grounded)[j]
        on[x[0]] = target[-1]
        target.extend(x)
    return on


def random_state(rng: random.Random, blocks: Sequence[str]) -> dict[str, str]:
    """A uniformly random state of ``blocks`` (every one of the ``count_states`` equally
    likely), as an ``on`` map."""
    return state_from_index(blocks, rng.randrange(_g(len(blocks), 0)))


def random_problem(rng: random.Random, n_blocks: int, clutter: int = 0, *,
                   name: str | None = None) -> tuple[dict[str, Any], str]:
    """A random Blocksworld problem as a scene dict and goal: initial and goal state drawn
    independently and uniformly (:func:`random_state`); the goal is the complete ``on``
    conjunction of the goal state (``on(x, table)`` for its bottom blocks included).

    ``clutter`` kitchen things (cups, plates, one cutting board) are added after the blocks,
    each on the table or on top of a tower (a block or a thing already on one), never named in
    the goal. Blocks are ``b1`` .. ``bN``."""
    if not isinstance(n_blocks, int) or n_blocks < 1:
        raise ValueError(f"n_blocks: expected a whole number >= 1, got {n_blocks!r}")
    if not isinstance(clutter, int) or clutter < 0:
        raise ValueError(f"clutter: expected a whole number >= 0, got {clutter!r}")
    blocks = [f"b{i}" for i in range(1, n_blocks + 1)]
    start = random_state(rng, blocks)
    goal = random_state(rng, blocks)
    towers = towers_of(start, blocks)
    rel = [f"{b} on {below}" for t in towers for b, below in zip(t, [TABLE, *t])]
    objects = [TABLE, *blocks]
    tops = [t[-1] for t in towers]
    counts: dict[str, int] = {}
    for _ in range(clutter):
        kind = rng.choice(CLUTTER_KINDS if "cutting_board" not in objects else CLUTTER_KINDS[:2])
        if kind == "cutting_board":
            thing = kind
        else:
            thing = f"{kind}{counts.get(kind, 0)}"
            counts[kind] = counts.get(kind, 0) + 1
        if tops and rng.random() < 0.35:
            k = rng.randrange(len(tops))
            rel.append(f"{thing} on {tops[k]}")
            tops[k] = thing
        else:
            rel.append(f"{thing} on {TABLE}")
        objects.append(thing)
    goal_pairs = [(b, below) for t in towers_of(goal, blocks) for b, below in zip(t, [TABLE, *t])]
    scene = {"objects": objects, "supports": [TABLE], "relations": rel}
    if name:
        scene["name"] = name
    return scene, goal_text(goal_pairs)
