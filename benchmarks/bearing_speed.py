"""Speed of the rolling-bearing laws, against the numpy kernels, and the compact form's error.

Run: ``python benchmarks/bearing_speed.py`` (about a minute). For 16-element
deep-groove, angular-contact, cylindrical and tapered bearings it prints the
time per call of ``forces`` and ``stiffness_matrix`` with the compiled
kernels (`ball_jit`, `roller_jit`; the issue's budget is 100 us):

- at zero speed (closed-form element laws);
- at speed, "cold": every call from the predictor (the cache of the last
  element states cleared), at displacements drawn at random;
- at speed along a trajectory (a vibrating journal, 1 us orbit), the way a
  time integrator or a Newton solve calls the law: the element equilibrium
  starts from the previous call's solution.

Two baselines are measured in the same run and checked to give the same
forces: the numpy kernels vectorised over the elements
(``DRIVETRAIN_MBS_JIT=0``) and the same element laws called element by
element in a Python loop (the naive implementation). Then the compact form
(`law.compact`) is timed and its error against the full law printed.
"""

from __future__ import annotations

import os
import time

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs import _jit
from drivetrain_mbs.components.bearings import ball_kernel, roller_kernel
from drivetrain_mbs.units import deg, mm, rpm

SPEED = 6000 * rpm
LAWS = {
    "deep-groove ball": dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3,
                                                 ball_count=16, ball_diameter=10 * mm),
    "angular-contact ball": dm.AngularContactBallBearing(50 * mm, 90 * mm, 20 * mm, 40e3, 30e3,
                                                         ball_count=16, ball_diameter=11 * mm,
                                                         contact_angle=40 * deg),
    "cylindrical roller": dm.CylindricalRollerBearing(50 * mm, 90 * mm, 20 * mm, 64e3, 69.5e3,
                                                      roller_count=16, roller_diameter=10 * mm,
                                                      roller_length=12 * mm),
    "tapered roller": dm.TaperedRollerBearing(50 * mm, 90 * mm, 20 * mm, 64e3, 69.5e3,
                                              roller_count=16, roller_diameter=10 * mm,
                                              roller_length=12 * mm, contact_angle=15 * deg),
}
BASE = np.array([15e-6, 2e-6, 20e-6, 5e-5, -5e-5])


def _per_call(fn, inputs, repeat: int = 3) -> float:
    """Best of ``repeat`` mean times per call over the inputs (s)."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        for u in inputs:
            fn(u)
        best = min(best, (time.perf_counter() - start) / len(inputs))
    return best


def _naive(law, u, speed):
    """The same element laws, one element at a time in a Python loop."""
    model = law._model
    forces, stiff = np.zeros(5), np.zeros((5, 5))
    for j in range(law.element_count):
        if hasattr(model, "rows"):  # balls
            row = model.rows[j:j + 1]
            a = model.start + row @ u
            el = (ball_kernel.static_elements(a, model.geometry.groove_distance, model.k)
                  if speed == 0.0 else ball_kernel.speed_elements(a, model.kinematics(speed)))
            f, k = ball_kernel.assemble(el, row)
        else:  # rollers
            b_w, b_p = model.b_w[j:j + 1], model.b_p[j:j + 1]
            w, phi = b_w @ u, b_p @ u
            el = (roller_kernel.static_elements(w, phi, model.xi, model.gap, model.k)
                  if speed == 0.0 else roller_kernel.speed_elements(
                      w, phi, model.xi, model.gap, model.k_one, model.centrifugal(speed)))
            f, k = roller_kernel.assemble(el, b_w, b_p)
        forces += f
        stiff += k
    return forces, stiff


def _inputs(law, count: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = [BASE + rng.normal(size=5) * np.array([3e-6, 3e-6, 3e-6, 2e-5, 2e-5])
           for _ in range(count)]
    if not law.carries_axial_load:
        for u in out:
            u[2] = 0.0
    return out


def _trajectory(law, count: int) -> list[np.ndarray]:
    t = np.linspace(0.0, 4 * np.pi, count)
    return [BASE + np.array([1e-6 * np.cos(s), 1e-6 * np.sin(s), 0.0, 0.0, 0.0]) for s in t]


def _forget(law):
    """Clear the warm-start cache so that the next call starts from the predictor."""
    law._model._last = None


def _numpy_kernel(fn):
    """fn run with the numpy kernels (``DRIVETRAIN_MBS_JIT=0``)."""
    def run(u):
        os.environ[_jit.ENVIRONMENT] = "0"
        try:
            return fn(u)
        finally:
            del os.environ[_jit.ENVIRONMENT]
    return run


def benchmark_law(name: str, law) -> list[str]:
    """Timing rows of one law: zero speed, speed cold (random inputs), speed on a trajectory."""
    rows = []
    inputs = _inputs(law, 300)
    for label, speed in (("0 rpm", 0.0), (f"{SPEED / rpm:.0f} rpm", SPEED)):
        u_check = inputs[0]
        _forget(law)
        assert np.allclose(_naive(law, u_check, speed)[0], law.forces(u_check, speed),
                           rtol=1e-8, atol=1e-6)
        forces = _per_call(lambda u: (_forget(law), law.forces(u, speed)), inputs)
        stiff = _per_call(lambda u: (_forget(law), law.stiffness_matrix(u, speed)), inputs)
        vector = _per_call(_numpy_kernel(lambda u: (_forget(law), law.stiffness_matrix(u, speed))),
                           inputs)
        naive = _per_call(lambda u: _naive(law, u, speed), inputs[:60], repeat=1)
        kind = "random" if speed == 0.0 else "cold"
        rows.append(f"{name:<22} {label:>9} {kind:>10} {forces * 1e6:9.1f} {stiff * 1e6:9.1f}"
                    f" {vector * 1e6:9.1f} {naive * 1e6:10.1f} {vector / stiff:7.1f}")
        if speed:
            path = _trajectory(law, 400)
            forces = _per_call(lambda u: law.forces(u, speed), path)
            stiff = _per_call(lambda u: law.stiffness_matrix(u, speed), path)
            _forget(law)
            vector = _per_call(_numpy_kernel(lambda u: law.stiffness_matrix(u, speed)), path)
            _forget(law)
            rows.append(f"{'':<22} {label:>9} {'trajectory':>10} {forces * 1e6:9.1f} "
                        f"{stiff * 1e6:9.1f} {vector * 1e6:9.1f} {'':>10} {vector / stiff:7.1f}")
    return rows


def compact_report() -> list[str]:
    """Time per call of the compact form and its error against the full law."""
    out = []
    cases = (("deep-groove ball", None, 0.0), ("deep-groove ball", BASE * [1, 1, 0, 0, 0], SPEED),
             ("angular-contact ball", BASE * [1, 0, 1, 0, 0], SPEED),
             ("cylindrical roller", BASE * [1, 1, 0, 0, 0], 0.0),
             ("tapered roller", BASE * [1, 0, 1, 0, 0], SPEED))
    for name, u0, speed in cases:
        law = LAWS[name]
        compact = law.compact(speed) if u0 is None else law.compact(speed, displacement=u0)
        t = _per_call(lambda u: compact.forces_and_stiffness(u), _inputs(law, 200))
        where = "unloaded reference" if u0 is None else "fitted at an operating displacement"
        report = law.compact_error(speed, compact=compact)
        out += ["", f"{name}, {speed / rpm:.0f} rpm, {where}: forces + tangent "
                    f"{t * 1e6:.1f} us per call (numpy; the connector evaluates it natively)",
                report.summary()]
    return out


def main() -> None:
    """Print the timing table and the compact-form report."""
    if not _jit.enabled():
        raise SystemExit("the compiled kernels are off (numba missing or DRIVETRAIN_MBS_JIT=0)")
    print("time per call in us of the compiled kernels (forces, stiffness), of the numpy kernels"
          " (numpy: stiffness) and of a per-element loop; ratio = numpy / compiled stiffness")
    print(f"{'bearing (16 elements)':<22} {'speed':>9} {'inputs':>10} {'forces':>9} "
          f"{'stiffness':>9} {'numpy':>9} {'naive loop':>10} {'ratio':>7}")
    for name, law in LAWS.items():
        for row in benchmark_law(name, law):
            print(row)
    for line in compact_report():
        print(line)
    for line in transient_report():
        print(line)


def transient_report() -> list[str]:
    """Cost per time step of the EV axle with its eight rolling bearings, per law mode."""
    import drivetrain_mbs as dm
    from drivetrain_mbs.exudyn_model import BuildOptions, build
    from drivetrain_mbs.exudyn_model.cost import seconds_per_step
    box = dm.examples.ev_two_stage(rolling=True)
    out = ["time integration, EV axle with rolling bearings, step 2e-5 s (us per step):"]
    costs = {}
    for mode, duration in (("tangent", 0.01), ("compact", 0.01), ("exact", 0.002)):
        model = build(box, options=BuildOptions(mesh_model="nonlinear", bearing_laws=mode))
        costs[mode] = seconds_per_step(model, duration, 2e-5, repeats=1)
        out.append(f"  {mode:<8} {costs[mode] * 1e6:8.0f}")
    out.append(f"  exact (Python law) / compact (native): {costs['exact'] / costs['compact']:.0f}x")
    return out


if __name__ == "__main__":
    main()
