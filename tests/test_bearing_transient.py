"""Rolling-bearing laws in time integration: native compact form, exact Python law, and
the law linearized at the static state (`BuildOptions.bearing_laws`).

References: without excitation a run stays in its static equilibrium (the connectors
must carry the static bearing loads, not a spring from zero); with the mesh excitation
of the EV axle the native compact law follows the exact law (each call the full
element-load solve of `RollingBearing.forces`) within 1 % of the dynamic range.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build


@pytest.fixture(scope="module")
def rolling():
    return dm.examples.ev_two_stage(rolling=True)


@pytest.mark.parametrize("mode", ["compact", "tangent", "exact"])
def test_run_without_excitation_stays_in_the_static_state(rolling, mode):
    model = build(rolling, options=BuildOptions(bearing_laws=mode))  # linear mesh: no excitation
    static = model.solve_static()
    run = model.integrate(0.002, 2e-5)
    for name, loads in run.bearing_loads.items():
        scale = np.linalg.norm(static.bearing_loads[name][:3])
        assert np.abs(loads[:, :3] - static.bearing_loads[name][:3]).max() < 1e-4 * scale, name


def test_native_compact_law_follows_the_exact_law(rolling):
    runs = {mode: dm.simulate(rolling, duration=0.01, step=2e-5, progress=False,
                              options=BuildOptions(mesh_model="nonlinear", bearing_laws=mode))
            for mode in ("compact", "exact")}
    for name in ("G1-G2.force", "G3-G4.force", "B3.force.x", "B7.force.axial", "B8.force.y"):
        a, b = runs["compact"].signals[name], runs["exact"].signals[name]
        assert np.abs(a - b).max() <= 0.01 * np.ptp(b), name
    # (their cost per step is measured by benchmarks/bearing_speed.py, not asserted here)


def test_bad_bearing_law_mode():
    with pytest.raises(dm.ModelError, match="options.bearing_laws"):
        BuildOptions(bearing_laws="hertz")


def _choice(law, load, speed):
    from drivetrain_mbs.exudyn_model.bearing_transient import _better_native_law
    return _better_native_law("B", law, speed,
                              law.displacement_for_load(np.asarray(load), speed))[1]


def test_auto_takes_the_native_form_closer_to_the_law():
    """``bearing_laws="auto"``: the compact power laws follow a radially loaded ball bearing
    (Hertz, F ~ delta^1.5 along the load) better than its tangent; for a cylindrical roller
    bearing under a combined load the channel fit is far off (measured 77 % stiffness error
    at +-2 um, 0.8-1.25 x the load) and the tangent (6 %) is taken."""
    ball = dm.DeepGrooveBallBearing(50e-3, 90e-3, 20e-3, 37.1e3, 23.2e3, ball_count=16,
                                    ball_diameter=10e-3)
    roller = dm.CylindricalRollerBearing(50e-3, 90e-3, 20e-3, 64e3, 69.5e3, roller_count=16,
                                         roller_diameter=10e-3, roller_length=12e-3)
    for law, load, expected in ((ball, [3000.0, 0, 0, 0, 0], "compact"),
                                (roller, [3000.0, 1000.0, 0, 0, 0], "tangent")):
        choice = _choice(law, load, 0.0)
        other = "tangent" if expected == "compact" else "compact"
        assert choice["law"] == expected and choice[expected] < choice[other], choice


def test_default_runs_record_the_native_form_of_every_bearing(rolling):
    """The EV axle's default run (auto): every rolling bearing's choice is recorded, the
    smaller error wins, and the tangent the compact form cannot beat keeps the static
    state (see the first test)."""
    import warnings
    model = build(rolling, options=BuildOptions(mesh_model="nonlinear"))
    model.solve_static()
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # the EV's bearings are all followed within 50 %
        model.integrate(0.001, 2e-5)
    assert set(model.bearing_law_choice) == set(rolling.bearings)
    for name, choice in model.bearing_law_choice.items():
        assert choice[choice["law"]] == min(choice["compact"], choice["tangent"]) < 0.5, name
