"""pddl/report.py Summary: the end-of-run summary, gathered one result at a time."""

from __future__ import annotations

import gc
import random
import statistics
import weakref

from hypothesis import given, settings
from hypothesis import strategies as st

from secplan.pddl.crosscheck import CaseResult
from secplan.pddl.report import VERDICTS, Summary

PLANNERS = ["fast-downward-opt", "symk-opt"]


def _result(k: int, objects: int, verdict: str, secs: float, fd: tuple | None,
            native_cost: int | None = None) -> CaseResult:
    planners = {}
    if fd is not None:
        planners["fast-downward-opt"] = {"status": "solved", "length": 2, "seconds": fd[0],
                                         "cost": fd[1], "plan": ["a", "b"]}
    return CaseResult(f"p{k}", objects, "put_on_top(a, b)", False,
                      {"status": "solved", "length": 2, "seconds": secs, "cost": native_cost,
                       "plan": ["x", "y"]}, planners, verdict=verdict)


results_st = st.lists(
    st.builds(lambda objects, verdict, secs, fd, cost: (objects, verdict, secs, fd, cost),
              st.integers(2, 40), st.sampled_from(VERDICTS), st.floats(0, 100),
              st.none() | st.tuples(st.floats(0, 100), st.none() | st.integers(0, 5)),
              st.none() | st.integers(0, 5)),
    max_size=60)


@settings(max_examples=60, deadline=None)
@given(results_st, st.integers(0, 2**32 - 1))
def test_a_summary_does_not_depend_on_the_order_results_come_in(specs, seed):
    """Results arrive in completion order on a cluster: with their indices, the summary (rows
    in the order of the problems, counts, medians) equals the one of the ordered list."""
    results = [_result(k, *spec) for k, spec in enumerate(specs)]
    order = list(range(len(results)))
    random.Random(seed).shuffle(order)
    for max_rows in (200, 5):  # per problem, and by object count
        streamed = Summary(PLANNERS, max_rows=max_rows)
        for i in order:
            streamed.add(results[i], i)
        listed = Summary.of(results, PLANNERS, max_rows=max_rows)
        assert streamed.head_and_rows() == listed.head_and_rows()
        assert streamed.lines() == listed.lines()


@settings(max_examples=60, deadline=None)
@given(results_st.filter(bool))
def test_the_table_by_object_count_is_computed_from_every_problem(specs):
    results = [_result(k, *spec) for k, spec in enumerate(specs)]
    s = Summary.of(results, PLANNERS, max_rows=0)
    head, rows = s.head_and_rows()
    assert head[:3] == ["objs", "problems", "native s (median)"]
    assert [int(r[0]) for r in rows] == sorted({r.objects for r in results})
    for row in rows:
        group = [r for r in results if r.objects == int(row[0])]
        assert int(row[1]) == len(group)
        assert row[2] == f"{statistics.median(r.native['seconds'] for r in group):.3f}"
        fd = [r.planners["fast-downward-opt"]["seconds"] for r in group if r.planners]
        assert row[3] == (f"{statistics.median(fd):.2f}" if fd else "nan")
        assert row[4] == "nan"  # symk-opt ran on none of them
        assert [int(x) for x in row[5:]] == [sum(r.verdict == v for r in group) for v in VERDICTS]
    c = s.counts()
    assert sum(c.values()) == len(results)
    pairs = [r for r in results if r.planners and r.native["cost"] is not None
             and r.planners["fast-downward-opt"]["cost"] is not None]
    same = sum(r.native["cost"] == r.planners["fast-downward-opt"]["cost"] for r in pairs)
    cost_lines = [ln for ln in s.lines() if ln.startswith("fast-downward-opt: plan cost")]
    assert cost_lines == ([f"fast-downward-opt: plan cost equal to the native plan's on {same} "
                           f"of {len(pairs)} solved problems"
                           + ("" if same == len(pairs) else
                              " (the rest: a cheaper choice among equally short plans)")]
                          if pairs else [])


def test_above_max_rows_a_summary_keeps_no_result():
    """The point of it: a suite of any size leaves no CaseResult (with its plans) alive in the
    summary once it has more than max_rows problems."""
    s = Summary(PLANNERS, max_rows=10)
    refs = []
    for k in range(50):
        r = _result(k, 3 + k % 4, "agree", 0.01 * k, (0.5, 2), 2)
        refs.append(weakref.ref(r))
        s.add(r, k)
    del r
    gc.collect()
    assert s.head_and_rows()[0][0] == "objs" and s.n == 50
    assert all(ref() is None for ref in refs)
    assert s.counts()["agree"] == 50
    assert "(50 problems, by object count)" in s.table().title


def test_up_to_max_rows_the_table_has_one_row_per_problem_in_their_order():
    results = [_result(k, 4, "agree", 0.1, None) for k in range(3)]
    s = Summary(PLANNERS)
    for i in (2, 0, 1):
        s.add(results[i], i)
    head, rows = s.head_and_rows()
    assert head[0] == "problem"
    assert [r[0] for r in rows] == ["p0", "p1", "p2"]
