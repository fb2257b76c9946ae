"""Speed of a time-domain run of the vehicle gearbox with its flexible housing.

Run: python benchmarks/housing_transient.py [--duration 0.02]
Issue 20: the 40-mode flexible housing at the step that gives 2 % accelerations
(5e-6 s, docs/housing_coupling.md): wall time per simulated second on one core, target
<= 10 s; printed first, with the path before the housing element's modal mass was
decoupled (`housing_items.DECOUPLE_MODAL_MASS` False) measured in the same run as the
baseline, alternately, the cheapest of three runs each (wall and CPU time), the largest
difference of the two paths' histories, and the cost split per step at that step.
Target (issue 8): vehicle_3axis with a 40-mode flexible housing at a step of 2e-5 s in
under 30 s of wall time per simulated second on one core. Baseline measured in the same
run: a naive build, the housing as Exudyn's FFRF body with 120-node super-element bore
markers and the mesh law as a Python user function. Also printed: the cost per step
split into housing, mesh laws, bearings and the rest (drivetrain_mbs.exudyn_model.cost),
the other couplings, and the housing on elastic mounts (constant-matrix element and FFRF
body with full inertia terms) against the grounded one. Last, the per-bore series coupling
with load- and speed-dependent rolling laws (the EV axle): the exact law re-linearized every
step against the static tangent, and the exact law at every Newton iteration.
"""

import argparse
import dataclasses
import os
import time
import warnings

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core, as the target states

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.analyses.simulate import default_options  # noqa: E402
from drivetrain_mbs.exudyn_model import build  # noqa: E402
from drivetrain_mbs.exudyn_model import housing_items  # noqa: E402
from drivetrain_mbs.exudyn_model.cost import seconds_per_step, step_cost_split  # noqa: E402

warnings.simplefilter("ignore", DeprecationWarning)
STEP = 2e-5
FINE_STEP = 5e-6
"""The step that gives 2 % accelerations on vehicle_3axis (docs/housing_coupling.md)."""
MOUNTS = dm.HousingMounts(dm.Mount(2e6, damping=300.0))
"""Mounts of the benchmark: 2e6 N/m and 300 N s/m on every foot axis (housing modes on
them at 46-117 Hz)."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=0.02, help="simulated s per timing")
    args = parser.parse_args()
    box = dm.examples.vehicle_3axis()
    base = default_options(box.operating)
    flexible = dataclasses.replace(base, housing="flexible", housing_modes=40)

    fine_step(box, flexible, args.duration)

    start = time.perf_counter()
    model = build(box, options=flexible)
    t_build = time.perf_counter() - start
    per_step = seconds_per_step(model, args.duration, STEP)
    print(f"vehicle_3axis + 40-mode flexible housing ({model.n_coordinates} coordinates), "
          f"step {STEP:g} s: {per_step * 1e6:.0f} us per step = {per_step / STEP:.1f} s per "
          f"simulated second  [target < 30 s]; build {t_build:.2f} s")

    naive = dataclasses.replace(flexible, housing_element="ffrf", housing_points=120,
                                mesh_function="python")
    naive_step = seconds_per_step(build(box, options=naive), args.duration / 10, STEP, repeats=1)
    print(f"naive build (FFRF body, 120-node MarkerSuperElementRigid per bore, Python mesh "
          f"law): {naive_step * 1e6:.0f} us per step = {naive_step / STEP:.0f} s per simulated "
          f"second; ratio {naive_step / per_step:.0f}x")
    ffrf = dataclasses.replace(flexible, housing_element="ffrf")
    ffrf_step = seconds_per_step(build(box, options=ffrf), args.duration / 4, STEP, repeats=1)
    print(f"  FFRF body with 6-point markers, native mesh law: {ffrf_step * 1e6:.0f} us per "
          f"step ({ffrf_step / per_step:.0f}x)")

    mounted = dataclasses.replace(box, housing_mounts=MOUNTS)
    t_mounted = seconds_per_step(build(mounted, options=flexible), args.duration, STEP)
    print(f"  on elastic mounts (4 x 2e6 N/m): {t_mounted * 1e6:.0f} us per step = "
          f"{t_mounted / STEP:.1f} s per simulated second ({t_mounted / per_step:.2f}x the grounded "
          "housing)")
    t_mounted_ffrf = seconds_per_step(build(mounted, options=ffrf), args.duration / 4, STEP,
                                      repeats=1)
    print(f"  on elastic mounts, FFRF body with full inertia terms: {t_mounted_ffrf * 1e6:.0f} us "
          f"per step ({t_mounted_ffrf / t_mounted:.0f}x the mounted constant-matrix element)")

    split = step_cost_split(box, flexible, args.duration, STEP)
    print("cost per step (us): " + ", ".join(f"{k} {v * 1e6:.0f}" for k, v in split.items()))

    for label, options in (("rigid", dataclasses.replace(base, housing="rigid")),
                           ("series (coupled)", dataclasses.replace(base, housing="series")),
                           ("series (per bore)", dataclasses.replace(
                               base, housing="series", housing_series="per_bore")),
                           ("flexible, all 48 modes", dataclasses.replace(base, housing="flexible"))):
        t = seconds_per_step(build(box, options=options), args.duration, STEP)
        print(f"  {label}: {t * 1e6:.0f} us per step ({t / STEP:.1f} s per simulated second)")
    rolling_per_bore(args.duration)


def rolling_per_bore(duration: float) -> None:
    """Per-bore series with load- and speed-dependent rolling laws (the EV axle with its
    housing): the exact law per step against the tangent at the static state, same run."""
    box = dm.examples.ev_two_stage_rolling()
    base = default_options(box.operating)
    cost = {}
    for mode, span in (("tangent", duration), ("stepwise", duration), ("exact", duration / 10)):
        options = dataclasses.replace(base, housing="series", housing_series="per_bore",
                                      bearing_laws=mode)
        cost[mode] = seconds_per_step(build(box, options=options), span, STEP)
    tangent, stepwise, exact = (cost[m] for m in ("tangent", "stepwise", "exact"))
    print(f"ev_two_stage_rolling, per-bore series, rolling laws: tangent {tangent * 1e6:.0f} us "
          f"per step; exact law re-linearized every step (bearing_laws='stepwise', compiled "
          f"series solve) {stepwise * 1e6:.0f} us = {stepwise / tangent:.2f}x [target <= 2x]; "
          f"exact law in every Newton iteration (Python user function) {exact * 1e6:.0f} us = "
          f"{exact / tangent:.1f}x")


def with_coupled_mass(run):
    """run() with the housing element's modal node on the Craig-Bampton modal coordinates
    (`housing_items.DECOUPLE_MODAL_MASS` False: the path before issue 20's decoupling)."""
    saved = housing_items.DECOUPLE_MODAL_MASS
    housing_items.DECOUPLE_MODAL_MASS = False
    try:
        return run()
    finally:
        housing_items.DECOUPLE_MODAL_MASS = saved


def timed(model, duration: float) -> tuple[float, float]:
    """Wall time per step of a run at FINE_STEP and the process's CPU time per step (s); the
    CPU time (whole integrate call) is what a shared machine inflates least."""
    cpu = time.process_time()
    wall = seconds_per_step(model, duration, FINE_STEP, repeats=1)
    return wall, (time.process_time() - cpu) / round(duration / FINE_STEP)


def fine_step(box, flexible, duration: float) -> None:
    """Per-step cost at FINE_STEP: the modal mass coupled (before) and decoupled, alternately,
    each on its own model (sensors are added per run), and the largest difference of the
    histories relative to their maxima."""
    before = with_coupled_mass(lambda: build(box, options=flexible))
    after = build(box, options=flexible)
    a_runs, b_runs = [], []
    for _ in range(3):  # alternate, so that load changes on a shared machine hit both
        a_runs.append(timed(before, duration))
        b_runs.append(timed(after, duration))
    a, a_cpu = min(x[0] for x in a_runs), min(x[1] for x in a_runs)
    b, b_cpu = min(x[0] for x in b_runs), min(x[1] for x in b_runs)
    print(f"step {FINE_STEP:g} s, 40-mode flexible housing: {b * 1e6:.0f} us per step = "
          f"{b / FINE_STEP:.1f} s per simulated second (CPU {b_cpu * 1e6:.0f} us = "
          f"{b_cpu / FINE_STEP:.1f} s)  [target <= 10 s]; modal mass coupled (before) "
          f"{a * 1e6:.0f} us = {a / FINE_STEP:.1f} s (CPU {a_cpu * 1e6:.0f} us = "
          f"{a_cpu / FINE_STEP:.1f} s); ratio {a / b:.2f}x (CPU {a_cpu / b_cpu:.2f}x); load "
          f"{os.getloadavg()[0]:.1f}", flush=True)
    print(f"  largest history difference, decoupled against coupled (0.005 s from the static "
          f"state, relative to the maximum): {history_difference(before, after):.1e}", flush=True)
    split = step_cost_split(box, flexible, duration, FINE_STEP)
    print(f"  cost per step at {FINE_STEP:g} s (us): "
          + ", ".join(f"{k} {v * 1e6:.0f}" for k, v in split.items()), flush=True)


def history_difference(before, after) -> float:
    """Largest |difference| / max|value| over the gear, mesh, bearing and housing histories."""
    a, b = (m.integrate(0.005, FINE_STEP) for m in (before, after))
    pairs = [(a.gears[k], b.gears[k]) for k in a.gears]
    pairs += [(a.mesh_forces[k], b.mesh_forces[k]) for k in a.mesh_forces]
    pairs += [(a.bearing_loads[k], b.bearing_loads[k]) for k in a.bearing_loads]
    pairs += [(a.housing_points[k], b.housing_points[k]) for k in a.housing_points]
    return max(float(np.max(np.abs(x - y)) / np.max(np.abs(x))) for x, y in pairs)


if __name__ == "__main__":
    main()
