"""Goals: ``put_on_top(cutting_board, plate)`` or ``put_on_top(main=cutting_board, secondary=plate)``.

A goal names a target action and the objects of its ``args`` roles. It is reached when the
target action's preconditions hold; the plan then ends with the target action (Sec. 3.2.6).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from secplan.sec.ontology import Action, Ontology

from secplan.errors import InputError, suggest

GOAL_RE = re.compile(r"^\s*([A-Za-z][\w \-/&]*?)\s*\((.*)\)\s*$")


@dataclass(frozen=True)
class Goal:
    """A target action with its argument objects (by role, as names)."""

    action: Action
    args: dict[str, str]

    def __str__(self) -> str:
        return f"{self.action.id}({', '.join(self.args[r] for r in self.action.args)})"


def parse_goal(text: str, ontology: Ontology, names: list[str] | None = None,
               supports: set[str] | None = None) -> Goal:
    """Parse and check a goal against the ontology (and the scene's object names)."""
    if not isinstance(text, str) or not text.strip():
        raise InputError("--goal: empty goal; write e.g. 'put_on_top(cutting_board, plate)'")
    m = GOAL_RE.match(text)
    if not m:
        raise InputError(f"--goal: cannot read {text!r}; write ACTION(OBJECT, ...), "
                         "e.g. 'put_on_top(cutting_board, plate)'")
    action = ontology.get(m.group(1))
    inner = m.group(2).strip()
    parts = [p.strip() for p in inner.split(",")] if inner else []
    if any(not p for p in parts):
        raise InputError(f"--goal: empty argument in {text!r}")
    args: dict[str, str] = {}
    positional = [p for p in parts if "=" not in p]
    keyword = [p for p in parts if "=" in p]
    if positional and keyword and parts.index(keyword[0]) < parts.index(positional[-1]):
        raise InputError("--goal: positional arguments must come before keyword arguments")
    if len(positional) > len(action.args):
        raise InputError(f"--goal: {action.id} takes {len(action.args)} argument(s) "
                         f"{action.signature()}, got {len(parts)}")
    for role, obj in zip(action.args, positional):
        args[role] = obj
    for kw in keyword:
        role, obj = (s.strip() for s in kw.split("=", 1))
        if role not in action.args:
            raise InputError(f"--goal: {action.id} has no argument role {role!r}"
                             + suggest(role, list(action.args)) + f"; it takes {action.signature()}")
        if role in args:
            raise InputError(f"--goal: role {role!r} given twice")
        args[role] = obj
    missing = [r for r in action.args if r not in args]
    if missing:
        raise InputError(f"--goal: {action.id} takes {len(action.args)} argument(s) "
                         f"{action.signature()}; missing {', '.join(missing)}")
    if names is not None:
        for role, obj in args.items():
            if obj not in names:
                raise InputError(f"--goal: unknown object {obj!r} for {role}" + suggest(obj, names)
                                 + f"; the scene has {', '.join(names)}")
    seen: dict[str, str] = {}
    for role, obj in args.items():
        if obj in seen:
            raise InputError(f"--goal: {obj!r} is both {seen[obj]} and {role}; roles need "
                             "different objects")
        seen[obj] = role
    if supports:
        for role, obj in args.items():
            if obj in supports and action.roles[role].kind != "arg_or_support":
                raise InputError(f"--goal: {obj!r} is a support and cannot be the {role} of "
                                 f"{action.id} (supports do not move)")
    return Goal(action, args)
