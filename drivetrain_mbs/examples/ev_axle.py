"""The damping article's electric-vehicle axle: a single-speed, two-stage gearbox.

Source: S. Ebrahimi, "A Comparative Study of the Effect of Damping in the
Dynamic Analysis of Drivetrains for NVH Performance Evaluation" (the damping
article), Tables 1-3 and Figure 1. Nominal operating point: 320 N m at
2,742 rpm on the input shaft.

From the article (Table 1, gears; Table 3, bearings)
----------------------------------------------------
=====  ===  ======  ===  =====  =======  ===================  ========
gear   z    b [mm]  m_n  beta   x        h_fP*/rho_fP*/h_aP*  a [mm]
=====  ===  ======  ===  =====  =======  ===================  ========
G1     23   25      2.5  30     0.0163   1.80/0.19/1.35       107.99
G2     53   23      2.5  30     -0.6682  1.80/0.19/1.35       107.99
G3     23   40      2.6  15     0.4706   1.60/0.29/1.60       150.22
G4     89   38      2.6  15     -0.6659  1.60/0.29/1.60       150.22
=====  ===  ======  ===  =====  =======  ===================  ========

Normal pressure angle 20 deg for both pairs. Bearings B1-B8 with the
article's D_i, D_o, B, C, C_0 and clearances; by their catalog data they are
deep-groove ball bearings 6210 (B1, B5, B6), 6310 (B2), 6209 (B3, B4) and,
with zero clearance, tapered roller bearings 32916 (B7, B8).

Tip diameters (derived)
-----------------------
Table 1 lists no tip diameters, and tips from the basic rack,
d + 2 m_n (h_aP* + x), give eps_alpha = 1.916 (G1-G2) and 2.397 (G3-G4)
instead of the article's 2.048 and 2.104; for G3-G4 they even leave no tip
clearance (h_fP* = h_aP* = 1.60) and a pointed G3. One contact ratio fixes
one unknown per pair, so a rule chooses the split
(`drivetrain_mbs.components.gearing.gear_pair.tip_diameters_for_contact_ratio`):
both tips change by the same addendum modification k m_n, keeping the two tip
clearances equal, unless a tooth tip would become thinner than
s_an = 0.2 m_n, in which case that tip is held there and the mating tip alone
reaches the contact ratio.

- G1-G2: k = +0.108, equal tip clearances of 0.31 m_n:
  d_a1 = 73.767 mm, d_a2 = 156.948 mm (eps_alpha = 2.048).
- G3-G4: equal k would leave G3 a tip land of 0.05 m_n, so G3 is held at
  s_an = 0.2 m_n: d_a3 = 70.989 mm, d_a4 = 243.713 mm (eps_alpha = 2.104;
  tip clearances 0.32 and 0.13 m_n).

All four tips stay above the tip-relief start diameters of the article's
Table 2 (69.20, 151.43, 66.39, 241.43 mm). The helix hands are not
published: G1 left, G2 right, G3 right, G4 left, so that the axial forces of
G2 and G3 on the intermediate shaft oppose each other.

Shafts (assumed)
----------------
The article's shaft dimensions are not published (its Table 4 comes from a
KISSsoft shaft model); these are chosen to seat the bearings of Table 3 and
the gears, with all three axes parallel to the housing z axis:

- ``input`` (origin 0, 0, 0; 290 mm): journal 50 (B1 at 10 mm), a 58 mm
  section to the 6310 journal (B2 at 163.5 mm), 45 mm journals either side of
  the integral pinion G1 (B3 at 209.5, B4 at 280.5 mm; G1 at 245 mm on a
  52 mm core). Four bearings on one shaft, as Table 3 lists them; the input
  is the article's speed boundary, so no motor rotor inertia is added.
- ``intermediate`` (origin 107.99, 0, 180 mm; 170 mm): 50 mm journals
  (B5 at 10, B6 at 160 mm), G2 shrunk on a 56 mm seat at 65 mm, integral
  pinion G3 at 115 mm on a 54 mm core.
- ``output`` (origin 107.99, 150.22, 195 mm; 200 mm; hollow, bore 40 mm):
  80 mm journals (B7 at 10, B8 at 190 mm), G4 on a 90 mm seat at 100 mm.

Mesh models (Table 2 and assumptions)
-------------------------------------
Both meshes carry the potential-energy stiffness model on 20 face slices
(`PotentialEnergyStiffness`) and the microgeometry of the article's Table 2,
which lists the amounts by gear pair; each gear of a pair gets them
(KISSsoft, which the article used, defines modifications per gear), with the
tip-relief start diameter of that gear (`TIP_RELIEF_START`):

=================================  =========  =========
modification                       G1, G2     G3, G4
=================================  =========  =========
flank crowning C_beta              8 um       6 um
arc-like tip relief C_alpha_a      10 um      4 um
profile crowning C_alpha           5 um       8 um
=================================  =========  =========

No mesh damping is set: the article varies it (500, 1,000, 2,000 N s/m);
see `drivetrain_mbs.mesh_damping`.

Bearing stiffness (assumed, constant)
-------------------------------------
Radial 2e8 N/m and axial 3e7 N/m for the ball bearings (tangent stiffness of
a 6210 at a few kN by Palmgren's point-contact deflection formula), radial
1e9 N/m and axial 5e8 N/m for the preloaded tapered roller pair. These stand
in for the load- and speed-dependent laws, which ``ev_two_stage(rolling=True)``
uses instead: deep-groove ball bearings from Table 3's catalog data and
clearances (6210 with 10 balls of 12.7 mm and 6310 with 8 of 19.05 mm, the
manufacturer's internal data, with which Table 3's axial clearances follow
from its radial ones to 0.1 um; 6209 estimated from C_0), and the 32916
tapered roller bearings estimated from C_0 with the default 15 deg cup angle,
arranged face to face (B7 takes thrust toward -z, B8 toward +z).
"""

from __future__ import annotations

import math
from decimal import Decimal

from ..components.bearings.ball_bearing import DeepGrooveBallBearing
from ..components.bearings.bearing import Bearing, BearingCatalog, ConstantStiffness
from ..components.bearings.roller_bearing import TaperedRollerBearing
from ..components.excitation import OperatingPoint
from ..components.gearing.gear import Gear
from ..components.gearing.gear_pair import GearPair
from ..components.gearing.mesh_models import PotentialEnergyStiffness
from ..components.gearing.microgeometry import PairModifications, ToothModification
from ..components.shaft import Shaft, ShaftSegment
from ..gearbox import Gearbox

_DEG = math.pi / 180.0


def _mm(value: float) -> float:
    """Millimetres to metres, rounded once: the float nearest the decimal (107.99 -> 0.10799)."""
    return float(Decimal(repr(value)).scaleb(-3))


def _um(value: float) -> float:
    """Micrometres to metres, rounded once (14.5 -> 1.45e-05)."""
    return float(Decimal(repr(value)).scaleb(-6))

_RPM = math.pi / 30.0

NOMINAL_SPEED = 2742 * _RPM
"""Nominal input speed (rad/s): 2,742 rpm."""
NOMINAL_TORQUE = 320.0
"""Nominal input torque (N m)."""
TABLE_1 = {
    "center_distance": {"G1-G2": _mm(107.99), "G3-G4": _mm(150.22)},
    "transverse_contact_ratio": {"G1-G2": 2.048, "G3-G4": 2.104},
    "overlap_ratio": {"G1-G2": 1.464, "G3-G4": 1.204},
    "total_contact_ratio": {"G1-G2": 3.512, "G3-G4": 3.308},
}
"""Contact data of the damping article's Table 1, for checks."""
TIP_RELIEF_START = {"G1": _mm(69.20), "G2": _mm(151.43), "G3": _mm(66.39), "G4": _mm(241.43)}
"""Start diameters d_Ca of the arc-like tip relief, the damping article's Table 2 (m)."""
TABLE_2 = {
    "G1-G2": {"flank_crowning": _um(8), "tip_relief": _um(10), "profile_crowning": _um(5)},
    "G3-G4": {"flank_crowning": _um(6), "tip_relief": _um(4), "profile_crowning": _um(8)},
}
"""Microgeometry amounts of the damping article's Table 2 by gear pair (m)."""
MESH_SLICES = 20
"""Face slices of the potential-energy mesh stiffness model (-)."""


def table_2_modifications(mesh: str) -> PairModifications:
    """The damping article's Table 2 microgeometry of one mesh, on both of its gears.

    Parameters
    ----------
    mesh : {"G1-G2", "G3-G4"}
        Mesh name.

    Returns
    -------
    PairModifications
        Flank crowning, arc-like tip relief from `TIP_RELIEF_START` and profile
        crowning on each gear.
    """
    gear_a, gear_b = mesh.split("-")
    amounts = TABLE_2[mesh]
    return PairModifications(
        gear_a=ToothModification(tip_relief_start=TIP_RELIEF_START[gear_a], **amounts),
        gear_b=ToothModification(tip_relief_start=TIP_RELIEF_START[gear_b], **amounts))


def _gears() -> list[Gear]:
    stage_1 = dict(normal_module=_mm(2.5), pressure_angle=20 * _DEG, helix_angle=30 * _DEG,
                   addendum_coefficient=1.35, dedendum_coefficient=1.80,
                   root_radius_coefficient=0.19)
    stage_2 = dict(normal_module=_mm(2.6), pressure_angle=20 * _DEG, helix_angle=15 * _DEG,
                   addendum_coefficient=1.60, dedendum_coefficient=1.60,
                   root_radius_coefficient=0.29)
    return [
        Gear("G1", teeth=23, face_width=_mm(25), profile_shift=0.0163, hand="left",
             tip_diameter=_mm(73.767), shaft="input", position=_mm(245), **stage_1),
        Gear("G2", teeth=53, face_width=_mm(23), profile_shift=-0.6682, hand="right",
             tip_diameter=_mm(156.948), bore_diameter=_mm(56), shaft="intermediate",
             position=_mm(65), **stage_1),
        Gear("G3", teeth=23, face_width=_mm(40), profile_shift=0.4706, hand="right",
             tip_diameter=_mm(70.989), shaft="intermediate", position=_mm(115), **stage_2),
        Gear("G4", teeth=89, face_width=_mm(38), profile_shift=-0.6659, hand="left",
             tip_diameter=_mm(243.713), bore_diameter=_mm(90), shaft="output",
             position=_mm(100), **stage_2),
    ]


def _segments(*spec: tuple[float, float] | tuple[float, float, float]) -> list[ShaftSegment]:
    """Segments from (length, outer diameter[, inner diameter]) in mm."""
    return [ShaftSegment(*(_mm(v) for v in s)) for s in spec]


def _shafts() -> list[Shaft]:
    return [
        Shaft("input", _segments((20, 50), (130, 58), (27, 50), (23, 48), (19, 45), (52, 52),
                                 (19, 45))),
        Shaft("intermediate", _segments((20, 50), (75, 56), (55, 54), (20, 50)),
              origin=(_mm(107.99), 0.0, _mm(180))),
        Shaft("output", _segments((20, 80, 40), (160, 90, 40), (20, 80, 40)),
              origin=(_mm(107.99), _mm(150.22), _mm(195))),
    ]


# name: (shaft, position mm, D_i, D_o, B mm, C, C0 kN, radial, axial clearance um, designation)
_TABLE_3 = {
    "B1": ("input", 10.0, 50, 90, 20, 37.1, 23.2, 14.5, 191.4, "6210"),
    "B2": ("input", 163.5, 50, 110, 27, 65.0, 38.0, 14.5, 234.6, "6310"),
    "B3": ("input", 209.5, 45, 85, 19, 35.1, 21.6, 14.5, 188.3, "6209"),
    "B4": ("input", 280.5, 45, 85, 19, 35.1, 21.6, 14.5, 188.3, "6209"),
    "B5": ("intermediate", 10.0, 50, 90, 20, 37.1, 23.2, 6.0, 123.3, "6210"),
    "B6": ("intermediate", 160.0, 50, 90, 20, 37.1, 23.2, 6.0, 123.3, "6210"),
    "B7": ("output", 10.0, 80, 110, 20, 77.0, 132.0, 0.0, 0.0, "32916"),
    "B8": ("output", 190.0, 80, 110, 20, 77.0, 132.0, 0.0, 0.0, "32916"),
}


_BALLS = {"6210": (10, 12.7), "6310": (8, 19.05)}
"""Manufacturer's ball count and diameter (mm) of the deep-groove bearings."""


def _rolling_law(name: str, catalog: BearingCatalog):
    """Load- and speed-dependent law of one Table 3 bearing."""
    if catalog.designation.startswith("3"):
        return TaperedRollerBearing.from_catalog(catalog, orientation=-1 if name == "B7" else 1)
    balls = _BALLS.get(catalog.designation)
    extra = {} if balls is None else {"ball_count": balls[0], "ball_diameter": _mm(balls[1])}
    return DeepGrooveBallBearing.from_catalog(catalog, **extra)


def _bearings(rolling: bool = False) -> list[Bearing]:
    ball = ConstantStiffness(radial=2e8, axial=3e7)
    tapered = ConstantStiffness(radial=1e9, axial=5e8)
    out = []
    for name, (shaft, pos, d_i, d_o, width, c, c0, p_r, p_a, designation) in _TABLE_3.items():
        catalog = BearingCatalog(bore=_mm(d_i), outer_diameter=_mm(d_o), width=_mm(width),
                                 dynamic_load_rating=c * 1e3, static_load_rating=c0 * 1e3,
                                 radial_clearance=_um(p_r), axial_clearance=_um(p_a),
                                 designation=designation)
        if rolling:
            stiffness = _rolling_law(name, catalog)
        else:
            stiffness = tapered if designation.startswith("3") else ball
        out.append(Bearing(name, shaft, _mm(pos), stiffness=stiffness, catalog=catalog))
    return out


def ev_two_stage(rolling: bool = False) -> Gearbox:
    """The damping article's two-stage EV gearbox (Tables 1-3, Figure 1).

    Gears G1-G4 and bearings B1-B8 are named as in the article; shafts
    ``input``, ``intermediate`` and ``output``. Tip diameters are derived from
    Table 1's contact ratios and the shaft geometry and bearing stiffnesses
    are assumed: see this module's documentation for every choice.

    Parameters
    ----------
    rolling : bool, optional
        Rolling-element laws (load- and speed-dependent, from Table 3) for
        B1-B8 instead of the constant stiffnesses.

    Returns
    -------
    Gearbox
        The model, with the nominal operating point 320 N m at 2,742 rpm.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> box = dm.examples.ev_two_stage()
    >>> round(box.meshes["G1-G2"].working_center_distance * 1e3, 2)
    107.99
    """
    gears = _gears()
    g = {gear.name: gear for gear in gears}
    model = PotentialEnergyStiffness(slices=MESH_SLICES)
    meshes = [GearPair(g["G1"], g["G2"], center_distance=_mm(107.99), stiffness=model,
                       modifications=table_2_modifications("G1-G2")),
              GearPair(g["G3"], g["G4"], center_distance=_mm(150.22), stiffness=model,
                       modifications=table_2_modifications("G3-G4"))]
    return Gearbox(
        shafts=_shafts(), gears=gears, meshes=meshes, bearings=_bearings(rolling),
        input_shaft="input", output_shaft="output", name="ev_two_stage",
        housing_model="ev_two_stage",
        description=("Two-stage EV axle of the damping article (Ebrahimi), Tables 1-3, with "
                     "the Table 2 microgeometry and potential-energy mesh stiffness; tip "
                     "diameters derived from its contact ratios, shaft geometry and bearing "
                     "stiffness assumed (see drivetrain_mbs.examples.ev_axle)."),
        operating=OperatingPoint(input_speed=NOMINAL_SPEED, input_torque=NOMINAL_TORQUE))
