"""Speed of the Exudyn gearbox model: build + static + modal, Campbell, time step.

Run: python benchmarks/model_speed.py
Targets (issue 6): build + static + modal of the EV example under 5 s; a 200-speed
Campbell diagram under 20 s. Baselines measured in the same run: the Campbell
diagram by direct (unreduced) eigen-solves, and the time step of Exudyn's
geometrically exact beams against the Timoshenko super-elements.
"""

import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.linearization import linearize
from drivetrain_mbs.analyses.modal import modes_of
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.time_integration import time_per_step
from drivetrain_mbs.units import rpm

warnings.simplefilter("ignore", DeprecationWarning)


def timed(fn, *args, **kwargs):
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - start


def main() -> None:
    box = dm.examples.ev_two_stage()
    modes, t_modal = timed(dm.modal, box)
    print(f"EV build + static + modal: {t_modal:.2f} s ({len(modes.frequencies)} modes "
          f"< 10 kHz, {modes.linearization.size} coordinates)  [target < 5 s]")

    speeds = np.linspace(100, 10_000, 200) * rpm
    camp, t_camp = timed(dm.campbell, box, speeds=speeds, n_modes=20)
    print(f"EV Campbell, 200 speeds, 20 modes (modal reduction): {t_camp:.2f} s "
          f"[target < 20 s], min MAC {camp.mac_min:.3f}")
    lin = linearize(box)
    sample = speeds[::20]
    start = time.perf_counter()
    worst = 0.0
    limit = threadpool_limits(1)  # as the analyses run (single_blas): no thread thrashing
    for i, s in enumerate(sample):
        scale = s / box.operating.input_speed
        direct = modes_of(type(lin)(lin.model, lin.static, lin.free, lin.mass, lin.stiffness,
                                    lin.damping, scale * lin.gyroscopic))
        f_red = camp.frequencies[20 * i]
        worst = max(worst, max(np.min(np.abs(direct.frequencies - f)) / f for f in f_red if f > 1))
    t_direct = (time.perf_counter() - start) / len(sample) * len(speeds)
    limit.restore_original_limits()
    print(f"  direct unreduced solves, extrapolated to 200 speeds: {t_direct:.1f} s "
          f"-> speed-up {t_direct / t_camp:.1f}x; largest frequency error of the "
          f"reduction {worst:.2e}")

    for kind, length in (("timoshenko", 0.025), ("beam3d", 0.005)):
        model = build(box, options=BuildOptions(shaft_elements=kind, max_element_length=length))
        dt = time_per_step(model, 400)
        print(f"time step, EV, {kind:10s} ({model.n_coordinates} coordinates): "
              f"{dt * 1e6:7.1f} us/step")
    mesh_steps(box)


def mesh_steps(box) -> None:
    """Time step with the linear mesh element and the nonlinear law, native vs Python."""
    from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
    base = build(box)
    laws = {}
    for name, mesh in base.registry.meshes.items():
        k = mesh.stiffness
        laws[name] = MeshLaw(stiffness=k, mesh_frequency=mesh.law.mesh_frequency,
                             stiffness_harmonics=(0.1 * k, 0.03 * k), ste_harmonics=(5e-7, 2e-7),
                             damping=1000.0, backlash=50e-6)
    results = {}
    for label, opts in (("linear mesh element", BuildOptions()),
                        ("nonlinear law, symbolic", BuildOptions(mesh_model="nonlinear", mesh_laws=laws)),
                        ("nonlinear law, Python", BuildOptions(mesh_model="nonlinear", mesh_laws=laws,
                                                              mesh_function="python"))):
        model = build(box, options=opts)
        run = model.integrate(0.004, 2e-5)
        results[label] = run.seconds_per_step
        print(f"time step, EV, {label:24s}: {run.seconds_per_step * 1e6:7.1f} us/step")
    extra_sym = results["nonlinear law, symbolic"] - results["linear mesh element"]
    extra_py = results["nonlinear law, Python"] - results["linear mesh element"]
    print(f"  cost of the nonlinear laws of 2 meshes: symbolic {extra_sym * 1e6:.1f} us/step, "
          f"Python {extra_py * 1e6:.1f} us/step (ratio {extra_py / max(extra_sym, 1e-9):.1f}x)")


if __name__ == "__main__":
    main()
