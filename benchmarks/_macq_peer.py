"""The macq peer of benchmarks/learning.py: the same play instances as macq state traces,
macq's Observer on them, scored on Table 3.3 like secplan's learner.

Export: every successful instance (named and bound by :mod:`secplan.sec.learn.templates`,
the same instances secplan learns from) becomes a one-step macq trace, ``pre --action-->
post``, whose fluents are relative to the action's roles, so that the action is lifted:
``s{k}_{role}`` (the role's object has structure k, Fig. 3.9) and ``touch_{a}_{b}`` for
every pair of bound roles that touch. Observer's precondition is the positive intersection of
the pre-states (STRIPS: a conjunction of true fluents). Scored the same way: a Table 3.3
cell "structure s of role r" is allowed when the precondition's ``s{k}_{r}`` fluents are at
most ``s{s}_{r}`` (a conjunction cannot say "1 or 2": it either demands one structure or
leaves them all open).

macq's other learners need what these traces do not have (ARMS and LOCM: action sequences
over typed objects of one planning problem; SLAF: partial observations) and are not run.
"""

from __future__ import annotations

from typing import Any


def available() -> bool:
    try:
        import macq  # noqa: F401
    except ImportError:
        return False
    return True


def _fluents(G, binding: dict[str, list[str]], args) -> set[str]:
    from secplan.sec.learn.conditions import state_of, structures
    from secplan.sec.matching import relation

    world, st, an = state_of(G)
    out = set()
    for r in args:
        for o in binding.get(r, []):
            for k in structures(world, st, an, o) or ():
                out.add(f"s{k}_{r}")
    roles = sorted(r for r, v in binding.items() if v)
    for i, a in enumerate(roles):
        for b in roles[i + 1:]:
            if any(relation(G, x, y) == "T" for x in binding[a] for y in binding[b] if x != y):
                out.add(f"touch_{a}_{b}")
    return out


def observer_model(templates) -> dict[str, set[str]]:
    """Observer's preconditions per action name (fluent names) from the named templates."""
    from macq.extract import Observer
    from macq.observation import IdentityObservation, ObservedTraceList
    from macq.trace import Action, Fluent, State, Step, Trace, TraceList

    traces = []
    for t in templates:
        if t.action is None or t.name != t.action.id:
            continue
        for inst, b in t.members:
            pre = _fluents(inst.frames[0], b, t.action.args)
            post = _fluents(inst.frames[-1], b, t.action.args)
            names = sorted(pre | post)
            fl = {n: Fluent(n, []) for n in names}
            act = Action(t.name, [])
            traces.append(Trace([Step(State({fl[n]: n in pre for n in names}), act, 1),
                                 Step(State({fl[n]: n in post for n in names}), None, 2)]))
    obs = ObservedTraceList(TraceList(traces), IdentityObservation)
    model = Observer(obs)
    out: dict[str, set[str]] = {}
    for a in model.actions:
        out[a.name] = {str(f).strip("()").split()[0] for f in a.precond}
    return out


def table_3_3(pre: dict[str, set[str]], shipped, table) -> dict[str, Any]:
    """Table 3.3 cells of Observer's model (see the module docstring)."""
    from secplan.sec.learn.compare import _word

    by_number = {a.number: a for a in shipped}
    equal = total = 0
    rows = []
    for nr, name, main, second in table:
        a = by_number.get(int(nr))
        want = [_word(x) for x in list(main) + list(second)]
        got: list[str] = []
        if a is None or a.id not in pre:
            got = ["missing"] * 6
        else:
            for role in (a.args[0], a.args[1] if len(a.args) > 1 else None):
                if role is None:
                    got += ["na"] * 3
                    continue
                demanded = {k for k in (1, 2, 3) if f"s{k}_{role}" in pre[a.id]}
                got += ["yes" if demanded <= {s} else "no" for s in (1, 2, 3)]
        ok = [g == w for g, w in zip(got, want)]
        equal += sum(ok)
        total += len(ok)
        rows.append({"nr": nr, "action": a.id if a else None, "thesis": want, "macq": got})
    return {"rows": rows, "equal": equal, "total": total}
