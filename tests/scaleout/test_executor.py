"""The scale-out layer on a real Dask LocalCluster: results stream to disk, a killed worker
loses nothing, a task that kills every worker is an error record, a damaged file is read."""

from __future__ import annotations

import json
import os
import signal
import sys

import psutil
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
import scaleout_tasks as tasks

from secplan.errors import InputError
from secplan.scaleout import ALLOWED_FAILURES, ResultsWriter, WorkItem, iter_results, read_results, run_batch


def _worker_pids() -> list[int]:
    """The Dask worker processes this test started (spawned children of this process)."""
    me = psutil.Process()
    out = []
    for p in me.children(recursive=False):
        try:
            cmd = " ".join(p.cmdline())
        except psutil.Error:
            continue
        if "spawn_main" in cmd:
            out.append(p.pid)
    return out


def test_in_process_records_every_task_and_a_raising_task_is_an_error(tmp_path):
    out = tmp_path / "r.jsonl"
    batch = [WorkItem(f"t{i}", tasks.slow_square, (i,), {"i": i}) for i in range(4)]
    batch.insert(2, WorkItem("bad", tasks.raise_value_error))
    recs = list(run_batch(batch, scheduler="none", results=out, progress=False))
    assert [r["task"] for r in recs] == ["t0", "t1", "bad", "t2", "t3"]
    got = read_results(out)
    assert got["bad"] == {"task": "bad", "status": "error", "error": "ValueError: no such thing"}
    assert [got[f"t{i}"]["value"] for i in range(4)] == [0, 1, 4, 9]
    assert got["t3"]["i"] == 3 and got["t3"]["status"] == "ok"


def test_a_truncated_last_line_is_ignored_and_cut_before_appending(tmp_path):
    out = tmp_path / "r.jsonl"
    out.write_text('{"task": "a", "status": "ok"}\n{"task": "b", "sta')
    assert list(read_results(out)) == ["a"]
    with ResultsWriter(out) as w:
        w.write({"task": "c", "status": "ok"})
    lines = out.read_text().splitlines()
    assert [json.loads(x)["task"] for x in lines] == ["a", "c"]


def test_a_damaged_line_inside_the_file_names_file_and_line(tmp_path):
    out = tmp_path / "r.jsonl"
    out.write_text('{"task": "a", "status": "ok"}\nnot json\n{"task": "b", "status": "ok"}\n')
    with pytest.raises(InputError, match=r"r\.jsonl:2: not a JSON line"):
        list(iter_results(out))


def test_resume_skips_done_tasks_and_retries_errors(tmp_path):
    out = tmp_path / "r.jsonl"
    out.write_text('{"task": "t0", "status": "ok", "value": 0}\n'
                   '{"task": "t1", "status": "error", "error": "x"}\n')
    batch = [WorkItem(f"t{i}", tasks.slow_square, (i,)) for i in range(3)]
    recs = list(run_batch(batch, scheduler="none", resume=out, progress=False))
    assert [r["task"] for r in recs] == ["t1", "t2"]
    got = read_results(out)
    assert {k: r["status"] for k, r in got.items()} == {"t0": "ok", "t1": "ok", "t2": "ok"}


def test_dask_workers_killed_twice_lose_no_result(tmp_path):
    """Two worker processes are SIGKILLed while they run tasks; Dask retries their tasks on
    the restarted workers and every task ends with exactly one ok record."""
    out = tmp_path / "r.jsonl"
    kills: list[int] = []

    def kill_one(rec):
        if len(kills) < 2 and rec["value"] in (1, 25):  # two moments during the run
            pids = _worker_pids()
            assert pids, "no worker processes found"
            os.kill(pids[0], signal.SIGKILL)
            kills.append(pids[0])

    batch = [WorkItem(f"t{i}", tasks.slow_square, (i, 0.4)) for i in range(12)]
    recs = list(run_batch(batch, scheduler="local", jobs=2, results=out, progress=False,
                          dashboard=False, on_record=kill_one))
    assert len(kills) == 2
    assert sorted(r["task"] for r in recs) == sorted(t.key for t in batch)
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(lines) == 12 and all(r["status"] == "ok" for r in lines)
    assert {r["task"]: r["value"] for r in lines} == {f"t{i}": i * i for i in range(12)}


def test_a_task_that_kills_every_worker_is_an_error_and_the_run_finishes(tmp_path):
    """The innocent tasks take a while, so some sit on the worker the killer lands on while
    the other restarts: Dask gives them up too, and the retry alone at the end saves them."""
    out = tmp_path / "r.jsonl"
    batch = [WorkItem(f"t{i}", tasks.slow_square, (i, 0.5)) for i in range(4)]
    batch.insert(1, WorkItem("killer", tasks.kill_my_worker, (), {"name": "killer"}))
    recs = list(run_batch(batch, scheduler="local", jobs=2, results=out, progress=False,
                          dashboard=False))
    got = read_results(out)
    assert len(recs) == 5 and set(got) == {"killer", "t0", "t1", "t2", "t3"}
    assert got["killer"]["status"] == "error" and got["killer"]["name"] == "killer"
    assert got["killer"]["error"].startswith("KilledWorker")
    assert f"then {ALLOWED_FAILURES + 1} tries alone)" in got["killer"]["error"]
    assert all(got[f"t{i}"]["status"] == "ok" and got[f"t{i}"]["value"] == i * i for i in range(4))


def test_without_dask_a_dask_scheduler_is_one_line_exit_2(monkeypatch, capsys, tmp_path):
    from secplan.cli.main import main

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed now fails
    ex = os.path.join(os.path.dirname(__file__), "..", "..", "examples")
    argv = ["crosscheck", os.path.join(ex, "board_onto_plate.yaml"),
            os.path.join(ex, "cut_cucumber.yaml"), "--planners", "none", "--scheduler", "local"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["secplan: error: --scheduler: Dask is not installed; install it with pip "
                   "install 'secplan[scale]' or use --scheduler none"]
    assert main(argv[:-1] + ["none"]) == 0  # the core runs without it


@pytest.mark.parametrize("value,message", [
    ("udp://x", "--scheduler: expected local, none or tcp://HOST:PORT"),
])
def test_bad_scheduler_is_one_line(capsys, value, message):
    from secplan.cli.main import main

    assert main(["crosscheck", "--suite", "x", "--scheduler", value]) == 2
    assert capsys.readouterr().err.startswith(f"secplan: error: {message}")

_values = st.recursive(st.none() | st.booleans() | st.integers() | st.text(max_size=8),
                       lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=4), c, max_size=3),
                       max_leaves=6)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(values=st.lists(_values, min_size=1, max_size=6), cut=st.floats(0, 1))
def test_a_file_cut_anywhere_reads_as_its_complete_lines_and_appends_cleanly(tmp_path, values, cut):
    """Whatever byte a crash stops the file at, the reader sees exactly the records whose
    line was complete, and a resumed writer's next record is read back after them."""
    out = tmp_path / "r.jsonl"
    out.unlink(missing_ok=True)
    with ResultsWriter(out) as w:
        for k, v in enumerate(values):
            w.write({"task": f"t{k}", "status": "ok", "v": v})
    data = out.read_bytes()
    n = int(cut * len(data))
    out.write_bytes(data[:n])
    complete = data[:n].count(b"\n")
    assert [r["task"] for r in iter_results(out)] == [f"t{k}" for k in range(complete)]
    assert [r["v"] for r in iter_results(out)] == values[:complete]
    with ResultsWriter(out) as w:
        w.write({"task": "next", "status": "ok"})
    assert [r["task"] for r in iter_results(out)] == [f"t{k}" for k in range(complete)] + ["next"]
