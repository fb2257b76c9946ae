"""Reading signals from a run by name: the duck-typed access the correlation tools share.

A run is anything with ``time`` (s), ``signals`` (name -> samples) and ``units``
(name -> unit): a `TimeResponse`, or measured data read into that form. As in
`TimeResponse`, a bearing's ``"<B>.force"`` means its radial force.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError


def check_run(run: Any, key: str) -> None:
    """Check that an object is a run: increasing ``time``, ``signals`` and ``units``.

    Parameters
    ----------
    run : object
        Candidate run.
    key : str
        Key path for the error message.
    """
    for attr in ("time", "signals", "units"):
        if not hasattr(run, attr):
            raise ModelError(f"must have 'time', 'signals' and 'units' (missing {attr!r})", key)
    time = np.asarray(run.time, dtype=float)
    if time.ndim != 1 or time.size < 2 or not np.all(np.diff(time) > 0):
        raise ModelError("time must be increasing, at least two samples (s)", f"{key}.time")


def samples(run: Any, name: str, key: str) -> np.ndarray:
    """Samples of a named signal.

    Parameters
    ----------
    run : object
        The run.
    name : str
        Signal name; ``"<B>.force"`` falls back to ``"<B>.force.radial"``.
    key : str
        Key path for the error message.

    Returns
    -------
    numpy.ndarray
        The samples (the signal's unit).
    """
    if name in run.signals:
        return np.asarray(run.signals[name], dtype=float)
    if name + ".radial" in run.signals:
        return np.asarray(run.signals[name + ".radial"], dtype=float)
    known = ", ".join(sorted(run.signals)[:8])
    raise ModelError(f"unknown signal {name!r} (for example {known}, ...)", key)


def unit_of(run: Any, name: str) -> str:
    """Unit of a named signal (empty when the run gives none).

    Parameters
    ----------
    run : object
        The run.
    name : str
        Signal name, with the same fallback as `samples`.

    Returns
    -------
    str
        The unit.
    """
    return run.units.get(name, run.units.get(name + ".radial", ""))


def check_labels(labels: Any) -> tuple[str, str]:
    """Check the names of the two compared sides (tables and figures).

    Parameters
    ----------
    labels : object
        Candidate: a tuple of two non-empty strings.

    Returns
    -------
    tuple of str
        The labels.
    """
    if (not isinstance(labels, tuple) or len(labels) != 2
            or not all(isinstance(x, str) and x for x in labels)):
        raise ModelError("must be two non-empty names", "labels")
    return labels
