"""Fitting a `CompactStiffness` to any bearing law (its error: `stiffness_law.CompactError`).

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

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq, least_squares

from ...errors import ModelError
from .compact_bearing import CompactStiffness, PowerLaw
from .stiffness_law import BearingStiffness, moment_lever

_SAMPLES = 40


def _direction(vec: np.ndarray) -> np.ndarray:
    size = float(np.hypot(*vec))
    return np.array([1.0, 0.0]) if size == 0.0 else vec / size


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


def _fit(s: np.ndarray, f: np.ndarray, scale: float, exponent: float,
         opposed: bool) -> PowerLaw:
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


def fit_compact(law: BearingStiffness, speed: float, load: ArrayLike | None, max_load: float,
                displacement: ArrayLike | None = None) -> CompactStiffness:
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
    moment = max(0.5 * max_load * moment_lever(law), 1.5 * float(np.hypot(ref[3], ref[4])))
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
