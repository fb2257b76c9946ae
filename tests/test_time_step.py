"""The time step of time-domain runs (`drivetrain_mbs.analyses.time_step`).

References: the generalized-alpha steady state of a harmonically driven oscillator
is the continuous one at the shifted frequency f (1 + eps) (derived in the module;
checked here against Exudyn's own integrator to 1e-3, and eps against the closed
form of the trapezoidal rule, rho_inf = 1: eps = tan(Omega/2) / (Omega/2) - 1);
the automatic step of vehicle_3axis against a run at half of it (the acceptance
of issue 15: gear bending and housing-point acceleration RMS within 2 %).
"""

import math
import warnings

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.time_step import (PERIOD_ERROR, content_frequency,
                                               frequency_error, resolving_step)
from drivetrain_mbs.exudyn_model import BuildOptions, build

RPM = math.pi / 30.0


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


def test_frequency_error_is_the_trapezoidal_closed_form_at_unit_spectral_radius():
    omega = np.linspace(0.05, 1.5, 30)
    exact = np.tan(omega / 2) / (omega / 2) - 1.0
    assert np.allclose(frequency_error(omega, 1.0), exact, rtol=1e-9, atol=0.0)
    # rho_inf = 0.9 stays within 2 % of it (the method is second order, Omega^2 / 12)
    assert np.allclose(frequency_error(omega, 0.9), exact, rtol=0.02, atol=0.0)
    h = resolving_step(1000.0)
    assert frequency_error(2 * math.pi * 1000.0 * h, 0.9) == pytest.approx(PERIOD_ERROR, 1e-6)


def _driven_oscillator(frequency: float, step: float, spectral_radius: float = 0.9):
    """Steady amplitudes of x and its acceleration of m x'' + c x' + k x = cos(w t) (Exudyn)."""
    import exudyn as exu
    import exudyn.itemInterface as ii
    m, k = 1.0, (2 * math.pi * 100.0) ** 2
    c = 2 * 0.05 * math.sqrt(k * m)
    w = 2 * math.pi * frequency
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node = mbs.AddNode(ii.Node1D(referenceCoordinates=[0.0]))
    mbs.AddObject(ii.Mass1D(mass=m, nodeNumber=node))
    marker = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    ground = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=mbs.AddNode(ii.NodePointGround()),
                                                   coordinate=0))
    mbs.AddObject(ii.CoordinateSpringDamper(markerNumbers=[ground, marker], stiffness=k,
                                            damping=c))
    mbs.AddLoad(ii.LoadCoordinate(markerNumber=marker, load=0.0,
                                  loadUserFunction=lambda mbs, t, load: math.cos(w * t)))
    out = exu.OutputVariableType
    sensors = [mbs.AddSensor(ii.SensorNode(nodeNumber=node, storeInternal=True,
                                           outputVariableType=kind))
               for kind in (out.Coordinates, out.Coordinates_tt)]
    mbs.Assemble()
    ss = exu.SimulationSettings()
    n = int(round(0.6 / step))
    ss.timeIntegration.numberOfSteps, ss.timeIntegration.endTime = n, n * step
    ss.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    ss.timeIntegration.verboseMode = 0
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = step
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        mbs.SolveDynamic(ss)
    amplitudes = []
    for sensor in sensors:
        data = mbs.GetSensorStoredData(sensor)
        t, x = data[data[:, 0] > 0.4, 0], data[data[:, 0] > 0.4, 1]   # start-up decayed
        basis = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
        coef = np.linalg.lstsq(basis, x, rcond=None)[0]
        amplitudes.append(math.hypot(coef[1], coef[2]))
    return amplitudes, (k, c, m)


@pytest.mark.parametrize("frequency, samples", [(80.0, 8), (150.0, 12), (300.0, 6)])
def test_exudyn_steady_state_is_the_response_at_the_shifted_frequency(frequency, samples):
    """Below, near and above the 100 Hz resonance at 6-12 samples per period: Exudyn's
    amplitudes of x and of the recorded acceleration are those of the continuous model
    at f (1 + eps) (to 1e-3), not those at f (off by 3-25 %)."""
    (x, a), (k, c, m) = _driven_oscillator(frequency, 1.0 / (samples * frequency))
    w = 2 * math.pi * frequency
    shifted = w * (1 + frequency_error(2 * math.pi / samples))

    def amplitude(omega):
        return 1.0 / abs(k - m * omega ** 2 + 1j * c * omega)

    assert x == pytest.approx(amplitude(shifted), rel=1e-3)
    assert a == pytest.approx(shifted ** 2 * amplitude(shifted), rel=1e-3)
    assert abs(x / amplitude(w) - 1) > 0.03


def test_content_frequency_follows_mesh_harmonics_run_up_and_band(vehicle):
    model = build(vehicle, vehicle.operating, BuildOptions(mesh_model="nonlinear"))
    mesh = max(m.mesh_frequency for m in vehicle.operating_state().meshes.values())
    f, what = content_frequency(model)
    assert f == pytest.approx(8 * mesh, rel=1e-9) and what == "mesh C-E harmonic 8"
    assert content_frequency(model, speed_factor=1.5)[0] == pytest.approx(12 * mesh, rel=1e-9)
    assert content_frequency(model, band=20e3) == (20e3, "band")
    linear = build(vehicle, vehicle.operating, BuildOptions(mesh_model="linear"))
    assert content_frequency(linear)[0] == pytest.approx(mesh, rel=1e-9)   # no harmonics act


def _accelerations(run):
    return [n for n in run.signals if n.endswith(".bending_acceleration")
            or (n.startswith("housing:") and n.endswith(".acceleration"))]


@pytest.mark.parametrize("housing", [None, "flexible"])
def test_auto_step_of_the_vehicle_is_within_2_percent_of_half_of_it(vehicle, housing):
    """Issue 15's acceptance: every gear's bending and (flexible housing) every housing
    point's acceleration RMS within 2 % of a run at half the step (measured: bending 0.2 %
    rigid, 0.3 % flexible, housing points 0.8 % (rib_right); at the old default 2e-5 s up
    to 7 % and 17 %)."""
    run = dm.simulate(vehicle, duration=0.05, housing=housing, progress=False)
    assert run.info["step_source"] == "auto"
    half = dm.simulate(vehicle, duration=0.05, step=run.info["step"] / 2, housing=housing,
                       progress=False)
    names = _accelerations(run)
    assert len(names) == (4 if housing is None else 9)
    for name in names:
        assert run.rms(name) == pytest.approx(half.rms(name), rel=0.02), name


def test_a_coarse_user_step_warns_naming_step_frequency_and_resolving_step(vehicle):
    """A 1 ms step at 15,000 rpm (the issue's example) and the old default 2e-5 s warn;
    the resolving step does not."""
    fast = dm.OperatingPoint(15000 * RPM, 100.0)
    model = build(vehicle, fast, BuildOptions(mesh_model="nonlinear"))
    f, _ = content_frequency(model)
    fine = resolving_step(f)
    with pytest.warns(dm.ResolutionWarning) as caught:
        dm.simulate(vehicle, fast, duration=0.01, step=1e-3, progress=False)
    text = str(caught[0].message)
    assert "1e-03 s" in text or "0.001 s" in text
    assert f"{f:.0f} Hz" in text and f"{fine:.3g} s" in text
    with warnings.catch_warnings():
        warnings.simplefilter("error", dm.ResolutionWarning)
        run = dm.simulate(vehicle, fast, duration=0.001, step=0.95 * fine, progress=False)
    assert run.info["step_source"] == "user"
    assert run.info["step_frequency_error"] < PERIOD_ERROR
    with pytest.warns(dm.ResolutionWarning, match="under-resolves"):
        dm.simulate(vehicle, duration=0.001, step=2e-5, progress=False)


def test_step_convergence_is_large_for_a_coarse_step_and_small_for_the_auto_step(vehicle,
                                                                                tmp_path):
    with pytest.warns(dm.ResolutionWarning):
        coarse = dm.simulate(vehicle, duration=0.02, step=2e-5, progress=False, check_step=True)
    auto = dm.simulate(vehicle, duration=0.02, progress=False, check_step=True, discard=0.01)
    c, a = coarse.step_convergence(), auto.step_convergence()
    assert c.names == a.names and len(c.names) == 4 and c.window == a.window == 0.02
    assert abs(c.largest()[1]) > 0.04          # measured 8.4 % (B), the run 7 % off
    assert abs(a.largest()[1]) < 0.01          # measured 0.3 %
    # the rerun is the simulate of half the step over the window, its RMS from t = 0
    half = dm.simulate(vehicle, duration=0.02, step=auto.info["step"] / 2, progress=False)
    assert a.rms_half == pytest.approx([half.rms(n) for n in a.names], rel=1e-3)  # Newton tol.
    assert "step convergence" in a.summary() and a.names[0] in a.summary()
    auto.save(tmp_path / "run")
    loaded = dm.TimeResponse.load(tmp_path / "run")
    assert loaded.step_convergence() == a
    assert "largest estimated acceleration-RMS error" in loaded.describe()


def test_describe_names_step_boundaries_and_bearing_forms():
    """The EV axle with rolling bearings: the auto form per bearing and its error."""
    rolling = dm.examples.ev_two_stage(rolling=True)
    run = dm.simulate(rolling, duration=0.001, progress=False)
    text = run.describe()
    info = run.info
    assert info["bearing_law_choice"] and info["input_boundary"] == "speed"
    name, choice = next(iter(info["bearing_law_choice"].items()))
    assert f"{name} {choice['law']}" in text and "(auto) for" in text
    assert f"{info['step_frequency']:.0f} Hz" in text and "input speed, output torque" in text
    assert "not estimated" in text
