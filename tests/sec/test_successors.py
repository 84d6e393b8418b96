"""``PlanningTask.steps`` against a slow reference built only from the public engine API.

The reference tries every argument combination with :func:`secplan.sec.engine.try_args`, in
the order ``steps`` promises (intermediate actions by number, main by index, then the other
arguments by index in role order), and keeps those that pass every layer. Whatever fast path
``steps`` takes (docs/engine-speed.md), the list of (key, changed, next state) must be the same,
on random scenes, on scenes with hidden contents, with knowledge rules, on states reached by a
few random steps, and with an ontology where every structure-changing action is intermediate
(which breaks the "every changed relation involves main" property the fast path relies on).
"""

from __future__ import annotations

import dataclasses
import random
from itertools import product

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sec_strategies import scenes  # type: ignore[import-not-found]
from secplan.sec.engine import compiled, try_args
from secplan.sec.knowledge import Knowledge, Rule, load_knowledge
from secplan.sec.ontology import Ontology, load_ontology
from secplan.sec.scene import scene_from_dict
from secplan.sec.state import Analysis, State
from secplan.sec.goal import Goal
from secplan.sec.task import PlanningTask

ONTO = load_ontology()
KNOWLEDGE = load_knowledge(ontology=ONTO)
# every structure-changing action intermediate: hides, loads, creates pieces, take_down
ALL = Ontology([dataclasses.replace(a, intermediate=a.changes_structure) for a in ONTO])
# rules on intermediate actions, to exercise the knowledge layer inside steps()
EXTRA = Knowledge([
    *KNOWLEDGE.rules,
    Rule("top_on_bowl", ("put_on_top", "push_on_top"), "secondary", "kind", ("table", "bowl", "o1"),
         "only onto the table, a bowl or o1"),
    Rule("apart_on_o2", ("push_apart",), "main", "rests_on_kind", ("table", "o2"), "test rule"),
])


def reference(task: PlanningTask, state: State) -> list[tuple[tuple, int, State]]:
    """Every afforded intermediate step by brute force over all argument combinations."""
    world = task.world
    an = Analysis(state, world.supports)
    n = len(state.adj)
    out = []
    for action in task.actions:
        c = compiled(action)
        for main in range(n):
            for combo in product(range(n), repeat=len(action.args) - 1):
                if main in combo or len(set(combo)) != len(combo):
                    continue
                o = try_args(c, world, state, an, (main, *combo), task.knowledge)
                if o.ok:
                    out.append(((main, action.number) + combo, o.changed, o.state))
    return out


def fast(task: PlanningTask, state: State) -> list[tuple[tuple, int, State]]:
    return [(key, changed, nxt) for key, changed, nxt, _info in task.steps(state)]


@st.composite
def scene_data(draw):
    """A random scene, sometimes with hidden contents (a bottle holding sauce)."""
    data = draw(scenes(min_objects=2, max_objects=7))
    if draw(st.booleans()):
        k = len(data["objects"]) - 1
        holder = f"o{draw(st.integers(1, k))}"
        hidden = [f"h{j}" for j in range(draw(st.integers(1, 2)))]
        data["objects"] = data["objects"] + hidden
        data["contains"] = {holder: hidden if len(hidden) > 1 else hidden[0]}
    return data


def check(data: dict, ontology: Ontology, knowledge, walk_seed: int, walk: int) -> None:
    scene = scene_from_dict(data)
    target = ontology.get("put_on_top")
    names = scene.world.names
    task = PlanningTask(ontology, scene.world, scene.state,
                        Goal(target, {"main": names[1], "secondary": names[0]}), knowledge)
    rng = random.Random(walk_seed)
    state = scene.state
    assert len(names) >= 2
    for _ in range(walk + 1):
        want = reference(task, state)
        got = fast(task, state)
        assert got == want
        # the per-step binding still names the roles the engine bound
        for (_key, _c, nxt, info), (_k2, _c2, ref) in zip(task.steps(state), want):
            assert nxt == ref and set(info.roles()) == set(info.action.roles)
            # the cached analysis of a successor (possibly derived from the parent's) is exact
            got_an, want_an = task.analysis(nxt), Analysis(nxt, scene.world.supports)
            assert (got_an.level, got_an.layers, got_an.present) == \
                (want_an.level, want_an.layers, want_an.present)
        if not want:
            break
        state = rng.choice(want)[2]


settings_ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings_
@given(scene_data(), st.integers(0, 2**32), st.integers(0, 4))
def test_steps_match_the_reference(data, seed, walk):
    check(data, ONTO, None, seed, walk)


@settings_
@given(scene_data(), st.integers(0, 2**32), st.integers(0, 3))
def test_steps_match_the_reference_with_knowledge(data, seed, walk):
    check(data, ONTO, EXTRA, seed, walk)


@settings_
@given(scene_data(), st.integers(0, 2**32), st.integers(0, 3))
def test_steps_match_the_reference_when_every_action_is_intermediate(data, seed, walk):
    check(data, ALL, KNOWLEDGE, seed, walk)


def test_steps_on_the_examples(example):
    for name in ("board_onto_plate", "pour_into_bowl", "cut_cucumber", "push_apple_to_pedestal"):
        s = example(name)
        for onto in (ONTO, ALL):
            task = PlanningTask(onto, s.world, s.state,
                                Goal(onto.get("put_on_top"), {"main": s.world.names[1],
                                                              "secondary": s.world.names[0]}),
                                KNOWLEDGE)
            assert fast(task, s.state) == reference(task, s.state)
