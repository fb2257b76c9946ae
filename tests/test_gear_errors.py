"""Manufacturing deviations of gears as mesh excitation (issue 22, errors part).

References: ISO 1328-1:2013 (single and cumulative pitch deviation), ISO/TR 10064-2:1996
(radial runout F_r = 2 e of an eccentric gear); the first-order amplitude and phase
modulation of the mesh harmonics by a once-per-revolution error and its sidebands at
h z +- 1 (R. B. Randall, "A new method of modeling gear faults", J. Mech. Des. 104 (1982)
259-267); independent solves: the contact solution with the deviation as a gap, the loaded
transmission error of the eccentric pair sampled over a revolution at its instantaneous
centre distance and centre-line angle, the time-domain run of the same linear model.
"""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.contact_solver import solve_period
from drivetrain_mbs.components.gearing.error_excitation import error_excitation
from drivetrain_mbs.components.gearing.mesh_contact import build_grid, cell_gaps, contact_path
from drivetrain_mbs.components.gearing.mesh_stiffness import normal_force
from drivetrain_mbs.exudyn_model import BuildOptions
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw, mesh_law_for
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.studies.paths import apply_overrides
from test_gearbox import single_stage


def _with_errors(box, **errors):
    """The gearbox with deviations on some gears (name -> GearErrors), damped bearings."""
    gears = {n: dataclasses.replace(g, errors=errors.get(n, g.errors))
             for n, g in box.gears.items()}
    meshes = [dataclasses.replace(m, gear_a=gears[m.gear_a.name], gear_b=gears[m.gear_b.name])
              for m in box.meshes.values()]
    d4 = dm.BearingDamping.preset("D4")
    bearings = [dataclasses.replace(b, damping=b.damping or d4) for b in box.bearings.values()]
    return dm.Gearbox(shafts=list(box.shafts.values()), gears=list(gears.values()),
                      meshes=meshes, bearings=bearings, input_shaft=box.input_shaft,
                      output_shaft=box.output_shaft, operating=box.operating)


# --- the deviations and their checks ------------------------------------------------------

def test_pitch_forms_give_the_iso_single_and_cumulative_deviations():
    """ISO 1328-1: f_p,k = F_p,k - F_p,k-1, F_p = range of F_p,k."""
    z = 40
    single = dm.GearErrors(single_pitch=6e-6, single_pitch_tooth=7).cumulative(z)
    f_p = np.diff(np.r_[single[-1], single])
    assert f_p[7] == pytest.approx(6e-6) and f_p[8] == pytest.approx(-6e-6)
    assert np.ptp(single) == pytest.approx(6e-6)
    sine = dm.GearErrors(cumulative_pitch=20e-6, cumulative_pitch_phase=0.3).cumulative(z)
    assert np.ptp(sine) == pytest.approx(20e-6, rel=2e-3)  # the sampled sinusoid's range
    measured = np.linspace(-3e-6, 5e-6, z)
    assert np.allclose(dm.GearErrors(pitch_deviations=measured).cumulative(z),
                       measured - measured.mean(), rtol=0, atol=1e-9 * 5e-6)
    assert dm.GearErrors(eccentricity=10e-6).runout == pytest.approx(20e-6)


def test_bad_deviations_name_their_field():
    g = single_stage().gears["G1"]
    cases = [(dict(pitch_deviations=[1e-6] * (g.teeth - 1)), "gears.G1.errors.pitch_deviations",
              "one deviation per tooth"),
             (dict(single_pitch=2e-6, single_pitch_tooth=g.teeth),
              "gears.G1.errors.single_pitch_tooth", "does not exist"),
             (dict(eccentricity=-1e-6), "eccentricity", ">= 0"),
             (dict(eccentricity=0.01), "eccentricity", "plausible"),
             (dict(pitch_deviations="1e-6"), "pitch_deviations", "must be a list")]
    for fields, path, words in cases:
        with pytest.raises(dm.ModelError, match=words) as info:
            dataclasses.replace(g, errors=dm.GearErrors(**fields))
        assert info.value.path == path


def test_model_files_and_study_variants_carry_the_deviations():
    box = single_stage()
    errors = dm.GearErrors(eccentricity=8e-6, eccentricity_phase=0.5,
                           pitch_deviations=list(np.linspace(-2e-6, 2e-6, 20)))
    doc = gearbox_to_dict(_with_errors(box, G1=errors))
    assert gearbox_from_dict(doc).gears["G1"].errors == errors
    bad = apply_overrides(doc, {"gears.G1.errors.runout": 1e-6})
    with pytest.raises(dm.ModelError, match="runout") as info:
        gearbox_from_dict(bad)
    assert info.value.path.startswith("gears.G1.errors")
    # a study case sets the whole table on a gear without one (docs/studies.md, paths)
    case = apply_overrides(gearbox_to_dict(box), {"gears.G2.errors": {"eccentricity": 5e-6}})
    assert gearbox_from_dict(case).meshes["G1-G2"].gear_b.errors.eccentricity == 5e-6


# --- pitch deviations: linearized about the loaded contact -----------------------------------

def test_a_single_pitch_deviation_equals_the_contact_solution_with_that_gap():
    """A flank of gear A standing forward by p along the line of action closes its tooth
    pair's gap by p: the contact solution with that gap (an independent solve, per mesh
    period of the revolution) gives the same approach change as the tangent load shares,
    -p in the single-tooth zone exactly (the compliance is linear at a fixed contact set)."""
    pair = single_stage().meshes["G1-G2"]
    f_pt, torque, points = 0.3e-6, 50.0, 90
    g1 = dataclasses.replace(pair.gear_a, errors=dm.GearErrors(single_pitch=f_pt,
                                                               single_pitch_tooth=0))
    ex = error_excitation(dataclasses.replace(pair, gear_a=g1), torque, points=points)
    z = pair.gear_a.teeth
    p = dm.GearErrors(single_pitch=f_pt).cumulative(z) * math.cos(
        pair.gear_a.transverse_pressure_angle)                  # along the line of action
    model = dm.PotentialEnergyStiffness()
    grid = build_grid(pair, model.slices, points, model.plane_strain, model.coupling_length)
    gaps = cell_gaps(pair, grid, pair.modifications)
    force = normal_force(pair, torque)
    nominal = solve_period(grid, gaps, force).approach
    theta = 2 * math.pi / z * (np.arange(z * points) / points)
    linear = ex.at(theta).reshape(z, points)   # row m: the m-th mesh period of gear A
    assert gaps.shape[1] == 2  # tooth pairs k = 0, 1 (contact ratio 1.64)
    for m in range(z):
        shifted = gaps.copy()
        for k in (0, 1):  # pair k holds tooth m - k of gear A
            shifted[:, k] -= p[(m - k) % z]
        exact = solve_period(grid, shifted, force).approach - nominal
        assert np.allclose(linear[m], exact, rtol=0, atol=1e-6 * p[0]), m
    alone = np.isclose(linear[0], -p[0], rtol=0, atol=1e-9 * p[0])
    assert alone.sum() >= points // 4  # the single-tooth zone: tooth 0 alone, -p exactly


def test_a_cumulative_sinusoid_gives_the_once_per_revolution_transmission_error():
    """Tooth-to-tooth load sharing averages a slow pattern: the first order of
    F_p/2 sin(2 pi k / z) is F_p/2 cos(alpha_t) within (pi eps / z)^2 (the spread of the
    contact over eps pitches)."""
    pair = single_stage().meshes["G1-G2"]
    f_p = 10e-6
    g2 = dataclasses.replace(pair.gear_b, errors=dm.GearErrors(cumulative_pitch=f_p))
    ex = error_excitation(dataclasses.replace(pair, gear_b=g2), 50.0, points=90)
    expected = 0.5 * f_p * math.cos(pair.gear_b.transverse_pressure_angle)
    spread = (math.pi * pair.transverse_contact_ratio / pair.gear_b.teeth) ** 2
    assert abs(ex.coefficient("b", 1)) == pytest.approx(expected, rel=spread)
    assert abs(ex.coefficient("a", 1)) == 0.0


# --- eccentricity ----------------------------------------------------------------------------

def _quasi_static_revolution(pair, torque, e, phase, side="a", samples=128, harmonics=2):
    """One gear's eccentric revolution sampled: at every angle the loaded STE of the pair at
    its instantaneous centre distance a + Delta a, read at gear A's angle against the turned
    centre line and the moved start of contact, plus the flank's move along the line of
    action (offsets d_A = e (cos x e_c + sin x e_t), d_B = e (-cos x e_c + sin x e_t)).
    Nonlinear in e (each sample its own contact solution); returns that gear's orders."""
    a0, alpha0 = pair.working_center_distance, pair.working_pressure_angle
    r_b, z_a = pair.gear_a.base_diameter / 2, pair.gear_a.teeth
    ratio = 1.0 if side == "a" else pair.gear_b.teeth / z_a  # gear A's turn per turn
    start = lambda p: contact_path(p)["start"] / r_b - p.working_pressure_angle  # noqa: E731
    curves = {}
    out = []
    for theta in 2 * math.pi * np.arange(samples) / samples:
        x = theta + phase
        sign = 1.0 if side == "a" else -1.0
        d = e * np.array([sign * math.cos(x), math.sin(x)])     # (e_c, e_t) of the offset
        da, psi = -sign * d[0], -sign * d[1] / a0               # (d_B - d_A).e_c, .e_t / a
        key = round(da * 1e15)
        if key not in curves:
            shifted = dataclasses.replace(pair, center_distance=a0 + da)
            ste = dm.transmission_error(shifted, torque, points=180).harmonics(harmonics)[1:]
            curves[key] = (ste, start(shifted) - start(pair))
        ste, moved = curves[key]
        phi = theta * ratio - psi - moved
        mesh = sum(np.real(c * np.exp(1j * h * z_a * phi)) for h, c in enumerate(ste, start=1))
        along = math.cos(pair.base_helix_angle) * (math.cos(alpha0) * d[1]
                                                   + math.sin(alpha0) * d[0])
        out.append(mesh - sign * along)
    spectrum = np.fft.rfft(out) / samples
    return 2 * spectrum


def test_eccentricity_sidebands_equal_the_quasi_static_eccentric_revolution():
    """The closed-form first-order orders of `error_excitation` (order 1, h z +- 1) equal the
    Fourier orders of the eccentric pair's loaded transmission error over a revolution, each
    angle solved at its own centre distance (5 um on the EV's G1: the centre distances stay
    inside the pair's tolerance): within 1 % of each sideband (second-order terms
    (h z phi_0' e)^2 ~ 1e-4, and the centre-distance steps of the slopes; measured 0.04 %
    at h = 1, 0.4 % at h = 2)."""
    pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    e, phase, z = 5e-6, 5 * math.pi / 128, pair.gear_a.teeth
    g1 = dataclasses.replace(pair.gear_a, errors=dm.GearErrors(eccentricity=e,
                                                               eccentricity_phase=phase))
    ex = error_excitation(dataclasses.replace(pair, gear_a=g1), 320.0)
    orders = _quasi_static_revolution(pair, 320.0, e, phase)
    assert ex.coefficient("a", 1) == pytest.approx(orders[1], rel=1e-3)
    for n in (z - 1, z + 1, 2 * z - 1, 2 * z + 1):
        assert abs(ex.coefficient("a", n) - orders[n]) <= 0.01 * abs(orders[n]), n
    others = np.delete(np.abs(orders[: 2 * z + 3]), [0, 1, z - 1, z, z + 1, 2 * z - 1, 2 * z,
                                                     2 * z + 1])
    assert others.max() < 0.05 * abs(orders[z + 1])  # nothing else at first order


def test_eccentricity_of_the_wheel_mirrors_the_pinion():
    """Gear B's closed form (the sign of the centre-line term swapped, its own orders
    h z_B +- 1) against its quasi-static eccentric revolution, G2 of the EV (53 teeth)."""
    pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    e, z = 5e-6, pair.gear_b.teeth
    phase = 7 * math.pi / 256
    g2 = dataclasses.replace(pair.gear_b, errors=dm.GearErrors(eccentricity=e,
                                                               eccentricity_phase=phase))
    ex = error_excitation(dataclasses.replace(pair, gear_b=g2), 320.0)
    orders = _quasi_static_revolution(pair, 320.0, e, phase, side="b", samples=256)
    assert ex.coefficient("b", 1) == pytest.approx(orders[1], rel=1e-3)
    for n in (z - 1, z + 1, 2 * z - 1, 2 * z + 1):
        assert abs(ex.coefficient("b", n) - orders[n]) <= 0.01 * abs(orders[n]), n
    assert ex.coefficient("a", 1) == 0j


def _closed_form(pair, e, phase, harmonics=2, step=2e-6):
    """The sideband formula of `error_excitation`'s module text from its ingredients, each
    recomputed here: E_h and dE_h/da of the STE (steps of +-2 um, not the module's 4 um),
    phi_0' from the path of contact at those steps, the working geometry."""
    a, z, r_b = pair.working_center_distance, pair.gear_a.teeth, pair.gear_a.base_diameter / 2

    def ste(p):
        return dm.transmission_error(p, 320.0, points=180).harmonics(harmonics)[1:]

    lo, hi = (dataclasses.replace(pair, center_distance=a + s) for s in (-step, step))
    slope = (ste(hi) - ste(lo)) / (2 * step)
    entry = ((contact_path(hi)["start"] - contact_path(lo)["start"]) / r_b
             - (hi.working_pressure_angle - lo.working_pressure_angle)) / (2 * step)
    out = {}
    for h, (c, dc) in enumerate(zip(ste(pair), slope), start=1):
        am = dc - 1j * h * z * entry * c
        out[h * z + 1] = -0.5 * e * np.exp(1j * phase) * (am - h * z * c / a)
        out[h * z - 1] = -0.5 * e * np.exp(-1j * phase) * (am + h * z * c / a)
    return out


def test_ten_micrometre_eccentricity_on_g1_in_both_domains():
    """Issue 22 acceptance: 10 um eccentricity on G1 of the EV gives sources at the input
    shaft order around each mesh harmonic (orders 22, 24, 45, 47) with the closed-form
    amplitude and phase modulation, and the time-domain run of the same linear model
    (constant mesh stiffness, the forced response's STE harmonics and deviation terms in
    the native symbolic law, the same damping) has the frequency domain's mesh-force lines
    within 2 %. Step 1e-5 s (47 samples per period of order 47): halving it changes
    every compared line by < 1 % (measured 0.0-0.9 %; TD/FD - 1 from -1.3 % to +1.2 %,
    docs/mesh_stiffness.md); lines by a Hann-weighted least-squares fit over 4 input
    revolutions after 0.5 s: the start-up's free vibration of the lightly damped 1135 Hz
    and 1234 Hz modes (0.04-0.07 N) stays out of the 1097 Hz sideband, which an unweighted
    fit moves by up to 3 % with the record length."""
    e = 10e-6
    box = _with_errors(dm.examples.ev_two_stage(), G1=dm.GearErrors(eccentricity=e))
    speed, c = box.operating.input_speed, 1000.0
    damping = dm.DampingSpec(shaft=0.0, mesh=c, bearing=None)
    fr = dm.forced_response(box, speeds=[speed], harmonics=2, damping=damping, resolve=False)
    errors = {round(s.factor): s for s in fr.sources if s.kind == "gear_error"}
    assert {1, 22, 24, 45, 47} <= set(errors)
    for n, value in _closed_form(box.meshes["G1-G2"], e, 0.0).items():
        # 2 %: the slopes dE_h/da of the sliced contact depend on the step (here 2 um, the
        # module's 4 um) by up to 1.2 % at h = 2, where E_2 is small
        assert abs(errors[n].excitation - value) <= 0.02 * abs(value), n
    lines = [s.name for s in fr.sources if s.kind == "mesh" or round(s.factor) in
             (1, 22, 24, 45, 47)]
    expected = {s.name: abs(f) for s, f in zip(fr.sources, fr.mesh_force["G1-G2"][0])}
    runs = [_time_lines(box, fr, speed, c, damping, step) for step in (1e-5, 5e-6)]
    for name in lines:
        assert runs[0][name] == pytest.approx(expected[name], rel=0.02), name
        assert runs[0][name] == pytest.approx(runs[1][name], rel=0.01), name


def _time_lines(box, fr, speed, c, damping, step):
    """|mesh force G1-G2| of the time-domain run at every source's frequency (N)."""
    laws = {}
    for name in box.meshes:
        own = [s for s in fr.sources if s.mesh == name]
        z = box.meshes[name].gear_a.teeth
        terms = tuple((z, round(s.factor), s.excitation) for s in own if s.kind == "gear_error")
        laws[name] = MeshLaw(stiffness=fr.linearization.model.registry.meshes[name].stiffness,
                             mesh_frequency=own[0].factor * speed, damping=c,
                             ste_harmonics=tuple(s.excitation for s in own if s.kind == "mesh"),
                             error_terms=terms)
    revolution = 2 * math.pi / speed
    run = dm.simulate(box, duration=0.5 + 4 * revolution, step=step, discard=0.5,
                      progress=False, damping=damping,
                      options=BuildOptions(mesh_model="nonlinear", mesh_laws=laws))
    t, y = run.time, run.signals["G1-G2.force"]
    freqs = [s.factor * speed / (2 * math.pi) for s in fr.sources]
    basis = np.column_stack([np.ones_like(t)] + [f(2 * math.pi * q * t) for q in freqs
                                                 for f in (np.cos, np.sin)])
    w = np.sqrt(np.hanning(len(t)))
    coef = np.linalg.lstsq(basis * w[:, None], y * w, rcond=None)[0]
    return {s.name: abs(complex(coef[1 + 2 * i], -coef[2 + 2 * i]))
            for i, s in enumerate(fr.sources)}


def test_the_default_mesh_law_carries_the_deviation_terms():
    """`mesh_law_for` adds the gear-angle terms (carrier: its e = STE - F / k_t), so a
    plain `dm.simulate` of a gearbox with deviations is excited by them; ideal gears get none."""
    box = _with_errors(dm.examples.ev_two_stage(), G1=dm.GearErrors(eccentricity=10e-6))
    pair = box.meshes["G1-G2"]
    state = dm.linearize(box).model.state.meshes["G1-G2"]
    law = mesh_law_for(pair, state, harmonics=2)
    orders = {n for z, n, _ in law.error_terms if z == pair.gear_a.teeth}
    assert {1, 22, 24, 45, 47} <= orders
    phi = np.linspace(0, 2 * math.pi * pair.gear_a.teeth, 4001)   # one revolution of G1
    assert np.ptp(law.error_at(phi)) == pytest.approx(2 * 10e-6 * math.cos(
        pair.base_helix_angle), rel=0.01)                          # the flank's move, 2 e
    assert law.ste_at(0.3) == pytest.approx(mesh_law_for(
        dm.examples.ev_two_stage().meshes["G1-G2"], state, harmonics=2).ste_at(0.3)
        + law.error_at(0.3), rel=1e-12)
    assert mesh_law_for(dm.examples.ev_two_stage().meshes["G1-G2"], state,
                        harmonics=2).error_terms == ()
    with pytest.raises(dm.ModelError, match="error_terms"):
        MeshLaw(stiffness=1e8, mesh_frequency=1.0, error_terms=((0, 1, 1e-6),))
