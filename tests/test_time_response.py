"""`dm.simulate`: time-domain runs against the frequency domain and the static analysis,
step convergence, spectra at the excitation frequencies, run-ups, files and comparisons.

References: the frequency-domain forced response of the same linear model (issue 7,
itself checked against the one-degree-of-freedom gear pair of Ozguven & Houser, J. Sound
Vib. 121 (1988) 383-411); the static analysis (in a steady periodic state the mean of
every bearing and mesh force equals the static load, as the mean accelerations vanish).
"""

import json

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
from drivetrain_mbs.units import rpm
from test_gearbox import single_stage


@pytest.fixture(scope="module")
def ev_run():
    """The EV axle at its operating point: potential-energy mesh stiffness and Table 2
    microgeometry drive the meshes; start-up transient discarded."""
    box = dm.examples.ev_two_stage()
    return box, dm.simulate(box, duration=0.09, step=1e-5, discard=0.03, progress=False)


@pytest.fixture(scope="module")
def vehicle_run():
    """The housing-coupling paper's gearbox in 4th gear (engine order 6 at 200 Hz)."""
    box = dm.examples.vehicle_3axis()
    return box, dm.simulate(box, duration=0.1, step=2e-5, discard=0.04, progress=False)


def _damped_single_stage():
    box = single_stage()
    damping = dm.BearingDamping.preset("D4")
    bearings = [dm.Bearing(b.name, b.shaft, b.position, b.stiffness, damping=damping)
                for b in box.bearings.values()]
    return dm.Gearbox(shafts=list(box.shafts.values()), gears=list(box.gears.values()),
                      meshes=list(box.meshes.values()), bearings=bearings,
                      input_shaft="in", output_shaft="out")


def test_linear_steady_state_equals_the_frequency_domain_response():
    """Constant mesh stiffness with transmission-error harmonics is the linear model of
    the forced response: the mesh-force harmonics agree within 2 % (issue 8 acceptance)."""
    box, speed, c = _damped_single_stage(), 3000 * rpm, 1500.0
    fr = dm.forced_response(box, speeds=[speed], torque=60.0, harmonics=2,
                            damping=dm.DampingSpec(shaft=0.0, mesh=c, bearing=None))
    k = fr.linearization.model.registry.meshes["G1-G2"].stiffness
    w_m = fr.sources[0].factor * speed
    law = MeshLaw(stiffness=k, mesh_frequency=w_m, damping=c,
                  ste_harmonics=tuple(s.excitation for s in fr.sources))
    run = dm.simulate(box, dm.OperatingPoint(speed, 60.0), duration=0.25, step=1e-5,
                      discard=0.15, progress=False,
                      options=BuildOptions(mesh_model="nonlinear", mesh_laws={"G1-G2": law}))
    for h in (1, 2):
        measured = run.harmonic("G1-G2.force", h * w_m / (2 * np.pi))
        assert abs(measured) == pytest.approx(abs(fr.mesh_force["G1-G2"][0, h - 1]), rel=0.02)


def test_halving_the_step_changes_the_dynamic_mesh_force_by_less_than_one_percent(
        vehicle_run, ev_run):
    """Issue 8 acceptance at the benchmark step (2e-5 s) on the vehicle gearbox, whose mesh
    forces are dominated by the engine order; on the EV axle, excited at its mesh
    frequencies up to the 8th harmonic (8.4 kHz), from 1e-5 s (at 2e-5 s the mesh
    harmonics change by 1.3 %: second-order convergence, measured 2.2/0.57/0.14 % for
    4e-5/2e-5/1e-5 s).

    The vehicle's gear bending accelerations converge more slowly: the change of their
    RMS from 2e-5 to 1e-5 s is bounded at 8 %. Measured on this rigid-housing run:
    -5.7/-6.7/+2.3/-0.1 % for gears A/B/C/E, the same as over the housing study's 0.3 s
    runs, where the flexible housing's gear E moves most (+7.2 %) and a further halving to
    5e-6 s moves every gear by <= 1.9 % (benchmarks/housing_step_convergence.py;
    docs/housing_coupling.md, "Step convergence")."""
    for (box, run), step in ((vehicle_run, 2e-5), (ev_run, 1e-5)):
        assert run.info["step"] == step
        fine = dm.simulate(box, duration=run.info["duration"], step=step / 2,
                           discard=run.info["discarded"], progress=False)
        if box.name == "vehicle_3axis":
            for gear in "ABCE":
                name = f"{gear}.bending_acceleration"
                assert fine.rms(name) == pytest.approx(run.rms(name), rel=0.08), name
        for mesh, f_m in run.info["mesh_frequencies"].items():
            name = f"{mesh}.force"
            assert fine.rms(name) == pytest.approx(run.rms(name), rel=0.01), (box.name, mesh)
            assert fine.peak_to_peak(name) == pytest.approx(run.peak_to_peak(name), rel=0.01)
            # the engine order carries the vehicle's dynamic mesh force; the EV's, the mesh
            # harmonics (the vehicle's mesh lines are ~15 N beside 2 kN of engine order)
            lines = (200.0,) if box.name == "vehicle_3axis" else (f_m, 2 * f_m)
            for f in lines:
                a, b = (abs(r.harmonic(name, f)) for r in (run, fine))
                assert b == pytest.approx(a, rel=0.01), (box.name, mesh, f)


def _is_line_at(spectrum, frequency):
    """The largest line within five lines of a frequency is within one line of it and
    stands out of its neighbourhood (three times the median there)."""
    near = np.abs(spectrum.frequency - frequency) <= 5 * spectrum.resolution
    i = np.flatnonzero(near)[np.argmax(spectrum.amplitude[near])]
    top = spectrum.amplitude[i]
    return (abs(spectrum.frequency[i] - frequency) <= spectrum.resolution
            and top > 3 * np.median(spectrum.amplitude[near]))


def test_mesh_frequencies_appear_within_one_line(ev_run):
    _, run = ev_run
    for mesh, f_m in run.info["mesh_frequencies"].items():
        assert _is_line_at(run.spectrum(f"{mesh}.force"), f_m), mesh
    assert _is_line_at(run.spectrum("G1.bending_acceleration"), run.info["mesh_frequencies"]["G1-G2"])


def test_engine_order_and_mesh_frequencies_of_the_vehicle_gearbox(vehicle_run):
    """The housing-coupling paper's spectra: the engine order at 200 Hz and the mesh
    frequencies near 1,100 and 1,130 Hz, in bending, torsion and bearing forces."""
    _, run = vehicle_run
    assert run.info["engine_orders"] == [6.0]
    for name in ("A.bending_acceleration", "B.speed_fluctuation", "B5.force", "A-B.force"):
        assert _is_line_at(run.spectrum(name), 200.0), name
    assert _is_line_at(run.spectrum("A-B.force"), 1100.0)
    assert _is_line_at(run.spectrum("E.bending_acceleration"), 1129.7)
    order = run.order_spectrum("A-B.force")
    assert order.peak(6.0, order.resolution)[0] == pytest.approx(6.0, abs=order.resolution)
    assert abs(run.mean("B.speed_fluctuation")) < 1e-9


def test_mean_loads_equal_the_static_analysis(ev_run):
    box, run = ev_run
    static = dm.static(box)
    for name, load in static.bearings.items():
        mean = np.array([run.mean(f"{name}.force.{a}") for a in "xyz"])
        assert np.linalg.norm(mean - load.force) < 5e-3 * np.linalg.norm(load.force), name
    for name, load in static.meshes.items():
        assert run.mean(f"{name}.force") == pytest.approx(load.force, rel=1e-3)


def test_component_access_statistics_and_summary(ev_run):
    _, run = ev_run
    g1 = run["G1"]
    assert g1.acceleration.shape == (len(run.time), 3)
    assert run["B3"].force.shape == (len(run.time), 3)
    assert run.max("B3.force") == pytest.approx(np.max(run.signals["B3.force.radial"]))
    x = run.signals["G1-G2.force"]
    assert run.rms("G1-G2.force") == pytest.approx(np.std(x))
    assert run.peak_to_peak("G1-G2.force") == pytest.approx(x.max() - x.min())
    assert run.time[0] >= 0.03 and run.info["discarded"] == 0.03
    assert "G1-G2.force" in run.summary() and run.units["G1-G2.force"] == "N"
    with pytest.raises(KeyError):
        run["nothing"]
    with pytest.raises(dm.ModelError, match="unknown signal"):
        run.rms("G9.force")


def test_save_and_load_round_trip(ev_run, tmp_path):
    _, run = ev_run
    run.save(tmp_path / "run")
    back = dm.TimeResponse.load(tmp_path / "run.npz")
    assert back.signals.keys() == run.signals.keys()
    for name in run.signals:
        np.testing.assert_array_equal(back.signals[name], run.signals[name])
    np.testing.assert_array_equal(back.time, run.time)
    assert back.info == json.loads(json.dumps(run.info)) and back.units == run.units
    meta = json.loads((tmp_path / "run.json").read_text())
    meta["schema_version"] = 99
    (tmp_path / "run.json").write_text(json.dumps(meta))
    with pytest.raises(dm.ModelError, match="schema"):
        dm.TimeResponse.load(tmp_path / "run")
    with pytest.raises(dm.ModelError, match="cannot read"):
        dm.TimeResponse.load(tmp_path / "missing")


def test_compare_tabulates_max_and_rms_changes(ev_run, tmp_path):
    _, run = ev_run
    scaled = dm.TimeResponse(run.time, {n: 1.2 * x for n, x in run.signals.items()}, run.units,
                             run.input_speed, run.input_angle, run.info)
    table = dm.compare(run, scaled, labels=("rigid", "scaled"))
    for row in table.rows:
        if row[2] > 0:
            assert row[4] == pytest.approx(20.0) and row[7] == pytest.approx(20.0)
    assert "RMS change %" in table.table() and table.to_markdown().count("\n") == len(table.rows) + 2
    table.to_csv(tmp_path / "t.csv")
    assert (tmp_path / "t.csv").read_text().count("\n") == len(table.rows) + 1
    fig = table.plot_spectra(["G1-G2.force", "B3.force"])
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 2


def test_run_up_waterfall_follows_the_mesh_order():
    box = single_stage()
    law_box = dm.simulate(box, dm.OperatingPoint(1500 * rpm, 60.0), duration=0.4, step=5e-5,
                          ramp_to=3000 * rpm, progress=False)
    assert law_box.input_speed[-1] == pytest.approx(3000 * rpm, rel=1e-3)
    fall = law_box.waterfall("G1.speed_fluctuation", slices=8)
    assert np.all(np.diff(fall.speed) > 0)
    fig = fall.plot(orders=[("mesh", 20 / (2 * np.pi))])
    assert fig.axes


def test_progress_bar_and_plots(capsys):
    run = dm.simulate(single_stage(), dm.OperatingPoint(1000 * rpm, 50.0), duration=0.005,
                      step=5e-5, progress=True)
    assert "100.0 %" in capsys.readouterr().err
    assert len(run.plot().axes) == 1
    assert len(run.plot(["G1-G2.force", "G1.speed_fluctuation"], spectrum=True).axes) == 2


def test_bad_input():
    box = single_stage()
    op = dm.OperatingPoint(1000 * rpm, 50.0)
    with pytest.raises(dm.ModelError, match="duration"):
        dm.simulate(box, op, duration=-1.0)
    with pytest.raises(dm.ModelError, match="step"):
        dm.simulate(box, op, duration=0.01, step=0.1)
    with pytest.raises(dm.ModelError, match="operating"):
        dm.simulate(box, duration=0.01)
    with pytest.raises(dm.ModelError, match="discard"):
        dm.simulate(box, op, duration=0.01, discard=0.02, progress=False)
    engine = dm.OperatingPoint(1000 * rpm, 50.0, dm.EngineExcitation((2.0,), (10.0,)))
    with pytest.raises(dm.ModelError, match="input_boundary"):
        dm.simulate(box, engine, duration=0.01, options=BuildOptions(mesh_model="nonlinear"))


def test_stations_and_automatic_discard():
    """A probe at a gear's station moves about the gear's static displacement; 'auto'
    discards the start-up up to the detected steady state."""
    box = dm.examples.ev_two_stage()
    g1 = box.gears["G1"]
    run = dm.simulate(box, duration=0.12, step=2e-5, stations=[("input", g1.position)],
                      discard="auto", progress=False)
    assert 0.0 < run.info["discarded"] == run.info["steady_from"] < 0.12
    assert run.time[0] == pytest.approx(run.info["discarded"], abs=2e-5)
    static = dm.static(box).gears["G1"].displacement
    name = f"probe:input@{g1.position * 1e3:g}.u"
    mean = np.array([run.mean(f"{name}.{a}") for a in "xyz"])
    assert np.linalg.norm(mean - static) < 0.01 * np.linalg.norm(static)
    assert run.units[f"{name}.x"] == "m"
