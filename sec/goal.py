"""Goals: a target action, a set of relations, or a sequence of them.

* **Target action** (thesis Sec. 3.2.6): ``put_on_top(cutting_board, plate)`` or
  ``put_on_top(main=cutting_board, secondary=plate)``. Reached when the target action's
  preconditions hold; the plan then ends with the target action.
* **Relations** the final scene must hold: ``on(cutting_board, plate), beside(cup, box),
  inside(sauce, bottle), touching(a, b), absent(coin)``, each optionally negated with ``not``
  or ``!``. The plan is the intermediate actions that make them all true (it may be empty).
* **Sequence**: stages separated by ``;`` - ``cut(cucumber, knife); put_on_top(cucumber_piece1,
  plate)`` - planned as one search: the plan takes each target action in order (a relation
  stage must hold at some point between the stage before it and the one after) and ends with
  the last stage. Objects a target makes (pieces, ``<parent>_piece<k>``) can be named by later
  stages.

In YAML a scene's ``goal:`` is such a string, or a list of stages (each a string; a stage that
is a list of strings is a set of relations). :func:`parse_goal_spec` reads all forms;
:func:`parse_goal` only a single target action (what the PDDL export of targets and the robot
loop take). :func:`resolve_goal` is what every planner, exporter and validator calls with a
scene: it reads a string or list against the scene's objects and supports and passes an
already parsed goal through.

>>> from secplan.sec.ontology import load_ontology
>>> onto = load_ontology()
>>> names = ["table", "cucumber", "knife", "plate"]
>>> g = parse_goal_spec("cut(cucumber, knife); put_on_top(cucumber_piece1, plate)", onto, names)
>>> [str(s) for s in g.stages]
['cut(cucumber, knife)', 'put_on_top(cucumber_piece1, plate)']
>>> str(parse_goal_spec("on(cucumber, plate), not touching(knife, plate)", onto, names))
'on(cucumber, plate), not touching(knife, plate)'
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Union

from secplan.sec.ontology import Action, Ontology
from secplan.sec.state import bits, piece_name

from secplan.errors import InputError, suggest

if TYPE_CHECKING:
    from secplan.sec.scene import Scene

GOAL_RE = re.compile(r"^\s*([A-Za-z][\w \-/&]*?)\s*\((.*)\)\s*$")


@dataclass(frozen=True)
class Goal:
    """A target action with its argument objects (by role, as names)."""

    action: Action
    args: dict[str, str]

    def __str__(self) -> str:
        return f"{self.action.id}({', '.join(self.args[r] for r in self.action.args)})"


def parse_goal(text: str, ontology: Ontology, names: list[str] | None = None,
               supports: set[str] | None = None, *, field: str = "goal") -> Goal:
    """Parse and check a target-action goal against the ontology (and the scene's names).

    ``field`` names where the text came from in error messages (``goal`` by default; the CLI maps it to ``--goal``).
    """
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"{field}: empty goal; write e.g. 'put_on_top(cutting_board, plate)'")
    m = GOAL_RE.match(text)
    if not m:
        raise InputError(f"{field}: cannot read {text!r}; write ACTION(OBJECT, ...), "
                         "e.g. 'put_on_top(cutting_board, plate)'")
    try:
        action = ontology.get(m.group(1))
    except InputError as exc:
        raise InputError(f"{field}: {exc}") from None
    inner = m.group(2).strip()
    parts = [p.strip() for p in inner.split(",")] if inner else []
    if any(not p for p in parts):
        raise InputError(f"{field}: empty argument in {text!r}")
    args: dict[str, str] = {}
    positional = [p for p in parts if "=" not in p]
    keyword = [p for p in parts if "=" in p]
    if positional and keyword and parts.index(keyword[0]) < parts.index(positional[-1]):
        raise InputError(f"{field}: positional arguments must come before keyword arguments")
    if len(positional) > len(action.args):
        raise InputError(f"{field}: {action.id} takes {len(action.args)} argument(s) "
                         f"{action.signature()}, got {len(parts)}")
    for role, obj in zip(action.args, positional):
        args[role] = obj
    for kw in keyword:
        role, obj = (s.strip() for s in kw.split("=", 1))
        role = action.role_name(role, field)  # a deprecated name warns and maps
        if role not in action.args:
            raise InputError(f"{field}: {action.id} has no argument role {role!r}"
                             + suggest(role, list(action.args)) + f"; it takes {action.signature()}")
        if role in args:
            raise InputError(f"{field}: role {role!r} given twice")
        args[role] = obj
    missing = [r for r in action.args if r not in args]
    if missing:
        raise InputError(f"{field}: {action.id} takes {len(action.args)} argument(s) "
                         f"{action.signature()}; missing {', '.join(missing)}")
    if names is not None:
        for role, obj in args.items():
            if obj not in names:
                raise InputError(f"{field}: unknown object {obj!r} for {role}" + suggest(obj, names)
                                 + f"; the scene has {', '.join(names)}")
    seen: dict[str, str] = {}
    for role, obj in args.items():
        if obj in seen:
            raise InputError(f"{field}: {obj!r} is both {seen[obj]} and {role}; roles need "
                             "different objects")
        seen[obj] = role
    if supports:
        for role, obj in args.items():
            if obj in supports and action.roles[role].kind != "arg_or_support":
                raise InputError(f"{field}: {obj!r} is a support and cannot be the {role} of "
                                 f"{action.id} (supports do not move)")
    return Goal(action, args)


RELATIONS = {"on": 2, "beside": 2, "inside": 2, "touching": 2, "absent": 1}


@dataclass(frozen=True)
class Relation:
    """One literal of a relational goal: ``on(x, y)``, ``not absent(x)``, ...

    ``on`` - x rests on y; ``beside`` - x and y touch at the same level (neither a support);
    ``touching`` - x and y touch; ``inside`` - x is hidden inside (or under) y; ``absent`` -
    x is not in the scene (hidden, or a piece not made yet). docs/semantics.md.
    """

    name: str
    args: tuple[str, ...]
    positive: bool = True

    def __str__(self) -> str:
        return ("" if self.positive else "not ") + f"{self.name}({', '.join(self.args)})"


@dataclass(frozen=True)
class RelationGoal:
    """A conjunction of relations the scene must hold."""

    relations: tuple[Relation, ...]

    def __str__(self) -> str:
        return ", ".join(map(str, self.relations))


Stage = Union[Goal, RelationGoal]


@dataclass(frozen=True)
class GoalSequence:
    """Stages planned as one search, in order; the plan ends with the last."""

    stages: tuple[Stage, ...]

    def __str__(self) -> str:
        return "; ".join(map(str, self.stages))


AnyGoal = Union[Goal, RelationGoal, GoalSequence]


def stages_of(goal: AnyGoal) -> tuple[Stage, ...]:
    """The stages of any goal (a single goal is one stage)."""
    return goal.stages if isinstance(goal, GoalSequence) else (goal,)


def split_top(text: str, sep: str) -> list[str]:
    """Split ``text`` at ``sep`` outside parentheses."""
    out, depth, cur = [], 0, []
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == sep and depth == 0:
            out.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    out.append("".join(cur))
    return out


def _relation_name(text: str) -> tuple[str, bool, str] | None:
    """``(name, positive, body)`` when ``text`` is a relation literal (by its predicate)."""
    body, positive = text.strip(), True
    if body.startswith("!"):
        body, positive = body[1:].strip(), False
    elif re.match(r"not\s", body):
        body, positive = body[3:].strip(), False
    head = GOAL_RE.match(body)
    if head and head.group(1).strip() in RELATIONS:
        return head.group(1).strip(), positive, body
    return None


def parse_relation(text: str, names: Sequence[str] | None = None, *,
                   field: str = "goal") -> Relation:
    """Parse one literal such as ``not on(cup, plate)``."""
    found = _relation_name(text)
    if found is None:
        raise InputError(f"{field}: cannot read relation {text.strip()!r}; write one of "
                         + ", ".join(f"{r}({', '.join('xy'[:k])})" for r, k in RELATIONS.items())
                         + ", optionally with 'not '")
    name, positive, body = found
    inner = GOAL_RE.match(body).group(2)
    args = tuple(a.strip() for a in inner.split(",")) if inner.strip() else ()
    if len(args) != RELATIONS[name] or any(not a for a in args):
        raise InputError(f"{field}: {name} takes {RELATIONS[name]} object(s), got "
                         f"{text.strip()!r}")
    if len(set(args)) != len(args):
        raise InputError(f"{field}: {text.strip()!r} names the same object twice")
    if names is not None:
        for a in args:
            if a not in names:
                raise InputError(f"{field}: unknown object {a!r} in {text.strip()!r}"
                                 + suggest(a, list(names)) + f"; the scene has {', '.join(names)}")
    return Relation(name, args, positive)


def pieces_made(goal: Goal) -> list[str]:
    """Names of the pieces ``goal``'s target makes, as the engine names them (first of each
    parent: ``<parent>_piece1``; counted per parent across earlier stages by the caller)."""
    return [goal.args[spec.of] for spec in goal.action.roles.values() if spec.kind == "new"]


#: the most stages a goal sequence may have (the same bound as a recipe's expansion,
#: secplan.sec.recipes.MAX_STEPS)
MAX_STAGES = 1000


def parse_goal_spec(spec: Any, ontology: Ontology, names: Sequence[str] | None = None,
                    supports: set[str] | None = None, *, field: str = "goal") -> AnyGoal:
    """Read any goal form (module docstring): a string, or a YAML list of stages.

    A single target action gives a :class:`Goal`, a single set of relations a
    :class:`RelationGoal`, several stages a :class:`GoalSequence`.
    """
    if isinstance(spec, str):
        if not spec.strip():
            raise InputError(f"{field}: empty goal; write e.g. 'put_on_top(cutting_board, plate)'")
        raw_stages: list[Any] = split_top(spec, ";")
    elif isinstance(spec, list) and spec:
        raw_stages = spec
    else:
        raise InputError(f"{field}: a goal is a string such as 'put_on_top(a, b)' or a list of "
                         f"stages, got {spec!r}")
    if len(raw_stages) > MAX_STAGES:
        raise InputError(f"{field}: {len(raw_stages):,} stages, more than {MAX_STAGES:,} (the "
                         "planner searches stage by stage; an alias-expanded list or a generated "
                         "goal this long is a mistake)")
    known = list(names) if names is not None else None
    made: dict[str, int] = {}
    stages: list[Stage] = []
    for k, raw in enumerate(raw_stages, 1):
        where = f"{field} stage {k}" if len(raw_stages) > 1 else field
        if isinstance(raw, list):
            items = raw
            if not items or not all(isinstance(i, str) for i in items):
                raise InputError(f"{where}: a list stage is a list of relation strings")
        elif isinstance(raw, str):
            if not raw.strip():
                raise InputError(f"{where}: empty stage (two ';' in a row, or one at the end?)")
            items = split_top(raw, ",")
        else:
            raise InputError(f"{where}: a stage is a string, got {raw!r}")
        rel = [_relation_name(i) is not None for i in items]
        if any(rel):
            if not all(rel):
                bad = next(i for i, r in zip(items, rel) if not r)
                raise InputError(f"{where}: {bad.strip()!r} is not a relation; a stage is either "
                                 "one target action or a list of relations")
            stages.append(RelationGoal(tuple(parse_relation(i, known, field=where) for i in items)))
            continue
        text = raw if isinstance(raw, str) else ", ".join(raw)
        goal = parse_goal(text, ontology, known, supports, field=where)
        stages.append(goal)
        if known is not None:
            for parent in pieces_made(goal):
                made[parent] = made.get(parent, 0) + 1
                known.append(piece_name(parent, made[parent]))
    if len(stages) == 1:
        return stages[0]
    return GoalSequence(tuple(stages))


def support_names(scene: Scene) -> set[str]:
    """The names of ``scene``'s supports (goal parsing refuses them as moved objects)."""
    world = scene.world
    return {world.names[i] for i in bits(world.supports)}


def resolve_goal(scene: Scene, goal: str | list | AnyGoal, ontology: Ontology, *,
                 field: str = "goal") -> AnyGoal:
    """The goal of a planning problem on ``scene``: a string or a YAML list of stages is read
    by :func:`parse_goal_spec` against the scene's objects and supports (``field`` names the
    source in error messages); an already parsed goal is returned as it is."""
    if isinstance(goal, (str, list)):
        return parse_goal_spec(goal, ontology, scene.names, support_names(scene), field=field)
    return goal
