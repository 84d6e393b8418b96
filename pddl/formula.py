"""A small formula and effect language: build PDDL as trees, print it once.

The generated domain is built as these trees (not as text) so that the compiler can
substitute, flatten and simplify them before ``domain.pddl`` is written for Fast Downward
and SymK. Plans are checked on the PDDL semantics by those planners themselves (the trace
problem of :func:`secplan.pddl.validate.trace_problem`), not by an evaluator of ours.

Formulas: ``("atom", pred, args)``, ``("=", a, b)``, ``("not", f)``, ``("and", [fs])``,
``("or", [fs])``, ``("exists", vars, f)``, ``("forall", vars, f)``, ``TRUE``, ``FALSE``;
``vars`` is a tuple of ``(name, type)`` pairs, names start with ``?``.
Effects: ``("add", pred, args)``, ``("del", pred, args)``, ``("when", cond, [effs])``,
``("forall", vars, [effs])``.
"""

from __future__ import annotations

from collections.abc import Sequence

TRUE = ("and", ())
FALSE = ("or", ())


def atom(pred: str, *args: str) -> tuple:
    return ("atom", pred, tuple(args))


def eq(a: str, b: str) -> tuple:
    if a == b:
        return TRUE
    if not a.startswith("?") and not b.startswith("?"):
        return FALSE  # distinct constants
    return ("=", a, b) if a < b else ("=", b, a)  # one spelling, so duplicates are seen


def neg(f: tuple) -> tuple:
    if f == TRUE:
        return FALSE
    if f == FALSE:
        return TRUE
    if f[0] == "not":
        return f[1]
    return ("not", f)


def conj(*fs: tuple) -> tuple:
    out = []
    for f in fs:
        if f == FALSE:
            return FALSE
        if f == TRUE:
            continue
        out.extend(f[1] if f[0] == "and" else [f])
    out = list(dict.fromkeys(out))  # a literal said twice is said once
    return out[0] if len(out) == 1 else ("and", tuple(out))


def disj(*fs: tuple) -> tuple:
    out = []
    for f in fs:
        if f == TRUE:
            return TRUE
        if f == FALSE:
            continue
        out.extend(f[1] if f[0] == "or" else [f])
    out = list(dict.fromkeys(out))
    return out[0] if len(out) == 1 else ("or", tuple(out))


def label(name: str, f: tuple) -> tuple:
    """``f`` marked with a name for the derived predicate :class:`Axiomatizer` makes of it
    (``("label", name, f)``, only at the top of a precondition); constants and literals stay
    as they are."""
    if f in (TRUE, FALSE) or is_literal(f):
        return f
    return ("label", name, f)


def implies(a: tuple, b: tuple) -> tuple:
    return disj(neg(a), b)


def exists(vs: Sequence[tuple[str, str]], f: tuple) -> tuple:
    if f in (TRUE, FALSE) or not vs:
        return f  # domains are never empty
    if len(vs) == 1 and f[0] in ("and", "="):
        # (exists (?u) (and (= ?u t) ...)) -> ...[?u := t]
        v = vs[0][0]
        parts = f[1] if f[0] == "and" else (f,)
        for g in parts:
            if g[0] == "=" and v in (g[1], g[2]):
                t = g[2] if g[1] == v else g[1]
                return substitute(f, {v: t})
    return ("exists", tuple(vs), f)


def forall(vs: Sequence[tuple[str, str]], f: tuple) -> tuple:
    if f in (TRUE, FALSE) or not vs:
        return f
    return ("forall", tuple(vs), f)


def substitute(f: tuple, env: dict[str, str]) -> tuple:
    """Replace free variables by terms (bound variables shadow)."""
    tag = f[0]
    if tag == "atom":
        return ("atom", f[1], tuple(env.get(a, a) for a in f[2]))
    if tag == "=":
        return eq(env.get(f[1], f[1]), env.get(f[2], f[2]))
    if tag == "not":
        return neg(substitute(f[1], env))
    if tag in ("and", "or"):
        parts = [substitute(g, env) for g in f[1]]
        return conj(*parts) if tag == "and" else disj(*parts)
    inner = {k: v for k, v in env.items() if k not in {n for n, _ in f[1]}}
    body = substitute(f[2], inner)
    return exists(f[1], body) if tag == "exists" else forall(f[1], body)


# -- printing ---------------------------------------------------------------------------------
def _vars(vs) -> str:
    return " ".join(f"{n} - {t}" for n, t in vs)


def pddl(f: tuple) -> str:
    """PDDL text of a formula."""
    tag = f[0]
    if tag == "atom":
        return f"({' '.join((f[1],) + f[2])})"
    if tag == "=":
        return f"(= {f[1]} {f[2]})"
    if tag == "not":
        return f"(not {pddl(f[1])})"
    if tag in ("and", "or"):
        if not f[1]:
            return "(and)" if tag == "and" else "(or)"
        return f"({tag} {' '.join(pddl(g) for g in f[1])})"
    if tag == "when":
        return f"(when {pddl(f[1])} {pddl(f[2])})"
    if tag == "label":
        return pddl(f[2])
    return f"({tag} ({_vars(f[1])}) {pddl(f[2])})"


def pddl_wrapped(f: tuple, indent: int, width: int = 120, close: int = 0) -> list[str]:
    """``f`` as lines of at most ``width`` characters where possible: a formula that does not
    fit on its line is split after its connective, one part per line, indented two more.
    ``close`` counts the parentheses the caller will append to the last line."""
    pad = " " * indent
    text = pddl(f)
    if len(text) + indent + close <= width or f[0] in ("atom", "=") or (f[0] == "not" and is_literal(f)):
        return [pad + text]
    tag = f[0]
    if tag == "label":
        return pddl_wrapped(f[2], indent, width, close)
    if tag in ("and", "or"):
        head, kids = f"({tag}", list(f[1])
    elif tag == "not":
        head, kids = "(not", [f[1]]
    elif tag == "when":
        head, kids = "(when", [f[1], f[2]]
    else:  # exists / forall
        head, kids = f"({tag} ({_vars(f[1])})", [f[2]]
    lines = [pad + head]
    for k, g in enumerate(kids):
        lines += pddl_wrapped(g, indent + 2, width, close + 1 if k == len(kids) - 1 else 0)
    lines[-1] += ")"
    return lines


def pddl_effect(e: tuple) -> str:
    tag = e[0]
    if tag == "add":
        return f"({' '.join((e[1],) + tuple(e[2]))})"
    if tag == "del":
        return f"(not ({' '.join((e[1],) + tuple(e[2]))}))"
    if tag == "when":
        return f"(when {pddl(e[1])} (and {' '.join(pddl_effect(x) for x in e[2])}))"
    return f"(forall ({_vars(e[1])}) (and {' '.join(pddl_effect(x) for x in e[2])}))"


def when(cond: tuple, effs: list) -> list:
    """A conditional effect, or nothing when the condition is false."""
    if cond == FALSE or not effs:
        return []
    if cond == TRUE:
        return list(effs)
    return [("when", cond, list(effs))]


def forall_eff(vs, effs: list) -> list:
    if not effs:
        return []
    if not vs:
        return list(effs)
    return [("forall", tuple(vs), list(effs))]


def flatten_effects(effs: list, vs: tuple = (), cond: tuple = TRUE) -> list[tuple]:
    """Normal form ``[(vars, condition, ("add"|"del", pred, args)), ...]``.

    Fast Downward accepts only ``(forall V (when C literal))`` nestings; quantified variables
    here are always fresh, so moving a ``forall`` out of a ``when`` is safe.
    """
    out: list[tuple] = []
    for e in effs:
        tag = e[0]
        if tag in ("add", "del"):
            out.append((vs, cond, e))
        elif tag == "when":
            c = conj(cond, e[1])
            if c != FALSE:
                out += flatten_effects(e[2], vs, c)
        else:
            out += flatten_effects(e[2], vs + tuple(e[1]), cond)
    return out


def free_vars(f: tuple) -> set[str]:
    tag = f[0]
    if tag == "atom":
        return {a for a in f[2] if a.startswith("?")}
    if tag == "=":
        return {a for a in f[1:] if a.startswith("?")}
    if tag == "not":
        return free_vars(f[1])
    if tag in ("and", "or"):
        out: set[str] = set()
        for g in f[1]:
            out |= free_vars(g)
        return out
    return free_vars(f[2]) - {n for n, _ in f[1]}


def is_literal(f: tuple) -> bool:
    return f[0] in ("atom", "=") or (f[0] == "not" and f[1][0] in ("atom", "="))


class Axiomatizer:
    """Replace every non-literal part of a condition by a new derived predicate.

    Fast Downward splits disjunctive conditions into copies of the action (a product over
    all disjunctions); with one derived atom per complex part the translator grounds each
    part once. Returns conditions that are conjunctions of literals.
    """

    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        self.defs: list[tuple[str, tuple[tuple[str, str], ...], tuple]] = []
        self._seen: dict[tuple, tuple] = {}
        self._names: set[str] = set()

    def literalize(self, f: tuple, order: list[str], name: str = "condition") -> tuple:
        """``f`` as a conjunction of literals; ``order`` fixes parameter order (free vars).

        Each complex part becomes ``<prefix>-<label>``: the part's :func:`label` (what it
        checks: ``put_on_top-start-main-apart-secondary``), else ``name``; a name used twice
        gets ``-b``, ``-c``, ... (no counters: a reader sees what each predicate means)."""
        parts = f[1] if f[0] == "and" else (f,)
        out = []
        for g in parts:
            lab = name
            if g[0] == "label":
                lab, g = g[1], g[2]
                if g[0] == "and":  # a labelled conjunction: its literals stay literals
                    out.append(self.literalize(("and", tuple(label(lab, x) for x in g[1])), order, lab))
                    continue
            if is_literal(g):
                out.append(g)
                continue
            fv = free_vars(g)
            params = tuple(v for v in order if v in fv) + tuple(sorted(fv - set(order)))
            key = (params, g)
            if key not in self._seen:
                base = f"{self.prefix}-{lab}"
                pname, k = base, 0
                while pname in self._names:
                    k += 1
                    pname = f"{base}-{chr(ord('a') + k)}" if k < 26 else f"{base}-{k}"
                self._names.add(pname)
                self.defs.append((pname, tuple((v, "obj") for v in params), g))
                self._seen[key] = ("atom", pname, params)
            out.append(self._seen[key])
        return conj(*out)
