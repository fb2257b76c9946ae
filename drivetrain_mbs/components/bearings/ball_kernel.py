"""Vectorised ball-element laws: Hertz contacts, ball equilibrium with speed.

Each ball lives in the plane of the bearing axis and its azimuth. Plane
vectors are complex numbers v = v_r + i v_a (radial real part, axial
imaginary part), so a unit normal is n = cos(alpha) + i sin(alpha). The
inner-ring groove curvature centre sits at A relative to the outer-ring one;
the contacts act along the lines from the ball centre to the two groove
centres (Jones's model, as in Harris and Kotzalas, *Rolling Bearing
Analysis*, 5th ed., vol. 2, ch. 3).

A contact is a tension-only "rope" between the ball centre and a groove
centre with natural length L = (f - 0.5) D and force Q = K delta^1.5 on
compression delta; its Hessian acts on a plane vector as
v -> (Q' + Q/d)/2 v + (Q' - Q/d)/2 n^2 conj(v). At zero speed the two
contacts are in series along A and the element law is closed form. With
speed the ball centre X is found by Newton's method from its equilibrium
under the two contact forces, the centrifugal force F_c (radially out) and
the friction that carries the gyroscopic moment at the outer raceway
("outer raceway control": tangential force 2 M_g / D perpendicular to the
outer normal, M_g = J omega_R omega_c sin(alpha_o)).

The element returns the force on the inner ring f and its tangent -df/dA
as a real-linear map v -> C v + D conj(v). Without gyroscopic moments the
law derives from a potential and the tangent is symmetric; the gyroscopic
friction is a follower force and makes it slightly unsymmetric.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...errors import SolverError

_MAX_ITERATIONS = 40


def _contact(vec, length, stiffness):
    """Rope contact: distance, unit normal, load Q and dQ/ddelta (zero speed)."""
    dist = np.abs(vec)
    normal = vec / dist
    approach = np.maximum(dist - length, 0.0)
    root = np.sqrt(approach)
    return dist, normal, stiffness * approach * root, 1.5 * stiffness * root


def static_elements(a: np.ndarray, groove_distance: float,
                    stiffness: float) -> dict[str, np.ndarray]:
    """Ball elements at zero speed: inner and outer contact in series along A.

    Parameters
    ----------
    a : numpy.ndarray of complex, shape (Z,)
        Inner groove centre relative to the outer one, radial + i axial (m).
    groove_distance : float
        (f_i + f_o - 1) D, the length of A at first contact (m).
    stiffness : float
        Series constant K of both contacts, Q = K delta^1.5 (N/m^1.5).

    Returns
    -------
    dict
        ``force`` on the inner ring (complex, N), tangent map ``c, d``
        (N/m), ``load`` Q (N) and ``angle``, ``outer_load``, ``outer_angle``.
    """
    dist, normal, load, slope = _contact(a, groove_distance, stiffness)
    geo = load / dist
    angle = np.angle(normal)
    return {"force": -load * normal, "c": 0.5 * (slope + geo) + 0j,
            "d": 0.5 * (slope - geo) * normal * normal, "load": load, "angle": angle,
            "outer_load": load, "outer_angle": angle}


def _predictor(a, kin):
    """Start for the ball centres: zero-speed split, pushed out by F_c.

    Balls loaded beyond F_c stay on the line of A with the outer approach of
    Q + F_c cos(alpha); lighter ones rest at the outer groove bottom, or,
    where the inner shoulder is in the way (angular contact), at the point
    that touches both raceways.
    """
    dist = np.abs(a)
    normal = a / dist
    load = kin["stiffness"] * np.maximum(dist - kin["groove_distance"], 0.0) ** 1.5
    fc = kin["centrifugal"]
    line = normal * (kin["outer_length"]
                     + ((load + fc * normal.real) / kin["outer_stiffness"]) ** (2 / 3))
    out, r_i = kin["rest"]
    along = (dist * dist + (out * out - r_i * r_i)) / (2.0 * dist)
    across = 1j * np.sqrt(np.maximum(out * out - along * along, 0.0))
    wedged = normal * (along + np.where((normal * across).real >= 0.0, across, -across))
    rest = np.where(np.abs(a - out) <= kin["inner_length"], out + 0j, wedged)
    return np.where(load > fc, line, rest)


class _Balls:
    """Stacked outer (first Z) and inner (last Z) contacts of all balls."""

    def __init__(self, a, kin):
        self.a, self.kin, self.z = a, kin, a.size
        z = a.size
        stacked = kin.get(("stacked", z))
        if stacked is None:  # per speed and ball count: kept in the speed's kinematics
            stacked = kin[("stacked", z)] = (
                np.repeat([kin["outer_length"], kin["inner_length"]], z),
                np.repeat([kin["outer_stiffness"], kin["inner_stiffness"]], z))
        self.lengths, self.constants = stacked
        self.vec = np.empty(2 * z, complex)

    def state(self, x):
        """Residual of the ball equilibrium at centres x; keeps the contact state."""
        z, vec = self.z, self.vec
        vec[:z] = x
        np.subtract(self.a, x, out=vec[z:])
        self.dist = dist = np.abs(vec)
        self.normal = normal = vec / dist
        approach = np.maximum(dist - self.lengths, 0.0)
        root = np.sqrt(approach)
        self.load = self.constants * approach * root
        self.slope = 1.5 * self.constants * root
        push = self.load * normal
        n_o = normal[:z]
        return push[:z] - push[z:] - self.kin["centrifugal"] - (
            1j * self.kin["gyroscopic"]) * n_o.imag * n_o

    def jacobian(self):
        """d(residual)/dx as v -> p v + s conj(v), and the contact Hessian maps."""
        z, normal = self.z, self.normal
        geo = self.load / self.dist
        self.h_c = 0.5 * (self.slope + geo)
        self.h_d = 0.5 * (self.slope - geo) * normal * normal
        friction = (0.5 * self.kin["gyroscopic"] / self.dist[:z]) * normal[:z]
        p = self.h_c[:z] + self.h_c[z:] - friction
        s = self.h_d[:z] + self.h_d[z:] + friction * normal[:z] * normal[:z]
        return p, s


def speed_elements(a: np.ndarray, kin: dict[str, Any], start: np.ndarray | None = None,
                   tangent: bool = True) -> dict[str, np.ndarray]:
    """Ball elements with centrifugal and gyroscopic loads (Newton on each ball centre).

    Parameters
    ----------
    a : numpy.ndarray of complex, shape (Z,)
        Inner groove centre relative to the outer one (m).
    kin : dict
        ``inner_length, outer_length, groove_distance`` (m),
        ``inner_stiffness, outer_stiffness, stiffness`` (N/m^1.5),
        ``centrifugal`` F_c (N), ``gyroscopic`` 2 J omega_R omega_c / D (N)
        and ``rest`` (outer and inner contact radius under F_c alone, m).
    start : numpy.ndarray of complex, optional
        Ball centres to start from (m); the predictor when omitted.
    tangent : bool, optional
        Also condense the tangent (else ``c, d`` are omitted).

    Returns
    -------
    dict
        As `static_elements`, plus ``centres`` (complex, m) and ``follow``,
        the map dX/dA (for a warm start after a small change of A).
    """
    balls = _Balls(a, kin)
    guess = _predictor(a, kin) if start is None else start
    with np.errstate(divide="ignore", invalid="ignore"):
        out = _newton(balls, guess, tangent, safe=False)
    if out is None:  # rare: plain Newton strayed; again with step control from the predictor
        out = _newton(balls, _predictor(a, kin), tangent, safe=True)
    if out is None:
        raise SolverError("the ball equilibrium with centrifugal and gyroscopic loads did not "
                          "converge", cause="ball_equilibrium")
    return out


def _newton(balls, x, tangent, safe):
    """Newton iteration on the ball centres; None if it does not converge."""
    kin, z = balls.kin, balls.z
    res = balls.state(x)
    # Newton converges quadratically: below this residual one more (linear)
    # correction, applied to the forces, leaves errors of ~1e-12 of the load
    # (the tangent is taken before it: ~1e-6).
    tol = 1e-6 * (kin["centrifugal"] + kin["gyroscopic"] + 1.0 + balls.load[z:].max())
    seat, cap = kin["rest"][0], 0.5 * kin["inner_length"]
    for _ in range(_MAX_ITERATIONS if safe else 8):
        p, s = balls.jacobian()
        det = p.real ** 2 + p.imag ** 2 - np.abs(s) ** 2
        if not safe and not np.all((det > 0.0) | (det < 0.0)):
            # singular: an unloaded ball at a crawling speed, whose outer friction terms
            # cancel (|p| = |s|); the safe pass below takes no step for it
            return None
        if safe:
            det = np.where(det > 0.0, det, np.inf)
        step = (np.conj(p) * res - s * np.conj(res)) / det
        error = np.abs(res).max()
        if error <= tol:
            return _condense(balls, p, s, det, x, step, tangent)
        if not error < 1e12 * tol:
            return None
        if safe:
            size = np.abs(step)
            step = np.where(size > cap, step * (cap / np.maximum(size, cap)), step)
        x = x - step
        if safe:  # a ball off its outer raceway (both contacts open) is put back on it
            reach = np.abs(x)
            x = np.where(reach > kin["outer_length"], x, x * (seat / reach))
        res = balls.state(x)
    return None


def _condense(balls, p, s, det, centres, step, tangent):
    """Element law from the ball equilibrium: k = H_i - H_i J^-1 H_i, f = -Q_i n_i.

    ``step`` is the last Newton step (not yet taken): the force gets its
    first-order effect H_i (-step).
    """
    z = balls.z
    n_i, q_i = balls.normal[z:], balls.load[z:]
    h_c, h_d = balls.h_c[z:], balls.h_d[z:]
    inv_c, inv_d = np.conj(p) / det, -s / det
    # dX/dA = J^-1 H_i; the tangent is H_i - H_i J^-1 H_i (maps v -> c v + d conj(v))
    m_c, m_d = inv_c * h_c + inv_d * np.conj(h_d), inv_c * h_d + inv_d * h_c
    force = -q_i * n_i - (h_c * step + h_d * np.conj(step))
    out = {"force": force, "load": q_i, "angle": np.angle(n_i),
           "outer_load": balls.load[:z], "outer_angle": np.angle(balls.normal[:z]),
           "centres": centres - step, "follow": (m_c, m_d)}
    if tangent:
        out["c"] = h_c - (h_c * m_c + h_d * np.conj(m_d))
        out["d"] = h_d - (h_c * m_d + h_d * np.conj(m_c))
    return out


def assemble(elements: dict[str, np.ndarray],
             rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bearing forces and tangent from the element laws and the kinematic rows.

    Parameters
    ----------
    elements : dict
        ``force`` (complex, N) and tangent map ``c, d`` (N/m) per element.
    rows : numpy.ndarray of complex, shape (Z, 5)
        dA/du per element, radial + i axial.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Forces (5,) and tangent stiffness -dF/du (5, 5).
    """
    conj = rows.conj().T
    forces = (conj @ elements["force"]).real
    if "c" not in elements:
        return forces, None
    stiff = ((conj * elements["c"]) @ rows + (conj * elements["d"]) @ rows.conj()).real
    return forces, stiff
