"""The outer surface of a solid mesh: boundary faces, triangles, radiating patches.

Boundary faces are the element faces that belong to one element only,
oriented outward. Quadratic faces are split into linear triangles through
their mid-edge nodes (4 per 6-node triangle, 6 per 8-node quadrilateral).
Patches group neighbouring triangles that face the same way (one cell of a
cubic grid of the patch size, one of six normal directions) and carry area,
mean normal and centroid; the ``exterior`` flag tells the faces that look
into the surrounding air from those that look into the closed cavity, found
by flood-filling a voxel image of the housing with its bores plugged.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp

from .mesh import HousingMesh

if TYPE_CHECKING:
    from collections.abc import Sequence
    from numpy.typing import ArrayLike
    from .interfaces import Bore

# outward faces (VTK local numbering): corners first, then mid-edge nodes
_FACES = {
    "tetra": [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]],
    "tetra10": [[0, 2, 1, 6, 5, 4], [0, 1, 3, 4, 8, 7], [1, 2, 3, 5, 9, 8], [0, 3, 2, 7, 9, 6]],
    "hexahedron": [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6],
                   [3, 0, 4, 7]],
    "hexahedron20": [[0, 3, 2, 1, 11, 10, 9, 8], [4, 5, 6, 7, 12, 13, 14, 15],
                     [0, 1, 5, 4, 8, 17, 12, 16], [1, 2, 6, 5, 9, 18, 13, 17],
                     [2, 3, 7, 6, 10, 19, 14, 18], [3, 0, 4, 7, 11, 16, 15, 19]],
}
_SPLIT = {  # linear triangles of a face, in face-local numbering
    3: [[0, 1, 2]],
    4: [[0, 1, 2], [0, 2, 3]],
    6: [[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]],
    8: [[0, 4, 7], [1, 5, 4], [2, 6, 5], [3, 7, 6], [4, 5, 6], [4, 6, 7]],
}


def boundary_faces(mesh: HousingMesh) -> list[np.ndarray]:
    """Outward boundary faces, one array per face size.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.

    Returns
    -------
    list of numpy.ndarray
        Arrays (f, k) of node indices, k = 3, 4, 6 or 8 (corners first).
    """
    faces: dict[int, list[np.ndarray]] = {}
    for kind, conn in mesh.blocks:
        local = np.array(_FACES[kind])
        faces.setdefault(local.shape[1], []).append(conn[:, local].reshape(-1, local.shape[1]))
    out = []
    for size, parts in faces.items():
        allf = np.vstack(parts)
        corners = 3 if size in (3, 6) else 4
        key = np.sort(allf[:, :corners], axis=1)
        _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        out.append(allf[counts[inverse.ravel()] == 1])
    return out


def surface_triangles(mesh: HousingMesh, corners_only: bool = False) -> np.ndarray:
    """Linear triangles covering the boundary, outward oriented.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    corners_only : bool, optional
        Use only face corners (coarse, for drawing) instead of splitting
        quadratic faces through their mid-edge nodes.

    Returns
    -------
    numpy.ndarray, shape (t, 3)
        Node indices.
    """
    tris = []
    for faces in boundary_faces(mesh):
        size = faces.shape[1]
        if corners_only and size in (6, 8):
            faces, size = faces[:, :size // 2], size // 2
        tris.append(faces[:, np.array(_SPLIT[size])].reshape(-1, 3))
    return np.vstack(tris)


def triangle_geometry(points: np.ndarray, tris: np.ndarray) -> tuple[np.ndarray, ...]:
    """Areas (t,) (m^2), unit normals (t, 3) and centroids (t, 3) (m) of triangles.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, 3)
        Node coordinates (m).
    tris : numpy.ndarray, shape (t, 3)
        Node indices.

    Returns
    -------
    tuple of numpy.ndarray
        Areas, normals and centroids.
    """
    p = points[tris]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    double = np.linalg.norm(cross, axis=1)
    normals = cross / np.where(double > 0, double, 1.0)[:, None]
    return double / 2, normals, p.mean(axis=1)


@dataclass(frozen=True, eq=False)
class PatchLayout:
    """How surface triangles group into patches.

    Attributes
    ----------
    weights : scipy.sparse.csr_matrix, shape (p, n)
        Patch-centroid interpolation from the nodes: area-weighted means of the
        triangle centroids (-).
    areas : numpy.ndarray
        Patch areas (m^2).
    normals : numpy.ndarray
        Area-weighted unit normals, outward (-).
    centroids : numpy.ndarray
        Area-weighted centroids (m).
    """

    weights: sp.csr_matrix
    areas: np.ndarray
    normals: np.ndarray
    centroids: np.ndarray


def patch_layout(mesh: HousingMesh, size: float, exclude_nodes: ArrayLike = ()) -> PatchLayout:
    """Group the boundary triangles into patches of about ``size``.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    size : float
        Side of the grid cells that bound a patch (m).
    exclude_nodes : array_like of int, optional
        Triangles whose nodes all belong to this set (bore seats, foot faces) are left out.

    Returns
    -------
    PatchLayout
        The patches.
    """
    tris = surface_triangles(mesh)
    excluded = np.zeros(mesh.n_nodes, bool)
    excluded[np.asarray(exclude_nodes, dtype=np.int64)] = True
    tris = tris[~excluded[tris].all(axis=1)]
    area, normal, centroid = triangle_geometry(mesh.nodes, tris)
    direction = np.argmax(np.abs(normal), axis=1)
    direction = 2 * direction + (normal[np.arange(len(normal)), direction] < 0)
    cell = np.floor((centroid - mesh.nodes.min(axis=0)) / size).astype(np.int64)
    key = np.column_stack([cell, direction])
    _, label = np.unique(key, axis=0, return_inverse=True)
    label = label.ravel()
    p = label.max() + 1
    A = np.bincount(label, weights=area, minlength=p)
    rows = np.repeat(label, 3)
    cols = tris.ravel()
    vals = np.repeat(area / 3.0, 3) / A[rows]
    W = sp.csr_matrix((vals, (rows, cols)), shape=(p, mesh.n_nodes))
    n_sum = np.stack([np.bincount(label, weights=area * normal[:, k], minlength=p)
                      for k in range(3)], axis=1)
    normals = n_sum / np.linalg.norm(n_sum, axis=1)[:, None]
    return PatchLayout(W, A, normals, W @ mesh.nodes)


def exterior_flags(mesh: HousingMesh, centroids: np.ndarray, normals: np.ndarray,
                   bores: Sequence[Bore], voxel: float) -> np.ndarray:
    """Whether each outward patch looks into the outside air.

    The surface is drawn into a voxel image (grown by one voxel), the bore
    seats are plugged (the bearings close them), and the empty voxels
    connected to the image border are the outside air; a patch is exterior if
    the point 2.5 voxels out along its normal lies in that air.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    centroids, normals : numpy.ndarray, shape (p, 3)
        Patch centroids (m) and outward unit normals (-).
    bores : sequence of Bore
        Bores to plug.
    voxel : float
        Voxel size (m).

    Returns
    -------
    numpy.ndarray of bool, shape (p,)
        True for exterior patches.
    """
    lo = mesh.nodes.min(axis=0) - 4 * voxel
    shape = tuple(np.ceil((mesh.nodes.max(axis=0) + 4 * voxel - lo) / voxel).astype(int) + 1)
    solid = np.zeros(shape, bool)
    samples = _surface_samples(mesh.nodes, surface_triangles(mesh, corners_only=True), voxel / 2)
    idx = np.floor((samples - lo) / voxel).astype(int)
    solid[tuple(idx.T)] = True
    solid = ndi.binary_dilation(solid, iterations=1)
    centers = lo + voxel * (np.indices(shape).reshape(3, -1).T + 0.5)
    for bore in bores:
        rel = centers - np.array(bore.center)
        ax = rel @ np.array(bore.axis)
        rad = np.linalg.norm(rel - ax[:, None] * np.array(bore.axis), axis=1)
        plug = (rad <= bore.radius + voxel) & (np.abs(ax) <= bore.width / 2)
        solid.reshape(-1)[plug] = True
    labels, _ = ndi.label(~solid)
    air = labels == labels[0, 0, 0]
    probe = np.floor((centroids + 2.5 * voxel * normals - lo) / voxel).astype(int)
    inside = np.all((probe >= 0) & (probe < np.array(shape)), axis=1)
    flags = np.ones(len(centroids), bool)
    flags[inside] = air[tuple(probe[inside].T)]
    return flags


def _surface_samples(points: np.ndarray, tris: np.ndarray, spacing: float) -> np.ndarray:
    """Points on every triangle, no farther apart than about ``spacing``."""
    p = points[tris]
    longest = np.max(np.linalg.norm(p - np.roll(p, 1, axis=1), axis=2), axis=1)
    out = [points]
    levels = np.ceil(longest / spacing).astype(int)
    for m in np.unique(levels):
        sel = p[levels == m]
        i, j = np.meshgrid(np.arange(m + 1), np.arange(m + 1), indexing="ij")
        keep = i + j <= m
        a, b = (i[keep] / m)[:, None], (j[keep] / m)[:, None]
        bary = np.hstack([1 - a - b, a, b])                       # (s, 3)
        out.append(np.einsum("sk,tkd->tsd", bary, sel).reshape(-1, 3))
    return np.vstack(out)
