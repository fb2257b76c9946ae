"""Benchmark: cost per time step of the flank-friction load in time integration.

Run: ``.venv/bin/python benchmarks/mesh_friction.py``

The spur single-stage gearbox of the tests (z = 20 / 40, m = 2 mm) at 3000 rpm and
60 N m, nonlinear mesh model (native symbolic mesh law), 2000 steps of 1e-5 s: once
without friction (the baseline), once with mu = 0.05 (`MeshFriction`: an
`ObjectGenericODE2` per mesh whose Python force function evaluates F(t) r(phi) g,
`drivetrain_mbs.exudyn_model.mesh_friction`), in the same run. Prints the seconds per
step of both and their ratio, and the time of the friction curve of the contact
solution (`flank_friction`, 180 angles) built with the model.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.units import rpm

STEPS, STEP = 2000, 1e-5


def gearbox(friction: dm.MeshFriction | None) -> dm.Gearbox:
    """The tests' spur single stage (tests/test_gearbox.py) with or without friction."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from test_gearbox import single_stage  # local: the tests' gearbox, not a package module

    box = single_stage()
    pair = box.meshes["G1-G2"]
    return dataclasses.replace(box, meshes=[dataclasses.replace(pair, friction=friction)])


def per_step(box: dm.Gearbox) -> float:
    """Seconds per step of a transient run of ``box`` (after one warm-up run)."""
    model = build(box, dm.OperatingPoint(3000 * rpm, 60.0), BuildOptions(mesh_model="nonlinear"))
    model.integrate(20 * STEP, STEP)
    return model.integrate(STEPS * STEP, STEP).seconds_per_step


def main() -> None:
    """Print the baseline and the friction cost per step and their ratio."""
    base = per_step(gearbox(None))
    with_friction = per_step(gearbox(dm.MeshFriction(0.05)))
    pair = gearbox(dm.MeshFriction(0.05)).meshes["G1-G2"]
    start = time.perf_counter()
    dm.flank_friction(pair, 60.0, points=180)
    curve = time.perf_counter() - start
    print(f"time step without friction: {base * 1e6:8.1f} us")
    print(f"time step with friction:    {with_friction * 1e6:8.1f} us "
          f"(x{with_friction / base:.2f}, +{(with_friction - base) * 1e6:.1f} us per step)")
    print(f"flank_friction, 180 angles: {curve * 1e3:8.1f} ms (contact solution included)")


if __name__ == "__main__":
    main()
