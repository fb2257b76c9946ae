"""From an FE model and named interfaces to a `ReducedHousing`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg as la
from scipy.spatial import cKDTree

from drivetrain_base.validation import check_int, check_name, check_real, check_vector
from drivetrain_base.version import __version__
from drivetrain_base.errors import ModelError

from .fe import FEModel, rigid_body_modes
from .floating import floating_terms
from .parts import HousingDamping, InterfacePoint, MeasuringPoint, SurfacePatches
from .reduced import ReducedHousing, SurfaceShapes
from .reduction import fit_rows, housing_basis
from .solvers import single_openblas
from .surface import exterior_flags, patch_layout, surface_triangles

if TYPE_CHECKING:
    from collections.abc import Sequence
    from .interfaces import Bore, Foot
    from .solvers import SparseSolver

SNAP_TOLERANCE = 0.01
"""Largest accepted distance from a requested measuring point to the surface node used (m)."""


def reduce_housing(fe: FEModel, bores: Sequence[Bore], feet: Sequence[Foot], n_modes: int = 20, *,
                   name: str = "housing", method: str = "native",
                   measuring_points: Mapping | None = None, patch_size: float = 0.04,
                   interior_patches: bool = False, n_shapes: int = 20,
                   damping: HousingDamping | None = None,
                   metadata: Mapping | None = None,
                   solver: SparseSolver = "auto") -> ReducedHousing:
    """Reduce a housing FE model: rigid-ring bores, fixed feet, Craig-Bampton interior.

    Parameters
    ----------
    fe : FEModel
        Assembled FE model (`housing_models.assemble`).
    bores : sequence of Bore
        Bearing seats; each becomes a virtual centre node with six coordinates.
    feet : sequence of Foot
        Mounting feet: the fixed reference interface.
    n_modes : int, optional
        Fixed-interface modes kept.
    name : str, optional
        Housing name.
    method : {"native", "exudyn"}, optional
        Reduction implementation (see `housing_models.reduction`).
    measuring_points : mapping of str to (float, float, float), optional
        Named surface points (m); each snaps to the nearest surface node within
        `SNAP_TOLERANCE`.
    patch_size : float, optional
        Patch grid size for the surface patches (m).
    interior_patches : bool, optional
        Keep the patches that face the closed cavity too (``exterior`` False);
        by default only the radiating outer surface is kept.
    n_shapes : int, optional
        Lowest eigenmodes stored on the surface for drawing and VTU export.
    damping : HousingDamping, optional
        Damping model; default 2 % modal damping.
    metadata : mapping, optional
        Extra JSON-ready provenance merged into the metadata.
    solver : {"auto", "pardiso", "cholmod", "superlu"}, optional
        Sparse factorisation of the native reduction (`housing_models.solvers.factorize`;
        ``"auto"``: PARDISO with the ``pardiso`` extra installed, else CHOLMOD).

    Returns
    -------
    ReducedHousing
        The reduced housing.
    """
    check_name(name, "name")
    patch_size = check_real(patch_size, "patch_size", unit="m", minimum=0.0,
                            strict_minimum=True, plausible=(1e-3, 1.0))
    n_shapes = check_int(n_shapes, "n_shapes", minimum=0)
    bores, feet = list(bores), list(feet)
    with single_openblas():
        phi, sets = housing_basis(fe, bores, feet, n_modes, method, solver=solver)
        M, K = phi.T @ (fe.mass @ phi), phi.T @ (fe.stiffness @ phi)
        M, K = (M + M.T) / 2, (K + K.T) / 2
        nodes = fe.mesh.nodes
        interfaces = [InterfacePoint(b.name, "bore", b.center, fit_rows(phi, nodes, sets[b.name],
                                                                        b.center),
                                     axis=b.axis, radius=b.radius, width=b.width,
                                     n_nodes=len(sets[b.name])) for b in bores]
        interfaces += [InterfacePoint(f.name, "foot", f.center, fit_rows(phi, nodes, sets[f.name],
                                                                        f.center),
                                      n_nodes=len(sets[f.name])) for f in feet]
        tied = np.concatenate(list(sets.values()))
        patches = _patches(fe, phi, bores, tied, patch_size, bool(interior_patches))
        points = _measuring_points(fe, phi, measuring_points or {})
        surface = _surface_shapes(fe, phi, M, K, n_shapes)
        meta = _metadata(fe, bores, feet, n_modes, method, M.shape[0])
        meta.update(dict(metadata or {}))
        return ReducedHousing(name, M, K, interfaces, patches, points, surface,
                              damping or HousingDamping(), meta, floating_terms(fe, phi))


def _patches(fe: FEModel, phi: np.ndarray, bores, tied: np.ndarray, size: float,
             interior: bool) -> SurfacePatches:
    layout = patch_layout(fe.mesh, size, exclude_nodes=tied)
    exterior = exterior_flags(fe.mesh, layout.centroids, layout.normals, bores,
                              voxel=min(size / 4, _extent(fe) / 40))
    keep = np.ones(len(exterior), bool) if interior else exterior
    m = phi.shape[1]
    rows = (layout.weights[keep] @ phi.reshape(fe.mesh.n_nodes, 3 * m)).reshape(-1, 3, m)
    return SurfacePatches(layout.centroids[keep], layout.areas[keep], layout.normals[keep], rows,
                          exterior[keep])


def _extent(fe: FEModel) -> float:
    return float(np.ptp(fe.mesh.nodes, axis=0).max())


def _measuring_points(fe: FEModel, phi: np.ndarray, requested: Mapping) -> list[MeasuringPoint]:
    if not isinstance(requested, Mapping):
        raise ModelError("must map point names to positions", "measuring_points")
    if not requested:
        return []
    surf = np.unique(surface_triangles(fe.mesh))
    tree = cKDTree(fe.mesh.nodes[surf])
    out = []
    for key, pos in requested.items():
        check_name(key, "measuring_points")
        p = np.array(check_vector(pos, f"measuring_points.{key}", unit="m"))
        dist, k = tree.query(p)
        if dist > SNAP_TOLERANCE:
            raise ModelError(f"the nearest surface node is {dist * 1e3:.1f} mm away (more than "
                             f"{SNAP_TOLERANCE * 1e3:g} mm): the point is not on the housing "
                             "surface", f"measuring_points.{key}")
        node = surf[k]
        out.append(MeasuringPoint(key, tuple(fe.mesh.nodes[node]), phi[3 * node:3 * node + 3],
                                  requested=tuple(p)))
    return out


def _surface_shapes(fe: FEModel, phi, M, K, count: int) -> SurfaceShapes | None:
    if count == 0:
        return None
    tris = surface_triangles(fe.mesh, corners_only=True)
    used, local = np.unique(tris, return_inverse=True)
    count = min(count, M.shape[0])
    w2, vec = la.eigh(K, M, subset_by_index=[0, count - 1])
    dofs = (3 * used[:, None] + np.arange(3)).ravel()
    shapes = (phi[dofs] @ vec).reshape(len(used), 3, count).transpose(2, 0, 1)
    shapes /= np.linalg.norm(shapes, axis=2).max(axis=1)[:, None, None]
    return SurfaceShapes(fe.mesh.nodes[used], local.reshape(-1, 3),
                         np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi), shapes)


def _metadata(fe: FEModel, bores, feet, n_modes: int, method: str, m: int) -> dict:
    R = rigid_body_modes(fe.mesh.nodes, center=np.zeros(3))
    rigid = R.T @ (fe.mass @ R)
    mass = float(rigid[0, 0])
    com = [float(R[:, d] @ (fe.mass @ fe.mesh.nodes.ravel())) / mass for d in range(3)]
    mat = fe.material
    return {
        "units": "SI (m, kg, s, N, rad)",
        "mesh_hash": fe.mesh.hash,
        "mesh_nodes": fe.mesh.n_nodes, "mesh_elements": fe.mesh.n_elements,
        "element_types": list(fe.mesh.cell_types), "fe_dofs": fe.n_dofs,
        "material": {"name": mat.name, "youngs_modulus": mat.youngs_modulus,
                     "poissons_ratio": mat.poissons_ratio, "density": mat.density},
        "n_modes": n_modes, "n_coordinates": m, "method": method,
        "interfaces": "RBE2 rigid-ring bores; feet fixed (reference interface)",
        "bores": [b.name for b in bores], "feet": [f.name for f in feet],
        "total_mass": mass, "center_of_mass": com,
        "inertia_about_origin": rigid[3:, 3:].tolist(),
        "created_by": f"drivetrain_mbs {__version__} housing_models",
    }
