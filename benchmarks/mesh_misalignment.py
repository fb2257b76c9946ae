"""Benchmark and table: the mesh alignment of the EV axle at 320 N m (issue 22).

Run: ``.venv/bin/python benchmarks/mesh_misalignment.py``

Times `dm.mesh_alignment` for the EV example's two pairs (build, the first static
solution, the coupling iterations with a 60-point contact solution per pair and
iteration) against one plain `dm.static` of the same gearbox in the same run (the
build with its two 180-point transmission errors and one static solution), and
prints the iteration count and the converged f_sh. Target: the alignment <= 2 s.

Then the table of docs/mesh_stiffness.md ("Misalignment from the shafts"): per pair,
aligned (``BuildOptions(mesh_misalignment="aligned")``) and with the computed
misalignment (``"static"``), the STE peak-to-peak and the first three harmonics of
the mesh law's transmission error (180 points), and the largest dynamic factor of
`dm.forced_response` (three mesh harmonics, 1,000-12,000 rpm, the default damping
spec `dm.DampingSpec()`, resolved peaks), on the rigid and on the flexible housing.
"""

from __future__ import annotations

import time

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import build
from drivetrain_mbs.exudyn_model.mesh_alignment import align_meshes
from drivetrain_mbs.units import rpm

MODES = ("aligned", "static")


def timing(box: dm.Gearbox, repeats: int = 3) -> None:
    """Best of ``repeats`` for one plain static solve and for the alignment."""
    plain, aligned, coupling, result = [], [], [], None
    for _ in range(repeats):
        t = time.perf_counter()
        dm.static(box)
        plain.append(time.perf_counter() - t)
        t = time.perf_counter()
        result = dm.mesh_alignment(box)
        aligned.append(time.perf_counter() - t)
        model = build(box)
        t = time.perf_counter()
        align_meshes(model)
        coupling.append(time.perf_counter() - t)
    print(f"plain dm.static:   {min(plain):.3f} s")
    print(f"dm.mesh_alignment: {min(aligned):.3f} s ({min(aligned) / min(plain):.2f} x the "
          f"static solve; target <= 2 s), {result.iterations} iterations, last change "
          f"{result.change:.2e} m")
    print(f"  of it the statics and contact of the iteration on a built model: "
          f"{min(coupling):.3f} s (the rest: the build)")
    for name, mesh in result.meshes.items():
        print(f"  {name}: f_sh {mesh.deflection.in_plane * 1e6:+.3f} um (first static "
              f"solution {result.history[0, list(result.meshes).index(name)] * 1e6:+.3f} um), "
              f"f_beta_y {mesh.deflection.across_plane * 1e6:+.3f} um, load centre "
              f"{mesh.load_centre * 1e3:+.3f} mm")


def table(box: dm.Gearbox, housing: str = "rigid") -> None:
    """STE peak-to-peak, |e_1..3| and the maximum dynamic factor, aligned and misaligned."""
    speeds = np.linspace(1000.0, 12000.0, 45) * rpm
    rows = {}
    for mode in MODES:
        options = dm.BuildOptions(mesh_misalignment=mode, housing=housing)
        model = build(box, options=options)
        response = dm.forced_response(box, speeds=speeds, harmonics=3, options=options,
                                      damping=dm.DampingSpec())
        for name, entry in model.registry.meshes.items():
            curve = entry.transmission_error
            e = np.abs(curve.harmonics(3)[1:]) * 1e6
            rows[name, mode] = (curve.peak_to_peak * 1e6, *e, response.maximum[name])
    print(f"housing {housing}:")
    print("| pair | mesh laws | STE p-p (µm) | e_1 (µm) | e_2 (µm) | e_3 (µm) | max K_v |")
    print("|---|---|---|---|---|---|---|")
    for (name, mode), values in rows.items():
        text = " | ".join(f"{v:.3f}" for v in values[:4]) + f" | {values[4]:.3f}"
        print(f"| {name} | {mode} | {text} |")


def main() -> None:
    """Timing, then the docs table."""
    box = dm.examples.ev_two_stage()
    timing(box)
    for housing in ("rigid", "flexible"):
        table(box, housing)


if __name__ == "__main__":
    main()
