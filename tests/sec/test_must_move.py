"""The must-move bound for relational goals (sec/must_move.py) is admissible and exact enough.

Property tests on random Blocksworld-like and kitchen scenes with random relational goals:
A* returns a plan as short as breadth-first search's; the bound never exceeds the length of
the rest of an optimal plan at any state on it. The sabotage tests add one action to the bound
and check that the same properties then fail, so the properties can catch a bound that
overestimates.
"""

from __future__ import annotations

import random

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sec_strategies import relation_literals
from secplan.sec import task as task_module
from secplan.sec.goal import resolve_goal
from secplan.sec.must_move import deadlock_breakers
from secplan.sec.ontology import load_ontology
from secplan.sec.planner import plan
from secplan.sec.scene import scene_from_dict
from secplan.sec.task import PlanningTask

ONTO = load_ontology()
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def deadlocks(edges, must: int, twice: int, n: int, effort: int | None = None) -> int:
    """The count of :func:`deadlock_breakers` (the bound's deadlock part)."""
    return deadlock_breakers(edges, must, twice, n, effort=effort)[0]


def _towers(rng_or_draw, names: list[str]) -> dict[str, str]:
    """object -> what it rests on, for a random arrangement of ``names`` in towers."""
    out: dict[str, str] = {}
    placed: list[str] = []
    for x in names:
        tops = [p for p in placed if p not in out.values()]
        choices = ["table"] + tops
        out[x] = rng_or_draw(choices)
        placed.append(x)
    return out


@st.composite
def blocks_problems(draw, max_blocks: int = 6):
    """Blocks in towers on a table, a goal of ``on`` literals from a second arrangement (some
    dropped, some negated), sometimes a side contact."""
    n = draw(st.integers(2, max_blocks))
    names = [f"b{i}" for i in range(n)]
    order = draw(st.permutations(names))
    start = _towers(lambda c: draw(st.sampled_from(c)), list(order))
    goal_order = draw(st.permutations(names))
    target = _towers(lambda c: draw(st.sampled_from(c)), list(goal_order))
    lits = []
    for x, y in target.items():
        if draw(st.integers(0, 4)) == 0:
            continue
        lits.append(f"on({x}, {y})")
    if draw(st.booleans()):
        x = draw(st.sampled_from(names))
        lits.append(f"not on({x}, {start[x]})")
    if not lits:
        lits.append(f"on({names[0]}, table)")
    relations = [f"{x} on {y}" for x, y in start.items()]
    on_table = [x for x, y in start.items() if y == "table"]
    if len(on_table) >= 2 and draw(st.booleans()):
        relations.append(f"{on_table[0]} touches {on_table[1]}")
    data = {"objects": ["table", *names], "supports": ["table"], "relations": relations}
    return data, ", ".join(lits)


@st.composite
def kitchen_problems(draw):
    """A few objects in towers with relational goals of every kind the planner knows."""
    data, _ = draw(blocks_problems(5))
    return data, relation_literals(draw, data["objects"], 1, 3)


def _bound_along(data, goal, depth=7):
    """(h, rest of the BFS plan) at every state of the optimal plan, or None when unsolved."""
    s = scene_from_dict(data)
    b = plan(s, goal, ONTO, search="bfs", rank="length", max_depth=depth, timeout=30)
    if not b.solved:
        return None
    task = PlanningTask(ONTO, s.world, s.state, resolve_goal(s, goal, ONTO))
    out = []
    for k, step in enumerate(b.plan):
        state = task._enter(0, step.before)
        h = task.heuristic(state)
        out.append((h, len(b.plan) - k))
    return out


def _astar_as_short_as_bfs(data, goal, depth=7) -> bool | None:
    s = scene_from_dict(data)
    b = plan(s, goal, ONTO, search="bfs", rank="length", max_depth=depth, timeout=30)
    if not b.solved:
        return None
    a = plan(s, goal, ONTO, rank="length", max_depth=depth, timeout=30)
    return a.solved and a.optimal and len(a.plan) == len(b.plan)


@SETTINGS
@given(blocks_problems())
def test_astar_is_as_short_as_bfs_on_blocks(case):
    data, goal = case
    assert _astar_as_short_as_bfs(data, goal) in (True, None), goal


@SETTINGS
@given(kitchen_problems())
def test_astar_is_as_short_as_bfs_on_mixed_relations(case):
    data, goal = case
    assert _astar_as_short_as_bfs(data, goal, depth=6) in (True, None), goal


@SETTINGS
@given(st.one_of(blocks_problems(), kitchen_problems()))
def test_the_bound_never_exceeds_the_rest_of_an_optimal_plan(case):
    data, goal = case
    for h, rest in _bound_along(data, goal, depth=6) or []:
        assert h is not None and h[0] <= rest, (goal, h, rest)


def _fixed_cases(k: int = 40, seed: int = 7) -> list[tuple[dict, str]]:
    """Deterministic Blocksworld problems for the sabotage checks."""
    rng = random.Random(seed)
    out = []
    for _ in range(k):
        n = rng.randint(3, 5)
        names = [f"b{i}" for i in range(n)]
        rng.shuffle(names)
        start = _towers(rng.choice, names)
        rng.shuffle(names)
        target = _towers(rng.choice, names)
        data = {"objects": ["table", *sorted(start)], "supports": ["table"],
                "relations": [f"{x} on {y}" for x, y in start.items()]}
        out.append((data, ", ".join(f"on({x}, {y})" for x, y in target.items())))
    return out


def _sabotage(monkeypatch, where) -> None:
    """The relational bound plus one action at the states ``where(state)`` selects, wherever
    a literal is unmet."""
    real = task_module.relation_bound

    def plus_one(facts, world, state, *args, **kwargs):
        h = real(facts, world, state, *args, **kwargs)
        if h is None or h == (0, 0) or not where(state):
            return h
        return h[0] + 1, h[1]

    monkeypatch.setattr(task_module, "relation_bound", plus_one)


def test_the_admissibility_check_catches_a_sabotaged_bound(monkeypatch):
    """With the bound raised by one everywhere, the check along optimal plans fails."""
    _sabotage(monkeypatch, lambda state: True)
    cases = _fixed_cases()
    assert any(any(h[0] > rest for h, rest in _bound_along(*c) or []) for c in cases)


def test_the_astar_check_catches_a_sabotaged_bound(monkeypatch):
    """Raised by one on about half of the states (a uniform +1 keeps A*'s order almost
    everywhere), the bound misleads A* into a longer plan than BFS's on some fixed case."""
    _sabotage(monkeypatch, lambda state: hash(state) % 2 == 0)  # ints hash the same every run
    cases = _fixed_cases(60)
    assert any(_astar_as_short_as_bfs(*c) is False for c in cases)


def test_the_astar_check_catches_a_deferral_that_comes_back_too_late(monkeypatch):
    """Partial expansion (helpful steps first, the rest deferred) keeps A* optimal only if the
    deferred entry comes back no later than its best child would. Queued far too late, the
    deferred steps are missed where a plan needs them (a ``beside`` or ``touching`` goal
    needs steps onto other objects than supports), and A* returns a longer plan than BFS's
    on some fixed case: the property tests above would catch a wrong deferral."""
    from secplan.sec import search

    real = search._deferred

    def late(priority, node, drop, floor):
        key = real(priority, node, drop, floor)
        return (key[0] + 100, *key[1:])

    monkeypatch.setattr(search, "_deferred", late)
    assert any(_astar_as_short_as_bfs(*c) is False for c in _mixed_cases())


def _mixed_cases(k: int = 40, seed: int = 11) -> list[tuple[dict, str]]:
    """Deterministic small scenes with an ``on`` goal and a ``beside`` or ``touching`` one."""
    rng = random.Random(seed)
    out = []
    for data, goal in _fixed_cases(k, seed):
        names = data["objects"][1:]
        x, y = rng.sample(names, 2)
        first = goal[:goal.index(")") + 1]
        out.append((data, f"{first}, {rng.choice(['beside', 'touching'])}({x}, {y})"))
    return out


def test_partial_expansion_generates_fewer_states_for_the_same_plans(monkeypatch):
    """The same optimal lengths with and without partial expansion on the fixed cases, and
    fewer states generated with it."""
    cases = _fixed_cases(20) + _mixed_cases(20)
    with_it = [plan(scene_from_dict(d), g, ONTO, rank="length", timeout=30) for d, g in cases]
    monkeypatch.setattr(PlanningTask, "preferred_successors", lambda self, state, tier=0: None)
    without = [plan(scene_from_dict(d), g, ONTO, rank="length", timeout=30) for d, g in cases]
    assert [len(r.plan) for r in with_it] == [len(r.plan) for r in without]
    assert all(r.optimal for r in with_it + without)
    assert sum(r.generated for r in with_it) < sum(r.generated for r in without)


def test_the_unsabotaged_bound_passes_the_fixed_cases():
    cases = _fixed_cases() + _mixed_cases()
    assert all(h[0] <= rest for c in cases for h, rest in _bound_along(*c) or [])
    assert all(_astar_as_short_as_bfs(*c) in (True, None) for c in cases)


def _h(data, goal) -> int:
    s = scene_from_dict(data)
    task = PlanningTask(ONTO, s.world, s.state, resolve_goal(s, goal, ONTO))
    return task.heuristic(task.initial)[0]


def test_a_deadlock_costs_one_extra_move():
    """a on b, c on d; goal a on d, c on b: each blocks the other's destination, so one of
    them goes to the table first - three moves, and the bound says three."""
    data = {"objects": ["table", "a", "b", "c", "d"], "supports": ["table"],
            "relations": ["b on table", "a on b", "d on table", "c on d"]}
    goal = "on(a, d), on(c, b)"
    assert _h(data, goal) == 3 == len(plan(scene_from_dict(data), goal, ONTO).plan)


def test_one_tower_reversed_is_exact():
    """IPC's probBLOCKS-10-0 shape: every block but the bottom one must move, all but one of
    them twice; the bound counts the chain of precedences through last moves."""
    names = ["i", "d", "a", "h", "g", "b", "j", "e", "c"]
    relations = ["i on table", "f on table"] + [f"{x} on {y}" for y, x in zip(names, names[1:])]
    goal_tower = ["i", "g", "a", "b", "h", "e", "j", "f", "c", "d"]
    goal = ", ".join(f"on({x}, {y})" for y, x in zip(goal_tower, goal_tower[1:]))
    data = {"objects": ["table", *names, "f"], "supports": ["table"], "relations": relations}
    r = plan(scene_from_dict(data), goal, ONTO, timeout=60)
    assert r.optimal and len(r.plan) == 17 == _h(data, goal)
    assert r.expanded == 17


def test_deadlocks_counts_a_cycle_only_where_it_can_be_broken():
    """u first before v's last and v's first before u's last: one of them moves twice. A
    cycle through first moves only (u first before v first before u first) cannot be broken
    by a second move and is not counted (it cannot arise from a scene: 'above' is acyclic)."""
    F, L = 0, 1
    both = 0b11
    assert deadlocks([(0, F, 1, L), (1, F, 0, L)], both, 0, 2) == 1
    assert deadlocks([(0, F, 1, F), (1, F, 0, F)], both, 0, 2) == 0
    # already moving twice: no further move is needed for this cycle
    assert deadlocks([(0, F, 1, L), (1, F, 0, L)], both, 0b01, 2) == 0


def _fewest_by_brute_force(edges, must: int, twice: int, n: int) -> int:
    """The fewest once-moved objects whose second move leaves the precedences acyclic, by
    trying every set in order of size on a networkx graph (independent of must_move's own
    cycle search): a twice-moved object is two nodes, its first move before its last."""
    import itertools

    import networkx as nx

    singles = [x for x in range(n) if must >> x & 1 and not twice >> x & 1]
    for size in range(len(singles) + 1):
        for chosen in itertools.combinations(singles, size):
            split = twice | sum(1 << x for x in chosen)
            g = nx.DiGraph()
            for x in range(n):
                if split >> x & 1:
                    g.add_edge((x, F), (x, L))
            for u, ku, v, kv in edges:
                g.add_edge((u, ku if split >> u & 1 else F), (v, kv if split >> v & 1 else F))
            if nx.is_directed_acyclic_graph(g):
                return size
    raise AssertionError("splitting every object must break every breakable cycle")


F, L = 0, 1


@st.composite
def _precedence_graphs(draw):
    n = draw(st.integers(2, 7))
    must = draw(st.integers(1, (1 << n) - 1))
    movers = [x for x in range(n) if must >> x & 1]
    # first-before-first edges only along one random order (as 'above' is acyclic in a
    # scene), last-before-last along another (as goal towers are); first-before-last any way
    above = {x: i for i, x in enumerate(draw(st.permutations(movers)))}
    below = {x: i for i, x in enumerate(draw(st.permutations(movers)))}
    edges = []
    for _ in range(draw(st.integers(0, 14))):
        u, v = draw(st.sampled_from(movers)), draw(st.sampled_from(movers))
        ku, kv = draw(st.sampled_from([(F, F), (F, L), (L, L)]))
        if u == v or ((ku, kv) == (F, F) and above[u] > above[v]) or (
                (ku, kv) == (L, L) and below[u] > below[v]):
            continue
        edges.append((u, ku, v, kv))
    twice = draw(st.integers(0, must)) & must
    return edges, must, twice, n


@SETTINGS
@given(_precedence_graphs())
def test_the_deadlock_count_is_the_fewest_breakers_when_the_budget_allows(graph):
    """The count (greedy packing, then the exact search of ``_fewest_breakers``) never exceeds
    the true fewest objects that must move twice (admissible) and, within its budget, equals
    it; a greedy count alone would be lower on some of these graphs."""
    from secplan.sec import must_move

    edges, must, twice, n = graph
    must_move._DEADLOCKS.clear()
    assert deadlocks(edges, must, twice, n, effort=must_move.ROOT_BREAKER_NODES) == \
        _fewest_by_brute_force(edges, must, twice, n)
    assert deadlocks(edges, must, twice, n, effort=0) <= _fewest_by_brute_force(edges, must,
                                                                               twice, n)


def test_the_exact_count_beats_the_greedy_one_where_cycles_share_objects():
    """Three objects pairwise in deadlock (a triangle of two-cycles): greedy splits both
    breakable objects of the first cycle it finds and counts 1; one second move cannot break
    all three cycles, so the fewest is 2. With no budget for the exact search the count falls
    back to the greedy one (still a lower bound)."""
    from secplan.sec import must_move

    edges = [(a, F, b, L) for a in range(3) for b in range(3) if a != b]
    must_move._DEADLOCKS.clear()
    assert _fewest_by_brute_force(edges, 0b111, 0, 3) == 2
    assert deadlocks(edges, 0b111, 0, 3, effort=64) == 2
    must_move._DEADLOCKS.clear()
    assert deadlocks(edges, 0b111, 0, 3, effort=0) == 1
