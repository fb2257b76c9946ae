"""Manufacturing deviations of one gear: pitch deviations and eccentricity (runout).

Pitch deviations follow the definitions of ISO 1328-1:2013: the cumulative pitch
deviation F_p,k of tooth k is the deviation of its flank from its nominal
position along the reference circle arc in the transverse plane, positive when
the flank lies ahead of it in the gear's driving sense; the single pitch
deviation is f_p,k = F_p,k - F_p,k-1 and the total cumulative pitch deviation F_p
the range of the F_p,k. Three forms, summed when several are given:

- ``single_pitch`` f_pt on tooth ``single_pitch_tooth``: that flank alone is
  displaced (its two adjacent pitches deviate by +f_pt and -f_pt, F_p = f_pt);
- ``cumulative_pitch`` F_p: a once-per-revolution sinusoid
  F_p,k = F_p / 2 sin(2 pi k / z + ``cumulative_pitch_phase``), the pattern an
  eccentric set-up of the cutting leaves;
- ``pitch_deviations``: measured F_p,k of every tooth (length z).

Tooth 0 is the tooth in the tooth pair that enters contact in the middle
transverse section at mesh angle 0 (`mesh_contact`), tooth k the k-th to enter
after it. A deviation common to all teeth is a rotation and is removed.

The eccentricity e is the distance of the toothing's axis from the axis of
rotation; the radial runout a ball probe measures is F_r = 2 e (ISO/TR
10064-2:1996, runout). Its phase is the angle of the offset at mesh angle 0,
from the direction towards the mating gear's axis, measured in the gear's
driving sense (each mesh of a gear uses its own centre line).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_int, check_real, check_sequence
from ...errors import ModelError

_PLAUSIBLE = (1e-9, 1e-3)  # a deviation of more than 1 mm is a unit error


@dataclass(frozen=True)
class GearErrors:
    """Pitch deviations and eccentricity of one gear (see the module text).

    Parameters
    ----------
    single_pitch : float, optional
        Single pitch deviation f_pt of one tooth (m), signed.
    single_pitch_tooth : int, optional
        The tooth carrying it (-), 0 <= k < z.
    cumulative_pitch : float, optional
        Total cumulative pitch deviation F_p (m), >= 0, of a
        once-per-revolution sinusoidal pattern.
    cumulative_pitch_phase : float, optional
        Phase of that sinusoid at tooth 0 (rad).
    pitch_deviations : sequence of float, optional
        Measured cumulative pitch deviations F_p,k, one per tooth (m).
    eccentricity : float, optional
        Eccentricity e of the toothing (m), >= 0; the runout is 2 e.
    eccentricity_phase : float, optional
        Angle (rad) of the offset at mesh angle 0 from the direction towards
        the mating gear, in the driving sense.

    Examples
    --------
    >>> from drivetrain_mbs.components.gearing.gear_errors import GearErrors
    >>> GearErrors(eccentricity=10e-6).runout * 1e6
    20.0
    """

    single_pitch: float = 0.0
    single_pitch_tooth: int = 0
    cumulative_pitch: float = 0.0
    cumulative_pitch_phase: float = 0.0
    pitch_deviations: tuple = ()
    eccentricity: float = 0.0
    eccentricity_phase: float = 0.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "single_pitch", check_real(self.single_pitch, "single_pitch", unit="m",
                                              plausible=_PLAUSIBLE))
        set_(self, "single_pitch_tooth", check_int(self.single_pitch_tooth,
                                                   "single_pitch_tooth", minimum=0))
        for key in ("cumulative_pitch", "eccentricity"):
            set_(self, key, check_real(getattr(self, key), key, unit="m", minimum=0.0,
                                       plausible=_PLAUSIBLE))
        for key in ("cumulative_pitch_phase", "eccentricity_phase"):
            set_(self, key, check_real(getattr(self, key), key, unit="rad"))
        values = check_sequence(self.pitch_deviations, "pitch_deviations")
        set_(self, "pitch_deviations", tuple(
            check_real(v, f"pitch_deviations[{i}]", unit="m", plausible=_PLAUSIBLE)
            for i, v in enumerate(values)))

    @property
    def runout(self) -> float:
        """Radial runout F_r = 2 e (m)."""
        return 2.0 * self.eccentricity

    @property
    def has_pitch(self) -> bool:
        """Whether any pitch deviation is given."""
        return bool(self.single_pitch or self.cumulative_pitch or any(self.pitch_deviations))

    @property
    def is_zero(self) -> bool:
        """Whether the gear is free of deviations."""
        return not (self.has_pitch or self.eccentricity)

    def check_teeth(self, teeth: int, base: str) -> None:
        """Checks against the gear's number of teeth.

        Parameters
        ----------
        teeth : int
            Number of teeth z (-).
        base : str
            Key path of the errors table, e.g. ``"gears.G1.errors"``.

        Raises
        ------
        ModelError
            A measured list whose length is not z, or a tooth index >= z.
        """
        if self.pitch_deviations and len(self.pitch_deviations) != teeth:
            raise ModelError(f"needs one deviation per tooth: {teeth} values, got "
                             f"{len(self.pitch_deviations)}", f"{base}.pitch_deviations")
        if self.single_pitch_tooth >= teeth:
            raise ModelError(f"tooth {self.single_pitch_tooth} does not exist on a gear of "
                             f"{teeth} teeth (0 to {teeth - 1})", f"{base}.single_pitch_tooth")

    def cumulative(self, teeth: int) -> np.ndarray:
        """Cumulative pitch deviation F_p,k of every tooth, common part removed (m).

        Parameters
        ----------
        teeth : int
            Number of teeth z (-).

        Returns
        -------
        numpy.ndarray, shape (z,)
            The sum of the given forms, zero mean (m).
        """
        k = np.arange(teeth)
        out = 0.5 * self.cumulative_pitch * np.sin(2.0 * math.pi * k / teeth
                                                   + self.cumulative_pitch_phase)
        out[self.single_pitch_tooth % teeth] += self.single_pitch
        if self.pitch_deviations:
            out = out + np.asarray(self.pitch_deviations, dtype=float)
        return out - out.mean()
