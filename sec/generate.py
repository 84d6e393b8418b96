"""Random but meaningful planning problems: scenes and goals for cross-checks and benchmarks.

``generate_problem(rng_or_seed, n_objects, family)`` returns a :class:`Generated` - a named
tuple ``(scene, goal, knowledge)`` that unpacks as such: ``scene`` is a scene dict in the
relations form (load it with :func:`secplan.sec.scene.scene_from_dict`), ``goal`` a goal
string, ``knowledge`` whether the problem is meant for the knowledge rules. ``n_objects``
counts every object, the table and hidden contents included (3-16; 10-40 for the scale
families). Pure stdlib (and numpy generators are accepted): the same seed gives the same
problem on every machine.

Families (thesis Sec. 3.3.3 scenarios, scaled up):

* ``tower``      - towers of several heights; move a block that has others on top onto
  another tower (scenario 2: unstack first, lower id first).
* ``clutter``    - objects side by side and in small piles; push one object to another
  (scenario 1) or put it on a crowded one.
* ``container``  - a bottle holding sauce and a bowl with things in it (scenario 3).
* ``board``      - (5-9 objects) a cutting board with things on it, a cucumber and a knife in its holder;
  cut with the knowledge rules on (scenario 4: the board must be cleared and used).
* ``unsolvable`` - goals no plan reaches: cutting with the rules on but no cutting board,
  uncovering an object that hides nothing (3-5 objects: proving it explores every state).

Scale families (``SCALE_FAMILIES``, 10-40 objects, plans of about 5-15 actions; kitchen-sized
scenes for the planner at scale, see docs/generators.md):

* ``tray_towers``  - :func:`tray_towers` with random sizes: towers on a tray that goes onto a
  plate, cups around.
* ``board_towers`` - towers on a board or tray (and a few things on the destination) that
  must be cleared before the board moves; clutter around.
* ``nested``       - a box on a tray holding a bowl with things on it, holders hiding
  contents (``contains:``); goals that need unstacking and uncovering.
* ``mixed``        - both of the above in one kitchen, the goal from one of them.

Their optimal plan length is exact by construction: :func:`expected_length`.

Blocksworld families (``BLOCKS_FAMILIES``; :mod:`secplan.sec.blocksworld`):

* ``blocks``         - 10-100 blocks (11-101 objects with the table) in a uniformly random
  state (Slaney & Thiebaux 2001), goal the complete ``on`` conjunction of a second uniformly
  random state.
* ``blocks_kitchen`` - the same with kitchen clutter (cups, plates, a cutting board) on the
  table or on top of towers: about one thing per five blocks (12-120 objects).

Relational goals (``GOAL_FAMILIES``):

* ``kitchen_goals``  - the scene of a random scale family (10-40 objects) with a random goal
  of 2-5 relation literals (``on``, ``beside``, ``touching``, ``inside``, ``absent``, some
  negated), solvable by construction: :func:`relational_goal` draws them from the end of a
  random walk of afforded actions.

>>> g = generate_problem(7, 6, "tower")
>>> g.goal.startswith("put_on_top(")
True
>>> generate_problem(7, 6, "tower") == g
True
"""

from __future__ import annotations

import itertools
import random
import re
from collections.abc import Iterator, Sequence
from typing import Any, NamedTuple

FAMILIES = ("tower", "clutter", "container", "board", "unsolvable")
MIN_OBJECTS, MAX_OBJECTS = 3, 16
SCALE_FAMILIES = ("tray_towers", "board_towers", "nested", "mixed")
SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS = 10, 40
MAX_BLOCKERS = 14  # scale plans stay at most MAX_BLOCKERS + 1 actions long
# the fewest objects an old family can have (suite() has always used these floors)
_FAMILY_MIN = {"container": 4, "board": 5}
BLOCKS_FAMILIES = ("blocks", "blocks_kitchen")
GOAL_FAMILIES = ("kitchen_goals",)
_NEW_RANGES = {"blocks": (11, 101), "blocks_kitchen": (12, 120),
               "kitchen_goals": (SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS)}
ALL_FAMILIES = FAMILIES + SCALE_FAMILIES + BLOCKS_FAMILIES + GOAL_FAMILIES


class Generated(NamedTuple):
    scene: dict[str, Any]
    goal: str
    knowledge: bool


def board_tower(height: int, clutter: int = 0) -> dict[str, Any]:
    """A fixed worst case: ``height`` blocks stacked on a board, a free plate and ``clutter``
    cups on the table; with goal ``put_on_top(board, plate)`` it needs ``height + 1`` actions.

    >>> len(board_tower(5, 4)["objects"])
    12
    """
    objs = ["table", "board", "plate"] + [f"block{i}" for i in range(height)]
    rel = ["board on table", "plate on table"]
    if height:
        rel.append("block0 on board")
    rel += [f"block{i} on block{i - 1}" for i in range(1, height)]
    for k in range(clutter):
        objs.append(f"cup{k}")
        rel.append(f"cup{k} on table")
    return {"objects": objs, "supports": ["table"], "relations": rel}


def tray_towers(towers: int, height: int, cups: int) -> dict[str, Any]:
    """The kitchen-scale benchmark: ``towers`` towers of ``height`` blocks on a tray, a free
    plate and ``cups`` cups on the table, every second cup beside the one before (cup1 beside
    cup0, cup3 beside cup2, ...). Goal ``put_on_top(tray, plate)``.

    ``3 + towers*height + cups`` objects; the blocks come tower by tower, bottom first
    (``block{t}_{h}``, ids 3, 4, ...). The optimal plan has exactly ``towers*height + 1``
    actions. Lower bound: put_on_top needs the tray free (not structure 3), and an object with
    something on it is never the main of an intermediate action, while every intermediate action
    of the built-in ontology changes only its main's relations, so every block must be moved by
    an action of its own, a tower's top first. Upper bound: each block onto the table, then the
    tray onto the plate. Sizes of the issue: (3, 3, 8) 20 objects, (4, 3, 12) 27, (5, 4, 15) 38.

    >>> scene = tray_towers(3, 3, 8)
    >>> len(scene["objects"]), scene["objects"][3:6]
    (20, ['block0_0', 'block0_1', 'block0_2'])
    """
    for name, value in (("towers", towers), ("height", height), ("cups", cups)):
        if not isinstance(value, int) or value < 0:
            raise ValueError(f"{name}: expected a whole number >= 0, got {value!r}")
    objs = ["table", "tray", "plate"]
    rel = ["tray on table", "plate on table"]
    for t in range(towers):
        below = "tray"
        for h in range(height):
            objs.append(f"block{t}_{h}")
            rel.append(f"block{t}_{h} on {below}")
            below = f"block{t}_{h}"
    for k in range(cups):
        objs.append(f"cup{k}")
        rel.append(f"cup{k} on table")
        if k % 2:
            rel.append(f"cup{k} beside cup{k - 1}")
    return {"objects": objs, "supports": ["table"], "relations": rel}


def _rng(rng_or_seed: Any) -> random.Random:
    if isinstance(rng_or_seed, random.Random):
        return rng_or_seed
    if hasattr(rng_or_seed, "integers"):  # numpy Generator
        return random.Random(int(rng_or_seed.integers(0, 2**63 - 1)))
    return random.Random(int(rng_or_seed))


def _towers(rng: random.Random, blocks: list[str], n_towers: int) -> list[list[str]]:
    """Split ``blocks`` into ``n_towers`` non-empty towers (bottom first)."""
    if not blocks:
        return []
    n_towers = max(1, min(n_towers, len(blocks)))
    cuts = sorted(rng.sample(range(1, len(blocks)), n_towers - 1)) if n_towers > 1 else []
    out, prev = [], 0
    for c in cuts + [len(blocks)]:
        out.append(blocks[prev:c])
        prev = c
    return out


def _stack_relations(towers: list[list[str]], base: str = "table") -> list[str]:
    rel = []
    for t in towers:
        rel.append(f"{t[0]} on {base}")
        rel += [f"{a} on {b}" for b, a in zip(t, t[1:])]
    return rel


def object_range(family: str) -> tuple[int, int]:
    """The object counts :func:`suite` draws for ``family``: the old families 3-16 with their
    floors (a container needs 4 objects, a cutting board 5), the scale families 10-40."""
    if family in SCALE_FAMILIES:
        return SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS
    if family in FAMILIES:
        return _FAMILY_MIN.get(family, MIN_OBJECTS), MAX_OBJECTS
    if family in _NEW_RANGES:
        return _NEW_RANGES[family]
    raise ValueError(f"family: unknown {family!r}; choose {', '.join(ALL_FAMILIES)}")


def generate_problem(rng_or_seed: Any, n_objects: int, family: str | None = None) -> Generated:
    """One random problem of ``family`` (random old family when ``None``) with ``n_objects``
    objects: 3..16 for :data:`FAMILIES`, 10..40 for :data:`SCALE_FAMILIES`, the ranges of
    :func:`object_range` for the Blocksworld and relational-goal families."""
    low, high = (SCALE_MIN_OBJECTS, SCALE_MAX_OBJECTS) if family in SCALE_FAMILIES \
        else _NEW_RANGES.get(family, (MIN_OBJECTS, MAX_OBJECTS))
    if not isinstance(n_objects, int) or not low <= n_objects <= high:
        raise ValueError(f"n_objects: expected {low}..{high}, got {n_objects!r}")
    rng = _rng(rng_or_seed)
    if family is None:
        family = rng.choice(FAMILIES)
    if family not in ALL_FAMILIES:
        raise ValueError(f"family: unknown {family!r}; choose {', '.join(ALL_FAMILIES)}")
    scene, goal, knowledge = _GENERATORS[family](rng, n_objects)
    count = len(scene["objects"]) + len(scene.get("contains", {}))
    scene["name"] = f"{family}-{count}"
    return Generated(scene, goal, knowledge)


def _tower(rng: random.Random, n: int):
    blocks = [f"block{i}" for i in range(1, n)]
    towers = _towers(rng, blocks, rng.randint(1, max(1, min(4, len(blocks) // 2))))
    tall = max(towers, key=len)
    depth = rng.randint(0, min(2, len(tall) - 1))  # how many blocks sit on main
    main = tall[len(tall) - 1 - depth]
    others = [t for t in towers if t is not tall]
    if others and rng.random() < 0.8:
        dest = rng.choice(others)
        secondary = dest[max(0, len(dest) - 1 - rng.randint(0, 1))]
    else:
        secondary = "table"
    scene = {"objects": ["table"] + blocks, "supports": ["table"],
             "relations": _stack_relations(towers)}
    return scene, f"put_on_top({main}, {secondary})", False


def _clutter(rng: random.Random, n: int):
    items = [f"item{i}" for i in range(1, n)]
    towers = _towers(rng, items, rng.randint(max(1, len(items) // 2), len(items)))
    rel = _stack_relations(towers)
    bases = [t[0] for t in towers]
    for a, b in zip(bases, bases[1:]):
        if rng.random() < 0.35:
            rel.append(f"{a} beside {b}")
    scene = {"objects": ["table"] + items, "supports": ["table"], "relations": rel}
    singles = [t[0] for t in towers if len(t) == 1]
    if len(singles) >= 2 and rng.random() < 0.6:
        a, b = rng.sample(singles, 2)
        return scene, f"push_together({a}, {b})", False
    tall = max(towers, key=len)
    main = rng.choice([t[-1] for t in towers])
    target = rng.choice([x for x in tall if x != main] or ["table"])
    return scene, f"put_on_top({main}, {target})", False


def _container(rng: random.Random, n: int):
    # table, bowl, bottle, sauce (hidden) and n-4 things, some in the bowl
    things = [f"thing{i}" for i in range(1, n - 3)]
    in_bowl = things[: rng.randint(0, min(3, len(things)))]
    rest = things[len(in_bowl):]
    rel = ["bowl on table", "bottle on table"] + [f"{t} on bowl" for t in in_bowl]
    rel += _stack_relations(_towers(rng, rest, max(1, len(rest) - 1))) if rest else []
    if rest and rng.random() < 0.4:  # something stands on the bottle
        top = rest[-1]
        rel = [r for r in rel if not r.startswith(f"{top} on ") and f" on {top}" not in r]
        rel.append(f"{top} on bottle")
    scene = {"objects": ["table", "bowl", "bottle"] + things, "supports": ["table"],
             "relations": rel, "contains": {"bottle": "sauce"},
             "kinds": {"sauce": "sauce"}}
    return scene, "pour(bottle, bowl)", rng.random() < 0.3


def _board(rng: random.Random, n: int):
    n = min(n, 9)  # the rules make plans of 3-4 steps: larger boards are out of blind search's reach
    # table, cutting_board, cucumber, knife_holder, knife and n-5 things
    things = [f"thing{i}" for i in range(1, n - 4)]
    on_board = things[: rng.randint(0, min(2, len(things)))]
    rest = things[len(on_board):]
    rel = ["cutting_board on table", "knife_holder on table", "knife on knife_holder"]
    rel += [f"{t} on cutting_board" for t in on_board]
    cuc_on = rng.choice(["table"] + rest) if rest and rng.random() < 0.4 else "table"
    rel += _stack_relations(_towers(rng, rest, max(1, len(rest))))
    if cuc_on != "table":
        rel = [r for r in rel if not r.startswith(f"{cuc_on} on ")] + [f"{cuc_on} on table"]
        rel = [r for r in rel if f" on {cuc_on}" not in r]
    rel.append(f"cucumber on {cuc_on}")
    scene = {"objects": ["table", "cutting_board", "cucumber", "knife_holder", "knife"] + things,
             "supports": ["table"], "relations": rel}
    return scene, "cut(cucumber, knife)", True


def _unsolvable(rng: random.Random, n: int):
    n = min(n, 5)  # proving unsolvability explores the whole state space
    kind = rng.choice(["no_board", "nothing_hidden"])
    if kind == "no_board":
        things = [f"thing{i}" for i in range(1, n - 3)]
        rel = ["knife_holder on table", "knife on knife_holder", "cucumber on table"]
        rel += [f"{t} on table" for t in things]
        scene = {"objects": ["table", "cucumber", "knife_holder", "knife"] + things,
                 "supports": ["table"], "relations": rel}
        return scene, "cut(cucumber, knife)", True
    blocks = [f"block{i}" for i in range(1, n)]
    scene = {"objects": ["table"] + blocks, "supports": ["table"],
             "relations": _stack_relations(_towers(rng, blocks, rng.randint(1, len(blocks))))}
    action = rng.choice(["uncover_push", "uncover_pick_place"])
    return scene, f"{action}({rng.choice(blocks)})", False


# ---------------------------------------------------------------- scale families (10-40 objects)
#
# Every scale scene is built so that its optimal plan length is known exactly: the goal's
# arguments have "blockers" (everything stacked on them) and at most one beside-neighbour to
# separate; nothing else touches them, and everything else stands apart on the table. See
# expected_length() for the argument.

_CLUTTER_KINDS = ("cup", "mug", "apple", "spoon", "jar", "lid")


class _Builder:
    """A scene under construction: objects in id order, relation strings, hidden contents."""

    def __init__(self) -> None:
        self.objects: list[str] = ["table"]
        self.relations: list[str] = []
        self.contains: dict[str, str] = {}
        self.kinds: dict[str, str] = {}
        self._used: set[str] = {"table"}
        self._counter: dict[str, int] = {}

    def count(self) -> int:
        """Objects so far, hidden contents included (what ``n_objects`` counts)."""
        return len(self.objects) + len(self.contains)

    def _name(self, base: str, numbered: bool) -> str:
        if not numbered and base not in self._used:
            name = base
        else:
            k = self._counter.get(base, 0 if numbered else 2)
            while f"{base}{k}" in self._used:
                k += 1
            self._counter[base] = k + 1
            name = f"{base}{k}"
        self._used.add(name)
        return name

    def add(self, base: str, on: str, *, numbered: bool = True) -> str:
        """A new object resting on ``on``: ``base0``, ``base1``, ... (or ``base`` itself when
        ``numbered`` is false and the name is free)."""
        name = self._name(base, numbered)
        self.objects.append(name)
        self.relations.append(f"{name} on {on}")
        return name

    def hide(self, holder: str, base: str) -> str:
        """Hide a new content inside ``holder`` (absent until uncovered or poured)."""
        name = self._name(base, True)
        self.contains[holder] = name
        return name

    def stacks(self, rng: random.Random, base: str, k: int, prefix: str, max_stacks: int) -> list[list[str]]:
        """``k`` new objects in 1..max_stacks towers on ``base`` (bottom first)."""
        if k <= 0:
            return []
        towers = _towers(rng, [""] * k, rng.randint(1, max(1, min(max_stacks, k))))
        out = []
        for t in towers:
            below, names = base, []
            for _ in t:
                below = self.add(prefix, below)
                names.append(below)
            out.append(names)
        return out

    def scene(self) -> dict[str, Any]:
        out: dict[str, Any] = {"objects": list(self.objects), "supports": ["table"],
                               "relations": list(self.relations)}
        if self.contains:
            out["contains"] = dict(self.contains)
        if self.kinds:
            out["kinds"] = dict(self.kinds)
        return out


def _blocker_budget(rng: random.Random, room: int) -> int:
    """How many blockers a goal gets: 4..14 (plans of 5..15 actions) where ``room`` allows."""
    high = max(0, min(MAX_BLOCKERS, room))
    return rng.randint(min(4, high), high)


def _scatter(b: _Builder, rng: random.Random, k: int) -> None:
    """``k`` objects on the table away from everything else: singles, small piles and pairs
    standing side by side (only among themselves, so they never block a goal)."""
    level1: list[str] = []
    tops: dict[str, int] = {}  # top of a pile -> its height
    for _ in range(k):
        r = rng.random()
        kind = rng.choice(_CLUTTER_KINDS)
        piles = [t for t, h in tops.items() if h < 3]
        if piles and r < 0.3:
            base = rng.choice(piles)
            name = b.add(kind, base)
            tops[name] = tops.pop(base) + 1
            continue
        name = b.add(kind, "table")
        if level1 and r > 0.7:
            b.relations.append(f"{name} beside {rng.choice(level1)}")
        level1.append(name)
        tops[name] = 1


def _board_part(b: _Builder, rng: random.Random, blockers: int) -> str:
    """A board (or tray) with ``blockers`` objects in towers on it and on its destination;
    returns the goal ``put_on_top(board, destination)`` (optimal: blockers + 1 actions)."""
    holder = b.add(rng.choice(("board", "tray")), "table", numbered=False)
    dest = b.add(rng.choice(("plate", "mat")), "table", numbered=False)
    on_dest = rng.randint(0, min(2, blockers - 1)) if blockers > 1 else 0
    towers = b.stacks(rng, holder, blockers - on_dest, "block", 4)
    for left, right in itertools.pairwise(towers):
        if rng.random() < 0.3:  # tower bottoms side by side on the board
            b.relations.append(f"{right[0]} beside {left[0]}")
    b.stacks(rng, dest, on_dest, "item", 1)
    return f"put_on_top({holder}, {dest})"


_NESTED_GOALS = ("uncover", "bowl", "box", "pour")


def _nested_fixed(kind: str) -> int:
    """Objects a nested part needs besides its blockers: tray, box, bowl and the goal's extras
    (a hidden content and its holder, a plate, a jug of milk, a neighbour)."""
    return 3 + {"uncover": 3, "bowl": 1, "box": 1, "pour": 2}[kind]


def _nested_part(b: _Builder, rng: random.Random, kind: str, blockers: int) -> str:
    """Tray on the table, box on the tray, bowl on the box, and the goal ``kind``:

    * ``uncover`` - a cup hiding a bead, on the table or the tray, under a pile, perhaps beside
      one neighbour: ``uncover_*(cup)``; optimal: pile + (1 if a neighbour, or for
      ``uncover_push`` from the tray) + 1 (a pile on the tray with no neighbour stays one
      short of the budget, so either goal fits it).
    * ``bowl`` / ``box`` - ``put_on_top(bowl|box, plate)``, ``blockers`` things on the bowl (and
      the box); optimal: everything above it + 1 (for the box the bowl counts too: blockers + 2).
    * ``pour`` - a jug of milk under a pile, the bowl under another: ``pour(jug, bowl)``;
      optimal: both piles + 1.
    """
    tray = b.add("tray", "table", numbered=False)
    box = b.add("box", tray, numbered=False)
    bowl = b.add("bowl", box, numbered=False)
    if kind == "uncover":
        beside = rng.random() < 0.5
        pile = blockers - beside
        where = rng.choice(("table", tray))
        if where == tray and not beside:
            # uncover_push from the tray moves the cup first: keep the plan within the budget
            pile = min(pile, MAX_BLOCKERS - 1)
        cup = b.add("cup", where)
        b.hide(cup, "bead")
        b.stacks(rng, cup, pile, "thing", 1)
        if beside:
            other = box if where == tray else b.add("mug", "table")
            b.relations.append(f"{cup} beside {other}")
        else:  # the neighbour's object stands apart
            b.add("mug", "table")
        return f"{rng.choice(('uncover_pick_place', 'uncover_push'))}({cup})"
    if kind in ("bowl", "box"):
        plate = b.add("plate", "table", numbered=False)
        if kind == "box":  # the bowl is a blocker of its own
            blockers = min(blockers, MAX_BLOCKERS - 1)
        on_box = rng.randint(0, min(2, blockers)) if kind == "box" else 0
        on_bowl = blockers - on_box
        b.stacks(rng, bowl, on_bowl, "thing", 2)
        b.stacks(rng, box, on_box, "item", 1)
        return f"put_on_top({bowl if kind == 'bowl' else box}, {plate})"
    jug = b.add("jug", rng.choice(("table", tray)), numbered=False)
    b.hide(jug, "milk")
    b.kinds["milk0"] = "milk"
    on_jug = rng.randint(0, blockers)
    b.stacks(rng, jug, on_jug, "item", 1)
    b.stacks(rng, bowl, blockers - on_jug, "thing", 2)
    return f"pour({jug}, {bowl})"


def _tray_towers(rng: random.Random, n: int):
    """:func:`tray_towers` with random sizes: 1-5 towers, towers*height between 4 and the drawn
    budget of 4..14 blocks (less where ``n`` leaves no room), the rest cups."""
    blockers = _blocker_budget(rng, n - 3)
    low = min(4, blockers)
    shapes = [(t, h) for t in range(1, 6) for h in range(1, blockers + 1) if low <= t * h <= blockers]
    towers, height = rng.choice(shapes)
    return tray_towers(towers, height, n - 3 - towers * height), "put_on_top(tray, plate)", False


def _board_towers(rng: random.Random, n: int):
    b = _Builder()
    goal = _board_part(b, rng, _blocker_budget(rng, n - 3))
    _scatter(b, rng, n - b.count())
    return b.scene(), goal, False


def _nested(rng: random.Random, n: int):
    b = _Builder()
    kind = rng.choice(_NESTED_GOALS)
    goal = _nested_part(b, rng, kind, _blocker_budget(rng, n - 1 - _nested_fixed(kind)))
    _scatter(b, rng, n - b.count())
    return b.scene(), goal, False


def _mixed(rng: random.Random, n: int):
    """A kitchen with a board part and a nested part in random order; the goal comes from one of
    them (its blockers get the budget), the other is scenery with up to 3 blockers of its own.
    Both parts' fixed objects leave room for only 2-6 blockers below about 14 objects."""
    b = _Builder()
    active = rng.choice(("board", "nested"))
    kind = rng.choice(_NESTED_GOALS if active == "nested" else ("bowl", "box"))
    fixed = 1 + 2 + _nested_fixed(kind)
    scenery = rng.randint(0, max(0, min(3, n - fixed - 4)))
    blockers = _blocker_budget(rng, n - fixed - scenery - (kind == "box"))
    counts = {"board": blockers, "nested": scenery} if active == "board" \
        else {"board": scenery, "nested": blockers}
    parts = ["board", "nested"] if rng.random() < 0.5 else ["nested", "board"]
    goal = ""
    for part in parts:
        g = _board_part(b, rng, counts[part]) if part == "board" \
            else _nested_part(b, rng, kind, counts[part])
        if part == active:
            goal = g
    _scatter(b, rng, n - b.count())
    return b.scene(), goal, False


# ---------------------------------------------------------------- Blocksworld families
def blocks_clutter(n_objects: int, rng: random.Random) -> int:
    """How many clutter things a ``blocks_kitchen`` scene of ``n_objects`` gets: 1 to about
    one per five blocks, as many more as keep the blocks at most 100."""
    low = max(1, n_objects - 1 - 100)
    high = max(low, min((n_objects - 1) // 6, n_objects - 11))
    return rng.randint(low, high)


def _blocks(rng: random.Random, n: int):
    from secplan.sec.blocksworld import random_problem

    scene, goal = random_problem(rng, n - 1)
    return scene, goal, False


def _blocks_kitchen(rng: random.Random, n: int):
    from secplan.sec.blocksworld import random_problem

    clutter = blocks_clutter(n, rng)
    scene, goal = random_problem(rng, n - 1 - clutter, clutter)
    return scene, goal, False


# ---------------------------------------------------------------- relational goals
class Walk(NamedTuple):
    """What :func:`relational_goal` drew: the goal, the walk's steps (labels) that reach it,
    and the scene at the walk's end (relations form)."""

    goal: str
    steps: list[str]
    end: dict[str, Any]


def _literals(world, state) -> dict[str, set]:
    """The relation literals that hold in ``state``, by kind, as name tuples."""
    from secplan.sec.state import bits, derived_relations

    names = world.all_names(state)
    on, beside = derived_relations(world, state)
    sup = world.supports
    n = len(state.adj)
    present = [i for i in range(n) if not state.absent >> i & 1]
    def pair(i: int, j: int) -> tuple[str, str]:  # a support, if any, named second
        return (names[j], names[i]) if sup >> i & 1 else (names[i], names[j])

    return {
        "on": {(names[i], names[j]) for i, j in on},
        "beside": {(names[i], names[j]) for i, j in beside
                   if not (sup >> i & 1 or sup >> j & 1)},
        "touching": {pair(i, j) for i in present for j in bits(state.adj[i]) if i < j},
        "inside": {(names[h], names[holder]) for h, holder in state.inside},
        "absent": {(names[i],) for i in bits(state.absent)},
    }


def _random_step(rng: random.Random, actions, world, state):
    """One afforded intermediate action, drawn at random: the candidates (action, arguments)
    are tried in random order until the engine applies one. ``None`` when none applies."""
    from secplan.sec.engine import try_action
    from secplan.sec.state import Analysis

    n = len(state.adj)
    present = [i for i in range(n) if not state.absent >> i & 1]
    movable = [i for i in present if not world.supports >> i & 1]
    cands = [(a, (m, *rest)) for a in actions for m in movable
             for rest in itertools.product(present, repeat=len(a.args) - 1) if m not in rest]
    rng.shuffle(cands)
    an = Analysis(state, world.supports)
    for action, args in cands:
        out = try_action(action, world, state, an, dict(zip(action.args, args)), explain=False)
        if out.ok:
            names = world.all_names(state)
            return f"{action.id}({', '.join(names[i] for i in args)})", out.state
    return None


def relational_goal(rng: random.Random, scene: dict[str, Any], *, ontology=None,
                    steps: tuple[int, int] = (2, 6), literals: tuple[int, int] = (2, 5),
                    tries: int = 20) -> Walk:
    """A random relational goal for ``scene`` (a scene dict) that is solvable by
    construction: a random walk of ``steps`` afforded intermediate actions (the engine's
    successors, drawn uniformly among the afforded ones' candidates) ends in a scene, and
    ``literals`` relation literals are drawn from what holds there - at least one that does
    not hold at the start (so the goal is not met at once), and, where some exist, negated
    literals (``not touching(x, y)``, ``not on(x, y)``, ``not absent(x)``, ...) of relations
    that held at the start and no longer do. The walk itself is a plan, so the optimum is at
    most its length. Raises ``ValueError`` when ``tries`` walks change nothing."""
    from secplan.sec.scene import scene_from_dict, scene_to_dict

    onto = ontology if ontology is not None else _ontology()
    sc = scene_from_dict(scene)
    world = sc.world
    actions = sorted(onto.intermediate(), key=lambda a: a.number)
    start = _literals(world, sc.state)
    for _ in range(tries):
        state, labels = sc.state, []
        for _k in range(rng.randint(*steps)):
            nxt = _random_step(rng, actions, world, state)
            if nxt is None:
                break
            labels.append(nxt[0])
            state = nxt[1]
        end = _literals(world, state)
        # touching(x, y) says less than on / beside of the same pair: leave it out there
        said = {frozenset(p) for lits in (start, end) for p in lits["on"] | lits["beside"]}
        new = sorted((k, args) for k, held in end.items() for args in held - start[k]
                     if k != "touching" or frozenset(args) not in said)
        gone = sorted((k, args) for k, held in start.items() for args in held - end[k]
                      if k != "touching" or frozenset(args) not in said)
        same = sorted((k, args) for k, held in end.items() for args in held & start[k]
                      if k in ("on", "beside", "inside"))
        if not new and not gone:
            continue
        want = rng.randint(*literals)
        pos = [(k, a, True) for k, a in new]
        neg = [(k, a, False) for k, a in gone]
        rng.shuffle(pos)
        rng.shuffle(neg)
        chosen = pos[:1] if pos else neg[:1]
        pool = pos[1:] + (neg[1:] if not pos else neg)
        rng.shuffle(pool)
        chosen += pool[: want - 1]
        if len(chosen) < want and same:  # pad with relations that hold throughout
            chosen += [(k, a, True) for k, a in rng.sample(same, min(len(same), want - len(chosen)))]
        goal = ", ".join(("" if positive else "not ") + f"{k}({', '.join(a)})"
                         for k, a, positive in chosen)
        return Walk(goal, labels, scene_to_dict(sc, state))
    raise ValueError("scene: no random walk changed a relation; nothing to build a goal from")


_ONTOLOGY: list = []


def _ontology():
    """The built-in ontology, loaded once per process (relational goals need the engine)."""
    from secplan.sec.ontology import load_ontology

    if not _ONTOLOGY:
        _ONTOLOGY.append(load_ontology())
    return _ONTOLOGY[0]


def _kitchen_goals(rng: random.Random, n: int):
    base = rng.choice(SCALE_FAMILIES)
    scene, _goal, _kn = _GENERATORS[base](rng, n)
    return scene, relational_goal(rng, scene).goal, False


_GOAL_ARGS = re.compile(r"^\s*(\w+)\s*\((.*)\)\s*$")


def expected_length(scene: dict[str, Any], goal: str) -> int | None:
    """The optimal plan length of a scale-family problem, or ``None`` for goals it has no
    argument for (the old families', knowledge rules, scenes in matrix form).

    ``put_on_top(m, s)`` and ``pour(m, s)``: |above(m) ∪ above(s)| + 1,
    ``uncover_pick_place(m)``: |above(m)| + (1 if something stands beside m) + 1,
    ``uncover_push(m)``: |above(m)| + (1 if something stands beside m or m rests on an object
    that is no support) + 1, where above(x) is everything stacked on x through ``"A on B"``
    relations. Lower bound (any scene given by such relations): the
    target needs its arguments free (not structure 3; uncovering also not structure 2); an
    object with something on it is never the main of an intermediate action, and every
    intermediate action of the built-in ontology changes only its main's relations, so each
    object above must be moved by an action of its own, and a beside relation of m needs one
    more action moving m or its neighbour; a push needs everything m touches on m's own
    support (``same_support``), which the object under m is not, so m itself must move (and
    that one move also ends a beside relation). Upper bound (the scale families, where nothing else
    touches the arguments and they do not touch each other): move each object above onto the
    table, top first, push m apart from its neighbour (for ``uncover_push`` on an object: put m
    onto the table instead), then the target.
    """
    m = _GOAL_ARGS.match(goal)
    if not m or "relations" not in scene:
        return None
    action, args = m.group(1), [a.strip() for a in m.group(2).split(",")]
    on: dict[str, list[str]] = {}
    beside: set[str] = set()
    for rel in scene["relations"]:
        a, verb, c = rel.split()
        if verb == "on":
            on.setdefault(c, []).append(a)
        elif verb == "beside":
            beside.update((a, c))

    def above(x: str) -> set[str]:
        out, todo = set(), list(on.get(x, []))
        while todo:
            y = todo.pop()
            if y not in out:
                out.add(y)
                todo += on.get(y, [])
        return out

    if action in ("put_on_top", "pour") and len(args) == 2:
        return len(above(args[0]) | above(args[1])) + 1
    if action == "uncover_pick_place" and len(args) == 1:
        return len(above(args[0])) + (args[0] in beside) + 1
    if action == "uncover_push" and len(args) == 1:
        # a push keeps main on its support (same_support with everything main touches), so
        # main resting on a non-support (a tray) must first be moved; one put_on_top onto the
        # table also ends a beside relation of main
        supports = set(scene.get("supports", ()))
        on_object = any(x == args[0] and y not in supports
                        for y, xs in on.items() for x in xs)
        return len(above(args[0])) + (on_object or args[0] in beside) + 1
    return None


def suite(n: int, seed: int, max_objects: int = MAX_OBJECTS, *,
          families: Sequence[str] | None = None,
          objects: tuple[int, int] | None = None) -> list[tuple[str, Generated]]:
    """``n`` problems cycling through ``families`` (default: the old :data:`FAMILIES`), object
    counts drawn uniformly from ``objects`` = (low, high) (default: 3..max_objects) clipped to
    each family's limits (:func:`object_range`).

    The defaults draw exactly what they always drew: cross-check suites are regenerated from
    their seeds. A range outside a family's limits is a ``ValueError`` naming the family.
    """
    fams = tuple(families) if families is not None else FAMILIES
    if not fams:
        raise ValueError("families: give at least one family")
    if objects is None and not MIN_OBJECTS <= max_objects <= MAX_OBJECTS:
        raise ValueError(f"max_objects: expected {MIN_OBJECTS}..{MAX_OBJECTS}, got {max_objects!r}")
    lo, hi = objects if objects is not None else (MIN_OBJECTS, max_objects)
    if lo > hi:
        raise ValueError(f"objects: empty range {lo}-{hi}")
    for family in dict.fromkeys(fams):
        flo, fhi = object_range(family)
        if objects is not None and (hi < flo or lo > fhi):
            raise ValueError(f"objects: {family} takes {flo}..{fhi} objects, not {lo}-{hi}")
    return list(_draw(n, seed, fams, lo, hi))


def iter_suite(n: int, seed: int, max_objects: int = MAX_OBJECTS, *,
               families: Sequence[str] | None = None,
               objects: tuple[int, int] | None = None) -> Iterator[tuple[str, Generated]]:
    """:func:`suite` one problem at a time (the same problems, in the same order): a suite
    of any size is written with the memory of one problem. Arguments are checked at once,
    not when the first problem is drawn."""
    fams = tuple(families) if families is not None else FAMILIES
    suite(0, seed, max_objects, families=fams, objects=objects)  # the same checks
    lo, hi = objects if objects is not None else (MIN_OBJECTS, max_objects)
    return _draw(n, seed, fams, lo, hi)


def _draw(n: int, seed: int, fams: tuple[str, ...], lo: int, hi: int) -> Iterator[tuple[str, Generated]]:
    rng = random.Random(seed)
    for k in range(n):
        family = fams[k % len(fams)]
        flo, fhi = object_range(family)
        low = max(lo, flo)  # below a family's floor: the floor (as suite() always did)
        g = generate_problem(rng, rng.randint(low, max(low, min(hi, fhi))), family)
        yield f"{k:04d}-{g.scene['name']}", g


#: each family's generator ``(rng, n_objects) -> (scene, goal, knowledge)``, by name
_GENERATORS = {
    "tower": _tower, "clutter": _clutter, "container": _container, "board": _board,
    "unsolvable": _unsolvable, "tray_towers": _tray_towers, "board_towers": _board_towers,
    "nested": _nested, "mixed": _mixed, "blocks": _blocks, "blocks_kitchen": _blocks_kitchen,
    "kitchen_goals": _kitchen_goals,
}
