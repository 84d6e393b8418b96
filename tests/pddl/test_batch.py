"""``crosscheck`` on the scale-out layer: the same verdicts and plan lengths in-process, on
a local Dask cluster and after resuming a run interrupted half-way (Ctrl-C); ``report``."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from secplan.cli.main import main
from secplan.scaleout import iter_results, read_results

PLANNERS = "fast-downward-opt"
N_NATIVE = 120


def _suite(tmp_path_factory, n: int, max_objects: int) -> Path:
    out = tmp_path_factory.mktemp("suite")
    assert main(["suite", "generate", "--n", str(n), "--seed", "4", "--max-objects",
                 str(max_objects), "-o", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    """A small suite for the full cross-check (Fast Downward takes seconds a problem)."""
    return _suite(tmp_path_factory, 5, 5)


@pytest.fixture(scope="module")
def native_suite(tmp_path_factory):
    """A larger suite for --planners none, big enough to interrupt half-way: a problem takes
    milliseconds, so with 24 a loaded machine (CI) once finished them all between the 8th
    result and the Ctrl-C."""
    return _suite(tmp_path_factory, N_NATIVE, 9)


@pytest.fixture(scope="module")
def native_in_process(native_suite, tmp_path_factory):
    out = tmp_path_factory.mktemp("native") / "r.jsonl"
    assert main(["crosscheck", "--suite", str(native_suite), "--planners", "none",
                 "--scheduler", "none", "--results", str(out)]) == 0
    return out


def _answers(path) -> dict:
    """problem -> (verdict, native length, each planner's status and length)."""
    return {k: (r["verdict"], r["native"]["length"],
                tuple((p, i["status"], i["length"]) for p, i in r["planners"].items()))
            for k, r in read_results(path).items()}


@pytest.fixture(scope="module")
def in_process(suite, tmp_path_factory):
    out = tmp_path_factory.mktemp("none") / "r.jsonl"
    assert main(["crosscheck", "--suite", str(suite), "--planners", PLANNERS,
                 "--scheduler", "none", "--results", str(out)]) == 0
    return out


def test_local_cluster_gives_the_in_process_answers(suite, in_process, tmp_path):
    answers = _answers(in_process)
    assert len(answers) == 5 and {a[0] for a in answers.values()} <= {"agree", "undecided"}
    assert any(a[1] for a in answers.values())  # some plans to compare, not only unsolvable
    out = tmp_path / "r.jsonl"
    assert main(["crosscheck", "--suite", str(suite), "--planners", PLANNERS,
                 "--scheduler", "local", "--jobs", "2", "--results", str(out)]) == 0
    assert _answers(out) == answers


def test_a_run_interrupted_half_way_resumes_to_the_same_answers(native_suite, native_in_process,
                                                                tmp_path):
    out = tmp_path / "r.jsonl"
    cmd = [sys.executable, "-m", "secplan", "crosscheck", "--suite", str(native_suite),
           "--planners", "none", "--scheduler", "local", "--jobs", "2", "--results", str(out)]
    # a shell without job control starts background jobs with SIGINT ignored, and Python
    # then keeps ignoring it (a CI run launched with '&' did): Ctrl-C must reach this one
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if out.exists() and out.read_text().count("\n") >= 8:
            break
        time.sleep(0.05)
    assert proc.poll() is None, proc.stderr.read().decode()
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C: the whole process group, workers included
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    done = list(iter_results(out))  # a valid file: every complete line parses
    assert 8 <= len(done) < N_NATIVE, len(done)
    assert "Traceback" not in err.decode()
    assert main(["crosscheck", "--suite", str(native_suite), "--planners", "none",
                 "--scheduler", "local", "--jobs", "2", "--resume", str(out)]) == 0
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(lines) == N_NATIVE  # nothing run twice, nothing lost
    assert _answers(out) == _answers(native_in_process)


def test_resume_with_other_planners_is_refused(suite, in_process, capsys):
    assert main(["crosscheck", "--suite", str(suite), "--planners", "none",
                 "--scheduler", "none", "--resume", str(in_process)]) == 2
    assert "was run with planners fast-downward-opt, not none" in capsys.readouterr().err


def test_native_only_replays_every_plan(suite, in_process, native_in_process, tmp_path):
    out = tmp_path / "r.jsonl"
    assert main(["crosscheck", "--suite", str(suite), "--planners", "none",
                 "--scheduler", "none", "--results", str(out)]) == 0
    full = read_results(in_process)
    for k, r in read_results(out).items():
        assert r["planners"] == {} and r["verdict"] == "agree"
        assert r["native"]["length"] == full[k]["native"]["length"]
    recs = read_results(native_in_process)
    assert sum(r["native"]["status"] == "solved" for r in recs.values()) >= 15
    for r in recs.values():
        if r["native"]["status"] == "solved":
            assert r["native_on_pddl"] == "replayed"
            assert r["native"]["native_check"].startswith("valid plan of")


def test_a_streamed_run_on_a_cluster_prints_what_report_prints_of_its_file(native_suite,
                                                                          tmp_path, capsys):
    """crosscheck keeps a summary, not its results (results arrive in completion order from
    two workers): its table and lines are those ``report`` makes from the results file,
    rows in the order of the suite; --json lists every result in that order too."""
    out = tmp_path / "r.jsonl"
    args = ["crosscheck", "--suite", str(native_suite), "--planners", "none",
            "--scheduler", "local", "--jobs", "2"]
    assert main([*args, "--results", str(out)]) == 0
    printed = capsys.readouterr().out
    assert main(["report", str(out)]) == 0
    assert printed in capsys.readouterr().out  # report adds the field's tables around it
    names = [r["name"] for r in sorted(read_results(out).values(), key=lambda r: r["index"])]
    assert len(names) == N_NATIVE
    at = [printed.index(f" {n} ") for n in names]
    assert at == sorted(at)
    assert main([*args, "--json"]) == 0
    assert [r["name"] for r in json.loads(capsys.readouterr().out)] == names


def test_report_prints_the_summary_and_writes_html(in_process, tmp_path, capsys):
    page = tmp_path / "report.html"
    assert main(["report", str(in_process), "--html", str(page)]) == 0
    out = capsys.readouterr().out
    answers = _answers(in_process)
    agree = sum(a[0] == "agree" for a in answers.values())
    assert f"{agree} agree, 0 disagree, {5 - agree} undecided" in out
    for k in answers:
        assert k in out
    text = page.read_text()
    assert '<svg class="cactus-plot"' in text and "</html>" in text and "http" not in text


def test_report_agreement_counts_what_both_planners_decided(in_process):
    from secplan.pddl.report import agreement, load

    results = load(str(in_process))
    names, m = agreement(results, ["fast-downward-opt"])
    decided = sum(r.native["status"] in ("solved", "unsolvable")
                  and r.planners["fast-downward-opt"]["status"] in ("solved", "unsolvable")
                  for r in results)
    assert names == ["native", "fast-downward-opt"]
    assert m[0][1] == (decided, decided)  # every problem both decided: the same answer


def test_report_of_a_damaged_file_is_exit_2(tmp_path, capsys):
    bad = tmp_path / "r.jsonl"
    bad.write_text("garbage\n")
    assert main(["report", str(bad), "--html", str(tmp_path / "x.html")]) == 2
    assert capsys.readouterr().err.startswith("secplan: error:")
    assert not Path(tmp_path / "x.html").exists()
    bad.write_text('{"task": "a.png", "status": "ok", "output": "x.png"}\n')  # epf's results
    assert main(["report", str(bad)]) == 2
    assert "is not a crosscheck record" in capsys.readouterr().err


def test_a_suite_written_by_dask_workers_is_the_same_bytes(tmp_path, monkeypatch):
    from secplan.pddl import batch

    monkeypatch.setattr(batch, "SCENES_PER_TASK", 7)  # several chunks, the last one short
    a, b = tmp_path / "a", tmp_path / "b"
    assert main(["suite", "generate", "--n", "30", "--seed", "9", "-o", str(a)]) == 0
    written = []
    n = batch.write_suite_streaming(30, 9, b, max_objects=16, scheduler="local", jobs=2,
                                    processes=False, dashboard=False, advance=written.append)
    assert n == 30 and sorted(written) == [2, 7, 7, 7, 7]
    names = sorted(p.name for p in a.iterdir())
    assert names == sorted(p.name for p in b.iterdir()) and len(names) == 31
    assert all((a / x).read_bytes() == (b / x).read_bytes() for x in names)
