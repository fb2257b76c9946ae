"""Gearbox assembly: topology checks, derived speeds, torques and mesh loads."""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import (Bearing, ConstantStiffness, Disk, Gear, GearPair, Gearbox, ModelError,
                            OperatingPoint, Shaft, ShaftSegment)
from drivetrain_mbs.units import deg, mm, rpm

K = ConstantStiffness(radial=2e8, axial=3e7)


def single_stage(**changes):
    """A spur single-stage gearbox; keyword overrides replace its parts."""
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=20 * mm)
    g1 = changes.pop("g1", Gear("G1", 20, shaft="in", position=50 * mm, **common))
    g2 = changes.pop("g2", Gear("G2", 40, shaft="out", position=50 * mm, bore_diameter=30 * mm,
                                **common))
    a = GearPair(g1, g2).working_center_distance
    parts = dict(
        shafts=[Shaft("in", [ShaftSegment(100 * mm, 25 * mm)]),
                Shaft("out", [ShaftSegment(100 * mm, 30 * mm)], origin=(a, 0.0, 0.0))],
        gears=[g1, g2], meshes=[GearPair(g1, g2)],
        bearings=[Bearing("B1", "in", 10 * mm, K), Bearing("B2", "in", 90 * mm, K),
                  Bearing("B3", "out", 10 * mm, K), Bearing("B4", "out", 90 * mm, K)],
        input_shaft="in", output_shaft="out")
    parts.update(changes)
    return Gearbox(**parts)


def test_single_stage_is_valid_and_derives_speeds_and_torques():
    box = single_stage()
    state = box.operating_state(OperatingPoint(1000 * rpm, 100.0))
    assert state.shaft_speed["out"] / rpm == pytest.approx(-500.0)
    assert state.shaft_torque["out"] == pytest.approx(-200.0)
    assert state.output_speed * state.output_torque == pytest.approx(1000 * rpm * 100.0)
    mesh = state.meshes["G1-G2"]
    assert mesh.driving_gear == "G1"
    assert mesh.tangential_force == pytest.approx(100.0 / 0.020)
    assert mesh.normal_force == pytest.approx(100.0 / (box.gears["G1"].base_diameter / 2))
    assert mesh.mesh_frequency == pytest.approx(20 * 1000 / 60)
    assert box.ratio == pytest.approx(-2.0)


@pytest.mark.parametrize("torque", [320.0, -150.0])
def test_mesh_force_balances_the_shaft_torques(torque):
    """The normal force along the line of action, at the pitch point, gives torque_a on gear A
    and the shaft torque on gear B (both about their own axes), for drive and coast."""
    box = dm.examples.ev_two_stage()
    state = box.operating_state(OperatingPoint(2742 * rpm, torque))
    for name, ms in state.meshes.items():
        pair = box.meshes[name]
        force_on_b = ms.normal_force * ms.line_of_action
        for gear, force, expected in ((pair.gear_a, -force_on_b, ms.torque_a),
                                      (pair.gear_b, force_on_b, None)):
            shaft = box.shafts[gear.shaft]
            axis = np.array(shaft.axis)
            arm = ms.pitch_point - np.array(shaft.point(gear.position))
            moment = np.cross(arm, force).dot(axis)
            if expected is None:  # the driven gear B receives the torque its shaft carries
                expected = (state.shaft_torque[gear.shaft] if ms.driving_gear == pair.gear_a.name
                            else -state.shaft_torque[gear.shaft])
            assert moment == pytest.approx(expected, rel=1e-9)


def test_power_is_conserved_along_the_path():
    box = dm.examples.vehicle_3axis()
    state = box.operating_state()
    power = box.operating.power
    for shaft in box.torque_path:
        assert state.shaft_speed[shaft] * state.shaft_torque[shaft] == pytest.approx(power)


def test_single_shaft_rotor_is_a_valid_gearbox():
    rotor = Gearbox(shafts=[Shaft("rotor", [ShaftSegment(0.5, 0.05)])], gears=[], meshes=[],
                    bearings=[Bearing("L", "rotor", 0.05, K), Bearing("R", "rotor", 0.45, K)],
                    disks=[Disk("D", "rotor", 0.25, 10.0, 0.05, 0.03)])
    assert rotor.input_shaft == rotor.output_shaft == "rotor"
    state = rotor.operating_state(OperatingPoint(3000 * rpm, 0.0))
    assert state.output_speed == pytest.approx(3000 * rpm)
    assert rotor.ratio == 1.0


def _expect(path, match, **changes):
    with pytest.raises(ModelError, match=match) as info:
        single_stage(**changes)
    assert info.value.path == path, str(info.value)


def test_center_distance_mismatch_is_reported():
    box = single_stage()
    moved = Shaft("out", [ShaftSegment(100 * mm, 30 * mm)], origin=(60.1 * mm, 0.0, 0.0))
    _expect("meshes.G1-G2", "apart", shafts=[box.shafts["in"], moved])


def test_non_parallel_shafts_are_rejected():
    box = single_stage()
    tilted = dataclasses.replace(box.shafts["out"], axis=(0.0, 0.01, 1.0))
    _expect("meshes.G1-G2", "not parallel", shafts=[box.shafts["in"], tilted])


def test_gear_off_the_shaft():
    box = single_stage()
    g1 = dataclasses.replace(box.gears["G1"], position=95 * mm)
    _expect("gears.G1.position", "outside shaft", g1=g1)


def test_unknown_shaft_reference():
    box = single_stage()
    bearings = list(box.bearings.values())
    bearings[2] = dataclasses.replace(bearings[2], shaft="nowhere")
    _expect("bearings.B3.shaft", "unknown shaft", bearings=bearings)


def test_unsupported_and_floating_shafts():
    box = single_stage()
    only_in = [b for b in box.bearings.values() if b.shaft == "in"]
    _expect("shafts.out", "no bearing", bearings=only_in)
    radial_only = ConstantStiffness(radial=2e8)
    floating = [dataclasses.replace(b, stiffness=radial_only) if b.shaft == "out" else b
                for b in box.bearings.values()]
    _expect("shafts.out", "axial", bearings=floating)
    one = [b for b in box.bearings.values() if b.name != "B4"]
    _expect("shafts.out", "tilt", bearings=one)
    stiff_tilt = dataclasses.replace(box.bearings["B3"], stiffness=ConstantStiffness(2e8, 3e7, 1e5))
    single_stage(bearings=[b if b.name != "B3" else stiff_tilt for b in one])  # accepted


def test_overlapping_components_and_bad_fits():
    box = single_stage()
    bearings = list(box.bearings.values())
    cat = dm.BearingCatalog(25 * mm, 52 * mm, 15 * mm, 14e3, 7.8e3)
    clash = dataclasses.replace(bearings[1], position=45 * mm, catalog=cat)
    _expect("gears.G1.position", "overlaps", bearings=[bearings[0], clash] + bearings[2:])
    wrong_bore = dataclasses.replace(bearings[0], catalog=dataclasses.replace(cat, bore=30 * mm,
                                                                              outer_diameter=62 * mm))
    _expect("bearings.B1.catalog.bore", "does not fit", bearings=[wrong_bore] + bearings[1:])
    g2 = dataclasses.replace(box.gears["G2"], bore_diameter=35 * mm)
    _expect("gears.G2.bore_diameter", "does not fit", g2=g2)


def test_integral_gear_must_stand_above_its_shaft():
    box = single_stage()
    fat = Shaft("in", [ShaftSegment(100 * mm, 38 * mm)])
    _expect("gears.G1.position", "root diameter", shafts=[fat, box.shafts["out"]])


def test_faces_must_overlap_axially():
    box = single_stage()
    g2 = dataclasses.replace(box.gears["G2"], position=65 * mm)
    _expect("meshes.G1-G2", "overlap", g2=g2)


def test_loop_and_disconnected_shafts():
    box = single_stage()
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=10 * mm)
    g3 = Gear("G3", 20, shaft="in", position=20 * mm, **common)
    g4 = Gear("G4", 40, shaft="out", position=20 * mm, bore_diameter=30 * mm, **common)
    gears = list(box.gears.values()) + [g3, g4]
    meshes = list(box.meshes.values()) + [GearPair(g3, g4)]
    bearings = list(box.bearings.values())[::3]  # keep B1 and B4, away from the new gears
    bearings = [dataclasses.replace(b, position=95 * mm) for b in bearings] + [
        Bearing("B5", "in", 5 * mm, K), Bearing("B6", "out", 5 * mm, K)]
    _expect("meshes.G3-G4", "loop", gears=gears, meshes=meshes, bearings=bearings)
    lone = Shaft("spare", [ShaftSegment(0.1, 0.02)], origin=(0.0, 0.5, 0.0))
    _expect("shafts.spare", "not connected",
            shafts=list(box.shafts.values()) + [lone],
            bearings=list(box.bearings.values()) + [Bearing("B9", "spare", 0.01, K),
                                                   Bearing("B10", "spare", 0.09, K)])


def test_names_are_unique_across_components():
    box = single_stage()
    bearings = list(box.bearings.values())
    bearings[0] = dataclasses.replace(bearings[0], name="G1")
    _expect("bearings.G1", "already used", bearings=bearings)


def test_mesh_gears_must_be_the_box_gears():
    box = single_stage()
    other = dataclasses.replace(box.gears["G1"], profile_shift=0.1)
    with pytest.raises(ModelError) as info:
        Gearbox(shafts=list(box.shafts.values()), gears=list(box.gears.values()),
                meshes=[GearPair(other, box.gears["G2"])], bearings=list(box.bearings.values()),
                input_shaft="in", output_shaft="out")
    assert info.value.path in ("meshes.G1-G2.gear_a", "meshes.G1-G2")


def test_ends_and_housing_are_checked():
    _expect("input_shaft", "unknown shaft", input_shaft="motor")
    _expect("housing", "must be one of", housing="elastic")
    _expect("housing", "needs a housing_model", housing="flexible")
    with pytest.raises(ModelError, match="must be given"):
        single_stage(output_shaft=None)


def test_output_shaft_must_differ_from_the_input_shaft_when_there_are_several():
    _expect("output_shaft", "is the input shaft 'in' as well", output_shaft="in")
    _expect("output_shaft", "is the input shaft 'out' as well", input_shaft="out")
    doc = dm.gearbox.model_file.gearbox_to_dict(dm.examples.ev_two_stage())
    doc["output_shaft"] = doc["input_shaft"]
    with pytest.raises(ModelError, match="output_shaft: is the input shaft 'input' as well"):
        dm.gearbox.gearbox_from_dict(doc)
    rotor = Gearbox([single_stage().shafts["in"]], [], [], [Bearing("B1", "in", 10 * mm, K),
                                                            Bearing("B2", "in", 90 * mm, K)],
                    input_shaft="in", output_shaft="in")      # one shaft: the same, and valid
    assert rotor.torque_path == ("in",) and rotor.ratio == 1.0


def test_components_and_mappings():
    box = single_stage()
    assert [c.name for c in box.components_on("in")] == ["B1", "G1", "B2"]
    assert list(box.meshes) == ["G1-G2"] and box.meshes["G1-G2"].gear_b.name == "G2"
    with pytest.raises(KeyError, match="known: G1, G2"):
        box.gears["G9"]
    with pytest.raises(ModelError, match="operating point"):
        box.operating_state()


def test_layout_plot_draws_every_component():
    box = dm.examples.ev_two_stage()
    fig = box.plot()
    end, side = fig.axes
    assert len(end.patches) == 2 * len(box.gears)
    segments = sum(len(s.segments) for s in box.shafts.values())
    assert len(side.patches) == segments + len(box.gears) + len(box.bearings) + len(box.disks)
    labels = {t.get_text() for t in side.texts}
    assert set(box.bearings) <= labels and set(box.shafts) <= labels
