"""Hertzian contact of rolling elements: point contact (balls) and line contact (rollers).

Point contact follows Hertz's theory with the complete elliptic integrals
(no curve fits), in the notation of Hamrock and Dowson, *Ball Bearing
Lubrication* (Wiley, 1981), ch. 3, and Harris and Kotzalas, *Rolling Bearing
Analysis* (5th ed., 2007), vol. 1, ch. 6: curvature sum
sum_rho = 1/R_x + 1/R_y, curvature difference F(rho), ellipticity
kappa = a/b with E and K the complete elliptic integrals of modulus
m = 1 - 1/kappa^2, and

    F(rho) = ((kappa^2 + 1) E - 2 K) / ((kappa^2 - 1) E),
    delta  = K (9 / (2 E R) (Q / (pi kappa E'))^2)^(1/3),   R = 1/sum_rho,

E' = 2 / ((1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2). Line contact follows
Palmgren's empirical steel-on-steel law (Palmgren, *Ball and Roller Bearing
Engineering*, 1959, as quoted by Harris and Kotzalas, vol. 1, ch. 6:
delta = 3.84e-5 Q^0.9 / l^0.8 in mm and N per roller-raceway contact), with
the constant scaled in proportion to E' for other moduli.

All functions take and return SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

STEEL_MODULUS = 206e9
"""Young's modulus of bearing steel used by Palmgren's line-contact law (Pa)."""
STEEL_POISSON = 0.3
"""Poisson's ratio of bearing steel."""


def reduced_modulus(youngs_modulus: float, poissons_ratio: float) -> float:
    """Hamrock's effective modulus E' of two bodies of the same material.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus of both bodies (Pa).
    poissons_ratio : float
        Poisson's ratio of both bodies (-).

    Returns
    -------
    float
        E' = E / (1 - nu^2) (Pa), twice Johnson's E*.
    """
    return youngs_modulus / (1.0 - poissons_ratio ** 2)


def _curvature_difference(kappa: float) -> float:
    if kappa <= 1.0:
        return 0.0
    m = 1.0 - 1.0 / kappa ** 2
    e, k = ellipe(m), ellipk(m)
    return ((kappa ** 2 + 1.0) * e - 2.0 * k) / ((kappa ** 2 - 1.0) * e)


@dataclass(frozen=True)
class PointContact:
    """Hertz solution of one elliptical contact, per unit load scaling.

    Parameters
    ----------
    curvature_sum : float
        sum_rho = 1/R_x + 1/R_y of the two bodies (1/m).
    curvature_difference : float
        F(rho) (-), 0 for a circular contact, below 1.
    modulus : float
        Effective modulus E' (Pa).

    Examples
    --------
    A 10 mm steel ball on a flat (Johnson, *Contact Mechanics*, eq. 4.23):

    >>> c = PointContact(2 / 0.005, 0.0, reduced_modulus(206e9, 0.3))
    >>> round(c.deflection(100.0) * 1e6, 3)
    4.445
    """

    curvature_sum: float
    curvature_difference: float
    modulus: float

    def __post_init__(self) -> None:
        if not self.curvature_sum > 0.0:
            raise ValueError("the curvature sum of a contact must be positive")
        if not 0.0 <= self.curvature_difference < 1.0:
            raise ValueError("the curvature difference must lie in [0, 1)")
        if self.curvature_difference == 0.0:
            kappa = 1.0
        else:
            kappa = brentq(lambda k: _curvature_difference(k) - self.curvature_difference,
                           1.0 + 1e-12, 1e4, xtol=1e-14, rtol=1e-14)
        object.__setattr__(self, "_kappa", kappa)

    @property
    def ellipticity(self) -> float:
        """kappa = a / b (-), semi-axis across over semi-axis along the rolling direction."""
        return self._kappa  # type: ignore[attr-defined]

    def _integrals(self) -> tuple[float, float]:
        m = 1.0 - 1.0 / self.ellipticity ** 2
        return float(ellipe(m)), float(ellipk(m))

    @property
    def load_deflection_constant(self) -> float:
        """K_p in Q = K_p delta^1.5 (N/m^1.5)."""
        e, k = self._integrals()
        kappa, radius = self.ellipticity, 1.0 / self.curvature_sum
        return math.pi * kappa * self.modulus * math.sqrt(2.0 * e * radius / 9.0) / k ** 1.5

    def deflection(self, load: float) -> float:
        """Elastic approach of the two bodies under a normal load.

        Parameters
        ----------
        load : float
            Normal load Q (N).

        Returns
        -------
        float
            Approach delta (m).
        """
        return (max(load, 0.0) / self.load_deflection_constant) ** (2.0 / 3.0)

    def semi_axes(self, load: float) -> tuple[float, float]:
        """Semi-axes of the contact ellipse.

        Parameters
        ----------
        load : float
            Normal load Q (N).

        Returns
        -------
        (float, float)
            a (across the rolling direction) and b (along it) (m).
        """
        e, _ = self._integrals()
        kappa, radius = self.ellipticity, 1.0 / self.curvature_sum
        base = 6.0 * e * max(load, 0.0) * radius / (math.pi * self.modulus)
        return (kappa ** 2 * base) ** (1.0 / 3.0), (base / kappa) ** (1.0 / 3.0)

    def max_pressure(self, load: float) -> float:
        """Largest contact pressure 3 Q / (2 pi a b).

        Parameters
        ----------
        load : float
            Normal load Q (N).

        Returns
        -------
        float
            p_max (Pa).
        """
        a, b = self.semi_axes(load)
        return 0.0 if load <= 0.0 else 3.0 * load / (2.0 * math.pi * a * b)

    def load_for_pressure(self, pressure: float) -> float:
        """Normal load that produces a given largest contact pressure.

        Parameters
        ----------
        pressure : float
            p_max (Pa).

        Returns
        -------
        float
            Q (N).
        """
        e, _ = self._integrals()
        radius = 1.0 / self.curvature_sum
        base = 6.0 * e * radius / (math.pi * self.modulus)
        return (2.0 * math.pi * pressure / 3.0) ** 3 * self.ellipticity * base ** 2


def ball_raceway_contacts(ball_diameter: float, pitch_diameter: float, contact_angle: float,
                          inner_conformity: float, outer_conformity: float,
                          modulus: float) -> tuple[PointContact, PointContact]:
    """Inner and outer ball-raceway contacts of a ball bearing.

    Parameters
    ----------
    ball_diameter : float
        Ball diameter D (m).
    pitch_diameter : float
        Pitch diameter d_m (m).
    contact_angle : float
        Contact angle alpha (rad).
    inner_conformity, outer_conformity : float
        Groove radius over ball diameter f_i, f_o (-, > 0.5).
    modulus : float
        Effective modulus E' (Pa).

    Returns
    -------
    (PointContact, PointContact)
        Inner and outer contact (Harris and Kotzalas, vol. 1, eqs. 2.27-2.34:
        gamma = D cos(alpha) / d_m; inner sum_rho = (4 - 1/f_i + 2 gamma /
        (1 - gamma)) / D, outer with -gamma).
    """
    gamma = ball_diameter * math.cos(contact_angle) / pitch_diameter
    out = []
    for f, g in ((inner_conformity, gamma), (outer_conformity, -gamma)):
        ring = 2.0 * g / (1.0 - g)
        total = (4.0 - 1.0 / f + ring) / ball_diameter
        difference = (1.0 / f + ring) / (4.0 - 1.0 / f + ring)
        out.append(PointContact(total, difference, modulus))
    return out[0], out[1]


def series_constant(k_1: float, k_2: float, exponent: float) -> float:
    """Constant of two contacts Q = K_j delta_j^n in series (same Q).

    Parameters
    ----------
    k_1, k_2 : float
        Load-deflection constants (N/m^n).
    exponent : float
        Load-deflection exponent n (-): 1.5 point, 10/9 line contact.

    Returns
    -------
    float
        K with Q = K (delta_1 + delta_2)^n (N/m^n).
    """
    return (k_1 ** (-1.0 / exponent) + k_2 ** (-1.0 / exponent)) ** (-exponent)


LINE_EXPONENT = 10.0 / 9.0
"""Palmgren's line-contact load-deflection exponent: Q proportional to delta^(10/9)."""


def line_contact_constant(length: float, modulus: float | None = None) -> float:
    """Palmgren's roller-raceway constant K_l in Q = K_l delta^(10/9), one contact.

    Parameters
    ----------
    length : float
        Effective contact length l (m).
    modulus : float, optional
        Effective modulus E' (Pa); steel when omitted.

    Returns
    -------
    float
        K_l (N/m^(10/9)): delta_mm = 3.84e-5 Q^0.9 / l_mm^0.8 inverted and
        converted to SI.

    Examples
    --------
    >>> round(line_contact_constant(0.001) / 1e3 ** (10 / 9) / 1e4, 2)  # N/mm^(10/9), l = 1 mm
    8.06
    """
    k_mm = (length * 1e3) ** 0.8 / 3.84e-5
    k = k_mm ** LINE_EXPONENT * 1e3 ** LINE_EXPONENT
    if modulus is not None:
        k *= modulus / reduced_modulus(STEEL_MODULUS, STEEL_POISSON)
    return k
