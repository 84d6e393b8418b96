"""Progress display for long work: the one place that sets up rich progress bars.

Two shapes cover every command: a *counter* for work of known size (files, problems, pairs),
and a *spinner* for open-ended work (a search, an execution loop) whose text changes.
Both draw on standard error and only on a terminal, so that piped output and ``--json`` stay
clean; both disappear when done (``transient``). Off a terminal they cost nothing: the
callbacks they hand out do nothing.

>>> with counter("problems", total=3, enabled=False) as advance:
...     for _ in range(3):
...         advance()
>>> with spinner("searching", enabled=False) as say:
...     say("searching: 10 expanded")
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager


def _enabled(enabled: bool | None) -> bool:
    return sys.stderr.isatty() if enabled is None else enabled


@contextmanager
def counter(label: str, total: int | None, *, enabled: bool | None = None
            ) -> Iterator[Callable[..., None]]:
    """A bar of ``total`` steps; yields ``advance(n=1, *, total=None, item="")``.

    ``total`` may be ``None`` (unknown yet) and set later through ``advance(0, total=N)``;
    ``item`` names what is being worked on (a file name). ``enabled=None`` means: on a
    terminal only.
    """
    if not _enabled(enabled):
        yield lambda n=1, *, total=None, item="": None
        return
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), TimeRemainingColumn(), TextColumn("{task.fields[item]}"),
                   console=Console(stderr=True), transient=True)
    with bar:
        task = bar.add_task(label, total=total, item="")

        def advance(n: int = 1, *, total: int | None = None, item: str = "") -> None:
            changes: dict = {"advance": n, "item": item}
            if total is not None:
                changes["total"] = total
            bar.update(task, **changes)

        yield advance


@contextmanager
def spinner(text: str, *, enabled: bool | None = None) -> Iterator[Callable[[str], None]]:
    """A spinner with elapsed time; yields ``say(text)`` to change its line."""
    if not _enabled(enabled):
        yield lambda _text: None
        return
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    bar = Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                   console=Console(stderr=True), transient=True)
    with bar:
        task = bar.add_task(text, total=None)
        yield lambda new: bar.update(task, description=new)
