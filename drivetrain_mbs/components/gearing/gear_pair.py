"""External involute gear pair: working geometry and contact ratios.

Formulas follow ISO 21771:2007 (cylindrical involute gears and gear pairs)
and DIN 3960; symbols in the docstrings are theirs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from drivetrain_base.validation import check_instance, check_real
from ...errors import ModelError
from .gear import Gear
from .involute import inv, inv_inverse, roll_length
from .mesh_models import MeshDamping, MeshFriction, MeshStiffnessModel, TableStiffness
from .microgeometry import PairModifications
from .misalignment import Misalignment

CENTER_DISTANCE_TOLERANCE = 1e-5
"""Largest accepted difference between a given center distance and the one of
the profile shifts (m); the same tolerance as the Gearbox shaft-distance check."""


@dataclass(frozen=True)
class GearPair:
    """Two external gears in mesh.

    The working center distance follows from the profile shifts (the
    no-backlash condition), or is given and then checked against them.

    Parameters
    ----------
    gear_a : Gear
        First gear (usually the driving pinion); the mesh is named after it.
    gear_b : Gear
        Second gear.
    center_distance : float or None, optional
        Working center distance a (m). None uses the one of the profile shifts;
        a given value must agree with it within `CENTER_DISTANCE_TOLERANCE`.
    stiffness : MeshStiffnessModel or None, optional
        Mesh stiffness model (`ISO6336Stiffness`, `PotentialEnergyStiffness`,
        `TableStiffness`); None means the ISO 6336 mean c_gamma_alpha b.
    modifications : PairModifications or None, optional
        Flank microgeometry of both gears (crowning, tip relief); None for none.
    damping : MeshDamping or None, optional
        Mesh damping model; None for none.
    backlash : float or None, optional
        Normal backlash j_bn (m): the play between the back flanks along the
        line of action. With it, time integration lets the teeth separate (no
        force inside the play) and hit the back flanks (vibro-impact); None
        (default) keeps the drive flanks in contact, a linear mesh. Linear
        analyses (modes, forced response) linearize about drive-flank contact
        either way.
    friction : MeshFriction or None, optional
        Coulomb friction on the flanks (`flank_friction`: the forces across the line
        of action and the friction torques); None for frictionless flanks.
    manufacturing_misalignment : Misalignment or None, optional
        f_ma of ISO 6336-1 (3.2): the mesh misalignment from manufacturing and
        assembly (bore positions, helix deviations), in the sign convention of
        `Misalignment`; it adds to the deflection part f_sh in the alignment of
        the gearbox (`dm.mesh_alignment`, `BuildOptions.mesh_misalignment`).
        None (default) for none.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    >>> round(pair.overlap_ratio, 3), round(pair.transverse_contact_ratio, 3)
    (1.464, 2.048)
    """

    gear_a: Gear
    gear_b: Gear
    center_distance: float | None = None
    stiffness: MeshStiffnessModel | None = None
    modifications: PairModifications | None = None
    damping: MeshDamping | None = None
    backlash: float | None = None
    friction: MeshFriction | None = None
    manufacturing_misalignment: Misalignment | None = None

    def __post_init__(self) -> None:
        a = check_instance(self.gear_a, "meshes.gear_a", Gear, "a Gear")
        b = check_instance(self.gear_b, "meshes.gear_b", Gear, "a Gear")
        base = f"meshes.{a.name}-{b.name}"
        _check_compatible(a, b, base)
        if self.center_distance is not None:
            value = check_real(self.center_distance, f"{base}.center_distance", unit="m",
                               minimum=0.0, strict_minimum=True, plausible=(1e-3, 50.0))
            object.__setattr__(self, "center_distance", value)
            _check_center_distance(self, value, base)
        _check_contact(self, base)
        _check_mesh_options(self, base)
        if self.backlash is not None:
            object.__setattr__(self, "backlash", check_real(
                self.backlash, f"{base}.backlash", unit="m", minimum=0.0, strict_minimum=True,
                plausible=(1e-7, 2e-3)))
        if self.manufacturing_misalignment is not None:
            check_instance(self.manufacturing_misalignment, f"{base}.manufacturing_misalignment",
                           Misalignment, "a Misalignment")

    @property
    def name(self) -> str:
        """Mesh name, ``"<gear_a>-<gear_b>"``."""
        return f"{self.gear_a.name}-{self.gear_b.name}"

    @property
    def ratio(self) -> float:
        """Gear ratio u = z_b / z_a (-): speed of A over speed of B."""
        return self.gear_b.teeth / self.gear_a.teeth

    @property
    def shift_sum(self) -> float:
        """Sum of the profile shift coefficients x_a + x_b (-)."""
        return self.gear_a.profile_shift + self.gear_b.profile_shift

    @property
    def reference_center_distance(self) -> float:
        """Center distance of the unshifted pair, a_d = (d_a + d_b) / 2 (m)."""
        return 0.5 * (self.gear_a.reference_diameter + self.gear_b.reference_diameter)

    @cached_property
    def center_distance_from_shifts(self) -> float:
        """Working center distance of zero backlash for the profile shifts (m).

        inv(alpha_wt) = inv(alpha_t) + 2 (x_a + x_b) tan(alpha_n) / (z_a + z_b),
        a = a_d cos(alpha_t) / cos(alpha_wt).
        """
        g = self.gear_a
        value = inv(g.transverse_pressure_angle) + 2.0 * self.shift_sum * math.tan(
            g.pressure_angle) / (g.teeth + self.gear_b.teeth)
        alpha_wt = inv_inverse(max(value, 0.0))
        return self.reference_center_distance * math.cos(g.transverse_pressure_angle) / math.cos(alpha_wt)

    @property
    def working_center_distance(self) -> float:
        """Center distance in use: the given one, else that of the shifts (m)."""
        return self.center_distance_from_shifts if self.center_distance is None else self.center_distance

    @property
    def working_pressure_angle(self) -> float:
        """Transverse working pressure angle alpha_wt = acos(a_d cos(alpha_t) / a) (rad)."""
        c = self.reference_center_distance * math.cos(self.gear_a.transverse_pressure_angle)
        return math.acos(min(c / self.working_center_distance, 1.0))

    @property
    def working_pitch_diameters(self) -> tuple[float, float]:
        """Working pitch diameters d_w = 2 a z / (z_a + z_b) of gear A and B (m)."""
        za, zb = self.gear_a.teeth, self.gear_b.teeth
        a = self.working_center_distance
        return 2.0 * a * za / (za + zb), 2.0 * a * zb / (za + zb)

    @property
    def face_width(self) -> float:
        """Common face width b = min(b_a, b_b) (m)."""
        return min(self.gear_a.face_width, self.gear_b.face_width)

    @property
    def base_pitch(self) -> float:
        """Transverse base pitch p_bt (m)."""
        return self.gear_a.transverse_base_pitch

    @property
    def normal_base_pitch(self) -> float:
        """Normal base pitch p_bn = pi m_n cos(alpha_n) (m)."""
        return math.pi * self.gear_a.normal_module * math.cos(self.gear_a.pressure_angle)

    @property
    def base_helix_angle(self) -> float:
        """Base helix angle beta_b (rad)."""
        return self.gear_a.base_helix_angle

    @property
    def recess_and_approach(self) -> tuple[float, float]:
        """Lengths of the path of contact on either side of the pitch point (m).

        Returns
        -------
        tuple of float
            (g_a, g_f): the part limited by gear B's tip (approach when A
            drives) and by gear A's tip (recess).
        """
        a, b = self.gear_a, self.gear_b
        alpha = self.working_pressure_angle
        g_b = roll_length(b.outside_diameter / 2, b.base_diameter / 2) - b.base_diameter / 2 * math.tan(alpha)
        g_a = roll_length(a.outside_diameter / 2, a.base_diameter / 2) - a.base_diameter / 2 * math.tan(alpha)
        return g_b, g_a

    @property
    def path_of_contact(self) -> float:
        """Length of the transverse path of contact g_alpha (m)."""
        return sum(self.recess_and_approach)

    @property
    def transverse_contact_ratio(self) -> float:
        """Transverse contact ratio eps_alpha = g_alpha / p_bt (-)."""
        return self.path_of_contact / self.base_pitch

    @property
    def overlap_ratio(self) -> float:
        """Overlap ratio eps_beta = b sin(beta) / (pi m_n) (-), b the common face width."""
        g = self.gear_a
        return self.face_width * math.sin(g.helix_angle) / (math.pi * g.normal_module)

    @property
    def total_contact_ratio(self) -> float:
        """Total contact ratio eps_gamma = eps_alpha + eps_beta (-)."""
        return self.transverse_contact_ratio + self.overlap_ratio

    @property
    def tip_clearances(self) -> tuple[float, float]:
        """Radial clearance between each tip and the mating root circle (m).

        Returns
        -------
        tuple of float
            (c_a, c_b) = (a - r_a,A - r_f,B, a - r_a,B - r_f,A).
        """
        a, b, dist = self.gear_a, self.gear_b, self.working_center_distance
        return (dist - (a.outside_diameter + b.root_diameter) / 2,
                dist - (b.outside_diameter + a.root_diameter) / 2)

    def mesh_frequency(self, speed_a: float) -> float:
        """Tooth-mesh frequency f_z = z_a |omega_a| / (2 pi) (Hz).

        Parameters
        ----------
        speed_a : float
            Rotational speed of gear A (rad/s).

        Returns
        -------
        float
            Mesh frequency (Hz).
        """
        return self.gear_a.teeth * abs(float(speed_a)) / (2.0 * math.pi)

    def line_of_action(self, center_direction: ArrayLike, axis: ArrayLike,
                       flank: int = 1) -> np.ndarray:
        """Unit vector of the normal tooth force that gear A exerts on gear B.

        Parameters
        ----------
        center_direction : array_like, shape (3,)
            Unit vector from gear A's axis to gear B's axis, normal to the axis.
        axis : array_like, shape (3,)
            Unit vector of gear A's rotation axis.
        flank : {1, -1}, optional
            +1 when the torque of gear A on gear B acts in the positive sense
            about ``axis`` (A's flank facing its positive rotation is loaded),
            -1 for the opposite flank (coast side).

        Returns
        -------
        numpy.ndarray, shape (3,)
            n = cos(beta_b) (flank cos(alpha_wt) e_t + sin(alpha_wt) e_c)
            - flank h_A sin(beta_b) e_z, with e_t = e_z x e_c and h_A = +1 for
            a right-hand, -1 for a left-hand gear A. The transverse part is
            tangent to both base circles and points from A towards B's side of
            the pitch point.
        """
        if flank not in (1, -1):
            raise ModelError(f"flank must be +1 or -1, got {flank!r}", "flank")
        e_c = np.asarray(center_direction, dtype=float)
        e_z = np.asarray(axis, dtype=float)
        e_t = np.cross(e_z, e_c)
        alpha, beta_b = self.working_pressure_angle, self.base_helix_angle
        transverse = flank * math.cos(alpha) * e_t + math.sin(alpha) * e_c
        return (math.cos(beta_b) * transverse
                - flank * self.gear_a.helix_sign * math.sin(beta_b) * e_z)


def tip_diameters_for_contact_ratio(gear_a: Gear, gear_b: Gear, target: float,
                                    center_distance: float | None = None,
                                    min_tip_thickness: float = 0.2) -> tuple[float, float]:
    """Tip diameters of two gears that give a transverse contact ratio.

    One equation, two unknowns; the rule: both tips change from their nominal
    d + 2 m_n (h_aP* + x) by the same addendum modification k m_n, which keeps
    the two tip clearances equal (DIN 3960 tip shortening; the KHK worked
    examples size tips the same way). If that leaves a tooth with a normal tip
    thickness below ``min_tip_thickness * m_n``, that gear's tip is held at
    the minimum thickness and the mating tip alone reaches the target.

    Parameters
    ----------
    gear_a, gear_b : Gear
        The gears (their ``tip_diameter`` is ignored).
    target : float
        Desired transverse contact ratio eps_alpha (-).
    center_distance : float, optional
        Working center distance (m); default that of the profile shifts.
    min_tip_thickness : float, optional
        Smallest normal tip thickness s_an / m_n (-); 0.2 is the usual limit.

    Returns
    -------
    tuple of float
        (d_a of gear A, d_a of gear B) (m).
    """
    m_n = gear_a.normal_module
    nominal = (gear_a.nominal_tip_diameter, gear_b.nominal_tip_diameter)
    tips = _solve_tips(gear_a, gear_b, target, center_distance,
                       lambda k: (nominal[0] + 2 * k * m_n, nominal[1] + 2 * k * m_n))
    for i, gear in enumerate((gear_a, gear_b)):
        if _tip_thickness(gear, tips[i]) < min_tip_thickness * m_n:
            held = _tip_for_thickness(gear, min_tip_thickness * m_n)
            other = nominal[1 - i]
            return _solve_tips(gear_a, gear_b, target, center_distance,
                               lambda k: ((held, other + 2 * k * m_n) if i == 0
                                          else (other + 2 * k * m_n, held)))
    return tips


def _tip_thickness(gear: Gear, tip: float) -> float:
    """Normal tip thickness s_an of ``gear`` for a tip diameter (m)."""
    beta_a = math.atan(math.tan(gear.helix_angle) * tip / gear.reference_diameter)
    return gear.transverse_thickness_at(tip) * math.cos(beta_a)


def _tip_for_thickness(gear: Gear, thickness: float) -> float:
    """Tip diameter at which the normal tip thickness equals ``thickness`` (m)."""
    lo = gear.base_diameter * (1 + 1e-9)
    hi = gear.reference_diameter + 4 * gear.normal_module * (1 + abs(gear.profile_shift))
    return brentq(lambda d: _tip_thickness(gear, d) - thickness, lo, hi, xtol=1e-12)


def _solve_tips(gear_a: Gear, gear_b: Gear, target: float, center_distance: float | None,
                tips_of) -> tuple[float, float]:
    """Solve tips_of(k) for the addendum change k that gives the target contact ratio."""
    def residual(k: float) -> float:
        tip_a, tip_b = tips_of(k)
        try:
            pair = GearPair(dataclasses.replace(gear_a, tip_diameter=tip_a),
                            dataclasses.replace(gear_b, tip_diameter=tip_b), center_distance)
        except ModelError:
            return math.nan
        return pair.transverse_contact_ratio - target

    k = brentq(residual, *_bracket(residual), xtol=1e-13)
    return tips_of(k)


def _bracket(residual) -> tuple[float, float]:
    """Find a sign change of ``residual`` over an addendum change k in [-1.5, 1.5]."""
    ks = np.linspace(-1.5, 1.5, 301)
    values = [residual(k) for k in ks]
    for k0, k1, r0, r1 in zip(ks[:-1], ks[1:], values[:-1], values[1:]):
        if np.isfinite(r0) and np.isfinite(r1) and r0 * r1 <= 0.0:
            return float(k0), float(k1)
    raise ModelError("no tip diameters reach this transverse contact ratio", "tip_diameter")


def _check_compatible(a: Gear, b: Gear, base: str) -> None:
    if a.name == b.name:
        raise ModelError(f"a gear cannot mesh with itself ({a.name!r})", f"{base}.gear_b")
    if not math.isclose(a.normal_module, b.normal_module, rel_tol=1e-9):
        raise ModelError(f"normal modules differ: {a.normal_module * 1e3:g} mm ({a.name}) and "
                         f"{b.normal_module * 1e3:g} mm ({b.name})", f"{base}.gear_b")
    if not math.isclose(a.pressure_angle, b.pressure_angle, rel_tol=1e-9):
        raise ModelError(f"normal pressure angles differ: {math.degrees(a.pressure_angle):g} deg "
                         f"and {math.degrees(b.pressure_angle):g} deg", f"{base}.gear_b")
    if not math.isclose(a.helix_angle, b.helix_angle, rel_tol=1e-9, abs_tol=1e-12):
        raise ModelError(f"helix angles differ: {math.degrees(a.helix_angle):g} deg and "
                         f"{math.degrees(b.helix_angle):g} deg", f"{base}.gear_b")
    if a.helix_angle > 0.0 and a.hand == b.hand:
        raise ModelError(f"both gears are {a.hand}-handed: an external helical pair needs "
                         "opposite hands", f"{base}.gear_b")


def _check_center_distance(pair: GearPair, value: float, base: str) -> None:
    from_shifts = pair.center_distance_from_shifts
    if abs(value - from_shifts) > CENTER_DISTANCE_TOLERANCE:
        needed = _shift_sum_for(pair, value)
        raise ModelError(
            f"center distance {value * 1e3:.4f} mm disagrees with the profile shifts "
            f"(x_a + x_b = {pair.shift_sum:.4f} gives {from_shifts * 1e3:.4f} mm; this center "
            f"distance needs x_a + x_b = {needed:.4f})", f"{base}.center_distance")


def _shift_sum_for(pair: GearPair, center_distance: float) -> float:
    g = pair.gear_a
    c = pair.reference_center_distance * math.cos(g.transverse_pressure_angle) / center_distance
    if c >= 1.0:
        return math.nan
    alpha_wt = math.acos(c)
    return ((inv(alpha_wt) - inv(g.transverse_pressure_angle)) * (g.teeth + pair.gear_b.teeth)
            / (2.0 * math.tan(g.pressure_angle)))


def _check_contact(pair: GearPair, base: str) -> None:
    a, b = pair.gear_a, pair.gear_b
    dist, alpha = pair.working_center_distance, pair.working_pressure_angle
    if dist <= 0.5 * (a.base_diameter + b.base_diameter):
        raise ModelError("center distance is below the sum of the base radii", f"{base}.center_distance")
    line = dist * math.sin(alpha)  # length between the base-circle tangent points T_A T_B
    for tip_gear, other in ((a, b), (b, a)):
        reach = roll_length(tip_gear.outside_diameter / 2, tip_gear.base_diameter / 2)
        if reach > line:
            raise ModelError(
                f"involute interference: the tip of {tip_gear.name} reaches below the base "
                f"circle of {other.name}", f"gears.{tip_gear.name}.tip_diameter")
    for clearance, tip_gear, other in zip(pair.tip_clearances, (a, b), (b, a)):
        if clearance <= 0.0:
            raise ModelError(
                f"the tip of {tip_gear.name} runs into the root of {other.name} (tip clearance "
                f"{clearance * 1e3:.3f} mm)", f"gears.{tip_gear.name}.tip_diameter")
    if pair.path_of_contact <= 0.0:
        raise ModelError("the tips do not reach the line of action: no contact",
                         f"{base}.center_distance")


def _check_mesh_options(pair: GearPair, base: str) -> None:
    """Check the stiffness, modifications and damping slots of a gear pair.

    Parameters
    ----------
    pair : GearPair
        The pair.
    base : str
        Its key path, ``"meshes.<a>-<b>"``.
    """
    if pair.stiffness is not None:
        check_instance(pair.stiffness, f"{base}.stiffness", MeshStiffnessModel,
                       "a mesh stiffness model (ISO6336Stiffness, PotentialEnergyStiffness, "
                       "TableStiffness)")
        if isinstance(pair.stiffness, TableStiffness):
            period = 2.0 * math.pi / pair.gear_a.teeth
            if pair.stiffness.angle[-1] >= period:
                raise ModelError(f"angles must lie within one mesh period 2 pi / z_A = "
                                 f"{period:.6g} rad", f"{base}.stiffness.angle")
    if pair.modifications is not None:
        check_instance(pair.modifications, f"{base}.modifications", PairModifications,
                       "a PairModifications")
        _check_modifications(pair, pair.modifications, base)
    if pair.damping is not None:
        check_instance(pair.damping, f"{base}.damping", MeshDamping, "a MeshDamping")
    if pair.friction is not None:
        check_instance(pair.friction, f"{base}.friction", MeshFriction, "a MeshFriction")


def _check_modifications(pair: GearPair, mods: PairModifications, base: str) -> None:
    """Check the tip-relief start diameters and end-relief lengths against a pair.

    Parameters
    ----------
    pair : GearPair
        The pair carrying the modifications.
    mods : PairModifications
        Its modifications.
    base : str
        Key path of the pair, e.g. ``"meshes.G1-G2"``.
    """
    for key, gear in (("gear_a", pair.gear_a), ("gear_b", pair.gear_b)):
        mod = getattr(mods, key)
        if sum(mod.end_relief_length) > pair.face_width:
            raise ModelError(
                f"end relief lengths {mod.end_relief_length[0] * 1e3:g} + "
                f"{mod.end_relief_length[1] * 1e3:g} mm exceed the common face width "
                f"{pair.face_width * 1e3:g} mm", f"{base}.modifications.{key}.end_relief_length")
        start = mod.tip_relief_start
        if start is None:
            continue
        if not gear.base_diameter < start < gear.outside_diameter:
            raise ModelError(
                f"tip relief start diameter {start * 1e3:.3f} mm must lie between the base "
                f"diameter {gear.base_diameter * 1e3:.3f} mm and the tip diameter "
                f"{gear.outside_diameter * 1e3:.3f} mm of {gear.name}",
                f"{base}.modifications.{key}.tip_relief_start")
