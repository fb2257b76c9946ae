"""Resonance-resolved maxima of the summed ERP (ErpSpectrum.maximum, project issue 15).

The EV axle with its flexible housing, 2,000-6,000 rpm, on coarse grids: the damped
resonances are a few rpm wide, so the grid maximum says mostly where the grid points
fell. The resolved maximum is checked against a very fine sweep of the same model
(`erp_spectrum(..., speeds=...)`, forced responses of the same linearization and solver).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.units import rpm

FLEXIBLE = dm.BuildOptions(housing="flexible")


@pytest.fixture(scope="module")
def ev():
    """Damped forced responses on two different grids, one undamped, with the flexible housing."""
    box = dm.examples.ev_two_stage()
    a = dm.forced_response(box, speeds=np.linspace(2000, 6000, 21) * rpm, options=FLEXIBLE,
                           resolve=False)
    b = dm.forced_response(box, speeds=np.linspace(2070, 5950, 14) * rpm, options=FLEXIBLE,
                           linearization=a.linearization, resolve=False)
    none = dm.forced_response(box, speeds=np.linspace(2000, 6000, 21) * rpm, options=FLEXIBLE,
                              linearization=a.linearization, damping=dm.DampingSpec.none(),
                              resolve=False)
    return a, b, none


def test_resolved_erp_peak_equals_a_very_fine_sweep(ev):
    """A sweep of 320 speeds over +-4 % of the resolved peak's speed (not containing it).
    Near a resonance the summed ERP is a Lorentzian in speed, P ~ 1 / (1 + (x / g)^2) (g its half-power half-width),
    so a sweep of spacing h misses the top by at most (h / 2g)^2: with h below 1/40 of the
    half-power width (measured here on the sweep itself) that is under 2e-4, well inside the
    0.1 % the resolved value must match. The resolved value may not lie below the sweep's
    either (it is the peak, not a grid value). (Measured: this peak, 3,727 rpm, mode 4 at
    619 Hz, is about 200 rpm wide at half power; the grid's largest value, 4,000 rpm, is 24 %
    below it.)"""
    spectrum = dm.erp_spectrum(ev[0])
    peak = spectrum.resolved_peaks(count=1)[0]
    assert peak.converged and peak.bounded and spectrum.maximum == peak.value
    assert spectrum.maximum > 1.2 * spectrum.maximum_grid        # the grid alone is far off
    fine_speeds = peak.speed * np.linspace(0.96, 1.04, 320)
    fine = dm.erp_spectrum(ev[0], speeds=fine_speeds, resolve=False).summed
    half = fine_speeds[fine >= 0.5 * fine.max()]
    assert half[0] > fine_speeds[0] and half[-1] < fine_speeds[-1]   # the whole peak is inside
    assert fine_speeds[1] - fine_speeds[0] < (half[-1] - half[0]) / 40
    assert spectrum.maximum == pytest.approx(fine.max(), rel=1e-3)
    assert spectrum.maximum >= fine.max() * (1 - 1e-3)
    step = fine_speeds[1] - fine_speeds[0]        # the sweep locates its top to one step
    assert abs(spectrum.peak_speed() - fine_speeds[np.argmax(fine)]) <= step
    f = peak.frequency
    assert abs(f - peak.mode_frequency) < 0.01 * f                # at a mode of the model
    text = spectrum.describe()
    assert "resolved maximum" in text and "converged" in text and "grid maximum" in text


def test_resolved_erp_maximum_does_not_depend_on_the_grid(ev):
    """21 and 14 speeds, no speed in common: grid maxima differ, resolved ones agree to 0.5 %."""
    a, b = dm.erp_spectrum(ev[0]), dm.erp_spectrum(ev[1])
    assert not np.isclose(a.maximum_grid, b.maximum_grid, rtol=0.05)
    assert a.maximum == pytest.approx(b.maximum, rel=5e-3)
    assert a.peak_speed() == pytest.approx(b.peak_speed(), rel=1e-3)
    assert a.refinement.converged and b.refinement.converged


def test_undamped_erp_maximum_is_unbounded(ev):
    """No damping: the resolved maximum is inf (not a grid-dependent number), the peaks sit at
    critical speeds, and the grid maximum stays finite and labelled as the grid's."""
    spectrum = dm.erp_spectrum(ev[2])
    assert not spectrum.bounded and spectrum.refinement is None
    assert spectrum.maximum == math.inf and math.isfinite(spectrum.maximum_grid)
    peaks = spectrum.resolved_peaks(count=3)
    assert all(p.value == math.inf and not p.bounded for p in peaks)
    assert np.min(np.abs(spectrum.critical_speeds - spectrum.peak_speed())) == 0.0
    assert "unbounded" in spectrum.describe()


def test_erp_at_other_speeds_and_without_refinement(ev):
    """`speeds=` is the ERP of a forced response at those speeds (an independent sweep of the
    same linearization agrees); resolve=False leaves the grid only and says so."""
    lin = ev[0].linearization
    speeds = np.array([2500.0, 3333.0]) * rpm
    again = dm.forced_response(lin.model.box, speeds=speeds, options=FLEXIBLE, linearization=lin,
                               resolve=False)
    direct = dm.erp_spectrum(again, resolve=False).summed
    via = dm.erp_spectrum(ev[0], speeds=speeds, resolve=False).summed
    assert via == pytest.approx(direct, rel=2e-3)   # its own modal basis (built to 3,333 rpm): 5e-4
    plain = dm.erp_spectrum(ev[0], resolve=False)
    assert plain.peak_speed(resolved=False) in plain.speeds
    with pytest.raises(ModelError) as err:
        plain.maximum
    assert err.value.path == "resolve"
    with pytest.raises(ModelError) as err:
        dm.erp_spectrum(ev[0], tolerance=0.0)
    assert err.value.path == "tolerance"
    alone = dm.erp_spectrum(dm.housing_response(ev[0]))
    assert alone.refinement is None and "not resolved" in alone.describe()
    with pytest.raises(ModelError) as err:
        dm.erp_spectrum(dm.housing_response(ev[0]), speeds=speeds)
    assert err.value.path == "speeds"
