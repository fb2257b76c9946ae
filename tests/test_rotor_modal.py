"""Single rotor against the published textbook example, with discretization convergence.

Reference
---------
Friswell, Penny, Garvey & Lees, "Dynamics of Rotating Machines", Cambridge University
Press 2010, Example 5.9.1: a 1.5 m steel shaft of 50 mm diameter (E = 211 GPa,
G = 81.2 GPa, rho = 7,810 kg/m^3) on two isotropic bearings of 1 MN/m at its ends,
with disks keyed at 0.5 m (70 mm thick, 280 mm diameter) and 1.0 m (70 mm, 350 mm).
Natural frequencies (rad/s) at 0 rev/min: 86.66, 86.66, 274.31, 274.31, 716.78,
716.78; at 4,000 rev/min: 85.39 (backward), 87.80 (forward), 251.78, 294.71, 600.18,
827.08 - as tabulated in the book and reproduced by ROSS's test suite
(petrobras/ross, ross/tests/test_rotor_assembly.py, rotor_example1).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import rpm

FRISWELL_0 = np.array([86.66, 86.66, 274.31, 274.31, 716.78, 716.78]) / (2 * math.pi)
FRISWELL_4000 = np.array([85.39, 87.80, 251.78, 294.71, 600.18, 827.08]) / (2 * math.pi)


def friswell_rotor():
    steel = dm.Material("friswell_steel", 211e9, 211 / (2 * 81.2) - 1, 7810.0)

    def disk(name, position, diameter, width=0.07, bore=0.05):
        r_o, r_i = diameter / 2, bore / 2
        m = steel.density * math.pi * (r_o ** 2 - r_i ** 2) * width
        return dm.Disk(name, "rotor", position, m, m * (r_o ** 2 + r_i ** 2) / 2,
                       m * (3 * (r_o ** 2 + r_i ** 2) + width ** 2) / 12)

    k = dm.ConstantStiffness(radial=1e6, axial=1e6)
    return dm.Gearbox(
        shafts=[dm.Shaft("rotor", [dm.ShaftSegment(1.5, 0.05)], material=steel)], gears=[],
        meshes=[], bearings=[dm.Bearing("L", "rotor", 0.0, k), dm.Bearing("R", "rotor", 1.5, k)],
        disks=[disk("D1", 0.5, 0.28), disk("D2", 1.0, 0.35)])


def lateral(result):
    return np.array([f for f, k in zip(result.frequencies, result.kinds) if k.startswith("bending")])


@pytest.mark.parametrize("speed, expected", [(0.0, FRISWELL_0), (4000.0, FRISWELL_4000)])
def test_friswell_example_5_9_1(speed, expected):
    options = dm.BuildOptions(max_element_length=0.25, input_boundary="torque")
    result = dm.modal(friswell_rotor(), dm.OperatingPoint(speed * rpm, 0.0), options=options)
    assert lateral(result)[:6] == pytest.approx(expected, rel=0.01)
    assert np.max(np.abs(lateral(result)[:6] / expected - 1)) < 1e-3  # in fact the book's digits


def test_forward_and_backward_whirl_are_identified():
    result = dm.modal(friswell_rotor(), dm.OperatingPoint(4000 * rpm, 0.0),
                      options=dm.BuildOptions(max_element_length=0.25, input_boundary="torque"))
    whirl = [w for w, k in zip(result.whirl, result.kinds) if k.startswith("bending")]
    assert whirl[:6] == ["backward", "forward"] * 3


def test_shaft_discretization_converges():
    errors = []
    for length in (0.5, 0.25, 0.125, 0.0625):
        options = dm.BuildOptions(max_element_length=length, input_boundary="torque")
        f = lateral(dm.modal(friswell_rotor(), dm.OperatingPoint(0.0, 0.0), options=options))[:6]
        errors.append(f)
    reference = errors[-1]
    diffs = [np.max(np.abs(f / reference - 1)) for f in errors[:-1]]
    assert diffs[0] > diffs[1] > diffs[2]
    assert diffs[1] < 1e-3  # 0.25 m elements: within 0.1 % of the converged values


def test_exudyn_beam_elements_agree_when_refined():
    """The geometrically exact beam option converges to the same frequencies (linear shapes)."""
    fine = dm.BuildOptions(max_element_length=0.03, shaft_elements="beam3d", input_boundary="torque")
    ref = dm.BuildOptions(max_element_length=0.25, input_boundary="torque")
    op = dm.OperatingPoint(0.0, 0.0)
    f_beam = lateral(dm.modal(friswell_rotor(), op, options=fine))[:6]
    f_timo = lateral(dm.modal(friswell_rotor(), op, options=ref))[:6]
    assert f_beam == pytest.approx(f_timo, rel=5e-3)
