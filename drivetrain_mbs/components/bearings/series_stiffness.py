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

from ... import _jit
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
        object.__setattr__(self, "_last", {})  # warm start of the compiled series solve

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
        return self.forces_and_stiffness(displacement, speed, deformation=True)[2]

    def forces_and_stiffness(self, displacement: ArrayLike, speed: float = 0.0, *,
                             deformation: bool = False) -> tuple:
        """Reaction and series tangent in one series solve.

        A rolling-bearing law with compiled kernels (`RollingBearing.compiled_law`)
        is solved in one compiled call (`series_jit`), warm-started from the
        previous call at the same speed; any other law by `reference_deformation`.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Journal displacement (m, rad).
        speed : float, optional
            Shaft speed (rad/s).
        deformation : bool, optional
            Also return the bearing deformation d.

        Returns
        -------
        tuple
            Forces (5,) (N, N m) and the series tangent (5, 5), and d (5,) (m, rad)
            with ``deformation``.
        """
        u = np.asarray(displacement, dtype=float)
        solved = self._compiled(u, float(speed), linearization=False)
        if solved is None:
            d = reference_deformation(self.law, self.compliance, u, speed)
            forces, k = self.law.forces(d, speed), self.law.stiffness_matrix(d, speed)
            tangent = series_tangent(k, self.compliance)
        else:
            forces, tangent, d, _ = solved
        return (forces, tangent, d) if deformation else (forces, tangent)

    def linearization(self, displacement: ArrayLike, speed: float = 0.0) -> tuple:
        """The law linearized about a displacement, as a linear spring K_s (u' - o).

        K_s (u' - o) = K_s (u' - u) - F(u) is minus the linearized reaction (the
        connector's sign), so o = u + K_s^+ F(u) on the directions the law carries.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Journal displacement u (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        tuple
            Forces F(u) (5,) (N, N m), series tangent K_s (5, 5) and offset o (5,) (m, rad).
        """
        u = np.asarray(displacement, dtype=float)
        solved = self._compiled(u, float(speed), linearization=True)
        if solved is None:
            forces, tangent = self.forces_and_stiffness(u, speed)
            return forces, tangent, u + carried_solve(tangent, forces)
        return solved[0], solved[1], solved[3]

    def _compiled(self, u: np.ndarray, speed: float, linearization: bool) -> tuple | None:
        """(F(d), series tangent, d, offset) of the compiled series solve, None without a
        kernel; a ``linearization`` ends on `series_jit.LINEARIZATION_STEP`."""
        last = self._last.get(speed)  # (solve, arguments, cold, previous solution or None)
        if last is None or not _jit.enabled():
            last = self._compiled_law(speed)
            if last is None:
                return None
        solve, arguments, cold, previous, final = last
        state = previous if previous is not None else (u, u, np.eye(5), *cold)
        forces, k, tangent, d, warm, key, status, offset = solve(
            u, self.compliance, previous is not None, *state, *cold, final[linearization],
            *arguments)
        if status != 0:
            raise SolverError("series bearing/housing deformation did not converge"
                              + ("" if status < 0 else f" (element {status - 1} of the law)"),
                              cause="series")
        self._last.clear()
        self._last[speed] = (solve, arguments, cold, (u.copy(), d, k, warm, key), final)
        return forces, tangent, d, offset

    def _compiled_law(self, speed: float) -> tuple | None:
        """(series solve, kernel arguments, cold warm start, None, final steps) of the law,
        or None."""
        call = getattr(self.law, "compiled_law", None)
        call = call(speed) if call is not None else None
        if call is None:
            return None
        from . import series_jit  # local: imports numba, only at the first compiled call
        kernel, arguments, cold = call
        solve = series_jit.SERIES.get(kernel)
        final = (series_jit.FINAL_STEP, series_jit.LINEARIZATION_STEP)
        return None if solve is None else (solve, arguments, cold, None, final)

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
        return self.forces_and_stiffness(displacement, speed)[0]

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
        return self.forces_and_stiffness(displacement, speed)[1]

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


def reference_deformation(law: BearingStiffness, compliance: np.ndarray, displacement: ArrayLike,
                          speed: float = 0.0) -> np.ndarray:
    """Bearing deformation d with d - C F(d) = u by Newton's method in Python (the reference).

    Starts from d_0 = (I + C K(u))^-1 u and iterates with the law's own
    `forces` and `stiffness_matrix` until the residual is below 1e-12 of the
    largest entry of u; the compiled solve (`series_jit`) is held to it.

    Parameters
    ----------
    law : BearingStiffness
        Bearing law.
    compliance : numpy.ndarray, shape (5, 5)
        Support compliance C (m/N, m/(N m), rad/N, rad/(N m)).
    displacement : array_like, shape (5,)
        Journal displacement u (m, rad).
    speed : float, optional
        Shaft speed (rad/s).

    Returns
    -------
    numpy.ndarray, shape (5,)
        d (m, rad).
    """
    u = np.asarray(displacement, dtype=float)
    c = compliance
    d = np.linalg.solve(np.eye(5) + c @ law.stiffness_matrix(u, speed), u)
    scale = max(np.abs(u).max(), 1e-12)
    for _ in range(50):
        r = d - c @ law.forces(d, speed) - u
        if np.abs(r).max() <= 1e-12 * scale:
            return d
        d = d - np.linalg.solve(np.eye(5) + c @ law.stiffness_matrix(d, speed), r)
    raise SolverError("series bearing/housing deformation did not converge", cause="series")


def carried_solve(k: np.ndarray, force: np.ndarray) -> np.ndarray:
    """x with K x = f on the directions K carries (rows not all zero), zero on the others.

    Parameters
    ----------
    k : numpy.ndarray, shape (5, 5)
        Stiffness (N/m, ...).
    force : numpy.ndarray, shape (5,)
        Load (N, N m).

    Returns
    -------
    numpy.ndarray, shape (5,)
        x (m, rad).
    """
    carried = np.any(k, axis=1)
    out = np.zeros(len(force))
    out[carried] = np.linalg.solve(k[np.ix_(carried, carried)], force[carried])
    return out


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
