"""FRF estimation (H1, H2, coherence) against the frequency-domain FRF of the EV housing.

The bundled EV housing (`housing_models.catalog`, Craig-Bampton reduced, 2 % modal
damping) is driven by a white-noise force at bore B1 (x) and integrated in time by
modal superposition, each mode discretised exactly for a piecewise-linear input
(scipy.signal.cont2discrete, first-order hold). The displacement of the measuring
point ``top_middle`` is the response. Reference: the direct solve
(K - w^2 M + i w D) q = b at each line (an independent route, no modes).

Tolerance (issue 19 acceptance): |H1 - H| / |H| <= 3 % where the coherence > 0.95,
100-1200 Hz. Error budget: the first-order hold of the time integration scales the
response by sinc^2(f / fs) <= 0.7 % at 1200 Hz (fs = 25.6 kHz); the random error of
H1 with 127 Hann segments is ~1 % (Bendat and Piersol, Random Data, 4th ed., eq. 9.90).
"""

import matplotlib
import numpy as np
import pytest
import scipy.linalg as la

import housing_models
from drivetrain_mbs.analyses.time_response import TimeResponse
from drivetrain_mbs.correlation import estimate_frf, frf_from_arrays
from drivetrain_mbs.errors import ModelError
from housing_integration import respond

matplotlib.use("Agg")

FS = 25_600.0
BAND = (100.0, 1200.0)


@pytest.fixture(scope="module")
def white_noise_run():
    housing = housing_models.catalog.load("ev_two_stage")
    n = 2 ** 20
    f = np.random.default_rng(1).standard_normal(n)
    b = housing.interfaces["B1"].rows.T @ np.array([1.0, 0, 0, 0, 0, 0])
    rows = housing.measuring_points["top_middle"].rows
    u = respond(housing, b, f, rows, FS)
    signals = {"B1.force.x": f} | {f"housing:top_middle.u.{a}": u[k] for k, a in enumerate("xyz")}
    units = {name: ("N" if name.startswith("B1") else "m") for name in signals}
    t = np.arange(n) / FS
    run = TimeResponse(t, signals, units, np.zeros(n), np.zeros(n))
    return housing, b, rows, run


def test_h1_equals_the_frequency_domain_frf_where_coherent(white_noise_run):
    housing, b, rows, run = white_noise_run
    names = [f"housing:top_middle.u.{a}" for a in "xyz"]
    est = estimate_frf(run, "B1.force.x", names, segment_length=16384)
    band = (est.frequency >= BAND[0]) & (est.frequency <= BAND[1])
    M, K, D = housing.mass, housing.stiffness, housing.damping_matrix()
    exact = np.array([rows @ la.solve(K - (2 * np.pi * f) ** 2 * M + 2j * np.pi * f * D, b)
                      for f in est.frequency[band]]).T
    assert est.units == ("m/N",) * 3 and est.segments == 127
    for k in range(3):
        good = est.coherence[k][band] > 0.95
        assert good.mean() > 0.9            # the comparison covers most of the band
        error = np.abs(est.h1[k][band] - exact[k]) / np.abs(exact[k])
        assert error[good].max() < 0.03, (names[k], error[good].max())
        # H2 agrees as well where coherent (no noise on either side)
        error2 = np.abs(est.h2[k][band] - exact[k]) / np.abs(exact[k])
        assert np.median(error2[good]) < 0.01


def test_coherence_falls_with_response_noise_and_h1_stays_unbiased():
    """H1 is unbiased by output noise, H2 is biased up by it (Bendat and Piersol, sec. 9.2).

    y = 2 x + n with var(n) = var(x): coherence = 4 / (4 + 1) = 0.8 exactly,
    H1 -> 2 and H2 -> 2 / 0.8 = 2.5.
    """
    rng = np.random.default_rng(3)
    x = rng.standard_normal(2 ** 18)
    y = 2 * x + rng.standard_normal(x.size)
    est = frf_from_arrays(x, y, sampling_rate=1000.0, segment_length=1024)
    inner = slice(1, -2)
    assert abs(np.mean(est.coherence[0][inner]) - 0.8) < 0.01
    assert abs(np.mean(est.h1[0][inner].real) - 2.0) < 0.01
    assert abs(np.mean(est.h2[0][inner].real) - 2.5) < 0.02
    assert est.frequency[0] == pytest.approx(1000.0 / 1024)
    assert est.frequency[-1] == pytest.approx(500.0)


def test_bad_input_names_the_field():
    x = np.ones(64)
    with pytest.raises(ModelError) as err:
        frf_from_arrays(x, np.arange(64.0), sampling_rate=100.0)
    assert err.value.path == "excitation"
    with pytest.raises(ModelError) as err:
        frf_from_arrays(np.arange(64.0), np.arange(64.0), sampling_rate=100.0,
                        segment_length=128)
    assert err.value.path == "segment_length"
    with pytest.raises(ModelError) as err:
        frf_from_arrays(np.arange(64.0), np.arange(64.0), sampling_rate=100.0, window="kaiser")
    assert err.value.path == "window"


def test_estimate_frf_reads_a_run_and_plots(white_noise_run):
    _, _, _, run = white_noise_run
    est = estimate_frf(run, "B1.force.x", ["housing:top_middle.u.z"], segment_length=4096)
    fig = est.plot(max_frequency=1200.0)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 2     # H1, H2; coherence
    coherence = fig.axes[1].lines[0].get_ydata()
    assert coherence.max() <= 1.0 + 1e-9
    assert est.describe().startswith("Welch averages of 511 segments")
    uneven = TimeResponse(run.time ** 1.01, run.signals, run.units, run.input_speed,
                          run.input_angle)
    with pytest.raises(ModelError) as err:
        estimate_frf(uneven, "B1.force.x", ["housing:top_middle.u.z"])
    assert err.value.path == "run.time"
    with pytest.raises(ModelError) as err:
        estimate_frf(run, "B1.force.x", "housing:top_middle.u.z")
    assert err.value.path == "responses"
