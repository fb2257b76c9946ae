"""The interface every bearing stiffness law implements, and a compact form's error against it.

`BearingStiffness` is the interface; `JointStiffnessLaw` the base of the laws
that evaluate forces and stiffness together. `CompactError` tabulates force,
displacement and tangent-stiffness errors of a compact law
(`compact_bearing.CompactStiffness`) against the law it was fitted to, over
named load cases: the operating-point cases of `reference_cases` or the
radial, axial, combined and moment cases of `default_cases`.

The laws themselves live in their own modules: the constant law in `bearing`,
the rolling-element laws in `ball_bearing` and `roller_bearing`, the data laws
in `bearing_laws`, the native closed form in `compact_bearing`, two laws in
series in `series_stiffness`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Literal, get_args

import numpy as np
from numpy.typing import ArrayLike

from ...choices import BearingLawMode, values
from ...errors import ModelError, SolverError
from ...plotting.bearing_plots import plot_compact_error
from ...results import Arrays, FieldsFile, Tabulated

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

BEARING_LAW_MODES: tuple[str, ...] = values(BearingLawMode)
"""The values of `drivetrain_mbs.choices.BearingLawMode` (how a non-constant bearing law acts
in time integration, `BuildOptions.bearing_laws`), for `check_choice`: ``"compact"``: its
closed form `BearingStiffness.compact`; ``"exact"``: `forces` itself; ``"tangent"``:
linearized at the static displacement; ``"auto"``: per bearing the better of compact and
tangent by `BearingStiffness.compact_error`."""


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
    def contact_lever(self) -> float | None:
        """Radius of the inner-ring contacts about the axis (m); None without rolling elements."""
        return None

    @property
    def carries_axial_load(self) -> bool:
        """Whether the law has axial stiffness."""
        raise NotImplementedError

    @property
    def carries_moment(self) -> bool:
        """Whether the law has tilting stiffness."""
        raise NotImplementedError

    def forces(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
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

    def stiffness_matrix(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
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

    def displacement_for_load(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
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

    def stiffness_at(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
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

    def compact(self, speed: float = 0.0, **kwargs: Any) -> BearingStiffness:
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

    def compact_error(self, speed: float = 0.0, compact: BearingStiffness | None = None,
                      loads: Sequence[ArrayLike] | None = None,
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
            law's operating point if it has one (`reference_cases`),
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

    def forces_and_stiffness(self, displacement: ArrayLike, speed: float = 0.0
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

    def forces(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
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

    def stiffness_matrix(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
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


def moment_lever(law: BearingStiffness) -> float:
    """Lever of the moment load cases: the law's pitch-radius lever, else 0.05 m.

    Parameters
    ----------
    law : BearingStiffness
        The law; rolling-element laws give their `BearingStiffness.contact_lever`.

    Returns
    -------
    float
        Lever (m).
    """
    lever = law.contact_lever
    return 0.05 if lever is None else lever


@dataclass(frozen=True)
class CompactError(Tabulated, FieldsFile):
    """Error of a compact law against the full law over load cases.

    Attributes
    ----------
    labels : tuple of str
        Load case names.
    loads : numpy.ndarray, shape (n, 5)
        The load cases (N, N m).
    force_error : numpy.ndarray, shape (n,)
        |F_compact(u) - F_full(u)| / |load| at the full law's equilibrium u
        (moments divided by the pitch radius).
    displacement_error : numpy.ndarray, shape (n,)
        |u_compact - u_full| / |u_full| of the translations under the load;
        NaN where the compact law finds no equilibrium.
    stiffness_error : numpy.ndarray, shape (n,)
        Largest relative error of the diagonal stiffness terms of the loaded
        directions (at least 1 % of the largest load component, moments over
        the pitch radius) at u_full.
    """

    labels: tuple[str, ...]
    loads: np.ndarray
    force_error: np.ndarray
    displacement_error: np.ndarray
    stiffness_error: np.ndarray

    @property
    def max_force_error(self) -> float:
        """Largest force error over the cases (fraction)."""
        return float(np.max(self.force_error))

    @property
    def max_displacement_error(self) -> float:
        """Largest displacement error over the cases (fraction; NaN if a case failed)."""
        return float(np.max(self.displacement_error))

    @property
    def max_stiffness_error(self) -> float:
        """Largest diagonal-stiffness error over the cases (fraction)."""
        return float(np.max(self.stiffness_error))

    def summary(self) -> str:
        """A text table of the errors per case.

        Returns
        -------
        str
            One line per case (percent).
        """
        lines = [f"{'case':<22} {'force %':>8} {'displ. %':>9} {'stiff. %':>9}"]
        for i, label in enumerate(self.labels):
            shift = self.displacement_error[i]
            shift = f"{100 * shift:9.2f}" if np.isfinite(shift) else f"{'no equil.':>9}"
            lines.append(f"{label:<22} {100 * self.force_error[i]:8.2f} {shift} "
                         f"{100 * self.stiffness_error[i]:9.2f}")
        if not np.all(np.isfinite(self.displacement_error)):
            lines.append("no equil.: the compact law finds no equilibrium under that load")
        return "\n".join(lines)

    def to_arrays(self) -> Arrays:
        """Errors of the compact law per load case.

        Returns
        -------
        Arrays
            ``force_error``, ``displacement_error``, ``stiffness_error`` (-) over
            ``case``; ``load`` over ``case`` x ``component`` (N, N m).
        """
        data = {"force_error": (("case",), self.force_error, "-"),
                "displacement_error": (("case",), self.displacement_error, "-"),
                "stiffness_error": (("case",), self.stiffness_error, "-"),
                "load": (("case", "component"), self.loads, "N, N m")}
        coords = {"case": ("case", np.array(self.labels, dtype=str), "-"),
                  "component": ("component", np.array(["Fx", "Fy", "Fz", "Mx", "My"]), "-")}
        return Arrays(data, coords, ("force_error", "displacement_error", "stiffness_error"))

    def plot(self, ax: Axes | None = None) -> Figure:
        """Bar chart of the three errors per load case.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_compact_error(self, ax)


def reference_cases(law: BearingStiffness, compact: BearingStiffness,
                    speed: float) -> list[tuple[str, np.ndarray]]:
    """Load cases around the operating point of a compact law.

    Parameters
    ----------
    law : BearingStiffness
        The full law.
    compact : CompactStiffness
        The compact law with its ``reference`` load and ``origin`` displacement.
    speed : float
        Speed (rad/s).

    Returns
    -------
    list of (str, numpy.ndarray)
        The operating load scaled by 0.5-1.5 (a torque range), and the loads
        the full law carries at vibration amplitudes of 2 um (x, y, z) and
        0.1 mrad (tilt about y) around the operating displacement (N, N m).
    """
    ref, u0 = np.asarray(compact.reference, float), np.asarray(compact.origin, float)
    cases = [(f"{f:.2g} x operating load", f * ref) for f in (0.5, 0.8, 1.0, 1.25, 1.5)]
    names = ("x", "y", "z", "rot x", "rot y")
    for i, amp in ((0, 2e-6), (1, 2e-6), (2, 2e-6), (4, 1e-4)):
        if i == 2 and not law.carries_axial_load:
            continue
        du = np.zeros(5)
        du[i] = amp
        cases.append((f"operating + {amp * (1e6 if i < 3 else 1e3):g} "
                      f"{'um' if i < 3 else 'mrad'} {names[i]}", -law.forces(u0 + du, speed)))
    return cases


def default_cases(law: BearingStiffness, max_load: float) -> list[tuple[str, np.ndarray]]:
    """Radial, axial, combined and moment load cases up to ``max_load``.

    Parameters
    ----------
    law : BearingStiffness
        The law (its thrust direction and what it carries choose the cases).
    max_load : float
        Largest force (N).

    Returns
    -------
    list of (str, numpy.ndarray)
        Case names and load vectors (N, N m).
    """
    single = int(getattr(law, "orientation", 0) or 0)
    cases = []
    for frac in (0.05, 0.2, 0.5, 1.0):
        f = frac * max_load
        if not single:
            cases.append((f"radial {f:.0f} N", np.array([f, 0.0, 0.0, 0.0, 0.0])))
        if law.carries_axial_load:
            s = single or 1
            cases.append((f"axial {0.5 * f:.0f} N", np.array([0.0, 0.0, 0.5 * s * f, 0, 0])))
            cases.append((f"combined {0.5 * f:.0f} N", np.array([0.5 * f, 0.0, s * f, 0, 0])))
    if law.carries_moment:
        f = 0.2 * max_load
        cases.append((f"moment {0.1 * f * moment_lever(law):.1f} N m",
                      np.array([f, 0.0, 0.0, 0.0, 0.1 * f * moment_lever(law)])))
    return cases


def compact_error(law: BearingStiffness, compact: BearingStiffness, speed: float,
                  cases: Sequence[tuple[str, ArrayLike]]) -> CompactError:
    """Errors of ``compact`` against ``law`` over load cases (see `CompactError`).

    Parameters
    ----------
    law : BearingStiffness
        The full law.
    compact : BearingStiffness
        Its compact form.
    speed : float
        Speed (rad/s).
    cases : list of (str, array_like)
        Load case names and vectors (N, N m).

    Returns
    -------
    CompactError
        The errors; cases the full law cannot carry are left out.
    """
    lever = moment_lever(law)
    rows = []
    for label, load in cases:
        load = np.asarray(load, dtype=float)
        try:
            u = law.displacement_for_load(load, speed)
        except (SolverError, ModelError):
            continue  # the full law has no equilibrium: not a case for the compact one
        try:
            u_c = compact.displacement_for_load(load, speed)
        except (SolverError, ModelError):
            u_c = np.full(5, np.nan)  # the compact law has none: reported as NaN
        size = np.linalg.norm(load[:3]) + np.linalg.norm(load[3:]) / lever
        diff = compact.forces(u, speed) - law.forces(u, speed)
        f_err = (np.linalg.norm(diff[:3]) + np.linalg.norm(diff[3:]) / lever) / size
        d_err = np.linalg.norm(u_c[:3] - u[:3]) / max(np.linalg.norm(u[:3]), 1e-12)
        k_full = np.diag(law.stiffness_matrix(u, speed))
        k_comp = np.diag(compact.stiffness_matrix(u, speed))
        weight = np.abs(load) / np.where(np.arange(5) < 3, 1.0, lever)
        used = (weight >= 0.01 * weight.max()) & (k_full > 0.0)
        k_err = float(np.max(np.abs(k_comp[used] - k_full[used]) / k_full[used], initial=0.0))
        rows.append((label, load, f_err, d_err, k_err))
    if not rows:
        raise SolverError("the law carries none of the load cases", cause="compact_error")
    labels, loads, f, d, k = zip(*rows)
    return CompactError(tuple(labels), np.array(loads), np.array(f), np.array(d), np.array(k))
