"""Running PDDL planners: a timeout must not leave the planner's child processes running."""

from __future__ import annotations

import time
from pathlib import Path

from secplan.pddl import planners

FAKE_DRIVER = """
import os, subprocess, sys
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
with open(os.environ["SECPLAN_TEST_PIDFILE"], "w") as f:
    f.write(str(child.pid))
child.wait()
"""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in state  # a zombie has already died


def test_timeout_kills_the_whole_planner_process_group(tmp_path, monkeypatch):
    """Like Fast Downward's driver, the fake driver runs the real work in a child process;
    after the timeout neither may be left running."""
    driver = tmp_path / "driver.py"
    driver.write_text(FAKE_DRIVER)
    pidfile = tmp_path / "child.pid"
    monkeypatch.setenv("SECPLAN_TEST_PIDFILE", str(pidfile))
    monkeypatch.setattr(planners, "_driver", lambda name: driver)
    (tmp_path / "d.pddl").write_text("(define (domain d))")
    (tmp_path / "p.pddl").write_text("(define (problem p) (:domain d))")
    r = planners.run_planner("fast-downward-opt", tmp_path / "d.pddl", tmp_path / "p.pddl", timeout=2.0)
    assert r.status == "timeout"
    pid = int(pidfile.read_text())
    deadline = time.monotonic() + 5
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(pid), "the planner's child process survived the timeout"


def test_pyperplan_is_reported_as_unsupported(tmp_path):
    r = planners.run_planner("pyperplan", tmp_path / "d.pddl", tmp_path / "p.pddl")
    assert r.status == "unsupported" and "STRIPS" in r.message

