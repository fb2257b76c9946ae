"""Housing meshes: import through meshio, unit checks, element checks.

`read_mesh` reads any volume mesh meshio reads (Gmsh ``.msh``, Abaqus
``.inp``, VTU/VTK, Nastran ``.bdf``/``.nas``, ...) and keeps its solid cells
of the supported types (`housing_models.elements.ELEMENTS`: tetra, tetra10,
hexahedron, hexahedron20). Coordinates are SI (m): a mesh drawn in mm is
refused with a hint unless ``scale`` (m per mesh unit) is given. Inverted,
degenerate or mis-ordered elements are refused with their ids (0-based
indices in file order among the kept solid cells).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drivetrain_base.validation import check_real
from drivetrain_base.errors import ModelError

from .elements import ELEMENTS

PLAUSIBLE_EXTENT = (5e-3, 20.0)
"""Range of the largest bounding-box side of a housing mesh in metres (m)."""
DEGENERATE_QUALITY = 1e-6
"""Elements whose volume / (rms edge length)^3, relative to a regular element, is below this
are degenerate (-)."""
MIDNODE_TOLERANCE = 0.3
"""Largest accepted distance of a mid-edge node from its edge midpoint, per edge length (-)."""


@dataclass(frozen=True, eq=False)
class HousingMesh:
    """A solid FE mesh in SI units.

    Parameters
    ----------
    nodes : array_like, shape (n, 3)
        Node coordinates (m).
    blocks : sequence of (str, array_like)
        Cell blocks: (meshio cell type, connectivity (e, k) of 0-based node indices).
        Element ids run over the blocks in order.

    Examples
    --------
    >>> from housing_models.structured import box_mesh
    >>> mesh = box_mesh((0.1, 0.02, 0.02), (5, 1, 1), "hexahedron")
    >>> mesh.n_nodes, mesh.n_elements
    (24, 5)
    """

    nodes: np.ndarray
    blocks: tuple[tuple[str, np.ndarray], ...]

    def __post_init__(self) -> None:
        nodes = np.array(self.nodes, dtype=float)
        if nodes.ndim != 2 or nodes.shape[1] != 3 or not np.isfinite(nodes).all():
            raise ModelError("must be a finite (n, 3) array of coordinates (m)", "mesh.nodes")
        blocks = []
        for kind, cells in self.blocks:
            if kind not in ELEMENTS:
                raise ModelError(f"unsupported cell type {kind!r}; supported: "
                                 f"{', '.join(ELEMENTS)}", "mesh.blocks")
            conn = np.array(cells, dtype=np.int64)
            if conn.ndim != 2 or conn.shape[1] != ELEMENTS[kind].n_nodes:
                raise ModelError(f"{kind} cells need {ELEMENTS[kind].n_nodes} nodes each",
                                 "mesh.blocks")
            if conn.size and (conn.min() < 0 or conn.max() >= len(nodes)):
                raise ModelError("cells refer to nodes that do not exist", "mesh.blocks")
            conn.flags.writeable = False
            blocks.append((kind, conn))
        nodes.flags.writeable = False
        if not blocks or sum(len(c) for _, c in blocks) == 0:
            raise ModelError("the mesh has no solid cells of a supported type (tetra, tetra10, "
                             "hexahedron, hexahedron20)", "mesh")
        object.__setattr__(self, "nodes", nodes)
        object.__setattr__(self, "blocks", tuple(blocks))

    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.nodes)

    @property
    def n_elements(self) -> int:
        """Number of solid elements."""
        return sum(len(c) for _, c in self.blocks)

    @property
    def cell_types(self) -> tuple[str, ...]:
        """Cell types of the blocks."""
        return tuple(kind for kind, _ in self.blocks)

    @property
    def hash(self) -> str:
        """SHA-256 of the coordinates and connectivity (hex text)."""
        h = hashlib.sha256(np.ascontiguousarray(self.nodes).tobytes())
        for kind, conn in self.blocks:
            h.update(kind.encode())
            h.update(np.ascontiguousarray(conn, dtype=np.int64).tobytes())
        return h.hexdigest()

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corner of the node cloud (m).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Component-wise minimum and maximum.
        """
        return self.nodes.min(axis=0), self.nodes.max(axis=0)

    def to_meshio(self):
        """The mesh as a `meshio.Mesh` (SI coordinates).

        Returns
        -------
        meshio.Mesh
            Points and cell blocks.
        """
        import meshio
        index = np.int32 if self.n_nodes < 2 ** 31 else np.int64
        return meshio.Mesh(self.nodes, [(kind, conn.astype(index)) for kind, conn in self.blocks])

    def write(self, path: str | Path) -> None:
        """Write the mesh with meshio (format from the file suffix).

        Parameters
        ----------
        path : str or Path
            Target file, e.g. ``housing.vtu`` or ``housing.msh``.
        """
        self.to_meshio().write(str(path))


def read_mesh(path: str | Path, scale: float | None = None, check: bool = True) -> HousingMesh:
    """Read a solid mesh with meshio, in metres.

    Parameters
    ----------
    path : str or Path
        Mesh file (``.msh``, ``.inp``, ``.vtu``, ``.vtk``, ``.bdf``, ...).
    scale : float, optional
        Metres per mesh unit (1e-3 for a mesh drawn in mm). Without it the mesh
        must already be in metres: a largest extent outside `PLAUSIBLE_EXTENT`
        is refused (m).
    check : bool, optional
        Run `check_elements` (inverted, degenerate, mis-ordered cells).

    Returns
    -------
    HousingMesh
        The solid cells of supported types and the nodes they use.
    """
    import meshio
    file = Path(path)
    if not file.is_file():
        raise ModelError("no such mesh file", str(file))
    try:
        raw = meshio.read(str(file))
    except (Exception, SystemExit) as exc:  # meshio raises many kinds, or exits, on bad files
        detail = f": {exc}" if str(exc) and not isinstance(exc, SystemExit) else ""
        raise ModelError(f"meshio cannot read the mesh (format from the file suffix "
                         f"{file.suffix!r}){detail}", str(file)) from None
    try:
        return mesh_from_arrays(raw.points, [(c.type, c.data) for c in raw.cells],
                                scale=scale, check=check)
    except ModelError as exc:
        raise exc.under(str(file)) from None


def mesh_from_arrays(points, cells, scale: float | None = None, check: bool = True) -> HousingMesh:
    """Build a `HousingMesh` from points and cell blocks of any types.

    Cells of other types (triangles, lines, vertices) are dropped, and so are
    the nodes no solid cell uses.

    Parameters
    ----------
    points : array_like, shape (n, 2 or 3)
        Node coordinates in mesh units.
    cells : sequence of (str, array_like)
        meshio cell blocks.
    scale : float, optional
        Metres per mesh unit; see `read_mesh` (m).
    check : bool, optional
        Run `check_elements`.

    Returns
    -------
    HousingMesh
        The mesh in metres.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise ModelError("points must be an (n, 3) array", "mesh.nodes")
    if pts.shape[1] == 2:
        raise ModelError("a 2-D mesh cannot describe a housing: solid cells are needed", "mesh")
    solid = [(kind, np.asarray(conn)) for kind, conn in cells if kind in ELEMENTS]
    if not solid:
        found = sorted({kind for kind, _ in cells}) or ["none"]
        raise ModelError(f"no solid cells of a supported type (tetra, tetra10, hexahedron, "
                         f"hexahedron20); found {', '.join(found)}", "mesh")
    used = np.unique(np.concatenate([c.ravel() for _, c in solid]))
    remap = np.full(len(pts), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    nodes = pts[used] * _scale(pts[used], scale)
    mesh = HousingMesh(nodes, tuple((kind, remap[c]) for kind, c in solid))
    if check:
        check_elements(mesh)
    return mesh


def _scale(points: np.ndarray, scale: float | None) -> float:
    extent = float((points.max(axis=0) - points.min(axis=0)).max())
    if scale is not None:
        return check_real(scale, "scale", unit="m", minimum=0.0, strict_minimum=True)
    lo, hi = PLAUSIBLE_EXTENT
    if lo <= extent <= hi:
        return 1.0
    hint = ""
    for name, factor in (("mm", 1e-3), ("cm", 1e-2), ("um", 1e-6)):
        if lo <= extent * factor <= hi:
            hint = f"; if it is drawn in {name}, pass scale={factor:g}"
            break
    raise ModelError(f"the mesh spans {extent:g} units: as metres that is outside the "
                     f"plausible housing size {lo:g} to {hi:g} m{hint}", "scale")


def _ids_text(ids: np.ndarray, limit: int = 20) -> str:
    shown = ", ".join(str(int(i)) for i in ids[:limit])
    return shown + (f", ... ({len(ids)} in all)" if len(ids) > limit else "")


def check_elements(mesh: HousingMesh) -> None:
    """Refuse inverted, degenerate and mis-ordered elements, naming their ids.

    Checks, per element: the Jacobian determinant at the corners and at the
    quadrature points is positive (a negative one is an inverted or
    wrongly numbered element); the volume relative to that of a regular
    element with the same rms edge length is at least `DEGENERATE_QUALITY`;
    mid-edge nodes lie within `MIDNODE_TOLERANCE` edge lengths of their edge
    midpoints.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    """
    offset = 0
    for kind, conn in mesh.blocks:
        elem = ELEMENTS[kind]
        x = mesh.nodes[conn]                                     # (e, k, 3)
        _check_midnodes(elem, x, offset)
        corners = elem.corner_points
        points = np.vstack([corners, elem.rule(elem.stiffness_order)[0]])
        _, dN = elem.shape(points)
        jac = np.einsum("ekd,qkf->eqdf", x, dN)
        det = np.linalg.det(jac)
        bad = np.flatnonzero((det <= 0).any(axis=1))
        if bad.size:
            raise ModelError(f"{bad.size} inverted {kind} element(s) (Jacobian determinant "
                             f"<= 0; wrong node order or a folded element), ids: "
                             f"{_ids_text(bad + offset)}", "mesh")
        _check_quality(elem, x, det, offset)
        offset += len(conn)


def _check_midnodes(elem, x: np.ndarray, offset: int) -> None:
    if not elem.edges:
        return
    pairs = np.array(elem.edges)
    a, b = x[:, pairs[:, 0]], x[:, pairs[:, 1]]
    length = np.linalg.norm(b - a, axis=2)
    off = np.linalg.norm(x[:, elem.corners:] - (a + b) / 2, axis=2)
    bad = np.flatnonzero((off > MIDNODE_TOLERANCE * length).any(axis=1))
    if bad.size:
        raise ModelError(f"{bad.size} {elem.name} element(s) with mid-edge nodes away from "
                         f"their edges (node order not VTK/meshio?), ids: "
                         f"{_ids_text(bad + offset)}", "mesh")


def _check_quality(elem, x: np.ndarray, det: np.ndarray, offset: int) -> None:
    c = x[:, :elem.corners]
    if elem.simplex:
        pairs = [(0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3)]
        volume = det[:, 0] / 6.0
        regular = 1.0 / (6.0 * np.sqrt(2.0))
    else:
        pairs = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
                 (0, 4), (1, 5), (2, 6), (3, 7)]
        volume = 8.0 * det[:, :8].mean(axis=1)
        regular = 1.0
    edges = np.stack([c[:, j] - c[:, i] for i, j in pairs], axis=1)
    rms = np.sqrt((edges ** 2).sum(axis=2).mean(axis=1))
    quality = volume / (regular * rms ** 3)
    bad = np.flatnonzero(quality < DEGENERATE_QUALITY)
    if bad.size:
        raise ModelError(f"{bad.size} degenerate {elem.name} element(s) (flat or collapsed, "
                         f"relative volume below {DEGENERATE_QUALITY:g}), ids: "
                         f"{_ids_text(bad + offset)}", "mesh")
