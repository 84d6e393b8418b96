"""The planning task built from ontology, scene and goal (thesis Sec. 3.2.6, Fig. 3.12).

It answers the search's questions (:mod:`secplan.sec.search`): is the target action
afforded in this state, which afforded structure-changing actions lead where, and how many
actions are still needed at least. All semantics come from :mod:`secplan.sec.engine`.

The heuristic (docs/planner.md) counts goal requirements that need distinct actions:

* a layer-1 relation of the target between two argument objects that is wrong now needs an
  action that changes a relation of one of them;
* an object on top of an argument role that must not be in structure 3 needs an action that
  moves that object (the argument itself cannot move while something is on it when no
  intermediate action allows structure 3 for a role whose relations it changes);
* an object beside a role that must not be in structure 2 needs an action moving either;
* a knowledge rule ``rests_on_kind`` needs an action moving the object or one of that kind.

Requirements with disjoint object sets need different actions unless one action changes the
relations of several present objects; the bound divides by that number ``p`` (computed from the
ontology: 2 for put_over, which moves main and hides secondary). With ``--search bfs`` the
heuristic is off, which is plain breadth-first order with exact tie-breaking.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product
from typing import Any, Iterator, Mapping

from secplan.sec.engine import Binding, try_action
from secplan.sec.ontology import Action, Ontology
from secplan.sec.state import S2, S3, Analysis, State, World, bits, structure_bits

ALL_STRUCTURES = S1_S2_S3 = 7


@dataclass(frozen=True)
class StepInfo:
    """What the search carries with a step, to report it afterwards."""

    action: Action
    binding: Binding


def step_key(action: Action, args: Mapping[str, int]) -> tuple:
    """Tie-break key: (main id, action number, other argument ids in role order)."""
    return (args["main"], action.number) + tuple(args[r] for r in action.args[1:])


def _pivot_count(action: Action) -> int | None:
    """How many present objects can have a relation changed by one application, or None."""
    changing = [r for r in action.rows
                if not r.involves_hand and r.first != r.last and r.first != "A"]
    hidden = {r.a for r in changing if r.last == "A"}
    single = {role for role, b in action.roles.items() if b.is_arg or b.kind in ("ground", "new")}
    cover = set(hidden)
    for row in changing:
        if row.a in cover or row.b in cover:
            continue
        pick = row.a if row.a in single else (row.b if row.b in single else None)
        if pick is None:
            return None  # only set-valued roles cover this row: no finite bound
        cover.add(pick)
    if not cover <= single:
        return None
    return len(cover)


class PlanningTask:
    """Search task: states are :class:`State`; steps are afforded intermediate actions."""

    def __init__(self, ontology: Ontology, world: World, initial: State, target: Action,
                 target_args: Mapping[str, int], knowledge=None) -> None:
        self.ontology = ontology
        self.world = world
        self.initial = initial
        self.target = target
        self.target_args = dict(target_args)
        self.knowledge = knowledge
        self.actions = [a for a in ontology.intermediate()]
        self._plan_actions = []
        for a in self.actions:
            others = []
            for role in a.args[1:]:
                allowed = structure_bits(a.structure_pre[role]) if role in a.structure_pre else 7
                others.append((role, allowed, a.roles[role].kind == "arg_or_support"))
            main_mask = structure_bits(a.structure_pre["main"]) if "main" in a.structure_pre else 7
            self._plan_actions.append((a, main_mask, others))
        self._cache: dict[State, Analysis] = {}
        counts = [_pivot_count(a) for a in self.actions]
        self.pivots = None if any(c is None for c in counts) else max([1, *counts])
        # can an argument with something on top still be moved by some intermediate action?
        self.stacked_can_move = any(
            3 in a.structure_pre.get(role, {1, 2, 3})
            for a in self.actions for role in a.args
        )
        self.target_key = step_key(target, self.target_args)

    # -- helpers -----------------------------------------------------------------------------
    def analysis(self, state: State) -> Analysis:
        an = self._cache.get(state)
        if an is None:
            if len(self._cache) > 200_000:
                self._cache.clear()
            an = Analysis(state, self.world.supports)
            self._cache[state] = an
        return an

    # -- the search's questions --------------------------------------------------------------
    def goal_step(self, state: State) -> tuple[tuple, int, StepInfo] | None:
        out = try_action(self.target, self.world, state, self.analysis(state), self.target_args,
                         self.knowledge)
        if not out.ok:
            return None
        return self.target_key, out.changed, StepInfo(self.target, out.binding)

    def successors(self, state: State) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        an = self.analysis(state)
        world = self.world
        supports = world.supports
        n = len(state.adj)
        struct = [an.structures(i, supports) for i in range(n)]
        present = an.present
        movable = present & ~supports
        for action, main_mask, others in self._plan_actions:
            mains = [i for i in bits(movable) if not struct[i] & ~main_mask]
            if not mains:
                continue
            pools = []
            for _role, allowed, support_ok in others:
                pool = [i for i in bits(present if support_ok else movable)
                        if world.is_support(i) or not struct[i] & ~allowed]
                pools.append(pool)
            for main in mains:
                for combo in product(*pools) if pools else [()]:
                    if main in combo or len(set(combo)) != len(combo):
                        continue
                    args = {"main": main}
                    for (role, _a, _s), obj in zip(others, combo):
                        args[role] = obj
                    out = try_action(action, world, state, an, args, self.knowledge)
                    if not out.ok:
                        continue
                    self._cache.setdefault(out.state, out.analysis)
                    yield step_key(action, args), out.changed, out.state, StepInfo(action, out.binding)

    def heuristic(self, state: State) -> int:
        """Lower bound on the remaining actions, the target included (see module docstring)."""
        an = self.analysis(state)
        if self.goal_step(state) is not None:
            return 1
        if self.pivots is None:
            return 2
        world = self.world
        target = self.target
        args = self.target_args
        if any(state.absent >> x & 1 for x in args.values()):
            return 2
        reqs: list[int] = []
        for row in target.rows:
            if row.involves_hand or row.first == "*" or row.first == "A":
                continue
            if row.a in args and row.b in args:
                x, y = args[row.a], args[row.b]
                touching = bool(state.adj[x] >> y & 1)
                if touching != (row.first == "T"):
                    reqs.append((1 << x) | (1 << y))
        for role, allowed in target.structure_pre.items():
            x = args.get(role)
            if x is None or world.is_support(x):
                continue
            mask = structure_bits(allowed)
            if not mask & S3:
                for o in bits(an.on_top(x)):
                    reqs.append(1 << o if not self.stacked_can_move else (1 << o) | (1 << x))
            if not mask & S2:
                for o in bits(an.beside(x) & ~world.supports):
                    reqs.append((1 << o) | (1 << x))
        if self.knowledge is not None:
            for rule in self.knowledge.by_action.get(target.id, ()):
                x = args.get(rule.role)
                if x is None or rule.condition != "rests_on_kind":
                    continue
                if not rule.holds(world, state, an, x):
                    m = 1 << x
                    for i in bits(an.present):
                        if world.kind(state, i) in rule.kinds:
                            m |= 1 << i
                    reqs.append(m)
        reqs.sort(key=lambda m: bin(m).count("1"))
        used = 0
        k = 0
        for m in reqs:
            if not m & used:
                used |= m
                k += 1
        return 1 + max(1, -(-k // self.pivots))


def task_payload_args(info: StepInfo) -> dict[str, Any]:
    return {r: info.binding[r][0] for r in info.action.args}
