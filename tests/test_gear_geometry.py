"""Gear and gear-pair geometry against published worked examples and independent constructions.

References
----------
KHK: Kohara Gear Industry, "Gear Technical Reference", calculation examples of
profile-shifted spur gears (m = 3, z = 12/24, x = 0.6/0.36) and of normal-system
profile-shifted helical gears (m_n = 3, beta = 30 deg, z = 12/60, x_n = 0.09809/0),
as reproduced at bolsover.com/utilitiesforalibre (Profile Shifted External Spur
Gears; Profile Shifted External Helical Gear - Normal). Tabulated to 3-4 decimals.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from drivetrain_mbs import Gear, GearPair, ModelError
from drivetrain_mbs.components.gearing.involute import inv, inv_inverse
from drivetrain_mbs.units import deg, mm
from geometry_tools import path_of_contact_by_intersection


@pytest.fixture
def khk_spur():
    pinion = Gear("P", 12, 3 * mm, 20 * deg, 20 * mm, profile_shift=0.6, tip_diameter=44.840 * mm)
    wheel = Gear("W", 24, 3 * mm, 20 * deg, 20 * mm, profile_shift=0.36, tip_diameter=79.400 * mm)
    return GearPair(pinion, wheel, center_distance=56.5 * mm)


@pytest.fixture
def khk_helical():
    common = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm,
                  helix_angle=30 * deg)
    pinion = Gear("P", 12, hand="left", profile_shift=0.09809, tip_diameter=48.154 * mm, **common)
    wheel = Gear("W", 60, hand="right", profile_shift=0.0, tip_diameter=213.842 * mm, **common)
    return GearPair(pinion, wheel, center_distance=125 * mm)


def test_khk_spur_example(khk_spur):
    p = khk_spur
    assert p.center_distance_from_shifts / mm == pytest.approx(56.4999, abs=1e-4)
    assert math.degrees(p.working_pressure_angle) == pytest.approx(26.0888, abs=1e-4)
    assert p.gear_a.base_diameter / mm == pytest.approx(33.8289, abs=1e-4)
    assert p.gear_b.base_diameter / mm == pytest.approx(67.6579, abs=1e-4)
    assert [d / mm for d in p.working_pitch_diameters] == pytest.approx([37.667, 75.333], abs=1e-3)
    assert p.gear_a.root_diameter / mm == pytest.approx(32.100, abs=1e-3)
    assert p.gear_b.root_diameter / mm == pytest.approx(66.660, abs=1e-3)
    assert p.transverse_contact_ratio == pytest.approx(1.202, abs=5e-4)


def test_khk_spur_tips_follow_equal_clearance_rule():
    from drivetrain_mbs.components.gearing.gear_pair import tip_diameters_for_contact_ratio
    pinion = Gear("P", 12, 3 * mm, 20 * deg, 20 * mm, profile_shift=0.6)
    wheel = Gear("W", 24, 3 * mm, 20 * deg, 20 * mm, profile_shift=0.36)
    pair = GearPair(pinion, wheel)
    # KHK's tips d + 2 m (1 + y - x_other) are the DIN 3960 tip shortening: equal clearances
    y = (pair.center_distance_from_shifts - pair.reference_center_distance) / (3 * mm)
    tips = (36 * mm + 6 * mm * (1 + y - 0.36), 72 * mm + 6 * mm * (1 + y - 0.6))
    assert [t / mm for t in tips] == pytest.approx([44.840, 79.400], abs=1e-3)
    eps = GearPair(dataclasses.replace(pinion, tip_diameter=tips[0]),
                   dataclasses.replace(wheel, tip_diameter=tips[1])).transverse_contact_ratio
    solved = tip_diameters_for_contact_ratio(pinion, wheel, eps)
    assert solved == pytest.approx(tips, abs=1e-9)


def test_khk_helical_example(khk_helical):
    p = khk_helical
    a, b = p.gear_a, p.gear_b
    assert p.center_distance_from_shifts / mm == pytest.approx(125.0000, abs=1e-4)
    assert math.degrees(a.transverse_pressure_angle) == pytest.approx(22.79588, abs=1e-5)
    assert math.degrees(p.working_pressure_angle) == pytest.approx(23.1126, abs=1e-4)
    assert [a.reference_diameter / mm, b.reference_diameter / mm] == pytest.approx([41.569, 207.846], abs=1e-3)
    assert [a.base_diameter / mm, b.base_diameter / mm] == pytest.approx([38.322, 191.611], abs=1e-3)
    assert [a.root_diameter / mm, b.root_diameter / mm] == pytest.approx([34.658, 200.346], abs=1e-3)
    assert [d / mm for d in p.working_pitch_diameters] == pytest.approx([41.667, 208.333], abs=1e-3)
    assert p.transverse_contact_ratio == pytest.approx(1.294, abs=5e-4)
    assert p.overlap_ratio == pytest.approx(1.061, abs=5e-4)
    assert p.total_contact_ratio == pytest.approx(1.294 + 1.061, abs=1e-3)


def test_involute_inverse_round_trip():
    for alpha in np.linspace(1e-3, 1.3, 50):
        assert inv_inverse(inv(alpha)) == pytest.approx(alpha, rel=1e-13)


# --- independent constructions over random gear pairs -------------------------------
pairs = st.builds(
    lambda z1, z2, m, alpha, beta, x1, x2: (z1, z2, m, alpha, beta, x1, x2),
    st.integers(14, 60), st.integers(14, 120), st.sampled_from([1.5, 2.0, 2.5, 4.0]),
    st.floats(17.5, 25.0), st.floats(0.0, 35.0), st.floats(-0.4, 0.6), st.floats(-0.5, 0.6))


def _pair(z1, z2, m, alpha, beta, x1, x2):
    common = dict(normal_module=m * mm, pressure_angle=alpha * deg, face_width=20 * mm,
                  helix_angle=beta * deg)
    try:
        return GearPair(Gear("A", z1, profile_shift=x1, hand="right", **common),
                        Gear("B", z2, profile_shift=x2, hand="left", **common))
    except ModelError:
        return None


@given(pairs)
def test_zero_backlash_condition_of_the_shifted_center_distance(params):
    """s_w,A + s_w,B = p_w: tooth thicknesses on the working pitch circles fill the pitch."""
    pair = _pair(*params)
    assume(pair is not None)
    d_wa, d_wb = pair.working_pitch_diameters
    s_a = pair.gear_a.transverse_thickness_at(d_wa)
    s_b = pair.gear_b.transverse_thickness_at(d_wb)
    assert s_a + s_b == pytest.approx(math.pi * d_wa / pair.gear_a.teeth, rel=1e-9)


@given(pairs)
def test_contact_ratio_equals_intersection_construction(params):
    pair = _pair(*params)
    assume(pair is not None)
    assert pair.path_of_contact == pytest.approx(path_of_contact_by_intersection(pair), rel=1e-9)


@given(pairs, st.sampled_from([1, -1]))
def test_line_of_action_is_tangent_to_both_base_circles(params, flank):
    pair = _pair(*params)
    assume(pair is not None)
    e_c, e_z = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    n = pair.line_of_action(e_c, e_z, flank)
    assert np.linalg.norm(n) == pytest.approx(1.0, rel=1e-12)
    transverse = n - n.dot(e_z) * e_z
    t = transverse / np.linalg.norm(transverse)
    # the line through the pitch point along t: distances to both axes are the base radii
    p = np.array([pair.working_pitch_diameters[0] / 2, 0.0, 0.0])
    c_b = np.array([pair.working_center_distance, 0.0, 0.0])
    dist = (lambda c: np.linalg.norm(np.cross(p - c, t)))
    assert dist(np.zeros(3)) == pytest.approx(pair.gear_a.base_diameter / 2, rel=1e-10)
    assert dist(c_b) == pytest.approx(pair.gear_b.base_diameter / 2, rel=1e-10)
    assert t.dot(e_c) > 0  # the tooth force pushes the gears apart
    # inclined out of the transverse plane by the base helix angle
    assert math.asin(abs(n.dot(e_z))) == pytest.approx(pair.base_helix_angle, abs=1e-12)


def test_axial_force_direction_follows_hand_and_flank():
    """Right-hand driver turning positive: its driving flank normal leans towards -z.

    Tooth trace of a right-hand gear advances in +theta with +z; the flank facing
    +theta has the normal (cos beta, -sin beta) in (theta, z), so the force on the
    driven gear has a negative axial component.
    """
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=20 * mm,
                  helix_angle=20 * deg)
    right = GearPair(Gear("A", 20, hand="right", **common), Gear("B", 40, hand="left", **common))
    left = GearPair(Gear("A", 20, hand="left", **common), Gear("B", 40, hand="right", **common))
    e_c, e_z = np.array([1.0, 0, 0]), np.array([0, 0, 1.0])
    assert right.line_of_action(e_c, e_z, 1)[2] < 0
    assert right.line_of_action(e_c, e_z, -1)[2] > 0
    assert left.line_of_action(e_c, e_z, 1)[2] > 0
    spur = GearPair(Gear("A", 20, 2 * mm, 20 * deg, 20 * mm), Gear("B", 40, 2 * mm, 20 * deg, 20 * mm))
    assert spur.line_of_action(e_c, e_z, 1)[2] == 0.0


def test_helical_relations():
    g = Gear("G", 30, 2 * mm, 20 * deg, 20 * mm, helix_angle=25 * deg)
    assert g.transverse_module == pytest.approx(2 * mm / math.cos(25 * deg))
    assert math.tan(g.transverse_pressure_angle) == pytest.approx(math.tan(20 * deg) / math.cos(25 * deg))
    # tan(beta_b) = tan(beta) cos(alpha_t)
    assert math.tan(g.base_helix_angle) == pytest.approx(math.tan(25 * deg) * math.cos(g.transverse_pressure_angle))
    assert g.transverse_base_pitch == pytest.approx(math.pi * g.transverse_module * math.cos(g.transverse_pressure_angle))
    assert g.nominal_tip_diameter == pytest.approx(g.reference_diameter + 4 * mm)


def test_overlap_ratio_uses_common_face_width():
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, helix_angle=15 * deg)
    pair = GearPair(Gear("A", 20, face_width=30 * mm, hand="right", **common),
                    Gear("B", 40, face_width=22 * mm, hand="left", **common))
    assert pair.overlap_ratio == pytest.approx(22 * mm * math.sin(15 * deg) / (math.pi * 2 * mm))


def test_tip_thickness_of_a_standard_gear_is_known():
    """Standard 20-deg gear, z = 20: s_a from the involute formula, by hand.

    m = 2 mm: d = 40, d_b = 37.5877, d_a = 44, alpha_a = acos(37.5877/44) = 31.3213 deg,
    inv 20 deg = 0.0149044, inv 31.3213 deg = 0.0618587,
    s_a = 44 (pi/40 + 0.0149044 - 0.0618587) = 1.3898 mm.
    """
    g = Gear("G", 20, 2 * mm, 20 * deg, 10 * mm)
    alpha_a = math.acos(g.base_diameter / (44 * mm))
    expected = 44 * mm * (math.pi / 40 + inv(20 * deg) - inv(alpha_a))
    assert g.tip_thickness == pytest.approx(expected, rel=1e-12)
    assert g.tip_thickness / mm == pytest.approx(1.3898, abs=1e-4)


def test_undercut_limit_of_standard_rack():
    """17 teeth is the classic undercut limit of a 20-deg rack without tip radius."""
    g = Gear("G", 17, 2 * mm, 20 * deg, 10 * mm, dedendum_coefficient=1.0, root_radius_coefficient=0.0)
    assert g.undercut_limit == pytest.approx(1 - 17 * math.sin(20 * deg) ** 2 / 2)
    assert abs(g.undercut_limit) < 0.01


def test_blank_mass_properties_of_an_annulus():
    g = Gear("G", 40, 2.5 * mm, 20 * deg, 20 * mm, bore_diameter=30 * mm)
    mass, polar, diametral = g.blank_mass_properties()
    r_o, r_i, b = 50 * mm, 15 * mm, 20 * mm
    assert mass == pytest.approx(7850 * math.pi * (r_o ** 2 - r_i ** 2) * b)
    assert polar == pytest.approx(mass * (r_o ** 2 + r_i ** 2) / 2)
    assert diametral == pytest.approx(mass * (3 * (r_o ** 2 + r_i ** 2) + b ** 2) / 12)
    assert g.blank_mass_properties(inner_diameter=200 * mm) == (0.0, 0.0, 0.0)


def test_mesh_frequency_and_ratio(khk_spur):
    assert khk_spur.ratio == 2.0
    assert khk_spur.mesh_frequency(-2 * math.pi * 50) == pytest.approx(12 * 50)


MISMATCHES = {  # change to gear B of a right-hand 15 deg helical pair -> expected message
    "same hand": (dict(hand="right"), "both gears are right-handed: an external helical pair "
                                      "needs opposite hands"),
    "normal module": (dict(normal_module=2.5 * mm), r"normal modules differ: 2 mm \(A\) and "
                                                    r"2\.5 mm \(B\)"),
    "pressure angle": (dict(pressure_angle=17.5 * deg), "normal pressure angles differ: 20 deg "
                                                        "and 17.5 deg"),
    "helix angle": (dict(helix_angle=10 * deg), "helix angles differ: 15 deg and 10 deg"),
    "spur and helical": (dict(helix_angle=0.0), "helix angles differ: 15 deg and 0 deg"),
}


@pytest.mark.parametrize("case", list(MISMATCHES))
def test_mismatched_gears_are_a_model_error_at_gear_b(case):
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=20 * mm,
                  helix_angle=15 * deg)
    a = Gear("A", 20, hand="right", **common)
    GearPair(a, Gear("B", 40, hand="left", **common))
    change, message = MISMATCHES[case]
    with pytest.raises(ModelError, match=message) as info:
        GearPair(a, Gear("B", 40, **{**common, "hand": "left", **change}))
    assert info.value.path == "meshes.A-B.gear_b"


def test_a_gear_cannot_mesh_with_itself_and_spur_hands_are_ignored():
    g = Gear("A", 20, 2 * mm, 20 * deg, 20 * mm)
    with pytest.raises(ModelError, match="cannot mesh with itself") as info:
        GearPair(g, g)
    assert info.value.path == "meshes.A-A.gear_b"
    GearPair(g, Gear("B", 40, 2 * mm, 20 * deg, 20 * mm, hand=g.hand))   # spur: no hand


@pytest.mark.parametrize("key, value, message", [
    ("hand", "left", "both gears are left-handed"),
    ("normal_module", 2.6 * mm, "normal modules differ"),
    ("pressure_angle", 21 * deg, "normal pressure angles differ"),
    ("helix_angle", 29 * deg, "helix angles differ"),
])
def test_mismatched_gears_in_a_model_file_name_the_mesh_field(key, value, message):
    import drivetrain_mbs as dm
    from drivetrain_mbs.gearbox import gearbox_from_dict
    from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
    doc = gearbox_to_dict(dm.examples.ev_two_stage())
    assert doc["gears"]["G1"]["hand"] == "left"
    doc["gears"]["G2"][key] = value
    with pytest.raises(ModelError, match=message) as info:
        gearbox_from_dict(doc)
    assert info.value.path == "meshes.G1-G2.gear_b"
