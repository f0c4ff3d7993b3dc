"""Where the assessment runs: in this process, on a local Dask cluster, or on a Dask cluster by address.

Every scheduler has the same small interface, ``map(tasks)``: it calls each task (a picklable
callable without arguments) and yields the results IN TASK ORDER, keeping at most ``window``
tasks in flight so that memory stays bounded however many tasks there are. Results are merged in
that order, so the output does not depend on which scheduler ran the tasks or when they finished.

Dask (``dask.distributed``) is optional: it is imported only for ``local`` and addresses, and is
installed with the ``assess`` extra (``pip install 'wrdyn[assess]'``).
"""

from __future__ import annotations

import collections
import concurrent.futures
import os
import time
from collections.abc import Callable, Iterable, Iterator

__all__ = ["DaskScheduler", "InProcessScheduler", "SchedulerLost", "SchedulerUnavailable", "open_scheduler"]

DASK_EXTRA_HINT = "pip install 'wrdyn[assess]'"


class SchedulerUnavailable(ValueError):
    """The requested scheduler cannot be used here (e.g. Dask is not installed)."""


class SchedulerLost(RuntimeError):
    """The scheduler stopped running the tasks: no workers, workers that cannot import wrdyn, or
    the last worker lost (one line). ``rows`` holds the rows finished before (set by the caller)."""

    rows: list = []
    rejected: int = 0


#: Seconds without any worker before a Dask run is given up (``--timeout-s``).
DEFAULT_TIMEOUT_S = 60.0


def _call(task: Callable[[], object]) -> object:
    return task()


class InProcessScheduler:
    """Run every task here, one after the other (no Dask needed)."""

    name = "in-process"
    n_workers = 1

    def map(self, tasks: Iterable[Callable[[], object]]) -> Iterator[object]:
        """Yield ``task()`` for each task, in order."""
        for task in tasks:
            yield task()

    def worker_peak_memory(self) -> dict[str, int]:
        """Peak resident memory [bytes] of this process, by name."""
        return {"in-process": _peak_rss_bytes()}

    def close(self) -> None:
        """Nothing to release."""

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _peak_rss_bytes() -> int:
    """This process's peak resident set [bytes]: on Linux its memory's own high-water mark
    (``VmHWM``), since ``ru_maxrss`` keeps the mark across the fork and exec that start a spawned
    worker, so a worker would count the memory of the process that started it."""
    import resource
    import sys

    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024  # kB
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(peak if sys.platform == "darwin" else peak * 1024)  # Linux reports KiB


class DaskScheduler:
    """Run the tasks on a ``dask.distributed`` cluster through a Client.

    Parameters
    ----------
    client : distributed.Client
    cluster : object, optional
        A cluster this scheduler created (closed with it).
    window : int, optional
        Tasks in flight; default 4 per worker thread.
    """

    def __init__(self, client, cluster=None, window: int | None = None, timeout_s: float = DEFAULT_TIMEOUT_S):
        self.client = client
        self.cluster = cluster
        self.timeout_s = float(timeout_s)
        self.name = "local" if cluster is not None else f"dask {client.scheduler.address}"
        threads = sum(client.nthreads().values()) or 1
        self.n_workers = len(client.nthreads()) or 1
        self.window = int(window or 4 * threads)

    def map(self, tasks: Iterable[Callable[[], object]]) -> Iterator[object]:
        """Yield ``task()`` for each task, in task order, with at most ``window`` in flight.

        Raises :class:`SchedulerLost` when no worker has been there for ``timeout_s`` seconds,
        when a task cannot be run on the workers (e.g. they cannot import wrdyn), or when the
        workers running a task keep dying.
        """
        pending: collections.deque = collections.deque()
        for task in tasks:
            pending.append(self.client.submit(_call, task, pure=False))
            if len(pending) >= self.window:
                yield self._result(pending.popleft())
        while pending:
            yield self._result(pending.popleft())

    def _result(self, future):
        """The result of one future, waiting in steps of 1 s and checking that workers remain."""
        alone_since = None
        while True:
            try:
                return future.result(timeout=1.0)
            except TimeoutError:  # distributed.TimeoutError is the builtin
                pass
            except concurrent.futures.CancelledError:  # FutureCancelledError derives from it
                raise SchedulerLost(f"--scheduler: the Dask scheduler at {self.name} went away") from None
            except Exception as exc:  # the task failed on the worker
                raise SchedulerLost(_task_failure(exc)) from None
            now = time.monotonic()
            workers = self._workers()
            if workers:
                alone_since = None
            elif alone_since is None:
                alone_since = now
            elif now - alone_since >= self.timeout_s:
                raise SchedulerLost(
                    f"--scheduler: no Dask worker left at {self.name} for {self.timeout_s:g} s "
                    "(--timeout-s); the rows finished so far are kept"
                )

    def _workers(self) -> int:
        try:
            return len(self.client.scheduler_info(n_workers=-1)["workers"])
        except Exception:  # the scheduler itself is gone
            return 0

    def worker_peak_memory(self) -> dict[str, int]:
        """Peak resident memory [bytes] of each worker process, by worker address."""
        return self.client.run(_peak_rss_bytes)

    def close(self) -> None:
        """Close the client (and the cluster if this scheduler started it)."""
        if self.cluster is not None:
            # Retire the workers before the scheduler goes, so none of them logs a lost heartbeat.
            self.client.retire_workers(close_workers=True)
            self.client.close()
            self.cluster.close()
        else:
            self.client.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _task_failure(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}".splitlines()[0]
    if isinstance(exc, ImportError) or "No module named" in text:
        return f"--scheduler: the Dask workers cannot run wrdyn's tasks ({text}); install wrdyn on them"
    if type(exc).__name__ == "KilledWorker":
        return f"--scheduler: the Dask workers running a task died ({text})"
    return f"--scheduler: a task failed on a Dask worker ({text})"


def _check_workers(client, address: str, timeout_s: float) -> None:
    """One line (SchedulerLost) unless a worker comes within ``timeout_s`` and imports wrdyn."""
    try:
        client.wait_for_workers(1, timeout=timeout_s)
    except (TimeoutError, OSError):
        raise SchedulerLost(
            f"--scheduler: no Dask worker at {address} within {timeout_s:g} s (--timeout-s)"
        ) from None
    try:  # eval is a builtin: it reaches the workers even where wrdyn cannot be imported
        versions = client.run(eval, "__import__('wrdyn').__version__")
    except Exception as exc:
        raise SchedulerLost(_task_failure(exc)) from None
    from .. import __version__

    other = sorted({v for v in versions.values() if v != __version__})
    if other:
        raise SchedulerLost(
            f"--scheduler: the Dask workers run wrdyn {other[0]}, this is wrdyn {__version__}; "
            "install the same version on them"
        )


def _distributed():
    # Dask logs at INFO by default, also from the worker processes (which read this variable when
    # they start); progress and errors are ours, so only Dask's errors are shown unless the user
    # asked for more.
    os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "error")
    try:
        import distributed
    except ImportError:
        raise SchedulerUnavailable(
            f"--scheduler: Dask is not installed; {DASK_EXTRA_HINT} (or run without --scheduler)"
        ) from None
    return distributed


def open_scheduler(
    spec: str | None,
    *,
    n_workers: int | None = None,
    processes: bool = True,
    timeout_s: float = DEFAULT_TIMEOUT_S,
) -> InProcessScheduler | DaskScheduler:
    """The scheduler named by ``spec``.

    Parameters
    ----------
    spec : str or None
        ``None`` or ``"in-process"``: this process; ``"local"``: a new ``LocalCluster`` with
        ``n_workers`` single-threaded workers (default: the number of cores); an address such as
        ``"tcp://host:8786"``: the existing cluster there.
    n_workers : int, optional
        Workers of a local cluster.
    processes : bool
        Local workers as processes (True) or threads of this process.
    timeout_s : float
        Seconds to wait for a worker of a cluster by address, and without any worker during a
        run, before :class:`SchedulerLost` [s].

    Raises
    ------
    SchedulerUnavailable
        Dask is not installed, or the cluster cannot be reached (one line).
    SchedulerLost
        The cluster has no worker within ``timeout_s``, or its workers cannot import wrdyn.
    ValueError
        ``spec`` is none of the above.
    """
    if spec is None or spec == "in-process":
        return InProcessScheduler()
    if spec != "local" and "://" not in spec:
        raise ValueError(
            f"--scheduler: expected in-process, local or an address tcp://host:port, got {spec!r}"
        )
    distributed = _distributed()
    if spec == "local":
        workers = int(n_workers or os.cpu_count() or 1)
        cluster = distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=processes,
            dashboard_address=None,
            silence_logs=40,  # logging.ERROR: progress is ours, on stderr
        )
        return DaskScheduler(distributed.Client(cluster), cluster, timeout_s=timeout_s)
    try:
        client = distributed.Client(spec, timeout=min(10.0, timeout_s))
    except (OSError, TimeoutError) as exc:
        raise SchedulerUnavailable(
            f"--scheduler: cannot reach the Dask scheduler at {spec} ({exc})"
        ) from None
    try:
        _check_workers(client, spec, timeout_s)
    except SchedulerLost:
        client.close()
        raise
    return DaskScheduler(client, timeout_s=timeout_s)
