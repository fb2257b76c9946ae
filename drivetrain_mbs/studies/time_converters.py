"""Study arrays of time-domain runs (`simulate`) and the registration of the analysis."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..analyses.erp_history import erp_history
from ..analyses.simulate import simulate
from . import argument_decoders as arguments
from .analysis_registry import register_analysis
from .arrays import Arrays

if TYPE_CHECKING:
    from ..analyses.time_response import TimeResponse


def time_response_arrays(run: TimeResponse) -> Arrays:
    """Statistics of every signal of a run, their histories, and the run's figures.

    Parameters
    ----------
    run : TimeResponse
        A run of `simulate`.

    Returns
    -------
    Arrays
        ``rms``, ``max``, ``mean``, ``peak_to_peak`` over ``signal`` (each in the
        signal's own unit, the ``unit`` coordinate), ``history`` over ``signal`` x
        ``time``, ``seconds_per_step`` (s); with a flexible housing also ``erp``
        (the mean ERP of the exterior surface, W).
    """
    names = list(run.signals)
    stats = {key: np.array([getattr(run, fn)(n) for n in names])
             for key, fn in (("rms", "rms"), ("max", "max"), ("mean", "mean"),
                             ("peak_to_peak", "peak_to_peak"))}
    data = {key: (("signal",), values, "signal unit") for key, values in stats.items()}
    data["history"] = (("signal", "time"), np.array([run.signals[n] for n in names]),
                       "signal unit")
    data["seconds_per_step"] = ((), np.array(run.info.get("seconds_per_step", np.nan)), "s")
    if run.housing_velocity is not None:
        data["erp"] = ((), np.array(erp_history(run).mean), "W")
    coords = {"signal": ("signal", np.array(names, dtype=str), "-"),
              "unit": ("signal", np.array([run.units.get(n, "") for n in names], dtype=str), "-"),
              "time": ("time", np.asarray(run.time, dtype=float), "s")}
    table = ("rms", "max", "peak_to_peak") + (("erp",) if "erp" in data else ())
    return Arrays(data, coords, table)


def register_simulate() -> None:
    """Register `simulate` for studies (arguments: duration, step, housing, discard, ...)."""
    register_analysis("simulate", simulate, time_response_arrays,
                      {"options": arguments.decode_options, "damping": arguments.decode_damping,
                       "stations": arguments.decode_stations},
                      excluded=("operating", "progress"))
