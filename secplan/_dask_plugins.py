"""Dask worker plugins of :mod:`secplan.scaleout` (imported only when Dask is in use)."""

from __future__ import annotations

import signal
import threading

from distributed.diagnostics.plugin import WorkerPlugin


class IgnoreSigint(WorkerPlugin):
    """A local cluster's worker process ignores SIGINT: Ctrl-C reaches the whole process
    group, and the driver shuts the cluster down itself (no worker tracebacks)."""

    def setup(self, worker) -> None:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
