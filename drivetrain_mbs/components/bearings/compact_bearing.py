"""Closed-form bearing laws built from per-direction force-deflection curves.

A *channel law* reacts to the radial deflection rho = |(x, y)| along its
direction, to the axial deflection z and to the tilt theta = |(rot x, rot y)|
about its axis, each through a curve F(s), plus an optional constant diagonal
stiffness. `CompactStiffness`, the native form every law offers through
``law.compact(speed)``, uses opposed power laws with a gap:

    P(s) = c * max(s - g, 0)^m,
    radial force F_r(rho) = P_r(rho) - P_r(-rho)     (the second term only
    tilting moment M(theta) = P_t(theta) - P_t(-theta)   acts for a preload g < 0)
    axial force F_z(z) = P_+(z) - P_-(-z),

so an Exudyn connector evaluates it with sqrt, max and pow only (see
`CompactStiffness.expression`). The reaction on the inner ring is

    -(F_r e_rho, F_z, M e_theta) + f_0 - K_0 (u - u_0),

the linear part (K_0, f_0, u_0) carrying constant data stiffness or, for a
law fitted at an operating load, the coupling between the directions that
the curves cannot (axial-radial-tilt coupling of angular-contact bearings):
at the operating point the compact law then has the full law's force and
tangent. The curves' tangent is F_r' e e^T + F_r / rho (I - e e^T) in the
radial plane (and likewise for tilt).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_instance, check_real, check_sequence, check_vector
from ...errors import ModelError
from .bearing_solver import check_load, solve_displacement
from .stiffness_law import JointStiffnessLaw


@dataclass(frozen=True)
class PowerLaw:
    """One-sided force-deflection power law P(s) = coefficient * max(s - gap, 0)^exponent.

    Parameters
    ----------
    coefficient : float, optional
        c (N/m^m, or N m/rad^m for tilting); 0 for no contact.
    exponent : float, optional
        m (-), from 1 (linear) to 3; 1.5 for Hertz point contact, 10/9 for line contact.
    gap : float, optional
        Deflection g before contact (m or rad); negative for a preload.
    """

    coefficient: float = 0.0
    exponent: float = 1.0
    gap: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "coefficient", check_real(self.coefficient, "coefficient",
                                                           unit="N/m^m", minimum=0.0))
        object.__setattr__(self, "exponent", check_real(self.exponent, "exponent", unit="1",
                                                        minimum=1.0, maximum=3.0))
        object.__setattr__(self, "gap", check_real(self.gap, "gap", unit="m",
                                                   minimum=-0.01, maximum=0.01))

    def force(self, s: float | np.ndarray) -> float | np.ndarray:
        """P(s) (N or N m).

        Parameters
        ----------
        s : float or numpy.ndarray
            Deflection (m or rad).

        Returns
        -------
        float or numpy.ndarray
            The force.
        """
        return self.coefficient * np.maximum(np.asarray(s) - self.gap, 0.0) ** self.exponent

    def slope(self, s: float | np.ndarray) -> float | np.ndarray:
        """dP/ds (N/m or N m/rad).

        Parameters
        ----------
        s : float or numpy.ndarray
            Deflection (m or rad).

        Returns
        -------
        float or numpy.ndarray
            The slope.
        """
        m, base = self.exponent, np.asarray(s) - self.gap
        if m == 1.0:  # a kink at the gap: half the slope there (so P(s) - P(-s) is smooth)
            return self.coefficient * np.where(base > 0.0, 1.0, np.where(base == 0.0, 0.5, 0.0))
        return self.coefficient * m * np.maximum(base, 0.0) ** (m - 1.0)

    def expression(self, s: Any, math_ops: Any) -> Any:
        """P(s) built from ``math_ops.max`` and ``math_ops.pow`` (e.g. ``exudyn.symbolic``).

        Parameters
        ----------
        s : symbolic or float
            Deflection (m or rad).
        math_ops : module or namespace
            Provides ``max(a, b)`` and ``pow(a, b)``.

        Returns
        -------
        symbolic or float
            The expression.
        """
        if self.coefficient == 0.0:
            return 0.0 * s
        return self.coefficient * math_ops.pow(math_ops.max(s - self.gap, 0.0), self.exponent)


def _isotropic(curve, slope, vec):
    """Reaction (2,) and tangent (2, 2) of an isotropic channel at a plane deflection."""
    size = math.hypot(vec[0], vec[1])
    if size == 0.0:
        return np.zeros(2), slope(0.0) * np.eye(2)
    e = vec / size
    value = curve(size)
    outer = np.outer(e, e)
    return -value * e, slope(size) * outer + value / size * (np.eye(2) - outer)


class ChannelLaw(JointStiffnessLaw):
    """Base of the laws made of radial, axial and tilting curves (see the module notes)."""

    def _curves(self, speed: float):  # pragma: no cover - every subclass defines it
        """(radial, axial, tilting) as (curve, slope) pairs, and (K_0, f_0, u_0)."""
        raise NotImplementedError

    def forces_and_stiffness(self, displacement: ArrayLike, speed: float = 0.0
                             ) -> tuple[np.ndarray, np.ndarray]:
        """Reaction and tangent stiffness in one evaluation.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Forces (N, N m) and -d(forces)/du (5, 5).
        """
        u = check_load(displacement, "displacement")
        (r_f, r_s), (a_f, a_s), (t_f, t_s), (matrix, offset, origin) = self._curves(
            abs(float(speed)))
        forces = offset - matrix @ (u - origin)
        stiff = matrix.copy()
        f_r, k_r = _isotropic(r_f, r_s, u[:2])
        f_t, k_t = _isotropic(t_f, t_s, u[3:])
        forces[:2] += f_r
        forces[3:] += f_t
        forces[2] -= a_f(u[2])
        stiff[:2, :2] += k_r
        stiff[3:, 3:] += k_t
        stiff[2, 2] += a_s(u[2])
        return forces, stiff

    def displacement_for_load(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Displacement that carries a load (damped Newton on the curves).

        Parameters
        ----------
        load : array_like, shape (5,)
            External load (F_x, F_y, F_z, M_x, M_y) (N, N m).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            Displacement u with forces(u) + load = 0 (m, rad).
        """
        load = check_load(load)
        scale = self._reference_stiffness(abs(float(speed)))
        active = tuple(i for i in range(5) if scale[i] > 0.0)
        start = np.array(getattr(self, "origin", np.zeros(5)), dtype=float)
        return solve_displacement(lambda u: self.forces_and_stiffness(u, speed), load,
                                  active, np.where(scale > 0.0, scale, 1.0), 0.05, start)

    def _reference_stiffness(self, speed: float) -> np.ndarray:
        """Slope of each curve at the first of 10 um, 0.1 mm, 1 mm (or rad) that is loaded."""
        (_, r_s), (_, a_s), (_, t_s), (matrix, _, _) = self._curves(speed)
        out = np.maximum(np.diag(matrix), 0.0)
        for dofs, slope in (((0, 1), r_s), ((2,), a_s), ((3, 4), t_s)):
            for probe in (1e-5, 1e-4, 1e-3):
                value = max(float(slope(probe)), float(slope(-probe)))
                if value > 0.0:
                    out[list(dofs)] += value
                    break
        return out


_ZERO = PowerLaw()


def _opposed(law: PowerLaw):
    return (lambda s: law.force(s) - law.force(-s)), (lambda s: law.slope(s) + law.slope(-s))


@dataclass(frozen=True)
class CompactStiffness(ChannelLaw):
    """Native closed-form bearing law: opposed power laws with gaps per direction.

    Parameters
    ----------
    radial : PowerLaw, optional
        Radial curve P_r(rho) (N, m).
    axial_positive : PowerLaw, optional
        Axial curve for z > 0 (inner ring moved toward +z) (N, m).
    axial_negative : PowerLaw, optional
        Axial curve for z < 0, acting on -z (N, m).
    tilting : PowerLaw, optional
        Tilting curve P_t(theta) (N m, rad).
    matrix : 5 x 5 nested tuple of float, optional
        Linear stiffness K_0 about ``origin`` (N/m, N m/rad).
    offset : (float, float, float, float, float), optional
        Force f_0 of the linear part at ``origin`` (N, N m).
    origin : (float, float, float, float, float), optional
        Displacement u_0 the linear part is taken about (m, rad).
    speed : float, optional
        Speed the law was fitted at (rad/s); informational, the law ignores speed.
    reference : (float, float, float, float, float), optional
        Load the law was fitted at (N, N m); informational.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> law = dm.CompactStiffness(radial=dm.PowerLaw(1e10, 1.5, 5e-6))
    >>> round(float(law.forces([2.5e-5, 0, 0, 0, 0])[0]), 1)
    -894.4
    """

    kind: ClassVar[str] = "compact"
    nested: ClassVar[dict[str, type]] = {"radial": PowerLaw, "axial_positive": PowerLaw,
                                          "axial_negative": PowerLaw, "tilting": PowerLaw}
    radial: PowerLaw = _ZERO
    axial_positive: PowerLaw = _ZERO
    axial_negative: PowerLaw = _ZERO
    tilting: PowerLaw = _ZERO
    matrix: tuple = ((0.0,) * 5,) * 5
    offset: tuple[float, float, float, float, float] = (0.0,) * 5
    origin: tuple[float, float, float, float, float] = (0.0,) * 5
    speed: float = 0.0
    reference: tuple[float, float, float, float, float] = (0.0, 0.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for key in self.nested:
            check_instance(getattr(self, key), key, PowerLaw, "a PowerLaw")
        rows = check_sequence(self.matrix, "matrix")
        if len(rows) != 5:
            raise ModelError(f"must have 5 rows, got {len(rows)}", "matrix")
        object.__setattr__(self, "matrix", tuple(
            check_vector(r, f"matrix[{i}]", unit="N/m", length=5) for i, r in enumerate(rows)))
        object.__setattr__(self, "offset", check_vector(self.offset, "offset", unit="N", length=5))
        object.__setattr__(self, "origin", check_vector(self.origin, "origin", unit="m", length=5))
        object.__setattr__(self, "speed", check_real(self.speed, "speed", unit="rad/s"))
        object.__setattr__(self, "reference", check_vector(self.reference, "reference",
                                                           unit="N", length=5))

    def _curves(self, speed: float):
        axial = ((lambda z: self.axial_positive.force(z) - self.axial_negative.force(-z)),
                 (lambda z: self.axial_positive.slope(z) + self.axial_negative.slope(-z)))
        return _opposed(self.radial), axial, _opposed(self.tilting), (
            np.array(self.matrix), np.array(self.offset), np.array(self.origin))

    @property
    def carries_axial_load(self) -> bool:
        """Whether an axial curve or the linear k_z is present."""
        return (self.axial_positive.coefficient > 0.0 or self.axial_negative.coefficient > 0.0
                or self.matrix[2][2] > 0.0)

    @property
    def carries_moment(self) -> bool:
        """Whether a tilting curve or linear tilting stiffness is present."""
        return self.tilting.coefficient > 0.0 or self.matrix[3][3] > 0.0 or self.matrix[4][4] > 0.0

    def compact(self, speed: float = 0.0, **kwargs: Any) -> "CompactStiffness":
        """The law itself (it is already compact).

        Parameters
        ----------
        speed : float, optional
            Ignored (rad/s).
        **kwargs : any
            Ignored.

        Returns
        -------
        CompactStiffness
            ``self``.
        """
        return self

    def expression(self, displacement: Sequence[Any], math_ops: Any,
                   eps: float = 1e-12) -> list:
        """The reaction (F_x, F_y, F_z, M_x, M_y) as expressions of the displacement.

        Parameters
        ----------
        displacement : sequence of 5 symbolic or float
            (x, y, z, rot x, rot y) (m, rad), e.g. ``exudyn.symbolic.Real`` values.
        math_ops : module or namespace
            Provides ``sqrt``, ``max`` and ``pow`` (``exudyn.symbolic`` does).
        eps : float, optional
            Regularisation of rho and theta at zero (m, rad).

        Returns
        -------
        list
            Five expressions; they equal `forces` up to the eps regularisation.
        """
        u = list(displacement)
        out = [self.offset[i] - sum(self.matrix[i][j] * (u[j] - self.origin[j])
                                    for j in range(5) if self.matrix[i][j] != 0.0)
               for i in range(5)]
        for law, (i, j) in ((self.radial, (0, 1)), (self.tilting, (3, 4))):
            if law.coefficient == 0.0:
                continue
            size = math_ops.sqrt(u[i] * u[i] + u[j] * u[j] + eps * eps)
            value = law.expression(size, math_ops) - law.expression(-size, math_ops)
            out[i] = out[i] - value * u[i] / size
            out[j] = out[j] - value * u[j] / size
        out[2] = out[2] - (self.axial_positive.expression(u[2], math_ops)
                           - self.axial_negative.expression(-u[2], math_ops))
        return out


def diagonal(values: Sequence[float]) -> tuple:
    """A 5 x 5 nested tuple with ``values`` on the diagonal.

    Parameters
    ----------
    values : sequence of 5 float
        Diagonal entries (N/m, N m/rad).

    Returns
    -------
    tuple of tuple of float
        The matrix.
    """
    return tuple(tuple(float(values[i]) if i == j else 0.0 for j in range(5)) for i in range(5))
