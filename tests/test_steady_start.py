"""Runs started in the steady state (`simulate(start="steady")`).

References: for a linear model (constant mesh stiffness) driven by an engine order the
steady response is periodic with the order's period, so a run started in it repeats
itself from the first period on (a start from rest does not: its start-up rings for
tenths of a second); for the nonlinear vehicle gearbox the reference is the same model
run from the static state for longer (statistics from 0.37 s; at 0.15 s, where the
study's statistics start, its start-up is still 2.1 % on gear E's bending acceleration
and 0.5 % on the mesh forces, at 0.35 s 0.45 % on E: docs/housing_coupling.md).
"""

import dataclasses

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.simulate import STEADY_SETTLE, default_options
from drivetrain_mbs.errors import ModelError

STEP = 1e-5
"""Coarser than the auto step (the comparisons are at equal steps, so the step error
cancels); the ResolutionWarning it gives is expected."""
pytestmark = pytest.mark.filterwarnings("ignore::drivetrain_mbs.errors.ResolutionWarning")
SIGNALS = ("A.bending_acceleration", "E.bending_acceleration", "A.speed_fluctuation",
           "E.speed_fluctuation", "A-B.force", "C-E.force", "B2.force.radial")


def _linear_options(box):
    return dataclasses.replace(default_options(box.operating), mesh_model="linear",
                               housing="rigid")


def _period_mismatch(run, name: str, period: float, periods: int) -> float:
    """Largest difference between the signal's first period and the one ``periods`` later,
    over the signal's range (-)."""
    x, t = run.signals[name], run.time - run.time[0]
    n = int(round(period / (t[1] - t[0])))
    first, later = x[:n], x[periods * n:(periods + 1) * n]
    return float(np.max(np.abs(later - first)) / np.ptp(x))


def test_a_linear_model_started_steady_is_periodic_from_its_first_period():
    box = dm.examples.vehicle_3axis()
    period = 2 * np.pi / (6 * box.operating.input_speed)  # engine order 6: 5 ms
    kw = dict(duration=0.045, step=STEP, progress=False, options=_linear_options(box))
    steady = dm.simulate(box, discard=0.045 - 4 * period - 1e-9, start="steady", **kw)
    rest = dm.simulate(box, discard=0.045 - 4 * period - 1e-9, **kw)
    assert steady.info["start"] == "steady"
    assert steady.info["simulated_from"] == pytest.approx(0.045 - 4 * period - STEADY_SETTLE)
    for name in ("A.speed_fluctuation", "E.speed_fluctuation", "A-B.force", "C-E.force"):
        assert _period_mismatch(steady, name, period, 3) < 2e-3, name
        assert _period_mismatch(rest, name, period, 3) > 20 * 2e-3, name  # still ringing


@pytest.fixture(scope="module")
def vehicle_reference():
    """The nonlinear vehicle gearbox from rest, 0.4 s; statistics over the last 0.03 s."""
    box = dm.examples.vehicle_3axis()
    run = dm.simulate(box, duration=0.4, step=STEP, discard=0.37, housing="rigid",
                      progress=False)
    return box, run


def test_the_steady_start_gives_the_settled_statistics_of_the_nonlinear_model(vehicle_reference):
    """RMS and maxima over 0.03 s after a 0.02 s settle equal those of the run from rest
    at 0.37 s within 1 % (the run from rest still rings: measured 0.45 % on E's bending
    acceleration over 0.35-0.4 s, the other signals within 0.05 %)."""
    box, reference = vehicle_reference
    steady = dm.simulate(box, duration=0.4, step=STEP, discard=0.37, housing="rigid",
                         progress=False, start="steady")
    assert steady.info["simulated_from"] == pytest.approx(0.37 - STEADY_SETTLE)
    assert steady.time[0] == pytest.approx(reference.time[0])
    for name in SIGNALS:
        for stat in ("rms", "max"):
            a, b = getattr(reference, stat)(name), getattr(steady, stat)(name)
            assert abs(b - a) <= 1e-2 * abs(a), (name, stat, a, b)


def test_a_run_up_has_no_steady_state():
    box = dm.examples.vehicle_3axis()
    with pytest.raises(ModelError) as err:
        dm.simulate(box, duration=0.01, step=STEP, start="steady",
                    ramp_to=1.1 * box.operating.input_speed, progress=False)
    assert err.value.path == "start"
    with pytest.raises(ModelError) as err:
        dm.simulate(box, duration=0.01, step=STEP, start="warm", progress=False)
    assert err.value.path == "start"


def test_the_step_check_of_a_steady_run_compares_the_window_after_the_discard():
    """check_step on a steady start: both runs start steady at the same time and the RMS
    are those over ``[discard, discard + window]``."""
    box = dm.examples.vehicle_3axis()
    kw = dict(discard=0.03, start="steady", housing="rigid", progress=False)
    run = dm.simulate(box, duration=0.04, step=STEP, check_step=0.005, **kw)
    half = dm.simulate(box, duration=0.035, step=STEP / 2, **kw)
    conv = run.step_convergence()
    assert conv.window == 0.005 and len(conv.names) == 4
    assert half.info["simulated_from"] == run.info["simulated_from"] == pytest.approx(0.01)

    def rms(r, name):
        x = r.signals[name][r.time <= 0.035 + 1e-9]
        return np.sqrt(np.mean((x - x.mean()) ** 2))
    assert conv.rms == pytest.approx([rms(run, n) for n in conv.names], rel=1e-12)
    assert conv.rms_half == pytest.approx([rms(half, n) for n in conv.names], rel=1e-9)
    assert np.max(np.abs(conv.change)) < 0.05  # 1e-5 s: about 1-2 % per halving (measured)
