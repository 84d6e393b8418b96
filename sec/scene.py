"""Scene files: YAML -> :class:`Scene` (a SEM plus what perception adds).

Two equivalent forms (docs/scene-format.md):

* thesis notation - ``objects`` (position = id) and a ``sem`` matrix with the id on the
  diagonal and ``T``/``N``/``A`` elsewhere;
* relations - ``relations: ["red_apple on cutting_board", "cup touches box"]`` with
  ``absent: [...]``.

Both take ``supports``, ``kinds`` (default: the name), ``contains: {bottle: sauce}`` (the
content is absent, hidden inside), and perception's optional ``positions``, ``sizes`` and
``esec`` pose vectors. A scene may name a default ``goal``.

Every problem is an :class:`InputError` naming the file and the field (and line where the
YAML parser knows it).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from secplan.sec import yamlio
from secplan.sec.state import Analysis, State, World, bits, derived_relations, make_state

from secplan.errors import InputError, suggest

if TYPE_CHECKING:
    import networkx as nx  # 0.1 s to import: only sec.sem and sec.matching build graphs

NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]*$")
RELATION_RE = re.compile(r"^\s*(\S+)\s+(on|beside|touches|touching|next_to)\s+(\S+)\s*$")
MAX_OBJECTS = 128  # Python ints hold any bitmask; beyond this a scene is no longer a table top
KNOWN_FIELDS = {
    "objects", "supports", "sem", "relations", "absent", "kinds", "contains",
    "positions", "sizes", "esec", "goal", "name", "description", "notes",
}


@dataclass
class Scene:
    """A scene: the objects, their touching relations and perception's extras."""

    world: World
    state: State
    source: str = "<scene>"
    name: str = ""
    goal: str | list | None = None  # a goal string, or a list of stages (sec/goal.py)
    positions: dict[str, list[float]] = field(default_factory=dict)
    sizes: dict[str, list[float]] = field(default_factory=dict)
    esec: list[dict[str, Any]] = field(default_factory=list)
    description: str = ""

    @property
    def names(self) -> list[str]:
        return self.world.all_names(self.state)

    def index(self, name: str, *, what: str = "object") -> int:
        names = self.names
        if name in names:
            return names.index(name)
        raise InputError(f"unknown {what} {name!r}" + suggest(name, names)
                         + f"; the scene has {', '.join(names)}")

    def with_state(self, state: State) -> Scene:
        return Scene(self.world, state, self.source, self.name, self.goal, self.positions,
                     self.sizes, self.esec, self.description)

    def graph(self) -> nx.Graph:
        """The SEM as a networkx graph (see :func:`secplan.sec.sem.to_graph`)."""
        from secplan.sec.sem import to_graph

        return to_graph(self)

    def relations(self) -> dict[str, list]:
        """``{"on": [[x, y], ...], "beside": [[x, y], ...], "absent": [...]}`` by name."""
        return describe(self.world, self.state)


def floating(names: Sequence[str], supports: Iterable[str], pairs: Iterable[tuple[str, str]]
             ) -> list[str]:
    """Objects that no chain of touching pairs links to a support ("nothing floats").

    The scene loader refuses such scenes; perception (:func:`secplan.geometry.perceive`) only
    warns, since a cloud may have missed a contact.
    """
    index = {n: i for i, n in enumerate(names)}
    state = make_state(len(names), [(index[a], index[b]) for a, b in pairs])
    an = Analysis(state, sum(1 << index[s] for s in supports))
    return [names[i] for i in range(len(names)) if an.level[i] < 0]


def describe(world: World, state: State) -> dict[str, list]:
    """Derived on/beside relations and absent objects of a state, by name, sorted
    (``beside`` between two supports is left out: it says nothing about an object)."""
    names = world.all_names(state)
    on_pairs, beside_pairs = derived_relations(world, state)
    on = [[names[i], names[j]] for i, j in on_pairs]
    beside = [[names[i], names[j]] for i, j in beside_pairs
              if not (world.is_support(i) or world.is_support(j))]
    absent = [names[i] for i in bits(state.absent)]
    return {"on": sorted(on), "beside": sorted(beside), "absent": sorted(absent)}


def _need_list(data: Mapping, key: str, where: str) -> list:
    value = data.get(key, [])
    if value is None:
        return []
    if not isinstance(value, list):
        raise InputError(f"'{key}' must be a list", where=where)
    return value


def _check_name(name: Any, where: str, field_name: str) -> str:
    if isinstance(name, bool) or not isinstance(name, (str, int)):
        raise InputError(f"{field_name}: object names must be strings, got {name!r}", where=where)
    name = str(name)
    if not NAME_RE.fullmatch(name):  # fullmatch: '$' of match() lets a trailing newline in
        raise InputError(f"{field_name}: invalid object name {name!r} (letters, digits, _ and -, "
                         "starting with a letter; no spaces, newlines or control characters)",
                         where=where)
    return name


def load_scene(path: str | Path) -> Scene:
    """Read a scene file (YAML).

    Errors point at the offending value's ``file:line:column``: every check of
    :func:`scene_from_dict` names its field first (``relations[2]: ...``, ``sem[1][3]:``,
    ``positions.cup:``, ``'kinds' must ...``); :func:`_at_field` looks that path up in the
    document's :class:`~secplan.sec.yamlio.Marks`.
    """
    return load_scene_with_data(path)[0]


def load_scene_with_data(path: str | Path) -> tuple[Scene, Any]:
    """:func:`load_scene`, and the parsed document it was built from (for a caller that
    passes the data on - a crosscheck task - after every strict check has passed here)."""
    source = str(path)
    with yamlio.collector_paused():  # the marks hold the node tree: yamlio.collector_paused
        data, marks = yamlio.load_file_with_marks(path)
        try:
            return scene_from_dict(data, source=source), data
        except InputError as exc:
            raise _at_field(exc, source, marks) from None
        finally:
            del marks  # freed by reference counting, before the collector runs again


_FIELD_PATH = re.compile(r"^'?([a-z_]+)'?((?:\[\d+\])*)(?: row (\d+))?(?:\.([A-Za-z0-9_-]+))?[: ]")
_UNKNOWN_FIELD = re.compile(r"^unknown field '([^']+)'")


def _at_field(exc: InputError, source: str, marks: yamlio.Marks) -> InputError:
    """``exc`` with its place narrowed from the file (or a guessed line) to the value's
    ``line:column``, when its message starts with a field path the document has."""
    where = exc.where or ""
    if where != source and not where.startswith(source + ":"):
        return exc
    message = str(exc)[len(where) + 2:] if where else str(exc)
    m = _UNKNOWN_FIELD.match(message)
    if m:
        return InputError(message, where=marks.key((m.group(1),)))
    m = _FIELD_PATH.match(message)
    if not m or not marks.has((m.group(1),)):
        return exc
    path: tuple = (m.group(1),) + tuple(int(i) for i in re.findall(r"\d+", m.group(2) or ""))
    if m.group(3):
        path += (int(m.group(3)),)
    if m.group(4):
        path += (m.group(4),)
    return InputError(message, where=marks.value(path))


def scene_from_dict(data: Any, source: str = "<scene>") -> Scene:
    """Build a :class:`Scene` from parsed YAML data; see the module docstring."""
    if not isinstance(data, dict):
        raise InputError("a scene file must be a mapping (objects:, supports:, sem: or relations:)",
                         where=source)
    unknown = set(map(str, data)) - KNOWN_FIELDS
    if unknown:
        bad = sorted(unknown)[0]
        raise InputError(f"unknown field {bad!r}" + suggest(bad, sorted(KNOWN_FIELDS)),
                         where=source)
    raw_objects = _need_list(data, "objects", source)
    if not raw_objects:
        raise InputError("'objects' must list at least one object", where=source)
    names = [_check_name(o, source, "objects") for o in raw_objects]
    contains = {} if data.get("contains") is None else data["contains"]  # [] is no mapping
    if not isinstance(contains, dict):
        raise InputError("'contains' must map a holder to its content, e.g. {bottle: sauce}",
                         where=source)
    for holder, content in contains.items():
        for c in content if isinstance(content, list) else [content]:
            c = _check_name(c, source, "contains")
            if c not in names:
                names.append(c)  # the content is hidden: it need not be listed
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(f"objects: duplicate name(s) {', '.join(sorted(dup))}", where=source)
    if len(names) > MAX_OBJECTS:
        raise InputError(f"objects: {len(names)} objects, at most {MAX_OBJECTS} are supported",
                         where=source)
    index = {n: i for i, n in enumerate(names)}

    def idx(name: Any, fld: str) -> int:
        if type(name) is str and name in index:  # a listed name was checked when listed
            return index[name]
        name = _check_name(name, source, fld)
        if name not in index:
            raise InputError(f"{fld}: unknown object {name!r}" + suggest(name, names),
                             where=source)
        return index[name]

    supports_list = _need_list(data, "supports", source)
    if not supports_list:
        raise InputError("'supports' must name at least one support (e.g. [table])", where=source)
    supports = 0
    for k, s in enumerate(supports_list):
        supports |= 1 << idx(s, f"supports[{k}]")

    kinds_map = {} if data.get("kinds") is None else data["kinds"]
    if not isinstance(kinds_map, dict):
        raise InputError("'kinds' must map object names to kinds", where=source)
    kinds = list(names)
    for name, kind in kinds_map.items():
        i = idx(name, f"kinds.{name}")
        if not isinstance(kind, str) or not kind:
            raise InputError(f"kinds: kind of {name!r} must be a non-empty string", where=source)
        kinds[i] = kind

    n = len(names)
    absent = 0
    inside: list[tuple[int, int]] = []
    holder_of: dict[int, str] = {}
    for holder, content in contains.items():
        h = idx(holder, f"contains.{holder}")
        for c in content if isinstance(content, list) else [content]:
            ci = idx(c, f"contains.{holder}")
            if ci == h:
                raise InputError(f"contains: {holder!r} cannot contain itself", where=source)
            if ci in holder_of:
                where_first = ("twice" if holder_of[ci] == str(holder)
                               else f"in {holder_of[ci]!r} and in {holder!r}")
                raise InputError(f"contains.{holder}: {names[ci]!r} is contained {where_first}; "
                                 "an object is inside at most one holder, once", where=source)
            holder_of[ci] = str(holder)
            absent |= 1 << ci
            inside.append((ci, h))
    for k, a in enumerate(_need_list(data, "absent", source)):
        absent |= 1 << idx(a, f"absent[{k}]")

    pairs: list[tuple[int, int]] = []
    explicit: list[tuple[str, int, int, str]] = []  # (word, a, b, field path)
    if "sem" in data and "relations" in data:
        raise InputError("give either 'sem' or 'relations', not both", where=source)
    if "sem" in data:
        pairs, absent = _parse_matrix(data["sem"], names[: len(raw_objects)], n, absent, source)
    else:
        read: set[str] = set()  # a relation written twice says nothing new: checked once
        for k, text in enumerate(_need_list(data, "relations", source)):
            if type(text) is str and text in read:
                continue
            fld = f"relations[{k}]"
            if not isinstance(text, str):
                raise InputError(f"{fld}: expected a string like 'cup on table', got {text!r}"
                                 " (quote relations: YAML reads a bare 'on' as true)",
                                 where=source)
            m = RELATION_RE.match(text)
            if not m:
                raise InputError(f"{fld}: cannot read {text!r}; write 'A on B', 'A beside B' or "
                                 "'A touches B'", where=source)
            a, word, b = m.group(1), m.group(2), m.group(3)
            ia, ib = idx(a, fld), idx(b, fld)
            if ia == ib:
                raise InputError(f"{fld}: {a!r} cannot {'rest on' if word == 'on' else 'touch'} itself",
                                 where=source)
            for i in (ia, ib):
                if absent >> i & 1:
                    raise InputError(f"{fld}: {names[i]!r} is absent and cannot touch anything",
                                     where=source)
            if word == "on" and supports >> ia & 1:
                raise InputError(f"{fld}: support {a!r} cannot rest on another object",
                                 where=source)
            pairs.append((ia, ib))
            read.add(text)
            if word in ("on", "beside", "next_to"):
                explicit.append(("on" if word == "on" else "beside", ia, ib, fld))
    state = make_state(n, sorted(set(tuple(sorted(p)) for p in pairs)), absent, inside)
    world = World(tuple(names), tuple(kinds), supports)
    an = Analysis(state, supports)
    loose = [names[i] for i in bits(an.present) if an.level[i] < 0]
    if loose:
        raise InputError(
            f"{', '.join(loose)} touch(es) no support, directly or through other objects; "
            "every present object must rest on something (add e.g. 'X on table')", where=source)
    for word, a, b, fld in explicit:
        la, lb = an.level[a], an.level[b]
        text = f"{names[a]} {word} {names[b]}"
        if word == "on" and la != lb + 1:
            raise InputError(
                f"{fld}: {text!r} contradicts the scene: {names[a]} is at level {la} and "
                f"{names[b]} at level {lb} (levels count touching steps from the supports; "
                "an object rests on a neighbour one level lower)", where=source)
        if word == "beside" and la != lb:
            raise InputError(
                f"{fld}: {text!r} contradicts the scene: {names[a]} is at level {la} and "
                f"{names[b]} at level {lb}; objects side by side share a level", where=source)
    goal = data.get("goal")
    if goal is not None and not isinstance(goal, (str, list)):
        raise InputError("'goal' must be a string like 'put_on_top(a, b)' or 'on(a, b)', or a "
                         f"list of stages, got {type(goal).__name__}", where=source)
    positions = _vectors(data.get("positions"), "positions", index, source)
    sizes = _vectors(data.get("sizes"), "sizes", index, source, positive=True)
    esec = [] if data.get("esec") is None else data["esec"]
    if not isinstance(esec, list):
        raise InputError("'esec' must be a list of {a:, b:, relation:, blocked:, free:}", where=source)
    for k, e in enumerate(esec):
        if not isinstance(e, dict) or "a" not in e or "b" not in e:
            raise InputError(f"esec[{k}]: needs at least 'a' and 'b'", where=source)
        idx(e["a"], f"esec[{k}].a")
        idx(e["b"], f"esec[{k}].b")
    return Scene(world, state, source, str(data.get("name", Path(source).stem)), goal,
                 positions, sizes, esec, str(data.get("description", "")))


def _vectors(value: Any, fld: str, index: Mapping[str, int], source: str, *,
             positive: bool = False) -> dict[str, list[float]]:
    """``{name: [x, y, z]}`` of finite numbers (``positive``, for sizes: none negative and
    not all zero - zero along one axis is the extent of a flat cloud, which perception
    reports for a plate seen edge-on, so it is allowed).

    NaN and infinity are refused here (YAML's ``.nan``/``.inf`` read as floats): they would
    pass every comparison of the geometry as false and make on/beside silently wrong."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InputError(f"'{fld}' must map object names to [x, y, z]", where=source)
    out = {}
    for name, vec in value.items():
        if str(name) not in index:
            raise InputError(f"{fld}: unknown object {name!r}" + suggest(str(name), list(index)),
                             where=source)
        if (not isinstance(vec, list) or len(vec) != 3
                or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vec)):
            raise InputError(f"{fld}.{name}: expected three numbers [x, y, z]", where=source)
        vec = [float(v) for v in vec]
        if not all(math.isfinite(v) for v in vec):
            raise InputError(f"{fld}.{name}: {vec} holds NaN or infinity; give finite numbers",
                             where=source)
        if positive and (min(vec) < 0 or max(vec) == 0):
            raise InputError(f"{fld}.{name}: {vec}: a size is never negative, and not zero "
                             "along every axis", where=source)
        out[str(name)] = vec
    return out


def _parse_matrix(sem: Any, names: Sequence[str], n: int, absent: int,
                  source: str) -> tuple[list[tuple[int, int]], int]:
    """Thesis SEM notation: square, symmetric, id on the diagonal, T/N/A elsewhere."""
    m = len(names)
    if not isinstance(sem, list) or not all(isinstance(r, list) for r in sem):
        raise InputError("'sem' must be a list of rows", where=source)
    if len(sem) != m:
        raise InputError(f"sem: {len(sem)} rows for {m} objects; the matrix must be square "
                         "with one row per object", where=source)
    for i, row in enumerate(sem):
        if len(row) != m:
            raise InputError(f"sem row {i}: {len(row)} entries, expected {m} (square matrix)",
                             where=source)
    cells: list[list[str]] = []
    for i, row in enumerate(sem):
        out = []
        for j, v in enumerate(row):
            if i == j:
                if isinstance(v, bool) or not isinstance(v, int) or v != i:
                    raise InputError(f"sem[{i}][{j}]: the diagonal holds the object id {i}, got {v!r}",
                                     where=source)
                out.append(str(i))
                continue
            s = str(v).strip().upper() if isinstance(v, str) else None
            if s not in ("T", "N", "A"):
                raise InputError(f"sem[{i}][{j}]: expected T, N or A, got {v!r}", where=source)
            out.append(s)
        cells.append(out)
    for i in range(m):
        for j in range(i + 1, m):
            if cells[i][j] != cells[j][i]:
                raise InputError(
                    f"sem: not symmetric at [{i}][{j}]={cells[i][j]} vs [{j}][{i}]={cells[j][i]} "
                    f"({names[i]}, {names[j]})", where=source)
    for i in range(m):
        others = [cells[i][j] for j in range(m) if j != i]
        if others and all(c == "A" for c in others):
            absent |= 1 << i
    pairs = []
    for i in range(m):
        for j in range(i + 1, m):
            c = cells[i][j]
            if c == "A" and not (absent >> i & 1 or absent >> j & 1):
                raise InputError(f"sem[{i}][{j}]: A between present objects {names[i]} and {names[j]}"
                                 " (an absent object has A in its whole row)", where=source)
            if c != "A" and (absent >> i & 1 or absent >> j & 1):
                who = names[i] if absent >> i & 1 else names[j]
                raise InputError(f"sem[{i}][{j}]: {who} is absent but has {c} here", where=source)
            if c == "T":
                pairs.append((i, j))
    return pairs, absent


def scene_to_dict(scene: Scene, state: State | None = None) -> dict[str, Any]:
    """Serialise (a state of) a scene in the relations form, which round-trips."""
    st = state or scene.state
    world = scene.world
    names = world.all_names(st)
    on, beside = derived_relations(world, st)
    rel = [f"{names[i]} on {names[j]}" for i, j in on]
    rel += [f"{names[i]} beside {names[j]}" for i, j in beside]
    hidden = dict(st.inside)
    out: dict[str, Any] = {"objects": names, "supports": [names[i] for i in bits(world.supports)],
                           "relations": rel}
    free_absent = [names[i] for i in bits(st.absent) if i not in hidden]
    if free_absent:
        out["absent"] = free_absent
    if hidden:
        out["contains"] = {}
        for h, holder in sorted(hidden.items()):
            out["contains"].setdefault(names[holder], []).append(names[h])
    kinds = {names[i]: world.kind(st, i) for i in range(len(names)) if world.kind(st, i) != names[i]}
    if kinds:
        out["kinds"] = kinds
    return out
