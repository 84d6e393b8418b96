"""Recipes (thesis Sec. 3.2.5): named lists of target actions and other recipes.

A recipe file (default ``ontology/recipes.yaml``) maps recipe names to ``params`` (optional)
and ``steps``. A step is ``ACTION(ARG, ...)`` with an ontology action id, or a recipe call
``RECIPE(ARG, ...)`` (a recipe without parameters may be written bare). :func:`load_recipes`
lints the file like the ontology's own loader: unknown action or recipe ids (with a did-you-mean
hint), wrong arity, repeated parameters and recipe cycles are one-line
:class:`~secplan.errors.InputError` s naming ``file:line:column``.

:func:`expand` turns a recipe into the goal text of its target actions in order (depth-first,
steps in the order written), and :func:`resolve_terms` binds the object terms to a scene:
a term is a scene object's name, a parameter's piece (``fruit_piece1``), or a kind exactly one
scene object has. Objects are named by the scene (or the kind) and never chosen by a planner:
a recipe is the user's instruction, the symbolic planner only adds what knowledge requires.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from secplan.sec import yamlio
from secplan.sec.goal import GOAL_RE, split_top

from secplan.errors import InputError, suggest

NAME_RE = re.compile(r"^[A-Za-z]\w*$")
PIECE_RE = re.compile(r"^(.+)_piece(\d+)$")


@dataclass(frozen=True)
class Call:
    """One step of a recipe: an action or a recipe, with its argument terms; ``where`` is the
    step's ``file:line:column``."""

    name: str
    args: tuple[str, ...]
    is_recipe: bool
    where: str


@dataclass(frozen=True)
class Recipe:
    """A named list of steps with its parameters."""

    name: str
    params: tuple[str, ...]
    steps: tuple[Call, ...]
    where: str


class Recipes:
    """The recipes of one file, linted (no unknown ids, no cycles, arities right)."""

    def __init__(self, recipes: dict[str, Recipe], source: str) -> None:
        self.recipes = recipes
        self.source = source

    def __contains__(self, name: str) -> bool:
        return name in self.recipes

    def names(self) -> list[str]:
        return list(self.recipes)

    def get(self, name: str, *, field: str = "--recipe") -> Recipe:
        if name not in self.recipes:
            raise InputError(f"{field}: unknown recipe {name!r}" + suggest(name, self.names())
                             + f"; {self.source} has {', '.join(self.names())}")
        return self.recipes[name]

    def depth(self, name: str) -> int:
        """Nesting depth: 1 for a recipe of actions only, 1 + the deepest called recipe else."""
        r = self.recipes[name]
        inner = [self.depth(c.name) for c in r.steps if c.is_recipe]
        return 1 + max(inner, default=0)


def default_path() -> Path:
    return Path(str(resources.files("secplan.ontology").joinpath("recipes.yaml")))


def _parse_call(text: str) -> tuple[str, tuple[str, ...]] | None:
    text = text.strip()
    if NAME_RE.match(text):
        return text, ()
    m = GOAL_RE.match(text)
    if not m:
        return None
    inner = m.group(2).strip()
    args = tuple(a.strip() for a in split_top(inner, ",")) if inner else ()
    if any(not a for a in args):
        return None
    return m.group(1).strip(), args


def load_recipes(path: str | Path | None = None, ontology=None) -> Recipes:
    """Load and lint a recipe file (default: the shipped ``ontology/recipes.yaml``).

    With ``ontology`` the action ids and arities are checked; errors name ``file:line:col``.
    """
    data, marks = yamlio.load_data_file(path, default_path(), "ontology/recipes.yaml", "recipes",
                                        dict, "a recipe file")
    extra = sorted(set(map(str, data)) - {"version", "recipes"})
    if extra:
        raise InputError(f"unknown field {extra[0]!r}" + suggest(extra[0], ["version", "recipes"]),
                         where=marks.key((extra[0],)))
    raw = data["recipes"]
    names = [str(k) for k in raw]
    actions = [a.id for a in ontology] if ontology is not None else []
    clash = sorted(set(names) & set(actions))
    if clash:
        raise InputError(f"recipe {clash[0]!r} has the name of an ontology action; rename it",
                         where=marks.key(("recipes", clash[0])))
    recipes: dict[str, Recipe] = {}
    for name, entry in raw.items():
        base = ("recipes", name)
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise InputError(f"recipe name {name!r} must be a word (letters, digits, _)",
                             where=marks.key(base))
        if not isinstance(entry, dict):
            raise InputError(f"recipe {name}: must be a mapping with 'steps'", where=marks.value(base))
        unknown = sorted(set(map(str, entry)) - {"params", "steps", "doc"})
        if unknown:
            raise InputError(f"recipe {name}: unknown field {unknown[0]!r}"
                             + suggest(unknown[0], ["params", "steps", "doc"]),
                             where=marks.key(base + (unknown[0],)))
        params = entry.get("params", [])
        if not isinstance(params, list) or not all(isinstance(p, str) and NAME_RE.match(p)
                                                   for p in params):
            raise InputError(f"recipe {name}: params must be a list of words",
                             where=marks.value(base + ("params",)))
        dup = [p for i, p in enumerate(params) if p in params[:i]]
        if dup:
            raise InputError(f"recipe {name}: parameter {dup[0]!r} given twice",
                             where=marks.value(base + ("params",)))
        steps = entry.get("steps")
        if not isinstance(steps, list) or not steps:
            raise InputError(f"recipe {name}: 'steps' must be a non-empty list",
                             where=marks.value(base + ("steps",) if "steps" in entry else base))
        calls = []
        for i, text in enumerate(steps):
            where = marks.value(base + ("steps", i))
            parsed = _parse_call(text) if isinstance(text, str) else None
            if parsed is None:
                hint = ("; in a [...] list YAML splits at commas: quote the step or use a "
                        "'- ' list" if isinstance(text, str) and text.count("(") != text.count(")")
                        else "")
                raise InputError(f"recipe {name}: cannot read step {text!r}; write ACTION(ARG, ...) "
                                 f"or RECIPE(ARG, ...){hint}", where=where)
            head, args = parsed
            if head in raw:
                want = raw[head].get("params", []) if isinstance(raw[head], dict) else []
                if isinstance(want, list) and len(args) != len(want):
                    raise InputError(f"recipe {name}: recipe {head} takes {len(want)} argument(s)"
                                     f" ({', '.join(map(str, want)) or 'none'}), got {len(args)}",
                                     where=where)
                calls.append(Call(head, args, True, where))
                continue
            if ontology is None:
                calls.append(Call(head, args, False, where))
                continue
            try:
                action = ontology.get(head)
            except InputError:
                raise InputError(f"recipe {name}: unknown action or recipe {head!r}"
                                 + suggest(head, names + actions), where=where) from None
            if len(args) != len(action.args):
                raise InputError(f"recipe {name}: {action.id} takes {len(action.args)} "
                                 f"argument(s) {action.signature()}, got {len(args)}", where=where)
            calls.append(Call(action.id, args, False, where))
        recipes[name] = Recipe(name, tuple(params), tuple(calls), marks.key(base))
    _check_cycles(recipes)
    return Recipes(recipes, marks.source)


def _check_cycles(recipes: dict[str, Recipe]) -> None:
    """A recipe that calls itself, directly or through others, is refused (with the cycle)."""
    state: dict[str, int] = {}  # 1 on the path, 2 done

    def visit(name: str, path: list[str]) -> None:
        state[name] = 1
        for call in recipes[name].steps:
            if not call.is_recipe:
                continue
            if state.get(call.name) == 1:
                cycle = path[path.index(call.name):] + [name, call.name] if call.name in path \
                    else [name, call.name]
                raise InputError(f"recipe cycle: {' -> '.join(dict.fromkeys(cycle[:-1]))} -> "
                                 f"{call.name}", where=call.where)
            if state.get(call.name) is None:
                visit(call.name, path + [name])
        state[name] = 2

    for name in recipes:
        if state.get(name) is None:
            visit(name, [])


def _substitute(term: str, env: dict[str, str]) -> str:
    if term in env:
        return env[term]
    m = PIECE_RE.match(term)
    if m and m.group(1) in env:
        return f"{env[m.group(1)]}_piece{m.group(2)}"
    return term


def expand(recipes: Recipes, name: str, args: tuple[str, ...] = ()) -> list[tuple[str, tuple[str, ...]]]:
    """The target actions of recipe ``name`` in order: ``(action id, argument terms)``.

    Depth first, steps in the order written; parameters replaced by the caller's terms.
    """
    recipe = recipes.get(name)
    if len(args) != len(recipe.params):
        raise InputError(f"--recipe: {name} takes {len(recipe.params)} argument(s), got {len(args)}")
    env = dict(zip(recipe.params, args))
    out: list[tuple[str, tuple[str, ...]]] = []
    for call in recipe.steps:
        terms = tuple(_substitute(a, env) for a in call.args)
        if call.is_recipe:
            out += expand(recipes, call.name, terms)
        else:
            out.append((call.name, terms))
    return out


def resolve_terms(steps: list[tuple[str, tuple[str, ...]]], names: list[str],
                  kinds: dict[str, str], *, field: str = "--recipe") -> list[str]:
    """Bind the object terms of expanded steps to scene objects: ``ACTION(obj, ...)`` texts.

    A term is a scene name; else the first piece ``X_pieceK`` of a resolved term X; else a
    kind exactly one scene object has. Anything else is an :class:`InputError`.
    """
    by_kind: dict[str, list[str]] = {}
    for n in names:
        by_kind.setdefault(kinds.get(n, n), []).append(n)

    def one(term: str) -> str:
        if term in names:
            return term
        m = PIECE_RE.match(term)
        if m:
            return f"{one(m.group(1))}_piece{m.group(2)}"
        objs = by_kind.get(term, [])
        if len(objs) == 1:
            return objs[0]
        if len(objs) > 1:
            raise InputError(f"{field}: kind {term!r} names {len(objs)} scene objects "
                             f"({', '.join(objs)}); a recipe needs one: name the object")
        raise InputError(f"{field}: {term!r} is neither a scene object nor a kind of one"
                         + suggest(term, names + list(by_kind)) + f"; the scene has {', '.join(names)}")

    return [f"{action}({', '.join(one(t) for t in terms)})" for action, terms in steps]


def recipe_goal(recipes: Recipes, call: str, scene) -> str:
    """The goal text (stages separated by ';') of the recipe call ``call`` on ``scene``:
    ``prepare_dinner`` or ``make_fruit_salad(apple)``."""
    parsed = _parse_call(call)
    if parsed is None:
        raise InputError(f"--recipe: cannot read {call!r}; write NAME or NAME(ARG, ...)")
    name, args = parsed
    steps = expand(recipes, name, args)
    world = scene.world
    kinds = {world.names[i]: world.kinds[i] for i in range(world.n)}
    return "; ".join(resolve_terms(steps, list(scene.names), kinds))
