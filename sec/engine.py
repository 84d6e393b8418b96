"""The SEC simulator: bind an action's roles in a state, check its layers, apply its effect.

This is the one place that gives the ontology's data meaning (thesis Secs. 3.2.5-3.2.6);
affordance, the planner, the PDDL cross-check and lint all call it.

* **Binding.** Roles in ``args`` come from the goal or the planner; derived roles are read off
  the state: ``rests_on: R`` (what R rests on), ``ground: R`` (the support under R's tower),
  ``contents: R`` (objects hidden inside R), ``new: R`` (a new piece of R), and last
  ``touching: R`` (everything touching R that no other role holds).
* **Layer 1** - every template row's first keyframe holds: ``T`` touching, ``N`` both present
  and not touching, ``A`` the row's first role is absent, ``*`` anything.
* **Layer 2** - every role listed in ``structure_pre`` has only allowed structures (Fig. 3.9,
  Table 3.3). Supports are surfaces and have no structure; they pass.
* **Knowledge** - optional rules (:mod:`secplan.sec.knowledge`).
* **Effect** - every row's last keyframe is written into the state (``A`` hides the row's
  first role inside its second; leaving ``A`` makes it appear). The outcome must keep every
  object on a support and give main a structure Table 3.4 allows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from secplan.sec.ontology import HAND, Action
from secplan.sec.state import Analysis, State, World, bits, structure_bits, structures_of_bits

ROLE_ORDER = ("rests_on", "ground", "contents", "new", "touching")


@dataclass(frozen=True)
class Denial:
    """Why an action is not applicable: the layer that failed and a sentence."""

    layer: str  # "binding", "layer1", "layer2", "knowledge", "effect"
    reason: str

    def __str__(self) -> str:
        return f"{self.layer}: {self.reason}"


Binding = dict  # role -> tuple of object indices


def bind(action: Action, world: World, state: State, an: Analysis,
         args: Mapping[str, int]) -> Binding | Denial:
    """Bind every role of ``action``; ``args`` gives the goal's objects by role name."""
    b: dict[str, tuple[int, ...]] = {}
    for role in action.args:
        if role not in args:
            return Denial("binding", f"no object given for role {role}")
        b[role] = (args[role],)
    for kind in ROLE_ORDER:
        for role, spec in action.roles.items():
            if spec.kind != kind:
                continue
            base = b.get(spec.of or "", ())
            if kind == "rests_on":
                m = 0
                for x in base:
                    m |= an.rests_on(x)
                if not m:
                    return Denial("binding", f"{role}: {_names(world, state, base)} rests on nothing")
                b[role] = tuple(bits(m))
            elif kind == "ground":
                g = sorted({an.ground(x) for x in base})
                if not g or g[0] < 0:
                    return Denial("binding", f"{role}: no support under {_names(world, state, base)}")
                b[role] = tuple(g)
            elif kind == "contents":
                hidden = [h for h, holder in state.inside if holder in base]
                if not hidden:
                    return Denial("binding", f"{role}: nothing is inside {_names(world, state, base)}")
                b[role] = tuple(sorted(hidden))
            elif kind == "new":
                start = len(state.adj) + sum(1 for r in b if action.roles[r].kind == "new")
                b[role] = (start,)
            elif kind == "touching":
                taken = 0
                for r, objs in b.items():
                    for x in objs:
                        taken |= 1 << x
                m = 0
                for x in base:
                    m |= state.adj[x]
                b[role] = tuple(bits(m & ~taken))
    return b


def _names(world: World, state: State, objs: Sequence[int]) -> str:
    return ", ".join(world.name(state, i) for i in objs) or "nothing"


def _present(state: State, i: int) -> bool:
    return i < len(state.adj) and not (state.absent >> i & 1)


def check_layer1(action: Action, world: World, state: State, b: Binding) -> Denial | None:
    """The first keyframe of every non-hand row must hold in ``state``."""
    for row in action.rows:
        if row.involves_hand or row.first == "*":
            continue
        for x in b.get(row.a, ()):
            for y in b.get(row.b, ()):
                if x == y:
                    continue
                px, py = _present(state, x), _present(state, y)
                touching = px and py and bool(state.adj[x] >> y & 1)
                want = row.first
                ok = (
                    (want == "T" and touching)
                    or (want == "N" and px and py and not touching)
                    or (want == "A" and not px)
                )
                if not ok:
                    have = "A" if not (px and py) else ("T" if touching else "N")
                    return Denial(
                        "layer1",
                        f"{row.a}-{row.b} must be {want} at the start but "
                        f"{world.name(state, x)}-{world.name(state, y)} is {have}",
                    )
    return None


def check_layer2(action: Action, world: World, state: State, an: Analysis,
                 b: Binding) -> Denial | None:
    """Every role with a structure precondition has only allowed structures."""
    for role, allowed in action.structure_pre.items():
        mask = structure_bits(allowed)
        for x in b.get(role, ()):
            if world.is_support(x) or not _present(state, x):
                continue
            have = an.structures(x, world.supports)
            if have & ~mask:
                bad = structures_of_bits(have & ~mask)
                return Denial(
                    "layer2",
                    f"{role} {world.name(state, x)} is in structure "
                    f"{', '.join(map(str, bad))} ({_structure_words(bad)}), which "
                    f"{action.id} does not allow (allowed: {', '.join(map(str, sorted(allowed))) or 'none'})",
                )
    return None


def _structure_words(structs: Sequence[int]) -> str:
    words = {1: "alone on its support", 2: "something beside it", 3: "something on top of it"}
    return "; ".join(words[s] for s in structs)


def apply(action: Action, world: World, state: State, b: Binding) -> tuple[State, int]:
    """Write the template's last keyframe into ``state``; return (new state, changed pairs).

    Changed pairs count touching relations that flipped (T <-> not T), the planner's second
    ranking criterion (thesis: "the total number of changing touching relations").
    """
    adj = list(state.adj)
    absent = state.absent
    inside = dict(state.inside)
    origin = list(state.origin)
    # grow the state for new pieces
    new_roles = [r for r, s in action.roles.items() if s.kind == "new"]
    for r in new_roles:
        (idx,) = b[r]
        while len(adj) <= idx:
            adj.append(0)
            absent |= 1 << (len(adj) - 1)
            origin.append(b[action.roles[r].of][0])
    before = list(adj) + [0] * 0
    for row in action.rows:
        if row.involves_hand:
            continue
        last = row.last
        for x in b.get(row.a, ()):
            for y in b.get(row.b, ()):
                if x == y:
                    continue
                if last == "A":
                    # x disappears inside/under y
                    for j in bits(adj[x]):
                        adj[j] &= ~(1 << x)
                    adj[x] = 0
                    absent |= 1 << x
                    inside[x] = y
                    continue
                if absent >> x & 1:
                    absent &= ~(1 << x)
                    inside.pop(x, None)
                if last == "T":
                    adj[x] |= 1 << y
                    adj[y] |= 1 << x
                else:  # N
                    adj[x] &= ~(1 << y)
                    adj[y] &= ~(1 << x)
    changed = 0
    for i in range(len(adj)):
        old = before[i] if i < len(before) else 0
        changed += bin(old ^ adj[i]).count("1")
    new = State(tuple(adj), absent, tuple(sorted(inside.items())), tuple(origin))
    return new, changed // 2


def check_effect(action: Action, world: World, new: State, b: Binding) -> tuple[Denial | None, Analysis]:
    """The outcome must keep everything supported and give main an allowed structure."""
    an = Analysis(new, world.supports)
    if not an.grounded():
        floating = [world.name(new, i) for i in bits(an.present) if an.level[i] < 0]
        return Denial("effect", f"{', '.join(floating)} would rest on nothing"), an
    mask = structure_bits(action.structure_post)
    for x in b.get("main", ()):
        if not _present(new, x):
            continue
        have = an.structures(x, world.supports)
        if have & ~mask:
            bad = structures_of_bits(have & ~mask)
            return Denial(
                "effect",
                f"main {world.name(new, x)} would end in structure {', '.join(map(str, bad))}, "
                f"which Table 3.4 does not allow for {action.id}",
            ), an
    return None, an


@dataclass
class Outcome:
    """Result of :func:`try_action`."""

    binding: Binding | None
    denial: Denial | None
    state: State | None = None
    changed: int = 0
    analysis: Analysis | None = None

    @property
    def ok(self) -> bool:
        return self.denial is None


def try_action(action: Action, world: World, state: State, an: Analysis,
               args: Mapping[str, int], knowledge=None, *, simulate: bool = True) -> Outcome:
    """All layers in order; on success (and ``simulate``) also the successor state."""
    b = bind(action, world, state, an, args)
    if isinstance(b, Denial):
        return Outcome(None, b)
    for arg in action.args:
        (x,) = b[arg]
        if not _present(state, x):
            return Outcome(b, Denial("binding", f"{arg} {world.name(state, x)} is absent"))
        if world.is_support(x) and action.roles[arg].kind != "arg_or_support":
            return Outcome(b, Denial("binding", f"{arg} {world.name(state, x)} is a support and cannot be moved"))
    d = check_layer1(action, world, state, b) or check_layer2(action, world, state, an, b)
    if d is None and knowledge is not None:
        d = knowledge.check(action, world, state, an, b)
    if d is not None:
        return Outcome(b, d)
    if not simulate:
        return Outcome(b, None)
    new, changed = apply(action, world, state, b)
    d, an2 = check_effect(action, world, new, b)
    return Outcome(b, d, new, changed, an2)


def hand_rows(action: Action) -> list:
    """Template rows that involve the hand (used for recognition, not for the scene)."""
    return [r for r in action.rows if HAND in (r.a, r.b)]
