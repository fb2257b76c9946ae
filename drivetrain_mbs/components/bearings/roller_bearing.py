"""Roller bearings as stiffness laws: cylindrical and tapered.

Line contacts sliced into laminae (`roller_kernel`) with Palmgren's
load-deflection law, so the radial stiffness grows as F^(1/10) and a tilted
ring loads the roller ends (uncrowned rollers of the effective length L_we:
the tilting stiffness is an upper bound for crowned rollers). The contact
angle of a tapered roller bearing is the cup angle; the cone-rib load and
the roller's own taper are neglected (Harris and Kotzalas's simplified
tapered-bearing analysis), so the rollers act along one normal
n = (sin alpha, cos alpha) in each roller's axial plane. Speed enters
through the roller's centrifugal force (no gyroscopic moment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ... import _jit
from drivetrain_base.validation import check_int, check_real
from ...errors import ModelError, SolverError
from . import roller_kernel
from .hertz import LINE_EXPONENT, line_contact_constant
from .rolling_bearing import (RollingBearing, check_angular_contact, element_azimuths,
                              shared_parameters)
from .rolling_geometry import RollerGeometry, roller_geometry

STANDSTILL = 1e-15
"""Centrifugal deflection of a roller lamina below which a speed counts as standstill (m)."""

_DEG = math.pi / 180.0
_NO_WARM = (np.zeros((0, 13)), np.zeros((0, 2)))


class _RollerModel:
    """Precomputed arrays and constants of one roller bearing."""

    carries_moment = True

    def __init__(self, geometry: RollerGeometry, modulus: float, density: float, gap: float,
                 orientation: int, slices: int) -> None:
        self.geometry = g = geometry
        self.k_one = line_contact_constant(g.length, modulus) / slices
        self.k = self.k_one / 2.0 ** LINE_EXPONENT
        self.xi = (np.arange(slices) + 0.5) / slices * g.length - 0.5 * g.length
        self.weights = roller_kernel.lamina_weights(self.xi)
        self.gap = gap
        psi = element_azimuths(g.count)
        sin, cos, s = math.sin(g.contact_angle), math.cos(g.contact_angle), float(orientation)
        self.lever = 0.5 * (g.pitch_diameter - g.diameter * cos)
        zeros = np.zeros_like(psi)
        self.b_w = np.column_stack([cos * np.cos(psi), cos * np.sin(psi),
                                    s * sin * np.ones_like(psi),
                                    s * sin * self.lever * np.sin(psi),
                                    -s * sin * self.lever * np.cos(psi)])
        self.b_p = np.column_stack([zeros, zeros, zeros, s * np.sin(psi), -s * np.cos(psi)])
        self.azimuths = psi
        self.mass = density * math.pi * g.diameter ** 2 * g.length / 4.0
        self._last = None
        self.active = (0, 1, 2, 3, 4) if sin > 0.0 else (0, 1, 3, 4)
        ref = LINE_EXPONENT * self.k * slices * 1e-5 ** (1.0 / 9.0) * g.count
        self.scale = np.array([ref / 2, ref / 2, ref * max(sin ** 2, 0.05),
                               ref * (self.lever ** 2 * sin ** 2 + g.length ** 2 / 12) / 2,
                               ref * (self.lever ** 2 * sin ** 2 + g.length ** 2 / 12) / 2])

    def centrifugal(self, speed: float) -> float:
        """Normal component of a roller's centrifugal force at a speed (N)."""
        g = self.geometry
        cos = math.cos(g.contact_angle)
        orbit = 0.5 * speed * (1.0 - g.diameter * cos / g.pitch_diameter)
        return 0.5 * self.mass * g.pitch_diameter * orbit ** 2 * cos

    def evaluate(self, u: np.ndarray, speed: float):
        """Forces (5,), tangent (5, 5) and element results at a displacement and speed.

        The compiled kernel (`roller_jit`) is used unless `drivetrain_mbs._jit`
        says otherwise; both warm-start the roller equilibrium as
        `_speed_elements` describes. A speed whose centrifugal load would press a
        roller's lamina in by less than `STANDSTILL` is standstill
        (about 0.01 rad/s for the EV's rollers): an all but unloaded roller has
        no contact to solve its equilibrium on (at 2e-160 rad/s the Newton
        iteration found none), and the load it neglects is far below rounding.
        """
        if speed != 0.0 and self.centrifugal(speed) < self.k_one * STANDSTILL ** LINE_EXPONENT:
            speed = 0.0
        if _jit.enabled():
            forces, stiff, elements = self._compiled(u, speed)
        else:
            w, phi = self.b_w @ u, self.b_p @ u
            if speed == 0.0:
                elements = roller_kernel.static_elements(w, phi, self.xi, self.gap, self.k)
            else:
                elements = self._speed_elements(w, phi, speed)
            forces, stiff = roller_kernel.assemble(elements, self.b_w, self.b_p)
        elements["angle"] = np.full(self.geometry.count, self.geometry.contact_angle)
        elements["outer_angle"] = elements["angle"]
        return forces, stiff, elements

    def compiled_law(self, speed: float) -> tuple:
        """The compiled kernel, its fixed arguments at a speed and its cold warm-start state.

        ``kernel(u, *arguments, *cold)`` is `roller_jit.evaluate` (see there); the
        standstill rule of `evaluate` applies.
        """
        from . import roller_jit  # local: imports numba, only at the first compiled call
        if speed != 0.0 and self.centrifugal(speed) < self.k_one * STANDSTILL ** LINE_EXPONENT:
            speed = 0.0
        constant, fc = (self.k, 0.0) if speed == 0.0 else (self.k_one, self.centrifugal(speed))
        return (roller_jit.evaluate,
                (self.b_w, self.b_p, self.xi, self.gap, constant, fc, speed != 0.0), _NO_WARM)

    def _compiled(self, u: np.ndarray, speed: float):
        """Forces, tangent and element results from the compiled kernel."""
        from . import roller_jit  # local: imports numba, only at the first compiled call
        last = self._last  # ("compiled", speed, element results, (w, phi)) of the previous call
        warm = last[2:] if last is not None and last[:2] == ("compiled", speed) else _NO_WARM
        constant, fc = (self.k, 0.0) if speed == 0.0 else (self.k_one, self.centrifugal(speed))
        forces, stiff, out, laminae, wp, status = roller_jit.evaluate(
            u, self.b_w, self.b_p, self.xi, self.gap, constant, fc, speed != 0.0, *warm)
        if status:
            raise SolverError(f"the equilibrium of roller {status - 1} with centrifugal load "
                              "did not converge", cause="roller_equilibrium")
        if speed:
            self._last = ("compiled", speed, out, wp)
        return forces, stiff, {"f_w": out[:, 0], "f_p": out[:, 1], "k_ww": out[:, 2],
                               "k_wp": out[:, 3], "k_pp": out[:, 4], "load": out[:, 5],
                               "outer_load": out[:, 6], "laminae": laminae}

    def _speed_elements(self, w, phi, speed: float):
        """Roller equilibrium, warm-started from the previous call at the same speed.

        The previous rollers' positions, moved by their first-order response to
        the change of (w, phi), start the Newton iteration when the change is
        below 2 um (calls along a trajectory or in a Newton solve).
        """
        args = (w, phi, self.xi, self.gap, self.k_one, self.centrifugal(speed))
        last, start = self._last, None  # ("numpy", speed, w, phi, state, follow)
        if last is not None and last[:2] != ("numpy", speed):
            last = None
        d_w, d_p = (w - last[2], phi - last[3]) if last is not None else (None, None)
        if last is not None and max(
                np.abs(d_w).max(), np.abs(d_p).max() * self.geometry.length) < 2e-6:
            m_aa, m_ar, m_ra, m_rr = last[5]
            start = (last[4][0] + m_aa * d_w + m_ar * d_p, last[4][1] + m_ra * d_w + m_rr * d_p)
        try:
            elements = roller_kernel.speed_elements(*args, start=start, weights=self.weights)
        except SolverError:
            if start is None:
                raise
            elements = roller_kernel.speed_elements(*args, weights=self.weights)
        self._last = ("numpy", speed, w, phi, elements["state"], elements["follow"])
        return elements

    def c0_approach(self, static_load_rating: float) -> float:
        """Normal approach under the element load 5 C_0 / (Z cos alpha) (m)."""
        g = self.geometry
        q = 5.0 * static_load_rating / (g.count * math.cos(g.contact_angle))
        return (q / (self.k * self.xi.size)) ** (1.0 / LINE_EXPONENT)


@dataclass(frozen=True)
class _RollerBearing(RollingBearing):
    """Shared fields of the roller bearings (see the subclasses)."""

    _exponent: ClassVar[float] = LINE_EXPONENT
    roller_count: int | None = None
    roller_diameter: float | None = None
    roller_length: float | None = None
    pitch_diameter: float | None = None
    slices: int = 10
    youngs_modulus: float = 207e9
    poissons_ratio: float = 0.3
    density: float = 7850.0
    designation: str = ""

    def _check_optional(self) -> None:
        self._check_elements("roller_count", 300, ("roller_diameter", "roller_length",
                                                   "pitch_diameter"))
        object.__setattr__(self, "slices", check_int(self.slices, "slices", minimum=2,
                                                     maximum=100))
        if not isinstance(self.designation, str):
            raise ModelError("must be text", "designation")

    def _model_for(self, angle: float, gap: float, orientation: int,
                   gap_field: str) -> _RollerModel:
        self._check_optional()
        geometry = roller_geometry(self.bore, self.outer_diameter, self.width,
                                   self.static_load_rating, angle, count=self.roller_count,
                                   diameter=self.roller_diameter, length=self.roller_length,
                                   pitch_diameter=self.pitch_diameter)
        model = _RollerModel(geometry, self.modulus, self.density, gap, orientation,
                             self.slices)
        if gap > 0.1 * geometry.diameter:
            raise ModelError(f"a normal gap of {gap * 1e6:.4g} um is implausible for "
                             f"{geometry.diameter * 1e3:.3g} mm rollers", gap_field)
        limit = model.c0_approach(self.static_load_rating)
        if -gap > limit:
            raise ModelError(f"the interference compresses each roller by {-gap * 1e6:.3g} um, "
                             f"beyond the preload range (the {limit * 1e6:.3g} um of the element "
                             "load at C_0)", gap_field)
        return model


@shared_parameters
@dataclass(frozen=True)
class CylindricalRollerBearing(_RollerBearing):
    """Single-row cylindrical roller bearing (NU/N type: no axial load).

    Parameters
    ----------
    {catalog}
    radial_clearance : float, optional
        Diametral clearance (m); negative for an interference preload.
    roller_count : int, optional
        Number of rollers; estimated when omitted (`rolling_geometry`).
    roller_diameter : float, optional
        Roller diameter (m); 0.25 (D - d) when omitted.
    roller_length : float, optional
        Effective roller length L_we (m); from C_0 when omitted.
    pitch_diameter : float, optional
        Pitch diameter (m); (d + D) / 2 when omitted.
    slices : int, optional
        Laminae per roller.
    {material}

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> from drivetrain_mbs.units import mm
    >>> b = dm.CylindricalRollerBearing(50 * mm, 90 * mm, 20 * mm, 64e3, 69.5e3)
    >>> b.carries_axial_load, b.carries_moment
    (False, True)
    """

    kind: ClassVar[str] = "cylindrical_roller"

    def _build(self) -> _RollerModel:
        return self._model_for(0.0, 0.5 * self.radial_clearance, 1, "radial_clearance")


@shared_parameters
@dataclass(frozen=True)
class TaperedRollerBearing(_RollerBearing):
    """Single-row tapered roller bearing, one thrust direction.

    Parameters
    ----------
    {catalog}
    radial_clearance : float, optional
        Diametral clearance (m).
    roller_count : int, optional
        Number of rollers; estimated when omitted.
    roller_diameter : float, optional
        Mean roller diameter (m); 0.25 (D - d) when omitted.
    roller_length : float, optional
        Effective roller length L_we (m); from C_0 when omitted.
    pitch_diameter : float, optional
        Pitch diameter (m); (d + D) / 2 when omitted.
    slices : int, optional
        Laminae per roller.
    {material}
    contact_angle : float, optional
        Cup angle alpha (rad), = arctan(e / 1.5) from the catalog's e;
        15 deg (e = 0.40) when omitted.
    axial_clearance : float, optional
        Axial play in the thrust direction (m); negative for a preload.
    orientation : int, optional
        +1: carries the inner ring's axial load toward +z; -1: the other way.
    """

    kind: ClassVar[str] = "tapered_roller"
    contact_angle: float | None = None
    axial_clearance: float = 0.0
    orientation: int = 1

    def _build(self) -> _RollerModel:
        angle, play = check_angular_contact(self, 15 * _DEG, 45 * _DEG)
        gap = 0.5 * self.radial_clearance * math.cos(angle) + play * math.sin(angle)
        field = "axial_clearance" if abs(play * math.sin(angle)) > abs(
            0.5 * self.radial_clearance * math.cos(angle)) else "radial_clearance"
        return self._model_for(angle, gap, self.orientation, field)
