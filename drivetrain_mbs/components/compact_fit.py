"""Fitting a `CompactStiffness` to any bearing law, and its error against the law.

Each direction is swept from the reference state (zero load, or the
equilibrium under an operating load) with the other displacement components
held there: the radial deflection along the reference's radial direction (x
without one), the axial one both ways, the tilt about the reference's tilt
axis (x without one). The swept range reaches the largest force
``max_load`` (``max_load`` times the element pitch radius / 2 for the
moment). An opposed power law with gap is fitted by least squares on the
force relative to |F| + 1 % of the largest force; the remainder of the full
law's force and tangent at the reference becomes the linear part, so the
compact law is exact there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, least_squares

from ..errors import ModelError, SolverError
from ..results import Arrays, FieldsFile, Tabulated
from .bearing_plots import plot_compact_error
from .compact_bearing import CompactStiffness, PowerLaw

_SAMPLES = 40


def _direction(vec: np.ndarray) -> np.ndarray:
    size = float(np.hypot(*vec))
    return np.array([1.0, 0.0]) if size == 0.0 else vec / size


def _lever(law) -> float:
    model = getattr(law, "_model", None)
    return 0.05 if model is None else float(model.lever)


def _channel(law, speed: float, u_ref: np.ndarray, dofs: tuple[int, ...], sign: float = 1.0):
    """The swept curve s -> load carried in a direction (N or N m)."""
    if len(dofs) == 2:
        e = _direction(u_ref[list(dofs)])

        def carried(s: float) -> float:
            u = u_ref.copy()
            u[list(dofs)] = s * e
            return -float(law.forces(u, speed)[list(dofs)] @ e)
        return carried

    def axial(s: float) -> float:
        u = u_ref.copy()
        u[dofs[0]] = sign * s
        return -sign * float(law.forces(u, speed)[dofs[0]])
    return axial


def _reach(curve, target: float, start: float, limit: float) -> float | None:
    """Smallest deflection where the curve reaches the target, at most ``limit``.

    None when the curve carries nothing up to the limit.
    """
    s = start
    while s < limit:
        if curve(s) >= target:
            lo = s / 2.0
            return brentq(lambda v: curve(v) - target, lo if curve(lo) < target else 0.0, s,
                          xtol=1e-15, rtol=1e-10)
        s *= 2.0
    return limit if curve(limit) > 1e-3 * target else None


def _fit(s: np.ndarray, f: np.ndarray, scale: float, exponent: float, opposed: bool) -> PowerLaw:
    """Least-squares opposed (or one-sided) power law with gap through the samples."""
    loaded = s[f > 1e-3 * scale]
    if loaded.size < 3:
        return PowerLaw()
    g0 = float(max(s[f <= 1e-3 * scale].max(initial=0.0), 0.0)) if f[0] <= 1e-3 * scale else 0.0
    top = s[-1]
    c0 = f[-1] / max(top - g0, 1e-3 * top) ** exponent

    def model(p):
        c, m, g = math.exp(p[0]), p[1], p[2]
        out = c * np.maximum(s - g, 0.0) ** m
        if opposed:
            out = out - c * np.maximum(-s - g, 0.0) ** m
        return out

    def residual(p):
        return (model(p) - f) / (np.abs(f) + 0.01 * scale)

    lo, hi = [-np.inf, 1.0, -top], [np.inf, 3.0, 0.95 * top]
    start = np.clip([math.log(c0), exponent, g0], np.array(lo) + 1e-9, np.array(hi) - 1e-9)
    best = least_squares(residual, start, bounds=(lo, hi), x_scale=[1.0, 0.1, top * 0.1],
                         xtol=1e-12, ftol=1e-12)
    c, m, g = math.exp(best.x[0]), float(best.x[1]), float(best.x[2])
    return PowerLaw(c, m, g)


def _sweep(curve, target: float, start: float, exponent: float, opposed: bool,
           lower: float = 0.0, limit: float = 0.01) -> PowerLaw:
    top = _reach(curve, target, start, limit)
    if top is None:
        return PowerLaw()
    s = lower + (top - lower) * np.linspace(0.0, 1.0, _SAMPLES) ** 1.5
    f = np.array([curve(v) for v in s])
    return _fit(s, f, max(float(f.max()), 1e-300), exponent, opposed)


def fit_compact(law, speed: float, load, max_load: float, displacement=None) -> CompactStiffness:
    """Fit a `CompactStiffness` to a law (see the module notes).

    Parameters
    ----------
    law : BearingStiffness
        The full law.
    speed : float
        Speed of the fit (rad/s).
    load : array_like, shape (5,), or None
        Operating load (N, N m); None for the unloaded reference.
    max_load : float
        Largest force of the swept range (N).
    displacement : array_like, shape (5,), optional
        Operating displacement instead of a load (m, rad), e.g. from a
        static solution of the whole gearbox.

    Returns
    -------
    CompactStiffness
        The fitted law.
    """
    if not max_load > 0.0:
        raise ModelError("must be > 0", "max_load")
    if displacement is not None:
        u_ref = np.asarray(displacement, dtype=float)
        ref = -law.forces(u_ref, speed)
    else:
        ref = np.zeros(5) if load is None else np.asarray(load, dtype=float)
        u_ref = np.zeros(5) if load is None else law.displacement_for_load(ref, speed)
    n = float(getattr(law, "_exponent", 1.5))
    radial_target = max(max_load, 1.5 * float(np.hypot(ref[0], ref[1])))
    radial = _sweep(_channel(law, speed, u_ref, (0, 1)), radial_target, 1e-6, n, True)
    axial = [PowerLaw(), PowerLaw()]
    if law.carries_axial_load:
        target = max(0.5 * max_load, 1.5 * abs(ref[2]))
        for k, sign in enumerate((1.0, -1.0)):
            curve = _channel(law, speed, u_ref, (2,), sign)
            axial[k] = _sweep(curve, target, 1e-6, n, False, lower=-abs(u_ref[2]) - 1e-5)
    moment = max(0.5 * max_load * _lever(law), 1.5 * float(np.hypot(ref[3], ref[4])))
    tilting = _sweep(_channel(law, speed, u_ref, (3, 4)), moment, 1e-5, n, True, limit=5e-3)
    curves = CompactStiffness(radial=radial, axial_positive=axial[0], axial_negative=axial[1],
                              tilting=tilting)
    # linear remainder: the compact law has the full force and tangent at u_ref
    f_full, k_full = law.forces_and_stiffness(u_ref, speed)
    f_curve, k_curve = curves.forces_and_stiffness(u_ref)
    return CompactStiffness(radial=radial, axial_positive=axial[0], axial_negative=axial[1],
                            tilting=tilting, matrix=tuple(map(tuple, k_full - k_curve)),
                            offset=tuple(f_full - f_curve), origin=tuple(u_ref), speed=speed,
                            reference=tuple(ref))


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

    def plot(self, ax=None):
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


def reference_cases(law, compact, speed: float) -> list[tuple[str, np.ndarray]]:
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


def default_cases(law, max_load: float) -> list[tuple[str, np.ndarray]]:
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
        cases.append((f"moment {0.1 * f * _lever(law):.1f} N m",
                      np.array([f, 0.0, 0.0, 0.0, 0.1 * f * _lever(law)])))
    return cases


def compact_error(law, compact, speed: float, cases) -> CompactError:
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
    lever = _lever(law)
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
