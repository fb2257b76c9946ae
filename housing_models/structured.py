"""Structured meshes of boxes and rectangular tubes, without a mesher.

For tests, verification cases and quick studies: a tensor grid of hexahedra
(optionally with cells removed), kept as hexahedra (8 or 20 nodes) or split
into six tetrahedra each (Kuhn's conforming split, 4 or 10 nodes). Mid-edge
nodes sit at the straight-edge midpoints.
"""

from __future__ import annotations

import itertools

import numpy as np

from drivetrain_base.errors import ModelError

from .elements import ELEMENTS, HEX20_EDGES, TET10_EDGES
from .mesh import HousingMesh, mesh_from_arrays

_CUBE = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                  [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]])


def grid_mesh(x, y, z, element: str = "tetra10", keep=None, mapping=None) -> HousingMesh:
    """Mesh of the tensor grid of cells between coordinate lines.

    Parameters
    ----------
    x, y, z : array_like
        Increasing grid coordinates along each axis (m, or parameter units with ``mapping``).
    element : {"tetra", "tetra10", "hexahedron", "hexahedron20"}, optional
        Element type.
    keep : array_like of bool, shape (len(x)-1, len(y)-1, len(z)-1), optional
        Cells to mesh; all by default.
    mapping : callable, optional
        ``mapping(points (n, 3)) -> (n, 3)`` applied to all nodes, mid-edge nodes
        included (they land on curved images of the grid lines); nodes that
        coincide afterwards are merged. Must preserve orientation.

    Returns
    -------
    HousingMesh
        The mesh (unused grid nodes dropped).
    """
    if element not in ELEMENTS:
        raise ModelError(f"unknown element {element!r}; known: {', '.join(ELEMENTS)}", "element")
    axes = [np.asarray(a, dtype=float) for a in (x, y, z)]
    if any(a.ndim != 1 or len(a) < 2 or np.any(np.diff(a) <= 0) for a in axes):
        raise ModelError("grid coordinates must be increasing sequences of >= 2 values", "grid")
    shape = tuple(len(a) for a in axes)
    cells = np.array(list(itertools.product(*(range(n - 1) for n in shape))))
    if keep is not None:
        mask = np.asarray(keep, dtype=bool)
        if mask.shape != tuple(n - 1 for n in shape):
            raise ModelError("keep must have one entry per grid cell", "keep")
        cells = cells[mask[tuple(cells.T)]]
    corner = cells[:, None, :] + _CUBE[None]                       # (e, 8, 3)
    hexes = np.ravel_multi_index(tuple(np.moveaxis(corner, 2, 0)), shape)
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    if ELEMENTS[element].simplex:
        conn = _kuhn_split(hexes, points)
        if element == "tetra10":
            points, conn = _add_midnodes(points, conn, TET10_EDGES)
    else:
        conn = hexes
        if element == "hexahedron20":
            points, conn = _add_midnodes(points, conn, HEX20_EDGES)
    if mapping is not None:
        points = np.asarray(mapping(points), dtype=float)
        points, conn = _merge(points, conn)
    return mesh_from_arrays(points, [(element, conn)], scale=1.0)


def _merge(points: np.ndarray, conn: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge nodes closer than 1e-9 of the mesh size."""
    tol = 1e-9 * float(np.ptp(points, axis=0).max())
    key = np.round(points / tol).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return points[first], inverse.ravel()[conn]


def _kuhn_split(hexes: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Six tetrahedra per hexahedron along the diagonal 0-6, positively oriented."""
    local = {tuple(c): i for i, c in enumerate(_CUBE)}
    tets = []
    for perm in itertools.permutations(range(3)):
        path, p = [0], np.zeros(3, dtype=int)
        for axis in perm:
            p[axis] += 1
            path.append(local[tuple(p)])
        tets.append(path)
    conn = hexes[:, np.array(tets)].reshape(-1, 4)
    x = points[conn]
    vol = np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), x[:, 3] - x[:, 0])
    conn[vol < 0] = conn[vol < 0][:, [0, 2, 1, 3]]
    return conn


def _add_midnodes(points: np.ndarray, conn: np.ndarray, edges) -> tuple[np.ndarray, np.ndarray]:
    """Append one node per unique element edge at its midpoint."""
    pairs = np.array(edges)
    ends = np.sort(conn[:, pairs], axis=2).reshape(-1, 2)           # (e * n_edges, 2)
    unique, inverse = np.unique(ends, axis=0, return_inverse=True)
    mid = (points[unique[:, 0]] + points[unique[:, 1]]) / 2
    ids = len(points) + inverse.reshape(len(conn), len(edges))
    return np.vstack([points, mid]), np.hstack([conn, ids])


def box_mesh(lengths, divisions, element: str = "tetra10", origin=(0.0, 0.0, 0.0)) -> HousingMesh:
    """Mesh of a solid rectangular box.

    Parameters
    ----------
    lengths : (float, float, float)
        Side lengths along x, y, z (m).
    divisions : (int, int, int)
        Cells along each side.
    element : str, optional
        Element type (see `grid_mesh`).
    origin : (float, float, float), optional
        Lower corner (m).

    Returns
    -------
    HousingMesh
        The mesh.
    """
    axes = [o + np.linspace(0.0, L, int(n) + 1) for o, L, n in zip(origin, lengths, divisions)]
    return grid_mesh(*axes, element=element)


def tube_mesh(length: float, width: float, height: float, wall: float, n_length: int,
              n_wall: int, n_side: int, element: str = "tetra10") -> HousingMesh:
    """Mesh of a thin-walled rectangular tube (box beam) along x.

    Parameters
    ----------
    length : float
        Beam length along x, from x = 0 (m).
    width, height : float
        Outer section sides along y and z, centred on the x axis (m).
    wall : float
        Wall thickness (m).
    n_length : int
        Cells along the length.
    n_wall : int
        Cells through the wall thickness.
    n_side : int
        Cells across the inner part of each side.
    element : str, optional
        Element type (see `grid_mesh`).

    Returns
    -------
    HousingMesh
        The mesh.
    """
    if not 0 < 2 * wall < min(width, height):
        raise ModelError("the wall must be thinner than half the section", "wall")

    def section(side: float) -> np.ndarray:
        inner = np.linspace(-side / 2 + wall, side / 2 - wall, n_side + 1)
        outer = np.linspace(0.0, wall, n_wall + 1)
        return np.concatenate([-side / 2 + outer[:-1], inner, side / 2 - wall + outer[1:]])

    x = np.linspace(0.0, length, n_length + 1)
    y, z = section(width), section(height)
    yc, zc = (y[:-1] + y[1:]) / 2, (z[:-1] + z[1:]) / 2
    hollow = (np.abs(yc)[:, None] < width / 2 - wall) & (np.abs(zc)[None, :] < height / 2 - wall)
    keep = np.broadcast_to(~hollow[None], (n_length, len(yc), len(zc)))
    return grid_mesh(x, y, z, element=element, keep=keep)


def ring_mesh(inner_radius: float, outer_radius: float, length: float, n_radial: int,
              n_around: int, n_axial: int, element: str = "tetra10") -> HousingMesh:
    """Mesh of a thick-walled tube about the z axis, from z = 0 to ``length``.

    Parameters
    ----------
    inner_radius, outer_radius : float
        Radii of the bore and of the outer surface (m).
    length : float
        Axial length (m).
    n_radial, n_around, n_axial : int
        Cells through the wall, around the circumference and along the axis.
    element : str, optional
        Element type (see `grid_mesh`); quadratic nodes lie on the circles.

    Returns
    -------
    HousingMesh
        The mesh.
    """
    if not 0 < inner_radius < outer_radius:
        raise ModelError("need 0 < inner_radius < outer_radius", "inner_radius")

    def polar(p: np.ndarray) -> np.ndarray:
        return np.column_stack([p[:, 0] * np.cos(p[:, 1]), p[:, 0] * np.sin(p[:, 1]), p[:, 2]])

    return grid_mesh(np.linspace(inner_radius, outer_radius, n_radial + 1),
                     np.linspace(0.0, 2 * np.pi, n_around + 1),
                     np.linspace(0.0, length, n_axial + 1), element=element, mapping=polar)
