"""Read the exported PDDL text back and simulate it (VAL-style, our own code).

The differential test (docs/differential.md) checks the PDDL translation on the *written*
domain and problem, not on the compiler's trees: :func:`read_domain` and :func:`read_problem`
parse the text of :func:`secplan.pddl.compile.domain_pddl` / ``problem_pddl`` back into the
formula trees of :mod:`secplan.pddl.formula`, and :class:`Simulator` evaluates them.

Why our own evaluator: unified-planning's reader and simulator have no derived predicates
(axioms), and Fast Downward's translator compiles them away rather than answering "does this
ground action apply here, and what follows". The semantics implemented:

* a state is its set of true ground atoms (closed world); ``=`` is identity of names;
  quantifiers range over the objects of the variable's type;
* a derived atom holds when its body holds (evaluated on demand and memoised per state). The
  secplan domain's axioms are stratified and their ground dependencies are well-founded
  (``reach ?x ?l`` needs ``reach`` at a lower level, ``below`` follows ``rests-on`` down one
  level), so on-demand evaluation equals the least fixpoint of each stratum; a dependency cycle
  raises instead of answering;
* an action applies when its precondition holds; its effect is evaluated in the old state
  (every ``forall``/``when`` instance), deletes first, then adds (PDDL 2.1); ``increase``
  (action costs) is ignored.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass



# -- reading ----------------------------------------------------------------------------------------
def sexp(text: str) -> list:
    """The s-expressions of ``text`` (comments dropped, names lower-cased)."""
    tokens = []
    for line in text.splitlines():
        line = line.split(";", 1)[0]
        tokens += line.replace("(", " ( ").replace(")", " ) ").split()
    stack: list[list] = [[]]
    for t in tokens:
        if t == "(":
            stack.append([])
        elif t == ")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(t.lower())
    if len(stack) != 1:
        raise ValueError("unbalanced parentheses")
    return stack[0]


def _typed(items: Sequence[str]) -> tuple[tuple[str, str], ...]:
    """``?a ?b - t ?c - u`` as ``((?a, t), (?b, t), (?c, u))``."""
    out, pending, i = [], [], 0
    while i < len(items):
        if items[i] == "-":
            out += [(v, items[i + 1]) for v in pending]
            pending, i = [], i + 2
        else:
            pending.append(items[i])
            i += 1
    return tuple(out + [(v, "object") for v in pending])


def formula(e) -> tuple:
    """A PDDL condition as a :mod:`secplan.pddl.formula` tree."""
    head = e[0]
    if head == "and":
        return ("and", tuple(formula(g) for g in e[1:]))
    if head == "or":
        return ("or", tuple(formula(g) for g in e[1:]))
    if head == "not":
        return ("not", formula(e[1]))
    if head == "imply":
        return ("or", (("not", formula(e[1])), formula(e[2])))
    if head in ("exists", "forall"):
        return (head, _typed(e[1]), formula(e[2]))
    if head == "=":
        return ("=", e[1], e[2])
    return ("atom", head, tuple(e[1:]))


def effect(e) -> list:
    """A PDDL effect as a list of :mod:`secplan.pddl.formula` effects."""
    head = e[0]
    if head == "and":
        return [x for g in e[1:] for x in effect(g)]
    if head == "not":
        return [("del", e[1][0], tuple(e[1][1:]))]
    if head == "when":
        return [("when", formula(e[1]), effect(e[2]))]
    if head == "forall":
        return [("forall", _typed(e[1]), effect(e[2]))]
    if head in ("increase", "decrease", "assign"):
        return []
    return [("add", head, tuple(e[1:]))]


@dataclass
class ActionSchema:
    name: str
    params: tuple[tuple[str, str], ...]
    pre: tuple
    effects: list


@dataclass
class DomainText:
    """What the simulation needs of a domain file: derived predicates and actions."""

    derived: dict[str, tuple[tuple[tuple[str, str], ...], tuple]]
    actions: dict[str, ActionSchema]


@dataclass
class ProblemText:
    objects: dict[str, list[str]]  # type -> names
    init: frozenset[tuple]
    goal: tuple


def read_domain(text: str) -> DomainText:
    """The derived predicates and actions of a domain file."""
    (define,) = sexp(text)
    derived, actions = {}, {}
    for part in define[2:]:
        if part[0] == ":derived":
            head = part[1]
            derived[head[0]] = (_typed(head[1:]), formula(part[2]))
        elif part[0] == ":action":
            fields = dict(zip(part[2::2], part[3::2]))
            actions[part[1]] = ActionSchema(part[1], _typed(fields.get(":parameters", [])),
                                            formula(fields.get(":precondition", ["and"])),
                                            effect(fields.get(":effect", ["and"])))
    return DomainText(derived, actions)


def read_problem(text: str) -> ProblemText:
    """The objects, initial state and goal of a problem file."""
    (define,) = sexp(text)
    objects: dict[str, list[str]] = {}
    init, goal = [], ("and", ())
    for part in define[2:]:
        if part[0] == ":objects":
            for name, t in _typed(part[1:]):
                objects.setdefault(t, []).append(name)
        elif part[0] == ":init":
            init = [tuple(f) for f in part[1:] if f[0] != "="]
        elif part[0] == ":goal":
            goal = formula(part[1])
    return ProblemText(objects, frozenset(init), goal)


# -- simulating -------------------------------------------------------------------------------------
class _Eval:
    """Truth of formulas in one state; derived atoms memoised."""

    def __init__(self, sim: Simulator, facts: frozenset[tuple]) -> None:
        self.sim = sim
        self.facts = facts
        self.memo: dict[tuple, bool] = {}
        self.active: set[tuple] = set()

    def holds(self, f: tuple, env: dict[str, str]) -> bool:
        tag = f[0]
        if tag == "atom":
            args = tuple(env.get(a, a) for a in f[2])
            name = f[1]
            if name in self.sim.domain.derived:
                return self.derived(name, args)
            return (name,) + args in self.facts
        if tag == "=":
            return env.get(f[1], f[1]) == env.get(f[2], f[2])
        if tag == "not":
            return not self.holds(f[1], env)
        if tag == "and":
            return all(self.holds(g, env) for g in f[1])
        if tag == "or":
            return any(self.holds(g, env) for g in f[1])
        names = [v for v, _t in f[1]]
        inner = dict(env)  # nested calls copy before they bind, so one dict serves every combo
        body, holds, forall = f[2], self.holds, tag == "forall"
        if len(names) == 1:
            (v,) = names
            for o in self.sim.objects_of(f[1][0][1]):
                inner[v] = o
                if holds(body, inner) != forall:
                    return not forall
            return forall
        for combo in itertools.product(*[self.sim.objects_of(t) for _v, t in f[1]]):
            inner.update(zip(names, combo))
            if holds(body, inner) != forall:
                return not forall
        return forall

    def derived(self, name: str, args: tuple[str, ...]) -> bool:
        key = (name,) + args
        hit = self.memo.get(key)
        if hit is not None:
            return hit
        if key in self.active:
            raise RuntimeError(f"derived atom {key} depends on itself: not well-founded")
        self.active.add(key)
        params, body = self.sim.domain.derived[name]
        out = self.holds(body, dict(zip((v for v, _t in params), args)))
        self.active.discard(key)
        self.memo[key] = out
        return out


class Simulator:
    """Ground actions of a read-back domain and problem, applied to states (sets of atoms)."""

    def __init__(self, domain: DomainText, problem: ProblemText) -> None:
        self.domain = domain
        self.problem = problem
        self._objects = problem.objects

    def objects_of(self, t: str) -> list[str]:
        return self._objects.get(t, [])

    def holds(self, facts: frozenset[tuple], f: tuple) -> bool:
        return _Eval(self, facts).holds(f, {})

    def applicable(self, facts: frozenset[tuple], name: str, args: Sequence[str]) -> bool:
        a = self.domain.actions[name]
        return _Eval(self, facts).holds(a.pre, dict(zip((v for v, _t in a.params), args)))

    def apply(self, facts: frozenset[tuple], name: str, args: Sequence[str]) -> frozenset[tuple]:
        """The successor of ``facts`` (the precondition is not checked here)."""
        a = self.domain.actions[name]
        ev = _Eval(self, facts)
        env = dict(zip((v for v, _t in a.params), args))
        adds: set[tuple] = set()
        dels: set[tuple] = set()

        def run(effs: Iterable[tuple], env: dict[str, str]) -> None:
            for e in effs:
                tag = e[0]
                if tag == "add":
                    adds.add((e[1],) + tuple(env.get(x, x) for x in e[2]))
                elif tag == "del":
                    dels.add((e[1],) + tuple(env.get(x, x) for x in e[2]))
                elif tag == "when":
                    if ev.holds(e[1], env):
                        run(e[2], env)
                else:
                    names = [v for v, _t in e[1]]
                    for combo in itertools.product(*[self.objects_of(t) for _v, t in e[1]]):
                        run(e[2], {**env, **dict(zip(names, combo))})

        run(a.effects, env)
        return frozenset((facts - dels) | adds)


