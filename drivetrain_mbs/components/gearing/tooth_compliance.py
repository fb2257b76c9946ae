"""Potential-energy compliance of one gear tooth and of a tooth pair.

A tooth is a cantilever of variable section (the generated profile of
`ToothProfile`) on an elastic body. For a normal load F at a contact point
with roll length s on the line of action the tooth stores the energies of
bending, shear and axial compression (Yang and Lin 1987; Tian 2004), and the
body under the root adds the fillet-foundation deflection of Sainsot, Velex
and Duverger (2004, J. Mech. Des. 126, 748-752). With the load angle
alpha_m = s / r_b - theta_b (angle of the force to the normal of the centre
line) and y_m = r_b / cos(alpha_m) where the force line crosses the centre
line, per unit face width:

    1/k_b = cos^2(alpha_m) / E' int (y_m - y)^2 / I(y) dy,   I = (2/3) x^3
    1/k_s = 1.2 cos^2(alpha_m) / G int 1 / A(y) dy,          A = 2 x
    1/k_a = sin^2(alpha_m) / E' int 1 / A(y) dy
    1/k_f = cos^2(alpha_m) / E' [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2(alpha_m))]

integrals from the root chord to the height of the contact point,
u_f = y_m - r_f, S_f = 2 r_f theta_f, and L*, M*, P*, Q* Sainsot's fitted
functions of h_fi = r_f / r_int and theta_f. E' = E (plane stress, the
published form) or E / (1 - nu^2) (plane strain). The Hertzian contact of
the pair is 1/k_h = 4 (1 - nu^2) / (pi E) per unit length for two equal
materials (Yang and Lin), (2 / pi) sum (1 - nu_i^2) / E_i in general.

The three integrals are cumulative in the contact height, so the compliance
at any number of contact points costs one interpolation each.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.material import Material
from .gear import Gear
from .gear_pair import GearPair
from .tooth_profile import ToothProfile

SAINSOT_COEFFICIENTS = {
    #       A_i          B_i          C_i          D_i          E_i      F_i
    "L": (-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045),
    "M": (60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086),
    "P": (-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236),
    "Q": (-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904),
}
"""Sainsot et al. (2004): X* = A/theta_f^2 + B h_fi^2 + C h_fi/theta_f + D/theta_f + E h_fi + F."""
SAINSOT_RANGES = {"L": (6.82, 6.94), "M": (1.08, 3.29), "P": (2.56, 13.47), "Q": (0.141, 0.62)}
"""Ranges of L*, M*, P*, Q* quoted with Sainsot et al.'s fit (as the ROSS rotordynamics
library reproduces them) (-); outside them the fit is extrapolated."""
RIM_RATIO_RANGE = (1.4, 7.0)
"""Range of h_fi = r_f / r_int over which the foundation fit is used (-); ratios outside
are held at its ends. A gear without a bore (cut integral with its shaft) takes the lower
end: the shaft core under the root is modelled by the shaft, not by the gear body."""
SHEAR_FACTOR = 1.2
"""Shear correction of a rectangular section in the shear energy (-)."""


def sainsot_coefficients(rim_ratio: float, root_half_angle: float) -> dict[str, float]:
    """Sainsot's fillet-foundation coefficients L*, M*, P*, Q*.

    Parameters
    ----------
    rim_ratio : float
        h_fi = r_f / r_int, root radius over the bore radius (-).
    root_half_angle : float
        theta_f, half angle of the tooth at the root circle (rad).

    Returns
    -------
    dict
        ``{"L": L*, "M": M*, "P": P*, "Q": Q*}`` (-).
    """
    h, t = rim_ratio, root_half_angle
    return {key: a / t ** 2 + b * h ** 2 + c * h / t + d / t + e * h + f
            for key, (a, b, c, d, e, f) in SAINSOT_COEFFICIENTS.items()}


def hertz_compliance(material_a: Material, material_b: Material) -> float:
    """Hertzian compliance of a line contact times its length (m^2/N).

    Parameters
    ----------
    material_a, material_b : Material
        The two gear materials.

    Returns
    -------
    float
        1/k_h times the contact length, (2 / pi) sum (1 - nu_i^2) / E_i (m^2/N);
        4 (1 - nu^2) / (pi E) for equal materials.
    """
    return 2.0 / math.pi * sum((1.0 - m.poissons_ratio ** 2) / m.youngs_modulus
                               for m in (material_a, material_b))


@dataclass(frozen=True)
class ToothCompliance:
    """Compliance of one tooth (bending, shear, axial, foundation) against roll length.

    Attributes
    ----------
    profile : ToothProfile
        The generated tooth.
    youngs_modulus : float
        Modulus E' used for bending, compression and foundation (Pa).
    shear_modulus : float
        Shear modulus G (Pa).
    foundation : dict
        Sainsot's L*, M*, P*, Q* of this gear (-).
    rim_ratio : float
        h_fi = r_f / r_int used, after limiting to `RIM_RATIO_RANGE` (-).
    cumulative : numpy.ndarray, shape (4, n)
        int 1/I, int t/I, int t^2/I and int 1/A from the root chord, t = y - y_f,
        per unit face width (1/m^3, 1/m^2, 1/m, 1/m).
    """

    profile: ToothProfile
    youngs_modulus: float
    shear_modulus: float
    foundation: dict
    rim_ratio: float
    cumulative: np.ndarray

    @classmethod
    def of(cls, gear: Gear, plane_strain: bool = False, profile: ToothProfile | None = None
           ) -> "ToothCompliance":
        """Prepare the compliance of a gear's tooth.

        Parameters
        ----------
        gear : Gear
            The gear; its bore is the inner radius of the body for the foundation term.
        plane_strain : bool, optional
            Use E / (1 - nu^2) (wide face) instead of E (plane stress).
        profile : ToothProfile, optional
            A profile generated beforehand; default `ToothProfile.of(gear)`.

        Returns
        -------
        ToothCompliance
            Ready for `terms`.
        """
        prof = ToothProfile.of(gear) if profile is None else profile
        mat = gear.material
        e = mat.youngs_modulus / (1.0 - mat.poissons_ratio ** 2 if plane_strain else 1.0)
        r_int = gear.bore_diameter / 2.0
        # an integral gear (no bore) sits on the shaft core just under its root: thinnest rim
        ratio = prof.root_radius / r_int if r_int > 0.0 else RIM_RATIO_RANGE[0]
        ratio = min(max(ratio, RIM_RATIO_RANGE[0]), RIM_RATIO_RANGE[1])
        return cls(profile=prof, youngs_modulus=e, shear_modulus=mat.shear_modulus,
                   foundation=sainsot_coefficients(ratio, prof.root_half_angle),
                   rim_ratio=ratio, cumulative=_cumulative_integrals(prof))

    @property
    def foundation_in_range(self) -> bool:
        """Whether L*, M*, P*, Q* lie inside `SAINSOT_RANGES` (no extrapolation of the fit)."""
        return all(lo <= self.foundation[k] <= hi for k, (lo, hi) in SAINSOT_RANGES.items())

    def terms(self, roll_length: ArrayLike) -> dict[str, np.ndarray]:
        """Compliance terms of the tooth for contacts at the given roll lengths.

        Parameters
        ----------
        roll_length : array_like
            Roll length (m): distance of the contact from this gear's
            base-circle tangent point along the transverse line of action.

        Returns
        -------
        dict of numpy.ndarray
            ``bending``, ``shear``, ``axial``, ``foundation``: compliance times
            face width (m^2/N); divide by a width (m) for the compliance (m/N).
        """
        p = self.profile
        s = np.asarray(roll_length, dtype=float)
        alpha_m, t_m, t_c = self._load_geometry(s)
        j = [np.interp(t_c, p.y - p.y[0], row) for row in self.cumulative]
        cos2, sin2 = np.cos(alpha_m) ** 2, np.sin(alpha_m) ** 2
        e, g = self.youngs_modulus, self.shear_modulus
        bending = cos2 / e * (t_m ** 2 * j[0] - 2.0 * t_m * j[1] + j[2])
        u_over_s = (t_m + p.y[0] - p.root_radius) / (2.0 * p.root_radius * p.root_half_angle)
        f = self.foundation
        foundation = cos2 / e * (f["L"] * u_over_s ** 2 + f["M"] * u_over_s
                                 + f["P"] * (1.0 + f["Q"] * np.tan(alpha_m) ** 2))
        return {"bending": bending, "shear": SHEAR_FACTOR * cos2 / g * j[3],
                "axial": sin2 / e * j[3], "foundation": foundation}

    def total(self, roll_length: ArrayLike) -> np.ndarray:
        """Sum of the tooth's compliance terms per unit face width (m^2/N).

        Parameters
        ----------
        roll_length : array_like
            Roll length of the contact on this gear (m).

        Returns
        -------
        numpy.ndarray
            bending + shear + axial + foundation compliance times face width (m^2/N).
        """
        return sum(self.terms(roll_length).values())

    def _load_geometry(self, s: np.ndarray):
        """Load angle alpha_m, force-line height t_m and contact height t_c above the root chord."""
        p = self.profile
        r_b = p.base_radius
        radius = np.hypot(r_b, s)
        theta = p.flank_half_angle(radius)
        alpha_m = s / r_b - p.base_half_angle
        t_m = r_b / np.cos(alpha_m) - p.y[0]
        t_c = radius * np.cos(theta) - p.y[0]
        return alpha_m, t_m, t_c


def _cumulative_integrals(profile: ToothProfile) -> np.ndarray:
    """Cumulative trapezoid integrals of 1/I, t/I, t^2/I and 1/A along the tooth (unit width)."""
    t = profile.y - profile.y[0]
    x = profile.half_thickness
    inv_i = 1.0 / (2.0 / 3.0 * x ** 3)
    integrands = np.vstack([inv_i, t * inv_i, t ** 2 * inv_i, 1.0 / (2.0 * x)])
    steps = 0.5 * (integrands[:, 1:] + integrands[:, :-1]) * np.diff(t)
    return np.hstack([np.zeros((4, 1)), np.cumsum(steps, axis=1)])


@dataclass(frozen=True)
class ToothPairStiffness:
    """Stiffness terms of one tooth pair in contact, transverse section, whole face width.

    Attributes
    ----------
    roll_length : float
        Contact position: roll length on gear A from its base tangent point (m).
    hertz : float
        Hertzian contact stiffness k_h (N/m).
    gear_a : dict
        ``bending``, ``shear``, ``axial``, ``foundation`` stiffness of gear A's tooth (N/m).
    gear_b : dict
        The same terms of gear B's tooth (N/m).
    total : float
        All terms in series (N/m).
    """

    roll_length: float
    hertz: float
    gear_a: dict
    gear_b: dict
    total: float


def tooth_pair_stiffness(pair: GearPair, roll_length: float | None = None,
                         plane_strain: bool = False) -> ToothPairStiffness:
    """Potential-energy stiffness terms of one spur tooth pair of a gear pair.

    Parameters
    ----------
    pair : GearPair
        The pair; its transverse section and common face width are used.
    roll_length : float, optional
        Contact position on gear A's roll length (m); default the pitch point.
    plane_strain : bool, optional
        Plane-strain modulus for the teeth.

    Returns
    -------
    ToothPairStiffness
        Hertz, bending, shear, axial and foundation stiffness (N/m).

    Examples
    --------
    >>> import math, drivetrain_mbs as dm
    >>> from drivetrain_mbs.units import mm, deg
    >>> g = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
    >>> pair = dm.GearPair(dm.Gear("A", 20, **g), dm.Gear("B", 40, **g))
    >>> k = dm.tooth_pair_stiffness(pair)
    >>> e, nu = 206e9, 0.3
    >>> math.isclose(k.hertz, math.pi * e * 0.02 / (4 * (1 - nu ** 2)))
    True
    """
    ga, gb = pair.gear_a, pair.gear_b
    line = pair.working_center_distance * math.sin(pair.working_pressure_angle)
    s = (ga.base_diameter / 2.0 * math.tan(pair.working_pressure_angle)
         if roll_length is None else float(roll_length))
    width = pair.face_width
    terms_a = ToothCompliance.of(ga, plane_strain).terms(s)
    terms_b = ToothCompliance.of(gb, plane_strain).terms(line - s)
    stiff_a = {k: float(width / v) for k, v in terms_a.items()}
    stiff_b = {k: float(width / v) for k, v in terms_b.items()}
    hertz = width / hertz_compliance(ga.material, gb.material)
    total = 1.0 / (1.0 / hertz + sum(1.0 / v for v in stiff_a.values())
                   + sum(1.0 / v for v in stiff_b.values()))
    return ToothPairStiffness(s, hertz, stiff_a, stiff_b, total)
