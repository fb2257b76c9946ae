"""Compiled series solve of a rolling-bearing law and a support compliance.

`SeriesStiffness` maps the journal displacement u to the bearing reaction
F(d), where the bearing deformation d solves d - C F(d) = u. Here Newton's
method on d runs inside numba around the compiled element kernel of the
law (`ball_jit.evaluate`, `roller_jit.evaluate`, passed in as a function),
so one call from Python solves the whole series problem. The elements'
equilibria are warm-started from the previous iterate, and the first iterate
from the previous call: d_0 = d_prev + (I + C K_prev)^-1 (u - u_prev).

Tests (`tests/test_series_jit.py`) hold it to the Python Newton iteration of
`series_stiffness` (the reference) on loads and speeds and after load jumps.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit

MAX_ITERATIONS = 50
"""Newton iterations of the series solve before it reports failure (-)."""
TOLERANCE = 1e-12
"""Residual of d - C F(d) = u accepted, relative to the largest entry of u (-)."""


@njit
def solve5(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for a 5x5 system, Gaussian elimination with partial pivoting."""
    n = b.shape[0]
    m = a.copy()
    x = b.copy()
    for col in range(n):
        piv = col
        for row in range(col + 1, n):
            if abs(m[row, col]) > abs(m[piv, col]):
                piv = row
        if piv != col:
            for k in range(n):
                m[col, k], m[piv, k] = m[piv, k], m[col, k]
            x[col], x[piv] = x[piv], x[col]
        for row in range(col + 1, n):
            factor = m[row, col] / m[col, col]
            for k in range(col, n):
                m[row, k] -= factor * m[col, k]
            x[row] -= factor * x[col]
    for row in range(n - 1, -1, -1):
        acc = x[row]
        for k in range(row + 1, n):
            acc -= m[row, k] * x[k]
        x[row] = acc / m[row, row]
    return x


@njit
def _newton_matrix(c: np.ndarray, k: np.ndarray) -> np.ndarray:
    """I + C K, the derivative of d - C F(d) with K = -dF/dd."""
    out = c @ k
    for i in range(5):
        out[i, i] += 1.0
    return out


@njit
def series_tangent(c: np.ndarray, k: np.ndarray) -> np.ndarray:
    """K (I + C K)^-1, symmetrized; directions the bearing does not carry stay free."""
    # K (I + C K)^-1 = (I + K C)^-1 K (push-through identity): solved column by column
    a = k @ c
    for i in range(5):
        a[i, i] += 1.0
    out = np.empty((5, 5))
    for j in range(5):
        out[:, j] = solve5(a, k[:, j].copy())
    out = 0.5 * (out + out.T)
    for i in range(5):
        carried = False
        for j in range(5):
            if k[i, j] != 0.0:
                carried = True
        if not carried:
            out[i, :] = 0.0
            out[:, i] = 0.0
    return out


@njit
def solve(kernel, arguments, u, c, d, warm, warm_key):
    """Newton's method on d - C F(d) = u from d with the compiled law ``kernel``.

    Parameters
    ----------
    kernel : numba dispatcher
        ``kernel(d, *arguments, warm, warm_key)`` as `RollingBearing.compiled_law`.
    arguments : tuple
        Its fixed arguments.
    u : numpy.ndarray, shape (5,)
        Journal displacement (m, rad).
    c : numpy.ndarray, shape (5, 5)
        Compliance (m/N, ...).
    d : numpy.ndarray, shape (5,)
        First iterate of the bearing deformation (m, rad).
    warm, warm_key : numpy.ndarray
        Element warm start (cold: empty arrays).

    Returns
    -------
    tuple
        forces F(d) (5,), law tangent K(d) (5, 5), series tangent (5, 5), d (5,),
        element results and key (the next warm start), iterations and status (0
        converged, -1 no convergence, else the kernel's element status).
    """
    scale = max(np.abs(u).max(), 1e-12)
    d = d.copy()
    for iteration in range(MAX_ITERATIONS):
        forces, k, out, _, key, status = kernel(d, *arguments, warm, warm_key)
        if status != 0:
            return forces, k, k, d, warm, warm_key, iteration, status
        warm, warm_key = out, key
        r = d - c @ forces - u
        if np.abs(r).max() <= TOLERANCE * scale:
            return forces, k, series_tangent(c, k), d, warm, warm_key, iteration, 0
        d = d - solve5(_newton_matrix(c, k), r)
    return forces, k, k, d, warm, warm_key, MAX_ITERATIONS, -1


@njit
def cold_start(kernel, arguments, u, c, warm, warm_key):
    """The reference's first iterate d_0 = (I + C K(u))^-1 u (then `solve`)."""
    _, k, _, _, _, status = kernel(u, *arguments, warm, warm_key)
    if status != 0:
        return u.copy(), status
    return solve5(_newton_matrix(c, k), u), 0


@njit
def warm_start(u, c, u_prev, d_prev, k_prev):
    """d_0 = d_prev + (I + C K_prev)^-1 (u - u_prev): the previous solution moved along its
    tangent."""
    return d_prev + solve5(_newton_matrix(c, k_prev), u - u_prev)
