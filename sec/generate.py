"""Random but meaningful planning problems: scenes and goals for cross-checks and benchmarks.

``generate_problem(rng_or_seed, n_objects, family)`` returns a :class:`Generated` - a named
tuple ``(scene, goal, knowledge)`` that unpacks as such: ``scene`` is a scene dict in the
relations form (load it with :func:`secplan.sec.scene.scene_from_dict`), ``goal`` a goal
string, ``knowledge`` whether the problem is meant for the knowledge rules. ``n_objects``
counts every object, the table and hidden contents included (3-16). Pure stdlib (and numpy
generators are accepted): the same seed gives the same problem on every machine.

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

>>> g = generate_problem(7, 6, "tower")
>>> g.goal.startswith("put_on_top(")
True
>>> generate_problem(7, 6, "tower") == g
True
"""

from __future__ import annotations

import random
from typing import Any, NamedTuple

FAMILIES = ("tower", "clutter", "container", "board", "unsolvable")
MIN_OBJECTS, MAX_OBJECTS = 3, 16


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


def generate_problem(rng_or_seed: Any, n_objects: int, family: str | None = None) -> Generated:
    """One random problem of ``family`` (random family when ``None``) with ``n_objects`` objects."""
    if not isinstance(n_objects, int) or not MIN_OBJECTS <= n_objects <= MAX_OBJECTS:
        raise ValueError(f"n_objects: expected {MIN_OBJECTS}..{MAX_OBJECTS}, got {n_objects!r}")
    rng = _rng(rng_or_seed)
    if family is None:
        family = rng.choice(FAMILIES)
    if family not in FAMILIES:
        raise ValueError(f"family: unknown {family!r}; choose {', '.join(FAMILIES)}")
    scene, goal, knowledge = globals()[f"_{family}"](rng, n_objects)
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


def suite(n: int, seed: int, max_objects: int = MAX_OBJECTS) -> list[tuple[str, Generated]]:
    """``n`` problems cycling through the families, object counts spread over 3..max_objects."""
    rng = random.Random(seed)
    out = []
    for k in range(n):
        family = FAMILIES[k % len(FAMILIES)]
        low = {"container": 4, "board": 5}.get(family, MIN_OBJECTS)
        g = generate_problem(rng, rng.randint(low, max(low, max_objects)), family)
        out.append((f"{k:04d}-{g.scene['name']}", g))
    return out


def write_suite(n: int, seed: int, folder, *, max_objects: int = MAX_OBJECTS, write, dump) -> list[dict]:
    """Write ``suite(n, seed)`` as one scene file per problem plus ``suite.yaml``.

    ``write(path, text)`` and ``dump(data) -> str`` are passed in (atomic writes, YAML) to keep
    this module free of I/O dependencies.
    """
    from pathlib import Path

    entries = []
    for name, g in suite(n, seed, max_objects):
        scene = dict(g.scene)
        scene["goal"] = g.goal
        write(Path(folder) / f"{name}.yaml", dump(scene))
        entries.append({"scene": f"{name}.yaml", "goal": g.goal, "knowledge": g.knowledge})
    write(Path(folder) / "suite.yaml", dump({"seed": seed, "problems": entries}))
    return entries
