"""Scene affordance (thesis Sec. 3.2.5): what can be done with a chosen main object?

For every action of the ontology the three layers are evaluated in order - layer 1, the
SEC relations at the start; layer 2, the structures around main (and the other roles);
layer 3, the movement primitives the robot would run - and the verdict is ``allowed``,
``denied`` (with the failing layer and reason) or ``needs_knowledge`` (actions the SEC level
cannot decide without object knowledge, Table 3.8 "n", unless a loaded knowledge rule covers
them).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product
from typing import Any

from secplan.sec.engine import Outcome, try_action
from secplan.sec.ontology import Action, Ontology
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
    """Evaluate every action of ``ontology`` with ``main`` (and optional primary/secondary)."""
    world, state = scene.world, scene.state
    m = scene.index(main, what="main object")
    if world.is_support(m):
        raise InputError(f"main: {main!r} is a support; supports do not move and cannot be main")
    if state.absent >> m & 1:
        raise InputError(f"main: {main!r} is absent from the scene")
    p = scene.index(primary, what="primary object") if primary else None
    s = scene.index(secondary, what="secondary object") if secondary else None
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
        pools = []
        for i, role in enumerate(others):
            if s is not None and i == 0:
                pools.append([s])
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
            if o.ok and p is not None and "primary" in action.roles:
                if p not in (o.binding or {}).get("primary", ()):
                    o = Outcome(o.binding, _primary_denial(names[p], main))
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
                if others and s is None:
                    prefix = f"for every {others[0]}, e.g. "
                out.append(Verdict(action, "denied", [prefix + d.reason], d.layer))
    return out


def _primary_denial(primary: str, main: str):
    from secplan.sec.engine import Denial

    return Denial("layer1", f"primary {primary} does not touch main {main}")
