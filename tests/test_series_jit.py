"""The compiled per-bore series solve and the per-step linearized bearing laws.

`series_jit` solves d - C F(d) = u in numba around the law's compiled element
kernel, warm-started from the previous call; `reference_deformation` is the
Python Newton iteration it replaces (the reference). ``bearing_laws="stepwise"``
re-linearizes the exact law at the start of every time step; it is held to the
``"exact"`` run (the law in a Python user function at every Newton iteration).
"""

import dataclasses

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.simulate import default_options
from drivetrain_mbs.components.bearings.series_stiffness import (SeriesStiffness,
                                                                 reference_deformation)
from drivetrain_mbs.components.bearings.series_jit import stepwise_connector
from drivetrain_mbs.exudyn_model import build
from drivetrain_mbs.exudyn_model.bearing_transient import STIFFNESS_UPDATE
from drivetrain_mbs.exudyn_model.laws import BEARING_TO_MODEL

COMPLIANCE = np.array([[2e-9, 3e-10, 0, 0, 0], [3e-10, 2e-9, 0, 0, 0], [0, 0, 5e-9, 0, 0],
                       [0, 0, 0, 1e-6, 0], [0, 0, 0, 0, 1e-6]])
"""A bore compliance of the EV housing's order (m/N, rad/(N m)), radial directions coupled."""
TOLERANCE = 1e-9
"""Compiled vs reference forces and deformation, relative to the largest entry (measured
<= 8e-11 and 3e-13: the element solves' own convergence, which depends on their start)."""
TANGENT_TOLERANCE = 1e-7
"""The same for the series tangent (measured 4e-11 on the ball bearing, 1.9e-8 on the tapered
roller bearing, whose laminae make its tangent the more sensitive to the element solves)."""
LOADS = {"B3": ([2000.0, -1500.0, 400.0, 0.0, 0.0], [8000.0, 3000.0, 2500.0, 5.0, -3.0],
                [200.0, 100.0, 900.0, 0.0, 0.0]),
         "B7": ([3000.0, 1000.0, -2500.0, 0.0, 0.0], [12000.0, 2000.0, -6000.0, 0.0, 0.0],
                [500.0, -300.0, -1500.0, 0.0, 0.0])}
"""Bearing loads (N, N m) of a ball (B3) and a tapered roller (B7) bearing of the EV."""


@pytest.fixture(scope="module")
def laws():
    box = dm.examples.ev_two_stage(rolling=True)
    return {n: SeriesStiffness(box.bearings[n].stiffness, COMPLIANCE) for n in LOADS}


def _reference(law, u, speed):
    """Forces and series tangent through the Python Newton iteration."""
    d = reference_deformation(law.law, law.compliance, u, speed)
    k = law.law.stiffness_matrix(d, speed)
    tangent = k @ np.linalg.inv(np.eye(5) + law.compliance @ k)
    return law.law.forces(d, speed), 0.5 * (tangent + tangent.T), d


def _assert_reference(law, u, speed):
    forces, tangent, d = law.forces_and_stiffness(u, speed, deformation=True)
    f_ref, k_ref, d_ref = _reference(law, u, speed)
    scale = max(np.abs(f_ref).max(), 1.0)
    assert np.abs(forces - f_ref).max() <= TOLERANCE * scale
    assert np.abs(tangent - k_ref).max() <= TANGENT_TOLERANCE * np.abs(k_ref).max()
    assert np.abs(d - d_ref).max() <= TOLERANCE * np.abs(d_ref).max()


@pytest.mark.parametrize("name", sorted(LOADS))
@pytest.mark.parametrize("speed", [0.0, 300.0, 1000.0])
def test_compiled_series_solve_equals_the_reference(laws, name, speed):
    """Loads and speeds, each displacement reached from the previous one (warm starts)."""
    law = laws[name]
    for load in LOADS[name]:
        u = law.displacement_for_load(np.array(load), speed)
        for scale in (1.0, 1.001, 0.999, 1.0):   # small moves: the warm start is used
            _assert_reference(law, u * scale, speed)


@pytest.mark.parametrize("name", sorted(LOADS))
def test_compiled_series_solve_survives_load_jumps(laws, name):
    """Warm-start-hostile jumps: from a light load to 8x it, to the radial load turned by
    180 degrees, and back; each call starts from the previous, far away solution."""
    law, speed = laws[name], 300.0
    light = np.array(LOADS[name][2])
    turned = light * [-8.0, -8.0, 8.0, 1.0, 1.0]
    for load in (light, 8.0 * light, turned, light, turned):
        _assert_reference(law, law.displacement_for_load(load, speed), speed)


def test_linearization_is_the_connector_form_of_force_and_tangent(laws):
    """K_s (u - o) = -F(u): the native connector carries the law's reaction at u."""
    law, speed = laws["B3"], 300.0
    u = law.displacement_for_load(np.array(LOADS["B3"][0]), speed)
    forces, tangent, offset = law.linearization(u, speed)
    f_ref, k_ref, _ = _reference(law, u, speed)
    assert np.abs(forces - f_ref).max() <= TOLERANCE * np.abs(f_ref).max()
    # the linearization ends its solve earlier (`series_jit.LINEARIZATION_STEP`): tangent
    # within 1e-6
    assert np.abs(tangent - k_ref).max() <= 1e-6 * np.abs(k_ref).max()
    assert tangent @ (u - offset) == pytest.approx(-forces, rel=1e-9, abs=1e-9)


@pytest.fixture(scope="module")
def per_bore_runs():
    box = dm.examples.ev_two_stage_rolling()
    base = default_options(box.operating)
    runs = {}
    for mode in ("exact", "stepwise", "tangent"):
        options = dataclasses.replace(base, housing="series", housing_series="per_bore",
                                      bearing_laws=mode)
        model = build(box, options=options)
        model.solve_static()
        runs[mode] = model.integrate(0.004, 2e-5)
    return runs


def test_stepwise_run_equals_the_exact_run(per_bore_runs):
    """EV axle with rolling laws in series with their bores: the stepwise run's bearing loads
    equal the exact run's within 1e-3 of each load's range over the run (measured 5.1e-4 with
    `STIFFNESS_UPDATE` 1e-3 and 635 of 1608 stiffnesses set, 4.2e-4 setting every step's
    tangent: the within-step linearization), where the static tangent is 0.1-2 % off."""
    exact = per_bore_runs["exact"].bearing_loads
    for mode, bound in (("stepwise", 1e-3), ("tangent", None)):
        errors = []
        for name, reference in exact.items():
            ref = np.asarray(reference)[1:]
            run = np.asarray(per_bore_runs[mode].bearing_loads[name])[1:]
            span = np.abs(ref - ref.mean(axis=0)).max()
            errors.append(np.abs(run - ref).max() / span)
        if bound is not None:
            assert max(errors) <= bound, mode
        else:  # the test can tell the forms apart
            assert max(errors) > 10 * 1e-3, mode


def test_stepwise_connector_is_exact_at_the_step_start_with_a_stale_stiffness(laws):
    """With the stiffness set at a nearby displacement (tangent changed by less than
    `STIFFNESS_UPDATE`) only the offset moves, and Kc (u - o) = -F(u) still holds; a load
    change of 20 % sets the new tangent."""
    law, speed = laws["B3"], 300.0
    index = np.array(BEARING_TO_MODEL, dtype=np.int64)
    u0 = law.displacement_for_load(np.array(LOADS["B3"][0]), speed)
    k_set, k6, offset6 = np.zeros((5, 5)), np.zeros((6, 6)), np.zeros(6)
    forces, tangent, _ = law.linearization(u0, speed)
    assert stepwise_connector(u0, forces, tangent, k_set, index, k6, offset6, STIFFNESS_UPDATE)
    for scale, changes in ((1.00001, False), (1.2, True)):
        u = u0 * scale
        forces, tangent, _ = law.linearization(u, speed)
        before = k_set.copy()
        changed = stepwise_connector(u, forces, tangent, k_set, index, k6, offset6,
                                     STIFFNESS_UPDATE)
        assert changed == changes
        assert np.array_equal(k_set, tangent if changes else before)
        assert np.array_equal(k6[np.ix_(index, index)], k_set)
        carried = k_set @ (u - offset6[index])
        assert carried == pytest.approx(-forces, rel=1e-9, abs=1e-9 * np.abs(forces).max())
