"""Parametric housings meshed with gmsh (the ``mesh`` extra): `HousingSpec` -> Tet10 mesh.

Construction with the OpenCASCADE kernel, in this order: the wall shell
(outer box minus inner box), the webs, the perimeter ribs and the feet are
fused; the keep-out cylinders are cut; the bosses are fused; the bores are
cut. The solid is meshed with 10-node tetrahedra whose mid-edge nodes lie on
the geometry (bore nodes exactly on their cylinders), optimised, and returned
as a `HousingMesh` in metres.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from drivetrain_base.validation import check_real
from drivetrain_base.errors import ModelError

from .gearbox_geometry import check_clearances
from .mesh import HousingMesh, mesh_from_arrays
from .spec import HousingSpec

_TET10 = 11                                        # gmsh element type of the 10-node tetrahedron
_GMSH_TO_VTK_TET10 = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]


def gmsh_available() -> bool:
    """Whether the gmsh Python package (the ``mesh`` extra) can be imported.

    Returns
    -------
    bool
        True if ``import gmsh`` works.
    """
    try:
        import gmsh  # noqa: F401
    except (ImportError, OSError):
        return False
    return True


@contextmanager
def _session():
    try:
        import gmsh
    except (ImportError, OSError) as exc:
        raise ModelError(f"the housing generator needs gmsh: pip install "
                         f"'drivetrain_mbs[mesh]' ({exc})", "generate") from None
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("housing")
        yield gmsh
    finally:
        gmsh.finalize()


def generate(spec: HousingSpec, mesh_size: float, min_size: float | None = None,
             optimize: bool = True) -> HousingMesh:
    """Build and mesh a housing with 10-node tetrahedra.

    Parameters
    ----------
    spec : HousingSpec
        Housing geometry.
    mesh_size : float
        Target element size (m).
    min_size : float, optional
        Smallest element size; default a third of ``mesh_size`` (m).
    optimize : bool, optional
        Run gmsh's (high-order) mesh optimisation.

    Returns
    -------
    HousingMesh
        Tet10 mesh in metres.
    """
    if not isinstance(spec, HousingSpec):
        raise ModelError("must be a HousingSpec", "spec")
    h = check_real(mesh_size, "mesh_size", unit="m", minimum=0.0, strict_minimum=True,
                   plausible=(1e-4, 1.0))
    h_min = h / 3 if min_size is None else check_real(min_size, "min_size", unit="m",
                                                      minimum=0.0, strict_minimum=True)
    check_clearances(spec)
    with _session() as gmsh:
        _build_solid(gmsh, spec)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        gmsh.option.setNumber("Mesh.MeshSizeMin", h_min)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 16)
        gmsh.option.setNumber("Mesh.ElementOrder", 2)
        gmsh.option.setNumber("Mesh.SecondOrderLinear", 0)
        gmsh.option.setNumber("Mesh.Algorithm3D", 1)
        gmsh.model.mesh.generate(3)
        if optimize:
            gmsh.model.mesh.optimize("Netgen")
            gmsh.model.mesh.setOrder(2)
            gmsh.model.mesh.optimize("HighOrder")
        return _extract(gmsh)


def _box(occ, lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return (3, occ.addBox(*lo, *(hi - lo)))


def _cylinder(occ, x, y, z0, z1, r):
    return (3, occ.addCylinder(x, y, z0, 0.0, 0.0, z1 - z0, r))


def _build_solid(gmsh, spec: HousingSpec) -> None:
    occ = gmsh.model.occ
    lo, hi, t = np.array(spec.lower), np.array(spec.upper), spec.wall
    outer = _box(occ, lo, hi)
    inner = _box(occ, lo + t, hi - t)
    body, _ = occ.cut([outer], [inner])
    parts = [_box(occ, (lo[0] + t / 2, lo[1] + t / 2, z0), (hi[0] - t / 2, hi[1] - t / 2, z1))
             for z0, z1 in spec.webs]
    if spec.rib_height > 0:
        for z0, z1 in spec.webs:
            zc = (z0 + z1) / 2
            ring_lo = (lo[0] - spec.rib_height, lo[1], zc - spec.rib_thickness / 2)
            ring_hi = (hi[0] + spec.rib_height, hi[1] + spec.rib_height,
                       zc + spec.rib_thickness / 2)
            ring, _ = occ.cut([_box(occ, ring_lo, ring_hi)],
                              [_box(occ, (lo[0] + t / 2, lo[1] - t, ring_lo[2] - t),
                                    (hi[0] - t / 2, hi[1] - t / 2, ring_hi[2] + t))])
            parts += ring
    parts += [_box(occ, f_lo, f_hi) for _, f_lo, f_hi in spec.feet]
    body, _ = occ.fuse(body, parts)
    clear = [_cylinder(occ, k.center[0], k.center[1], max(k.z_range[0], lo[2] - 1e-3),
                       min(k.z_range[1], hi[2] + 1e-3), k.radius) for k in spec.keep_outs]
    if clear:
        body, _ = occ.cut(body, clear)
    bosses = []
    for b in spec.bores:
        z0, z1 = spec.boss_range(b)
        bosses.append(_cylinder(occ, b.center[0], b.center[1], z0, z1, b.radius + spec.boss))
    body, _ = occ.fuse(body, bosses)
    holes = []
    for b in spec.bores:
        z0, z1 = spec.boss_range(b)
        holes.append(_cylinder(occ, b.center[0], b.center[1], z0 - 1e-3, z1 + 1e-3, b.radius))
    body, _ = occ.cut(body, holes)
    occ.removeAllDuplicates()
    occ.synchronize()
    volumes = gmsh.model.getEntities(3)
    if len(volumes) != 1:
        raise ModelError(f"the housing solid falls apart into {len(volumes)} pieces (a boss or "
                         "web without connection?)", "spec")


def _extract(gmsh) -> HousingMesh:
    tags, coords, _ = gmsh.model.mesh.getNodes()
    # rounded to 1e-12 m: repeated runs differ in the last bits of a few coordinates
    points = np.round(np.asarray(coords).reshape(-1, 3), 12)
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    _, node_tags = gmsh.model.mesh.getElementsByType(_TET10)
    conn = index[np.asarray(node_tags, dtype=np.int64)].reshape(-1, 10)[:, _GMSH_TO_VTK_TET10]
    if len(conn) == 0:
        raise ModelError("gmsh produced no 10-node tetrahedra", "generate")
    return mesh_from_arrays(points, [("tetra10", conn)], scale=1.0)
