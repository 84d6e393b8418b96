"""Scale-out: run a batch of independent tasks in-process, on a local Dask cluster, or on a
Dask scheduler elsewhere, with every result streamed to a JSON Lines file as it completes.

A *task* (Dask's word, and the results file's key) is a whole unit of work - one planning
problem, one image, one recording - given as a :class:`WorkItem`: a module-level function and
its (picklable) arguments that returns a JSON-serialisable dict. (In code the class is not
called ``Task``: that word names planning tasks, docs/architecture.md "Names".)
Planners keep their own process groups and time-outs inside a task; this layer only decides
*where* a task runs and makes sure its result is never lost:

* ``--scheduler local`` (the default of the batch commands): a :class:`distributed.LocalCluster`
  of ``--jobs`` worker processes (default: one per core), one thread each; the dashboard
  link is printed when it starts.
* ``--scheduler tcp://HOST:8786``: an existing Dask scheduler (see docs/scale-out.md).
* ``--scheduler none``: in this process, one task after another (debugging, tiny batches).

Results (``--results FILE.jsonl``): one JSON object per task, ``{"task": KEY, "status":
"ok" | "error", ...}``, appended, flushed and fsync'd line by line as tasks finish, so a
crash or Ctrl-C loses at most the line being written; :func:`read_results` ignores a
truncated last line, and :class:`ResultsWriter` cuts it off before appending. ``--resume
FILE`` skips the tasks whose last record in FILE is ``ok`` and appends to FILE.

Faults: a worker that dies mid-task (killed, out of memory, a segfaulting library) has its
task retried on another worker by Dask. Dask gives a task up (``KilledWorker``) when
:data:`ALLOWED_FAILURES` + 1 workers died while holding it - which can also befall a task that
merely sat beside the one that kills them, on the worker left while the other restarts. So a
task given up is tried once more at the end of the batch, alone (nothing else submitted): if
it kills its workers :data:`ALLOWED_FAILURES` + 1 times there too, it is recorded as
``"status": "error"`` with the reason; an innocent task finishes. The rest of the run goes on
meanwhile. A task that raises
is recorded the same way. Dask is imported only when a Dask scheduler is asked for, so the
core installs and runs without the ``scale`` extra.
"""

from __future__ import annotations

import argparse
import json
import os
import uuid
import warnings
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from secplan import readers
from secplan.errors import InputError
from secplan.progress import counter

#: how many times a task may take a worker down with it and still be retried (Dask's
#: ``distributed.scheduler.allowed-failures``): the third death records it as an error
ALLOWED_FAILURES = 2

#: Dask settings of every executor (local clusters take all of them; a remote scheduler keeps
#: its own ``allowed-failures``, see docs/scale-out.md)
DASK_SETTINGS: dict[str, Any] = {
    "distributed.scheduler.allowed-failures": ALLOWED_FAILURES,
    # one task per worker thread: a worker's death can then only hit the task it was
    # running, never one merely queued on it
    "distributed.scheduler.worker-saturation": 1.0,
    # tasks may start processes of their own (multiprocessing pools)
    "distributed.worker.daemon": False,
    # Dask's own bookkeeping, sized for batch work rather than for the dashboard (its
    # statistical profiler, memory and system monitors, event-loop tick): an idle 2-worker
    # local cluster spends a tenth of a core on them with the defaults (benchmarks/scale_out.py)
    "distributed.worker.profile.enabled": False,
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.admin.tick.interval": "200ms",
    # with one task per worker thread (above) nothing queues on a worker to steal
    "distributed.scheduler.work-stealing": False,
}

SCHEDULER_HELP = ("where tasks run: 'local' (a Dask cluster of --jobs processes on this "
                  "machine), 'tcp://HOST:8786' (a running Dask scheduler) or 'none' (in this "
                  "process, one after another); default: %(default)s")


@dataclass(frozen=True)
class WorkItem:
    """One unit of work: ``fn(*args)`` returns a JSON-serialisable dict.

    ``key`` names the task in the results file (unique within a batch; what ``--resume``
    matches). ``meta`` is merged into the record - also into an error record, so a report
    can still say which problem failed.
    """

    key: str
    fn: Callable[..., dict]
    args: tuple = ()
    meta: dict = field(default_factory=dict)


# --- command-line options -----------------------------------------------------------------


def add_options(parser: argparse.ArgumentParser, *, default: str = "local",
                results: bool = True) -> None:
    """Add ``--scheduler``, ``--jobs`` and (with ``results``) ``--results`` / ``--resume``."""
    parser.add_argument("--scheduler", default=default, metavar="local|none|tcp://HOST:PORT",
                        help=SCHEDULER_HELP)
    parser.add_argument("--jobs", "-j", type=int, default=None, metavar="N",
                        help="worker processes of --scheduler local (default: one per core)")
    if results:
        from secplan.outputs import add_output

        add_output(parser, "--results", kind="append", exclude=("resume",),
                   metavar="FILE.jsonl",
                   help="append one JSON line per finished task to FILE as it finishes")
        parser.add_argument("--resume", metavar="FILE.jsonl",
                            help="skip the tasks already done in FILE (a --results file of an "
                            "interrupted run) and append the rest to it")


#: seconds to wait for a remote scheduler before giving up (Dask's own default is 30 s, and
#: it retries a refused connection all that time: a mistyped address looked like a hang)
CONNECT_TIMEOUT = 2.0
CONNECT_TIMEOUT_ENV = "SECPLAN_CONNECT_TIMEOUT"


def connect_timeout() -> float:
    """The scheduler connect timeout in force: ``$SECPLAN_CONNECT_TIMEOUT`` (seconds) or
    :data:`CONNECT_TIMEOUT`; a value that is not a positive number is an InputError."""
    raw = os.environ.get(CONNECT_TIMEOUT_ENV, "").strip()
    if not raw:
        return CONNECT_TIMEOUT
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise InputError(f"{CONNECT_TIMEOUT_ENV}: expected a positive number of seconds, got {raw!r}")
    return value


def check_scheduler(scheduler: str, jobs: int | None) -> None:
    """Raise :class:`InputError` for a ``--scheduler`` / ``--jobs`` that cannot work."""
    if jobs is not None and jobs < 1:
        raise InputError(f"--jobs: expected a positive number, got {jobs}")
    if scheduler in ("local", "none"):
        return
    if not scheduler.startswith(("tcp://", "tls://", "ws://", "wss://", "inproc://")):
        raise InputError(f"--scheduler: expected local, none or tcp://HOST:PORT, got {scheduler!r}")
    probe_scheduler(scheduler)


#: the port of a scheduler address that names none (Dask's default)
DEFAULT_PORT = 8786


def probe_scheduler(scheduler: str) -> None:
    """Open (and close) a plain TCP connection to a ``tcp://``, ``tls://``, ``ws://`` or
    ``wss://`` scheduler address within :func:`connect_timeout`; an address nobody listens
    on, an unknown host or a bad port is an InputError.

    Why: this runs before Dask is imported (a second of start-up) and Dask's own connect
    retries a refused connection until its timeout, so a mistyped address cost both; the
    probe refuses it in milliseconds. An ``inproc://`` address has nothing to probe.
    """
    import socket
    from urllib.parse import urlsplit

    if scheduler.startswith("inproc://"):
        return
    wait = connect_timeout()
    parts = urlsplit(scheduler)
    try:
        port = parts.port
    except ValueError:
        raise InputError(f"--scheduler: {scheduler!r} has no valid port (tcp://HOST:PORT)") from None
    host = parts.hostname
    if not host:
        raise InputError(f"--scheduler: {scheduler!r} names no host (tcp://HOST:PORT)")
    try:
        socket.create_connection((host, port or DEFAULT_PORT), timeout=wait).close()
    except OSError as exc:
        reason = ("timed out" if isinstance(exc, TimeoutError) else
                  (exc.strerror or str(exc) or type(exc).__name__).lower())
        raise InputError(f"--scheduler: cannot reach {scheduler} within {wait:g} s ({reason}; "
                         f"set {CONNECT_TIMEOUT_ENV} to wait longer)") from None


def results_path(results: str | None, resume: str | None) -> str | None:
    """The file results go to: ``--results``, or ``--resume``'s file; checked writable."""
    from secplan.atomic import check_writable

    if resume is not None:
        if not Path(resume).exists():  # a folder or a device: read_results says which
            raise InputError(f"--resume: no such file {resume!r}")
        if results is not None and Path(results).resolve() != Path(resume).resolve():
            raise InputError("--results: --resume appends to its own file; give one of them, "
                             "or the same file to both")
        read_results(resume, where="--resume")  # a damaged file fails now, not half-way
        results = resume
    if results is not None:
        if Path(results).is_dir():
            raise InputError(f"--results: {results} is a folder, expected a file name")
        if not Path(results).exists():
            check_writable(results)
        elif not os.access(results, os.W_OK):
            raise InputError(f"--results: cannot write {results}: permission denied")
    return results


# --- the results file ---------------------------------------------------------------------


def iter_results(path: str | os.PathLike[str], *, where: str | None = None) -> Iterator[dict]:
    """The records of a results file, in file order.

    A last line without its newline (the run was killed while writing it) is skipped; any
    other line that is not a JSON object is an :class:`InputError` naming file and line.
    """
    try:
        for number, line, complete in readers.iter_lines(path, "results",
                                                         what="a results file (JSON Lines)"):
            if not complete:
                return  # truncated by a crash: the task was not finished as far as we know
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError as exc:
                raise InputError(f"{path}:{number}: not a JSON line ({exc.msg})",
                                 where=where) from None
            if not isinstance(rec, dict) or "task" not in rec or "status" not in rec:
                raise InputError(f"{path}:{number}: expected an object with 'task' and 'status'",
                                 where=where)
            yield rec
    except InputError as exc:
        if where is None or exc.where == where:
            raise
        raise InputError(str(exc), where=where) from None


def read_results(path: str | os.PathLike[str], *, where: str | None = None) -> dict[str, dict]:
    """The last record of every task in a results file (a resumed task may appear twice:
    an ``error`` and then its retry)."""
    out: dict[str, dict] = {}
    for rec in iter_results(path, where=where):
        out.pop(str(rec["task"]), None)
        out[str(rec["task"])] = rec
    return out


class ResultsWriter:
    """Append records to a JSON Lines file: one ``write`` = one line, flushed and fsync'd.

    Opening cuts off a truncated last line (left by a crash) so the next record starts on
    a line of its own.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        from secplan.outputs import check_write

        self.path = Path(path)
        check_write(self.path, append=True)  # never appended to an input of the command
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh = open(self.path, "a+b")
        self._fh.seek(0, os.SEEK_END)
        size = self._fh.tell()
        if size:
            self._fh.seek(max(0, size - 65536))
            tail = self._fh.read()
            if not tail.endswith(b"\n"):
                cut = tail.rfind(b"\n")
                keep = size - len(tail) + cut + 1 if cut >= 0 else (
                    0 if size <= 65536 else self._last_newline(size))
                self._fh.truncate(keep)
        self._fh.seek(0, os.SEEK_END)

    def _last_newline(self, size: int) -> int:
        pos = size
        while pos > 0:
            start = max(0, pos - 65536)
            self._fh.seek(start)
            cut = self._fh.read(pos - start).rfind(b"\n")
            if cut >= 0:
                return start + cut + 1
            pos = start
        return 0

    def write(self, record: dict) -> None:
        self._fh.write((json.dumps(record, separators=(",", ":")) + "\n").encode("utf-8"))
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def close(self) -> None:
        self._fh.close()

    def __enter__(self) -> ResultsWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


# --- executors ----------------------------------------------------------------------------


def _call(fn: Callable[..., dict], args: tuple) -> dict:
    """What a worker runs: the task, with an exception turned into an error record (a
    traceback object does not travel well, and one bad problem must not end the batch)."""
    try:
        out = fn(*args)
    except Exception as exc:  # noqa: BLE001 - every failure of a task is that task's result
        return {"status": "error", "error": f"{type(exc).__name__}: {exc}"}
    if not isinstance(out, dict):
        return {"status": "error", "error": f"task returned {type(out).__name__}, not a dict"}
    return {"status": "ok", **out} if "status" not in out else out


def _record(task: WorkItem, out: dict) -> dict:
    return {"task": task.key, **task.meta, **out}


class InProcess:
    """``--scheduler none``: every task in this process, one after another."""

    name = "none"
    workers = 1

    def run(self, tasks: Iterable[WorkItem]) -> Iterator[dict]:
        for task in tasks:
            yield _record(task, _call(task.fn, task.args))

    def close(self) -> None:
        pass


def _need_dask():
    try:
        import distributed
    except ModuleNotFoundError:
        raise InputError("--scheduler: Dask is not installed; install it with "
                         "pip install 'secplan[scale]' or use --scheduler none") from None
    return distributed


class DaskExecutor:
    """Tasks on a Dask cluster: a local one this object starts, or a scheduler's address.

    At most ``window`` tasks are submitted at a time (a few per worker), the next one as
    each finishes: the driver's memory does not grow with the batch, and a scheduler
    elsewhere never holds more than a window of this batch.
    """

    def __init__(self, scheduler: str = "local", jobs: int | None = None, *,
                 processes: bool = True, dashboard: bool = True,
                 log: Callable[[str], None] | None = None) -> None:
        distributed = _need_dask()
        import dask
        import logging

        self.name = scheduler
        self.cluster = None
        self.processes = processes
        with dask.config.set(DASK_SETTINGS):
            if scheduler == "local":
                n = jobs or _cores()
                quiet = [logging.getLogger(n_) for n_ in ("distributed", "bokeh", "tornado")]
                levels = [lg.level for lg in quiet]
                for lg in quiet:
                    lg.setLevel(logging.ERROR)
                try:
                    warnings.filterwarnings("ignore", message="Port .* is already in use")
                    self.cluster = distributed.LocalCluster(
                        n_workers=n, threads_per_worker=1, processes=processes,
                        dashboard_address=":8787" if dashboard else None,
                        # worker processes log on the shared stderr: a Ctrl-C that closes the
                        # scheduler first made them print heartbeat tracebacks; what a task
                        # does wrong reaches its record, not the log
                        silence_logs=logging.CRITICAL)
                    self.client = distributed.Client(self.cluster)
                finally:
                    for lg, lv in zip(quiet, levels):
                        lg.setLevel(lv)
                if processes:
                    from secplan._dask_plugins import IgnoreSigint

                    self.client.register_plugin(IgnoreSigint(), name="secplan-ignore-sigint")
                if log is not None and dashboard:
                    log(f"dask: local cluster of {n} workers, dashboard {self.client.dashboard_link}")
            else:
                wait = connect_timeout()
                try:
                    self.client = distributed.Client(scheduler, timeout=f"{wait}s")
                except (OSError, TimeoutError) as exc:
                    reason = " ".join(str(exc).split())
                    reason = reason if len(reason) < 200 else reason[:200] + "..."
                    raise InputError(f"--scheduler: cannot reach {scheduler} within {wait:g} s "
                                     f"({reason}; set {CONNECT_TIMEOUT_ENV} to wait longer)"
                                     ) from None
                if log is not None:
                    log(f"dask: scheduler {scheduler}, dashboard {self.client.dashboard_link}")
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})) or (jobs or 1))
        self.window = 2 * self.workers + 2

    def run(self, tasks: Iterable[WorkItem]) -> Iterator[dict]:
        from distributed import as_completed, wait

        batch = uuid.uuid4().hex[:8]
        it = iter(tasks)
        pending: dict[Any, WorkItem] = {}
        done = as_completed()
        refetched: dict[str, int] = {}
        suspects: list[WorkItem] = []

        def submit(task: WorkItem):
            fut = self.client.submit(_call, task.fn, task.args, pure=False,
                                     key=f"secplan-{batch}-{uuid.uuid4().hex[:12]}")
            pending[fut] = task
            return fut

        def submit_next() -> bool:
            for task in it:
                done.add(submit(task))
                return True
            return False

        for _ in range(self.window):
            if not submit_next():
                break
        for fut in done:
            task = pending.pop(fut)
            kind, got = _settle(fut)
            fut.release()
            if kind == "lost" and refetched.get(task.key, 0) < ALLOWED_FAILURES:
                # the task had finished; the worker holding its result died before the
                # driver fetched it: run it again as a new task (its own retries)
                refetched[task.key] = refetched.get(task.key, 0) + 1
                done.add(submit(task))
                continue
            if kind == "killed":
                # Dask counts a death against every task the worker held, and while a killed
                # worker restarts, the one left may hold an innocent task beside the one
                # that kills it: such a task is tried again at the end, alone (below)
                suspects.append(task)
                submit_next()
                continue
            yield _record(task, _outcome(kind, got))
            submit_next()
        for task in suspects:  # one at a time, nothing else running: a death is its own
            fut = submit(task)
            wait(fut)
            pending.pop(fut)
            kind, got = _settle(fut)
            fut.release()
            yield _record(task, _outcome(kind, got, alone=True))

    def close(self) -> None:
        import logging

        # a shutdown (Ctrl-C above all) makes tornado and distributed log tracebacks of
        # callbacks cut short; the results are on disk by then, so they say nothing useful
        for name in ("tornado", "tornado.application", "distributed", "asyncio"):
            logging.getLogger(name).setLevel(logging.CRITICAL)
        if self.cluster is not None and self.processes:
            _settle_workers(self.client, self.workers)
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()


def _settle_workers(client, n: int, timeout: float = 10.0) -> None:
    """Wait (briefly) until a local cluster has its ``n`` workers up again before it is shut
    down: a nanny whose worker was killed (a task that kills its worker) may be starting a
    new process when the close arrives, and joining that process then fails inside
    distributed ("can only join a started process") with the cluster left half closed. A
    worker that does not come back within ``timeout`` is left to the close."""
    try:
        client.wait_for_workers(n, timeout=timeout)
    except Exception:  # noqa: BLE001 - a timeout or a client already gone: close anyway
        pass


def _settle(fut) -> tuple[str, Any]:
    """What a future that left ``as_completed`` came to: ``("ok", record)``, ``("lost",
    None)`` (it finished but its result went with its worker, or it ended with no exception),
    ``("cancelled", None)``, ``("killed", exc)`` (Dask gave it up: ``KilledWorker``) or
    ``("error", exc)``."""
    if fut.status == "finished":
        try:
            return "ok", fut.result()
        except Exception:  # noqa: BLE001 - the result was lost with a dead worker
            return "lost", None
    if fut.status == "cancelled":
        return "cancelled", None
    exc = fut.exception() if fut.status == "error" else None
    if exc is None:
        return "lost", None
    return ("killed" if type(exc).__name__ == "KilledWorker" else "error"), exc


def _outcome(kind: str, got: Any, *, alone: bool = False) -> dict:
    """The record part of a settled future that is not retried (``alone``: the retry at the
    end of the batch, no other task running)."""
    if kind == "ok":
        return got
    if kind == "lost":
        return {"status": "error", "error": "the result was lost with its worker"
                + ("" if alone else f" {ALLOWED_FAILURES + 1} times")}
    if kind == "cancelled":
        return {"status": "error", "error": "cancelled by the scheduler"}
    return {"status": "error", "error": _reason(got, alone=alone)}


def _reason(exc: BaseException | None, *, alone: bool = False) -> str:
    name = type(exc).__name__
    if name == "KilledWorker" and alone:
        return (f"KilledWorker: every worker that ran this task died ({ALLOWED_FAILURES + 1} "
                f"tries beside other tasks, then {ALLOWED_FAILURES + 1} tries alone); {exc}")
    return f"{name}: {exc}"


def fit(scheduler: str, jobs: int | None, n_tasks: int) -> tuple[str, int | None]:
    """``(scheduler, jobs)`` sized to a batch of ``n_tasks``: a local cluster gets no more
    workers than tasks, and none at all for a single task (starting one costs seconds and
    gains nothing); other schedulers are left as given.

    >>> fit("local", None, 1), fit("local", 8, 3), fit("tcp://h:8786", 4, 1)
    (('none', None), ('local', 3), ('tcp://h:8786', 4))
    """
    if scheduler != "local":
        return scheduler, jobs
    if n_tasks <= 1:
        return "none", jobs
    return scheduler, min(jobs or _cores(), n_tasks)


def _cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


@contextmanager
def executor(scheduler: str = "local", jobs: int | None = None, *, processes: bool = True,
             dashboard: bool = True, log: Callable[[str], None] | None = None):
    """The executor for ``--scheduler``; closed (a local cluster shut down) on exit."""
    check_scheduler(scheduler, jobs)
    ex = InProcess() if scheduler == "none" else DaskExecutor(
        scheduler, jobs, processes=processes, dashboard=dashboard, log=log)
    try:
        yield ex
    finally:
        ex.close()


# --- a batch: skip what is done, run the rest, stream every result ------------------------


@dataclass
class Counts:
    """Progress counters; ``outcome(record)`` sorts a record into one of them."""

    done: int = 0
    failed: int = 0
    undecided: int = 0
    skipped: int = 0

    def add(self, kind: str) -> None:
        setattr(self, kind, getattr(self, kind) + 1)

    def text(self) -> str:
        t = f"{self.done} done, {self.failed} failed, {self.undecided} undecided"
        return t + (f", {self.skipped} resumed" if self.skipped else "")


def _default_outcome(rec: dict) -> str:
    return "failed" if rec.get("status") == "error" else "done"


def run_batch(tasks: Iterable[WorkItem], *, scheduler: str = "local", jobs: int | None = None,
              results: str | os.PathLike[str] | None = None,
              resume: str | os.PathLike[str] | None = None,
              outcome: Callable[[dict], str] = _default_outcome, total: int | None = None,
              label: str = "tasks", progress: bool = True, processes: bool = True,
              dashboard: bool = True, on_record: Callable[[dict], None] | None = None,
              counts: Counts | None = None) -> Iterator[dict]:
    """Run ``tasks`` where ``scheduler`` says; yield each new record as it completes.

    Each record is written to ``results`` (and fsync'd) before it is yielded. Tasks whose
    key has an ``ok`` record in ``resume`` are not run (nor yielded). ``outcome(record)``
    returns ``"done"``, ``"failed"`` or ``"undecided"`` for the progress bar, which is drawn
    on stderr when ``progress`` and stderr is a terminal (:func:`secplan.progress.counter`).
    ``total`` is the number of tasks when ``tasks`` is a generator (for the bar).
    """
    skip: set[str] = set()
    if resume is not None:
        skip = {k for k, r in read_results(resume, where="--resume").items() if r["status"] == "ok"}
        results = resume if results is None else results
    counts = counts if counts is not None else Counts()

    def todo() -> Iterator[WorkItem]:
        seen: set[str] = set()
        for task in tasks:
            if task.key in seen:
                raise InputError(f"two tasks named {task.key!r} in one batch")
            seen.add(task.key)
            if task.key in skip:
                counts.skipped += 1
                continue
            yield task

    writer = ResultsWriter(results) if results is not None else None
    try:
        # the bar counts finished tasks (resumed ones too) and shows the outcome counts;
        # the executor's messages print above it
        with counter(label, total, enabled=None if progress else False) as advance:
            shown = 0

            def update() -> None:
                nonlocal shown
                finished = counts.done + counts.failed + counts.undecided + counts.skipped
                advance(finished - shown, item=counts.text())
                shown = finished

            try:
                with executor(scheduler, jobs, processes=processes, dashboard=dashboard,
                              log=advance.log) as ex:
                    for rec in ex.run(todo()):
                        if writer is not None:
                            writer.write(rec)
                        counts.add(outcome(rec))
                        update()
                        if on_record is not None:
                            on_record(rec)
                        yield rec
            finally:
                update()
    finally:
        if writer is not None:
            writer.close()


# --- a command's batch: the CLI side shared by geometry, epf and evo ----------------------


def batch_results(args: argparse.Namespace) -> str | None:
    """Check a command's scale-out options (``--scheduler``, ``--jobs``, ``--results``,
    ``--resume``) before it writes anything; returns the results file (or None)."""
    check_scheduler(args.scheduler, args.jobs)
    return results_path(args.results, args.resume)


def run_cli_batch(tasks: list[WorkItem], args: argparse.Namespace, results: str | None, *,
                  label: str, counts: Counts, progress: bool = True) -> Iterator[dict]:
    """Run a command's ``tasks`` as its scale-out options say (a local cluster no bigger than
    the batch) and yield every new record; a failed task's error and each warning a task
    records go to stderr as one line each as they come, so a long batch says what went wrong
    while it runs. ``counts`` holds the outcome counts at the end."""
    import sys

    scheduler, jobs = fit(args.scheduler, args.jobs, len(tasks))
    for rec in run_batch(tasks, scheduler=scheduler, jobs=jobs, results=results,
                         resume=args.resume, total=len(tasks), label=label,
                         progress=progress, counts=counts):
        if rec["status"] != "ok":
            print(f"secplan: error: {rec['error']}", file=sys.stderr)
        for w in rec.get("warnings", []):
            print(f"secplan: warning: {rec['task']}: {w}", file=sys.stderr)
        yield rec
