"""Involute cylindrical gear: geometry after ISO 21771 / DIN 3960."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

from drivetrain_base.validation import (
    check_choice,
    check_instance,
    check_int,
    check_name,
    check_real,
)
from ...errors import ModelError
from .gear_errors import GearErrors
from .involute import inv
from drivetrain_base.material import Material

_DEG = math.pi / 180.0


@dataclass(frozen=True)
class Gear:
    """An external involute cylindrical gear (spur or helical).

    The basic rack (tool) profile is given by the addendum, dedendum and root
    radius coefficients, in units of the normal module (ISO 53 / ISO 21771:
    h_aP*, h_fP*, rho_fP*). The gear sits on a shaft at an axial position; its
    face is centred there.

    Parameters
    ----------
    name : str
        Unique name, e.g. ``"G1"``.
    teeth : int
        Number of teeth z (-), >= 3.
    normal_module : float
        Normal module m_n (m).
    pressure_angle : float
        Normal pressure angle alpha_n (rad).
    face_width : float
        Face width b (m).
    helix_angle : float, optional
        Reference helix angle beta (rad), 0 for spur gears; its sense is given
        by ``hand``.
    profile_shift : float, optional
        Normal profile shift coefficient x (-).
    addendum_coefficient : float, optional
        Basic-rack addendum coefficient h_aP* (-).
    dedendum_coefficient : float, optional
        Basic-rack dedendum coefficient h_fP* (-).
    root_radius_coefficient : float, optional
        Basic-rack root radius coefficient rho_fP* (-).
    bore_diameter : float, optional
        Bore diameter of a gear wheel mounted on its shaft (m); 0 for a gear
        cut integral with the shaft.
    tip_diameter : float or None, optional
        Tip diameter d_a (m) as manufactured; None derives it as
        d + 2 m_n (h_aP* + x). The diameter in use is `outside_diameter`.
    material : Material, optional
        Gear material (default `Material.steel`).
    hand : {"right", "left"}, optional
        Helix hand (ignored for spur gears).
    shaft : str or None, optional
        Name of the shaft carrying the gear.
    position : float, optional
        Axial coordinate of the face centre from the shaft origin (m).
    errors : GearErrors or None, optional
        Manufacturing deviations (pitch, eccentricity) as mesh excitation;
        None for an ideal gear.

    Examples
    --------
    >>> from drivetrain_mbs import Gear
    >>> from drivetrain_mbs.units import mm, deg
    >>> g = Gear("G1", teeth=23, normal_module=2.5 * mm, pressure_angle=20 * deg,
    ...          face_width=25 * mm, helix_angle=30 * deg, profile_shift=0.0163)
    >>> round(g.reference_diameter / mm, 3)
    66.395
    """

    name: str
    teeth: int
    normal_module: float
    pressure_angle: float
    face_width: float
    helix_angle: float = 0.0
    profile_shift: float = 0.0
    addendum_coefficient: float = 1.0
    dedendum_coefficient: float = 1.25
    root_radius_coefficient: float = 0.38
    bore_diameter: float = 0.0
    tip_diameter: float | None = None
    material: Material = field(default_factory=Material.steel)
    hand: str = "right"
    shaft: str | None = None
    position: float = 0.0
    errors: GearErrors | None = None

    def __post_init__(self) -> None:
        name = check_name(self.name, "gears")
        base = f"gears.{name}"
        for key, value in _checked_fields(self, base).items():
            object.__setattr__(self, key, value)
        _check_tooth_geometry(self, base)
        if self.errors is not None:
            check_instance(self.errors, f"{base}.errors", GearErrors, "a GearErrors")
            self.errors.check_teeth(self.teeth, f"{base}.errors")

    # --- basic geometry -------------------------------------------------
    @property
    def transverse_module(self) -> float:
        """Transverse module m_t = m_n / cos(beta) (m)."""
        return self.normal_module / math.cos(self.helix_angle)

    @property
    def transverse_pressure_angle(self) -> float:
        """Transverse pressure angle alpha_t = atan(tan(alpha_n) / cos(beta)) (rad)."""
        return math.atan(math.tan(self.pressure_angle) / math.cos(self.helix_angle))

    @property
    def base_helix_angle(self) -> float:
        """Base helix angle beta_b = asin(sin(beta) cos(alpha_n)) (rad)."""
        return math.asin(math.sin(self.helix_angle) * math.cos(self.pressure_angle))

    @property
    def reference_diameter(self) -> float:
        """Reference diameter d = z m_t (m)."""
        return self.teeth * self.transverse_module

    @property
    def base_diameter(self) -> float:
        """Base diameter d_b = d cos(alpha_t) (m)."""
        return self.reference_diameter * math.cos(self.transverse_pressure_angle)

    @property
    def nominal_tip_diameter(self) -> float:
        """Tip diameter from the basic rack, d + 2 m_n (h_aP* + x) (m)."""
        return self.reference_diameter + 2.0 * self.normal_module * (
            self.addendum_coefficient + self.profile_shift)

    @property
    def outside_diameter(self) -> float:
        """Tip diameter d_a in use: `tip_diameter` if given, else the nominal one (m)."""
        return self.nominal_tip_diameter if self.tip_diameter is None else self.tip_diameter

    @property
    def root_diameter(self) -> float:
        """Root diameter d_f = d - 2 m_n (h_fP* - x) (m)."""
        return self.reference_diameter - 2.0 * self.normal_module * (
            self.dedendum_coefficient - self.profile_shift)

    @property
    def transverse_base_pitch(self) -> float:
        """Transverse base pitch p_bt = pi d_b / z (m)."""
        return math.pi * self.base_diameter / self.teeth

    @property
    def virtual_teeth(self) -> float:
        """Virtual number of teeth z_n = z / (cos^2(beta_b) cos(beta)) (-)."""
        return self.teeth / (math.cos(self.base_helix_angle) ** 2 * math.cos(self.helix_angle))

    @property
    def helix_sign(self) -> int:
        """+1 for a right-hand helix, -1 for left hand, 0 for a spur gear."""
        if self.helix_angle == 0.0:
            return 0
        return 1 if self.hand == "right" else -1

    # --- derived checks and properties -----------------------------------
    def transverse_thickness_at(self, diameter: float) -> float:
        """Transverse tooth thickness (arc) on a circle of the given diameter (m).

        Parameters
        ----------
        diameter : float
            Diameter of the circle (m), >= the base diameter.

        Returns
        -------
        float
            s_y = d_y (s_t / d + inv(alpha_t) - inv(alpha_yt)), with
            s_t = m_t (pi/2 + 2 x tan(alpha_n)) (m); negative if the tooth is
            pointed below that circle.
        """
        s_t = self.transverse_module * (math.pi / 2.0 + 2.0 * self.profile_shift
                                        * math.tan(self.pressure_angle))
        alpha_y = math.acos(min(self.base_diameter / diameter, 1.0))
        return diameter * (s_t / self.reference_diameter + inv(self.transverse_pressure_angle)
                           - inv(alpha_y))

    @cached_property
    def tip_thickness(self) -> float:
        """Normal tooth thickness at the tip circle, s_an (m)."""
        d_a = self.outside_diameter
        beta_a = math.atan(math.tan(self.helix_angle) * d_a / self.reference_diameter)
        return self.transverse_thickness_at(d_a) * math.cos(beta_a)

    @property
    def undercut_limit(self) -> float:
        """Smallest profile shift free of generation undercut, x_min (-).

        x_min = h_fP* - rho_fP* (1 - sin(alpha_n)) - z sin^2(alpha_t) / (2 cos(beta)),
        the generating rack's addendum being the gear's dedendum (ISO 21771).
        """
        return (self.dedendum_coefficient
                - self.root_radius_coefficient * (1.0 - math.sin(self.pressure_angle))
                - self.teeth * math.sin(self.transverse_pressure_angle) ** 2
                / (2.0 * math.cos(self.helix_angle)))

    def blank_mass_properties(self, inner_diameter: float | None = None) -> tuple[float, float, float]:
        """Mass and inertias of the gear body as a rigid disk.

        The body is the annulus from ``inner_diameter`` to the reference diameter
        over the face width (teeth above and gaps below the reference circle
        roughly balance).

        Parameters
        ----------
        inner_diameter : float, optional
            Inner diameter of the body (m); default the bore diameter. The
            shaft model carries the material inside it.

        Returns
        -------
        tuple of float
            (mass (kg), polar inertia (kg m^2), diametral inertia about a
            diameter through the centre (kg m^2)).
        """
        d_i = self.bore_diameter if inner_diameter is None else inner_diameter
        r_o, r_i, b = self.reference_diameter / 2.0, max(d_i, 0.0) / 2.0, self.face_width
        if r_i >= r_o:
            return 0.0, 0.0, 0.0
        mass = self.material.density * math.pi * (r_o ** 2 - r_i ** 2) * b
        polar = 0.5 * mass * (r_o ** 2 + r_i ** 2)
        diametral = mass * (3.0 * (r_o ** 2 + r_i ** 2) + b ** 2) / 12.0
        return mass, polar, diametral


def _checked_fields(gear: Gear, base: str) -> dict:
    """Type and range checks of the Gear fields, returning normalised values."""
    out = {
        "teeth": check_int(gear.teeth, f"{base}.teeth", minimum=3, maximum=10_000),
        "normal_module": check_real(gear.normal_module, f"{base}.normal_module", unit="m",
                                    minimum=0.0, strict_minimum=True, plausible=(5e-5, 0.1)),
        "pressure_angle": check_real(gear.pressure_angle, f"{base}.pressure_angle", unit="rad",
                                     minimum=0.0, maximum=45 * _DEG, strict_minimum=True,
                                     strict_maximum=True, plausible=(5 * _DEG, 40 * _DEG)),
        "face_width": check_real(gear.face_width, f"{base}.face_width", unit="m", minimum=0.0,
                                 strict_minimum=True, plausible=(1e-4, 2.0)),
        "helix_angle": check_real(gear.helix_angle, f"{base}.helix_angle", unit="rad",
                                  minimum=0.0, maximum=50 * _DEG, strict_maximum=True),
        "profile_shift": check_real(gear.profile_shift, f"{base}.profile_shift", unit="-",
                                    minimum=-3.0, maximum=3.0),
        "addendum_coefficient": check_real(gear.addendum_coefficient,
                                           f"{base}.addendum_coefficient", unit="-",
                                           minimum=0.0, maximum=3.0, strict_minimum=True),
        "dedendum_coefficient": check_real(gear.dedendum_coefficient,
                                           f"{base}.dedendum_coefficient", unit="-",
                                           minimum=0.0, maximum=3.5, strict_minimum=True),
        "root_radius_coefficient": check_real(gear.root_radius_coefficient,
                                              f"{base}.root_radius_coefficient", unit="-",
                                              minimum=0.0, maximum=1.0),
        "bore_diameter": check_real(gear.bore_diameter, f"{base}.bore_diameter", unit="m",
                                    minimum=0.0, plausible=(1e-3, 10.0)),
        "position": check_real(gear.position, f"{base}.position", unit="m",
                               plausible=(1e-5, 100.0)),
        "hand": check_choice(gear.hand, f"{base}.hand", ("right", "left")),
    }
    if gear.tip_diameter is not None:
        out["tip_diameter"] = check_real(gear.tip_diameter, f"{base}.tip_diameter", unit="m",
                                         minimum=0.0, strict_minimum=True,
                                         plausible=(1e-3, 20.0))
    check_instance(gear.material, f"{base}.material", Material, "a Material")
    if gear.shaft is not None:
        check_name(gear.shaft, f"{base}.shaft")
    return out


def _check_tooth_geometry(gear: Gear, base: str) -> None:
    """Cross-field checks: a tooth that can be manufactured and meshed."""
    mm = 1e-3
    d, d_b, d_a, d_f = (gear.reference_diameter, gear.base_diameter,
                        gear.outside_diameter, gear.root_diameter)
    if d_f <= 0.0:
        raise ModelError(f"root diameter d_f = {d_f / mm:.3f} mm is not positive: the "
                         "dedendum is too deep for this number of teeth and profile shift",
                         f"{base}.dedendum_coefficient")
    if not d_f < d_a:
        raise ModelError(f"tip diameter {d_a / mm:.3f} mm must exceed the root diameter "
                         f"{d_f / mm:.3f} mm", f"{base}.tip_diameter")
    if not d_b < d_a:
        raise ModelError(f"tip diameter {d_a / mm:.3f} mm must exceed the base diameter "
                         f"{d_b / mm:.3f} mm: no involute flank remains", f"{base}.tip_diameter")
    if d_a > d + 4.0 * gear.normal_module * (1.0 + abs(gear.profile_shift)):
        raise ModelError(f"tip diameter {d_a / mm:.3f} mm is far above the reference "
                         f"diameter {d / mm:.3f} mm", f"{base}.tip_diameter")
    if gear.tip_thickness <= 0.0:
        raise ModelError(f"the tooth is pointed below the tip circle (tip thickness "
                         f"{gear.tip_thickness / mm:.3f} mm): reduce the tip diameter or the "
                         "profile shift", f"{base}.tip_diameter"
                         if gear.tip_diameter is not None else f"{base}.profile_shift")
    if gear.bore_diameter >= d_f:
        raise ModelError(f"bore diameter {gear.bore_diameter / mm:.3f} mm leaves no rim under "
                         f"the root diameter {d_f / mm:.3f} mm", f"{base}.bore_diameter")
