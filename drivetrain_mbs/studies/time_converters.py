"""Registration of the time-domain analysis (`simulate`) for studies.

A run's arrays are its own ``TimeResponse.to_arrays()`` (the result
protocol); `time_response_arrays` is that method, for code that converts a
run outside a study.
"""

from __future__ import annotations

from ..analyses.simulate import simulate
from ..analyses.time_response import TimeResponse
from . import argument_decoders as arguments
from .analysis_registry import register_analysis

time_response_arrays = TimeResponse.to_arrays


def register_simulate() -> None:
    """Register `simulate` for studies (arguments: duration, step, housing, discard, ...)."""
    register_analysis("simulate", simulate, None,
                      {"options": arguments.decode_options, "damping": arguments.decode_damping,
                       "stations": arguments.decode_stations},
                      excluded=("operating", "progress"))
