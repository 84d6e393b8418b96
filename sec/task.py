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

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from itertools import product

from secplan.sec.engine import Binding, compiled, successor, try_args
from secplan.sec.heuristic import OntologyBound, OntologyFacts
from secplan.sec.ontology import Action, Ontology
from secplan.sec.state import Analysis, State, World, bits, structure_bits

ALL_STRUCTURES = 7  # structure bits of 1, 2 and 3: no structure precondition


@dataclass(frozen=True)
class StepInfo:
    """What the search carries with a step, to report it afterwards."""

    action: Action
    binding: Binding | list  # by role name, or as the engine's list in compiled role order

    def roles(self) -> Binding:
        """The binding by role name."""
        if isinstance(self.binding, dict):
            return self.binding
        return dict(zip(compiled(self.action).roles, self.binding))


def step_key(action: Action, args: Mapping[str, int]) -> tuple:
    """Tie-break key: (main id, action number, other argument ids in role order)."""
    return (args["main"], action.number) + tuple(args[r] for r in action.args[1:])


def _pivot_roles(action: Action) -> set[str] | None:
    """Roles such that every relation the action changes involves one of them (None: no
    finite set of single objects does)."""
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
    return cover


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
                allowed = structure_bits(a.structure_pre[role]) if role in a.structure_pre else ALL_STRUCTURES
                others.append((role, allowed, a.roles[role].kind == "arg_or_support"))
            main_mask = structure_bits(a.structure_pre["main"]) if "main" in a.structure_pre else ALL_STRUCTURES
            self._plan_actions.append((a, compiled(a), main_mask, others))
        self._cache: dict[State, Analysis] = {}
        self._goal_cache: dict[State, tuple | None] = {}
        self._target_c = compiled(target)
        self._target_argv = tuple(self.target_args[r] for r in target.args)
        self.facts = OntologyFacts.of(self.actions)
        self.bound = OntologyBound(self.facts, world, target, self.target_args, knowledge)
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
        if state in self._goal_cache:
            return self._goal_cache[state]
        out = try_args(self._target_c, self.world, state, self.analysis(state),
                       self._target_argv, self.knowledge)
        res = None if not out.ok else (self.target_key, out.changed, StepInfo(self.target, out.binding))
        if len(self._goal_cache) > 200_000:
            self._goal_cache.clear()
        self._goal_cache[state] = res
        return res

    def successors(self, state: State) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """The search's successors: the afforded intermediate steps (see :meth:`steps`)."""
        return self.steps(state)

    def steps(self, state: State) -> Iterator[tuple[tuple, int, State, StepInfo]]:
        """Every afforded intermediate action in ``state``: ``(key, changed, next, info)``."""
        an = self.analysis(state)
        world = self.world
        supports = world.supports
        n = len(state.adj)
        struct = [an.structures(i, supports) for i in range(n)]
        present = an.present
        movable = present & ~supports
        knowledge = self.knowledge
        for action, comp, main_mask, others in self._plan_actions:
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
                    out = successor(comp, world, state, an, (main, *combo), knowledge)
                    if out is None:
                        continue
                    new, changed, an2, b = out
                    if new not in self._cache:
                        self._cache[new] = an2
                    yield (main, action.number) + combo, changed, new, StepInfo(action, b)

    def heuristic(self, state: State) -> tuple[int, int]:
        """Lower bounds (actions, changed relations) still needed, the target included
        (:mod:`secplan.sec.heuristic`)."""
        g = self.goal_step(state)
        if g is not None:
            return 1, g[1]
        return self.bound(state, self.analysis(state))
