"""The housing-coupling paper's vehicle gearbox: two stages, three axes, 4th gear.

Source: the housing-coupling paper ("influences of transmission housing
elastic deformations on the vibration gear shafting characteristics"),
Sections 2 and 7: a two-stage, three-axis vehicle gearbox, 4th gear, engine
speed 2,000 rpm, load 888 N m, nine bearings, engine excitation at 200 Hz
and mesh frequencies near 1,100 and 1,130 Hz. Its parameter tables (bearing
models, gear data, support stiffness) are not in the text, so every value
below is a documented, plausible choice that reproduces what the text states.

Layout (assumed)
----------------
A classic countershaft ("three-axis") manual gearbox: the ``input`` shaft and
the ``output`` (main) shaft are coaxial on the housing z axis; the
``countershaft`` runs parallel at 156 mm. The constant-mesh pair A-B drives
the countershaft, the 4th-gear pair C-E drives the output. Gears A, B and E
carry the paper's labels (the gears it observes, one per shaft); C is our
name for the countershaft's 4th-gear wheel.

Gears (assumed; chosen to meet the stated mesh frequencies)
-----------------------------------------------------------
- A-B: z = 33/37, m_n = 4 mm, beta = 24 deg, alpha_n = 20 deg; A left hand.
  Mesh frequency 33 x 2000/60 = 1,100.0 Hz.
- C-E: z = 38/47, m_n = 3.5 mm, beta = 20 deg; C right hand. The
  countershaft turns at 2000 x 33/37 = 1,783.8 rpm, so the mesh frequency is
  38 x 1783.8/60 = 1,129.7 Hz.
- Both pairs at the common center distance of 156 mm through profile shifts
  (x = +0.3623 each for A-B, -0.3114 each for C-E), ISO 53 basic rack
  (1.0/1.25/0.38), tips from the rack. B and C have the same hand so that
  their axial forces on the countershaft oppose. 4th-gear ratio
  (37/33)(47/38) = 1.387.

Mesh stiffness
--------------
The paper computes the time-varying mesh stiffness from the tooth bending,
shear, foundation and contact deformations (its Section 3.2, literature
[32]): here the potential-energy method on face slices
(`PotentialEnergyStiffness`), which gives both the mean stiffness and its
mesh-frequency harmonics. No microgeometry (the paper gives none).

Shafts and bearings (assumed)
-----------------------------
Nine deep-groove ball bearings, three per shaft (B1-B3 input, B4-B6
countershaft, B7-B9 output), all grounded in the housing: the paper's
lumped model treats every bearing as a support of the housing. Constant
support stiffness, radial 4e8 N/m (6e8 N/m for the two 60-65 mm bearings
next to the gears) and axial 5e7 N/m, in the range the paper's speed-
dependent bearing model gives for truck bearings at 2,000 rpm. A clutch hub
(8 kg, 0.09 kg m^2) sits on the input shaft's spline end.

Engine excitation (assumed)
---------------------------
The paper fits the engine torque as a mean plus harmonics (its Figure 19,
values not in the text). Here: the 6th order of the input speed, 200 Hz at
2,000 rpm as the paper states, with an amplitude of 25 % of the mean torque
(222 N m).
"""

from __future__ import annotations

import dataclasses
import math

from ..components.bearings.bearing import Bearing, BearingCatalog, ConstantStiffness
from ..components.bearings.ball_bearing import DeepGrooveBallBearing
from ..components.excitation import EngineExcitation, OperatingPoint
from ..components.gearing.gear import Gear
from ..components.gearing.gear_pair import GearPair
from ..components.gearing.mesh_models import PotentialEnergyStiffness
from ..components.shaft import Disk, Shaft, ShaftSegment
from ..gearbox import Gearbox
from .ev_axle import _mm, _segments

_DEG = math.pi / 180.0
_RPM = math.pi / 30.0

NOMINAL_SPEED = 2000 * _RPM
"""Engine (input) speed of the paper's 4th-gear study (rad/s): 2,000 rpm."""
NOMINAL_TORQUE = 888.0
"""Input torque of the paper's 4th-gear study (N m)."""
CENTER_DISTANCE = _mm(156)
"""Distance between the main axis and the countershaft (m)."""
MESH_SLICES = 24
"""Face slices of the potential-energy mesh stiffness (-): enough for the 20-24 deg helices."""


def _gears() -> list[Gear]:
    constant = dict(normal_module=_mm(4), pressure_angle=20 * _DEG, helix_angle=24 * _DEG,
                    profile_shift=0.3623)
    fourth = dict(normal_module=_mm(3.5), pressure_angle=20 * _DEG, helix_angle=20 * _DEG,
                  profile_shift=-0.3114)
    return [
        Gear("A", teeth=33, face_width=_mm(32), hand="left", shaft="input",
             position=_mm(185), **constant),
        Gear("B", teeth=37, face_width=_mm(30), hand="right", bore_diameter=_mm(60),
             shaft="countershaft", position=_mm(35), **constant),
        Gear("C", teeth=38, face_width=_mm(36), hand="right", bore_diameter=_mm(60),
             shaft="countershaft", position=_mm(190), **fourth),
        Gear("E", teeth=47, face_width=_mm(34), hand="left", bore_diameter=_mm(65),
             shaft="output", position=_mm(100), **fourth),
    ]


def _shafts() -> list[Shaft]:
    return [
        Shaft("input", _segments((60, 40), (30, 50), (50, 55), (25, 60), (40, 55), (25, 45))),
        Shaft("countershaft", _segments((20, 45), (40, 60), (90, 55), (65, 60), (25, 50)),
              origin=(CENTER_DISTANCE, 0.0, _mm(150))),
        Shaft("output", _segments((20, 45), (60, 60), (40, 65), (65, 60), (30, 65), (55, 55),
                                  (30, 50)), origin=(0.0, 0.0, _mm(240))),
    ]


# name: (shaft, position mm, D_i, D_o, B mm, C, C0 kN, designation)
_BEARINGS = {
    "B1": ("input", 75.0, 50, 90, 20, 37.1, 23.2, "6210"),
    "B2": ("input", 152.5, 60, 110, 22, 55.3, 36.0, "6212"),
    "B3": ("input", 217.5, 45, 85, 19, 35.1, 21.6, "6209"),
    "B4": ("countershaft", 10.0, 45, 85, 19, 35.1, 21.6, "6209"),
    "B5": ("countershaft", 120.0, 55, 100, 21, 46.2, 29.0, "6211"),
    "B6": ("countershaft", 225.0, 50, 90, 20, 37.1, 23.2, "6210"),
    "B7": ("output", 10.0, 45, 85, 19, 35.1, 21.6, "6209"),
    "B8": ("output", 200.0, 65, 120, 23, 58.5, 40.5, "6213"),
    "B9": ("output", 285.0, 50, 90, 20, 37.1, 23.2, "6210"),
}


def _bearings() -> list[Bearing]:
    out = []
    for name, (shaft, pos, d_i, d_o, width, c, c0, designation) in _BEARINGS.items():
        radial = 6e8 if d_i >= 60 else 4e8
        out.append(Bearing(
            name, shaft, _mm(pos), stiffness=ConstantStiffness(radial=radial, axial=5e7),
            catalog=BearingCatalog(bore=_mm(d_i), outer_diameter=_mm(d_o), width=_mm(width),
                                   dynamic_load_rating=c * 1e3, static_load_rating=c0 * 1e3,
                                   designation=designation)))
    return out


def vehicle_3axis(rolling: bool = False) -> Gearbox:
    """The housing-coupling paper's two-stage, three-axis vehicle gearbox in 4th gear.

    Shafts ``input``, ``countershaft`` and ``output``; gears A, B, C, E;
    bearings B1-B9. Every parameter the paper does not publish is assumed:
    see this module's documentation.

    Parameters
    ----------
    rolling : bool, optional
        Give each bearing the load- and speed-dependent law of its catalog entry
        (`DeepGrooveBallBearing.from_catalog`, zero clearance) instead of the
        assumed constant stiffness.

    Returns
    -------
    Gearbox
        The model, with the paper's operating point (888 N m at 2,000 rpm, an
        engine order at 200 Hz).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> state = dm.examples.vehicle_3axis().operating_state()
    >>> [round(m.mesh_frequency, 1) for m in state.meshes.values()]
    [1100.0, 1129.7]
    """
    gears = _gears()
    g = {gear.name: gear for gear in gears}
    model = PotentialEnergyStiffness(slices=MESH_SLICES)
    meshes = [GearPair(g["A"], g["B"], center_distance=CENTER_DISTANCE, stiffness=model),
              GearPair(g["C"], g["E"], center_distance=CENTER_DISTANCE, stiffness=model)]
    engine = EngineExcitation(orders=(6.0,), amplitudes=(0.25 * NOMINAL_TORQUE,))
    bearings = _bearings()
    if rolling:
        bearings = [dataclasses.replace(b, stiffness=DeepGrooveBallBearing.from_catalog(b.catalog))
                    for b in bearings]
    return Gearbox(
        shafts=_shafts(), gears=gears, meshes=meshes, bearings=bearings,
        disks=[Disk("clutch", "input", _mm(25), mass=8.0, polar_inertia=0.09,
                    diametral_inertia=0.05)],
        input_shaft="input", output_shaft="output", name="vehicle_3axis",
        housing_model="vehicle_3axis",
        description=("Two-stage three-axis vehicle gearbox of the housing-coupling paper, 4th "
                     "gear; parameters not in the paper are assumed (see "
                     "drivetrain_mbs.examples.vehicle_gearbox)."),
        operating=OperatingPoint(input_speed=NOMINAL_SPEED, input_torque=NOMINAL_TORQUE,
                                 excitation=engine))
