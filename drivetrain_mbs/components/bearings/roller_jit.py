"""Compiled roller-bearing law: the `roller_kernel` algorithm one roller at a time.

Same model and notation as `roller_kernel` (laminae with Palmgren's law,
element coordinates w and phi, Newton's method on each roller's position s
and tilt with speed, condensation k = H_i - H_i J^-1 H_i), in scalar loops
for numba (`drivetrain_mbs._jit`). `tests/test_bearing_jit.py` checks it
against the numpy kernel.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from .hertz import LINE_EXPONENT

_N = LINE_EXPONENT
_ITERATIONS = 60
_WARM_REACH = 2e-6  # a warm start is used when no roller moved further (m)


@njit
def _lamina(approach, constant):
    """Load and its derivative of one lamina."""
    if approach <= 0.0:
        return 0.0, 0.0
    power = approach ** (1.0 / 9.0)
    return constant * approach * power, _N * constant * power


@njit
def _static_roller(w_gap, phi, xi, constant, out, laminae, j):
    """Zero speed: inner and outer laminae in series (closed form)."""
    load = k_ww = k_wp = k_pp = moment = 0.0
    for n in range(xi.size):
        q, slope = _lamina(w_gap - phi * xi[n], constant)
        laminae[j, n] = q
        load += q
        moment += q * xi[n]
        k_ww += slope
        k_wp -= slope * xi[n]
        k_pp += slope * xi[n] * xi[n]
    out[j, 0], out[j, 1] = -load, moment
    out[j, 2], out[j, 3], out[j, 4] = k_ww, k_wp, k_pp
    out[j, 5] = out[j, 6] = load
    return True


@njit
def _solve_roller(w_gap, phi, s, tilt, xi, constant, fc, out, laminae, j):
    """Newton on one roller's (s, tilt); writes the element law into ``out`` row j.

    ``out`` columns: f_w, f_p, k_ww, k_wp, k_pp, load, outer load, s, tilt,
    m_aa, m_ar, m_ra, m_rr.
    """
    half = np.abs(xi).max()
    for _ in range(_ITERATIONS):
        res_s = -fc
        res_t = 0.0
        j_ss = j_st = j_tt = 0.0
        h_ww = h_wp = h_pp = 0.0
        load = moment = outer = 0.0
        for n in range(xi.size):
            x = xi[n]
            q_i, d_i = _lamina(w_gap - s - (phi - tilt) * x, constant)
            q_o, d_o = _lamina(s - tilt * x, constant)
            res_s += q_o - q_i
            res_t -= (q_o - q_i) * x
            d = d_i + d_o
            j_ss += d
            j_st -= d * x
            j_tt += d * x * x
            h_ww += d_i
            h_wp -= d_i * x
            h_pp += d_i * x * x
            load += q_i
            moment += q_i * x
            outer += q_o
            laminae[j, n] = q_i
        det = j_ss * j_tt - j_st * j_st
        if not (det > 0.0 or det < 0.0):
            return False  # a roller lost both contacts (possible from a warm start)
        step_s = (j_tt * res_s - j_st * res_t) / det
        step_t = (j_ss * res_t - j_st * res_s) / det
        if not (abs(step_s) < np.inf and abs(step_t) < np.inf):
            return False
        if abs(res_s) + abs(res_t) / half <= 1e-6 * (fc + 1.0 + load):
            inv0, inv1, inv2 = j_tt / det, -j_st / det, j_ss / det
            m_aa, m_ar = inv0 * h_ww + inv1 * h_wp, inv0 * h_wp + inv1 * h_pp
            m_ra, m_rr = inv1 * h_ww + inv2 * h_wp, inv1 * h_wp + inv2 * h_pp
            out[j, 0] = -load - (h_ww * step_s + h_wp * step_t)
            out[j, 1] = moment - (h_wp * step_s + h_pp * step_t)
            out[j, 2] = h_ww - (h_ww * m_aa + h_wp * m_ra)
            out[j, 3] = h_wp - (h_ww * m_ar + h_wp * m_rr)
            out[j, 4] = h_pp - (h_wp * m_ar + h_pp * m_rr)
            out[j, 5], out[j, 6] = load, outer
            out[j, 7], out[j, 8] = s - step_s, tilt - step_t
            out[j, 9], out[j, 10], out[j, 11], out[j, 12] = m_aa, m_ar, m_ra, m_rr
            return True
        s -= step_s
        tilt -= step_t
    return False


@njit
def evaluate(u: np.ndarray, b_w: np.ndarray, b_p: np.ndarray, xi: np.ndarray, gap: float,
             constant: float, fc: float, speed: bool, warm: np.ndarray,
             warm_wp: np.ndarray) -> tuple:
    """Forces, tangent and element results of a roller bearing.

    Parameters
    ----------
    u : numpy.ndarray, shape (5,)
        Inner-ring displacement (m, rad).
    b_w, b_p : numpy.ndarray, shape (Z, 5)
        dw/du and dphi/du per roller.
    xi : numpy.ndarray, shape (n,)
        Lamina positions (m).
    gap : float
        Normal gap (m).
    constant : float
        Lamina constant: series (both raceways) at zero speed, one raceway
        with speed (N/m^(10/9)).
    fc : float
        Normal centrifugal force of a roller (N).
    speed : bool
        Whether the roller equilibrium is solved (else the series law).
    warm : numpy.ndarray, shape (Z, 13) or (0, 13)
        Element results of the previous call at this speed, or empty.
    warm_wp : numpy.ndarray, shape (Z, 2) or (0, 2)
        (w, phi) of the previous call.

    Returns
    -------
    tuple
        forces (5,), tangent (5, 5), element results (Z, 13), lamina loads
        (Z, n) (N), (w, phi) (Z, 2) and a status (0, or 1 + index of a
        roller that did not converge).
    """
    z = b_w.shape[0]
    wp = np.zeros((z, 2))
    for j in range(z):
        for k in range(5):
            wp[j, 0] += b_w[j, k] * u[k]
            wp[j, 1] += b_p[j, k] * u[k]
    length = xi.max() - xi.min()
    use_warm = speed and warm.shape[0] == z
    if use_warm:
        for j in range(z):
            if not max(abs(wp[j, 0] - warm_wp[j, 0]),
                       abs(wp[j, 1] - warm_wp[j, 1]) * length) < _WARM_REACH:
                use_warm = False
                break
    out = np.zeros((z, 13))
    laminae = np.zeros((z, xi.size))
    status = 0
    for j in range(z):
        w_gap, phi = wp[j, 0] - gap, wp[j, 1]
        if not speed:
            ok = _static_roller(w_gap, phi, xi, constant, out, laminae, j)
            continue
        ok = False
        if use_warm:
            d_w, d_p = wp[j, 0] - warm_wp[j, 0], phi - warm_wp[j, 1]
            s0 = warm[j, 7] + warm[j, 9] * d_w + warm[j, 10] * d_p
            t0 = warm[j, 8] + warm[j, 11] * d_w + warm[j, 12] * d_p
            ok = _solve_roller(w_gap, phi, s0, t0, xi, constant, fc, out, laminae, j)
        if not ok:
            s0 = max(w_gap, 0.0) / 2.0 + (fc / (constant * xi.size)) ** (1.0 / _N)
            ok = _solve_roller(w_gap, phi, s0, phi / 2.0, xi, constant, fc, out, laminae, j)
        if not ok and status == 0:
            status = 1 + j
    forces = np.zeros(5)
    stiff = np.zeros((5, 5))
    for j in range(z):
        for k in range(5):
            forces[k] += out[j, 0] * b_w[j, k] + out[j, 1] * b_p[j, k]
            g_w = out[j, 2] * b_w[j, k] + out[j, 3] * b_p[j, k]
            g_p = out[j, 3] * b_w[j, k] + out[j, 4] * b_p[j, k]
            for m in range(5):
                stiff[m, k] += b_w[j, m] * g_w + b_p[j, m] * g_p
    return forces, stiff, out, laminae, wp, status
