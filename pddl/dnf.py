"""Ground formulas in disjunctive normal form, for the grounded encoding.

A formula over ground atoms is a set of *terms*, each term a frozenset of literals
``(atom, positive)``; ``TRUE`` is the set holding the empty term, ``FALSE`` the empty set.
:mod:`secplan.pddl.grounded` builds every precondition and effect condition of a ground action
this way, because that is the shape Fast Downward wants without splitting or axioms: a
condition with one term is a conjunction of literals; a precondition with several terms is a
disjunction the translator splits into one operator per term. Contradictory terms are dropped
and absorbed terms removed as the formulas are built, so ``x and not x`` is ``FALSE`` and a
decision such as "is main still touching y after the template rows?" reads off the result.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

Atom = tuple[str, ...]
Lit = tuple[Atom, bool]
Term = frozenset  # of Lit
Dnf = frozenset  # of Term

TRUE: Dnf = frozenset({frozenset()})
FALSE: Dnf = frozenset()
MAX_TERMS = 4096  # a formula larger than this is refused (the encoding would be too big)


class TooBig(Exception):
    """A formula grew past :data:`MAX_TERMS` terms."""


def lit(atom: Atom, positive: bool = True) -> Dnf:
    return frozenset({frozenset({(atom, positive)})})


def const(value: bool) -> Dnf:
    return TRUE if value else FALSE


def _consistent(t: Term) -> bool:
    return not any((a, not p) in t for a, p in t)


def _absorb(terms: Iterable[Term]) -> Dnf:
    ts = set(terms)
    if len(ts) <= 1:
        return frozenset(ts)
    if all(len(t) == 1 for t in ts):
        return frozenset(ts)
    ts = sorted(ts, key=len)
    if len(ts) > MAX_TERMS:
        raise TooBig(len(ts))
    out: list[Term] = []
    for t in ts:
        if not any(o <= t for o in out):
            out.append(t)
    return frozenset(out)


def _and2_single(a: Term, b: Term) -> Dnf:
    t = a | b
    if len(t) < len(a) + len(b):
        for at, p in b:
            if (at, not p) in a:
                return FALSE
        return frozenset({t}) if _consistent(t) else FALSE
    for at, p in b:
        if (at, not p) in a:
            return FALSE
    return frozenset({t})


def and_(*fs: Dnf) -> Dnf:
    out = TRUE
    for f in fs:
        if len(f) == 1 and len(out) == 1:
            if out == TRUE:
                out = f
                continue
            if f == TRUE:
                continue
            (a,), (b,) = out, f
            out = _and2_single(a, b)
            if not out:
                return FALSE
            continue
        if not f:
            return FALSE
        if f == TRUE:
            continue
        if out == TRUE:
            out = f
            continue
        prod = [a | b for a in out for b in f]
        out = _absorb(t for t in prod if _consistent(t))
        if not out:
            return FALSE
    return out


def or_(*fs: Dnf) -> Dnf:
    terms: list[Term] = []
    for f in fs:
        if f == TRUE:
            return TRUE
        terms.extend(f)
    if len(terms) <= 1:
        return frozenset(terms)
    return _absorb(terms)


def not_(f: Dnf) -> Dnf:
    out = TRUE
    for t in f:
        out = and_(out, frozenset(frozenset({(a, not p)}) for a, p in t))
        if not out:
            return FALSE
    return out


def assume(f: Dnf, known: Mapping[Atom, bool]) -> Dnf:
    """``f`` with the atoms of ``known`` replaced by their values."""
    if f == TRUE or not f:
        return f
    out = []
    for t in f:
        keep = []
        for a, p in t:
            v = known.get(a)
            if v is None:
                keep.append((a, p))
            elif v != p:
                break
        else:
            out.append(frozenset(keep))
    return _absorb(out)


def is_conj(f: Dnf) -> bool:
    """One term: a conjunction of literals (or ``TRUE``)."""
    return len(f) == 1


def literals(f: Dnf) -> list[Lit]:
    """The literals of a one-term formula, sorted for stable output."""
    (t,) = f
    return sorted(t, key=lambda lt: (lt[0], not lt[1]))


def terms(f: Dnf) -> list[list[Lit]]:
    """Every term's sorted literals, in a stable order."""
    return sorted((sorted(t, key=lambda lt: (lt[0], not lt[1])) for t in f), key=lambda ls: (len(ls), ls))
