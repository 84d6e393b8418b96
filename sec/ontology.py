"""The action ontology: YAML data -> validated :class:`Action` objects.

What an action allows lives only in the YAML files of ``ontology/`` (and user overlays):
roles and how they are bound, the SEC template (thesis Figs. 3.5-3.6), the structure pre- and
postconditions (Tables 3.3/3.4), planning flags and layer-3 movement primitives. This module
parses and validates those files; :mod:`secplan.sec.engine` gives them meaning.

Overlays (``--ontology FILE``) are merged by action id, field-deep (:func:`merge_entry`,
docs/ontology.md "Overlays"): an entry whose id exists changes only what it writes - a
scalar or list field replaces the action's, a mapping field (``roles``, ``sec``,
``structure_pre``, ``role_aliases``) merges key by key, and ``null`` deletes a key; a new id adds an action
(then every required field must be given).
"""

from __future__ import annotations

import json
import re
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from secplan.sec import yamlio

from secplan.errors import InputError, suggest

HAND = "hand"
BINDING_KINDS = ("arg", "arg_or_support", "rests_on", "touching", "ground", "contents", "new")
REQUIRED_FIELDS = (
    "id", "number", "name", "type", "args", "roles", "sec",
    "structure_pre", "structure_post", "changes_structure",
)


#: every field an action entry may have (the schema's ``properties`` of an action)
ACTION_FIELDS = REQUIRED_FIELDS + ("aliases", "goal", "category", "example", "intermediate",
                                   "needs_knowledge", "primitives", "same_support",
                                   "role_aliases")


@dataclass(frozen=True)
class RoleSpec:
    """How a role gets its objects: named by the goal (``arg``) or derived from the scene.

    (The objects a role then holds in a state are the engine's
    :data:`secplan.sec.engine.Binding`.)
    """

    kind: str
    of: str | None = None

    @property
    def is_arg(self) -> bool:
        return self.kind in ("arg", "arg_or_support")


@dataclass(frozen=True)
class Row:
    """One SEC template row: the relation of role ``a`` to role ``b`` at every keyframe."""

    a: str
    b: str
    symbols: tuple[str, ...]

    @property
    def first(self) -> str:
        return self.symbols[0]

    @property
    def last(self) -> str:
        return self.symbols[-1]

    @property
    def involves_hand(self) -> bool:
        return HAND in (self.a, self.b)

    def __str__(self) -> str:
        return f"{self.a}-{self.b}: {' '.join(self.symbols)}"


@dataclass(frozen=True)
class Primitive:
    """A layer-3 movement primitive such as ``move(main, approach)`` (thesis Sec. 3.2.5)."""

    name: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})"


@dataclass(frozen=True)
class Action:
    """One action of the ontology, as validated data."""

    id: str
    number: int
    name: str
    aliases: tuple[str, ...]
    type: str
    goal: str
    category: str
    example: str
    args: tuple[str, ...]
    roles: Mapping[str, RoleSpec]
    rows: tuple[Row, ...]
    structure_pre: Mapping[str, frozenset[int]]
    structure_post: frozenset[int]
    changes_structure: bool
    intermediate: bool
    needs_knowledge: bool
    primitives: tuple[Primitive, ...]
    source: str = ""
    #: role pairs whose objects must rest on a common object at the start (``same_support``)
    same_support: tuple[tuple[str, str], ...] = ()
    #: deprecated role name -> current role name (``role_aliases``)
    role_aliases: Mapping[str, str] = field(default_factory=dict)
    raw: Mapping[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def keyframes(self) -> int:
        return len(self.rows[0].symbols) if self.rows else 0

    def signature(self) -> str:
        """``put_on_top(main, secondary)``."""
        return f"{self.id}({', '.join(self.args)})"

    def role_name(self, name: str, where: str = "") -> str:
        """The current name of role ``name``: itself, or - for a deprecated name listed in
        ``role_aliases`` - the name it became, with a :class:`DeprecatedRoleWarning`."""
        if name in self.roles or name not in self.role_aliases:
            return name
        new = self.role_aliases[name]
        warnings.warn(deprecated_role_message(self.id, name, new, where), DeprecatedRoleWarning,
                      stacklevel=2)
        return new


class DeprecatedRoleWarning(DeprecationWarning):
    """A deprecated role name was used (docs/semantics.md, "Roles"); the CLI prints it."""


def deprecated_role_message(aid: str, old: str, new: str, where: str = "") -> str:
    """The one-line warning for a deprecated role name (docs/semantics.md, "Roles")."""
    return (f"{where + ': ' if where else ''}{aid}: role {old!r} is now {new!r} (thesis Table "
            f"3.2 / Sec. 3.2.1: the object main separates from is primary, the one it joins "
            f"is secondary); the old name works for this release only")


def _rename_roles(entry: Mapping[str, Any], aliases: Mapping[str, str], where: str) -> dict:
    """``entry`` with every deprecated role name of ``aliases`` replaced by its current name
    (args, roles and their ``of``, SEC row keys, structure_pre, same_support, primitives).
    Warns once per entry that used one. Where the roles declare both the old and the new
    name, nothing is renamed (:func:`check_action` then reports the clash)."""
    declared = set(entry["roles"]) if isinstance(entry.get("roles"), Mapping) else set()
    live = {old: new for old, new in aliases.items()
            if not (old in declared and new in declared)}
    used: set[str] = set()

    def r(name: Any) -> Any:
        if isinstance(name, str) and name in live:
            used.add(name)
            return live[name]
        return name

    out = dict(entry)
    if "args" in out:
        out["args"] = [r(a) for a in out["args"]]
    if isinstance(out.get("roles"), Mapping):
        out["roles"] = {r(k): (v if isinstance(v, str) or not isinstance(v, Mapping)
                               else {kk: r(vv) for kk, vv in v.items()})
                        for k, v in out["roles"].items()}
    if isinstance(out.get("sec"), Mapping):
        out["sec"] = {"-".join(r(x) for x in k.split("-", 1)): v for k, v in out["sec"].items()}
    if isinstance(out.get("structure_pre"), Mapping):
        out["structure_pre"] = {r(k): v for k, v in out["structure_pre"].items()}
    if "same_support" in out:
        out["same_support"] = [[r(x) for x in pair] for pair in out["same_support"]]
    if "primitives" in out:
        prims = []
        for text in out["primitives"]:
            m = re.match(r"^([a-z_][a-z0-9_]*)\((.*)\)$", str(text).replace(" ", ""))
            if m is None:
                prims.append(text)
                continue
            args = [r(a) for a in m.group(2).split(",") if a]
            prims.append(f"{m.group(1)}({', '.join(args)})")
        out["primitives"] = prims
    for old in sorted(used):
        warnings.warn(deprecated_role_message(str(entry.get("id")), old, live[old], where),
                      DeprecatedRoleWarning, stacklevel=3)
    return out


def _marks(value: Sequence[Any]) -> frozenset[int]:
    return frozenset(i + 1 for i, m in enumerate(value) if m is True or m == "yes")


def _schema() -> dict:
    text = resources.files("secplan.ontology").joinpath("actions.schema.json").read_text("utf-8")
    return json.loads(text)


def schema_path() -> Path:
    """Path of the shipped JSON Schema (for editors: ``# yaml-language-server: $schema=...``)."""
    return Path(str(resources.files("secplan.ontology").joinpath("actions.schema.json")))


def _field(path: Sequence[Any]) -> str:
    """``actions[3].structure_pre.main`` for a JSON path (``document`` for the root)."""
    text = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".")
    return text or "document"


def _kind_of(value: Any) -> str:
    """A short English name of a YAML value's type, for messages."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"a boolean ({str(value).lower()})"
    if isinstance(value, int):
        return f"a number ({value})"
    if isinstance(value, float):
        return f"a number ({value})"
    if isinstance(value, str):
        return f"a string ({value[:40]!r})"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


_TYPE_WORDS = {"object": "a mapping", "array": "a list", "string": "a string",
               "integer": "a whole number", "boolean": "true or false", "number": "a number",
               "null": "null (which deletes it in an overlay)"}
_PATTERN_WORDS = {
    "^[a-z][a-z0-9_]*$": "a name of lower-case letters, digits and '_' starting with a letter",
    "^[a-z][a-z0-9_]*-[a-z][a-z0-9_]*$": "a role pair ROLE-ROLE, e.g. hand-main",
}
BINDING_WORDS = ("'arg', 'arg_or_support' or a one-key mapping {KIND: ROLE} with KIND one of "
                 "rests_on, touching, ground, contents, new (null deletes the role in an "
                 "overlay)")


def _human(err: Any, marks: yamlio.Marks | None, source: str) -> list[tuple[str, str]]:
    """One or more ``(where, message)`` for a jsonschema error, in words a user can act on."""
    path = list(err.absolute_path)
    field = _field(path)
    inst = err.instance
    v = err.validator

    def at(p: Sequence[Any], key: bool = False) -> str:
        if marks is None:
            return source
        return marks.key(tuple(p)) if key else marks.value(tuple(p))

    if v == "additionalProperties" and isinstance(inst, dict):
        known = list(err.schema.get("properties", {}))
        extras = [k for k in inst if k not in known]
        return [(at(path + [k], key=True),
                 f"{_field(path + [k])}: unknown field {k!r}" + suggest(str(k), known)
                 + ("" if suggest(str(k), known) else f"; the fields are {', '.join(known)}"))
                for k in extras]
    if v == "required" and isinstance(inst, dict):
        return [(at(path), f"{field}: missing field {k!r}")
                for k in err.validator_value if k not in inst]
    if "propertyNames" in err.schema_path and isinstance(inst, str):
        words = _PATTERN_WORDS.get(err.validator_value, f"a key matching {err.validator_value}")
        return [(at(path + [inst], key=True), f"{_field(path + [inst])}: the key {inst!r} is not {words}")]
    if v == "type":
        want = err.validator_value
        want = " or ".join(_TYPE_WORDS.get(t, t) for t in (want if isinstance(want, list) else [want]))
        return [(at(path), f"{field}: expected {want}, got {_kind_of(inst)}")]
    if v == "enum":
        choices = ", ".join(str(c).lower() if isinstance(c, bool) else str(c)
                            for c in err.validator_value if c is not None)
        hint = suggest(inst, [str(c) for c in err.validator_value]) if isinstance(inst, str) else ""
        return [(at(path), f"{field}: {inst!r} is not one of {choices}{hint}")]
    if v == "pattern":
        if "row" in err.schema_path or err.validator_value.startswith("^\\s*[TNA"):
            words = "a row of T, N, A or * separated by spaces, e.g. 'N T N'"
        elif "primitive" in str(list(err.schema_path)) or "\\(" in err.validator_value:
            words = "a movement primitive such as 'move(main, approach)'"
        else:
            words = _PATTERN_WORDS.get(err.validator_value, f"text matching {err.validator_value}")
        return [(at(path), f"{field}: {inst!r} is not {words}")]
    if v == "minimum":
        return [(at(path), f"{field}: {inst} is below the minimum {err.validator_value}")]
    if v == "maximum":
        why = (" (a PDDL step costs 1000 + number, and a plan's cost divided by 1000 must be "
               "its length)") if path and path[-1] == "number" else ""
        return [(at(path), f"{field}: {inst} is above the maximum {err.validator_value}{why}")]
    if v in ("minItems", "maxItems") and isinstance(inst, list):
        n = err.validator_value
        if "same_support" in path:
            return [(at(path), f"{field}: expected a pair of roles [A, B], got {len(inst)} "
                     "entries")]
        if err.schema.get("minItems") == err.schema.get("maxItems"):
            return [(at(path), f"{field}: expected {n} marks (structures 1, 2, 3), got {len(inst)}")]
        return [(at(path), f"{field}: expected {'at least' if v == 'minItems' else 'at most'} {n} "
                 f"entries, got {len(inst)}")]
    if v in ("minProperties", "maxProperties") and isinstance(inst, dict):
        return [(at(path), f"{field}: expected {'at least' if v == 'minProperties' else 'at most'} "
                 f"{err.validator_value} key(s), got {len(inst)}")]
    if v == "oneOf" and len(path) >= 2 and path[-2] == "roles":
        hint = ""
        if isinstance(inst, str):
            hint = suggest(inst, ["arg", "arg_or_support"])
        elif isinstance(inst, dict) and len(inst) == 1:
            (k,) = inst
            hint = suggest(str(k), list(BINDING_KINDS))
        return [(at(path), f"{field}: expected {BINDING_WORDS}, got {_kind_of(inst)}{hint}")]
    message = " ".join(err.message.split())
    return [(at(path), f"{field}: {message if len(message) < 160 else message[:160] + '...'}")]


def schema_problems(data: Any, source: str, marks: yamlio.Marks | None = None) -> list[tuple[str, str]]:
    """Every JSON-Schema problem of an ontology document as ``(file:line:col, message)``,
    in file order."""
    return [(w, m) for _, w, m in schema_problems_at(data, source, marks)]


def schema_problems_at(data: Any, source: str, marks: yamlio.Marks | None = None
                       ) -> list[tuple[tuple, str, str]]:
    """:func:`schema_problems` with the JSON path of each: ``(path, where, message)``."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(_schema())
    out: list[tuple[tuple, str, str]] = []
    for err in validator.iter_errors(data):
        out += [(tuple(err.absolute_path), w, m) for w, m in _human(err, marks, source)]
    return sorted(out, key=lambda pwm: _order(pwm[1]))


def _order(where: str) -> tuple[int, int]:
    parts = where.rsplit(":", 2)
    try:
        return int(parts[-2]), int(parts[-1])
    except (ValueError, IndexError):
        return 0, 0


def _validate_schema(data: Any, source: str, marks: yamlio.Marks | None = None) -> None:
    problems = schema_problems(data, source, marks)
    if problems:
        where, message = problems[0]
        more = f" (and {len(problems) - 1} more problem(s); run 'secplan ontology lint {source}')" \
            if len(problems) > 1 else ""
        raise InputError(message + more, where=where)


def _parse_action(entry: Mapping[str, Any], where: str) -> Action:
    missing = [f for f in REQUIRED_FIELDS if f not in entry]
    if missing:
        raise InputError(f"action {entry.get('id')!r} lacks field(s) {', '.join(missing)}", where=where)
    aid = entry["id"]
    if entry.get("role_aliases"):
        entry = _rename_roles(entry, entry["role_aliases"], where)
    roles: dict[str, RoleSpec] = {}
    for role, spec in entry["roles"].items():
        if role == HAND:
            raise InputError(f"action {aid}: the hand is implicit, do not declare it as a role", where=where)
        if isinstance(spec, str):
            roles[role] = RoleSpec(spec)
        else:
            (kind, of), = spec.items()
            roles[role] = RoleSpec(kind, of)
    rows = []
    for pair, text in entry["sec"].items():
        a, b = pair.split("-", 1)
        rows.append(Row(a, b, tuple(text.split())))
    primitives = []
    for text in entry.get("primitives", []):
        m = re.match(r"^([a-z_][a-z0-9_]*)\((.*)\)$", text.replace(" ", ""))
        assert m is not None  # guaranteed by the schema pattern
        args = tuple(a for a in m.group(2).split(",") if a)
        primitives.append(Primitive(m.group(1), args))
    changes = bool(entry["changes_structure"])
    return Action(
        id=aid,
        number=int(entry["number"]),
        name=str(entry["name"]),
        aliases=tuple(entry.get("aliases", [])),
        type=entry["type"],
        goal=str(entry.get("goal", "")),
        category=str(entry.get("category", "")),
        example=str(entry.get("example", "")),
        args=tuple(entry["args"]),
        roles=roles,
        rows=tuple(rows),
        structure_pre={r: _marks(v) for r, v in entry["structure_pre"].items()},
        structure_post=_marks(entry["structure_post"]),
        changes_structure=changes,
        intermediate=bool(entry.get("intermediate", changes)),
        needs_knowledge=bool(entry.get("needs_knowledge", False)),
        primitives=tuple(primitives),
        source=where,
        raw=dict(entry),
        same_support=tuple((str(a), str(b)) for a, b in entry.get("same_support", [])),
        role_aliases=dict(entry.get("role_aliases", {})),
    )


def check_action(action: Action) -> list[str]:
    """Structural checks of one action that the schema cannot express; returns messages."""
    return [message for _, message in check_action_at(action)]


def check_action_at(action: Action) -> list[tuple[tuple, str]]:
    """:func:`check_action` with the field each problem is about: ``(path, message)``, the
    path relative to the action's entry (``("sec", "hand-main")``, ``("args",)``; ``()``
    for the action as a whole), so that lint can point at the line."""
    problems: list[tuple[tuple, str]] = []
    aid = action.id
    names = set(action.roles) | {HAND}
    if "main" not in action.roles or action.roles["main"].kind != "arg":
        problems.append((("roles",), f"{aid}: role 'main' must exist and be bound as 'arg'"))
    if action.args and action.args[0] != "main":
        problems.append((("args",), f"{aid}: args must start with main"))
    for arg in action.args:
        if arg not in action.roles:
            problems.append((("args",), f"{aid}: args names undeclared role {arg!r}"
                             + suggest(arg, sorted(action.roles))))
        elif not action.roles[arg].is_arg:
            problems.append((("roles", arg), f"{aid}: role {arg!r} is in args but bound as "
                             f"{action.roles[arg].kind}"))
    for role, b in action.roles.items():
        if b.is_arg and role not in action.args:
            problems.append((("roles", role), f"{aid}: role {role!r} is bound as arg but missing from args"))
        if b.of is not None and b.of not in action.roles:
            problems.append((("roles", role), f"{aid}: role {role!r} refers to undeclared role {b.of!r}"
                             + suggest(b.of, sorted(action.roles))))
    for k, (a, b) in enumerate(action.same_support):
        for r in (a, b):
            if r not in action.roles:
                problems.append((("same_support", k), f"{aid}: same_support names undeclared "
                                 f"role {r!r}" + suggest(r, sorted(action.roles))))
        if a == b:
            problems.append((("same_support", k), f"{aid}: same_support relates role {a!r} to "
                             "itself"))
    for old, new in action.role_aliases.items():
        if new not in action.roles:
            problems.append((("role_aliases", old), f"{aid}: role_aliases maps {old!r} to "
                             f"undeclared role {new!r}" + suggest(new, sorted(action.roles))))
        if old in action.roles:
            problems.append((("role_aliases", old), f"{aid}: role_aliases: {old!r} is a current "
                             "role and cannot also be a deprecated name"))
    lengths = {len(r.symbols) for r in action.rows}
    if len(lengths) > 1:
        problems.append((("sec",), f"{aid}: SEC rows have different numbers of keyframes {sorted(lengths)}"))
    for row in action.rows:
        for r in (row.a, row.b):
            if r not in names:
                problems.append((("sec", f"{row.a}-{row.b}"), f"{aid}: SEC row {row.a}-{row.b} names "
                                 f"undeclared role {r!r}" + suggest(r, sorted(names))))
        if row.a == row.b:
            problems.append((("sec", f"{row.a}-{row.b}"), f"{aid}: SEC row {row.a}-{row.b} relates a role to itself"))
        if row.last == "*":
            problems.append((("sec", f"{row.a}-{row.b}"),
                             f"{aid}: SEC row {row}: the last keyframe is the effect and cannot be '*'"))
        if row.involves_hand:
            if row.first != "N" or row.last != "N" or "T" not in row.symbols:
                problems.append((("sec", f"{row.a}-{row.b}"), f"{aid}: SEC row {row}: the hand touches "
                                 "nothing at the start and end and something in between "
                                 "(thesis Sec. 3.2.1)"))
    hand_rows = [r for r in action.rows if r.involves_hand]
    touched = {r.b if r.a == HAND else r.a for r in hand_rows}
    if "main" not in touched and not (touched & {r for r, b in action.roles.items() if r == "tool"}):
        problems.append((("sec",), f"{aid}: the hand must touch main (or a tool) during the action"))
    for role in action.structure_pre:
        if role not in action.roles:
            problems.append((("structure_pre", role), f"{aid}: structure_pre names undeclared role {role!r}"
                             + suggest(role, sorted(action.roles))))
    changes = any(r.first != r.last and not r.involves_hand for r in action.rows)
    if changes != action.changes_structure:
        problems.append((("changes_structure",), f"{aid}: changes_structure is "
                         f"{action.changes_structure} but the SEC template "
                         f"{'changes' if changes else 'does not change'} the SEM between the "
                         "first and last keyframe"))
    if action.intermediate and not action.changes_structure:
        problems.append((("intermediate",), f"{aid}: intermediate actions must change structure (Sec. 3.2.6)"))
    return problems


class Ontology:
    """A set of actions by id, with alias lookup and helpful errors."""

    def __init__(self, actions: Iterable[Action], sources: Sequence[str] = ()) -> None:
        self.actions: dict[str, Action] = {}
        for a in sorted(actions, key=lambda a: a.number):
            self.actions[a.id] = a
        self.sources = tuple(sources)
        self._alias: dict[str, str] = {}
        for a in self.actions.values():
            for alias in (a.id, a.name, *a.aliases):
                self._alias.setdefault(_norm(alias), a.id)

    def __iter__(self):
        return iter(self.actions.values())

    def __len__(self) -> int:
        return len(self.actions)

    def __contains__(self, name: str) -> bool:
        return _norm(name) in self._alias

    def get(self, name: str) -> Action:
        """Look an action up by id, thesis name or alias; unknown names suggest the nearest."""
        key = _norm(name)
        if key in self._alias:
            return self.actions[self._alias[key]]
        raise InputError(f"unknown action {name!r}" + suggest(key, list(self.actions)))

    def intermediate(self) -> list[Action]:
        """Actions the planner may insert as intermediate steps, by number."""
        return [a for a in self.actions.values() if a.intermediate]


def _norm(name: str) -> str:
    return re.sub(r"[\s\-]+", "_", name.strip().lower())


def _read(path: str | Path | None, text: str | None = None) -> tuple[dict, str]:
    data, source, _ = read_with_marks(path, text)
    return data, source


BUILTIN_SOURCE = "ontology/actions.yaml"


def _read_builtin() -> tuple[dict, str]:
    """The built-in ontology's data, checked against the schema, and its source name.

    Fast (docs/architecture.md, "Start-up"): from :mod:`secplan.cache` when this text was
    checked against this schema before; else read by libyaml without marks and checked,
    and stored. Should anything be wrong with it, :func:`read_with_marks` reads it again
    and raises the message naming the line.
    """
    from secplan import cache

    res = resources.files("secplan.ontology")
    text = res.joinpath("actions.yaml").read_text("utf-8")
    name = cache.key("ontology", text, res.joinpath("actions.schema.json").read_text("utf-8"))
    data = cache.load(name)
    if isinstance(data, dict) and isinstance(data.get("actions"), list):
        return data, BUILTIN_SOURCE
    try:
        data = yamlio.loads(text, BUILTIN_SOURCE, shipped=True)
    except InputError:
        data = None
    if not isinstance(data, dict) or schema_problems(data, BUILTIN_SOURCE):
        return _read(None)  # raises, naming the line
    cache.save(name, data)
    return data, BUILTIN_SOURCE


def read_with_marks(path: str | Path | None, text: str | None = None
                    ) -> tuple[dict, str, yamlio.Marks]:
    """Read one ontology file (None: the built-in) and check it against the schema.

    Returns the data, its source name and the :class:`~secplan.sec.yamlio.Marks` of its
    values. An unreadable or empty file, or one that is not a mapping, is an InputError.
    """
    if path is None:
        res = resources.files("secplan.ontology").joinpath("actions.yaml")
        source = BUILTIN_SOURCE
        data, marks = yamlio.loads_with_marks(res.read_text("utf-8"), source=source, shipped=True)
    else:
        source = str(path)
        data, marks = (yamlio.load_file_with_marks(path) if text is None
                       else yamlio.loads_with_marks(text, source))
    if data is None:
        raise InputError("the file is empty; an ontology file is a mapping with an 'actions' "
                         "list", where=source)
    if not isinstance(data, dict):
        raise InputError("an ontology file must be a mapping with an 'actions' list",
                         where=marks.value(()))
    _validate_schema(data, source, marks)
    return data, source, marks


#: mapping fields of an action that an overlay merges key by key (their values - a role's
#: binding, a SEC row, a structure's marks - are single values and replace)
MERGED_FIELDS = ("roles", "sec", "structure_pre", "role_aliases")


def merge_entry(base: Mapping[str, Any] | None, overlay: Mapping[str, Any]) -> dict[str, Any]:
    """One action entry after an overlay entry with the same id (``base`` None: a new one).

    The merge rule, field-deep (docs/ontology.md, "Overlays"): a field the overlay does not
    write is kept; a scalar or list field (``number``, ``args``, ``structure_post``,
    ``primitives``, ...) replaces the base's; a mapping field of :data:`MERGED_FIELDS`
    merges key by key, so ``structure_pre: {main: [yes, yes, yes]}`` changes main's marks and
    keeps ``secondary``; ``null`` deletes - ``secondary: null`` under ``structure_pre``
    removes that key, ``aliases: null`` removes the field (back to its default).

    Why not replace whole fields: an overlay that writes one precondition must not silently
    drop the others (it did: ``structure_pre: {main: ...}`` lost ``secondary``, which made
    ``put_on_top`` accept any secondary). Why not recurse into the values: a binding
    ``{rests_on: main}`` is one choice of kind, and merging ``{touching: main}`` into it
    would give two kinds.

    >>> merge_entry({"id": "x", "structure_pre": {"main": [1], "secondary": [2]}},
    ...             {"id": "x", "structure_pre": {"main": [3]}})["structure_pre"]
    {'main': [3], 'secondary': [2]}
    >>> merge_entry({"id": "x", "roles": {"main": "arg", "tool": "arg"}},
    ...             {"id": "x", "roles": {"tool": None}})["roles"]
    {'main': 'arg'}
    """
    out: dict[str, Any] = {k: (dict(v) if isinstance(v, dict) else v)
                           for k, v in (base or {}).items()}
    for key, value in overlay.items():
        if value is None:
            out.pop(key, None)
        elif key in MERGED_FIELDS and isinstance(value, dict) and isinstance(out.get(key), dict):
            merged = dict(out[key])
            for k, v in value.items():
                if v is None:
                    merged.pop(k, None)
                else:
                    merged[k] = v
            out[key] = merged
        elif key in MERGED_FIELDS and isinstance(value, dict):
            out[key] = {k: v for k, v in value.items() if v is not None}
        else:
            out[key] = value
    return out


def load_ontology(overlays: Sequence[str | Path] | None = None, *, strict: bool = True) -> Ontology:
    """Load the built-in ontology, then merge each overlay file by action id
    (:func:`merge_entry`: field-deep, ``null`` deletes).

    >>> onto = load_ontology()
    >>> onto.get("pick and place").id
    'put_on_top'
    >>> len(onto)
    32
    """
    base, base_src = _read_builtin()
    entries: dict[str, dict] = {}
    where: dict[str, str] = {}
    for e in base["actions"]:
        entries[e["id"]] = dict(e)
        where[e["id"]] = _builtin_line(e["id"])
    sources = [base_src]
    for path in overlays or []:
        data, src, marks = read_with_marks(path)
        sources.append(src)
        mine: dict[str, str] = {}
        for i, e in enumerate(data["actions"]):
            aid = e["id"]
            here = marks.value(("actions", i, "id"))
            if aid in mine:
                raise InputError(f"duplicate id {aid!r} (first at {mine[aid]}); give each "
                                 "action once per file", where=here)
            mine[aid] = here
            merged = merge_entry(entries.get(aid), e)
            missing = [f for f in REQUIRED_FIELDS if f not in merged]
            if missing:  # (the schema refuses null for required fields: a new id)
                raise InputError(new_action_message(aid, missing, list(entries)), where=here)
            entries[aid] = merged
            where[aid] = here
    actions = [_parse_action(e, where[aid]) for aid, e in entries.items()]
    numbers: dict[int, str] = {}
    for a in actions:
        if a.number in numbers:
            raise InputError(f"actions {numbers[a.number]!r} and {a.id!r} share number {a.number}",
                             where=a.source)
        numbers[a.number] = a.id
    onto = Ontology(actions, sources)
    if strict:
        for a in actions:
            problems = check_action(a)
            if problems:
                raise InputError(problems[0], where=a.source)
    return onto


def new_action_message(aid: str, missing: Sequence[str], known: Sequence[str]) -> str:
    """Message for an overlay entry with a new id that lacks required fields: most often a
    misspelt id meant to override an existing action (``put_on_topp``)."""
    text = f"new action {aid!r} lacks field(s) {', '.join(missing)}"
    hint = suggest(aid, list(known))
    if hint:
        text += f"{hint}; an entry with an existing id overrides only the fields it gives"
    return text


def _builtin_path() -> str:
    return str(resources.files("secplan.ontology").joinpath("actions.yaml"))


_BUILTIN_LINES: dict[str, int] = {}


def _builtin_line(aid: str) -> str:
    """``ontology/actions.yaml:LINE`` of a built-in action (read once)."""
    if not _BUILTIN_LINES:
        text = Path(_builtin_path()).read_text(encoding="utf-8")
        for i, line in enumerate(text.splitlines(), 1):
            m = re.match(r"^\s*- id:\s*([a-z0-9_]+)", line)
            if m:
                _BUILTIN_LINES[m.group(1)] = i
    return f"ontology/actions.yaml:{_BUILTIN_LINES.get(aid, 0)}"
