"""Compiled ball-bearing law: the `ball_kernel` algorithm one ball at a time.

Same model and notation as `ball_kernel` (plane vectors as complex numbers
radial + i axial, rope contacts to the groove centres, Newton's method on
each ball centre with speed, condensation k = H_i - H_i J^-1 H_i), written in
scalar loops for numba (`drivetrain_mbs._jit`). Each ball's equilibrium is
solved on its own, so a ball that needs more iterations does not make the
others iterate. `tests/test_bearing_jit.py` checks it against the numpy
kernel.

The constants travel in one float array ``kin`` (indices below) so that a
call converts few arguments.
"""

from __future__ import annotations

import math

import numpy as np

from ..._jit import njit

INNER_LENGTH, OUTER_LENGTH, INNER_K, OUTER_K, SERIES_K, GROOVE = 0, 1, 2, 3, 4, 5
CENTRIFUGAL, GYROSCOPIC, REST_OUTER, REST_INNER = 6, 7, 8, 9
"""Indices into the constants array ``kin``."""

_PLAIN, _SAFE = 8, 40
_WARM_REACH = 2e-6  # a warm start is used when no groove centre moved further (m)


def constants(kin: dict) -> np.ndarray:
    """Pack the speed's kinematics (`ball_kernel.speed_elements`) into the ``kin`` array.

    Parameters
    ----------
    kin : dict
        Lengths (m), contact constants (N/m^1.5), ``centrifugal`` and
        ``gyroscopic`` (N) and ``rest`` (m).

    Returns
    -------
    numpy.ndarray, shape (10,)
        The constants at the indices of this module.
    """
    return np.array([kin["inner_length"], kin["outer_length"], kin["inner_stiffness"],
                     kin["outer_stiffness"], kin["stiffness"], kin["groove_distance"],
                     kin["centrifugal"], kin["gyroscopic"], kin["rest"][0], kin["rest"][1]])


@njit
def _rope(vec, length, constant):
    """Rope contact: distance, normal, load, Hessian maps (h_c, h_d)."""
    dist = abs(vec)
    normal = vec / dist if dist > 0.0 else 1.0 + 0.0j
    approach = dist - length
    if approach <= 0.0:
        return dist, normal, 0.0, 0.0j, 0.0j
    root = math.sqrt(approach)
    load = constant * approach * root
    slope = 1.5 * constant * root
    geo = load / dist
    return dist, normal, load, 0.5 * (slope + geo) + 0.0j, 0.5 * (slope - geo) * normal * normal


@njit
def _predict(a, kin):
    """Start for one ball centre (as `ball_kernel._predictor`)."""
    dist = abs(a)
    if not dist > 0.0:  # coincident groove centres: the ball rests on its outer seat
        return kin[REST_OUTER] + 0.0j
    normal = a / dist
    approach = max(dist - kin[GROOVE], 0.0)
    load = kin[SERIES_K] * approach * math.sqrt(approach)
    fc = kin[CENTRIFUGAL]
    if load > fc:
        return normal * (kin[OUTER_LENGTH] + ((load + fc * normal.real) / kin[OUTER_K]) ** (2 / 3))
    out, r_i = kin[REST_OUTER], kin[REST_INNER]
    if abs(a - out) <= kin[INNER_LENGTH]:
        return out + 0.0j
    along = (dist * dist + (out * out - r_i * r_i)) / (2.0 * dist)
    across = 1j * math.sqrt(max(out * out - along * along, 0.0))
    if (normal * across).real < 0.0:
        across = -across
    return normal * (along + across)


@njit
def _solve_ball(a, x, kin, safe, out, j):
    """Newton on one ball centre from x; writes the element law into ``out`` row j.

    ``out`` columns: force, c, d, centres, m_c, m_d (complex); returns
    (converged, inner load, inner angle, outer load, outer angle).
    """
    fc, gyro = kin[CENTRIFUGAL], kin[GYROSCOPIC]
    seat, cap = kin[REST_OUTER], 0.5 * kin[INNER_LENGTH]
    tol = -1.0
    for _ in range(_SAFE if safe else _PLAIN):
        d_o, n_o, q_o, hc_o, hd_o = _rope(x, kin[OUTER_LENGTH], kin[OUTER_K])
        d_i, n_i, q_i, hc_i, hd_i = _rope(a - x, kin[INNER_LENGTH], kin[INNER_K])
        res = q_o * n_o - q_i * n_i - fc - 1j * gyro * n_o.imag * n_o
        if tol < 0.0:
            tol = 1e-6 * (fc + gyro + 1.0 + q_i)
        friction = (0.5 * gyro / d_o) * n_o if d_o > 0.0 else 0.0j
        p = hc_o + hc_i - friction
        s = hd_o + hd_i + friction * n_o * n_o
        det = p.real * p.real + p.imag * p.imag - abs(s) ** 2
        if not (det > 0.0 or det < 0.0) and not safe:
            break  # singular: an unloaded ball at a crawling speed (see ball_kernel._newton)
        if safe and not det > 0.0:
            det = np.inf
        step = (p.conjugate() * res - s * res.conjugate()) / det
        error = abs(res)
        if error <= tol:
            inv_c, inv_d = p.conjugate() / det, -s / det
            m_c = inv_c * hc_i + inv_d * hd_i.conjugate()
            m_d = inv_c * hd_i + inv_d * hc_i
            out[j, 0] = -q_i * n_i - (hc_i * step + hd_i * step.conjugate())
            out[j, 1] = hc_i - (hc_i * m_c + hd_i * m_d.conjugate())
            out[j, 2] = hd_i - (hc_i * m_d + hd_i * m_c.conjugate())
            out[j, 3] = x - step
            out[j, 4] = m_c
            out[j, 5] = m_d
            return True, q_i, math.atan2(n_i.imag, n_i.real), q_o, math.atan2(n_o.imag, n_o.real)
        if not error < 1e12 * tol:
            break
        if safe:
            size = abs(step)
            if size > cap:
                step = step * (cap / size)
        x = x - step
        if safe:  # a ball off its outer raceway (both contacts open) is put back on it
            reach = abs(x)
            if not reach > kin[OUTER_LENGTH]:
                x = x * (seat / reach) if reach > 0.0 else seat + 0.0j
    return False, 0.0, 0.0, 0.0, 0.0


@njit
def _static_ball(a, kin, out, j):
    """Zero speed: both contacts in series along A (closed form)."""
    dist, normal, load, h_c, h_d = _rope(a, kin[GROOVE], kin[SERIES_K])
    out[j, 0] = -load * normal
    out[j, 1] = h_c
    out[j, 2] = h_d
    angle = math.atan2(normal.imag, normal.real)
    return True, load, angle, load, angle


@njit
def evaluate(u: np.ndarray, rows: np.ndarray, start: complex, kin: np.ndarray, speed: bool,
             warm: np.ndarray, warm_a: np.ndarray) -> tuple:
    """Forces, tangent and element results of a ball bearing.

    Parameters
    ----------
    u : numpy.ndarray, shape (5,)
        Inner-ring displacement (m, rad).
    rows : numpy.ndarray of complex, shape (Z, 5)
        dA/du per ball.
    start : complex
        A at u = 0 (m).
    kin : numpy.ndarray, shape (10,)
        Constants (`constants`).
    speed : bool
        Whether the speed terms act (else zero speed, closed form).
    warm : numpy.ndarray of complex, shape (Z, 6) or (0, 6)
        Element results of the previous call at this speed (its centres
        and dX/dA start the iteration), or empty.
    warm_a : numpy.ndarray of complex, shape (Z,) or (0,)
        A of the previous call.

    Returns
    -------
    tuple
        forces (5,), tangent (5, 5), element results (Z, 6) complex
        (force, c, d, centres, m_c, m_d), element loads and angles (Z, 4)
        (inner load, inner angle, outer load, outer angle), A (Z,) and a
        status (0, or 1 + index of a ball that did not converge).
    """
    z = rows.shape[0]
    a = np.empty(z, np.complex128)
    for j in range(z):
        acc = start
        for k in range(5):
            acc += rows[j, k] * u[k]
        a[j] = acc
    use_warm = speed and warm.shape[0] == z
    if use_warm:
        for j in range(z):
            if not abs(a[j] - warm_a[j]) < _WARM_REACH:
                use_warm = False
                break
    out = np.zeros((z, 6), np.complex128)
    loads = np.zeros((z, 4))
    status = 0
    for j in range(z):
        q_i = ang_i = q_o = ang_o = 0.0
        if not speed:
            ok, q_i, ang_i, q_o, ang_o = _static_ball(a[j], kin, out, j)
        else:
            ok = False
            if use_warm:
                change = a[j] - warm_a[j]
                guess = warm[j, 3] + warm[j, 4] * change + warm[j, 5] * change.conjugate()
                ok, q_i, ang_i, q_o, ang_o = _solve_ball(a[j], guess, kin, False, out, j)
            if not ok:  # from the predictor, plain Newton, then with step control
                guess = _predict(a[j], kin)
                ok, q_i, ang_i, q_o, ang_o = _solve_ball(a[j], guess, kin, False, out, j)
                if not ok:
                    ok, q_i, ang_i, q_o, ang_o = _solve_ball(a[j], guess, kin, True, out, j)
            if not ok and status == 0:
                status = 1 + j
        loads[j, 0], loads[j, 1], loads[j, 2], loads[j, 3] = q_i, ang_i, q_o, ang_o
    forces, stiff = _assemble(out, rows)
    return forces, stiff, out, loads, a, status


@njit
def _assemble(out, rows):
    """Bearing forces sum Re(conj(b) f) and tangent sum Re(conj(b) (c b + d conj(b)))."""
    forces = np.zeros(5)
    stiff = np.zeros((5, 5))
    for j in range(rows.shape[0]):
        f, c, d = out[j, 0], out[j, 1], out[j, 2]
        for k in range(5):
            bk = rows[j, k].conjugate()
            forces[k] += (bk * f).real
            for m in range(5):
                bm = rows[j, m]
                stiff[k, m] += (bk * (c * bm + d * bm.conjugate())).real
    return forces, stiff
