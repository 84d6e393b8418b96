"""Planner runs started from the page: a thread each, progress for the stream, stop.

The search reports progress through the callback every front end uses
(:func:`secplan.sec.planner.plan`'s ``progress(expanded, generated)``, called by
:func:`secplan.sec.search.best_first` every 1024 expansions, with ``progress.bounds(f,
best_h)`` just before where the callback has that attribute). The studio's callback, the
:class:`Run` itself, only stores the numbers and the time: the stream (:mod:`secplan.studio.app`)
reads them on its own clock, a few times a second, so a fast search is not slowed by the page
(``benchmarks/studio.py`` measures it). Stopping sets a flag the callback checks; it then
raises :class:`Stopped` inside the search, which unwinds it.
"""

from __future__ import annotations

import itertools
import threading
import time
from dataclasses import dataclass, field
from typing import Any, Callable


class Stopped(Exception):
    """Raised inside the search by the progress callback when the page asked to stop."""


@dataclass
class Run:
    """One search: its live counters and, at the end, its result (or error)."""

    id: str
    started: float = field(default_factory=time.perf_counter)
    expanded: int = 0
    generated: int = 0
    f: int | None = None
    best_h: int | None = None
    updated: float = 0.0
    done: bool = False
    stopped: bool = False
    result: Any = None
    error: str | None = None
    _stop: bool = False

    def progress(self, expanded: int, generated: int) -> None:
        """The search's callback: store the counters; stop the search when asked."""
        self.expanded, self.generated = expanded, generated
        self.updated = time.perf_counter()
        if self._stop:
            raise Stopped

    __call__ = progress  # the Run itself is the search's progress callback

    def bounds(self, f: int, best_h: int) -> None:
        """The search's bounds at a report (``best_first`` calls it before :meth:`progress`):
        the f (actions) of the node being expanded, the least h expanded so far."""
        self.f, self.best_h = f, best_h

    def stop(self) -> None:
        """Ask the search to stop at its next progress call."""
        self._stop = True

    def snapshot(self) -> dict[str, Any]:
        """What the stream sends: counters, seconds, expansions per second, state."""
        now = (self.updated if self.done else time.perf_counter()) - self.started
        rate = self.expanded / now if now > 0 else 0.0
        return {"expanded": self.expanded, "generated": self.generated, "f": self.f,
                "best_h": self.best_h, "seconds": round(now, 3), "rate": round(rate), "done": self.done,
                "stopped": self.stopped, "error": self.error,
                # the search's own time, once it is done (the planner's PlanResult.seconds)
                "search_seconds": getattr(self.result, "seconds", None) if self.done else None}


class Runs:
    """The runs of one studio server (kept until it stops; the latest 20)."""

    def __init__(self) -> None:
        self._runs: dict[str, Run] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()

    def start(self, work: Callable[[Run], Any]) -> Run:
        """Run ``work(run)`` in a thread (``run`` is the search's progress callback);
        returns the :class:`Run` at once."""
        with self._lock:
            run = Run(str(next(self._ids)))
            self._runs[run.id] = run
            while len(self._runs) > 20:
                self._runs.pop(next(iter(self._runs)))

        def body() -> None:
            try:
                run.result = work(run)
                if run.result is not None:
                    run.expanded = getattr(run.result, "expanded", run.expanded)
                    run.generated = getattr(run.result, "generated", run.generated)
            except Stopped:
                run.stopped = True
            except Exception as exc:  # an InputError, or a bug: the page shows it, the server lives
                run.error = str(exc) or exc.__class__.__name__
            finally:
                run.updated = time.perf_counter()
                run.done = True

        threading.Thread(target=body, name=f"studio-run-{run.id}", daemon=True).start()
        return run

    def get(self, run_id: str) -> Run | None:
        """The run of that id, if it is still kept."""
        return self._runs.get(run_id)
