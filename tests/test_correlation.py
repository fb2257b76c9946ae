"""Test correlation: signal pairs (the housing-coupling paper's Table 4), MAC, paired modes.

The acceptance case of issue 19: a synthetic "measurement" of the EV housing (its
stiffness raised 6 %, measured with sensor noise, channels under the test's own
names) correlated against the nominal model. What the test constructed, and so
what `correlate` and `compare_modes` must report:

- frequency shift of every mode: K -> 1.06 K scales each eigenfrequency by
  sqrt(1.06) exactly: +2.956 %;
- MAC of each pair: measured shapes = model shapes + a perturbation orthogonal
  to them of relative size eps, so MAC = 1 / (1 + eps^2) exactly;
- RMS error of each channel: measured = clean response of the stiff housing plus
  Gaussian noise of a known standard deviation sigma, so RMS_measured =
  sqrt(RMS_clean^2 + sigma^2) up to the sample noise (~1/sqrt(n) relative, 0.3 %
  for n = 2^17 samples; tolerance 0.5 percentage points).
"""

import dataclasses
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

import drivetrain_mbs as dm
import housing_models
from drivetrain_mbs.analyses.time_response import TimeResponse
from drivetrain_mbs.exchange import read_signals_uff, write_signals_uff
from drivetrain_mbs.correlation import compare_modes, correlate, estimate_frf, mac
from drivetrain_mbs.errors import ModelError
from housing_integration import respond

matplotlib.use("Agg")

FS = 25_600.0
N = 2 ** 17
STIFFENING = 1.06
EPS = 0.2
POINTS = ("top_middle", "bottom_middle", "right_middle", "rib_right", "seat_B8")


def _run(signals, units, fs=FS, angle=None):
    n = len(next(iter(signals.values())))
    t = np.arange(n) / fs
    angle = np.zeros(n) if angle is None else angle
    return TimeResponse(t, signals, units, np.gradient(angle, t), angle)


def _accelerations(housing, force):
    load = housing.interfaces["B1"].rows.T @ np.array([1.0, 0, 0, 0, 0, 0])
    rows = np.array([housing.measuring_points[p].rows[2] for p in POINTS])   # z
    return respond(housing, load, force, rows, FS, output="acceleration")


@pytest.fixture(scope="module")
def synthetic_test():
    nominal = housing_models.catalog.load("ev_two_stage")
    stiff = dataclasses.replace(nominal, stiffness=STIFFENING * nominal.stiffness)
    rng = np.random.default_rng(11)
    force = rng.standard_normal(N)
    model = _accelerations(nominal, force)
    clean = _accelerations(stiff, force)
    sigma = 0.3 * clean.std(axis=1)                    # sensor noise, 30 % of the RMS
    measured = clean + sigma[:, None] * rng.standard_normal(clean.shape)
    sim = _run({"B1.force.x": force} | {f"housing:{p}.acceleration": a
                                        for p, a in zip(POINTS, model)},
               {"B1.force.x": "N"} | {f"housing:{p}.acceleration": "m/s^2" for p in POINTS})
    meas = _run({"shaker": force} | {f"acc{k + 1}:+Z": a for k, a in enumerate(measured)},
                {"shaker": "N"} | {f"acc{k + 1}:+Z": "m/s^2" for k in range(len(POINTS))})
    expected_rms = np.sqrt(clean.std(axis=1) ** 2 + sigma ** 2)
    return SimpleNamespace(nominal=nominal, stiff=stiff, sim=sim, meas=meas,
                           model_rms=model.std(axis=1), expected_rms=expected_rms)


def test_table4_rms_errors_of_the_synthetic_measurement(synthetic_test):
    s = synthetic_test
    pairs = {f"housing:{p}.acceleration": f"acc{k + 1}:+Z" for k, p in enumerate(POINTS)}
    result = correlate(s.sim, s.meas, pairs=pairs, labels=("model", "test"))
    arrays = result.to_arrays()
    expected_error = 100 * (s.model_rms - s.expected_rms) / s.expected_rms
    np.testing.assert_allclose(arrays.data["rms_simulated"][1], s.model_rms, rtol=1e-12)
    np.testing.assert_allclose(arrays.data["rms_error"][1], expected_error, atol=0.5)
    assert [p.measured for p in result.pairs] == list(pairs.values())
    assert all(p.unit == "m/s^2" for p in result.pairs)
    text = result.table()
    assert "RMS error %" in text and "acc5:+Z" in text and "housing:seat_B8.acceleration" in text
    fig = result.plot(domain="spectrum")
    assert len(fig.axes) == len(POINTS) and len(fig.axes[0].lines) == 2


def test_frequency_shift_seen_in_the_measured_frf_peak(synthetic_test):
    """The largest FRF peak (100-1200 Hz) moves up by the factor sqrt(1.06), within two lines."""
    s = synthetic_test
    sim = estimate_frf(s.sim, "B1.force.x", ["housing:top_middle.acceleration"],
                       segment_length=16384)
    meas = estimate_frf(s.meas, "shaker", ["acc1:+Z"], segment_length=16384)
    band = (sim.frequency > 100.0) & (sim.frequency < 1200.0)

    def peak(est):
        return est.frequency[band][np.argmax(np.abs(est.h1[0][band]))]

    f_model = peak(sim)
    assert np.min(np.abs(s.nominal.eigenfrequencies(20) - f_model)) < 2 * sim.resolution
    assert peak(meas) == pytest.approx(np.sqrt(STIFFENING) * f_model, abs=2 * sim.resolution)


def _restricted_modes(housing, count):
    """Mode shapes at the bore coordinates and the measuring points (x, y, z), labelled."""
    import scipy.linalg as la
    w2, phi = la.eigh(housing.stiffness, housing.mass, subset_by_index=[0, count - 1])
    rows = [housing.interfaces[b].rows[:3] for b in housing.bores]
    rows += [housing.measuring_points[p].rows for p in POINTS]
    dofs = [f"{b}:{a}" for b in housing.bores for a in "xyz"]
    dofs += [f"{p}:{a}" for p in POINTS for a in "xyz"]
    return np.sqrt(w2) / (2 * np.pi), np.vstack(rows) @ phi, dofs


def test_frequency_shifts_and_mac_of_the_synthetic_measurement(synthetic_test):
    s = synthetic_test
    count = 8
    f_model, shapes, dofs = _restricted_modes(s.nominal, count)
    f_test, test_shapes, _ = _restricted_modes(s.stiff, count)
    rng = np.random.default_rng(5)
    order = rng.permutation(len(dofs))[: len(dofs) - 6]   # the test misses six channels
    test_shapes = test_shapes[order]
    for j in range(count):     # a perturbation orthogonal to the shape, |n| = eps |phi|
        noise = rng.standard_normal(len(order))
        phi = test_shapes[:, j]
        noise -= phi * (phi @ noise) / (phi @ phi)
        test_shapes[:, j] = phi + EPS * np.linalg.norm(phi) * noise / np.linalg.norm(noise)
    measured = SimpleNamespace(frequencies=f_test, shapes=test_shapes,
                               dof_labels=[dofs[i] for i in order])
    model = SimpleNamespace(frequencies=f_model, shapes=shapes, dof_labels=dofs)
    result = compare_modes(model, measured, labels=("model", "test"))
    arrays = result.to_arrays()
    np.testing.assert_array_equal(arrays.data["paired_index"][1], np.arange(count))
    np.testing.assert_allclose(arrays.data["frequency_shift"][1], 100 * (np.sqrt(STIFFENING) - 1),
                               rtol=1e-9)
    np.testing.assert_allclose(np.diag(arrays.data["mac"][1]), 1 / (1 + EPS ** 2), rtol=1e-9)
    assert len(result.dof_labels) == len(dofs) - 6
    assert "+2.96" in result.table()
    assert len(result.plot().axes) == 2           # the map and its colour bar


def test_mac_of_known_angles_and_complex_scaling():
    """MAC(a, cos t a + sin t b) = cos^2 t for orthonormal a, b (Allemang 2003, eq. 1);
    a complex factor changes nothing."""
    a, b = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    angles = np.array([0.0, 0.3, 1.0, np.pi / 2])
    others = np.column_stack([np.cos(t) * a + np.sin(t) * b for t in angles])
    np.testing.assert_allclose(mac(a, others)[0], np.cos(angles) ** 2, atol=1e-15)
    shape = np.array([1.0 + 2.0j, -0.5j, 3.0])
    assert mac(shape, (2.0 - 1.5j) * shape)[0, 0] == pytest.approx(1.0, rel=1e-14)


def test_two_models_modal_results_compare():
    """A `ModalResult` is a mode set as it is (no labels: rows matched by position):
    the EV axle's modes against themselves give MAC = 1 and no shift."""
    box = dm.examples.ev_two_stage()
    plain = dm.modal(box, gyroscopic=False, max_frequency=2000.0)
    same = compare_modes(plain, plain)
    np.testing.assert_allclose(np.diag(same.mac), 1.0, rtol=1e-12)
    assert np.all(np.abs(same.to_arrays().data["frequency_shift"][1]) == 0.0)


def test_signal_pairs_of_known_sines_and_order_spectra():
    """Sines of amplitude 1.1 (model) and 1.0 (test, other rate): RMS = A / sqrt 2,
    maximum = A, both errors +10 %; order spectrum peaks at order 3."""
    omega = 2 * np.pi * 25.0
    t1, t2 = np.arange(20_000) / 10_000.0, np.arange(16_000) / 8_000.0
    sim = _run({"x": 1.1 * np.sin(3 * omega * t1)}, {"x": "m"}, 10_000.0, omega * t1)
    meas = _run({"ch": np.sin(3 * omega * t2)}, {"ch": "m"}, 8_000.0, omega * t2)
    pair = correlate(sim, meas, pairs=[("x", "ch")]).pairs[0]
    # the common window (0 to 1.999875 s) cuts the model's last sample: 1e-4 tolerance
    assert pair.rms_simulated == pytest.approx(1.1 / np.sqrt(2), rel=1e-4)
    assert pair.max_measured == pytest.approx(1.0, rel=1e-3)
    assert pair.rms_error == pytest.approx(10.0, abs=0.01)
    assert pair.max_error == pytest.approx(10.0, abs=0.2)
    fig = correlate(sim, meas, pairs=[("x", "ch")]).plot(domain="orders")
    orders, amplitude = fig.axes[0].lines[1].get_data()
    assert orders[np.argmax(amplitude)] == pytest.approx(3.0, abs=0.05)


def test_run_up_order_spectra_of_both_sides():
    """A run-up 600 -> 3000 rpm with the 23rd order (a mesh order) of amplitude 2 (model)
    and 1 (test): the order spectra peak at order 23 with the amplitude ratio 2, while
    the frequency spectrum spreads over 230-1150 Hz."""
    fs, duration = 20_000.0, 4.0
    t = np.arange(int(fs * duration)) / fs
    speed = 2 * np.pi * (10.0 + 40.0 * t / duration)                 # rad/s
    angle = 2 * np.pi * (10.0 * t + 20.0 * t ** 2 / duration)        # its integral
    sim = _run({"a": 2.0 * np.sin(23 * angle)}, {"a": "m/s^2"}, fs, angle)
    meas = _run({"b": np.sin(23 * angle)}, {"b": "m/s^2"}, fs, angle)
    assert np.allclose(sim.input_speed[1:-1], speed[1:-1], rtol=1e-6)
    fig = correlate(sim, meas, pairs={"a": "b"}).plot(domain="orders")
    (o_sim, a_sim), (o_meas, a_meas) = (line.get_data() for line in fig.axes[0].lines)
    assert o_sim[np.argmax(a_sim)] == pytest.approx(23.0, abs=0.05)
    assert np.max(a_sim) == pytest.approx(2.0, rel=0.02)  # 120 revolutions: order 23 is on a line
    assert np.max(a_sim) / np.max(a_meas) == pytest.approx(2.0, rel=1e-9)
    spectrum = correlate(sim, meas, pairs={"a": "b"}).plot(domain="spectrum")
    f, amp = spectrum.axes[0].lines[0].get_data()
    assert np.max(amp) < 0.1 * np.max(a_sim)      # smeared over the sweep


def test_bad_input_names_the_field():
    run = _run({"x": np.ones(8)}, {"x": "m"})
    other = _run({"x": np.ones(8)}, {"x": "N"})
    cases = [(lambda: correlate(run, other, pairs=["x"]), "pairs.x"),
             (lambda: correlate(run, run, pairs=["y"]), "pairs"),
             (lambda: correlate(run, run, pairs=[]), "pairs"),
             (lambda: correlate(run, object(), pairs=["x"]), "measured"),
             (lambda: correlate(run, run, pairs=["x"], window=(1.0, 0.0)), "window"),
             (lambda: correlate(run, _run({"x": np.full(8, np.nan)}, {"x": "m"}), pairs=["x"]),
              "pairs.x"),
             (lambda: compare_modes(SimpleNamespace(frequencies=[1.0], shapes=np.ones((2, 1))),
                                    SimpleNamespace(frequencies=[1.0], shapes=np.ones((3, 1)))),
              "other.dof_labels"),
             (lambda: mac(np.zeros(3), np.ones(3)), "shapes_a")]
    for call, path in cases:
        with pytest.raises(ModelError) as err:
            call()
        assert err.value.path == path


def test_the_synthetic_measurement_read_from_a_universal_file(synthetic_test, tmp_path):
    """The same Table 4 when the test 'measurement' comes as a UFF 58 file (pyuff)."""
    s = synthetic_test
    path = tmp_path / "bench.uff"
    write_signals_uff(path, s.meas)
    measured = read_signals_uff(path)
    pairs = {f"housing:{p}.acceleration": f"acc{k + 1}:+Z" for k, p in enumerate(POINTS)}
    direct = correlate(s.sim, s.meas, pairs=pairs).to_arrays().data
    from_file = correlate(s.sim, measured, pairs=pairs).to_arrays().data
    for key in ("rms_measured", "max_measured", "rms_error", "max_error"):
        np.testing.assert_allclose(from_file[key][1], direct[key][1], rtol=1e-9)
