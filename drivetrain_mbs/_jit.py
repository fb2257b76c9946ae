"""Compiled kernels (numba) of the rolling-bearing laws, with a numpy fallback.

Time integration, static solves and linearizations call a bearing law at
every Newton iteration; the law solves each rolling element's equilibrium
under its contact, centrifugal and gyroscopic loads. Written with numpy
arrays over the elements the call costs ~22 us per Newton step of the
elements (array overhead, not arithmetic), 140-220 us for a 16-element
bearing at speed from a cold start. The same algorithm compiled with numba,
one element at a time in scalar arithmetic, takes a few microseconds
(``benchmarks/bearing_speed.py`` measures both in one run).

The kernels are compiled on first use and cached on disk (``cache=True``:
beside the sources, or numba's user cache directory when that is not
writable), so the first call in a fresh installation takes a few seconds
and later processes load the cache. Set ``DRIVETRAIN_MBS_JIT=0`` to use the
vectorised numpy kernels instead (the reference implementation, also used
when numba cannot be imported).
"""

from __future__ import annotations

import functools
import os

ENVIRONMENT = "DRIVETRAIN_MBS_JIT"
"""Environment variable: ``0`` selects the numpy kernels (default: compiled)."""


@functools.cache
def _numba():
    """numba, imported at the first compiled call (0.1 s off ``import drivetrain_mbs``)."""
    try:  # numba is a dependency; the fallback covers platforms without a wheel
        import numba
    except ImportError:  # pragma: no cover
        return None
    return numba


def enabled() -> bool:
    """Whether the bearing laws use the compiled kernels.

    Returns
    -------
    bool
        True when numba imports and ``DRIVETRAIN_MBS_JIT`` is not ``0``.
    """
    return os.environ.get(ENVIRONMENT, "1").strip() != "0" and _numba() is not None


def njit(function):
    """Compile a kernel in nopython mode, cached on disk (identity without numba).

    Parameters
    ----------
    function : callable
        Scalar-loop kernel.

    Returns
    -------
    callable
        The compiled kernel (compiled lazily, at its first call).
    """
    numba = _numba()
    if numba is None:  # pragma: no cover
        return function
    return numba.njit(cache=True, nogil=True)(function)
