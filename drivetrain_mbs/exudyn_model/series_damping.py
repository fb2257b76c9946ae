"""Comprehensive damping of the per-bore series coupling: bearing and bore dampers in series.

The per-bore series coupling (`SeriesStiffness`) has no bore node: each bearing
connector carries the law in series with its bore's static compliance C. Its
damping must be the series combination of two Kelvin-Voigt elements, the bearing's
(K_b, D_b) and the bore's (K_h = C^-1, D_h). In the frequency domain the two
complex stiffnesses Z = K + i w D add as compliances,

    Z_s(w) = (Z_b^-1 + Z_h^-1)^-1 = Z_b (I + C_h(w) Z_b)^-1,

which is not a Kelvin-Voigt element (scalar: k_s(w) and d_s(w) both depend on w; a
two-element Kelvin chain, with one damper the standard linear solid, see e.g.
Lakes, *Viscoelastic Materials*, 2009, ch. 2).
The coupling keeps the static series stiffness K_s = K_b (I + C K_b)^-1 (exact
statics, any law) and takes the damping as the first-order term of Z_s in i w:

    D_s = A^T D_b A + K_s C_D K_s,    A = (I + C K_b)^-1,

with C_D the bore's damping compliance, C_h(w) = C - i w C_D + O(w^2). For the
scalar pair this is d_s = d_b (k_h / (k_b + k_h))^2 + d_h (k_b / (k_b + k_h))^2.
The terms left out are of second order in the loss factors w D / K; on the
vehicle (D4 bearings, 2 % modal housing damping) Im Z_s / w differs from D_s by at
most 3.4e-5 of its largest entry at the engine order (200 Hz) and 1.0e-3 at the
mesh frequency (1,100 Hz), Re Z_s from K_s by 2.1e-4 (tests/test_housing_damping.py).
No inverse of K_b is needed, so a direction the bearing does not carry
(K_b = 0) keeps its damper D_b, in series with a much stiffer housing.
"""

from __future__ import annotations

import numpy as np
from housing_models.reduced import ReducedHousing
from scipy import linalg as la


def series_damping(k_bearing: np.ndarray, compliance: np.ndarray, d_bearing: np.ndarray,
                   damping_compliance: np.ndarray) -> np.ndarray:
    """Damping of a bearing (K_b, D_b) in series with a bore (compliance C, C_D).

    Parameters
    ----------
    k_bearing : numpy.ndarray, shape (n, n)
        Bearing tangent stiffness K_b (N/m, N m/rad; may be singular).
    compliance : numpy.ndarray, shape (n, n)
        Bore static compliance C (m/N, rad/(N m)).
    d_bearing : numpy.ndarray, shape (n, n)
        Bearing damping D_b (N s/m, N m s/rad).
    damping_compliance : numpy.ndarray, shape (n, n)
        Bore damping compliance C_D, C_h(w) = C - i w C_D + O(w^2) (m s/N, ...).

    Returns
    -------
    numpy.ndarray, shape (n, n)
        D_s = A^T D_b A + K_s C_D K_s, A = (I + C K_b)^-1, K_s = K_b A (N s/m, ...).
    """
    n = len(k_bearing)
    a = np.linalg.solve(np.eye(n) + compliance @ k_bearing, np.eye(n))
    k_s = k_bearing @ a
    out = a.T @ d_bearing @ a + k_s @ damping_compliance @ k_s.T
    return 0.5 * (out + out.T)


def series_impedance(k_bearing: np.ndarray, d_bearing: np.ndarray, bore_compliance: np.ndarray,
                     omega: float) -> np.ndarray:
    """Exact complex stiffness of the bearing in series with a bore at one frequency.

    Parameters
    ----------
    k_bearing, d_bearing : numpy.ndarray, shape (n, n)
        Bearing stiffness and damping (N/m, N s/m, ...).
    bore_compliance : numpy.ndarray, shape (n, n)
        The bore's complex compliance at ``omega`` (m/N, ...).
    omega : float
        Circular frequency (rad/s).

    Returns
    -------
    numpy.ndarray, shape (n, n), complex
        Z_s = Z_b (I + C_h Z_b)^-1, Z_b = K_b + i omega D_b (N/m, ...).
    """
    z_b = k_bearing + 1j * omega * d_bearing
    n = len(z_b)
    return z_b @ np.linalg.solve(np.eye(n) + bore_compliance @ z_b, np.eye(n))


def bore_damping_compliance(housing: ReducedHousing, name: str) -> np.ndarray:
    """The first-order damping term of a bore's compliance, in the housing frame.

    C(w) = R (K + i w D)^-1 R^T = C - i w R K^-1 D K^-1 R^T + O(w^2); with the
    Craig-Bampton block structure (K_bq = 0) this is the same term as the static
    housing's (`housing.static_damping`), so both series couplings take the same
    housing damping.

    Parameters
    ----------
    housing : ReducedHousing
        The housing (its `damping` model, modes included).
    name : str
        Bore name.

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        C_D = R K^-1 D K^-1 R^T (m s/N, s/N, rad s/(N m) by coordinate).
    """
    rows = housing.bores[name].rows
    x = la.solve(housing.stiffness, rows.T, assume_a="pos")
    out = x.T @ housing.damping_matrix() @ x
    return 0.5 * (out + out.T)
