"""Scene affordance (thesis Sec. 3.2.5): what can be done with a chosen main object?

For every action of the ontology the three layers are evaluated in order - layer 1, the
SEC relations at the start; layer 2, the structures around main (and the other roles);
layer 3, the movement primitives the robot would run - and the verdict is ``allowed``,
``denied`` (with the failing layer and reason) or ``needs_knowledge`` (actions the SEC level
cannot decide without object knowledge, Table 3.8 "n", unless a loaded knowledge rule covers
them).

The objects are chosen the thesis's way (Table 3.2, Sec. 3.2.1; Table 3.8 picks "main,
primary, and secondary objects"): ``primary`` is the object main separates from,
``secondary`` the one it joins. Each fills the action's role of that name - an argument
(``push_apart(main, primary)``, ``push_together(main, secondary)``) or a derived role, which
must then hold it (put_on_top's primary is what main is lifted from). An action whose other
argument has another role (cut's ``tool``, pour's ``container``, fill's ``load``) takes the
secondary for it: Table 3.3's right-hand column, "the secondary object of an action". A role
name an action deprecated (``role_aliases``: push_apart's old ``secondary``) still fills the
role it became when that role's own flag is not given and the object fits only the old
reading (a secondary that already touches main cannot be one - Sec. 3.2.1 - so for push_apart
it is the old ``secondary``, now ``primary``), with a
:class:`~secplan.sec.ontology.DeprecatedRoleWarning` (a DeprecationWarning).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from itertools import product
from typing import Any

from secplan.sec.engine import Outcome, try_action
from secplan.sec.ontology import Action, DeprecatedRoleWarning, Ontology, deprecated_role_message
from secplan.sec.scene import Scene
from secplan.sec.state import Analysis, bits

from secplan.errors import InputError

_RANK = {"binding": 0, "layer1": 1, "layer2": 2, "knowledge": 3, "effect": 4}


@dataclass
class Verdict:
    """The affordance of one action for the chosen objects."""

    action: Action
    verdict: str  # allowed | denied | needs_knowledge
    reasons: list[str] = field(default_factory=list)
    layer: str | None = None
    bindings: list[dict[str, str]] = field(default_factory=list)
    primitives: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"action": self.action.id, "number": self.action.number,
                               "verdict": self.verdict, "reasons": self.reasons}
        if self.layer:
            out["layer"] = self.layer
        if self.bindings:
            out["bindings"] = self.bindings
        if self.primitives:
            out["primitives"] = self.primitives
        return out


def instantiate_primitives(action: Action, roles: dict[str, list[str]]) -> list[str]:
    """Layer 3: the action's primitives with role names replaced by object names."""
    out = []
    for p in action.primitives:
        args = [",".join(roles[a]) if a in roles else a for a in p.args]
        out.append(f"{p.name}({', '.join(args)})")
    return out


def affordance(scene: Scene, ontology: Ontology, main: str, *, primary: str | None = None,
               secondary: str | None = None, knowledge=None) -> list[Verdict]:
    """Evaluate every action of ``ontology`` with ``main`` (and optional primary/secondary,
    by the thesis's roles: see the module docstring)."""
    world, state = scene.world, scene.state
    m = scene.index(main, what="main object")
    if world.is_support(m):
        raise InputError(f"main: {main!r} is a support; supports do not move and cannot be main")
    if state.absent >> m & 1:
        raise InputError(f"main: {main!r} is absent from the scene")
    p = scene.index(primary, what="primary object") if primary else None
    s = scene.index(secondary, what="secondary object") if secondary else None
    for role, i in (("primary", p), ("secondary", s)):
        if i == m:
            raise InputError(f"{role}: {main!r} is also main; one object cannot take two roles "
                             "of an action")
    if p is not None and p == s:
        raise InputError(f"secondary: {secondary!r} is also primary; one object cannot take two "
                         "roles of an action")
    an = Analysis(state, world.supports)
    names = scene.names
    out = []
    for action in ontology:
        if action.needs_knowledge and (knowledge is None or not knowledge.covers(action.id)):
            out.append(Verdict(action, "needs_knowledge", [
                f"{action.id} depends on object properties the SEC level does not hold "
                "(thesis Table 3.8 'n'); enable --knowledge with a rule for it"], "knowledge"))
            continue
        others = list(action.args[1:])
        given = _given_roles(action, p, s, state.adj[m])
        pools = []
        for role in others:
            if role in given:
                pools.append([given[role]])
            else:
                support_ok = action.roles[role].kind == "arg_or_support"
                pools.append([j for j in bits(an.present) if j != m
                              and (support_ok or not world.is_support(j))])
        good: list[tuple[dict[str, int], Outcome]] = []
        first_bad: Outcome | None = None  # the most informative denial
        for combo in product(*pools) if pools else [()]:
            if m in combo or len(set(combo)) != len(combo):
                continue
            args = {"main": m, **dict(zip(others, combo))}
            o = try_action(action, world, state, an, args, knowledge)
            for role, x in given.items():
                if o.ok and role not in action.args and x not in (o.binding or {}).get(role, ()):
                    bound = [names[i] for i in (o.binding or {}).get(role, ())]
                    o = Outcome(o.binding, _role_denial(action, role, names[x], main, bound))
            if o.ok:
                good.append((args, o))
            elif first_bad is None or _RANK[o.denial.layer] > _RANK[first_bad.denial.layer]:
                first_bad = o  # report the candidate that got furthest through the layers
        if good:
            bindings = [{r: names[i] for r, i in args.items()} for args, _ in good]
            first = good[0][1]
            after = world.all_names(first.state) if first.state is not None else names
            roles = {r: [after[i] for i in objs] for r, objs in first.binding.items()}
            out.append(Verdict(action, "allowed", [], None, bindings,
                               instantiate_primitives(action, roles)))
        else:
            if first_bad is None:
                reason = "no object can fill " + ", ".join(others)
                out.append(Verdict(action, "denied", [reason], "binding"))
            else:
                d = first_bad.denial
                prefix = ""
                if others and not set(others) <= set(given):
                    prefix = f"for every {others[0]}, e.g. "
                out.append(Verdict(action, "denied", [prefix + d.reason], d.layer))
    return out


def _given_roles(action: Action, primary: int | None, secondary: int | None,
                 touching_main: int) -> dict[str, int]:
    """The roles of ``action`` the chosen primary and secondary objects fill (module
    docstring): roles of those names; else a deprecated name's current role, when the object
    fits only the old reading; else, for the secondary, the second argument when its role is
    neither primary nor secondary. ``touching_main``: bitmask of what main touches."""
    given: dict[str, int] = {}
    chosen = {"primary": primary, "secondary": secondary}
    for name, x in chosen.items():
        if x is not None and name in action.roles:
            given[name] = x
    for name, x in chosen.items():
        new = action.role_aliases.get(name)
        if x is None or name in action.roles or new is None or new in given \
                or chosen.get(new) is not None:
            continue
        if name == "secondary" and not touching_main >> x & 1:
            continue  # a secondary the thesis's way (main joins it): this action has none
        warnings.warn(deprecated_role_message(action.id, name, new, f"--{name}"),
                      DeprecatedRoleWarning, stacklevel=3)
        given[new] = x
    if secondary is not None and len(action.args) > 1 and \
            action.args[1] not in ("primary", "secondary") and action.args[1] not in given:
        given[action.args[1]] = secondary
    return given


def _role_denial(action: Action, role: str, obj: str, main: str, bound: list[str]):
    """Denial for a chosen object that a derived role does not hold (layer 1: the role is
    read off main's relations at the start)."""
    from secplan.sec.engine import Denial

    what = "what main " + main + (" separates from" if role == "primary" else " joins")
    return Denial("layer1", f"{role} {obj} is not {what} in {action.id} (its {role}: "
                            f"{', '.join(bound) or 'nothing'})")
