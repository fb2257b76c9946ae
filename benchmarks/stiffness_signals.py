"""Cost of the bearing and comprehensive stiffness signals against the run they come from.

Run: ``python benchmarks/stiffness_signals.py [--duration 0.005]``. The vehicle gearbox
with each bearing's catalog entry as a deep-groove ball bearing law, per-bore series
(`SeriesStiffness`): a run with the exact laws and one with their tangents
(``bearing_laws="tangent"``), each followed by its named signals
(`analyses.run_signals.named_signals`, where `analyses.stiffness_signals` solves the
series law at every sample). Printed: run cost per step, signal cost per sample and
their ratio, measured in the same run.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

os.environ.setdefault("OMP_NUM_THREADS", "1")

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.analyses.run_signals import named_signals  # noqa: E402
from drivetrain_mbs.exudyn_model import BuildOptions, build  # noqa: E402

STEP = 5e-5


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=0.005, help="simulated s")
    args = parser.parse_args()
    warnings.simplefilter("ignore", DeprecationWarning)
    box = dm.examples.vehicle_3axis(rolling=True)
    for mode in ("exact", "tangent"):
        model = build(box, options=BuildOptions(
            housing="series", housing_series="per_bore", bearing_laws=mode,
            mesh_model="nonlinear", input_boundary="torque", output_boundary="speed"))
        model.solve_static()
        start = time.perf_counter()
        raw = model.integrate(args.duration, STEP)
        ran = time.perf_counter()
        named_signals(model, raw)
        done = time.perf_counter()
        n = len(raw.time)
        run, signals = (ran - start) / n, (done - ran) / n
        print(f"{mode:8s} laws: run {run * 1e3:.2f} ms per step, signals {signals * 1e3:.2f} ms "
              f"per sample ({len(box.bearings)} bearings, {n} samples): {signals / run:.2f}x")


if __name__ == "__main__":
    main()
