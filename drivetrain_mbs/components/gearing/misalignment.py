"""Mesh misalignment as a gap across the face width.

ISO 6336-1 (2019), 3.2 and annex E, describes the misalignment of a gear pair by
the equivalent mesh misalignment F_beta_x: the difference of the separation of
the flanks between the two ends of the face width, in the plane of action,
before load (from manufacturing, f_ma, and from the deflection of shafts,
bearings and housing, f_sh). Here it is a signed linear gap along the line of
action,

    g(z) = -F_beta_x z / b,

with z from the middle of the common face width b (positive towards the face end
at +b/2 of `MeshGrid.axial`): a positive F_beta_x closes the gap at the +b/2 end,
so that end carries more load. The gap has zero mean over the face, so a
misalignment leaves the mean approach of a fully loaded face unchanged.

The component across the plane of action (f_beta_y) turns a flank about the
line of action; it changes the separation only to second order and is carried
for reporting, not in the gap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_real

_PLAUSIBLE = (0.0, 1e-3)  # at most 1 mm over the face (a computed value may be tiny)


@dataclass(frozen=True)
class Misalignment:
    """Equivalent misalignment of a gear pair over its face width.

    Parameters
    ----------
    in_plane : float
        F_beta_x (m): difference of the flank separation between the face ends
        in the plane of action; positive loads the +b/2 face end more.
    across_plane : float, optional
        f_beta_y (m): the same across the plane of action; reported, not part
        of the gap (second order).

    Examples
    --------
    >>> from drivetrain_mbs.components.gearing.misalignment import Misalignment
    >>> m = Misalignment(in_plane=20e-6)
    >>> float(m.gap([-0.01, 0.0, 0.01], face_width=0.02)[0]) * 1e6
    10.0
    """

    in_plane: float
    across_plane: float = 0.0

    def __post_init__(self) -> None:
        for key in ("in_plane", "across_plane"):
            value = check_real(getattr(self, key), key, unit="m", plausible=_PLAUSIBLE)
            object.__setattr__(self, key, value)

    @property
    def is_zero(self) -> bool:
        """Whether the pair is aligned in the plane of action."""
        return self.in_plane == 0.0

    def gap(self, axial: ArrayLike, face_width: float) -> np.ndarray:
        """Gap along the line of action at axial positions (m).

        Parameters
        ----------
        axial : array_like
            Position from the middle of the common face width (m).
        face_width : float
            Common face width b (m).

        Returns
        -------
        numpy.ndarray
            -F_beta_x z / b (m), zero mean over the face.
        """
        return -self.in_plane * np.asarray(axial, dtype=float) / face_width
