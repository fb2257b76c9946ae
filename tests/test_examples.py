"""The bundled example gearboxes against their reference documents.

References
----------
Damping article: S. Ebrahimi, "A Comparative Study of the Effect of Damping in
the Dynamic Analysis of Drivetrains for NVH Performance Evaluation", Table 1
(gear data and contact ratios), Table 2 (tip-relief start diameters), Table 3
(bearings), Table 4 (speeds of the eigenfrequencies at the G1-G2 mesh order).
Housing-coupling paper: vehicle gearbox in 4th gear, 2,000 rpm, 888 N m, nine
bearings, engine excitation 200 Hz, mesh frequencies 1,100 and 1,130 Hz (Sec. 7).
"""

import math

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.gear_pair import tip_diameters_for_contact_ratio
from drivetrain_mbs.examples import ev_axle as ev_module
from drivetrain_mbs.units import mm, rpm


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


@pytest.mark.parametrize("mesh", ["G1-G2", "G3-G4"])
def test_ev_reproduces_table_1(ev, mesh):
    pair = ev.meshes[mesh]
    table = ev_module.TABLE_1
    # center distance from the profile shifts alone, within 0.02 mm of Table 1
    assert abs(pair.center_distance_from_shifts - table["center_distance"][mesh]) < 0.02 * mm
    assert pair.overlap_ratio == pytest.approx(table["overlap_ratio"][mesh], abs=0.002)
    assert pair.transverse_contact_ratio == pytest.approx(
        table["transverse_contact_ratio"][mesh], rel=0.005)
    assert pair.total_contact_ratio == pytest.approx(table["total_contact_ratio"][mesh], abs=0.003)


@pytest.mark.parametrize("mesh", ["G1-G2", "G3-G4"])
def test_ev_tip_diameters_follow_the_documented_rule(ev, mesh):
    """The stored tips are the rule's solution for Table 1's eps_alpha (rounded to 1 um)."""
    pair = ev.meshes[mesh]
    target = ev_module.TABLE_1["transverse_contact_ratio"][mesh]
    tips = tip_diameters_for_contact_ratio(pair.gear_a, pair.gear_b, target, pair.center_distance)
    assert pair.gear_a.tip_diameter == pytest.approx(tips[0], abs=0.5e-6)
    assert pair.gear_b.tip_diameter == pytest.approx(tips[1], abs=0.5e-6)
    # and both tips exceed the tip-relief start diameters of Table 2
    for gear in (pair.gear_a, pair.gear_b):
        assert gear.outside_diameter > ev_module.TIP_RELIEF_START[gear.name]
        assert gear.tip_thickness >= 0.2 * gear.normal_module - 1e-6  # 1 um tip rounding
    assert min(pair.tip_clearances) > 0.1 * pair.gear_a.normal_module


def test_ev_nominal_tips_do_not_match_table_1(ev):
    """Why the tips are derived: the rack tips give other contact ratios (module docstring)."""
    import dataclasses
    pair = ev.meshes["G1-G2"]
    nominal = dm.GearPair(dataclasses.replace(pair.gear_a, tip_diameter=None),
                          dataclasses.replace(pair.gear_b, tip_diameter=None), pair.center_distance)
    assert nominal.transverse_contact_ratio == pytest.approx(1.916, abs=1e-3)


def test_ev_gear_data(ev):
    g = ev.gears
    assert [g[n].teeth for n in ("G1", "G2", "G3", "G4")] == [23, 53, 23, 89]
    assert [g[n].face_width / mm for n in ("G1", "G2", "G3", "G4")] == pytest.approx([25, 23, 40, 38])
    assert (g["G1"].normal_module, g["G3"].normal_module) == pytest.approx((2.5 * mm, 2.6 * mm))
    assert math.degrees(g["G2"].helix_angle) == pytest.approx(30) and math.degrees(g["G4"].helix_angle) == pytest.approx(15)
    assert (g["G1"].dedendum_coefficient, g["G1"].root_radius_coefficient, g["G1"].addendum_coefficient) == (1.80, 0.19, 1.35)
    assert (g["G3"].dedendum_coefficient, g["G3"].root_radius_coefficient, g["G3"].addendum_coefficient) == (1.60, 0.29, 1.60)


def test_ev_excitation_orders_of_table_1(ev):
    """Table 1: GMF orders 23 (G1-G2) and 9.98 (G3-G4) of the input speed."""
    state = ev.operating_state()
    n_in = ev.operating.input_speed / (2 * math.pi)
    assert state.meshes["G1-G2"].mesh_frequency / n_in == pytest.approx(23)
    assert state.meshes["G3-G4"].mesh_frequency / n_in == pytest.approx(9.98, abs=0.005)


def test_ev_table_4_speeds_are_the_g1_g2_order(ev):
    """Table 4's speed column is f / 23 of the input: eigenfrequency 400.9 Hz <-> 1,045.82 rpm."""
    pair = ev.meshes["G1-G2"]
    speed = 400.9 * 2 * math.pi / pair.gear_a.teeth
    assert speed / rpm == pytest.approx(1045.82, abs=0.05)
    assert pair.mesh_frequency(speed) == pytest.approx(400.9)


def test_ev_bearings_of_table_3(ev):
    b = ev.bearings
    assert list(b) == [f"B{i}" for i in range(1, 9)]
    assert [b[n].shaft for n in b] == ["input"] * 4 + ["intermediate"] * 2 + ["output"] * 2
    c = b["B2"].catalog
    assert (c.bore, c.outer_diameter, c.width) == (0.05, 0.11, 0.027)
    assert (c.dynamic_load_rating, c.static_load_rating) == (65e3, 38e3)
    assert (c.radial_clearance, c.axial_clearance) == pytest.approx((14.5e-6, 234.6e-6))
    assert b["B7"].catalog.static_load_rating == 132e3 and b["B8"].catalog.radial_clearance == 0.0
    assert b["B5"].catalog.axial_clearance == pytest.approx(123.3e-6)


def test_ev_operating_point(ev):
    assert ev.operating.input_speed / rpm == pytest.approx(2742)
    assert ev.operating.input_torque == 320.0
    assert ev.torque_path == ("input", "intermediate", "output")
    assert ev.ratio == pytest.approx(53 / 23 * 89 / 23)


def test_vehicle_3axis_matches_the_paper():
    box = dm.examples.vehicle_3axis()
    state = box.operating_state()
    assert len(box.bearings) == 9 and len(box.shafts) == 3
    assert box.operating.input_speed / rpm == pytest.approx(2000)
    assert box.operating.input_torque == 888.0
    freqs = [m.mesh_frequency for m in state.meshes.values()]
    assert freqs[0] == pytest.approx(1100, abs=15) and freqs[1] == pytest.approx(1130, abs=15)
    assert box.operating.excitation.frequencies(box.operating.input_speed) == pytest.approx((200.0,))
    # input and output shafts are coaxial: a countershaft (three-axis) layout
    assert box.shafts["input"].axis == box.shafts["output"].axis
    assert box.shafts["output"].origin[:2] == box.shafts["input"].origin[:2]


@pytest.mark.parametrize("name", list(dm.examples.BUILDERS))
def test_bundled_model_files_equal_the_python_examples(name):
    path = dm.examples.model_file(name)
    assert path.is_file()
    assert dm.Gearbox.load(path) == dm.examples.BUILDERS[name]()


def test_unknown_example_is_a_model_error():
    with pytest.raises(dm.ModelError, match="unknown example"):
        dm.examples.model_file("nope")
