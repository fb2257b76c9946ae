"""Benchmark: cost of the gears' manufacturing deviations in the EV's analyses.

Run: ``.venv/bin/python benchmarks/gear_errors.py``

In one run, for the EV example at its operating point with ideal gears and with
10 um eccentricity plus a 3 um single pitch deviation on G1: the time of
`dm.error_excitation` (the extra contact solutions: two for the load shares,
three for the centre-distance slopes), of a forced response at 20 speeds, and of a
0.1 s time-domain run at 1e-5 s (the default symbolic mesh law, 8 harmonics: the
deviation terms add orders 1-3 and three sidebands per side of each harmonic).
Prints each time and the ratio with / without deviations. Measured (2 shared
cores): error_excitation 1.1 s (5 x one STE); forced response 0.6 -> 2.8 s (the
excitation is computed at the build, for the mesh law, and again for the sources);
simulate 3.0 -> 4.5 s.
"""

from __future__ import annotations

import dataclasses
import time
import warnings

import numpy as np

import drivetrain_mbs as dm


def with_errors(box: dm.Gearbox, errors: dm.GearErrors) -> dm.Gearbox:
    """The gearbox with ``errors`` on G1."""
    gears = {n: dataclasses.replace(g, errors=errors) if n == "G1" else g
             for n, g in box.gears.items()}
    meshes = [dataclasses.replace(m, gear_a=gears[m.gear_a.name], gear_b=gears[m.gear_b.name])
              for m in box.meshes.values()]
    return dm.Gearbox(shafts=list(box.shafts.values()), gears=list(gears.values()),
                      meshes=meshes, bearings=list(box.bearings.values()),
                      input_shaft=box.input_shaft, output_shaft=box.output_shaft,
                      operating=box.operating)


def timed(function) -> float:
    """Wall time of one call (s)."""
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def main() -> None:
    ideal = dm.examples.ev_two_stage()
    faulty = with_errors(ideal, dm.GearErrors(eccentricity=10e-6, single_pitch=3e-6))
    pair = faulty.meshes["G1-G2"]
    excitation = timed(lambda: dm.error_excitation(pair, 320.0))
    single = timed(lambda: dm.transmission_error(pair, 320.0, points=180))
    print(f"error_excitation G1-G2 at 320 N m: {excitation:.2f} s "
          f"(one transmission_error: {single:.2f} s)")
    speeds = np.linspace(1000, 6000, 20) * np.pi / 30
    cases = {"forced response, 20 speeds": lambda box: dm.forced_response(
                 box, speeds=speeds, resolve=False),
             "simulate 0.1 s at 1e-5 s": lambda box: dm.simulate(
                 box, duration=0.1, step=1e-5, progress=False)}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", dm.ResolutionWarning)
        for name, run in cases.items():
            base, extra = timed(lambda: run(ideal)), timed(lambda: run(faulty))
            print(f"{name}: ideal {base:.2f} s, with deviations {extra:.2f} s "
                  f"({extra / base:.2f} x)")


if __name__ == "__main__":
    main()
