"""Analyses for the study tests, registered at import (workers import this module).

`interrupting_static` is the real static analysis, except that the case which
claims a marker file first stops in the middle: its worker process sends
itself SIGTERM, or it raises KeyboardInterrupt (a user's Ctrl-C in a serial
run). The marker is claimed (removed) before that, so the rerun of the same
case runs normally.
"""

import os
import signal
import time
from pathlib import Path

from drivetrain_mbs.analyses import static
from drivetrain_mbs.studies import register_analysis
from drivetrain_mbs.studies.converters import static_arrays


def interrupting_static(box, delay: float = 0.0, marker: str | None = None,
                        how: str = "sigterm", after: str | None = None):
    """Static analysis that may stop mid-case (see the module docstring).

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    delay : float, optional
        Seconds to wait before the analysis (s).
    marker : str, optional
        Marker file; whoever removes it first stops.
    how : {"sigterm", "interrupt"}, optional
        SIGTERM to the own process, or KeyboardInterrupt.
    after : str, optional
        A store's case folder: wait (at most 120 s) until it holds a finished case file
        before going on, so "some cases are done" does not depend on the machine's load.

    Returns
    -------
    StaticResult
        The static result.
    """
    time.sleep(delay)
    if after is not None:
        _wait_for_a_case(Path(after))
    if marker is not None:
        try:
            os.remove(marker)
        except FileNotFoundError:
            pass
        else:
            if how == "sigterm":
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(30)  # never returns: the signal ends the process
            raise KeyboardInterrupt
    return static(box)


def _wait_for_a_case(folder: Path, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not any(folder.glob("*.npz")):
        time.sleep(0.05)


register_analysis("interrupting_static", interrupting_static, static_arrays,
                  excluded=("operating",))
