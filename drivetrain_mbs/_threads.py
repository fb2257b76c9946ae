"""BLAS threads of the small dense problems of gearbox analyses.

A gearbox model has a few hundred coordinates: its eigen-solves and harmonic
solves are far too small for BLAS threads to pay, and on a busy 2-core machine
OpenBLAS's default threads made ``dm.modal`` of the EV example 2-10x slower
(0.4-0.8 s on one thread against 1.5-4.4 s with two, measured with a study
running beside it). The public analyses therefore run on one BLAS thread
(`single_blas`); ``DRIVETRAIN_MBS_BLAS_THREADS`` sets another count, 0 leaves
the library default. Housing reductions (large sparse problems) are not
limited.
"""

from __future__ import annotations

import functools
import os
import threading

ENVIRONMENT = "DRIVETRAIN_MBS_BLAS_THREADS"
"""Environment variable with the BLAS threads of the analyses (default 1; 0: library default)."""


class ThreadLimit:
    """BLAS thread limit while any case (or study run) of this process runs.

    The limit is process-wide, so cases running in threads of one process
    share it: the first to start sets it, the last to finish restores the
    library default (entering and leaving per thread would undo each other).
    Measured with the bundled OpenBLAS: a limit set inside a thread does not
    reach that thread's BLAS calls (a 400x400 product 5x slower), one set in
    the main thread does; so `Study.run` sets it around the whole run, and
    worker processes (whose cases run in their main thread, or under Dask's
    ``OPENBLAS_NUM_THREADS=1``) set it per case.

    Parameters
    ----------
    threads : int
        BLAS threads; 0 leaves the limit alone (-).
    """

    _lock = threading.Lock()
    _active = 0
    _limiter = None

    def __init__(self, threads: int) -> None:
        self.threads = threads

    def __enter__(self):
        if self.threads:
            with ThreadLimit._lock:
                if ThreadLimit._active == 0:
                    from threadpoolctl import threadpool_limits
                    ThreadLimit._limiter = threadpool_limits(limits=self.threads)
                ThreadLimit._active += 1
        return self

    def __exit__(self, *exc) -> None:
        if self.threads:
            with ThreadLimit._lock:
                ThreadLimit._active -= 1
                if ThreadLimit._active == 0:
                    ThreadLimit._limiter.restore_original_limits()
                    ThreadLimit._limiter = None


def analysis_threads() -> int:
    """BLAS threads the analyses use: ``DRIVETRAIN_MBS_BLAS_THREADS``, default 1 (-)."""
    value = os.environ.get(ENVIRONMENT, "1").strip()
    try:
        return max(int(value), 0)
    except ValueError:
        return 1


def single_blas(function):
    """Run an analysis under the `analysis_threads` BLAS limit (nested calls share it).

    Parameters
    ----------
    function : callable
        The analysis.

    Returns
    -------
    callable
        The same function, limited.
    """
    @functools.wraps(function)
    def limited(*args, **kwargs):
        with ThreadLimit(analysis_threads()):
            return function(*args, **kwargs)
    return limited
