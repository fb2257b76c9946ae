"""Transverse tooth profile of a generated gear: root fillet and involute flank.

The tooth is cut by its basic rack (ISO 53 proportions: dedendum h_fP, tip
radius rho_fP, profile shift x m_n). In the transverse section the rack has
the transverse module m_t and pressure angle alpha_t; its tip rounding of
radius rho_fP in the normal section becomes an ellipse whose apex curvature
radius is rho_fP / cos^2(beta), used here as the transverse rounding radius.

The fillet is the envelope of the rack's tip rounding while the rack rolls on
the reference circle (a trochoid offset by the rounding radius); the flank is
the involute from the form circle (where the rack's straight flank ends) to
the tip. Tooth frame: y along the tooth centre line from the gear centre, x
the half thickness across it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ...errors import ModelError
from .gear import Gear


@dataclass(frozen=True)
class ToothProfile:
    """Half-thickness of one tooth along its centre line, root to tip.

    Attributes
    ----------
    y : numpy.ndarray
        Heights along the centre line from the gear centre, increasing, from
        the root chord y_f = r_f cos(theta_f) to the tip (m).
    half_thickness : numpy.ndarray
        Half tooth thickness x at each height (m).
    root_radius : float
        Root circle radius r_f (m).
    root_half_angle : float
        Half angle theta_f (rad) of the tooth at the root circle, from the
        centre line to the end of the fillet.
    base_radius : float
        Base circle radius r_b (m).
    base_half_angle : float
        Half angle of the involute flank on the base circle, theta_b (rad).
    form_radius : float
        Radius where the involute meets the fillet (m).
    tip_radius : float
        Tip circle radius r_a (m).
    fillet_points : int
        Number of leading samples that lie on the fillet (-).
    """

    y: np.ndarray
    half_thickness: np.ndarray
    root_radius: float
    root_half_angle: float
    base_radius: float
    base_half_angle: float
    form_radius: float
    tip_radius: float
    fillet_points: int

    @classmethod
    def of(cls, gear: Gear, fillet_points: int = 160,
           flank_points: int = 480) -> "ToothProfile":
        """Generate the transverse profile of a gear's tooth.

        Parameters
        ----------
        gear : Gear
            The gear; its basic rack and profile shift define the tooth.
        fillet_points : int, optional
            Samples along the root fillet (-).
        flank_points : int, optional
            Samples along the involute flank (-).

        Returns
        -------
        ToothProfile
            The profile.
        """
        rack = _TransverseRack.of(gear)
        r_b = gear.base_diameter / 2.0
        r_a = gear.outside_diameter / 2.0
        theta_b = _base_half_angle(gear)
        fillet = rack.fillet(fillet_points)
        radius_f = math.sqrt(r_b ** 2 + rack.form_roll_length(r_b) ** 2)
        # the flank, dense near the form circle where the section changes fastest
        u = np.linspace(0.0, 1.0, flank_points) ** 1.5
        radius = radius_f + (r_a - radius_f) * u
        theta = theta_b - _inv(np.arccos(np.minimum(r_b / radius, 1.0)))
        y = np.concatenate([fillet[0], (radius * np.cos(theta))[1:]])
        x = np.concatenate([fillet[1], (radius * np.sin(theta))[1:]])
        if np.any(np.diff(y) <= 0.0):
            raise ModelError(f"the generated tooth of {gear.name} folds over itself (extreme "
                             "profile shift or rack tip radius): no potential-energy model",
                             f"gears.{gear.name}.profile_shift")
        return cls(y=y, half_thickness=x, root_radius=rack.root_radius,
                   root_half_angle=rack.root_half_angle, base_radius=r_b,
                   base_half_angle=theta_b, form_radius=radius_f, tip_radius=r_a,
                   fillet_points=len(fillet[0]))

    def flank_half_angle(self, radius: ArrayLike) -> np.ndarray:
        """Half angle of the involute flank at a radius (rad).

        Parameters
        ----------
        radius : array_like
            Radius, >= the base radius (m).

        Returns
        -------
        numpy.ndarray
            theta(R) = theta_b - inv(arccos(r_b / R)) (rad).
        """
        r = np.asarray(radius, dtype=float)
        return self.base_half_angle - _inv(np.arccos(np.minimum(self.base_radius / r, 1.0)))


def _inv(angle):
    return np.tan(angle) - angle


def _base_half_angle(gear) -> float:
    """theta_b = s_t / (2 r) + inv(alpha_t): half angle of the tooth on the base circle."""
    s_t = gear.transverse_module * (math.pi / 2.0 + 2.0 * gear.profile_shift
                                    * math.tan(gear.pressure_angle))
    alpha_t = gear.transverse_pressure_angle
    return s_t / gear.reference_diameter + math.tan(alpha_t) - alpha_t


@dataclass(frozen=True)
class _TransverseRack:
    """The generating rack in the transverse section, rolling on the reference circle."""

    teeth: int
    name: str
    pitch_radius: float
    pressure_angle: float
    root_radius: float
    rounding: float
    land: float

    @classmethod
    def of(cls, gear) -> "_TransverseRack":
        m_n, beta = gear.normal_module, gear.helix_angle
        alpha = gear.transverse_pressure_angle
        dedendum = gear.dedendum_coefficient * m_n
        rho = gear.root_radius_coefficient * m_n / math.cos(beta) ** 2
        half_tip = math.pi * gear.transverse_module / 4.0 - dedendum * math.tan(alpha)
        corner = (1.0 - math.sin(alpha)) / math.cos(alpha)
        if half_tip <= 0.0:
            raise ModelError(f"the basic rack of {gear.name} is pointed (dedendum too deep for "
                             "the pressure angle)", f"gears.{gear.name}.dedendum_coefficient")
        land = half_tip - rho * corner
        if land < 0.0:  # full-radius tip: the largest rounding that fits
            rho, land = half_tip / corner, 0.0
        return cls(teeth=gear.teeth, name=gear.name, pitch_radius=gear.reference_diameter / 2.0,
                   pressure_angle=alpha, root_radius=gear.root_diameter / 2.0, rounding=rho,
                   land=land)

    @property
    def root_half_angle(self) -> float:
        """theta_f: the rack's flat tip land cuts the root circle up to w / r from the gap centre."""
        return math.pi / self.teeth - self.land / self.pitch_radius

    def form_roll_length(self, base_radius: float) -> float:
        """Roll length of the form point, generated by the lowest point of the rack flank (m)."""
        r, alpha = self.pitch_radius, self.pressure_angle
        depth = r - (self.root_radius + self.rounding * (1.0 - math.sin(alpha)))
        roll = r * math.sin(alpha) - depth / math.sin(alpha)
        if roll <= 0.0:
            raise ModelError(f"gear {self.name} is undercut (the rack flank generates no involute "
                             "above the base circle): the potential-energy model needs an "
                             "involute flank", f"gears.{self.name}.profile_shift")
        return roll

    def fillet(self, points: int) -> tuple[np.ndarray, np.ndarray]:
        """(y, x) of the fillet from the root circle to the form point, tooth frame."""
        r, alpha, rho = self.pitch_radius, self.pressure_angle, self.rounding
        centre_depth = r - self.root_radius - rho
        if centre_depth <= 0.0:
            raise ModelError(f"the rack tip rounding of {self.name} lies above the rolling line "
                             "(profile shift too large)", f"gears.{self.name}.profile_shift")
        phi_root = self.land / r
        phi_form = (self.land - centre_depth / math.tan(alpha)) / r
        # cosine spacing: dense at both ends (the root tangency and the form point)
        s = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, points)))
        phi = phi_root + (phi_form - phi_root) * s
        cx, cy = self.land - r * phi, np.full_like(phi, self.root_radius + rho)
        dx, dy = cx, cy - r  # from the pitch point (0, r) to the rounding centre
        norm = np.hypot(dx, dy)
        fx, fy = cx + rho * dx / norm, cy + rho * dy / norm
        px = fx * np.cos(phi) + fy * np.sin(phi)
        py = -fx * np.sin(phi) + fy * np.cos(phi)
        radius = np.hypot(px, py)
        theta = math.pi / self.teeth - np.arctan2(px, py)
        return radius * np.cos(theta), radius * np.sin(theta)
