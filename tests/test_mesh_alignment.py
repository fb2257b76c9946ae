"""Mesh misalignment from the static deflection and its coupling with the contact (issue 22).

Analytic reference: a spur pinion on a shaft on two radial springs (no tilting stiffness:
simply supported), the gear at a from one bearing and b' = L - a from the other, the mating
gear at mid-span of its own shaft. By the unit-load method (Castigliano; Roark's Formulas
for Stress and Strain, 8th ed., Table 8.1 case 1e for the point load, case 3e for the
couple, and the support springs added as R_i^2 / k terms):

- slope at the load point of a force F: F a b' (b' - a) / (3 E I L), plus the rigid tilt
  of the unequal spring deflections (R_2 - R_1) / (k L) = F (a - b') / (k L^2), of the
  opposite sign (the bearing nearer the gear carries more and gives more);
- slope at the point of a couple M: M (a^2 - a b' + b'^2) / (3 E I L) + 2 M / (k L^2)
  + M / (kappa G A L), the last the shear term of the Timoshenko beam (the unit couple's
  shear force 1 / L over the span).

Under a point force a Timoshenko beam has the same section rotations as Euler-Bernoulli
in a statically determinate span (the shear strain integrates to M(L) - M(0) = 0 over
it), so the force formula holds for the model's shaft elements as it stands. The in-plane misalignment of a spur pair is b times
the relative slope in the plane of the force. Where the bending term dominates (here 2.1
times the support term) the face end nearer the closer bearing carries more load: the
longer span bends away more.

With the whole face in contact and independent slices the line load is linear,
w(z) = F / b + k_m f z / b^2, so its centre is z_c = k_m f b / (12 F) (times 1 - 1/S^2 for
S slices: the midpoint sum of z^2) and the moment F z_c tilts the gears back: the coupled
fixed point is f = f_0 / (1 + b^2 k_m C_M (1 - 1/S^2) / 12), C_M the relative tilt
compliance of both gears for opposite couples (an independent closed-form solve of the
same coupling).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import Bearing, ConstantStiffness, Gear, GearPair, Gearbox, Shaft, ShaftSegment
from drivetrain_mbs.components.gearing.mesh_contact import build_grid
from drivetrain_mbs.errors import ModelError, SolverError
from drivetrain_mbs.units import deg, mm

K_RADIAL = 2e8
SPAN, FACE = 80 * mm, 20 * mm


def offset_pinion(position=45 * mm, manufacturing=None):
    """Spur stage: pinion at ``position`` on a 25 mm shaft (bearings at 10 and 90 mm), the
    gear at mid-span of a 30 mm shaft whose origin is shifted to align the faces."""
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=FACE)
    g1 = Gear("G1", 20, shaft="in", position=position, **common)
    g2 = Gear("G2", 40, shaft="out", position=50 * mm, bore_diameter=30 * mm, **common)
    pair = GearPair(g1, g2, manufacturing_misalignment=manufacturing)
    a = pair.working_center_distance
    k = ConstantStiffness(radial=K_RADIAL, axial=3e7)
    return Gearbox(
        shafts=[Shaft("in", [ShaftSegment(100 * mm, 25 * mm)]),
                Shaft("out", [ShaftSegment(100 * mm, 30 * mm)],
                      origin=(a, 0.0, position - 50 * mm))],
        gears=[g1, g2], meshes=[pair],
        bearings=[Bearing("B1", "in", 10 * mm, k), Bearing("B2", "in", 90 * mm, k),
                  Bearing("B3", "out", 10 * mm, k), Bearing("B4", "out", 90 * mm, k)],
        input_shaft="in", output_shaft="out", operating=dm.OperatingPoint(0.0, 100.0))


def _ei(box, shaft):
    seg = box.shafts[shaft].segments[0]
    return box.shafts[shaft].material.youngs_modulus * seg.second_moment


def _kga(box, shaft):
    seg, material = box.shafts[shaft].segments[0], box.shafts[shaft].material
    return seg.shear_coefficient(material.poissons_ratio) * material.shear_modulus * seg.area


def _force_slope(force, a, b, ei):
    return force * a * b * (b - a) / (3 * ei * SPAN) + force * (a - b) / (K_RADIAL * SPAN ** 2)


def _couple_compliance(a, b, ei, kga):
    return (a * a - a * b + b * b) / (3 * ei * SPAN) + 2 / (K_RADIAL * SPAN ** 2) + 1 / (kga * SPAN)


@pytest.fixture(scope="module")
def offset():
    box = offset_pinion()
    return box, dm.mesh_alignment(box, options=dm.BuildOptions(max_element_length=5 * mm))


def test_first_deflection_matches_the_beam_slope(offset):
    """f_sh of the first static solution (force at the face middle) = b x the slope of
    Roark's simply supported beam with spring supports, within 0.2 %."""
    box, result = offset
    force = result.static.meshes["G1-G2"].force
    a, b = 45 * mm - 10 * mm, 90 * mm - 45 * mm
    expected = FACE * _force_slope(force, a, b, _ei(box, "in"))
    assert abs(result.history[0, 0]) == pytest.approx(expected, rel=2e-3)


def test_sign_loads_the_face_end_nearer_the_closer_bearing(offset):
    """The pinion sits nearer B1 (at 10 mm, shaft axis +z): the end towards B1 carries
    more load, so the load centre is at z < 0 along gear A's axis, and a positive f_sh
    means more load at the grid's +b/2 end, which is +z for flank +1 and -z for -1."""
    box, result = offset
    mesh = result.meshes["G1-G2"]
    flank = box.operating_state().meshes["G1-G2"].flank
    assert mesh.load_centre < -0.002 * FACE
    assert np.sign(mesh.deflection.in_plane) == -flank
    assert mesh.line_load[np.argmin(mesh.axial)] > mesh.line_load[np.argmax(mesh.axial)]
    assert mesh.load_centre == pytest.approx(
        float(mesh.line_load @ mesh.axial / mesh.line_load.sum()), rel=1e-12)


def test_converged_misalignment_matches_the_closed_form_coupling(offset):
    """f = f_0 / (1 + b^2 k_m C_M (1 - 1/S^2) / 12) with every cell of the contact zone
    carrying (checked) and the contact's own mean stiffness k_m, within 0.1 %."""
    box, result = offset
    mesh = result.meshes["G1-G2"]
    curve = dm.transmission_error(box.meshes["G1-G2"], 100.0, points=60,
                                  misalignment=mesh.misalignment)
    grid = build_grid(box.meshes["G1-G2"], curve.axial.size, 60)
    assert np.array_equal(curve.loads > 0.0, grid.active)  # the whole contact zone carries
    c_m = (_couple_compliance(35 * mm, 45 * mm, _ei(box, "in"), _kga(box, "in"))
           + _couple_compliance(40 * mm, 40 * mm, _ei(box, "out"), _kga(box, "out")))
    slices = 1 - 1 / curve.axial.size ** 2
    expected = result.history[0, 0] / (1 + FACE ** 2 * mesh.stiffness * c_m * slices / 12)
    assert mesh.deflection.in_plane == pytest.approx(expected, rel=1e-3)
    assert abs(mesh.deflection.in_plane) < abs(result.history[0, 0])  # the coupling relieves


def test_iteration_converges_with_decreasing_changes(offset):
    _, result = offset
    assert result.change < result.tolerance
    assert result.iterations == result.history.shape[0] - 1
    assert np.all(np.diff(result.changes) < 0.0)
    assert result.changes[-1] == result.change


def test_ev_alignment_reports_iterations_and_meets_the_tolerance():
    box = dm.examples.ev_two_stage()
    result = dm.mesh_alignment(box, tolerance=1e-9)
    assert 1 <= result.iterations <= 10
    assert result.change < 1e-9
    assert np.all(np.diff(result.changes) < 0.0)
    old = dm.static(box)
    for name, pair in box.meshes.items():
        # the unsigned transverse value of MeshLoad.misalignment is |f_sh| / cos(beta_b)
        first = result.history[0, list(box.meshes).index(name)]
        assert abs(first) == pytest.approx(old.meshes[name].misalignment
                                           * math.cos(pair.base_helix_angle), rel=1e-9)
    arrays = result.to_arrays()
    assert arrays.data["iterations"][1] == result.iterations
    assert "load_centre" in result.table()


def test_too_few_iterations_raise_solver_error():
    with pytest.raises(SolverError) as info:
        dm.mesh_alignment(offset_pinion(), tolerance=1e-12, max_iterations=1)
    assert info.value.cause == "alignment_iteration"


def test_manufacturing_misalignment_adds_to_the_deflection():
    """f_ma of the pair adds to f_sh in what the contact sees. An f_ma opposite to the
    f_sh of the force at the face middle (the first static solution) makes the centred load
    the fixed point: the iteration ends with the load centre at the middle (to 1 % of the
    uncompensated centre)."""
    base = dm.mesh_alignment(offset_pinion())
    f0 = base.history[0, 0]
    fix = dm.Misalignment(in_plane=-f0)
    result = dm.mesh_alignment(offset_pinion(manufacturing=fix))
    mesh = result.meshes["G1-G2"]
    assert mesh.misalignment.in_plane == pytest.approx(mesh.deflection.in_plane - f0, rel=1e-12)
    assert abs(mesh.load_centre) < 0.01 * abs(base.meshes["G1-G2"].load_centre)


@pytest.mark.parametrize("kwargs, key", [
    ({"tolerance": -1e-9}, "tolerance"), ({"max_iterations": 0}, "max_iterations"),
    ({"housing": "soft"}, "housing"), ({"points": 3}, "points"), ({"options": "x"}, "options")])
def test_bad_options_raise_model_error(kwargs, key):
    with pytest.raises(ModelError) as info:
        dm.mesh_alignment(offset_pinion(), **kwargs)
    assert info.value.path == key


def test_bad_build_choice_and_manufacturing_type():
    with pytest.raises(ModelError) as info:
        dm.BuildOptions(mesh_misalignment="deflected")
    assert info.value.path == "options.mesh_misalignment"
    with pytest.raises(ModelError) as info:
        offset_pinion(manufacturing=5e-6)
    assert info.value.path == "meshes.G1-G2.manufacturing_misalignment"


def test_static_build_places_the_mesh_at_the_load_centre():
    """BuildOptions(mesh_misalignment="static"): the mesh law comes from the misaligned
    contact and the mesh force acts at the load centre (moment F z_c on the gears)."""
    box = dm.examples.ev_two_stage()
    alignment = dm.mesh_alignment(box)
    model = dm.exudyn_model.build(box, options=dm.BuildOptions(mesh_misalignment="static"))
    plain = dm.exudyn_model.build(box)
    for name, entry in model.registry.meshes.items():
        placement = alignment.meshes[name]
        assert entry.misalignment == placement.misalignment
        offset = model.frame.to_housing(entry.contact - plain.registry.meshes[name].contact)
        axis = np.array(box.shafts[box.meshes[name].gear_a.shaft].axis)
        assert offset == pytest.approx(placement.load_centre * axis, abs=1e-12)
        expected = dm.transmission_error(box.meshes[name], abs(model.state.meshes[name].torque_a),
                                         points=180, misalignment=placement.misalignment)
        assert entry.transmission_error.value == pytest.approx(expected.value, rel=1e-12)


def test_manufacturing_misalignment_round_trips_through_a_model_file(tmp_path):
    box = offset_pinion(manufacturing=dm.Misalignment(in_plane=-4e-6, across_plane=2e-6))
    box.save(tmp_path / "box.toml")
    text = (tmp_path / "box.toml").read_text()
    assert "manufacturing_misalignment" in text
    back = dm.Gearbox.load(tmp_path / "box.toml")
    assert back.meshes["G1-G2"].manufacturing_misalignment == dm.Misalignment(-4e-6, 2e-6)
    bad = text.replace("in_plane = -4e-06", "in_plane = -4.0")
    assert bad != text
    (tmp_path / "bad.toml").write_text(bad)
    with pytest.raises(ModelError) as info:
        dm.Gearbox.load(tmp_path / "bad.toml")
    assert info.value.path == "meshes.G1-G2.manufacturing_misalignment.in_plane"


def test_housing_deflection_enters_through_the_bores():
    """The series coupling (the housing's exact static stiffness at the bores) and the
    flexible housing (Craig-Bampton: static constraint modes, exact in statics) give the
    same alignment; the housing's compliance adds to f_sh (EV, 320 N m: G3-G4 from 3.9 to
    8.8 um)."""
    box = dm.examples.ev_two_stage()
    rigid = dm.mesh_alignment(box, housing="rigid")
    series = dm.mesh_alignment(box, housing="series")
    flexible = dm.mesh_alignment(box, housing="flexible")
    for name in box.meshes:
        s, f = series.meshes[name], flexible.meshes[name]
        assert f.deflection.in_plane == pytest.approx(s.deflection.in_plane, rel=1e-6)
        assert f.load_centre == pytest.approx(s.load_centre, rel=1e-6)
    assert (series.meshes["G3-G4"].deflection.in_plane
            > 2 * rigid.meshes["G3-G4"].deflection.in_plane)


def test_forced_response_takes_the_misaligned_excitation():
    """forced_response(options=BuildOptions(mesh_misalignment="static")): each mesh source
    is the harmonic of the STE under the alignment's misalignment, not the aligned one."""
    box = dm.examples.ev_two_stage()
    alignment = dm.mesh_alignment(box)
    options = dm.BuildOptions(mesh_misalignment="static")
    response = dm.forced_response(box, speeds=[3000 * dm.units.rpm], options=options)
    state = box.operating_state()
    for source in response.sources:
        pair = box.meshes[source.mesh]
        torque = abs(state.meshes[source.mesh].torque_a)
        misaligned = dm.transmission_error(pair, torque, points=180,
                                           misalignment=alignment.meshes[source.mesh].misalignment)
        aligned = dm.transmission_error(pair, torque, points=180)
        h = int(source.name.rsplit("x", 1)[1])
        assert source.excitation == pytest.approx(misaligned.harmonics(h)[h], rel=1e-9)
        assert abs(source.excitation - aligned.harmonics(h)[h]) > 1e-4 * abs(source.excitation)


def test_alignment_converges_in_the_contact_samples():
    """The default 60 samples per mesh period against 240 (EV, helical): measured 4e-5 of
    the load centre and 2e-6 of f_sh; tolerances 1e-3 and 1e-4."""
    box = dm.examples.ev_two_stage()
    coarse = dm.mesh_alignment(box)
    fine = dm.mesh_alignment(box, points=240)
    for name in box.meshes:
        c, f = coarse.meshes[name], fine.meshes[name]
        assert c.load_centre == pytest.approx(f.load_centre, rel=1e-3)
        assert c.deflection.in_plane == pytest.approx(f.deflection.in_plane, rel=1e-4)


def test_static_with_the_static_build_reproduces_the_converged_deflection():
    """dm.static with mesh_misalignment="static" builds the meshes at the converged load
    centres, so its signed f_sh is the alignment's converged value (to the tolerance)."""
    box = dm.examples.ev_two_stage()
    alignment = dm.mesh_alignment(box)
    result = dm.static(box, options=dm.BuildOptions(mesh_misalignment="static"))
    for name, mesh in result.meshes.items():
        expected = alignment.meshes[name].deflection
        assert mesh.alignment.in_plane == pytest.approx(expected.in_plane, abs=2e-9)
        assert mesh.alignment.across_plane == pytest.approx(expected.across_plane, abs=2e-9)
