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
along the tangent and the tangent is that of the step's start (off by about this much,
relative). The per-step linearization (`SeriesStiffness.linearization`) takes
`LINEARIZATION_STEP`."""
LINEARIZATION_STEP = 1e-6
"""`FINAL_STEP` of a per-step linearization: its tangent only multiplies the motion within
one time step, so 1e-6 of it is far below the force's own accuracy; most steps then cost one
law evaluation."""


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


def _solver(kernel):
    """The compiled series solve around one element kernel (a closure: numba calls the
    kernel directly, where a kernel passed as an argument costs a conversion per call)."""

    @njit
    def newton(arguments, u, c, d, warm, warm_key, final_step):
        """Newton's method on d - C F(d) = u from d: forces F(d), law tangent K(d), series
        tangent, d, the element warm start and a status (0 converged, -1 no convergence,
        else the kernel's element status)."""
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
            if size <= final_step * scale:  # residual after this step O(size^2): converged
                forces = forces + k @ step     # F(d - step) = F(d) + K step to O(step^2)
                return forces, k, series_tangent(c, k), d, warm, warm_key, 0
        return forces, k, k, d, warm, warm_key, -1

    @njit
    def series(u, c, previous, u_prev, d_prev, k_prev, warm, warm_key, cold, cold_key,
               final_step, *arguments):
        """The series solve at u; returns as `newton` plus the linearization's offset.

        From the previous solution moved along its tangent,
        d_0 = d_prev + (I + C K_prev)^-1 (u - u_prev), and if that fails (or there is no
        previous solution, ``previous`` false) from the reference's
        d_0 = (I + C K(u))^-1 u with cold elements.
        """
        if previous:
            d0 = d_prev + solve5(_newton_matrix(c, k_prev), u - u_prev)
            result = newton(arguments, u, c, d0, warm, warm_key, final_step)
            if result[-1] == 0:
                return _with_offset(u, result)
        _, k, _, _, _, status = kernel(u, *arguments, cold, cold_key)
        d0 = solve5(_newton_matrix(c, k), u) if status == 0 else u
        return _with_offset(u, newton(arguments, u, c, d0, cold, cold_key, final_step))

    return series


@njit
def _with_offset(u, result):
    """The solve's result and the offset o = u + K_s^+ F of its linearization
    K_s (u' - o) = K_s (u' - u) - F about u (K_s the series tangent)."""
    forces, k, tangent, d, warm, warm_key, status = result
    return forces, k, tangent, d, warm, warm_key, status, u + carried_solve(tangent, forces)


SERIES = {ball_jit.evaluate: _solver(ball_jit.evaluate),
          roller_jit.evaluate: _solver(roller_jit.evaluate)}
"""The series solve of each compiled element kernel: ``series(u, c, previous, u_prev,
d_prev, k_prev, warm, warm_key, cold, cold_key, final_step, *arguments)`` returns forces F(d), law
tangent K(d), series tangent, d, element results and key (the next warm start), a status
(0 converged, -1 no convergence, else the kernel's element status) and the offset o = u +
K_s^+ F of the linearization K_s (u' - o)."""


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


@njit
def stepwise_connector(u: np.ndarray, f: np.ndarray, k: np.ndarray, k_set: np.ndarray,
                       index: np.ndarray, k6: np.ndarray, offset6: np.ndarray,
                       threshold: float) -> bool:
    """One bearing's connector under ``bearing_laws="stepwise"`` for the law's force f and
    tangent k at u: whether k differs from the stiffness set, k_set, by more than threshold
    (largest |k_ij - k_set_ij| / sqrt(|k_set_ii k_set_jj|), or other directions carried;
    then k is copied into k_set and k6), and the offset u + k_set^+ f written into offset6
    (`index`: the 6-axis positions of the law's 5 directions)."""
    n = f.shape[0]
    changed = False
    for i in range(n):
        for j in range(n):
            scale = np.sqrt(abs(k_set[i, i] * k_set[j, j]))
            if (k[i, j] != 0.0) != (k_set[i, j] != 0.0) \
                    or abs(k[i, j] - k_set[i, j]) > threshold * scale:
                changed = True
    if changed:
        for i in range(n):
            for j in range(n):
                k_set[i, j] = k[i, j]
                k6[index[i], index[j]] = k[i, j]
    x = carried_solve(k_set, f)
    for i in range(n):
        offset6[index[i]] = u[i] + x[i]
    return changed
