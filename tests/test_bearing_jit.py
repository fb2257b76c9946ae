"""Compiled bearing kernels (`ball_jit`, `roller_jit`) against the numpy kernels.

The numpy kernels (`ball_kernel`, `roller_kernel`) are the reference: the
same model vectorised over the elements, selected with
``DRIVETRAIN_MBS_JIT=0``. Both stop Newton's method at a residual of 1e-6
of the load and apply the last step to the forces to first order, so the
forces agree to ~1e-10 of the largest force. The tangent is taken before
the last step: the numpy kernel stops all elements at 1e-6 of the largest
load, the compiled one each element at 1e-6 of its own, so tangents differ
by a few 1e-6 (measured: up to 2.8e-6 of the largest entry). Element loads
and contact angles are reported at the state before the last step: they
differ by up to 6e-6 of the largest load and 7e-6 rad.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import SolverError, _jit
from drivetrain_mbs.units import deg, mm, rpm

LAWS = {
    "deep_groove": dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3,
                                            ball_count=16, ball_diameter=10 * mm,
                                            radial_clearance=10e-6),
    "angular": dm.AngularContactBallBearing(50 * mm, 90 * mm, 20 * mm, 40e3, 30e3,
                                            ball_count=16, ball_diameter=11 * mm,
                                            contact_angle=25 * deg),
    "cylindrical": dm.CylindricalRollerBearing(50 * mm, 90 * mm, 20 * mm, 64e3, 69.5e3,
                                               roller_count=16, roller_diameter=10 * mm,
                                               roller_length=12 * mm),
    "tapered": dm.TaperedRollerBearing(80 * mm, 110 * mm, 20 * mm, 77e3, 132e3,
                                       contact_angle=15 * deg, orientation=-1),
}
BASE = np.array([15e-6, 2e-6, 20e-6, 5e-5, -5e-5])
pytestmark = pytest.mark.skipif(not _jit.enabled(), reason="numba unavailable or disabled")


def _displacements(law, count, seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        u = BASE * rng.uniform(-1.5, 1.5, 5)
        u[2] = abs(u[2]) * getattr(law, "orientation", 1) if law.carries_axial_load else 0.0
        out.append(u)
    return out


def _both(law, u, speed, monkeypatch):
    """(compiled, numpy) results of one cold call."""
    law._model._last = None
    fast = law._model.evaluate(u, speed)
    with monkeypatch.context() as m:
        m.setenv(_jit.ENVIRONMENT, "0")
        law._model._last = None
        slow = law._model.evaluate(u, speed)
    law._model._last = None
    return fast, slow


@pytest.mark.parametrize("name", LAWS)
@pytest.mark.parametrize("speed", [0.0, 3000 * rpm, 12000 * rpm])
def test_compiled_kernel_equals_the_numpy_kernel(name, speed, monkeypatch):
    law = LAWS[name]
    for u in _displacements(law, 25):
        (f1, k1, e1), (f2, k2, e2) = _both(law, u, speed, monkeypatch)
        scale = max(np.abs(f2).max(), 1.0)
        assert np.abs(f1 - f2).max() <= 1e-9 * scale
        assert np.abs(k1 - k2).max() <= 1e-5 * max(np.abs(k2).max(), 1.0)
        largest = max(np.abs(e2["load"]).max(), 1.0)
        for key, tol in (("load", 2e-5 * largest), ("outer_load", 2e-5 * largest),
                         ("angle", 2e-5), ("outer_angle", 2e-5)):
            assert np.abs(e1[key] - e2[key]).max() <= tol, key


@pytest.mark.parametrize("name", LAWS)
def test_warm_started_calls_along_a_path_equal_cold_calls(name):
    """The compiled warm start (previous element states moved by dX/dA) changes nothing."""
    law, speed = LAWS[name], 8000 * rpm
    path = [BASE * [1, 1, 0, 0, 0] + 1e-6 * np.array([np.cos(t), np.sin(t), 0, 0, 0])
            for t in np.linspace(0.0, 6.0, 30)]
    if law.carries_axial_load:
        path = [u + [0, 0, 5e-6 * getattr(law, "orientation", 1), 0, 0] for u in path]
    warm = [law.forces_and_stiffness(u, speed) for u in path]
    for u, (f_w, k_w) in zip(path, warm):
        law._model._last = None
        f_c, k_c = law.forces_and_stiffness(u, speed)
        assert np.abs(f_w - f_c).max() <= 1e-9 * max(np.abs(f_c).max(), 1.0)
        assert np.abs(k_w - k_c).max() <= 1e-6 * np.abs(k_c).max()


def test_a_far_jump_after_a_warm_call_still_converges():
    """A warm start is only used within 2 um; beyond it the predictor restarts each ball."""
    law, speed = LAWS["deep_groove"], 10000 * rpm
    law.forces(BASE * [1, 1, 0, 0, 0], speed)
    far = np.array([-40e-6, 30e-6, 0.0, 0.0, 0.0])
    f_warm = law.forces(far, speed)
    law._model._last = None
    assert np.allclose(f_warm, law.forces(far, speed), rtol=1e-10, atol=1e-6)


def test_numpy_kernel_after_a_compiled_call_ignores_its_warm_state(monkeypatch):
    """The two kernels keep different warm states; switching does not mix them."""
    law, speed = LAWS["cylindrical"], 6000 * rpm
    u = BASE * [1, 1, 0, 1, 1]
    f_fast = law.forces(u, speed)
    monkeypatch.setenv(_jit.ENVIRONMENT, "0")
    assert np.allclose(law.forces(u, speed), f_fast, rtol=1e-9)
    monkeypatch.delenv(_jit.ENVIRONMENT)
    assert np.allclose(law.forces(u, speed), f_fast, rtol=1e-9)


def test_a_ball_that_does_not_converge_is_a_solver_error():
    """NaN constants make every Newton iteration fail: a SolverError naming the ball."""
    law = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, ball_count=12,
                                   ball_diameter=10 * mm)
    law.forces(BASE * [1, 1, 0, 0, 0], 5000 * rpm)  # packs the speed's constants
    law._model.kinematics(5000 * rpm)["packed"][6] = np.nan  # the centrifugal force
    law._model._last = None
    with pytest.raises(SolverError, match="ball 0"):
        law.forces(BASE * [1, 1, 0, 0, 0], 5000 * rpm)


def test_without_numba_the_numpy_kernels_serve(monkeypatch):
    """A platform without numba (the import fails): the laws run on the numpy kernels."""
    law, speed, u = LAWS["angular"], 7000 * rpm, BASE * [1, 1, 1, 1, 1]
    law._model._last = None
    compiled = law.forces_and_stiffness(u, speed)
    monkeypatch.setattr(_jit, "_numba", lambda: None)
    assert not _jit.enabled()
    law._model._last = None
    fallback = law.forces_and_stiffness(u, speed)
    assert np.allclose(fallback[0], compiled[0], rtol=1e-9, atol=1e-6)
    assert np.allclose(fallback[1], compiled[1], rtol=1e-5, atol=1e-5 * np.abs(compiled[1]).max())
