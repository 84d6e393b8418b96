"""Progress display for long work: the one place that sets up rich progress bars.

Two shapes cover every command: a *counter* for work of known size (files, problems, pairs),
and a *spinner* for open-ended work (a search, an execution loop) whose text changes.
Both draw on standard error and only on a terminal, so that piped output and ``--json`` stay
clean; both disappear when done (``transient``). Off a terminal they cost nothing: the
callbacks they hand out do nothing.

A counter can also print lines above its bar (``advance.log``; off a terminal they go to
standard error as they are). While a bar is drawn, what the program prints to standard output
appears above it too when standard output is the terminal; piped output is left alone.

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


class Counter:
    """What :func:`counter` yields: call it to advance the bar; :meth:`log` prints a line."""

    def __init__(self, bar=None, task=None) -> None:
        self._bar, self._task = bar, task

    def __call__(self, n: int = 1, *, total: int | None = None, item: str = "") -> None:
        """Advance by ``n`` steps; ``total`` sets the size, ``item`` the text after the bar."""
        if self._bar is None:
            return
        changes: dict = {"advance": n, "item": item}
        if total is not None:
            changes["total"] = total
        self._bar.update(self._task, **changes)

    def log(self, text: str) -> None:
        """Print ``text`` (as it is: no markup) above the bar, or on stderr without one."""
        if self._bar is None:
            print(text, file=sys.stderr)
        else:
            self._bar.console.print(text, markup=False, highlight=False, soft_wrap=True)


@contextmanager
def counter(label: str, total: int | None, *, enabled: bool | None = None) -> Iterator[Counter]:
    """A bar of ``total`` steps; yields a :class:`Counter`, ``advance(n=1, *, total=None,
    item="")`` with ``advance.log(text)``.

    ``total`` may be ``None`` (unknown yet) and set later through ``advance(0, total=N)``;
    ``item`` is the text after the bar: what is being worked on (a file name) or a tally (the
    batch runner's outcome counts). ``enabled=None`` means: on a terminal only.
    """
    if not _enabled(enabled):
        yield Counter()
        return
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), TimeRemainingColumn(), TextColumn("{task.fields[item]}"),
                   console=Console(stderr=True), transient=True,
                   redirect_stdout=sys.stdout.isatty())
    with bar:
        yield Counter(bar, bar.add_task(label, total=total, item=""))


@contextmanager
def spinner(text: str, *, enabled: bool | None = None) -> Iterator[Callable[[str], None]]:
    """A spinner with elapsed time; yields ``say(text)`` to change its line."""
    if not _enabled(enabled):
        yield lambda _text: None
        return
    from rich.console import Console
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    bar = Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                   console=Console(stderr=True), transient=True,
                   redirect_stdout=sys.stdout.isatty())
    with bar:
        task = bar.add_task(text, total=None)
        yield lambda new: bar.update(task, description=new)
