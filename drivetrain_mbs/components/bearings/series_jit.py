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
from . import ball_jit, roller_jit

MAX_ITERATIONS = 50
"""Newton iterations of the series solve before it reports failure (-)."""
TOLERANCE = 1e-12
"""Residual of d - C F(d) = u accepted, relative to the largest entry of u (-)."""
FINAL_STEP = 1e-9
"""Residual (relative, as `TOLERANCE`) below which one more Newton step ends the solve without
a new law evaluation: the residual left is of the order of its square, the force is moved
along the tangent and the tangent is that of the step's start (off by ~1e-9 relative)."""


@njit
def solve5(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for a small (n x n) system, Gaussian elimination with partial pivoting."""
    n = b.shape[0]  # any size; 5 in the series solve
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
def _newton(kernel, arguments, u, c, d, warm, warm_key):
    """Newton's method on d - C F(d) = u from d with the compiled law ``kernel``; returns
    forces F(d), law tangent K(d), series tangent, d, the element warm start and a status
    (0 converged, -1 no convergence, else the kernel's element status)."""
    scale = max(np.abs(u).max(), 1e-12)
    d = d.copy()
    for _ in range(MAX_ITERATIONS):
        forces, k, out, _, key, status = kernel(d, *arguments, warm, warm_key)
        if status != 0:
            return forces, k, k, d, warm, warm_key, status
        warm, warm_key = out, key
        r = d - c @ forces - u
        size = np.abs(r).max()
        if size <= TOLERANCE * scale:
            return forces, k, series_tangent(c, k), d, warm, warm_key, 0
        step = solve5(_newton_matrix(c, k), r)
        d = d - step
        if size <= FINAL_STEP * scale:  # residual after this step O(size^2): below TOLERANCE
            forces = forces + k @ step     # F(d - step) = F(d) + K step to O(step^2)
            return forces, k, series_tangent(c, k), d, warm, warm_key, 0
    return forces, k, k, d, warm, warm_key, -1


@njit
def _series(kernel, arguments, u, c, previous, u_prev, d_prev, k_prev, warm, warm_key,
            cold, cold_key):
    """The series solve from the previous solution moved along its tangent,
    d_0 = d_prev + (I + C K_prev)^-1 (u - u_prev), and if that fails (or there is no
    previous solution) from the reference's d_0 = (I + C K(u))^-1 u with cold elements."""
    if previous:
        d0 = d_prev + solve5(_newton_matrix(c, k_prev), u - u_prev)
        result = _newton(kernel, arguments, u, c, d0, warm, warm_key)
        if result[-1] == 0:
            return result
    _, k, _, _, _, status = kernel(u, *arguments, cold, cold_key)
    if status != 0:
        return _newton(kernel, arguments, u, c, u, cold, cold_key)
    return _newton(kernel, arguments, u, c, solve5(_newton_matrix(c, k), u), cold, cold_key)


@njit
def series_ball(u, c, previous, u_prev, d_prev, k_prev, warm, warm_key, cold, cold_key,
                rows, start, kin, speed):
    """`_series` of a ball bearing (`ball_jit.evaluate` and its arguments after u).

    Returns
    -------
    tuple
        forces F(d) (5,), law tangent K(d) (5, 5), series tangent (5, 5), d (5,), element
        results and key (the next warm start) and a status (0 converged, -1 no
        convergence, else the kernel's element status).
    """
    return _series(ball_jit.evaluate, (rows, start, kin, speed), u, c, previous, u_prev,
                   d_prev, k_prev, warm, warm_key, cold, cold_key)


@njit
def series_roller(u, c, previous, u_prev, d_prev, k_prev, warm, warm_key, cold, cold_key,
                  b_w, b_p, xi, gap, constant, fc, speed):
    """`_series` of a roller bearing (`roller_jit.evaluate` and its arguments after u);
    returns as `series_ball`."""
    return _series(roller_jit.evaluate, (b_w, b_p, xi, gap, constant, fc, speed), u, c,
                   previous, u_prev, d_prev, k_prev, warm, warm_key, cold, cold_key)


SERIES = {ball_jit.evaluate: series_ball, roller_jit.evaluate: series_roller}
"""The series solve of each compiled element kernel."""


@njit
def carried_solve(k: np.ndarray, f: np.ndarray) -> np.ndarray:
    """x with K x = f on the directions K carries (rows not all zero), zero on the others."""
    n = f.shape[0]
    carried = np.zeros(n, np.bool_)
    for i in range(n):
        for j in range(n):
            if k[i, j] != 0.0:
                carried[i] = True
    index = np.nonzero(carried)[0]
    m = index.shape[0]
    a = np.empty((m, m))
    b = np.empty(m)
    for p in range(m):
        b[p] = f[index[p]]
        for q in range(m):
            a[p, q] = k[index[p], index[q]]
    out = np.zeros(n)
    if m:
        x = solve5(a, b)
        for p in range(m):
            out[index[p]] = x[p]
    return out
