"""The search's progress as the studio reads it: counters, bounds, stop."""

from __future__ import annotations

import time

import pytest

from secplan.sec.search import Limits, astar_priority, best_first
from secplan.studio.runs import Run, Runs


class Tree:
    """A binary tree of int states; h is the distance to depth 12 (admissible, consistent)."""

    initial = 1

    def is_goal(self, s: int) -> bool:
        return False

    def successors(self, s: int):
        return (((1,), 0, 2 * s, None), ((2,), 0, 2 * s + 1, None))

    def heuristic(self, s: int) -> tuple[int, int]:
        return (max(0, 12 - (s.bit_length() - 1)), 0)


def test_reports_carry_counters_and_bounds():
    seen = []

    class Watch(Run):
        def bounds(self, f, best_h):
            super().bounds(f, best_h)
            seen.append((f, best_h))

    run = Watch("t")
    res = best_first(Tree(), Limits(max_nodes=5000, timeout=None, max_mib=None),
                     astar_priority, progress=run, rank="length")
    assert res.expanded == 5000 and run.expanded == 4096  # reported every 1024
    assert len(seen) == 4
    fs = [f for f, _h in seen]
    assert fs == sorted(fs) and all(f >= 12 for f in fs)  # A*: f never falls below h0
    hs = [h for _f, h in seen]
    assert hs == sorted(hs, reverse=True) and hs[-1] == 0  # depth 12 reached by then


def test_a_plain_callback_still_gets_two_numbers():
    calls = []
    best_first(Tree(), Limits(max_nodes=2100, timeout=None, max_mib=None), astar_priority,
               progress=lambda e, g: calls.append((e, g)), rank="length")
    assert [e for e, _g in calls] == [1024, 2048]


def test_stop_ends_the_search_at_its_next_report():
    runs = Runs()
    run = runs.start(lambda r: best_first(Tree(), Limits(max_nodes=None, timeout=30,
                                                         max_mib=None),
                                          astar_priority, progress=r, rank="length"))
    for _ in range(500):
        if run.expanded:
            break
        time.sleep(0.01)
    run.stop()
    for _ in range(500):
        if run.done:
            break
        time.sleep(0.01)
    assert run.done and run.stopped and run.result is None
    snap = run.snapshot()
    assert snap["stopped"] and snap["expanded"] >= 1024 and snap["f"] is not None


def test_an_error_in_the_work_is_reported_not_raised():
    from secplan.errors import InputError

    def bad(_run):
        raise InputError("goal: nope")

    run = Runs().start(bad)
    for _ in range(200):
        if run.done:
            break
        time.sleep(0.01)
    assert run.error == "goal: nope"


@pytest.mark.parametrize("n", [1, 25])
def test_only_the_latest_runs_are_kept(n):
    runs = Runs()
    made = [runs.start(lambda r: None) for _ in range(n)]
    assert runs.get(made[-1].id) is made[-1]
    assert (runs.get(made[0].id) is None) == (n > 20)
