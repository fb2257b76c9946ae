"""Registration of the built-in analyses of studies (imported by `drivetrain_mbs.studies`).

``static``, ``modal``, ``campbell``, ``forced_response``, ``damping_study`` and
``simulate``, in that order (`registered` lists them so), each storing its
result's own ``to_arrays()``. This module sits above the registry and the
analyses, so neither imports the other to register.
"""

from __future__ import annotations

from ..analyses import campbell, damping_study, forced_response, modal, static
from . import argument_decoders as arguments
from .analysis_registry import register_analysis
from .reports import damping_report
from .time_converters import register_simulate


def register_builtins() -> None:
    """Register the built-in analyses (done once, when `drivetrain_mbs.studies` is imported)."""
    damping = {"damping": arguments.decode_damping, "options": arguments.decode_options,
               "stations": arguments.decode_stations}
    options = {"options": arguments.decode_options}
    register_analysis("static", static, None, options,
                      excluded=("operating",))
    register_analysis("modal", modal, None, options, excluded=("operating",))
    register_analysis("campbell", campbell, None, options,
                      sweeps={"speeds": "speed"}, excluded=("operating",))
    register_analysis("forced_response", forced_response, None,
                      damping, sweeps={"speeds": "speed"}, excluded=("operating", "linearization"))
    register_analysis("damping_study", damping_study, None,
                      dict(options, cases=arguments.decode_cases),
                      sweeps={"torques": "torque", "speeds": "speed"}, excluded=("progress",),
                      report=damping_report)
    register_simulate()


register_builtins()
