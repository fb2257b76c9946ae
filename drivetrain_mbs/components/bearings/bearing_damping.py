"""Viscous bearing damping with translational and rotational components."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drivetrain_base.validation import check_vector
from ...errors import ModelError

_DAMPING_PRESETS = {
    # The damping article, Table 5: translational (N s/m), rotational (N m s/rad).
    "D1": (0.1, 0.01),
    "D2": (1.0, 0.1),
    "D3": (5.0, 0.5),
    "D4": (10.0, 1.0),
}


@dataclass(frozen=True)
class BearingDamping:
    """Viscous bearing damping with translational and rotational components.

    Parameters
    ----------
    translational : (float, float, float)
        Damping c_ux, c_uy, c_uz along the bearing x, y, z axes (N s/m).
    rotational : (float, float, float), optional
        Damping c_rx, c_ry, c_rz about the bearing axes (N m s/rad).

    Examples
    --------
    >>> from drivetrain_mbs import BearingDamping
    >>> BearingDamping.preset("D3").translational
    (5.0, 5.0, 5.0)
    """

    translational: tuple[float, float, float]
    rotational: tuple[float, float, float] = (0.0, 0.0, 0.0)

    PRESETS: ClassVar[tuple[str, ...]] = tuple(_DAMPING_PRESETS)

    def __post_init__(self) -> None:
        for key, unit in (("translational", "N s/m"), ("rotational", "N m s/rad")):
            vec = check_vector(getattr(self, key), key, unit=unit)
            if min(vec) < 0.0:
                raise ModelError("damping coefficients must be >= 0", key)
            object.__setattr__(self, key, vec)

    @classmethod
    def preset(cls, name: str) -> "BearingDamping":
        """One of the damping article's bearing damping cases D1-D4 (its Table 5).

        Parameters
        ----------
        name : {"D1", "D2", "D3", "D4"}
            Case name.

        Returns
        -------
        BearingDamping
            The same coefficient on all three axes of each kind.
        """
        if name not in _DAMPING_PRESETS:
            raise ModelError(f"unknown damping preset {name!r}; known: "
                             f"{', '.join(_DAMPING_PRESETS)}", "damping")
        c_u, c_r = _DAMPING_PRESETS[name]
        return cls((c_u,) * 3, (c_r,) * 3)

    def matrix(self) -> np.ndarray:
        """Damping matrix in the bearing frame (x, y, z, rot x, rot y, rot z).

        Returns
        -------
        numpy.ndarray, shape (6, 6)
            Diagonal matrix (N s/m and N m s/rad).
        """
        return np.diag(self.translational + self.rotational)
