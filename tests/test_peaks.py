"""Resonance-resolved maxima of speed sweeps (analyses.peaks, ForcedResponse, damping_study)."""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.forced_response import response_of
from drivetrain_mbs.analyses.peaks import refine_maxima

rpm = math.pi / 30


def _one_dof(zeta: float, omega_n: float = 100.0):
    """|H| k of a 1-DOF oscillator: 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2), r = w / omega_n."""
    def amplification(w):
        r = np.asarray(w) / omega_n
        return 1.0 / np.sqrt((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)
    return amplification


@pytest.mark.parametrize("zeta", [1e-3, 1e-2, 0.05])
def test_one_dof_peak_against_the_amplification_factor(zeta):
    """The peak of |H| k of a 1-DOF is 1 / (2 zeta sqrt(1 - zeta^2)) at r = sqrt(1 - 2 zeta^2)
    (e.g. Rao, Mechanical Vibrations, 5th ed., Sec. 3.4, Eq. 3.34): resolved to 0.1 % from a grid
    whose points all miss the peak, seeded with the undamped natural frequency."""
    h = _one_dof(zeta)
    grid = np.linspace(10.0, 190.0, 19) + 3.7          # 100 rad/s is not on the grid
    calls = []

    def evaluate(w):
        calls.append(len(w))
        return h(w)[None]
    out = refine_maxima(evaluate, grid, h(grid)[None], np.array([0.0]), seeds=[100.0])
    exact = 1.0 / (2 * zeta * math.sqrt(1 - zeta ** 2))
    assert h(grid).max() < 0.9 * exact                 # the grid alone is off
    assert out.maximum[0] == pytest.approx(exact, rel=1e-3)
    assert out.speed[0] == pytest.approx(100.0 * math.sqrt(1 - 2 * zeta ** 2), rel=max(zeta, 1e-4))
    assert out.converged and out.peaks[0][0].converged and out.reached <= 1e-3
    assert out.evaluations == sum(calls) and out.evaluations < 60


def test_peak_found_between_grid_points_without_a_local_grid_maximum():
    """Two resonances; the sharp one falls between grid points where the grid shows no local
    maximum: the seed finds it, without the seed the grid's own maximum is all there is."""
    sharp, broad = _one_dof(1e-3, 100.0), _one_dof(0.3, 150.0)

    def f(w):
        return (sharp(w) + 30.0 * broad(w))[None]
    grid = np.linspace(30.0, 210.0, 10)                # local maximum at 130 only
    assert [i for i in range(1, 9) if f(grid)[0, i] >= f(grid)[0, [i - 1, i + 1]].max()] == [5]
    seeded = refine_maxima(f, grid, f(grid), np.array([0.0]), seeds=[100.0, 150.0])
    fine = np.linspace(99.0, 101.0, 200_001)
    assert seeded.maximum[0] == pytest.approx(f(fine).max(), rel=1e-3)
    plain = refine_maxima(f, grid, f(grid), np.array([0.0]))
    assert plain.maximum[0] < 0.15 * seeded.maximum[0]


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


@pytest.fixture(scope="module")
def light(ev):
    speeds = np.linspace(100, 10_000, 200) * rpm
    damping = dm.analyses.article_cases()["shaft 1e-06 s"]
    return dm.forced_response(ev, 320.0, speeds, damping=damping)


def test_resolved_peak_equals_a_very_fine_sweep(light):
    """The resolved G1-G2 and G3-G4 maxima against a 6,001-speed modal sweep over +-0.3 % of
    the peak speed (spacing 1e-6 of it, far below the resonance width 2 zeta ~ 3e-3): within
    0.1 % of the dynamic part; the grid of 200 speeds was off by tens of percent."""
    lin, sources = light.linearization, light.sources
    for mesh in light.mesh_force:
        peak = light.resolved_peaks(mesh)[0]
        assert peak.converged and peak.bounded and peak.value == light.maximum[mesh]
        fine = np.linspace(0.997, 1.003, 6_001) * peak.speed
        sweep = response_of(lin, fine, sources, light.damping, bearings=False)
        best = sweep.dynamic_factor[mesh].max()
        assert light.maximum[mesh] - 1 == pytest.approx(best - 1, rel=1e-3), mesh
        assert light.maximum_grid[mesh] - 1 < 0.8 * (best - 1)
        assert peak.mode_frequency == pytest.approx(peak.frequency, rel=5e-3)  # a resonance


def test_bearing_maxima_resolved_too(light):
    for name, grid in light.bearing_maximum_grid.items():
        assert light.bearing_maximum[name] >= grid
    top = light.resolved_peaks(bearing="B5")[0]
    fine = np.linspace(0.997, 1.003, 2_001) * top.speed
    sweep = response_of(light.linearization, fine, light.sources, light.damping)
    assert top.value == pytest.approx(sweep.bearing_force_p2p["B5"].max(), rel=2e-3)


def test_lightly_damped_peak_scales_with_one_over_the_damping_ratio(ev):
    """An isolated resonance damped by a modal ratio zeta peaks at F / (2 zeta) of its static
    modal response (1 / (2 zeta sqrt(1 - zeta^2)), Rao Eq. 3.34): halving zeta doubles the
    dynamic part of the resolved maximum, to the background's share (here < 0.5 %)."""
    speeds = np.linspace(1000, 2000, 50) * rpm
    rise = []
    for zeta in (2e-5, 1e-5):
        r = dm.forced_response(ev, 320.0, speeds, damping=dm.DampingSpec(
            shaft=0.0, mesh=0.0, bearing=dm.BearingDamping((0.0,) * 3, (0.0,) * 3),
            modal_ratio=zeta))
        rise.append(r.maximum["G1-G2"] - 1)
        assert r.refinement.converged
    assert rise[1] / rise[0] == pytest.approx(2.0, rel=5e-3)


def test_undamped_peaks_are_unbounded(ev):
    speeds = np.linspace(100, 10_000, 60) * rpm
    r = dm.forced_response(ev, 320.0, speeds, damping=dm.DampingSpec.none())
    assert not r.bounded and r.refinement is None
    assert all(v == math.inf for v in r.maximum.values())
    assert all(v == math.inf for v in r.bearing_maximum.values())
    assert all(np.isfinite(v) for v in r.maximum_grid.values())
    peaks = r.resolved_peaks("G1-G2")
    assert peaks and all(p.value == math.inf and not p.bounded for p in peaks)
    assert all(np.min(np.abs(r.critical_speeds - p.speed)) == 0.0 for p in peaks)
    assert "unbounded" in r.describe()


def test_describe_says_how_and_lists_zero_sources(ev):
    """No torque: both meshes unloaded (no mesh excitation), an unbalance excites; the
    unloaded meshes are listed as zero at this point, not hidden."""
    speeds = np.linspace(1000, 3000, 20) * rpm
    r = dm.forced_response(ev, 0.0, speeds, unbalance={"G1": 1e-4})
    text = r.describe()
    assert "20 speeds, 1,000 to 3,000 rpm" in text and "input boundary: speed" in text
    assert "G1-G2 (unloaded mesh): zero at this point" in text
    assert "G3-G4 (unloaded mesh): zero at this point" in text
    assert f"{r.n_modes} basis vectors" in text and "converged" in text
    assert all(r.bearing_maximum[b] >= r.bearing_maximum_grid[b] for b in r.bearing_force)


def test_damping_study_maxima_do_not_depend_on_the_grid(ev):
    """Issue 15's acceptance at the nominal 320 N m: the damped G1-G2 and G3-G4 maxima and the
    Table 6 reductions change by less than 0.5 % between grids of 200, 201 and 400 speeds over
    100-10,000 rpm (the grid maxima changed by up to a factor 7), the undamped baseline not at
    all, and the resolved undamped maxima are inf."""
    studies = [dm.damping_study(ev, torques=[320.0], speeds=np.linspace(100, 10_000, n) * rpm)
               for n in (200, 201, 400)]
    ref = studies[0]
    assert np.all(np.isinf(ref.maximum[:, 0]))
    assert np.all(ref.converged[:, 1:])
    for other in studies[1:]:
        np.testing.assert_array_equal(other.baseline, ref.baseline)
        np.testing.assert_allclose(other.maximum[:, 1:], ref.maximum[:, 1:], rtol=5e-3)
        for case in ref.cases[1:]:
            np.testing.assert_allclose(other.measure(case), ref.measure(case),
                                       rtol=5e-3, atol=5e-3 * ref.baseline.max())
    grid = np.array([s.maximum_grid[:, 1:] for s in studies])
    assert grid.max(axis=0).max() / grid.min(axis=0).min() > 1.5   # the grid maxima did move
    text = ref.to_markdown()
    assert "undamped (article grid)" in text and "200 speeds 100-10,000 rpm" in text


def test_reduced_speed_stiffness_equals_the_full_assembly():
    """The solver's per-speed K(speed) from the bearings' changes alone equals the basis
    projection of `Linearization.stiffness_at_speed` (rolling bearings, 3 speeds)."""
    from drivetrain_mbs.analyses.harmonic_solver import ModalSolver
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.components.excitation import OperatingPoint
    lin = linearize(dm.examples.ev_two_stage_rolling(), OperatingPoint(100 * rpm, 320.0))
    solver = ModalSolver(lin, None, 8000.0, speed=10_000 * rpm)
    speeds = np.array([500.0, 4000.0, 10_000.0]) * rpm
    full = np.array([solver.basis.T @ lin.stiffness_at_speed(s) @ solver.basis for s in speeds])
    reduced = solver.stiffness(speeds)
    assert np.max(np.abs(reduced - full)) <= 1e-9 * np.max(np.abs(full))
    assert np.max(np.abs(reduced[2] - reduced[0])) > 1e-6 * np.max(np.abs(full))  # it does vary


def test_reduced_damping_is_kept_only_for_an_equal_matrix():
    """`ModalSolver.reduced_damping` equals phi^T D phi + diag(2 zeta omega) and is not served
    stale when the matrix changes in place or the modal ratio changes (EV axle, combined case)."""
    from drivetrain_mbs.analyses.damping_spec import article_cases
    from drivetrain_mbs.analyses.harmonic_solver import ModalSolver
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.components.excitation import OperatingPoint
    lin = linearize(dm.examples.ev_two_stage(), OperatingPoint(100 * rpm, 320.0))
    solver = ModalSolver(lin, None, 8000.0)
    phi = solver.basis
    d = article_cases()["combined"].matrix(lin)
    first = solver.reduced_damping(d, 0.0)
    scale = np.max(np.abs(first))
    assert np.max(np.abs(first - phi.T @ d @ phi)) <= 1e-12 * scale
    assert solver.reduced_damping(d, 0.0) is first                      # kept
    d *= 2.0                                                            # changed in place
    doubled = solver.reduced_damping(d, 0.0)
    assert np.max(np.abs(doubled - 2.0 * first)) <= 1e-12 * scale
    ratio = solver.reduced_damping(d, 0.01)
    np.testing.assert_allclose(np.diag(ratio - doubled), 0.02 * np.sqrt(solver.omega2),
                               rtol=1e-9, atol=1e-12 * scale)


def test_critical_speeds_do_not_depend_on_the_root_margin(monkeypatch):
    """Skipping the roots beyond `ROOT_MARGIN` outside the range before their correction leaves
    the critical speeds of every harmonic unchanged (rolling bearings, 320 N m): equal to those
    with every root corrected."""
    from drivetrain_mbs._threads import single_blas
    from drivetrain_mbs.analyses import harmonic_solver
    from drivetrain_mbs.analyses.harmonic_solver import ModalSolver, mesh_sources
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.components.excitation import OperatingPoint
    lin = linearize(dm.examples.ev_two_stage_rolling(), OperatingPoint(100 * rpm, 320.0))
    factors = sorted({s.factor for s in mesh_sources(lin, 2)})
    low, high = 100 * rpm, 10_000 * rpm
    # the study's basis; its K(speed) cache is exact, so both runs may share it
    solver = ModalSolver(lin, None, factors[-1] * high / (2 * math.pi), speed=high)

    @single_blas
    def roots():
        return [solver.resonances(f, low, high)[0] for f in factors]
    pruned = roots()
    monkeypatch.setattr(harmonic_solver, "ROOT_MARGIN", math.inf)
    for a, b in zip(pruned, roots()):
        assert len(a) == len(b) and len(a) > 0
        np.testing.assert_allclose(a, b, rtol=1e-12)
