"""Frequency-domain forced response: the one-degree-of-freedom reference, the time domain,
modal superposition against direct solves, critical speeds of the EV gearbox.

Reference: the linear torsional gear pair m_e x'' + c x' + k x = k e_h cos(h w t), x the
flank approach along the line of action, m_e = J1 J2 / (J1 r2^2 + J2 r1^2); its dynamic
mesh force k (x - e) + c x' has the amplitude |k X - k e + i w c X| with
X = k e / (k - m_e w^2 + i c w) (e.g. Ozguven & Houser, J. Sound Vib. 121 (1988) 383-411).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
from drivetrain_mbs.units import mm, deg, rpm
from test_gearbox import single_stage

NO_DAMPING = dict(shaft=0.0, bearing=dm.BearingDamping((0.0,) * 3, (0.0,) * 3))


def torsional_pair():
    """Two gears on short, stiff and light shafts: in torsion alone, one degree of freedom
    (the shaft stations add a torsional mode near 1 MHz)."""
    common = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
    g1 = dm.Gear("G1", 30, shaft="a", position=10 * mm, bore_diameter=40 * mm, **common)
    g2 = dm.Gear("G2", 50, shaft="b", position=10 * mm, bore_diameter=40 * mm, **common)
    pair = dm.GearPair(g1, g2)
    light = dm.Material("light", 1.4e12, 0.3, 100.0)
    seg = [dm.ShaftSegment(20 * mm, 40 * mm)]
    k = dm.ConstantStiffness(radial=1e9, axial=1e8, tilting=1e7)
    return dm.Gearbox(
        shafts=[dm.Shaft("a", seg, material=light),
                dm.Shaft("b", seg, origin=(pair.working_center_distance, 0, 0), material=light)],
        gears=[g1, g2], meshes=[pair],
        bearings=[dm.Bearing("B1", "a", 10 * mm, k), dm.Bearing("B2", "b", 10 * mm, k)],
        input_shaft="a", output_shaft="b")


def test_dynamic_factor_equals_the_one_degree_of_freedom_model():
    box = torsional_pair()
    options = BuildOptions(dofs="torsion", input_boundary="torque", output_boundary="torque",
                           input_position=10 * mm, output_position=10 * mm)
    c = 800.0
    speeds = np.linspace(500, 20_000, 60) * rpm
    result = dm.forced_response(box, torque=100.0, speeds=speeds, harmonics=2,
                                damping=dm.DampingSpec(mesh=c, **NO_DAMPING), options=options)
    model = result.linearization.model
    k = model.registry.meshes["G1-G2"].stiffness
    j = []
    for name in ("G1", "G2"):
        shaft = box.shafts[box.gears[name].shaft]
        j_shaft = shaft.material.density * sum(s.polar_moment * s.length for s in shaft.segments)
        j.append(box.gears[name].blank_mass_properties()[1] + j_shaft)
    r1, r2 = (box.gears[g].base_diameter / 2 for g in ("G1", "G2"))
    m_e = j[0] * j[1] / (j[0] * r2 ** 2 + j[1] * r1 ** 2)
    f_static = result.static_force["G1-G2"]
    total = np.full(len(speeds), f_static)
    for s in result.sources:
        w = s.factor * speeds
        x = k * s.excitation / (k - m_e * w ** 2 + 1j * c * w)
        total += np.abs(k * (x - s.excitation) + 1j * w * c * x)
    assert result.dynamic_factor["G1-G2"] == pytest.approx(total / f_static, rel=1e-6)
    assert f_static == pytest.approx(100.0 / r1, rel=1e-9)


def test_frequency_domain_agrees_with_the_time_domain_steady_state():
    """Same linear model, same damping: the mesh-force harmonics of a transient run at one
    speed equal the forced response within 2 %."""
    box = single_stage()
    speed, c = 3000 * rpm, 1500.0
    bearings = dm.BearingDamping.preset("D4")
    box = type(box)(**{**{f: getattr(box, f) for f in ("shafts", "gears", "meshes", "disks",
                                                         "input_shaft", "output_shaft")},
                       "bearings": [type(b)(b.name, b.shaft, b.position, b.stiffness, damping=bearings)
                                    for b in box.bearings.values()]})
    op = dm.OperatingPoint(speed, 60.0)
    fr = dm.forced_response(box, speeds=[speed], torque=60.0, harmonics=2,
                            damping=dm.DampingSpec(shaft=0.0, mesh=c, bearing=None))
    k = fr.linearization.model.registry.meshes["G1-G2"].stiffness
    e = tuple(s.excitation for s in fr.sources)
    w_m = fr.sources[0].factor * speed
    law = MeshLaw(stiffness=k, mesh_frequency=w_m, ste_harmonics=e, damping=c)
    model = build(box, op, BuildOptions(mesh_model="nonlinear", mesh_laws={"G1-G2": law}))
    run = model.integrate(0.25, 1e-5)
    keep = run.time > 0.15
    t, f = run.time[keep], run.mesh_forces["G1-G2"][keep]
    basis = np.column_stack([np.ones_like(t)] + [g(h * w_m * t) for h in (1, 2) for g in (np.cos, np.sin)])
    coef = np.linalg.lstsq(basis, f, rcond=None)[0]
    for h in (1, 2):
        measured = coef[2 * h - 1] - 1j * coef[2 * h]
        expected = fr.mesh_force["G1-G2"][0, h - 1]
        assert abs(measured) == pytest.approx(abs(expected), rel=0.02)


def test_modal_superposition_matches_direct_solves():
    box = dm.examples.ev_two_stage()
    lin = dm.linearize(box)
    speeds = np.linspace(100, 10_000, 12) * rpm
    direct = dm.forced_response(box, speeds=speeds, method="direct", linearization=lin)
    modal = dm.forced_response(box, speeds=speeds, n_modes=100, linearization=lin)
    for mesh in box.meshes:
        assert modal.dynamic_factor[mesh] == pytest.approx(direct.dynamic_factor[mesh], abs=1e-4)
    for name in box.bearings:
        assert modal.bearing_force_p2p[name] == pytest.approx(direct.bearing_force_p2p[name], rel=1e-2)


@pytest.fixture(scope="module")
def ev_undamped():
    speeds = np.linspace(100, 10_000, 200) * rpm
    return dm.forced_response(dm.examples.ev_two_stage(), speeds=speeds,
                              damping=dm.DampingSpec.none())


def test_undamped_peaks_sit_at_critical_speeds(ev_undamped):
    """Each of the largest peaks is excited at a natural frequency, within one sweep step."""
    step = ev_undamped.speeds[1] - ev_undamped.speeds[0]
    for mesh in ("G1-G2", "G3-G4"):
        for peak in ev_undamped.peaks(mesh, count=4):
            source = next(s for s in ev_undamped.sources if s.name == peak.source)
            assert abs(peak.frequency - peak.mode_frequency) <= source.factor * step / (2 * math.pi)


def test_damping_lowers_the_response_and_results_plot(ev_undamped):
    damped = dm.forced_response(dm.examples.ev_two_stage(), speeds=ev_undamped.speeds)
    for mesh in ("G1-G2", "G3-G4"):
        assert damped.dynamic_factor[mesh].max() < ev_undamped.dynamic_factor[mesh].max()
        assert np.all(damped.dynamic_factor[mesh] >= 1.0)
    for name in damped.bearing_force_p2p:
        assert damped.bearing_force_p2p[name].max() < ev_undamped.bearing_force_p2p[name].max()
    assert len(damped.plot().axes) == 2
    assert len(damped.plot_bearings().axes[0].lines) == 8


def test_engine_order_and_unbalance_sources():
    box = dm.examples.vehicle_3axis()
    speeds = np.linspace(800, 2500, 20) * rpm
    fr = dm.forced_response(box, speeds=speeds, unbalance={"clutch": 1e-4},
                            options=BuildOptions(input_boundary="torque", output_boundary="speed"),
                            stations=[("output", 0.1)])
    kinds = {s.kind for s in fr.sources}
    assert kinds == {"mesh", "engine", "unbalance"}
    engine = next(s for s in fr.sources if s.kind == "engine")
    assert engine.factor == 6.0
    unb = next(i for i, s in enumerate(fr.sources) if s.kind == "unbalance")
    # the unbalance force grows with the square of the speed: so does the low-speed response
    r = np.abs(fr.point_response[("output", 0.1)][:, unb, :3]).max(axis=1)
    assert r[-1] > r[0]
    with pytest.raises(dm.ModelError):
        dm.forced_response(box, speeds=speeds, unbalance={"nothing": 1.0})


def test_bad_input():
    box = dm.examples.ev_two_stage()
    with pytest.raises(dm.ModelError):
        dm.forced_response(box, speeds=None)
    with pytest.raises(dm.ModelError):
        dm.DampingSpec(shaft=1e-3 * 1e3)
    with pytest.raises(dm.ModelError):
        dm.DampingSpec(bearing="D7")


def test_damping_study_measures_and_table():
    box = dm.examples.ev_two_stage()
    speeds = np.linspace(100, 10_000, 60) * rpm
    study = dm.damping_study(box, torques=[80.0, 320.0], speeds=speeds)
    assert study.cases[0] == "undamped" and len(study.cases) == 12
    assert np.all(np.isinf(study.maximum[:, 0, :]))  # undamped resonances are unbounded
    assert np.all(study.maximum_grid <= study.maximum)  # resolved maxima contain the grid's
    for j, case in enumerate(study.cases[1:], start=1):
        assert np.allclose(study.measure(case), study.baseline - study.maximum[:, j, :])
    # the baseline is the undamped maximum on the article's 200-speed grid, not on this one
    article = dm.forced_response(box, torque=320.0, speeds=np.linspace(100, 10_000, 200) * rpm,
                                 damping=dm.DampingSpec.none(), resolve=False)
    assert study.baseline[1, 0] == pytest.approx(article.maximum_grid["G1-G2"], rel=1e-6)
    rows = study.table_rows(320.0)
    assert len(rows) == 11 * 2 and rows[-1][0] == "combined"
    for case, mesh, ref, val, grid, rpm_peak, red, pct in rows:
        assert red == pytest.approx(ref - val, abs=1e-3) and pct == pytest.approx(100 * red / ref, abs=0.02)
        assert grid <= val + 1e-4 and 100 <= rpm_peak <= 10_000
    markdown = study.to_markdown(320.0)
    assert markdown.splitlines()[0].startswith("| damping | gear pair |")
    assert study.plot_measure("bearing").axes[0].get_xlabel() == "input torque (N m)"
    with pytest.raises(dm.ModelError):
        study.measure("magic")
