"""Inverse of a nonlinear bearing law: the displacement that carries a load.

A damped Newton (Levenberg-Marquardt) iteration on forces(u) + load = 0 with
the law's own tangent. The damping is scaled by a reference stiffness per
direction, so a bearing with clearance (no stiffness at u = 0) starts with
small gradient steps and ends with full Newton steps.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ...errors import ModelError, SolverError

_MAX_ITERATIONS = 300


def check_load(load: ArrayLike, path: str = "load") -> np.ndarray:
    """A 5-component load vector as floats, or a `ModelError`.

    Parameters
    ----------
    load : array_like, shape (5,)
        (F_x, F_y, F_z, M_x, M_y) (N, N m).
    path : str, optional
        Field name for the error.

    Returns
    -------
    numpy.ndarray, shape (5,)
        The load.
    """
    try:
        out = np.asarray(load, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ModelError("must be 5 numbers (F_x, F_y, F_z, M_x, M_y)", path) from None
    if out.shape != (5,) or not np.all(np.isfinite(out)):
        raise ModelError("must be 5 finite numbers (F_x, F_y, F_z, M_x, M_y)", path)
    return out


def solve_displacement(evaluate: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
                       load: np.ndarray, active: tuple[int, ...], scale: np.ndarray,
                       length: float, start: np.ndarray | None = None) -> np.ndarray:
    """Displacement u with forces(u) + load = 0 in the active directions.

    Parameters
    ----------
    evaluate : callable
        u -> (forces (5,), tangent stiffness -dF/du (5, 5)).
    load : numpy.ndarray, shape (5,)
        External load on the inner ring (N, N m).
    active : tuple of int
        Directions with stiffness; the others stay at zero and must carry no load.
    scale : numpy.ndarray, shape (5,)
        Reference stiffness per direction for the damping (N/m, N m/rad).
    length : float
        Lever that relates moments to forces in the tolerance (m).
    start : numpy.ndarray, shape (5,), optional
        Initial displacement (m, rad); zero when omitted.

    Returns
    -------
    numpy.ndarray, shape (5,)
        The displacement (m, rad).
    """
    idle = [i for i in range(5) if i not in active]
    if np.any(load[idle] != 0.0):
        raise ModelError("the bearing has no stiffness in a loaded direction "
                         f"(components {', '.join(str(i) for i in idle)} must be zero)", "load")
    idx = np.array(active)
    size = np.abs(load[:3]).sum() + np.abs(load[3:]).sum() / length
    tol = 1e-10 * size + 1e-9
    tol = np.where(idx < 3, tol, tol * length)
    u = np.zeros(5) if start is None else np.where(np.isin(np.arange(5), idx), start, 0.0)
    forces, stiff = evaluate(u)
    res = (forces + load)[idx]
    merit = np.sum(res ** 2 / scale[idx])
    mu = 1.0
    for _ in range(_MAX_ITERATIONS):
        if np.all(np.abs(res) <= tol):
            return u
        step = _damped_step(stiff[np.ix_(idx, idx)], res, mu * scale[idx])
        trial = u.copy()
        trial[idx] += step
        f_new, k_new = evaluate(trial)
        r_new = (f_new + load)[idx]
        m_new = np.sum(r_new ** 2 / scale[idx])
        if m_new <= merit or not np.any(step):  # equal: moving through a clearance
            u, stiff, res, merit = trial, k_new, r_new, m_new
            mu = 0.0 if mu < 1e-9 else mu * 0.1
        else:
            mu = max(mu * 10.0, 1e-6)
            if mu > 1e12:
                break
    raise SolverError("no equilibrium of the bearing under this load (an angular-contact or "
                      "tapered bearing needs enough axial load in its thrust direction)",
                      cause="bearing_equilibrium")


def _damped_step(stiff: np.ndarray, res: np.ndarray, damping: np.ndarray) -> np.ndarray:
    matrix = stiff + np.diag(damping)
    try:
        return np.linalg.solve(matrix, res)
    except np.linalg.LinAlgError:
        return np.linalg.lstsq(matrix, res, rcond=None)[0]
