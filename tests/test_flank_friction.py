"""Coulomb flank friction: forces across the line of action, torques, loss factor, excitation.

References
----------
Sliding at a contact point of an external spur/helical pair, v_s = |omega_A + omega_B'|
|s - s_C| (reversing at the pitch point C) and the friction force mu N perpendicular
to the line of action in the transverse plane: Niemann & Winter, Maschinenelemente II
(2nd ed. 1989) sec. 21.8. Tooth loss factor for an equal load share of the pairs in
contact (Ohlendorf 1958): H_V = pi (u + 1) / (z_1 u cos(beta_b)) (1 - eps_alpha +
eps_1^2 + eps_2^2), ISO/TR 14179-2:2001 eq. (5). Frequency vs time domain: the same
linear model excited by the friction harmonics (`friction_sources`) and by the
time-domain load F(t) r(phi) (`exudyn_model.mesh_friction`).
"""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.flank_friction import (FRICTION_QUANTITIES,
                                                              ohlendorf_loss_factor)
from drivetrain_mbs.components.gearing.mesh_contact import contact_cells, contact_path
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.checks import mesh_frame
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.studies.paths import apply_overrides
from drivetrain_mbs.exudyn_model.kinematics import mesh_coefficients
from drivetrain_mbs.exudyn_model.mesh_friction import friction_function
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
from drivetrain_mbs.units import deg, mm, rpm
from test_gearbox import single_stage

SPUR = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
MU = 0.05


def spur_pair(**pair):
    return dm.GearPair(dm.Gear("A", 20, **SPUR), dm.Gear("B", 40, **SPUR), **pair)


@pytest.fixture(scope="module")
def spur():
    pair = spur_pair(friction=dm.MeshFriction(MU))
    ste = dm.transmission_error(pair, 100.0, points=360)
    return pair, ste, dm.flank_friction(pair, 100.0, contact=ste)


def _roll_and_pitch(pair, ste):
    roll = contact_cells(pair, len(ste.axial), len(ste.angle))["roll_a"]
    return roll, pair.gear_a.base_diameter / 2 * math.tan(pair.working_pressure_angle)


def test_off_line_of_action_force_is_mu_times_the_normal_force_changing_sign_at_the_pitch_point(spur):
    """Acceptance (issue 22): mu = 0.05 on a spur pair. Single-tooth zone: exactly
    +-mu F_bn, negative before the pitch point and positive after it (gear A driving);
    double-tooth zone: the signed sum mu (N_leaving - N_entering) of the two pairs."""
    pair, ste, fr = spur
    roll, pitch = _roll_and_pitch(pair, ste)
    pair_loads = ste.loads.sum(axis=2)                           # (P, K) per tooth pair
    loaded = pair_loads > 1e-9 * ste.force
    single = loaded.sum(axis=1) == 1
    assert 0 < single.sum() < len(single)                         # both zones sampled
    side = np.sign(roll[:, :, 0] - pitch)                         # spur: same roll on all slices
    position = np.where(loaded, roll[:, :, 0], np.nan)
    before = single & (np.nanmax(position, axis=1) < pitch)
    after = single & (np.nanmin(position, axis=1) > pitch)
    assert before.any() and after.any() and np.all(before | after | ~single)
    scale = MU * ste.force
    assert fr.force[before] == pytest.approx(-scale, rel=1e-12)
    assert fr.force[after] == pytest.approx(scale, rel=1e-12)
    double = ~single
    signed = MU * np.sum(side * pair_loads, axis=1)
    assert fr.force[double] == pytest.approx(signed[double], rel=1e-12, abs=1e-12 * scale)
    assert np.all(np.abs(fr.force[double]) < scale)               # the pairs' frictions oppose
    # the sign change sits at the pitch point: the first sample after it lies within one
    # roll step r_bA d_phi of it, the last one before it too
    step = pair.gear_a.base_diameter / 2 * (ste.angle[1] - ste.angle[0])
    assert 0.0 < np.nanmin(position[np.flatnonzero(after)[0]]) - pitch <= step
    assert 0.0 < pitch - np.nanmax(position[np.flatnonzero(before)[-1]]) <= step


def test_friction_torques_have_base_circle_moment_arms_and_dissipate(spur):
    """T_A = -mu sum sign N s, T_B = mu sum sign N (L - s); the power T_A w_A + T_B w_B is
    minus the sliding loss mu sum N |v_s| at every angle."""
    pair, ste, fr = spur
    roll, pitch = _roll_and_pitch(pair, ste)
    length = contact_path(pair)["length"]
    signed = np.sign(roll - pitch) * ste.loads
    assert fr.torque_a == pytest.approx(-MU * np.sum(signed * roll, axis=(1, 2)), rel=1e-12)
    assert fr.torque_b == pytest.approx(MU * np.sum(signed * (length - roll), axis=(1, 2)),
                                        rel=1e-12)
    w_a = 100.0
    w_b = w_a / pair.ratio
    r_a, r_b = pair.gear_a.base_diameter / 2, pair.gear_b.base_diameter / 2
    sliding = (w_a + w_b) * np.abs(roll - pitch)                  # v_s of each cell
    loss = MU * np.sum(ste.loads * sliding, axis=(1, 2))
    assert fr.torque_a * w_a + fr.torque_b * w_b == pytest.approx(-loss, rel=1e-10)
    assert np.all(loss >= 0.0)
    assert fr.pitch_moment * (1 + r_a / r_b) * w_a == pytest.approx(loss, rel=1e-10)
    assert np.max(np.abs(fr.tilt_moment)) <= 1e-12 * MU * ste.force * pair.face_width


def test_loss_factor_is_ohlendorfs_for_an_equal_load_share_and_close_with_the_elastic_one(spur):
    """ISO/TR 14179-2 eq. (5) assumes each of n pairs in contact carries F / n. With that
    load share the module's H_V equals it within 0.2 % (the sampling of 360 angles; 0.10 %
    measured); with the
    elastic load sharing of the contact it is within 5 % (3.7 % measured: the entering
    pair carries less than half near the tip)."""
    pair, ste, fr = spur
    pair_loads = ste.loads.sum(axis=2, keepdims=True)
    loaded = pair_loads > 1e-9 * ste.force
    share = loaded / loaded.sum(axis=1, keepdims=True) * ste.force
    equal = np.broadcast_to(share / ste.loads.shape[2], ste.loads.shape).copy()
    equal_ste = dataclasses.replace(ste, loads=equal)
    reference = ohlendorf_loss_factor(pair)
    assert dm.flank_friction(pair, 100.0, contact=equal_ste).loss_factor == pytest.approx(
        reference, rel=2e-3)
    assert fr.loss_factor == pytest.approx(reference, rel=0.05)
    assert fr.efficiency == pytest.approx(1 - MU * fr.loss_factor)


def test_helical_ev_pairs_and_misalignment():
    """EV helical pairs: |F_f| stays below mu F_bn, efficiency near 99 %, the friction
    scales with mu; a misalignment moves the load (and the tilt moment) to one face end."""
    ev = dm.examples.ev_two_stage()
    pair = ev.meshes["G1-G2"]
    fr = dm.flank_friction(pair, 320.0, friction=MU, points=90)
    assert np.all(np.abs(fr.force) <= MU * fr.normal_force * (1 + 1e-12))
    assert 0.985 < fr.efficiency < 0.995
    double = dm.flank_friction(pair, 320.0, friction=2 * MU, points=90)
    assert double.force == pytest.approx(2 * fr.force, rel=1e-12, abs=1e-9 * fr.normal_force)
    tilted = dm.flank_friction(pair, 320.0, friction=MU, points=90,
                               misalignment=dm.Misalignment(20e-6))
    assert not np.allclose(tilted.tilt_moment, fr.tilt_moment,
                           atol=1e-3 * MU * fr.normal_force * pair.face_width)


def test_friction_errors_name_the_field():
    with pytest.raises(ModelError, match="coefficient"):
        dm.MeshFriction(0.9)
    with pytest.raises(ModelError, match="coefficient"):
        dm.MeshFriction(0.0)
    with pytest.raises(ModelError) as err:
        spur_pair(friction=0.05)
    assert "friction" in str(err.value)
    with pytest.raises(ModelError, match="no friction"):
        dm.flank_friction(spur_pair(), 100.0)
    ste = dm.transmission_error(spur_pair(), 100.0, points=40)
    other = dm.GearPair(dm.Gear("A", 21, **SPUR), dm.Gear("B", 40, **SPUR))
    with pytest.raises(ModelError, match="not one of this pair"):
        dm.flank_friction(other, 100.0, friction=MU, contact=ste)


def test_model_file_round_trip(tmp_path):
    box = dm.examples.ev_two_stage()
    meshes = [dataclasses.replace(m, friction=dm.MeshFriction(0.06)) if m.name == "G1-G2" else m
              for m in box.meshes.values()]
    path = tmp_path / "ev.toml"
    dataclasses.replace(box, meshes=meshes).save(path)
    loaded = dm.Gearbox.load(path)
    assert loaded.meshes["G1-G2"].friction == dm.MeshFriction(0.06)
    assert loaded.meshes["G3-G4"].friction is None
    path.write_text(path.read_text().replace("coefficient = 0.06", "coefficient = -0.1"))
    with pytest.raises(ModelError, match=r"meshes\.G1-G2\.friction\.coefficient"):
        dm.Gearbox.load(path)
    # a study variant sets it by model path (studies/paths.py), on every mesh with '*'
    doc = apply_overrides(gearbox_to_dict(box), {"meshes.*.friction": {"coefficient": 0.04}})
    assert {m.friction for m in gearbox_from_dict(doc).meshes.values()} == {dm.MeshFriction(0.04)}


def _friction_box():
    box = single_stage()
    damping = dm.BearingDamping.preset("D4")
    pair = box.meshes["G1-G2"]
    return dataclasses.replace(
        box, meshes=[dataclasses.replace(pair, friction=dm.MeshFriction(MU))],
        bearings=[dataclasses.replace(b, damping=damping) for b in box.bearings.values()])


def test_frequency_and_time_domain_agree_on_the_friction_harmonics():
    """Acceptance (issue 22): mu = 0.05, spur pair at 3000 rpm, 60 N m, the transmission
    error switched off so that friction alone excites. The forced response to the friction
    sources and a transient run with the friction load (step 1e-5 s, 33 steps per period
    of the 3rd harmonic; halving it moves the 3rd harmonics by 1.7 %, the others by
    < 0.7 %) agree on the first three harmonics of the dynamic mesh force and of the
    bearing forces within 3 % in amplitude (measured: <= 2.1 % at 1e-5 s, <= 1.9 % at
    5e-6 s) and 4 % as complex amplitudes, phase included (measured <= 2.7 %); what
    remains is what the frequency domain leaves out, the mean friction ratio times the
    dynamic mesh force (`friction_sources`)."""
    box = _friction_box()
    speed, c = 3000 * rpm, 1500.0
    fr = dm.forced_response(box, speeds=[speed], torque=60.0, harmonics=3,
                            damping=dm.DampingSpec(shaft=0.0, mesh=c, bearing=None))
    index = [i for i, s in enumerate(fr.sources) if s.kind == "friction"]
    assert [fr.sources[i].name for i in index] == [f"G1-G2 friction x{h}" for h in (1, 2, 3)]
    k = fr.linearization.model.registry.meshes["G1-G2"].stiffness
    w_m = fr.sources[index[0]].factor * speed
    law = MeshLaw(stiffness=k, mesh_frequency=w_m, damping=c)     # no STE, constant k
    model = build(box, dm.OperatingPoint(speed, 60.0),
                  BuildOptions(mesh_model="nonlinear", mesh_laws={"G1-G2": law}))
    run = model.integrate(0.25, 1e-5)
    keep = run.time > 0.15
    t = run.time[keep]
    basis = np.column_stack([np.ones_like(t)] + [g(h * w_m * t) for h in (1, 2, 3)
                                                 for g in (np.cos, np.sin)])

    def harmonics(y):
        coef = np.linalg.lstsq(basis, y, rcond=None)[0]
        return np.array([coef[2 * h - 1] - 1j * coef[2 * h] for h in (1, 2, 3)])

    def agree(measured, expected):
        assert np.abs(measured) == pytest.approx(np.abs(expected), rel=0.03)
        assert np.all(np.abs(measured - expected) <= 0.04 * np.abs(expected))  # with phase

    agree(harmonics(run.mesh_forces["G1-G2"][keep]), fr.mesh_force["G1-G2"][0, index])
    for name in ("B1", "B3"):
        loads = model.frame.to_housing(run.bearing_loads[name][keep][:, :3])
        expected = fr.bearing_force[name][0][index]
        for axis in range(3):
            if np.max(np.abs(expected[:, axis])) > 1.0:
                agree(harmonics(loads[:, axis]), expected[:, axis])


def test_time_domain_friction_load_is_the_mesh_force_times_the_contact_ratios():
    """The friction element's generalized force at a state equals F(t) sum_j r_j g_j with
    F the mesh law's force there; its net force and moment balance between the gears."""
    box = _friction_box()
    model = build(box, dm.OperatingPoint(1000 * rpm, 60.0), BuildOptions(mesh_model="nonlinear"))
    mesh = model.registry.meshes["G1-G2"]
    entry = mesh.friction
    function = friction_function(entry, mesh.law, np.zeros(12))
    q = np.zeros(13)
    q[12] = 1.3 * mesh.law.stiffness ** -1 * 3000.0
    t = 2.1e-4
    out = np.asarray(function(model.mbs, t, 0, q, np.zeros(13)))
    normal = mesh.law.force(t, q[12], 0.0)
    ratios = entry.ratio_at(float(mesh.law.angle(t)))
    assert out[:12] == pytest.approx(normal * ratios @ entry.vectors, rel=1e-12)
    assert out[12] == 0.0
    assert np.linalg.norm(out[:3] + out[6:9]) <= 1e-12 * np.linalg.norm(out[:3])


def test_model_load_vectors_give_the_friction_torques_about_both_gear_axes():
    """Assembled in the model frame, the unit loads reproduce the component's torques
    about each gear's axis (in the sense of its spin) and the force along the flanks'
    motion: the pitch-point force and the pitch moment carry the base-circle arms."""
    box = _friction_box()
    model = build(box, dm.OperatingPoint(1000 * rpm, 60.0))
    mesh = model.registry.meshes["G1-G2"]
    entry, curve = mesh.friction, mesh.friction.curve
    pair = box.meshes["G1-G2"]
    axis = model.frame.to_model(mesh_frame(box, pair)["axis"])
    spins = [np.sign(model.state.shaft_speed[box.gears[g].shaft]) for g in mesh.gears]
    per_unit = np.column_stack([getattr(curve, k) for k in FRICTION_QUANTITIES]) / curve.normal_force
    loads = per_unit @ entry.vectors * curve.normal_force             # (P, 12)
    assert spins[0] * loads[:, 3:6] @ axis == pytest.approx(curve.torque_a, rel=1e-9,
                                                             abs=1e-9 * abs(curve.torque_a).max())
    # both shafts of this gearbox point along the same axis: B's spin sign is about A's axis
    assert spins[1] * loads[:, 9:12] @ axis == pytest.approx(curve.torque_b, rel=1e-9,
                                                              abs=1e-9 * abs(curve.torque_b).max())
    sa = model.registry.gears[mesh.gears[0]].station
    flank_motion = spins[0] * np.cross(axis, mesh.contact - sa.point)  # gear A's material at C
    e_m = entry.vectors[0, 6:9]
    assert e_m @ mesh.line_of_action == pytest.approx(0.0, abs=1e-12)
    assert e_m @ flank_motion > 0.0 and np.linalg.norm(e_m) == pytest.approx(1.0)


def test_helical_slices_lie_on_contact_lines_normal_to_the_line_of_action():
    """The tilt moment takes the contact solution's slice positions along flank * e_z
    (`friction_vectors`): checked here, for both EV meshes in their loaded flank, in that
    the cells of one tooth pair at one angle then lie on a straight contact line
    perpendicular to the normal force direction (`GearPair.line_of_action`); G1-G2 (left
    hand) and G3-G4 (right hand) load flank +1 and -1 under drive, the other under coast."""
    box = dm.examples.ev_two_stage()
    states = [box.operating_state(dm.OperatingPoint(3000 * rpm, t)) for t in (320.0, -320.0)]
    for state, (name, pair) in ((st, item) for st in states for item in box.meshes.items()):
        mesh = state.meshes[name]                                  # drive and coast flanks
        axis = mesh_frame(box, pair)["axis"]
        n = mesh.line_of_action
        n_t = (n - n.dot(axis) * axis) / np.linalg.norm(n - n.dot(axis) * axis)
        cells = contact_cells(pair, 20, 30)
        full = cells["fraction"][0] == 1.0                         # (K, S) at angle 0
        k = int(np.argmax(full.sum(axis=1)))
        s, z = cells["roll_a"][0, k, full[k]], cells["axial"][full[k]]
        points = s[:, None] * n_t + mesh.flank * z[:, None] * axis
        line = points[-1] - points[0]
        assert abs(line @ n) <= 1e-9 * np.linalg.norm(line), name
        wrong = s[:, None] * n_t - mesh.flank * z[:, None] * axis
        assert abs((wrong[-1] - wrong[0]) @ n) > 0.1 * np.linalg.norm(line)


def test_linear_mesh_element_carries_friction_on_its_own_force():
    """With the linear mesh element (no mesh coordinate) the friction follows
    k_0 c.q + c_0 c.q' of the element's 12 station coordinates."""
    box = _friction_box()
    model = build(box, dm.OperatingPoint(1000 * rpm, 60.0))
    mesh = model.registry.meshes["G1-G2"]
    entry = mesh.friction
    assert not entry.mesh_coordinate
    sa, sb = (model.registry.gears[g].station for g in mesh.gears)
    row = mesh_coefficients(mesh.contact, mesh.line_of_action, sa.point, sb.point)
    law = dataclasses.replace(mesh.law, damping=900.0)
    rng = np.random.default_rng(3)
    q, q_t = rng.normal(size=12) * 1e-6, rng.normal(size=12) * 1e-3
    t = 3.3e-4
    out = np.asarray(friction_function(entry, law, row)(model.mbs, t, 0, q, q_t))
    normal = law.stiffness * row @ q + 900.0 * row @ q_t
    expected = normal * entry.ratio_at(float(law.angle(t))) @ entry.vectors
    assert out == pytest.approx(expected, rel=1e-12, abs=1e-12 * np.abs(expected).max())
