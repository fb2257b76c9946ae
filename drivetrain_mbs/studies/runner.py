"""Running study cases: serially, on local processes, or on any executor.

`execute_case` is the one function sent to workers. It takes a JSON text
(the case description, the overridden model dict, the analysis name) and
returns plain data: the case file's bytes, or a failure record as JSON text.
Any ``concurrent.futures``-style executor runs it; a Dask ``distributed``
``Client`` is used through its ``get_executor()``. Results are written by the
calling process as they arrive, so workers need no shared file system.
Local worker processes end with the process that started them, however it
ends (``kill -9`` included): on Linux the kernel sends them SIGKILL
(``PR_SET_PDEATHSIG``), elsewhere a watchdog thread sees the parent gone.
"""

from __future__ import annotations

import concurrent.futures as cf
import ctypes
import ctypes.util
import json
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
import traceback

from .._threads import ThreadLimit  # noqa: F401  (re-exported: studies import it from here)
from drivetrain_base.version import __version__
from ..errors import ModelError
from ..gearbox import gearbox_from_dict
from .analysis_registry import analysis_entry
from .store import encode_case

# errors of the executor rather than of a case: workers or the connection lost
_INTERRUPTIONS = (cf.BrokenExecutor, cf.CancelledError, OSError, EOFError)
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def _end_with_parent(parent: int) -> None:
    """Worker initializer: end this process when the process ``parent`` ends.

    Parameters
    ----------
    parent : int
        Process id of the study run that started the worker.
    """
    if not _kernel_parent_signal():
        threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                         name="parent-watchdog").start()
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)


def _kernel_parent_signal() -> bool:
    """Ask Linux to SIGKILL this process when its parent ends; False where unavailable."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _watch_parent(parent: int, interval: float = 1.0) -> None:
    while os.getppid() == parent:
        time.sleep(interval)
    os._exit(1)


class StudyInterrupted(RuntimeError):
    """A study run stopped before every case ran; the finished cases are stored.

    Parameters
    ----------
    message : str
        What happened.
    report : RunReport
        Counts of the run up to the interruption.
    """

    def __init__(self, message: str, report) -> None:
        super().__init__(message)
        self.report = report


def execute_case(task: str) -> tuple[str, str, bytes | str]:
    """Run one case; never raises for an error of the case itself.

    Parameters
    ----------
    task : str
        JSON text: ``analysis``, ``module``, ``model`` (model-file dict),
        ``case`` (`Case.description`), ``threads`` (BLAS threads, 0 = as is).

    Returns
    -------
    tuple of (str, str, bytes or str)
        (key, ``"done"``, npz bytes) or (key, ``"failed"``, failure JSON).
    """
    spec = json.loads(task)
    case = spec["case"]
    started, t0, c0 = time.time(), time.perf_counter(), time.thread_time()
    try:
        with ThreadLimit(spec.get("threads", 1)):
            entry = analysis_entry(spec["analysis"], spec.get("module"))
            box = gearbox_from_dict(spec["model"])
            kwargs, squeeze = entry.decode(case["arguments"])
            arrays = entry.arrays(entry.function(box, **kwargs), squeeze)
            meta = _meta(spec, started, time.perf_counter() - t0, time.thread_time() - c0)
            return case["key"], "done", encode_case(meta, arrays)
    except Exception as exc:  # noqa: BLE001  (every error of a case is recorded)
        record = failure_record(spec, exc, traceback.format_exc(), time.perf_counter() - t0)
        return case["key"], "failed", json.dumps(record)


def _meta(spec: dict, started: float, seconds: float, cpu: float) -> dict:
    from importlib.metadata import version
    return {"status": "done", "analysis": spec["analysis"], "case": spec["case"],
            "model_hash": spec["case"]["model_hash"], "library_version": __version__,
            "exudyn_version": version("exudyn"), "numpy_version": version("numpy"),
            "python": sys.version.split()[0], "host": socket.gethostname(), "pid": os.getpid(),
            "started": time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(started)),
            "seconds": seconds, "cpu_seconds": cpu}


def failure_record(spec: dict, exc: BaseException, trace: str, seconds: float) -> dict:
    """Plain description of a failed case.

    Parameters
    ----------
    spec : dict
        The task (see `execute_case`).
    exc : BaseException
        The error.
    trace : str
        Its formatted traceback.
    seconds : float
        Time until the failure (s).

    Returns
    -------
    dict
        status, error_type, message, path (of a `ModelError`), traceback,
        case description, library version, host.
    """
    return {"status": "failed", "analysis": spec["analysis"], "case": spec["case"],
            "model_hash": spec["case"]["model_hash"], "error_type": type(exc).__name__,
            "message": str(exc), "path": exc.path if isinstance(exc, ModelError) else None,
            "traceback": trace, "library_version": __version__, "host": socket.gethostname(),
            "pid": os.getpid(), "seconds": seconds}


def worker_count(workers: int | None) -> int:
    """Local worker processes: the given number, or every core this process may use.

    Parameters
    ----------
    workers : int or None
        Requested number (-).

    Returns
    -------
    int
        At least 1.
    """
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ModelError(f"must be a whole number >= 1, got {workers!r}", "workers")
        return workers
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover  (not on Linux)
        return max(1, os.cpu_count() or 1)


def open_executor(executor, workers: int | None, n_tasks: int):
    """The executor to use: (executor or None for serial, owned by this run, description).

    Parameters
    ----------
    executor : None, "serial", "processes", int, Executor or distributed.Client
        What to run on (an int is a number of local processes).
    workers : int or None
        Local processes for ``"processes"`` (default every core) (-).
    n_tasks : int
        Number of cases to run (no more processes are started) (-).

    Returns
    -------
    tuple
        (executor or None, whether this run must shut it down, description).
    """
    if executor is None or executor == "serial":
        return None, False, "serial"
    if executor == "processes" or (isinstance(executor, int) and not isinstance(executor, bool)):
        n = worker_count(executor if isinstance(executor, int) else workers)
        n = max(1, min(n, n_tasks))
        if n == 1:
            return None, False, "serial"
        pool = cf.ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"),
                                      initializer=_end_with_parent, initargs=(os.getpid(),))
        return pool, True, f"{n} local processes"
    if hasattr(executor, "get_executor") and hasattr(executor, "scheduler_info"):
        return executor.get_executor(pure=False), True, f"Dask client {executor.scheduler.address}"
    if hasattr(executor, "submit"):
        return executor, False, type(executor).__name__
    raise ModelError("must be None or 'serial', 'processes', a number of processes, a "
                     f"concurrent.futures executor or a Dask Client, got {executor!r}", "executor")


def run_tasks(tasks: list[tuple[str, str]], executor, owned: bool, handle, bar) -> bool:
    """Run tasks, handing each result to ``handle`` as it arrives.

    Parameters
    ----------
    tasks : list of (str, str)
        (case key, task JSON).
    executor : Executor or None
        None runs them here, one after the other.
    owned : bool
        Shut the executor down (and stop its workers) when done or stopped.
    handle : callable
        ``handle(key, status, payload)`` for every finished task.
    bar : progress bar
        Updated per task (``update``).

    Returns
    -------
    bool
        True when every task ran; False when the executor broke (lost
        workers or connection) before some of them did.
    """
    if executor is None:
        for _, text in tasks:
            handle(*execute_case(text))
            bar.update()
        return True
    futures = {executor.submit(execute_case, text): key for key, text in tasks}
    complete, finished = True, False
    try:
        for future in cf.as_completed(list(futures)):
            key = futures.pop(future)  # handled results are not kept in memory
            try:
                handle(*future.result())
            except _INTERRUPTIONS:
                complete = False
            except Exception as exc:  # noqa: BLE001  (remote error outside the case: record it)
                handle(key, "lost", exc)
            bar.update()
            del future
        finished = True
    finally:
        for future in futures:
            future.cancel()
        if owned:
            _stop(executor, wait=finished and complete)
    return complete


def _stop(executor, wait: bool) -> None:
    """Shut an executor down; when stopped early, without waiting for running cases."""
    if wait:
        executor.shutdown(wait=True)
        return
    processes = dict(getattr(executor, "_processes", None) or {})
    if isinstance(executor, cf.ProcessPoolExecutor):
        executor.shutdown(wait=False, cancel_futures=True)
    else:
        executor.shutdown(wait=False)
    for process in processes.values():  # running cases would only be thrown away
        if process.is_alive():
            process.terminate()
