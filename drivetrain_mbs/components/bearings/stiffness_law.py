"""The interface every bearing stiffness law implements (`BearingStiffness`).

The laws themselves live in their own modules: the constant law in `bearing`,
the rolling-element laws in `ball_bearing` and `roller_bearing`, the data laws
in `bearing_laws`, the native closed form in `compact_bearing`, two laws in
series in `series_stiffness`.
"""

from __future__ import annotations

from typing import ClassVar, Literal, get_args

import numpy as np

from .compact_check import CompactError, compact_error, default_cases, reference_cases

BearingLawMode = Literal["auto", "compact", "exact", "tangent"]
"""How a non-constant bearing law acts in time integration (`BuildOptions.bearing_laws`).

``"compact"``: its closed form `BearingStiffness.compact`; ``"exact"``: `forces`
itself; ``"tangent"``: linearized at the static displacement; ``"auto"``: per
bearing the better of compact and tangent by `BearingStiffness.compact_error`.
"""

BEARING_LAW_MODES: tuple[str, ...] = get_args(BearingLawMode)
"""The values of `BearingLawMode`, for `check_choice`."""


class BearingStiffness:
    """Base class of bearing stiffness laws.

    Subclasses are frozen dataclasses with a unique ``kind`` (the ``type`` key
    in model files), say which loads they can carry (the gearbox checks that
    every shaft is supported), and map the 5-DOF inner-ring displacement
    u = (x, y, z, tilt about x, tilt about y) (m, rad), relative to the outer
    ring in the bearing frame (z along the shaft), to the reaction on the inner
    ring. Sign convention: `forces` is the force and moment the bearing exerts
    on the inner ring (restoring, -K u for a linear law); `stiffness_matrix` is
    its negative derivative -d(forces)/du (positive definite for a stable law);
    `displacement_for_load` returns u such that forces(u) + load = 0.
    """

    kind: ClassVar[str] = ""

    @property
    def carries_axial_load(self) -> bool:
        """Whether the law has axial stiffness."""
        raise NotImplementedError

    @property
    def carries_moment(self) -> bool:
        """Whether the law has tilting stiffness."""
        raise NotImplementedError

    def forces(self, displacement, speed: float = 0.0) -> np.ndarray:
        """Reaction on the inner ring for a displacement.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Shaft speed relative to the outer ring (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            (F_x, F_y, F_z, M_x, M_y) on the inner ring (N, N m).
        """
        raise NotImplementedError

    def stiffness_matrix(self, displacement, speed: float = 0.0) -> np.ndarray:
        """Tangent stiffness -d(forces)/d(displacement).

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (m, rad).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5, 5)
            Stiffness (N/m, N/rad, N m/m, N m/rad).
        """
        raise NotImplementedError

    def displacement_for_load(self, load, speed: float = 0.0) -> np.ndarray:
        """Inner-ring displacement that carries an external load.

        Parameters
        ----------
        load : array_like, shape (5,)
            External load on the inner ring (F_x, F_y, F_z, M_x, M_y) (N, N m).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            Displacement u with forces(u) + load = 0 (m, rad).
        """
        raise NotImplementedError

    def stiffness_at(self, load, speed: float = 0.0) -> np.ndarray:
        """Tangent stiffness at the equilibrium under a load.

        Parameters
        ----------
        load : array_like, shape (5,)
            External load on the inner ring (N, N m).
        speed : float, optional
            Shaft speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5, 5)
            `stiffness_matrix` at `displacement_for_load` (N/m, N m/rad).
        """
        return self.stiffness_matrix(self.displacement_for_load(load, speed), speed)

    def compact(self, speed: float = 0.0, **kwargs):
        """Closed-form law for native evaluation in time integration.

        Parameters
        ----------
        speed : float, optional
            Operating speed (rad/s).
        **kwargs : any
            Law-specific fit options (``load``, ``max_load``).

        Returns
        -------
        CompactStiffness
            Power laws with gaps per direction (`compact_bearing`).
        """
        raise NotImplementedError

    def compact_error(self, speed: float = 0.0, compact=None, loads=None,
                      max_load: float | None = None) -> CompactError:
        """Error of the compact form against this law over load cases.

        Parameters
        ----------
        speed : float, optional
            Speed (rad/s).
        compact : BearingStiffness, optional
            The compact law; ``self.compact(speed)`` when omitted.
        loads : sequence of array_like, optional
            Load vectors (N, N m); when omitted, cases around the compact
            law's operating point if it has one (`compact_check.reference_cases`),
            else radial, axial, combined and moment cases up to ``max_load``.
        max_load : float, optional
            Largest force of the default cases (N); C_0 / 2 for rolling
            bearings, else the force at 20 um radial deflection.

        Returns
        -------
        CompactError
            Force, displacement and stiffness errors per case.
        """
        compact = self.compact(speed) if compact is None else compact
        if loads is None and np.any(np.asarray(getattr(compact, "reference", 0.0))):
            cases = reference_cases(self, compact, speed)
        elif loads is None:
            if max_load is None:
                rating = getattr(self, "static_load_rating", None)
                max_load = (0.5 * rating if rating else
                            -float(self.forces([2e-5, 0.0, 0.0, 0.0, 0.0], speed)[0]))
            cases = default_cases(self, max_load)
        else:
            cases = [(f"case {i}", np.asarray(v, dtype=float)) for i, v in enumerate(loads)]
        return compact_error(self, compact, speed, cases)


class JointStiffnessLaw(BearingStiffness):
    """Base of the laws that evaluate reaction and tangent stiffness together.

    Subclasses define `forces_and_stiffness`; `forces` and `stiffness_matrix`
    are its two parts.
    """

    def forces_and_stiffness(self, displacement, speed: float = 0.0
                             ) -> tuple[np.ndarray, np.ndarray]:
        """Reaction and tangent stiffness in one evaluation.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Shaft speed relative to the outer ring (rad/s).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Forces (F_x, F_y, F_z, M_x, M_y) on the inner ring (N, N m) and
            -d(forces)/du (5, 5).
        """
        raise NotImplementedError

    def forces(self, displacement, speed: float = 0.0) -> np.ndarray:
        """Reaction on the inner ring: the first part of `forces_and_stiffness`.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Shaft speed relative to the outer ring (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            (F_x, F_y, F_z, M_x, M_y) (N, N m).
        """
        return self.forces_and_stiffness(displacement, speed)[0]

    def stiffness_matrix(self, displacement, speed: float = 0.0) -> np.ndarray:
        """Tangent stiffness -d(forces)/du: the second part of `forces_and_stiffness`.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (m, rad).
        speed : float, optional
            Shaft speed relative to the outer ring (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5, 5)
            Stiffness (N/m, N/rad, N m/m, N m/rad).
        """
        return self.forces_and_stiffness(displacement, speed)[1]
