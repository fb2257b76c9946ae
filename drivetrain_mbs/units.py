"""SI unit constants (public re-export of `drivetrain_base.units`).

Every quantity inside drivetrain_mbs is SI: metre, kilogram, second, newton,
radian, pascal. These constants let a model read like an engineering drawing
and convert results back for display::

    from drivetrain_mbs.units import mm, deg, rpm
    normal_module = 2.5 * mm          # 0.0025 m
    speed = 2742 * rpm                # 287.1 rad/s
    print(speed / rpm)                # back to rev/min

Multiply to enter a value, divide to read it in that unit. The constants are
defined once, in the shared base package, for drivetrain_mbs and housing_models.
"""

from drivetrain_base.units import (GPa, Hz, MPa, N, Nm, Pa, cm, deg, g, inch, kg, kHz, kN, m, mm,
                                   ms, rad, rpm, s, um, us)

__all__ = [
    "m", "cm", "mm", "um", "inch", "rad", "deg", "s", "ms", "us", "Hz", "kHz",
    "rpm", "kg", "g", "N", "kN", "Nm", "Pa", "MPa", "GPa",
]
