"""Regenerate the bundled housings from the example gearboxes (needs gmsh).

Run ``python -m drivetrain_mbs.examples.housings [--mesh-size M] [--modes N] [NAME ...]``.
For each example: `HousingSpec.for_gearbox` with the defaults (8 mm walls,
10 mm bosses, 8 mm radial clearance, 10 x 6 mm ribs, four 40 x 60 x 14 mm
foot flanges), a Tet10 mesh of `MESH_SIZE`, die-cast aluminium
(`Material.aluminium`), and a reduction with `N_MODES` fixed-interface modes,
2 % modal damping and the measuring points of `measuring_points`.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from drivetrain_base.material import Material
from housing_models.catalog import NAMES, folder
from housing_models.fe import assemble
from housing_models.generate import generate
from housing_models.mesh import read_mesh
from housing_models.reduction_pipeline import reduce_housing
from housing_models.spec import HousingSpec

from . import BUILDERS

MESH_SIZE = 0.028
"""Target element size of the bundled meshes (m)."""
N_MODES = 48
"""Fixed-interface modes of the bundled reduced housings."""
PATCH_SIZE = 0.04
"""Surface patch size (m)."""


def measuring_points(spec: HousingSpec) -> dict[str, tuple[float, float, float]]:
    """Housing points like the housing-coupling paper's: weak spots of the walls.

    The paper measures at "the middle of the upper and lower housing segment,
    the right rib plate, and the transmission bearing seat hole": here the
    centres of the top, bottom and right (+x) walls, the outer edge of the
    right-hand rib nearest the middle, and the end-wall rim of the last bore.

    Parameters
    ----------
    spec : HousingSpec
        Housing geometry.

    Returns
    -------
    dict
        Name -> position (m).
    """
    lo, hi = np.array(spec.lower), np.array(spec.upper)
    mid = (lo + hi) / 2
    points = {"top_middle": (mid[0], hi[1], mid[2]), "bottom_middle": (mid[0], lo[1], mid[2]),
              "right_middle": (hi[0], mid[1], mid[2])}
    if spec.webs and spec.rib_height > 0:
        zc = min(((a + b) / 2 for a, b in spec.webs), key=lambda z: abs(z - mid[2]))
        points["rib_right"] = (hi[0] + spec.rib_height, mid[1], zc)
    last = max(spec.bores, key=lambda b: b.center[2])
    points[f"seat_{last.name}"] = (last.center[0], last.center[1] + last.radius + spec.boss / 2,
                                   hi[2])
    return {k: tuple(float(v) for v in p) for k, p in points.items()}


def build(name: str, folder: Path, mesh_size: float = MESH_SIZE, n_modes: int = N_MODES) -> dict:
    """Generate, mesh, reduce and write one catalog housing.

    Parameters
    ----------
    name : str
        Example gearbox name.
    folder : Path
        Target folder.
    mesh_size : float, optional
        Element size (m).
    n_modes : int, optional
        Fixed-interface modes.

    Returns
    -------
    dict
        Timings (s) and sizes.
    """
    spec = HousingSpec.for_gearbox(BUILDERS[name]())
    t0 = time.perf_counter()
    mesh_file = folder / f"{name}_mesh.vtu"
    generate(spec, mesh_size).write(mesh_file)
    mesh = read_mesh(mesh_file)            # reduce exactly what ships
    t1 = time.perf_counter()
    fe = assemble(mesh, Material.aluminium())
    housing = reduce_housing(
        fe, spec.bores, spec.foot_interfaces(), n_modes, name=name,
        measuring_points=measuring_points(spec), patch_size=PATCH_SIZE,
        metadata={"mesh_file": mesh_file.name, "mesh_size": mesh_size,
                  "generator": {"wall": spec.wall, "boss": spec.boss,
                                "rib_height": spec.rib_height,
                                "rib_thickness": spec.rib_thickness,
                                "lower": list(spec.lower), "upper": list(spec.upper)}})
    housing.save(folder / f"{name}.npz")
    t2 = time.perf_counter()
    return {"name": name, "dofs": fe.n_dofs, "mesh_s": t1 - t0, "reduce_s": t2 - t1,
            "first_hz": housing.eigenfrequencies(3).round(1).tolist(),
            "mass_kg": round(fe.total_mass(), 3)}


def main(argv: list[str] | None = None) -> None:
    """Command line: regenerate the catalog.

    Parameters
    ----------
    argv : list of str, optional
        Arguments; default ``sys.argv[1:]``.
    """
    parser = argparse.ArgumentParser(prog="python -m drivetrain_mbs.examples.housings",
                                     description="Regenerate the bundled housings (needs gmsh).")
    parser.add_argument("names", nargs="*", default=list(NAMES))
    parser.add_argument("--mesh-size", type=float, default=MESH_SIZE, help="element size (m)")
    parser.add_argument("--modes", type=int, default=N_MODES, help="fixed-interface modes")
    parser.add_argument("--folder", type=Path, default=folder())
    args = parser.parse_args(argv)
    for name in args.names:
        print(build(name, args.folder, args.mesh_size, args.modes), flush=True)


if __name__ == "__main__":
    main()
