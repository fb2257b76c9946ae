"""Housings from Nastran files: BDF meshes, DMIG and OP4 matrices, through pyNastran.

pyNastran (the ``nastran`` extra) parses and writes the cards; this module
maps them onto the housing side:

- `read_bdf`: GRID, CTETRA (4 or 10 nodes), CHEXA (8 or 20 nodes), PSOLID and
  MAT1 of a bulk-data file -> `NastranMesh` (a `HousingMesh` in metres, its
  `Material` and the GRID id of every node), ready for `assemble`; GRIDs in
  local coordinate systems (CORD1/2 R, C, S) are placed in the basic system;
  `write_bdf` writes a `HousingMesh` and its material back.
- `read_dmig` / `write_dmig`: DMIG matrices (e.g. ``KAAX``, ``MAAX`` of a
  punch file) -> `NastranMatrix` (a symmetric sparse matrix and the
  ``(grid, component)`` label of each row), with `NastranMatrix.dof_index` to
  name the boundary DOFs of `craig_bampton`; `fe_model_from_dmig` puts Nastran's
  matrices on the deck's mesh for `reduce_housing` (bores and feet by geometry).
- `read_op4` / `write_op4`: OP4 matrices -> plain arrays, e.g. reduced
  ``KAA``/``MAA``; ASCII is written and tested, binary files go to pyNastran's
  reader untested (its binary writer fails, so no test file can be made).

Units: Nastran has none; a deck in N, mm, t (tonne) is common. ``scale``
(metres per length unit) scales the GRID coordinates as in `read_mesh`, and
the material values are taken as given in SI (Pa, kg/m^3) unless
``stress_scale`` and ``density_scale`` say otherwise (1e6 and 1e12 for
N-mm-t). Node order: Nastran CTETRA10 and CHEXA8 are in VTK order already;
CHEXA20 lists the vertical mid-edge nodes (G13-G16) before the top ones
(G17-G20), VTK the other way round, and is reordered.
"""

from __future__ import annotations

import io
import re
from contextlib import redirect_stdout
from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Mapping, Sequence

import numpy as np
import scipy.sparse as sp

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.errors import ModelError
from drivetrain_base.material import Material
from drivetrain_base.validation import check_real

from .fe import FEModel
from .mesh import HousingMesh, mesh_from_arrays

SOLID_CARDS: dict[str, dict[int, str]] = {
    "CTETRA": {4: "tetra", 10: "tetra10"},
    "CHEXA": {8: "hexahedron", 20: "hexahedron20"},
}
"""Solid element cards read, by number of nodes: the `HousingMesh` cell type."""
_NASTRAN_HEX20_TO_VTK = np.r_[0:12, 16:20, 12:16]
_VTK_HEX20_TO_NASTRAN = np.argsort(_NASTRAN_HEX20_TO_VTK)
_INSTALL_HINT = "reading Nastran files needs pyNastran: pip install 'drivetrain_mbs[nastran]'"

MatrixForm = Literal["symmetric", "square", "rectangular"]
"""Storage form of an OP4 matrix (OP4 form codes 6, 1, 2)."""
_OP4_FORMS: dict[str, int] = {"square": 1, "rectangular": 2, "symmetric": 6}


def _bdf_class():
    try:
        from pyNastran.bdf.bdf import BDF
    except ImportError as exc:   # optional dependency
        raise ImportError(_INSTALL_HINT) from exc
    return BDF


def _op4_class():
    try:
        from pyNastran.op4.op4 import OP4
    except ImportError as exc:   # optional dependency
        raise ImportError(_INSTALL_HINT) from exc
    return OP4


def _quiet_log():
    from cpylog import SimpleLogger   # installed with pyNastran
    return SimpleLogger(level="error")


@dataclass(frozen=True, eq=False)
class NastranMesh:
    """A housing mesh read from a Nastran bulk-data file.

    Parameters
    ----------
    mesh : HousingMesh
        The solid elements, coordinates in metres.
    material : Material
        The (single) MAT1 material the PSOLIDs refer to, in SI units.
    grid_ids : numpy.ndarray of int
        Nastran GRID id of each mesh node (mesh node order).
    element_ids : numpy.ndarray of int
        Nastran element id of each cell, in the order of the mesh blocks.
    """

    mesh: HousingMesh
    material: Material
    grid_ids: np.ndarray
    element_ids: np.ndarray

    def node_index(self, grid_id: int) -> int:
        """Mesh node index of a GRID id.

        Parameters
        ----------
        grid_id : int
            The Nastran GRID id.

        Returns
        -------
        int
            0-based node index in `mesh`.
        """
        hits = np.flatnonzero(self.grid_ids == int(grid_id))
        if hits.size == 0:
            raise ModelError(f"GRID {grid_id} is not a node of the solid mesh", "grid_id")
        return int(hits[0])


def _read_deck(path: str | Path):
    file = Path(path)
    if not file.is_file():
        raise ModelError("no such Nastran file", str(file))
    model = _bdf_class()(log=_quiet_log())
    punch = "BEGIN BULK" not in file.read_text(errors="replace").upper()
    try:
        with redirect_stdout(io.StringIO()):
            model.read_bdf(str(file), xref=False, punch=punch)
    except Exception as exc:  # pyNastran raises many kinds; its message names card and field
        message = _first_line(exc)
        raise ModelError(f"pyNastran cannot read the file: {message}",
                         _card_path(str(file), message)) from None
    return model


def _card_path(file: str, message: str) -> str:
    """``file.CARD.id`` when pyNastran's message shows the card, else the file."""
    card = re.search(r"card=\[\s*'([A-Z0-9]+)\*?',\s*'(\d+)'", message)
    return f"{file}.{card.group(1)}.{card.group(2)}" if card else file


def _first_line(exc: Exception) -> str:
    text = str(exc).strip() or type(exc).__name__
    return re.sub(r"\s+", " ", text)[:400]


def read_bdf(path: str | Path, *, scale: float | None = None, stress_scale: float = 1.0,
             density_scale: float = 1.0, ignore_cards: Sequence[str] = (),
             check: bool = True) -> NastranMesh:
    """Read the solid mesh and material of a Nastran bulk-data file.

    Parameters
    ----------
    path : str or Path
        The ``.bdf``/``.dat``/``.nas``/``.pch`` file (full deck or bulk data only).
    scale : float, optional
        Metres per length unit of the GRIDs (1e-3 for mm); without it the
        coordinates must be metres (see `read_mesh`) (m).
    stress_scale : float, optional
        Pascals per stress unit of MAT1 E (1e6 for N/mm^2) (Pa).
    density_scale : float, optional
        kg/m^3 per density unit of MAT1 RHO (1e12 for t/mm^3) (kg/m^3).
    ignore_cards : sequence of str, optional
        Element, rigid-element and mass cards to leave out (e.g. ``("RBE2", "CONM2")``:
        the bores are modelled by `Bore` instead). Any other such card that is not a
        solid is refused, so that nothing of the model is dropped silently.
    check : bool, optional
        Run `check_elements` on the mesh.

    Returns
    -------
    NastranMesh
        Mesh, material and the Nastran ids.
    """
    file = Path(path)
    stress = check_real(stress_scale, "stress_scale", unit="Pa", minimum=0.0, strict_minimum=True)
    density = check_real(density_scale, "density_scale", unit="kg/m^3", minimum=0.0,
                         strict_minimum=True)
    model = _read_deck(file)
    try:
        grid_ids, points = _grids(model)
        _refuse_unread(model, {str(c).upper() for c in ignore_cards})
        blocks, element_ids, pids = _solids(model, grid_ids)
        mesh = mesh_from_arrays(points, blocks, scale=scale, check=check)
        material = _material(model, pids, stress, density)
    except ModelError as exc:
        raise exc.under(str(file)) from None
    used = np.unique(np.concatenate([conn.ravel() for _, conn in blocks]))
    return NastranMesh(mesh, material, grid_ids[used], element_ids)


def _grids(model) -> tuple[np.ndarray, np.ndarray]:
    if not model.nodes:
        raise ModelError("the file has no GRID cards", "GRID")
    ids = np.array(sorted(model.nodes), dtype=np.int64)
    local = [nid for nid in ids if model.nodes[nid].cp not in (0, None)]
    if not local:
        return ids, np.array([model.nodes[nid].xyz for nid in ids], dtype=float)
    missing = [nid for nid in local if model.nodes[nid].cp not in model.coords]
    if missing:
        nid = missing[0]
        raise ModelError(f"GRID {nid} is given in coordinate system CP={model.nodes[nid].cp},"
                         f" which the file does not define", f"GRID.{nid}.CP")
    _cross_reference_grids(model)
    return ids, np.array([model.nodes[nid].get_position() for nid in ids], dtype=float)


def _cross_reference_grids(model) -> None:
    """Resolve the coordinate systems of the GRIDs only (elements are read by id)."""
    off = dict.fromkeys(("xref_elements", "xref_nodes_with_elements", "xref_properties",
                         "xref_masses", "xref_materials", "xref_loads", "xref_constraints",
                         "xref_aero", "xref_sets", "xref_optimization"), False)
    try:
        model.cross_reference(xref_nodes=True, **off)
    except Exception as exc:  # pyNastran raises many kinds on bad coordinate cards
        raise ModelError(f"pyNastran cannot place the GRIDs in the basic system: "
                         f"{_first_line(exc)}", "CORD") from None


def _refuse_unread(model, ignored: set[str]) -> None:
    cards = [*model.elements.values(), *model.rigid_elements.values(), *model.masses.values()]
    other = sorted({c.type for c in cards} - set(SOLID_CARDS) - ignored)
    if other:
        raise ModelError(f"cards other than {', '.join(SOLID_CARDS)} are not read: "
                         f"{', '.join(other)}; pass ignore_cards={tuple(other)!r} to leave "
                         f"them out", other[0])


def _solids(model, grid_ids: np.ndarray):
    by_type: dict[str, list] = {}
    for eid in sorted(model.elements):
        element = model.elements[eid]
        if element.type not in SOLID_CARDS:
            continue
        by_type.setdefault(_cell_type(element), []).append(element)
    blocks, eids, pids = [], [], set()
    for kind, elements in by_type.items():
        conn = _node_indices(grid_ids, elements)
        if kind == "hexahedron20":
            conn = conn[:, _NASTRAN_HEX20_TO_VTK]
        blocks.append((kind, conn))
        eids.extend(e.eid for e in elements)
        pids.update(e.pid for e in elements)
    return blocks, np.array(eids, dtype=np.int64), pids


def _node_indices(grid_ids: np.ndarray, elements: list) -> np.ndarray:
    """0-based node indices of the elements' GRIDs; a GRID that does not exist is refused."""
    nodes = np.array([_node_ids(e) for e in elements], dtype=np.int64)
    index = np.minimum(np.searchsorted(grid_ids, nodes), len(grid_ids) - 1)
    bad = np.flatnonzero((grid_ids[index] != nodes).any(axis=1))
    if bad.size:
        element = elements[bad[0]]
        missing = sorted(set(nodes[bad[0]].tolist()) - set(grid_ids.tolist()))
        raise ModelError(f"{element.type} {element.eid} refers to GRID {missing[0]}, which "
                         f"the file does not define", f"{element.type}.{element.eid}.G")
    return index


def _cell_type(element) -> str:
    nodes = element.node_ids
    kinds = SOLID_CARDS[element.type]
    if len(nodes) not in kinds or any(n is None for n in nodes):
        raise ModelError(f"{element.type} {element.eid} has {sum(n is not None for n in nodes)}"
                         f" nodes; read are {' or '.join(map(str, kinds))} (no partial "
                         f"mid-edge nodes)", f"{element.type}.{element.eid}.G")
    return kinds[len(nodes)]


def _node_ids(element) -> list[int]:
    return [int(n) for n in element.node_ids]


def _material(model, pids: set, stress: float, density: float) -> Material:
    missing = sorted(pid for pid in pids if pid not in model.properties)
    if missing:
        raise ModelError(f"elements refer to property {missing[0]}, which is not defined",
                         f"PSOLID.{missing[0]}")
    shells = sorted(pid for pid in pids if model.properties[pid].type != "PSOLID")
    if shells:
        raise ModelError(f"solid elements refer to property {shells[0]}, a "
                         f"{model.properties[shells[0]].type}, not a PSOLID", f"PSOLID.{shells[0]}")
    mids = sorted({model.properties[pid].mid for pid in pids})
    if len(mids) != 1:
        raise ModelError(f"the solids use {len(mids)} materials ({mids}); the housing FE "
                         f"model has one", "PSOLID.MID")
    mat = model.materials.get(mids[0])
    if mat is None or mat.type != "MAT1":
        raise ModelError(f"material {mids[0]} must be a MAT1 card", f"MAT1.{mids[0]}")
    if not mat.rho:
        raise ModelError(f"MAT1 {mat.mid} has no density: the mass matrix needs it",
                         f"MAT1.{mat.mid}.RHO")
    return Material(f"mat1_{mat.mid}", youngs_modulus=mat.e * stress,
                    poissons_ratio=mat.nu, density=mat.rho * density)


def write_bdf(path: str | Path, mesh: HousingMesh, material: Material, *,
              grid_ids: Sequence[int] | None = None) -> Path:
    """Write a housing mesh and its material as a Nastran SOL 103 deck (SI units).

    Parameters
    ----------
    path : str or Path
        Target file; written atomically.
    mesh : HousingMesh
        The mesh (tetra, tetra10, hexahedron, hexahedron20).
    material : Material
        Written as MAT1 1 (E, nu, rho in Pa, -, kg/m^3), PSOLID 1 refers to it.
    grid_ids : sequence of int, optional
        GRID id of each node; default 1, 2, ... in node order.

    Returns
    -------
    Path
        The file written.
    """
    ids = np.arange(1, mesh.n_nodes + 1) if grid_ids is None else np.asarray(grid_ids, int)
    if ids.shape != (mesh.n_nodes,) or len(np.unique(ids)) != len(ids) or ids.min() < 1:
        raise ModelError("must give one distinct positive id per node", "grid_ids")
    model = _bdf_class()(log=_quiet_log())
    for nid, xyz in zip(ids, mesh.nodes):
        model.add_grid(int(nid), [float(v) for v in xyz])
    model.add_mat1(1, material.youngs_modulus, None, material.poissons_ratio,
                   rho=material.density, comment=f"material {material.name}, SI units")
    model.add_psolid(1, 1)
    _full_deck(model, f"housing mesh, {mesh.n_nodes} nodes, SI units (m, kg, s)")
    eid = 1
    for kind, conn in mesh.blocks:
        for cell in ids[conn[:, _VTK_HEX20_TO_NASTRAN] if kind == "hexahedron20" else conn]:
            _add_solid(model, kind, eid, [int(n) for n in cell])
            eid += 1
    return _write_model(model, Path(path))


def _full_deck(model, title: str) -> None:
    """Executive and case control of a free-free modal run (SOL 103, 20 modes by Lanczos),
    a complete modal deck, which readers that need BEGIN BULK (meshio) also read."""
    from pyNastran.bdf.case_control_deck import CaseControlDeck
    model.sol = 103
    model.executive_control_lines = ["SOL 103", "CEND"]
    model.case_control_deck = CaseControlDeck([f"TITLE = {title}", "METHOD = 1"],
                                              log=model.log)
    model.add_eigrl(1, nd=20)


def _add_solid(model, kind: str, eid: int, nodes: list[int]) -> None:
    if kind.startswith("tetra"):
        model.add_ctetra(eid, 1, nodes)
    else:
        model.add_chexa(eid, 1, nodes)


def _write_model(model, file: Path) -> Path:
    buffer = io.StringIO()
    model.write_bdf(buffer, size=16, enddata=True, close=False)
    text = re.sub(r"\n {8}(?=[^\n]*\S)", "\n+       ", buffer.getvalue())
    atomic_write(file, text.encode())
    return file


@dataclass(frozen=True, eq=False)
class NastranMatrix:
    """A DMIG matrix with the Nastran label of each row and column.

    Parameters
    ----------
    name : str
        The DMIG name (e.g. ``KAAX``).
    matrix : scipy.sparse.csr_matrix
        The matrix, both triangles stored (units of the file).
    dofs : tuple of (int, int)
        ``(grid, component)`` of each row and column, component 1-6 (or 0 for a scalar point).
    """

    name: str
    matrix: sp.csr_matrix
    dofs: tuple[tuple[int, int], ...]

    def dof_index(self, dofs: Sequence[tuple[int, int]]) -> np.ndarray:
        """Row indices of ``(grid, component)`` labels, e.g. the boundary of `craig_bampton`.

        Parameters
        ----------
        dofs : sequence of (int, int)
            The labels.

        Returns
        -------
        numpy.ndarray of int
            0-based row indices, in the order given.
        """
        index = {dof: i for i, dof in enumerate(self.dofs)}
        missing = [tuple(d) for d in dofs if tuple(d) not in index]
        if missing:
            raise ModelError(f"DMIG {self.name} has no row {missing[0]} (grid, component)",
                             "dofs")
        return np.array([index[tuple(d)] for d in dofs], dtype=np.int64)


def read_dmig(path: str | Path, names: Sequence[str] | None = None) -> dict[str, NastranMatrix]:
    """Read the real symmetric DMIG matrices of a bulk-data or punch file.

    Parameters
    ----------
    path : str or Path
        The file.
    names : sequence of str, optional
        Matrices to return (e.g. ``("KAAX", "MAAX")``); default all.

    Returns
    -------
    dict of str to NastranMatrix
        By DMIG name, rows ordered by (grid, component).
    """
    file = Path(path)
    model = _read_deck(file)
    wanted = list(model.dmig) if names is None else [str(n).upper() for n in names]
    missing = [n for n in wanted if n not in model.dmig]
    if missing or not wanted:
        raise ModelError(f"no DMIG {missing[0] if missing else 'matrix'} in the file "
                         f"(it has: {', '.join(model.dmig) or 'none'})", str(file))
    try:
        return {name: _dmig_matrix(model.dmig[name]) for name in wanted}
    except ModelError as exc:
        raise exc.under(str(file)) from None


def _dmig_matrix(card) -> NastranMatrix:
    key = f"DMIG.{card.name}"
    if card.matrix_form != 6 or card.is_complex:
        raise ModelError(f"only real symmetric DMIG (IFO=6, TIN=1 or 2) are read; this one has "
                         f"IFO={card.matrix_form}, TIN={card.tin}", key)
    rows = [tuple(int(v) for v in gc) for gc in np.asarray(card.GCi).reshape(-1, 2)]
    cols = [tuple(int(v) for v in gc) for gc in np.asarray(card.GCj).reshape(-1, 2)]
    dofs = tuple(sorted(set(rows) | set(cols)))
    index = {dof: i for i, dof in enumerate(dofs)}
    i = np.array([index[r] for r in rows])
    j = np.array([index[c] for c in cols])
    values = np.asarray(card.Real, dtype=float)
    if not np.isfinite(values).all():
        raise ModelError("contains non-finite entries", key)
    return NastranMatrix(card.name, _symmetric(i, j, values, len(dofs), key), dofs)


def _symmetric(i: np.ndarray, j: np.ndarray, values: np.ndarray, n: int, key: str):
    """Full matrix from IFO=6 entries: each pair (i, j) once, in either triangle; a pair
    given twice (both triangles) must agree."""
    lo, hi = np.maximum(i, j), np.minimum(i, j)
    pairs, first, count = np.unique(lo * n + hi, return_index=True, return_counts=True)
    if (count > 1).any():
        kept = sp.coo_matrix((values[first], (lo[first], hi[first])), shape=(n, n)).tocsr()
        again = sp.coo_matrix((values, (lo, hi)), shape=(n, n)).tocsr()
        expected = kept.multiply(sp.coo_matrix((count, (lo[first], hi[first])), shape=(n, n)))
        if abs(again - expected).max() > 1e-9 * max(abs(values).max(), 1e-300):
            raise ModelError("gives an entry on both sides of the diagonal with different "
                             "values (not symmetric)", key)
    lower = sp.coo_matrix((values[first], (lo[first], hi[first])), shape=(n, n)).tocsr()
    return (lower + sp.tril(lower, -1).T).tocsr()


def fe_dofs(grid_ids: Sequence[int]) -> tuple[tuple[int, int], ...]:
    """``(grid, component)`` labels of the node-major DOFs of `assemble` (components 1-3).

    Parameters
    ----------
    grid_ids : sequence of int
        GRID id of each mesh node (e.g. `NastranMesh.grid_ids`).

    Returns
    -------
    tuple of (int, int)
        ``3 * n_nodes`` labels: DOF ``3 * node + d`` is ``(grid_ids[node], d + 1)``.
    """
    return tuple((int(g), c) for g in grid_ids for c in (1, 2, 3))


def fe_model_from_dmig(deck: NastranMesh, stiffness: NastranMatrix,
                       mass: NastranMatrix) -> FEModel:
    """An `FEModel` of the deck's mesh with the stiffness and mass Nastran assembled.

    For `reduce_housing`: the bores and feet are found on the mesh geometry, the
    matrices are Nastran's own (e.g. ``KAAX``/``MAAX`` punched with
    ``PARAM,EXTOUT,DMIGPCH`` of the free, unconstrained structure), reordered to the
    node-major DOFs of `assemble`.

    Parameters
    ----------
    deck : NastranMesh
        The mesh read with `read_bdf` from the same model.
    stiffness, mass : NastranMatrix
        The DMIG matrices (N/m and kg in SI; scale them before if the deck is not SI).
        They must hold the translations (components 1-3) of every mesh node; rows of
        other DOFs must be zero (solids have no rotations).

    Returns
    -------
    FEModel
        Mesh and material of ``deck``, the DMIG matrices.
    """
    order = {}
    for key, matrix in (("stiffness", stiffness), ("mass", mass)):
        order[key] = _fe_order(matrix, deck, key)
    K = stiffness.matrix[order["stiffness"]][:, order["stiffness"]].tocsr()
    M = mass.matrix[order["mass"]][:, order["mass"]].tocsr()
    return FEModel(deck.mesh, deck.material, M, K)


def _fe_order(matrix: NastranMatrix, deck: NastranMesh, key: str) -> np.ndarray:
    index = {dof: i for i, dof in enumerate(matrix.dofs)}
    wanted = fe_dofs(deck.grid_ids)
    missing = [dof for dof in wanted if dof not in index]
    if missing:
        raise ModelError(f"DMIG {matrix.name} has no row for {missing[0]} (grid, component) "
                         f"of the mesh ({len(missing)} missing)", key)
    rows = np.array([index[dof] for dof in wanted])
    rest = np.setdiff1d(np.arange(len(matrix.dofs)), rows)
    if rest.size and abs(matrix.matrix[rest]).max() > 1e-12 * abs(matrix.matrix).max():
        raise ModelError(f"DMIG {matrix.name} couples DOFs the solid mesh does not have, e.g. "
                         f"{matrix.dofs[rest[0]]} (grid, component)", key)
    return rows


def write_dmig(path: str | Path, matrices: Mapping[str, tuple]) -> Path:
    """Write real symmetric matrices as DMIG cards (lower triangle, large field, double).

    Parameters
    ----------
    path : str or Path
        Target bulk-data file; written atomically.
    matrices : mapping of str to (matrix, dofs)
        DMIG name (at most 8 characters) -> (symmetric square matrix, dense or
        sparse, in the units of the model; its ``(grid, component)`` row labels).
        The 16-character fields keep 10 significant digits.

    Returns
    -------
    Path
        The file written.
    """
    model = _bdf_class()(log=_quiet_log())
    for name, (matrix, dofs) in matrices.items():
        _add_dmig(model, _dmig_name(name), matrix, list(dofs))
    return _write_model(model, Path(path))


def _dmig_name(name: str) -> str:
    text = str(name).upper()
    if not re.fullmatch(r"[A-Z][A-Z0-9]{0,7}", text):
        raise ModelError(f"DMIG name {name!r} must be 1-8 letters/digits starting with a "
                         f"letter", "matrices")
    return text


def _add_dmig(model, name: str, matrix, dofs: list) -> None:
    A = sp.csr_matrix(matrix, dtype=float)
    if A.shape != (len(dofs), len(dofs)) or abs(A - A.T).max() > 1e-12 * abs(A).max():
        raise ModelError("must be a symmetric square matrix with one label per row",
                         f"matrices.{name}")
    labels = [tuple(int(v) for v in d) for d in dofs]
    sort = np.array(sorted(range(len(labels)), key=labels.__getitem__))
    dofs = [labels[k] for k in sort]                       # the triangle in label order
    low = sp.tril(A[sort][:, sort]).tocoo()
    order = np.lexsort((low.row, low.col))
    gcj = [tuple(dofs[c]) for c in low.col[order]]
    gci = [tuple(dofs[r]) for r in low.row[order]]
    model.add_dmig(name, 6, 2, 2, 0, None, gcj, gci, Real=list(low.data[order]))


def read_op4(path: str | Path, names: Sequence[str] | None = None) -> dict[str, np.ndarray]:
    """Read matrices from an OP4 file (ASCII or binary, as pyNastran reads them).

    Parameters
    ----------
    path : str or Path
        The file.
    names : sequence of str, optional
        Matrices to return; default all.

    Returns
    -------
    dict of str to numpy.ndarray
        Dense real arrays by name (units of the file).
    """
    file = Path(path)
    if not file.is_file():
        raise ModelError("no such OP4 file", str(file))
    try:
        with redirect_stdout(io.StringIO()):
            found = _op4_class()(log=_quiet_log()).read_op4(str(file))
    except Exception as exc:  # pyNastran raises many kinds on a bad file
        raise ModelError(f"pyNastran cannot read the OP4 file: {_first_line(exc)}",
                         str(file)) from None
    wanted = list(found) if names is None else [str(n).upper() for n in names]
    missing = [n for n in wanted if n not in found]
    if missing or not wanted:
        raise ModelError(f"no matrix {missing[0] if missing else ''} in the OP4 file (it has: "
                         f"{', '.join(found) or 'none'})", str(file))
    return {name: _op4_array(found[name], f"{file}.{name}") for name in wanted}


def _op4_array(entry, key: str) -> np.ndarray:
    data = getattr(entry, "data", entry)
    if isinstance(data, tuple):        # pyNastran < 1.4: (form, matrix)
        data = data[1]
    array = data.toarray() if sp.issparse(data) else np.asarray(data)
    if np.iscomplexobj(array) or not np.isfinite(array).all():
        raise ModelError("must be a finite real matrix", key)
    return np.array(array, dtype=float)


def write_op4(path: str | Path, matrices: Mapping[str, np.ndarray], *,
              form: MatrixForm = "symmetric") -> Path:
    """Write real matrices to an ASCII OP4 file (double precision).

    Parameters
    ----------
    path : str or Path
        Target file; written atomically.
    matrices : mapping of str to array_like
        Name (at most 8 characters) -> 2-D real matrix (units of the model).
    form : {"symmetric", "square", "rectangular"}, optional
        OP4 form code written for every matrix.

    Returns
    -------
    Path
        The file written.
    """
    if form not in _OP4_FORMS:
        raise ModelError(f"unknown form {form!r}; known: {', '.join(_OP4_FORMS)}", "form")
    arrays = {_dmig_name(k): np.asarray(v, dtype=float) for k, v in matrices.items()}
    if any(a.ndim != 2 or not np.isfinite(a).all() for a in arrays.values()):
        raise ModelError("every matrix must be a finite 2-D array", "matrices")
    file = Path(path)
    temporary = file.with_name(f".tmp-op4-{file.name}")
    op4 = _op4_class()(log=_quiet_log())
    op4.write_op4(str(temporary), {k: (_OP4_FORMS[form], a) for k, a in arrays.items()},
                  name_order=list(arrays), is_binary=False, precision="double")
    atomic_write(file, temporary.read_bytes())
    temporary.unlink()
    return file
