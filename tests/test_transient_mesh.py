"""The nonlinear mesh law in time integration: native evaluation, excitation, contact loss.

Reference for the forced response: a gear pair on stiff supports and nearly massless
shafts is the single-degree-of-freedom system m_e x'' + c x' + k x = k e(t) in the mesh
coordinate (x the flank approach, e the static transmission error; m_e = J1 J2 /
(J1 r2^2 + J2 r1^2)), whose steady dynamic mesh force k (x - e) + c x' has the complex
amplitude F = k E (m_e w^2 - i c w)/(k - m_e w^2 + i c w) - i c w E ... evaluated exactly
below (e.g. Ozguven & Houser, J. Sound Vib. 121 (1988) 383-411, Sec. 2).
"""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
from drivetrain_mbs.units import deg, mm, rpm, um
from test_gear_modal import stiff_pair
from test_gearbox import single_stage


def _harmonic(t, y, w):
    """Least-squares complex amplitude of y at angular frequency w (y ~ Re(A e^{i w t}))."""
    basis = np.column_stack([np.cos(w * t), -np.sin(w * t), np.ones_like(t)])
    coef = np.linalg.lstsq(basis, y, rcond=None)[0]
    return coef[0] + 1j * coef[1]


@pytest.mark.parametrize("mesh_model", ["linear", "nonlinear"])
def test_transient_starts_in_static_equilibrium(mesh_model):
    box = single_stage()
    model = build(box, dm.OperatingPoint(1000 * rpm, 100.0), BuildOptions(mesh_model=mesh_model))
    static = model.solve_static()
    run = model.integrate(0.005, 2e-5)
    force = run.mesh_forces["G1-G2"]
    assert force == pytest.approx(np.full_like(force, static.mesh_forces["G1-G2"]), rel=1e-6)
    for name, loads in run.bearing_loads.items():
        assert loads[-1] == pytest.approx(static.bearing_loads[name], rel=1e-5, abs=1e-3)


def test_nonlinear_static_equals_linear_static():
    box = dm.examples.ev_two_stage()
    linear = build(box).solve_static()
    nonlinear = build(box, options=BuildOptions(mesh_model="nonlinear")).solve_static()
    n = len(linear.coordinates)
    assert nonlinear.coordinates[:n] == pytest.approx(linear.coordinates, abs=1e-12)
    for name in box.meshes:
        assert nonlinear.mesh_forces[name] == pytest.approx(linear.mesh_forces[name], rel=1e-9)


def test_transmission_error_excitation_matches_the_one_degree_of_freedom_model():
    box = stiff_pair()
    speed = 600 * rpm
    probe = build(box, dm.OperatingPoint(speed, 100.0), BuildOptions(
        input_boundary="torque", output_boundary="torque", max_element_length=0.005))
    k = probe.registry.meshes["G1-G2"].stiffness
    j = [box.gears[g].blank_mass_properties()[1] for g in ("G1", "G2")]
    r1, r2 = (box.gears[g].base_diameter / 2 for g in ("G1", "G2"))
    m_e = j[0] * j[1] / (j[0] * r2 ** 2 + j[1] * r1 ** 2)
    c = 2 * 0.1 * math.sqrt(k * m_e)
    w = 30 * speed  # mesh frequency of the 30-tooth pinion: about 0.6 of the mesh mode
    ste = 2e-6
    law = MeshLaw(stiffness=k, mesh_frequency=w, ste_harmonics=(ste,), damping=c)
    model = build(box, dm.OperatingPoint(speed, 100.0), BuildOptions(
        input_boundary="torque", output_boundary="torque", max_element_length=0.005,
        mesh_model="nonlinear", mesh_laws={"G1-G2": law}))
    run = model.integrate(0.06, 1e-5)
    t, f = run.time, run.mesh_forces["G1-G2"]
    tail = t > 0.04  # transients of the 10 % damped mesh mode have decayed by then
    measured = _harmonic(t[tail], f[tail], w)
    x = k * ste / (k - m_e * w ** 2 + 1j * c * w)
    expected = k * (x - ste) + 1j * w * c * x
    assert abs(measured) == pytest.approx(abs(expected), rel=0.02)
    assert np.mean(f[tail]) == pytest.approx(model.state.meshes["G1-G2"].normal_force, rel=0.01)


def test_resonant_excitation_separates_the_flanks_and_hits_the_back_flank():
    """Light load, stiffness variation and STE at the mesh mode: vibro-impact, with drive-flank
    contact (F > 0), separation inside the backlash (F = 0 exactly) and back-flank impacts
    (F < 0); the mean tooth force still carries the load torque."""
    box = single_stage()
    op = dm.OperatingPoint(1000 * rpm, 5.0)  # static deflection ~ 0.7 um
    k = build(box, op).registry.meshes["G1-G2"].stiffness
    modes = dm.modal(box, op, gyroscopic=False)
    mesh_mode = max(range(len(modes.frequencies)), key=lambda i: modes.mesh_energy[i]["G1-G2"])
    w = 2 * math.pi * modes.frequencies[mesh_mode]
    law = MeshLaw(stiffness=k, mesh_frequency=w, stiffness_harmonics=(0.2 * k,),
                  ste_harmonics=(3e-6,), damping=300.0, backlash=10e-6)
    model = build(box, op, BuildOptions(mesh_model="nonlinear", mesh_laws={"G1-G2": law}))
    force = model.integrate(0.02, 5e-6).mesh_forces["G1-G2"]
    assert np.mean(force > 0) > 0.05 and np.mean(force == 0.0) > 0.05 and np.mean(force < 0) > 0.005
    half = force[len(force) // 2:]
    assert np.mean(half) == pytest.approx(model.state.meshes["G1-G2"].normal_force, rel=0.05)


def test_a_pairs_backlash_lets_the_flanks_separate():
    """GearPair.backlash reaches the mesh law: at the mesh resonance under a light load the
    potential-energy excitation separates the flanks (F = 0 inside the play, never a
    pulling tooth), while without backlash the linear law pulls (F < 0); the mean tooth
    force carries the load either way."""
    base = single_stage()
    pair = dataclasses.replace(base.meshes["G1-G2"], stiffness=dm.PotentialEnergyStiffness())
    forces = {}
    for backlash in (None, 50e-6):
        box = dataclasses.replace(base, meshes=[dataclasses.replace(pair, backlash=backlash)])
        probe = dm.OperatingPoint(1000 * rpm, 5.0)
        modes = dm.modal(box, probe, gyroscopic=False)
        mesh_mode = max(range(len(modes.frequencies)), key=lambda i: modes.mesh_energy[i]["G1-G2"])
        speed = 2 * math.pi * modes.frequencies[mesh_mode] / pair.gear_a.teeth
        model = build(box, dm.OperatingPoint(speed, 5.0), BuildOptions(mesh_model="nonlinear"))
        assert model.registry.meshes["G1-G2"].law.backlash == (backlash or 0.0)
        force = model.integrate(0.02, 5e-6).mesh_forces["G1-G2"]
        static = model.state.meshes["G1-G2"].normal_force
        assert np.mean(force[len(force) // 2:]) == pytest.approx(static, rel=0.05)
        forces[backlash] = force
    assert np.mean(forces[None] < 0) > 0.05
    assert forces[50e-6].min() >= 0.0 and np.mean(forces[50e-6] == 0.0) > 0.05


def test_symbolic_and_python_mesh_functions_agree():
    box = single_stage()
    op = dm.OperatingPoint(1000 * rpm, 50.0)
    k = build(box, op).registry.meshes["G1-G2"].stiffness
    law = MeshLaw(stiffness=k, mesh_frequency=20 * 1000 * rpm, stiffness_harmonics=(0.1 * k, 0.02j * k),
                  ste_harmonics=(1e-6,), damping=500.0, proportional_damping=True, backlash=20e-6)
    out = {}
    for how in ("symbolic", "python"):
        model = build(box, op, BuildOptions(mesh_model="nonlinear", mesh_laws={"G1-G2": law},
                                            mesh_function=how))
        out[how] = model.integrate(0.005, 2e-5).mesh_forces["G1-G2"]
    assert out["symbolic"] == pytest.approx(out["python"], rel=1e-9, abs=1e-6)


def test_mesh_law_python_reference():
    law = MeshLaw(stiffness=1e8, mesh_frequency=100.0, stiffness_harmonics=(1e7,),
                  ste_harmonics=(1e-6j,), damping=10.0, backlash=1e-5)
    phi = law.angle(0.01)
    assert phi == pytest.approx(1.0)
    assert law.stiffness_at(phi) == pytest.approx(1e8 + 1e7 * math.cos(1.0))
    assert law.ste_at(phi) == pytest.approx(-1e-6 * math.sin(1.0))
    g = 2e-6 - law.ste_at(phi)
    assert law.force(0.01, 2e-6, 0.0) == pytest.approx(law.stiffness_at(phi) * g)
    assert law.force(0.01, -5e-6, 0.0) == 0.0  # inside the backlash
    assert law.force(0.01, -2e-5, 0.0) < 0.0  # back flank
    with pytest.raises(dm.ModelError):
        MeshLaw(stiffness=-1.0, mesh_frequency=1.0)


def test_linearization_refuses_the_nonlinear_mesh_model():
    model = build(single_stage(), dm.OperatingPoint(0.0, 10.0), BuildOptions(mesh_model="nonlinear"))
    model.solve_static()
    with pytest.raises(dm.ModelError, match="linear mesh model"):
        model.linearize()


def _built_law(pair, torque, base=None):
    """The mesh law of ``pair`` built into the single-stage gearbox at 1000 rpm and ``torque``."""
    box = dataclasses.replace(base or single_stage(), meshes=[pair])
    model = build(box, dm.OperatingPoint(1000 * rpm, torque), BuildOptions(mesh_model="nonlinear"))
    assert abs(model.state.meshes[pair.name].torque_a) == pytest.approx(torque)
    return model.registry.meshes[pair.name].law


def test_a_stiffness_table_reaches_the_mesh_law_as_its_fourier_series():
    """A `TableStiffness` built into a gearbox gives the law k_0 + Re sum_h k_h exp(i h phi)
    with the table's Fourier coefficients up to the harmonics kept (BuildOptions.mesh_harmonics,
    8), phi = z_A theta the mesh angle of the table's gear-A angle theta.

    Reference: the table samples a known trigonometric polynomial (harmonics 1, 2, 5 and 9,
    the 9th above those kept) on 720 nodes, a multiple of the law's 180 samples, so that the
    periodic linear interpolation returns the polynomial exactly and its discrete Fourier
    transform the chosen coefficients (no aliasing below the 90th harmonic); the 9th must be
    dropped."""
    pair = single_stage().meshes["G1-G2"]
    z = pair.gear_a.teeth
    k0 = 3e8
    chosen = {1: 0.15 * k0, 2: 0.04j * k0, 5: (0.01 - 0.02j) * k0, 9: 0.03 * k0}
    theta = np.arange(720) * (2 * math.pi / z) / 720

    def series(angle, orders):
        return k0 + sum(np.real(chosen[h] * np.exp(1j * h * z * angle)) for h in orders)

    table = dm.TableStiffness(angle=tuple(theta), stiffness=tuple(series(theta, chosen)))
    law = _built_law(dataclasses.replace(pair, stiffness=table), 100.0)
    assert law.stiffness == pytest.approx(k0, rel=1e-12)
    expected = [chosen.get(h, 0.0) for h in range(1, 9)]
    assert len(law.stiffness_harmonics) == 8
    assert np.abs(np.array(law.stiffness_harmonics) - expected).max() < 1e-12 * k0
    assert law.ste_harmonics == ()  # a table carries no transmission error
    kept = [h for h in chosen if h <= 8]
    assert law.stiffness_at(z * theta) == pytest.approx(series(theta, kept), rel=1e-12)


@pytest.mark.parametrize("helix, torque", [(0.0, 100.0), (0.0, 10.0), (20.0, 100.0)])
def test_the_iso6336_model_reaches_the_mesh_law_as_a_constant(helix, torque):
    """An `ISO6336Stiffness` pair gives a constant law without STE: k_0 = c_gamma_alpha b of
    ISO 6336-1:2006 method B (`iso6336_stiffness(pair, torque).mesh_stiffness`) along the normal
    line of action, i.e. / cos^2(beta_b) for a helical pair (ISO 6336-1 uses c_gamma_alpha with
    the transverse reduced mass), at the line load of the static torque: above 100 N/mm (at
    100 N m: 250 N/mm) the torque-free value, below it (10 N m) the standard's low-load
    correction (w / 100 N/mm)^0.25."""
    common = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=20 * mm,
                  helix_angle=helix * deg)
    base = single_stage(g1=dm.Gear("G1", 20, shaft="in", position=50 * mm, hand="right", **common),
                        g2=dm.Gear("G2", 40, shaft="out", position=50 * mm, bore_diameter=30 * mm,
                                   hand="left", **common))
    pair = dataclasses.replace(base.meshes["G1-G2"], stiffness=dm.ISO6336Stiffness())
    law = _built_law(pair, torque, base)
    iso = dm.iso6336_stiffness(pair, torque)
    assert (iso.load_correction == 1.0) == (torque == 100.0)  # both branches of the standard
    if torque == 100.0:
        assert iso.mesh_stiffness == dm.iso6336_stiffness(pair).mesh_stiffness
    expected = iso.mesh_stiffness / math.cos(pair.base_helix_angle) ** 2
    assert law.stiffness == pytest.approx(expected, rel=1e-12)
    assert np.abs(law.stiffness_harmonics).max() < 1e-12 * law.stiffness  # constant
    assert law.ste_harmonics == ()


def test_the_potential_energy_model_reaches_the_mesh_law_at_the_static_torque():
    """A `PotentialEnergyStiffness` pair with profile crowning gives the law the loaded tangent
    stiffness of its contact solution at the operating torque: k_0 the mean, and k_h the
    harmonics, of `transmission_error(pair, T_A).stiffness`, and e_h those of its excitation
    STE - F / k_t (the definitions of `transmission_error`). At 20 N m the crowned flanks
    are not all in contact, so the loaded mean is measurably below the unloaded stiffness
    (measured: 3.45e8 vs 4.27e8 N/m): the torque of the operating point reaches the law."""
    crown = dm.ToothModification(profile_crowning=5 * um)
    pair = dataclasses.replace(single_stage().meshes["G1-G2"],
                               stiffness=dm.PotentialEnergyStiffness(),
                               modifications=dm.PairModifications(gear_a=crown, gear_b=crown))
    law = _built_law(pair, 20.0)
    curve = dm.transmission_error(pair, 20.0, points=180)  # the law's samples over the period
    assert law.stiffness == pytest.approx(float(np.mean(curve.stiffness)), rel=1e-12)
    assert law.stiffness < 0.9 * dm.mesh_stiffness(pair, points=180).mean
    k_h = np.fft.rfft(curve.stiffness)[1:9] * 2 / 180  # c_h = 2 Q_h / N (periodic.py)
    assert np.abs(np.array(law.stiffness_harmonics) - k_h).max() < 1e-12 * law.stiffness
    e_h = np.fft.rfft(curve.excitation)[1:9] * 2 / 180
    assert np.abs(np.array(law.ste_harmonics) - e_h).max() < 1e-9 * np.abs(e_h).max()
    assert np.abs(e_h).max() > 0.1 * um
