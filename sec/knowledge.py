"""Knowledge rules: object knowledge on top of the SEC level (thesis Fig. 3.22).

The SEC planner knows touching relations only. Some actions need more (Sec. 3.3.3: "cutting
happens on a cutting board", "only liquids may be stirred"). A rule keyed by object kind adds
a precondition to actions; with rules loaded, the native planner plays the thesis's symbolic
planner on top of the SEC planner, and actions flagged ``needs_knowledge`` are decided by the
rules that cover them.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from secplan.sec import kinds as kinds_registry
from secplan.sec import yamlio
from secplan.sec.engine import Binding, Denial
from secplan.sec.state import Analysis, State, World, bits

from secplan.errors import InputError, suggest

CONDITIONS = kinds_registry.KNOWLEDGE_KINDS  # a rule's condition is a kind
#: a rule id: shown in denials and reports, so one printable word
RULE_ID_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.\-]*")


def _always(world: World, state: State, an: Analysis, x: int, kinds: set[str]) -> bool:
    return True


@kinds_registry.implement(("engine", "fastpath"), "kind", removed=_always)
def _is_kind(world: World, state: State, an: Analysis, x: int, kinds: set[str]) -> bool:
    """``x`` is of one of ``kinds``."""
    return world.kind(state, x) in kinds


@kinds_registry.implement(("engine", "fastpath"), "rests_on_kind", removed=_always)
def _rests_on_kind(world: World, state: State, an: Analysis, x: int, kinds: set[str]) -> bool:
    """``x`` rests on an object of one of ``kinds``."""
    return any(world.kind(state, y) in kinds for y in bits(an.rests_on(x)))


@kinds_registry.implement(("engine", "fastpath"), "contains_kind", removed=_always)
def _contains_kind(world: World, state: State, an: Analysis, x: int, kinds: set[str]) -> bool:
    """An object of one of ``kinds`` rests on top of ``x`` or is hidden inside it."""
    held = list(bits(an.on_top(x))) + [h for h, holder in state.inside if holder == x]
    return any(world.kind(state, y) in kinds for y in held)


_ENGINE = kinds_registry.table("engine")


@dataclass(frozen=True)
class Rule:
    """One rule: for ``actions``, the object in ``role`` must satisfy ``condition``."""

    id: str
    actions: tuple[str, ...]
    role: str
    condition: str
    kinds: tuple[str, ...]
    reason: str

    def holds(self, world: World, state: State, an: Analysis, x: int,
              table: dict | None = None) -> bool:
        """Does ``x`` satisfy the rule? The condition's implementation comes from ``table``
        (:mod:`secplan.sec.kinds`; the engine's by default)."""
        return (_ENGINE if table is None else table)[self.condition](world, state, an, x,
                                                                     set(self.kinds))


class Knowledge:
    """A set of rules, checked as an extra layer after layers 1 and 2."""

    def __init__(self, rules: Iterable[Rule]) -> None:
        self.rules = tuple(rules)
        self.by_action: dict[str, list[Rule]] = {}
        for r in self.rules:
            for a in r.actions:
                self.by_action.setdefault(a, []).append(r)

    def covers(self, action_id: str) -> bool:
        return action_id in self.by_action

    def check(self, action, world: World, state: State, an: Analysis, b: Binding,
              table: dict | None = None) -> Denial | None:
        """The first rule of ``action`` that an object of its role fails, as a denial."""
        for rule in self.by_action.get(action.id, ()):
            for x in b.get(rule.role, ()):
                if not rule.holds(world, state, an, x, table):
                    return Denial("knowledge", f"{rule.reason} (rule {rule.id}: "
                                               f"{rule.role} {world.name(state, x)} fails "
                                               f"{rule.condition} {list(rule.kinds)})")
        return None


def default_path() -> Path:
    return Path(str(resources.files("secplan.ontology").joinpath("knowledge.yaml")))


def load_knowledge(path: str | Path | None = None, ontology=None) -> Knowledge:
    """Load rules from ``path`` (default: the shipped ``ontology/knowledge.yaml``).

    Errors name the file and the offending field's ``line:column``.
    """
    data, marks = yamlio.load_data_file(path, default_path(), "ontology/knowledge.yaml", "rules",
                                        list, "a knowledge file")
    rules = []
    first: dict[str, str] = {}  # rule id -> where it was first given
    for i, entry in enumerate(data["rules"]):
        def at(field: str | None = None, i: int = i) -> str:
            if field is not None and marks.has(("rules", i, field)):
                return marks.key(("rules", i, field))
            return marks.value(("rules", i))

        if not isinstance(entry, dict):
            raise InputError(f"rules[{i}] must be a mapping", where=at())
        rid = entry.get("id")
        if not isinstance(rid, str):
            raise InputError(f"rules[{i}].id must be a string", where=at("id"))
        if not RULE_ID_RE.fullmatch(rid):
            raise InputError(f"rules[{i}].id: invalid rule id {rid!r} (letters, digits, _, - and "
                             ".; no spaces, newlines or control characters)", where=marks.value(("rules", i, "id")))
        if rid in first:
            raise InputError(f"rules[{i}].id: duplicate rule id {rid!r} (first at {first[rid]}); "
                             "give each rule once", where=marks.value(("rules", i, "id")))
        first[rid] = marks.value(("rules", i, "id"))
        unknown = sorted(set(map(str, entry)) - {"id", "actions", "role", "reason", *CONDITIONS})
        if unknown:
            known = ["id", "actions", "role", "reason", *CONDITIONS]
            raise InputError(f"rule {rid}: unknown field {unknown[0]!r}"
                             + suggest(unknown[0], known), where=at(unknown[0]))
        actions = entry.get("actions")
        if not isinstance(actions, list) or not actions or not all(isinstance(a, str) for a in actions):
            raise InputError(f"rule {rid}: 'actions' must be a non-empty list of action ids",
                             where=at("actions"))
        for k, a in enumerate(actions):
            if a != a.strip() or not a.isprintable():
                raise InputError(f"rule {rid}: actions[{k}]: {a!r} has leading or trailing "
                                 "space, a newline or a control character; write the action id",
                                 where=marks.value(("rules", i, "actions", k)))
        conds = [c for c in CONDITIONS if c in entry]
        if len(conds) != 1:
            raise InputError(f"rule {rid}: give exactly one of {', '.join(CONDITIONS)}", where=at())
        kinds = entry[conds[0]]
        if isinstance(kinds, str):
            kinds = [kinds]
        if not isinstance(kinds, list) or not kinds:
            raise InputError(f"rule {rid}: {conds[0]} must be a kind or a list of kinds",
                             where=at(conds[0]))
        role = entry.get("role", "main")
        ids = []
        for a in actions:
            if ontology is not None:
                try:
                    act = ontology.get(a)
                except InputError as exc:
                    raise InputError(f"rule {rid}: actions: {exc}", where=at("actions")) from None
                if role not in act.roles:
                    raise InputError(f"rule {rid}: action {act.id} has no role {role!r}"
                                     + suggest(str(role), list(act.roles)), where=at("role"))
                ids.append(act.id)
            else:
                ids.append(a)
        rules.append(Rule(rid, tuple(ids), role, conds[0], tuple(str(k) for k in kinds),
                          str(entry.get("reason", rid))))
    return Knowledge(rules)
