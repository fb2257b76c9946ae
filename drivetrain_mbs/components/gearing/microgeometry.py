"""Flank microgeometry: crowning, slopes and reliefs as a gap along the line of action.

Each gear of a pair may carry a `ToothModification`; the amounts are the
material removed from the nominal involute flank, measured along the line
of action (normal to the flank), at the places where the standard defines
them (ISO 21771:2007 clause 7 names them; the signs of the slopes are this
library's, defined by position, below):

- flank crowning C_beta: parabolic across the face, C_beta at both face ends,
  g = C_beta (2 z / b)^2, z from the middle of the common face width b;
- helix-angle modification (helix slope) f_Hbeta: linear across the face,
  turning the flank about the face middle, g = f_Hbeta z / b: a positive value
  removes f_Hbeta / 2 at the +b/2 end and adds as much at the -b/2 end. It is
  signed like `Misalignment.in_plane` F_beta_x, whose gap is -F_beta_x z / b:
  f_Hbeta = F_beta_x (on either gear, or shared between them) cancels the
  misalignment exactly. (ISO 21771 signs f_Hbeta by the helix angle, which
  depends on the hand and the flank; here only the face position counts.)
- end relief C_I, C_II over the lengths b_I, b_II at the face ends z = -b/2
  and z = +b/2: linear, g = C_I (1 - t / b_I) for the distance t < b_I from
  the end, or arc-like, the circular arc tangent to the flank at the start of
  the relief through C_I at the end;
- arc-like tip relief C_alpha_a from the start diameter d_Ca to the tip: a
  circular arc tangent to the involute at d_Ca that removes C_alpha_a at the
  tip diameter; along the roll length L of the flank,
  g = R - sqrt(R^2 - (L - L_Ca)^2) with R = (dL^2 + C_alpha_a^2) / (2 C_alpha_a),
  dL = L_a - L_Ca;
- profile crowning C_alpha: parabolic over the active profile of this gear in
  this mesh (from the start of active profile to the tip), C_alpha at both ends;
- profile slope f_Halpha: linear over the active profile, turning the profile
  about its middle, g = f_Halpha (L - L_m) / (L_a - L_f): a positive value
  removes f_Halpha / 2 at the tip and adds as much at the start of active profile.

A slope turns the flank about the middle of the face or profile, so it adds no
mean gap: the mean approach of a fully loaded flank stays as it was (a slope
made by removing material from one end only differs by a constant, which moves
the transmission error's mean, not the load sharing). The gaps of both gears
add; a negative gap (material added by a slope) is allowed.

The damping article's Table 2 lists crowning and reliefs per gear pair; the
example gearbox gives each gear of a pair the listed amounts (see
`drivetrain_mbs.examples.ev_axle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_choice, check_instance, check_real, check_sequence
from ...choices import ReliefShape, values
from ...errors import ModelError
from .gear import Gear

_AMOUNT = (1e-8, 1e-3)  # plausible modification amounts (m): 0.01 um .. 1 mm
_LENGTH = (1e-5, 1.0)  # plausible end-relief lengths (m): 0.01 mm .. 1 m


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
    helix_slope : float, optional
        Helix-angle modification f_Hbeta (m), signed: the gap f_Hbeta z / b
        (positive relieves the +b/2 face end; f_Hbeta = F_beta_x compensates
        a `Misalignment`).
    end_relief : (float, float), optional
        End relief amounts (C_I, C_II) at the face ends z = -b/2 and +b/2 (m).
    end_relief_length : (float, float), optional
        Lengths (b_I, b_II) of the end reliefs from each face end (m); > 0
        where the amount is, and together at most the face width.
    end_relief_shape : {"linear", "arc"}, optional
        Straight end relief, or the circular arc tangent to the flank at its start.
    profile_slope : float, optional
        Profile slope f_Halpha (m), signed: positive removes f_Halpha / 2 at the
        tip and adds as much at the start of active profile.

    Examples
    --------
    >>> from drivetrain_mbs import ToothModification
    >>> from drivetrain_mbs.units import um
    >>> mod = ToothModification(flank_crowning=8e-6, tip_relief=10e-6, tip_relief_start=69.2e-3)
    >>> round(mod.tip_relief / um, 9)
    10.0
    >>> ToothModification(end_relief=(5 * um, 0.0), end_relief_length=(3e-3, 0.0)).is_zero
    False
    """

    flank_crowning: float = 0.0
    tip_relief: float = 0.0
    tip_relief_start: float | None = None
    profile_crowning: float = 0.0
    helix_slope: float = 0.0
    end_relief: tuple[float, float] = (0.0, 0.0)
    end_relief_length: tuple[float, float] = (0.0, 0.0)
    end_relief_shape: ReliefShape = "linear"
    profile_slope: float = 0.0

    def __post_init__(self) -> None:
        for key in ("flank_crowning", "tip_relief", "profile_crowning"):
            value = check_real(getattr(self, key), key, unit="m", minimum=0.0, plausible=_AMOUNT)
            object.__setattr__(self, key, value)
        for key in ("helix_slope", "profile_slope"):
            object.__setattr__(self, key, check_real(getattr(self, key), key, unit="m",
                                                     plausible=_AMOUNT))
        if self.tip_relief_start is not None:
            start = check_real(self.tip_relief_start, "tip_relief_start", unit="m",
                               minimum=0.0, strict_minimum=True, plausible=(1e-3, 20.0))
            object.__setattr__(self, "tip_relief_start", start)
        elif self.tip_relief > 0.0:
            raise ModelError("a tip relief needs its start diameter d_Ca", "tip_relief_start")
        self._check_end_relief()

    def _check_end_relief(self) -> None:
        amounts = _pair_of(self.end_relief, "end_relief", _AMOUNT)
        lengths = _pair_of(self.end_relief_length, "end_relief_length", _LENGTH)
        for i, (amount, length) in enumerate(zip(amounts, lengths)):
            if amount > 0.0 and length == 0.0:
                raise ModelError("an end relief needs its length from the face end",
                                 f"end_relief_length[{i}]")
        check_choice(self.end_relief_shape, "end_relief_shape", values(ReliefShape))
        object.__setattr__(self, "end_relief", amounts)
        object.__setattr__(self, "end_relief_length", lengths)

    @property
    def is_zero(self) -> bool:
        """Whether the flank is the unmodified involute."""
        return (self.flank_crowning == 0.0 and self.tip_relief == 0.0
                and self.profile_crowning == 0.0 and self.helix_slope == 0.0
                and self.profile_slope == 0.0 and not any(self.end_relief))


def _pair_of(value, path: str, plausible: tuple[float, float]) -> tuple[float, float]:
    """Two non-negative lengths in metres, one per face end."""
    items = check_sequence(value, path)
    if len(items) != 2:
        raise ModelError(f"needs two values, one per face end (-b/2, +b/2), got {len(items)}",
                         path)
    return tuple(check_real(v, f"{path}[{i}]", unit="m", minimum=0.0, plausible=plausible)
                 for i, v in enumerate(items))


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
        Gap along the line of action (m); >= 0 without slopes (a slope adds
        material on one side of the middle).
    """
    s = np.asarray(roll_length, dtype=float)
    z = np.asarray(axial, dtype=float)
    gap = mod.flank_crowning * (2.0 * z / face_width) ** 2 + mod.helix_slope * z / face_width
    gap = gap + _end_relief_gap(mod, z, face_width)
    mid, span = 0.5 * (active[0] + active[1]), active[1] - active[0]
    if mod.profile_crowning > 0.0:
        gap = gap + mod.profile_crowning * ((s - mid) / (0.5 * span)) ** 2
    if mod.profile_slope != 0.0:
        gap = gap + mod.profile_slope * (s - mid) / span
    if mod.tip_relief > 0.0:
        r_b = gear.base_diameter / 2.0
        start = math.sqrt(max((mod.tip_relief_start / 2.0) ** 2 - r_b ** 2, 0.0))
        length = max(active[1] - start, 1e-12)
        gap = gap + arc_relief(s - start, length, mod.tip_relief)
    return gap


def arc_relief(distance: ArrayLike, length: float, amount: float) -> np.ndarray:
    """Arc-like relief: the circular arc tangent at its start through ``amount`` at ``length``.

    Parameters
    ----------
    distance : array_like
        Distance from the start of the relief towards its end (m); clipped to
        0 .. ``length`` (no relief before the start, the amount beyond the end).
    length : float
        Length of the relief (m), > 0.
    amount : float
        Material removed at the end of the relief (m), > 0.

    Returns
    -------
    numpy.ndarray
        R - sqrt(R^2 - t^2), R = (length^2 + amount^2) / (2 amount) (m).
    """
    radius = (length ** 2 + amount ** 2) / (2.0 * amount)
    t = np.clip(np.asarray(distance, dtype=float), 0.0, length)
    return radius - np.sqrt(radius ** 2 - t ** 2)


def _end_relief_gap(mod: ToothModification, z: np.ndarray, face_width: float) -> np.ndarray:
    """End reliefs at z = -b/2 (index 0) and +b/2 (index 1), linear or arc-like."""
    gap = np.zeros_like(z)
    for amount, length, into in zip(mod.end_relief, mod.end_relief_length, (z, -z)):
        if amount == 0.0:
            continue
        distance = length - (into + 0.5 * face_width)  # from the relief's start towards the end
        if mod.end_relief_shape == "linear":
            gap = gap + amount * np.clip(distance / length, 0.0, 1.0)
        else:
            gap = gap + arc_relief(distance, length, amount)
    return gap
