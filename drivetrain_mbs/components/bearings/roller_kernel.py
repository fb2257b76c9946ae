"""Vectorised roller-element laws: sliced line contacts, roller equilibrium with speed.

Each roller is cut into n laminae along its effective length at positions
xi_k from its centre (the slicing technique of Harris and Kotzalas, *Rolling
Bearing Analysis*, 5th ed., vol. 2, ch. 1, and ISO/TS 16281). A lamina
carries q_k = (K_l / n) delta_k^(10/9) at each raceway, K_l Palmgren's
line-contact constant of the whole length (`hertz.line_contact_constant`).
The element coordinates are the normal approach w of the inner raceway at
the roller centre and its misalignment phi (rad) in the roller's axial
plane: the inner lamina k closes by w - g - phi xi_k, g the normal gap.

At zero speed inner and outer laminae are in series (the roller settles
midway), which is exact for Palmgren's law (the same constant at both
raceways). With speed the roller's normal position s and tilt phi_r are
solved from its equilibrium under the lamina loads and the normal component
of the centrifugal force F_c cos(alpha); the contact angle is fixed by the
raceway cones. Both cases derive from a potential: the tangent is symmetric.
"""

from __future__ import annotations

import numpy as np

from ...errors import SolverError
from .hertz import LINE_EXPONENT

_MAX_ITERATIONS = 60
_N = LINE_EXPONENT


def _laminae(approach, constant):
    """Lamina loads and their derivative for approaches (any shape)."""
    pos = np.maximum(approach, 0.0)
    power = pos ** (1.0 / 9.0)
    return constant * pos * power, _N * constant * power


def static_elements(w: np.ndarray, phi: np.ndarray, xi: np.ndarray, gap: float,
                    constant: float) -> dict[str, np.ndarray]:
    """Roller elements at zero speed: inner and outer laminae in series.

    Parameters
    ----------
    w, phi : numpy.ndarray, shape (Z,)
        Normal approach (m) and misalignment (rad) per roller.
    xi : numpy.ndarray, shape (n,)
        Lamina positions along the roller from its centre (m).
    gap : float
        Normal gap g, negative for a preload (m).
    constant : float
        Series lamina constant (both raceways) (N/m^(10/9)).

    Returns
    -------
    dict
        ``f_w, f_p`` generalised forces on the inner ring conjugate to
        (w, phi) (N, N m), tangent ``k_ww, k_wp, k_pp``, ``load`` per roller
        (N) and ``laminae`` (Z, n) (N).
    """
    approach = w[:, None] - gap - phi[:, None] * xi[None, :]
    q, slope = _laminae(approach, constant)
    load = q.sum(axis=1)
    k_wp = -(slope * xi).sum(axis=1)
    return {"f_w": -load, "f_p": (q * xi).sum(axis=1), "k_ww": slope.sum(axis=1),
            "k_wp": k_wp, "k_pp": (slope * xi ** 2).sum(axis=1), "load": load,
            "outer_load": load, "laminae": q}


def lamina_weights(xi: np.ndarray) -> np.ndarray:
    """Columns (1, xi, xi^2) that sum lamina values into a roller's force, moment and
    second moment with one matrix product.

    Parameters
    ----------
    xi : numpy.ndarray, shape (n,)
        Lamina positions (m).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        The weights (-, m, m^2).
    """
    xi = np.asarray(xi, dtype=float)
    return np.column_stack([np.ones_like(xi), xi, xi * xi])


def speed_elements(w: np.ndarray, phi: np.ndarray, xi: np.ndarray, gap: float, constant: float,
                   centrifugal: float, start: tuple[np.ndarray, np.ndarray] | None = None,
                   weights: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Roller elements with centrifugal load: Newton on each roller's position and tilt.

    Parameters
    ----------
    w, phi : numpy.ndarray, shape (Z,)
        Normal approach (m) and misalignment (rad) per roller.
    xi : numpy.ndarray, shape (n,)
        Lamina positions (m).
    gap : float
        Normal gap (m), all of it on the inner side (the roller rests outward).
    constant : float
        Lamina constant of one raceway contact (N/m^(10/9)).
    centrifugal : float
        Normal component of the roller's centrifugal force (N).
    start : (numpy.ndarray, numpy.ndarray), optional
        Roller positions (m) and tilts (rad) to start from.
    weights : numpy.ndarray, shape (n, 3), optional
        `lamina_weights` of ``xi`` (computed when omitted).

    Returns
    -------
    dict
        As `static_elements`, plus ``outer_load``, the roller ``state`` and
        ``follow``, its first-order response to (w, phi).
    """
    if weights is None:
        weights = lamina_weights(xi)
    if start is None:
        s = np.maximum(w - gap, 0.0) / 2.0 + (centrifugal / (constant * xi.size)) ** (1.0 / _N)
        tilt = phi / 2.0
    else:
        s, tilt = start
    half = np.abs(xi).max()
    w_gap, first = w - gap, weights[:, :2]
    for _ in range(_MAX_ITERATIONS):
        inner = (w_gap - s)[:, None] - (phi - tilt)[:, None] * xi
        outer = s[:, None] - tilt[:, None] * xi
        q_i, d_i = _laminae(inner, constant)
        q_o, d_o = _laminae(outer, constant)
        sums = (q_o - q_i) @ first            # sum (q_o - q_i), sum (q_o - q_i) xi
        res_s, res_t = sums[:, 0] - centrifugal, -sums[:, 1]
        jac = (d_i + d_o) @ weights           # j_ss, -j_st, j_tt
        j_ss, j_st, j_tt = jac[:, 0], -jac[:, 1], jac[:, 2]
        det = j_ss * j_tt - j_st * j_st
        with np.errstate(divide="ignore", invalid="ignore"):
            step = ((j_tt * res_s - j_st * res_t) / det, (j_ss * res_t - j_st * res_s) / det)
            finite = np.isfinite(step[0].sum() + step[1].sum())
        if not finite:
            break  # a roller lost both contacts (possible from a warm start)
        inner_sums = q_i @ first
        # quadratic convergence: the last step is applied to the results to first order
        if (np.abs(res_s) + np.abs(res_t) * (1.0 / half)).max() <= 1e-6 * (
                centrifugal + 1.0 + inner_sums[:, 0].max()):
            return _condense(inner_sums, d_i @ weights, q_i, q_o, (j_ss, j_st, j_tt), det,
                             (s, tilt), step)
        s, tilt = s - step[0], tilt - step[1]
    raise SolverError("the roller equilibrium with centrifugal load did not converge",
                      cause="roller_equilibrium")


def _condense(inner_sums, inner_jac, q_i, q_o, jac, det, state, step):
    """Element law from the roller equilibrium: k = H_i - H_i J^-1 H_i, f corrected by the step."""
    h_ww, h_wp, h_pp = inner_jac[:, 0], -inner_jac[:, 1], inner_jac[:, 2]
    j_ss, j_st, j_tt = jac
    inv = (j_tt / det, -j_st / det, j_ss / det)
    m_aa = inv[0] * h_ww + inv[1] * h_wp
    m_ar = inv[0] * h_wp + inv[1] * h_pp
    m_ra = inv[1] * h_ww + inv[2] * h_wp
    m_rr = inv[1] * h_wp + inv[2] * h_pp
    # f = -sum q_i v depends on the roller state through +H_i: correct by H_i (-step)
    load = inner_sums[:, 0]
    f_w = -load - (h_ww * step[0] + h_wp * step[1])
    f_p = inner_sums[:, 1] - (h_wp * step[0] + h_pp * step[1])
    return {"f_w": f_w, "f_p": f_p,
            "k_ww": h_ww - (h_ww * m_aa + h_wp * m_ra),
            "k_wp": h_wp - (h_ww * m_ar + h_wp * m_rr),
            "k_pp": h_pp - (h_wp * m_ar + h_pp * m_rr), "load": load,
            "outer_load": q_o.sum(axis=1), "laminae": q_i,
            "state": (state[0] - step[0], state[1] - step[1]),
            "follow": (m_aa, m_ar, m_ra, m_rr)}


def assemble(elements: dict[str, np.ndarray], b_w: np.ndarray,
             b_p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bearing forces and tangent from the roller laws and the kinematic rows.

    Parameters
    ----------
    elements : dict
        Generalised forces ``f_w, f_p`` and tangent ``k_ww, k_wp, k_pp`` per roller.
    b_w, b_p : numpy.ndarray, shape (Z, 5)
        dw/du and dphi/du per roller.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Forces (5,) and tangent stiffness -dF/du (5, 5).
    """
    forces = elements["f_w"] @ b_w + elements["f_p"] @ b_p
    g_w = elements["k_ww"][:, None] * b_w + elements["k_wp"][:, None] * b_p
    g_p = elements["k_wp"][:, None] * b_w + elements["k_pp"][:, None] * b_p
    return forces, b_w.T @ g_w + b_p.T @ g_p
