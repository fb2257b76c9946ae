"""Ball bearings as stiffness laws: deep-groove and angular-contact.

Jones's quasi-static ball-bearing model (A. B. Jones, "A general theory for
elastically constrained ball and radial roller bearings under arbitrary load
and speed conditions", J. Basic Eng. 82, 1960; Harris and Kotzalas, *Rolling
Bearing Analysis*, 5th ed., vol. 2, ch. 3): per ball, Hertz point contacts at
the inner and outer raceway with the exact elliptic-integral constants
(`hertz`), the contact angle following the groove-centre geometry (it grows
with axial load and closes the clearance), centrifugal force and the
gyroscopic moment with speed (`ball_kernel`). The rings are rigid; the
groove-centre locus of the inner ring has radius
R_i = d_m / 2 + (f_i - 0.5) D_w cos(alpha_0), which is the lever of the
tilting moments. The orbital and spin speeds follow the nominal kinematics
of an inner ring rotating in a stationary outer ring
(omega_c = omega (1 - gamma) / 2, omega_R = omega d_m (1 - gamma^2) / (2 D_w),
gamma = D_w cos(alpha_0) / d_m); the contact constants are evaluated at
the nominal contact angle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ... import _jit
from drivetrain_base.validation import check_real
from ...errors import ModelError, SolverError
from . import ball_kernel
from .hertz import ball_raceway_contacts, series_constant
from .rolling_bearing import (RollingBearing, check_angular_contact, element_azimuths,
                              shared_parameters)
from .rolling_geometry import BallGeometry, ball_geometry

_DEG = math.pi / 180.0
_NO_WARM = (np.zeros((0, 6), complex), np.zeros(0, complex))


class _BallModel:
    """Precomputed arrays and constants of one ball bearing."""

    carries_moment = False

    def __init__(self, geometry: BallGeometry, modulus: float, density: float,
                 offset: tuple[float, float], orientation: int) -> None:
        self.geometry = g = geometry
        inner, outer = ball_raceway_contacts(g.diameter, g.pitch_diameter, g.contact_angle,
                                             g.inner_conformity, g.outer_conformity, modulus)
        self.k_inner = inner.load_deflection_constant
        self.k_outer = outer.load_deflection_constant
        self.k = series_constant(self.k_inner, self.k_outer, 1.5)
        self.start = complex(g.groove_distance * math.cos(g.contact_angle) - offset[1],
                             g.groove_distance * math.sin(g.contact_angle) - offset[0])
        psi = element_azimuths(g.count)
        self.lever = 0.5 * g.pitch_diameter + (g.inner_conformity - 0.5) * g.diameter * math.cos(
            g.contact_angle)
        s = float(orientation)
        self.rows = (np.column_stack([np.cos(psi), np.sin(psi), 0 * psi, 0 * psi, 0 * psi])
                     + 1j * s * np.column_stack([0 * psi, 0 * psi, np.ones_like(psi),
                                                 self.lever * np.sin(psi),
                                                 -self.lever * np.cos(psi)]))
        self.azimuths = psi
        self.mass = density * math.pi * g.diameter ** 3 / 6.0
        self._kinematics: dict = {}
        self._last = None
        self.active = (0, 1, 2, 3, 4)
        ref = 1.5 * self.k * math.sqrt(1e-5) * g.count
        self.scale = np.array([ref / 2, ref / 2, ref * max(math.sin(g.contact_angle) ** 2, 0.05),
                               ref * self.lever ** 2 / 4, ref * self.lever ** 2 / 4])

    def kinematics(self, speed: float) -> dict:
        """Centrifugal force and gyroscopic friction coefficient at a speed (rad/s)."""
        cached = self._kinematics.get(speed)
        if cached is not None:
            return cached
        g = self.geometry
        gamma = g.diameter * math.cos(g.contact_angle) / g.pitch_diameter
        orbit = 0.5 * speed * (1.0 - gamma)
        spin = 0.5 * speed * g.pitch_diameter / g.diameter * (1.0 - gamma ** 2)
        inertia = self.mass * g.diameter ** 2 / 10.0
        centrifugal = 0.5 * self.mass * g.pitch_diameter * orbit ** 2
        outer, inner = (g.outer_conformity - 0.5) * g.diameter, (g.inner_conformity - 0.5
                                                                  ) * g.diameter
        kin = {"inner_length": inner, "outer_length": outer,
               "inner_stiffness": self.k_inner, "outer_stiffness": self.k_outer,
               "stiffness": self.k, "groove_distance": g.groove_distance,
               "centrifugal": centrifugal, "gyroscopic": 2.0 * inertia * spin * orbit / g.diameter,
               "rest": (outer + (centrifugal / self.k_outer) ** (2 / 3),
                        inner + (centrifugal / self.k_inner) ** (2 / 3))}
        if len(self._kinematics) > 16:
            self._kinematics.clear()
        self._kinematics[speed] = kin
        return kin

    def evaluate(self, u: np.ndarray, speed: float, tangent: bool = True):
        """Forces (5,), tangent (5, 5) or None, and element results at a displacement and speed.

        With speed, the ball centres of the previous call at the same speed,
        moved by their first-order response dX/dA to the change of A, start
        the Newton iteration when A moved less than 2 um: successive calls
        along a trajectory converge in one or two steps. The compiled kernel
        (`ball_jit`) is used unless `drivetrain_mbs._jit` says otherwise.
        """
        if _jit.enabled():
            return self._evaluate_compiled(u, speed)
        a = self.start + self.rows @ u
        if speed == 0.0:
            elements = ball_kernel.static_elements(a, self.geometry.groove_distance, self.k)
        else:
            kin = self.kinematics(speed)
            last = self._last  # ("numpy", speed, A, centres, dX/dA) of the previous call
            start = None
            change = None if last is None or last[:2] != ("numpy", speed) else a - last[2]
            if change is not None and np.abs(change).max() < 2e-6:
                start = last[3] + last[4][0] * change + last[4][1] * np.conj(change)
            try:
                elements = ball_kernel.speed_elements(a, kin, start, tangent)
            except SolverError:
                if start is None:
                    raise
                elements = ball_kernel.speed_elements(a, kin, None, tangent)
            self._last = ("numpy", speed, a, elements["centres"], elements["follow"])
        forces, stiff = ball_kernel.assemble(elements, self.rows)
        return forces, stiff, elements

    def compiled_law(self, speed: float) -> tuple:
        """The compiled kernel, its fixed arguments at a speed and its cold warm-start state.

        ``kernel(u, *arguments, *cold)`` is `ball_jit.evaluate` (see there).
        """
        from . import ball_jit  # local: imports numba, only at the first compiled call
        kin = self.kinematics(speed)
        packed = kin.get("packed")
        if packed is None:
            packed = kin["packed"] = ball_jit.constants(kin)
        return ball_jit.evaluate, (self.rows, self.start, packed, speed != 0.0), _NO_WARM

    def _evaluate_compiled(self, u: np.ndarray, speed: float):
        """`evaluate` through the compiled kernel (warm start as described there)."""
        from . import ball_jit  # local: imports numba, only at the first compiled call
        kin = self.kinematics(speed)
        packed = kin.get("packed")
        if packed is None:
            packed = kin["packed"] = ball_jit.constants(kin)
        last = self._last  # ("compiled", speed, element results, A) of the previous call
        warm = last[2:] if last is not None and last[:2] == ("compiled", speed) else _NO_WARM
        forces, stiff, out, loads, a, status = ball_jit.evaluate(
            u, self.rows, self.start, packed, speed != 0.0, warm[0], warm[1])
        if status:
            raise SolverError(f"the equilibrium of ball {status - 1} with centrifugal and "
                              "gyroscopic loads did not converge", cause="ball_equilibrium")
        if speed:
            self._last = ("compiled", speed, out, a)
        elements = {"force": out[:, 0], "c": out[:, 1], "d": out[:, 2], "load": loads[:, 0],
                    "angle": loads[:, 1], "outer_load": loads[:, 2], "outer_angle": loads[:, 3]}
        if speed:
            elements["centres"], elements["follow"] = out[:, 3], (out[:, 4], out[:, 5])
        return forces, stiff, elements

    def preload_approach(self) -> float:
        """Element approach at u = 0 (m); positive for an interference."""
        return abs(self.start) - self.geometry.groove_distance

    def c0_approach(self, static_load_rating: float) -> float:
        """Element approach under the element load at C_0, 5 C_0 / (Z cos alpha) (m)."""
        g = self.geometry
        q = 5.0 * static_load_rating / (g.count * max(math.cos(g.contact_angle), 0.2))
        return (q / self.k) ** (2.0 / 3.0)


@dataclass(frozen=True)
class _BallBearing(RollingBearing):
    """Shared fields of the ball bearings (see the subclasses)."""

    _exponent: ClassVar[float] = 1.5
    ball_count: int | None = None
    ball_diameter: float | None = None
    pitch_diameter: float | None = None
    inner_conformity: float | None = None
    outer_conformity: float | None = None
    youngs_modulus: float = 207e9
    poissons_ratio: float = 0.3
    density: float = 7850.0
    designation: str = ""

    def _check_optional(self) -> None:
        self._check_elements("ball_count", 200, ("ball_diameter", "pitch_diameter"))
        for key in ("inner_conformity", "outer_conformity"):
            value = getattr(self, key)
            if value is not None:
                object.__setattr__(self, key, check_real(value, key, unit="1", minimum=0.5,
                                                         strict_minimum=True, maximum=0.6))
        if not isinstance(self.designation, str):
            raise ModelError("must be text", "designation")

    def _ball_geometry(self, angle: float, conformity=None) -> BallGeometry:
        return ball_geometry(self.bore, self.outer_diameter, self.static_load_rating, angle,
                             self.modulus, count=self.ball_count, diameter=self.ball_diameter,
                             pitch_diameter=self.pitch_diameter,
                             conformity=conformity or (self.inner_conformity,
                                                       self.outer_conformity))

    def _finish(self, geometry: BallGeometry, offset, orientation: int) -> _BallModel:
        model = _BallModel(geometry, self.modulus, self.density, offset, orientation)
        _check_clearance(model, self.static_load_rating, offset)
        return model


def _check_clearance(model: _BallModel, c0: float, offset) -> None:
    """Refuse clearances that leave the grooves or preloads beyond the C_0 element load."""
    g = model.geometry
    # the balls first touch under a thrust at cos(alpha_f) = A_r / BD (A_r: radial groove offset)
    if model.start.real < math.cos(60 * _DEG) * g.groove_distance:
        raise ModelError(f"a clearance of {offset[1] * 2e6:.4g} um radial / {offset[0] * 1e6:.4g} "
                         f"um axial exceeds the groove geometry ((f_i + f_o - 1) D_w = "
                         f"{g.groove_distance * 1e6:.4g} um)", "radial_clearance")
    interference = model.preload_approach()
    limit = model.c0_approach(c0)
    if interference > limit:
        field = "axial_clearance" if abs(offset[0]) > abs(offset[1]) else "radial_clearance"
        raise ModelError(f"the interference compresses each ball by {interference * 1e6:.3g} um, "
                         f"beyond the preload range (the {limit * 1e6:.3g} um of the element "
                         "load at C_0)", field)


@shared_parameters
@dataclass(frozen=True)
class DeepGrooveBallBearing(_BallBearing):
    """Single-row deep-groove ball bearing (Jones's model with Hertz contacts).

    Parameters
    ----------
    {catalog}
    radial_clearance : float, optional
        Diametral clearance P_d (m); negative for an interference fit preload.
    ball_count : int, optional
        Number of balls; estimated from C_0 when omitted (`rolling_geometry`).
    ball_diameter : float, optional
        Ball diameter (m); estimated when omitted.
    pitch_diameter : float, optional
        Pitch diameter (m); (d + D) / 2 when omitted.
    inner_conformity : float, optional
        Inner groove radius over ball diameter (-); 0.52 when omitted.
    outer_conformity : float, optional
        Outer groove radius over ball diameter (-); 0.53 when omitted.
    {material}
    axial_clearance : float, optional
        Catalog axial play P_a (m). With a radial clearance it fixes the
        groove-centre distance (f_i + f_o - 1) D_w = ((P_a/2)^2 + (P_d/2)^2) / P_d
        (the conformities are then split 0.01 apart, as 0.52 / 0.53);
        omitted: it follows from the conformities.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> from drivetrain_mbs.units import mm
    >>> b = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3,
    ...                              ball_count=10, ball_diameter=12.7 * mm)
    >>> u = b.displacement_for_load([2000.0, 0, 0, 0, 0])
    >>> round(float(u[0]) * 1e6, 1), round(float(b.stiffness_at([2000.0, 0, 0, 0, 0])[0, 0]) / 1e6)
    (18.6, 162)
    """

    kind: ClassVar[str] = "deep_groove_ball"
    axial_clearance: float | None = None

    def _build(self) -> _BallModel:
        self._check_optional()
        conformity = None
        if self.axial_clearance is not None:
            play = check_real(self.axial_clearance, "axial_clearance", unit="m", minimum=0.0,
                              strict_minimum=True, plausible=(1e-7, 5e-3))
            object.__setattr__(self, "axial_clearance", play)
            conformity = self._conformity_from_play(play)
        geometry = self._ball_geometry(0.0, conformity)
        return self._finish(geometry, (0.0, 0.5 * self.radial_clearance), 1)

    def _conformity_from_play(self, play: float) -> tuple[float, float]:
        if self.radial_clearance <= 0.0:
            raise ModelError("an axial play needs a positive radial clearance to fix the groove "
                             "geometry", "axial_clearance")
        if self.inner_conformity is not None or self.outer_conformity is not None:
            raise ModelError("give either the axial play or the groove conformities, not both",
                             "axial_clearance")
        half_r, half_a = 0.5 * self.radial_clearance, 0.5 * play
        distance = (half_a ** 2 + half_r ** 2) / (2.0 * half_r)
        conformity = None
        for _ in range(4):  # an estimated ball size depends (weakly) on the conformities
            ball = self._ball_geometry(0.0, conformity).diameter
            total = distance / ball
            if not 0.02 <= total <= 0.2:
                raise ModelError(f"axial play {play * 1e6:.4g} um and radial clearance "
                                 f"{self.radial_clearance * 1e6:.4g} um imply f_i + f_o - 1 = "
                                 f"{total:.3g} for {ball * 1e3:.4g} mm balls (expected "
                                 "0.02-0.2)", "axial_clearance")
            conformity = (0.5 + 0.5 * total - 0.005, 0.5 + 0.5 * total + 0.005)
        return conformity


@shared_parameters
@dataclass(frozen=True)
class AngularContactBallBearing(_BallBearing):
    """Single-row angular-contact ball bearing, one thrust direction.

    Parameters
    ----------
    {catalog}
    radial_clearance : float, optional
        Diametral clearance (m) added to the free geometry.
    ball_count : int, optional
        Number of balls; estimated from C_0 when omitted.
    ball_diameter : float, optional
        Ball diameter (m); estimated when omitted.
    pitch_diameter : float, optional
        Pitch diameter (m); (d + D) / 2 when omitted.
    inner_conformity : float, optional
        Inner groove radius over ball diameter (-); 0.52 when omitted.
    outer_conformity : float, optional
        Outer groove radius over ball diameter (-); 0.53 when omitted.
    {material}
    contact_angle : float, optional
        Free (nominal) contact angle (rad); 40 deg (series 72 B / 73 B) when omitted.
    axial_clearance : float, optional
        Axial play of the mounted bearing in its thrust direction (m);
        negative for an axial preload displacement.
    orientation : int, optional
        +1: carries the inner ring's axial load toward +z (reaction toward
        -z); -1: the other way.
    """

    kind: ClassVar[str] = "angular_contact_ball"
    contact_angle: float | None = None
    axial_clearance: float = 0.0
    orientation: int = 1

    def _build(self) -> _BallModel:
        self._check_optional()
        angle, play = check_angular_contact(self, 40 * _DEG, 60 * _DEG)
        geometry = self._ball_geometry(angle)
        return self._finish(geometry, (play, 0.5 * self.radial_clearance), self.orientation)
