"""A bearing law in series with the housing's compliance at its bore.

The housing-coupling paper's "comprehensive stiffness": the support seen by the
shaft is the bearing in series with the housing at the bearing point. With
the bearing deformation d (inner ring relative to the outer ring), the bore
motion u_h and the journal motion u = d + u_h, the bearing reaction on the
inner ring F(d) loads the housing with -F, so u_h = -C F(d) with C the bore
compliance (`ReducedHousing.bore_compliance`). The series law therefore maps u
to F(d) where d solves

    d - C F(d) = u,

by Newton's method (exact for any bearing law, one step for a linear one);
its tangent is K_s = K (I + C K)^-1 with K the law's tangent at d. Load and
speed enter through the law itself, so the series stiffness follows them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_instance
from ...errors import ModelError, SolverError
from .bearing import BearingStiffness, is_constant
from .compact_bearing import CompactStiffness


@dataclass(frozen=True, eq=False)
class SeriesStiffness(BearingStiffness):
    """A bearing law in series with a (housing) compliance.

    Parameters
    ----------
    law : BearingStiffness
        The bearing's own law.
    compliance : array_like, shape (5, 5)
        Compliance of the support at the bearing in the bearing frame, (x, y, z,
        rot x, rot y) (m/N, m/(N m), rad/N, rad/(N m)); symmetric positive
        semi-definite.

    Examples
    --------
    >>> import numpy as np
    >>> from drivetrain_mbs import ConstantStiffness
    >>> law = SeriesStiffness(ConstantStiffness(radial=1e8), np.eye(5) * 1e-8)
    >>> float(round(law.stiffness_matrix(np.zeros(5))[0, 0] / 1e8, 3))  # 1e8, 1e8 in series
    0.5
    """

    kind: ClassVar[str] = "series"
    law: BearingStiffness
    compliance: np.ndarray

    def __post_init__(self) -> None:
        check_instance(self.law, "law", BearingStiffness, "a bearing stiffness law")
        c = np.asarray(self.compliance, dtype=float)
        if c.shape != (5, 5) or not np.all(np.isfinite(c)):
            raise ModelError(f"must be a finite 5x5 matrix, got shape {c.shape}", "compliance")
        scale = max(np.abs(c).max(), 1e-300)
        if np.abs(c - c.T).max() > 1e-8 * scale:
            raise ModelError("must be symmetric", "compliance")
        if np.linalg.eigvalsh(0.5 * (c + c.T)).min() < -1e-9 * scale:
            raise ModelError("must be positive semi-definite", "compliance")
        object.__setattr__(self, "compliance", 0.5 * (c + c.T))

    @property
    def carries_axial_load(self) -> bool:
        """Whether the bearing law has axial stiffness."""
        return self.law.carries_axial_load

    @property
    def carries_moment(self) -> bool:
        """Whether the bearing law has tilting stiffness."""
        return self.law.carries_moment

    def deformation(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Bearing deformation d for a journal displacement u (d - C F(d) = u).

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Journal displacement relative to the rigid housing position (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            d (m, rad).
        """
        u = np.asarray(displacement, dtype=float)
        c = self.compliance
        d = np.linalg.solve(np.eye(5) + c @ self.law.stiffness_matrix(u, speed), u)
        scale = max(np.abs(u).max(), 1e-12)
        for _ in range(50):
            r = d - c @ self.law.forces(d, speed) - u
            if np.abs(r).max() <= 1e-12 * scale:
                return d
            d = d - np.linalg.solve(np.eye(5) + c @ self.law.stiffness_matrix(d, speed), r)
        raise SolverError("series bearing/housing deformation did not converge", cause="series")

    def forces(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Reaction on the inner ring for a journal displacement.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Journal displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            (F_x, F_y, F_z, M_x, M_y) (N, N m).
        """
        return self.law.forces(self.deformation(displacement, speed), speed)

    def stiffness_matrix(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Series tangent K (I + C K)^-1 at a journal displacement.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Journal displacement (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5, 5)
            Stiffness (N/m, N/rad, N m/m, N m/rad).
        """
        k = self.law.stiffness_matrix(self.deformation(displacement, speed), speed)
        return series_tangent(k, self.compliance)

    def displacement_for_load(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Journal displacement carrying an external load: the bearing's plus the housing's.

        Parameters
        ----------
        load : array_like, shape (5,)
            External load on the inner ring (N, N m).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            u = d(load) + C load (m, rad).
        """
        load = np.asarray(load, dtype=float)
        return self.law.displacement_for_load(load, speed) + self.compliance @ load

    def compact(self, speed: float = 0.0, displacement: ArrayLike | None = None,
                **kwargs: Any) -> CompactStiffness:
        """Native form for time integration: exact for a linear bearing law, else its tangent.

        The series law solves d - C F(d) = u, which no closed-form connector
        expression can. A linear (constant) bearing law in series with the
        compliance is linear, K (I + C K)^-1, and the compact form is exact; a
        nonlinear law is linearized at ``displacement`` (force and tangent
        exact there; `compact_error` reports the error elsewhere).

        Parameters
        ----------
        speed : float, optional
            Speed (rad/s).
        displacement : array_like, shape (5,), optional
            Journal displacement to linearize at (m, rad); default zero.
        **kwargs : any
            Ignored.

        Returns
        -------
        CompactStiffness
            Linear law (matrix, offset, origin).
        """
        u0 = np.zeros(5) if displacement is None else np.asarray(displacement, dtype=float)
        if is_constant(self.law):  # linear: exact at any displacement
            u0 = np.zeros(5)
        k = self.stiffness_matrix(u0, speed)
        return CompactStiffness(matrix=tuple(tuple(float(v) for v in row) for row in k),
                                offset=tuple(float(v) for v in self.forces(u0, speed)),
                                origin=tuple(float(v) for v in u0), speed=float(speed))


def series_tangent(stiffness: ArrayLike, compliance: ArrayLike) -> np.ndarray:
    """Tangent of a bearing in series with a compliance, K (I + C K)^-1 (symmetrized).

    Parameters
    ----------
    stiffness : array_like, shape (5, 5)
        The bearing law's tangent K at its deformation (N/m, N/rad, N m/m, N m/rad).
    compliance : array_like, shape (5, 5)
        Compliance C of the support at the bearing (m/N, m/(N m), rad/N, rad/(N m)).

    Returns
    -------
    numpy.ndarray, shape (5, 5)
        The comprehensive stiffness; directions the bearing does not carry stay free.
    """
    k = np.asarray(stiffness, dtype=float)
    out = k @ np.linalg.inv(np.eye(5) + np.asarray(compliance, dtype=float) @ k)
    out = 0.5 * (out + out.T)
    free = ~np.any(k, axis=1)            # directions the bearing does not carry stay free
    out[free, :] = 0.0
    out[:, free] = 0.0
    return out
