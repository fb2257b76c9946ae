"""Flank microgeometry: crowning and tip relief as a gap along the line of action.

Each gear of a pair may carry a `ToothModification`; the amounts are the
material removed from the nominal involute flank, measured along the line
of action (normal to the flank), at the places where the standard defines
them:

- flank crowning C_beta: parabolic across the face, C_beta at both face ends,
  g = C_beta (2 z / b)^2, z from the middle of the common face width b;
- arc-like tip relief C_alpha_a from the start diameter d_Ca to the tip: a
  circular arc tangent to the involute at d_Ca that removes C_alpha_a at the
  tip diameter; along the roll length L of the flank,
  g = R - sqrt(R^2 - (L - L_Ca)^2) with R = (dL^2 + C_alpha_a^2) / (2 C_alpha_a),
  dL = L_a - L_Ca;
- profile crowning C_alpha: parabolic over the active profile of this gear in
  this mesh (from the start of active profile to the tip), C_alpha at both ends.

The damping article's Table 2 lists these per gear pair; the example gearbox
gives each gear of a pair the listed amounts (see `drivetrain_mbs.examples.ev_axle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_instance, check_real
from ...errors import ModelError
from .gear import Gear

_AMOUNT = (1e-8, 1e-3)  # plausible modification amounts (m): 0.01 um .. 1 mm


@dataclass(frozen=True)
class ToothModification:
    """Microgeometry of one gear's loaded flanks.

    Parameters
    ----------
    flank_crowning : float, optional
        Flank (lead) crowning C_beta at each face end (m).
    tip_relief : float, optional
        Arc-like tip relief C_alpha_a at the tip (m).
    tip_relief_start : float or None, optional
        Start diameter d_Ca of the tip relief (m); required with a tip relief.
    profile_crowning : float, optional
        Profile crowning C_alpha at both ends of the active profile (m).

    Examples
    --------
    >>> from drivetrain_mbs import ToothModification
    >>> from drivetrain_mbs.units import um
    >>> mod = ToothModification(flank_crowning=8e-6, tip_relief=10e-6, tip_relief_start=69.2e-3)
    >>> round(mod.tip_relief / um, 9)
    10.0
    """

    flank_crowning: float = 0.0
    tip_relief: float = 0.0
    tip_relief_start: float | None = None
    profile_crowning: float = 0.0

    def __post_init__(self) -> None:
        for key in ("flank_crowning", "tip_relief", "profile_crowning"):
            value = check_real(getattr(self, key), key, unit="m", minimum=0.0, plausible=_AMOUNT)
            object.__setattr__(self, key, value)
        if self.tip_relief_start is not None:
            start = check_real(self.tip_relief_start, "tip_relief_start", unit="m",
                               minimum=0.0, strict_minimum=True, plausible=(1e-3, 20.0))
            object.__setattr__(self, "tip_relief_start", start)
        elif self.tip_relief > 0.0:
            raise ModelError("a tip relief needs its start diameter d_Ca", "tip_relief_start")

    @property
    def is_zero(self) -> bool:
        """Whether the flank is the unmodified involute."""
        return self.flank_crowning == 0.0 and self.tip_relief == 0.0 and self.profile_crowning == 0.0


@dataclass(frozen=True)
class PairModifications:
    """Microgeometry of both gears of a pair.

    Parameters
    ----------
    gear_a : ToothModification, optional
        Modifications of gear A.
    gear_b : ToothModification, optional
        Modifications of gear B.
    """

    gear_a: ToothModification = field(default_factory=ToothModification)
    gear_b: ToothModification = field(default_factory=ToothModification)

    def __post_init__(self) -> None:
        for key in ("gear_a", "gear_b"):
            check_instance(getattr(self, key), key, ToothModification, "a ToothModification")


def flank_gap(mod: ToothModification, gear: Gear, roll_length: ArrayLike, axial: ArrayLike,
              active: tuple[float, float], face_width: float) -> np.ndarray:
    """Material removed from one gear's flank at contact points (m).

    Parameters
    ----------
    mod : ToothModification
        The gear's modifications.
    gear : Gear
        The gear.
    roll_length : array_like
        Roll length of the contact points on this gear (m).
    axial : array_like
        Axial position from the middle of the common face width (m).
    active : (float, float)
        Roll lengths of the start of active profile and of the tip in this mesh (m).
    face_width : float
        Common face width b (m).

    Returns
    -------
    numpy.ndarray
        Gap along the line of action (m), >= 0.
    """
    s = np.asarray(roll_length, dtype=float)
    z = np.asarray(axial, dtype=float)
    gap = mod.flank_crowning * (2.0 * z / face_width) ** 2
    if mod.profile_crowning > 0.0:
        mid, half = 0.5 * (active[0] + active[1]), 0.5 * (active[1] - active[0])
        gap = gap + mod.profile_crowning * ((s - mid) / half) ** 2
    if mod.tip_relief > 0.0:
        r_b = gear.base_diameter / 2.0
        start = math.sqrt(max((mod.tip_relief_start / 2.0) ** 2 - r_b ** 2, 0.0))
        length = max(active[1] - start, 1e-12)
        radius = (length ** 2 + mod.tip_relief ** 2) / (2.0 * mod.tip_relief)
        t = np.clip(s - start, 0.0, length)
        gap = gap + radius - np.sqrt(radius ** 2 - t ** 2)
    return gap
