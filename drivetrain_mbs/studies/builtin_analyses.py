"""Registration of the built-in analyses of studies (imported by `drivetrain_mbs.studies`).

``static``, ``modal``, ``campbell``, ``forced_response``, ``damping_study``,
``simulate`` and ``housing_effect``, in that order (`registered` lists them so), each storing its
result's own ``to_arrays()``. This module sits above the registry and the
analyses, so neither imports the other to register.
"""

from __future__ import annotations

from ..analyses import campbell, damping_study, forced_response, modal, static
from ..analyses.housing_effect import housing_effect
from . import argument_decoders as arguments
from .analysis_registry import register_analysis
from .housing_effect_report import housing_effect_report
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
    register_analysis("housing_effect", housing_effect, None,
                      {"damping": arguments.decode_damping}, sweeps={"speeds": "speed"},
                      excluded=("operating",), report=housing_effect_report)


register_builtins()
