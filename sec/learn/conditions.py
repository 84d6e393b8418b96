"""Preconditions and effects of a learned template, in the ontology's own vocabulary.

**Preconditions** (sound learning in the style of SAM, Juba & Stern: keep only what held
before *every* successful instance):

* layer 1 - each row's first keyframe (:mod:`secplan.sec.learn.templates`): the relation
  that held before every instance, ``*`` where instances saw different ones;
* structures (thesis Fig. 3.9, Table 3.3) - for each argument role, the structures its
  object had before some successful instance (a support has none): a structure never seen
  is not allowed, and a role only ever seen holding a support allows none (it must be a
  support);
* ``same_support`` - every pair of roles whose objects rested on a common object before
  every instance.

Why this is sound: the generating ontology allowed every successful instance, so each of
its conditions held before each of them. A row symbol it demands held in all of them and
is kept; a structure seen was allowed by it; a ``same_support`` pair it demands held in
all of them and is kept. So the learned precondition is never weaker than the truth on the
states seen (tests/learn/test_soundness.py checks it with hypothesis).

**Negative evidence.** A failed attempt of the same program, read in its first keyframe with
the learned roles, should be refused by the learned precondition; one that passes is
*unexplained* (the failure lies outside the vocabulary, or play has not yet seen enough)
and is counted. A structure that a failed attempt's object had, where everything else of
the learned precondition held, is marked *seen failing* (a "no" backed by evidence rather
than by absence).

**Effects**: each row's last keyframe (observed), the structures main had after some
instance (Table 3.4, ``structure_post``), and whether an object relation changed
(``changes_structure``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

from secplan.sec.learn.templates import Template
from secplan.sec.learn.traces import Instance, state_of
from secplan.sec.ontology import HAND
from secplan.sec.state import structures_of_bits


@dataclass
class Conditions:
    """What was learned about one template's pre- and postconditions."""

    structure_pre: dict[str, set[int]] = field(default_factory=dict)
    structure_post: set[int] = field(default_factory=set)
    same_support: list[tuple[str, str]] = field(default_factory=list)
    changes_structure: bool = False
    seen_failing: dict[str, set[int]] = field(default_factory=dict)
    failures: int = 0
    unexplained: int = 0


def structures(world, st, an, obj: str) -> set[int] | None:
    """Structures of ``obj`` in a state; None for a support or an absent object."""
    if obj not in world.names:
        return None
    i = world.index(obj)
    if world.is_support(i) or st.absent >> i & 1:
        return None
    return set(structures_of_bits(an.structures(i, world.supports)))


def _common_support(world, an, xs: Sequence[str], ys: Sequence[str]) -> bool:
    try:
        return all(an.rests_on(world.index(x)) & an.rests_on(world.index(y))
                   for x in xs for y in ys)
    except (KeyError, ValueError):
        return False


def learn_conditions(t: Template) -> Conditions:
    """Pre- and postconditions of template ``t`` from its successful instances."""
    c = Conditions()
    args = list(t.action.args) if t.action is not None else ["main"]
    pair_roles = [r for r in (t.action.roles if t.action is not None else args)
                  if t.action is None or t.action.roles[r].kind not in ("new", "contents")]
    ss: set[tuple[str, str]] | None = None
    for r in args:  # a role never seen as a movable object allows no structure (a support)
        c.structure_pre[r] = set()
    for inst, b in t.members:
        world, st, an = state_of(inst.frames[0])
        for r in args:
            objs = b.get(r) or []
            for o in objs:
                s = structures(world, st, an, o)
                if s is not None:
                    c.structure_pre.setdefault(r, set()).update(s)
        # as the engine reads it: every object of r and every object of s rest on a common
        # object; a role without objects holds vacuously (so it is kept, never dropped)
        here = {(r, s) for r, s in itertools.combinations(pair_roles, 2)
                if _common_support(world, an, b.get(r) or [], b.get(s) or [])}
        ss = here if ss is None else ss & here
        w2, s2, an2 = state_of(inst.frames[-1])
        for o in b.get("main", []):
            post = structures(w2, s2, an2, o)
            if post:
                c.structure_post.update(post)
    c.same_support = sorted(ss or ())
    c.changes_structure = any(sym[0] != sym[-1] or len(set(sym)) > 1
                              for (a, b_), sym in t.rows.items() if HAND not in (a, b_))
    return c


def check_failures(t: Template, c: Conditions, failed: Sequence[Instance], learned_action) -> None:
    """Count the failed attempts of ``t``'s program that the learned precondition allows
    (``unexplained``) and mark structures seen failing (module docstring)."""
    from secplan.sec.engine import try_action

    for inst in failed:
        if inst.program != t.program or learned_action is None:
            continue
        c.failures += 1
        world, st, an = state_of(inst.frames[0])
        try:
            args = {r: world.index(o) for r, o in inst.args.items()}
        except (KeyError, ValueError):
            continue
        out = try_action(learned_action, world, st, an, args, simulate=False, explain=True)
        if out.ok:
            c.unexplained += 1
            continue
        if out.denial.layer == "layer2":
            for r in learned_action.args:
                s = structures(world, st, an, inst.args.get(r, ""))
                if s and not s <= c.structure_pre.get(r, set()):
                    c.seen_failing.setdefault(r, set()).update(s - c.structure_pre.get(r, set()))
