"""SI unit constants.

Every quantity inside drivetrain_mbs and housing_models is SI: metre, kilogram, second, newton,
radian, pascal. These constants let a model read like an engineering drawing
and convert results back for display::

    from drivetrain_base.units import mm, deg, rpm
    normal_module = 2.5 * mm          # 0.0025 m
    speed = 2742 * rpm                # 287.1 rad/s
    print(speed / rpm)                # back to rev/min

Multiply to enter a value, divide to read it in that unit.
"""

from math import pi

# length [m]
m: float = 1.0
"""metre (m)."""
cm: float = 1e-2
"""centimetre (m)."""
mm: float = 1e-3
"""millimetre (m)."""
um: float = 1e-6
"""micrometre (m)."""
inch: float = 25.4e-3
"""inch (m)."""

# angle [rad]
rad: float = 1.0
"""radian (rad)."""
deg: float = pi / 180.0
"""degree (rad)."""

# time [s] and frequency [Hz]
s: float = 1.0
"""second (s)."""
ms: float = 1e-3
"""millisecond (s)."""
us: float = 1e-6
"""microsecond (s)."""
Hz: float = 1.0
"""hertz (1/s)."""
kHz: float = 1e3
"""kilohertz (1/s)."""

# rotational speed [rad/s]
rpm: float = 2.0 * pi / 60.0
"""revolution per minute (rad/s)."""

# mass [kg]
kg: float = 1.0
"""kilogram (kg)."""
g: float = 1e-3
"""gram (kg)."""

# force [N], torque [N m]
N: float = 1.0
"""newton (N)."""
kN: float = 1e3
"""kilonewton (N)."""
Nm: float = 1.0
"""newton metre (N m)."""

# pressure, stress, elastic modulus [Pa]
Pa: float = 1.0
"""pascal (Pa)."""
MPa: float = 1e6
"""megapascal (Pa)."""
GPa: float = 1e9
"""gigapascal (Pa)."""

__all__ = [
    "m", "cm", "mm", "um", "inch", "rad", "deg", "s", "ms", "us", "Hz", "kHz",
    "rpm", "kg", "g", "N", "kN", "Nm", "Pa", "MPa", "GPa",
]
