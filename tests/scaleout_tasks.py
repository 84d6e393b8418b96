"""Task functions for the scale-out tests: importable by Dask worker processes (tests/ is on
their path), unlike functions defined in a test module."""

from __future__ import annotations

import os
import signal
import time


def slow_square(x: int, seconds: float = 0.0) -> dict:
    """``x * x`` after ``seconds``: long enough that a killed worker dies mid-task."""
    time.sleep(seconds)
    return {"value": x * x, "pid": os.getpid()}


def kill_my_worker() -> dict:
    """Take the worker process down, every time (SIGKILL: no clean-up, like the OOM killer)."""
    os.kill(os.getpid(), signal.SIGKILL)
    time.sleep(10)
    return {"value": None}


def raise_value_error() -> dict:
    raise ValueError("no such thing")
