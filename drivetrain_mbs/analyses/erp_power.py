"""Equivalent radiated power (ERP) of vibrating surface patches: the formula and its levels.

ERP (the damping article's eq. 3, the usual FE-solver convention):

    ERP = f_RLF * 1/2 * rho * c * sum_i A_i v_i^2

with v_i the amplitude of the normal velocity of surface patch i (so 1/2 v_i^2
is its mean square), A_i its area, rho and c the density and speed of sound of
the air, f_RLF the radiation loss factor (1: every patch radiates as a plane
wave). Powers of different frequencies add. Defaults: air at 20 degC and
1 atm, rho = 1.204 kg/m^3, c = 343 m/s; decibels re 1e-12 W. The analyses
(`erp_spectrum`, `erp_history`, `ErpField`) build on these functions.
"""

from __future__ import annotations

import numpy as np

from drivetrain_base.validation import check_real
from ..errors import ModelError
from .argument_checks import check_array

RHO_AIR = 1.204
"""Density of air at 20 degC, 101.325 kPa (kg/m^3)."""
C_AIR = 343.0
"""Speed of sound in air at 20 degC (m/s)."""
ERP_REFERENCE = 1e-12
"""Reference power of ERP levels (W)."""


def erp(areas, normal_velocity, rho: float = RHO_AIR, c: float = C_AIR,
        loss_factor: float = 1.0):
    """Equivalent radiated power of patches vibrating with given normal velocity amplitudes.

    Parameters
    ----------
    areas : array_like, shape (p,)
        Patch areas (m^2).
    normal_velocity : array_like, shape (..., p)
        Normal velocity amplitudes, real or complex (m/s); the last axis runs over
        the patches.
    rho : float, optional
        Air density (kg/m^3).
    c : float, optional
        Speed of sound (m/s).
    loss_factor : float, optional
        Radiation loss factor f_RLF (-).

    Returns
    -------
    float or numpy.ndarray
        f_RLF / 2 rho c sum A |v|^2 over the last axis (W).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> round(dm.erp([0.5, 0.5], [1e-3, 1e-3]), 9)   # 0.5 * 1.204 * 343 * 1 m^2 * 1e-6
    0.000206486
    """
    a = check_array(areas, "areas")
    v = check_array(normal_velocity, "normal_velocity", complex_values=True)
    if v.shape[-1:] != a.shape:
        raise ModelError(f"needs one velocity per patch ({a.shape[0]}), got shape {v.shape}",
                         "normal_velocity")
    if np.any(a < 0.0):
        raise ModelError("patch areas must not be negative", "areas")
    power = np.abs(v) ** 2 @ a if v.ndim > 1 else float(np.abs(v) ** 2 @ a)
    return erp_factor(rho, c, loss_factor) * power


def erp_factor(rho: float = RHO_AIR, c: float = C_AIR, loss_factor: float = 1.0) -> float:
    """The factor f_RLF rho c / 2 of eq. 3 (kg/(m^2 s)).

    Parameters
    ----------
    rho : float, optional
        Air density (kg/m^3).
    c : float, optional
        Speed of sound (m/s).
    loss_factor : float, optional
        Radiation loss factor (-).

    Returns
    -------
    float
        The factor (W per m^2 and (m/s)^2 of amplitude).
    """
    return 0.5 * _positive(rho, "rho", "kg/m^3") * _positive(c, "c", "m/s") * check_real(
        loss_factor, "loss_factor", unit="-", minimum=0.0)


def surface_erp(areas, normals, velocity, rho: float = RHO_AIR, c: float = C_AIR,
                loss_factor: float = 1.0) -> np.ndarray:
    """ERP of each patch from the velocity vectors of its centroid.

    Parameters
    ----------
    areas : array_like, shape (p,)
        Patch areas (m^2).
    normals : array_like, shape (p, 3)
        Outward unit normals (-).
    velocity : array_like, shape (..., p, 3)
        Velocity amplitude vectors, real or complex (m/s).
    rho : float, optional
        Air density (kg/m^3).
    c : float, optional
        Speed of sound (m/s).
    loss_factor : float, optional
        Radiation loss factor (-).

    Returns
    -------
    numpy.ndarray, shape (..., p)
        f_RLF / 2 rho c A |n . v|^2 per patch (W): only the normal component radiates.
    """
    a = check_array(areas, "areas")
    n = check_array(normals, "normals")
    v = check_array(velocity, "velocity", complex_values=True)
    if np.any(a < 0.0):
        raise ModelError("patch areas must not be negative", "areas")
    if n.shape != a.shape + (3,) or v.shape[-2:] != n.shape:
        raise ModelError(f"needs (p,) areas, (p, 3) normals and (..., p, 3) velocities, got "
                         f"{a.shape}, {n.shape}, {v.shape}", "velocity")
    v_n = np.einsum("...pk,pk->...p", v, n)
    return erp_factor(rho, c, loss_factor) * np.abs(v_n) ** 2 * a


def erp_db(power, reference: float = ERP_REFERENCE):
    """ERP level in decibels: 10 log10(ERP / reference).

    Parameters
    ----------
    power : float or array_like
        ERP (W).
    reference : float, optional
        Reference power (W).

    Returns
    -------
    float or numpy.ndarray
        Level (dB); -inf for zero power.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> float(dm.erp_db(1e-3))    # 1 mW re 1 pW
    90.0
    """
    ref = _positive(reference, "reference", "W")
    p = check_array(power, "power")
    if np.any(p < 0.0):
        raise ModelError("ERP must not be negative", "power")
    with np.errstate(divide="ignore"):
        out = 10.0 * np.log10(p / ref)
    return float(out) if out.ndim == 0 else out


def _positive(value, path: str, unit: str) -> float:
    return check_real(value, path, unit=unit, minimum=0.0, strict_minimum=True)
