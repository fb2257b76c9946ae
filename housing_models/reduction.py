"""Craig-Bampton reduction of a housing FE model with rigid-ring bores and fixed feet.

Interfaces (Hurty-Craig-Bampton with RBE2 rings, as `exudyn.FEM`'s
``FEMinterface.ComputeHurtyCraigBamptonModes(..., HCBstaticModeSelection.RBE2)``):

- the nodes of all feet form the reference interface; they are held fixed
  (the housing is grounded at its feet);
- the nodes of each bore move as a rigid ring with the six coordinates of a
  virtual node at the bore centre: u_j = t + theta x (p_j - c);
- the interior is spanned by the static constraint modes of the bore
  coordinates and ``n_modes`` fixed-interface modes (bores and feet held).

Two implementations give the same subspace: ``method="native"`` ties the
rings by an exact sparse transformation and calls `craig_bampton` (one
Cholesky factorisation serves constraint modes and eigen-solve);
``method="exudyn"`` calls ``exudyn.FEM``. Either way the basis is then
normalised so that each bore's six coordinates are exactly its centre's
rigid motion.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from drivetrain_base.validation import check_choice, check_int
from drivetrain_base.errors import ModelError

from .craig_bampton import craig_bampton
from .fe import FEModel, rigid_body_modes
from .interfaces import Bore, Foot, select_interfaces
from .surface import surface_triangles

if TYPE_CHECKING:
    from collections.abc import Sequence

    from exudyn.FEM import FEMinterface
    from numpy.typing import ArrayLike

    from .solvers import SparseSolver

METHODS = ("native", "exudyn")
"""Available reduction implementations."""


def housing_basis(fe: FEModel, bores: Sequence[Bore], feet: Sequence[Foot], n_modes: int,
                  method: str = "native", *, solver: SparseSolver = "auto"
                  ) -> tuple[np.ndarray, dict]:
    """Craig-Bampton basis of a grounded housing, in normalised interface coordinates.

    Parameters
    ----------
    fe : FEModel
        Assembled FE model.
    bores : sequence of Bore
        Bearing seats (rigid rings); their coordinates come first, in this order.
    feet : sequence of Foot
        Mounting feet (held fixed); at least one.
    n_modes : int
        Fixed-interface modes.
    method : {"native", "exudyn"}, optional
        Implementation.
    solver : {"auto", "pardiso", "cholmod", "superlu"}, optional
        Sparse factorisation of the native method (`housing_models.solvers.factorize`).

    Returns
    -------
    (numpy.ndarray, dict)
        Basis Phi (n_dofs, 6 len(bores) + n_modes) and interface node sets by name.
    """
    bores, feet = list(bores), list(feet)
    for item, cls, section in [(b, Bore, "bores") for b in bores] + [(f, Foot, "feet")
                                                                      for f in feet]:
        if not isinstance(item, cls):
            raise ModelError(f"must be a {cls.__name__}", section)
    if not feet:
        raise ModelError("at least one foot is needed: the feet are the fixed reference", "feet")
    check_choice(method, "method", METHODS)
    sets = select_interfaces(fe.mesh, bores, feet)
    limit = fe.n_dofs - 3 * sum(len(s) for s in sets.values())
    n_modes = check_int(n_modes, "n_modes", minimum=0, maximum=limit)
    if method == "native":
        phi = _native_basis(fe, sets, bores, feet, n_modes, solver)
    else:
        phi = _exudyn_basis(fe, sets, bores, feet, n_modes)
    return _normalise(phi, fe.mesh.nodes, sets, bores), sets


def ring_constraints(nodes: np.ndarray, sets: dict, bores: Sequence[Bore],
                     feet: Sequence[Foot]) -> tuple[sp.csr_matrix, np.ndarray]:
    """Sparse T with u = T q: free nodes keep their DOFs, rings follow their centres, feet fixed.

    Parameters
    ----------
    nodes : numpy.ndarray, shape (n, 3)
        Node coordinates (m).
    sets : dict
        Interface node sets (`select_interfaces`).
    bores, feet : sequence of Bore, Foot
        The interfaces.

    Returns
    -------
    (scipy.sparse.csr_matrix, numpy.ndarray)
        T (3 n, n_q) and the indices in q of the bore-centre coordinates (6 per bore).
    """
    n = len(nodes)
    tied = np.zeros(n, bool)
    for ids in sets.values():
        tied[ids] = True
    free = np.flatnonzero(~tied)
    n_free = 3 * len(free)
    rows = [(3 * free[:, None] + np.arange(3)).ravel()]
    cols = [np.arange(n_free)]
    vals = [np.ones(n_free)]
    for k, bore in enumerate(bores):
        ids = sets[bore.name]
        block = rigid_body_modes(nodes[ids], bore.center)          # (3 len(ids), 6)
        r, c = np.nonzero(block)
        rows.append((3 * ids[:, None] + np.arange(3)).ravel()[r])
        cols.append(n_free + 6 * k + c)
        vals.append(block[r, c])
    size = n_free + 6 * len(bores)
    T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(3 * n, size))
    return T, np.arange(n_free, size)


def _native_basis(fe: FEModel, sets, bores, feet, n_modes: int, solver: str) -> np.ndarray:
    T, boundary = ring_constraints(fe.mesh.nodes, sets, bores, feet)
    Kc = (T.T @ fe.stiffness @ T).tocsr()
    Mc = (T.T @ fe.mass @ T).tocsr()
    cb = craig_bampton(Mc, Kc, boundary, n_modes, solver=solver)
    return np.asarray(T @ cb.transformation)


def _exudyn_basis(fe: FEModel, sets, bores, feet, n_modes: int) -> np.ndarray:
    from exudyn.FEM import FEMinterface, HCBstaticModeSelection
    fem = FEMinterface()
    fem.nodes = {"Position": np.asarray(fe.mesh.nodes)}
    fem.massMatrix = fe.mass
    fem.stiffnessMatrix = fe.stiffness
    reference = np.concatenate([sets[f.name] for f in feet])
    node_lists = [reference] + [sets[b.name] for b in bores]
    fem.ComputeHurtyCraigBamptonModes(boundaryNodesList=node_lists, nEigenModes=n_modes,
                                      useSparseSolver=True,
                                      computationMode=HCBstaticModeSelection.RBE2,
                                      timerTreshold=10 ** 12)
    return np.asarray(fem.modeBasis["matrix"])


def fit_rows(phi: np.ndarray, nodes: np.ndarray, ids: np.ndarray, center: ArrayLike) -> np.ndarray:
    """Least-squares rigid motion (t, theta) about ``center`` of node rows of a basis.

    Parameters
    ----------
    phi : numpy.ndarray, shape (n_dofs, m)
        Basis (node-major DOFs).
    nodes : numpy.ndarray, shape (n, 3)
        Node coordinates (m).
    ids : numpy.ndarray
        Nodes of the interface.
    center : array_like, shape (3,)
        Reference point of the rigid motion (m).

    Returns
    -------
    numpy.ndarray, shape (6, m)
        Rows mapping coordinates to (t_x, t_y, t_z, theta_x, theta_y, theta_z) (m, rad).
    """
    A = rigid_body_modes(nodes[ids], center)
    dofs = (3 * ids[:, None] + np.arange(3)).ravel()
    sol, *_ = np.linalg.lstsq(A, phi[dofs], rcond=None)
    return sol


def _normalise(phi: np.ndarray, nodes: np.ndarray, sets, bores) -> np.ndarray:
    """Re-combine the static columns so that bore rows become [I 0]; sign the modes."""
    nb = 6 * len(bores)
    C = np.eye(phi.shape[1])
    if nb:
        R = np.vstack([fit_rows(phi, nodes, sets[b.name], b.center) for b in bores])
        C[:nb, :nb] = np.linalg.inv(R[:, :nb])
    modal = phi[:, nb:]
    big = modal[np.argmax(np.abs(modal), axis=0), np.arange(modal.shape[1])]
    C[nb:, nb:] = np.diag(np.where(big < 0, -1.0, 1.0))
    return phi @ C


def fem_interface(fe: FEModel, bores: Sequence[Bore], feet: Sequence[Foot], n_modes: int,
                  method: str = "native") -> FEMinterface:
    """An `exudyn.FEM.FEMinterface` with the mesh, the FE matrices and the housing basis.

    For a floating housing (elastic mounts) through Exudyn's
    ``ObjectFFRFreducedOrderInterface(fem)``: its reference frame is the feet
    (the fixed reference interface), its modes the normalised basis of
    `housing_basis` (the same coordinates as `reduce_housing`). Node sets carry
    the interface names.

    Parameters
    ----------
    fe : FEModel
        Assembled FE model.
    bores, feet : sequence of Bore, Foot
        Interfaces (see `housing_basis`).
    n_modes : int
        Fixed-interface modes.
    method : {"native", "exudyn"}, optional
        Implementation of the basis.

    Returns
    -------
    exudyn.FEM.FEMinterface
        Nodes, mass and stiffness matrices, surface triangles, node sets, mode basis.
    """
    from exudyn.FEM import FEMinterface

    phi, sets = housing_basis(fe, bores, feet, n_modes, method)
    fem = FEMinterface()
    fem.nodes = {"Position": np.asarray(fe.mesh.nodes)}
    fem.massMatrix = fe.mass
    fem.stiffnessMatrix = fe.stiffness
    fem.surface = [{"Name": "surface", "Trigs": surface_triangles(fe.mesh, corners_only=True)}]
    fem.nodeSets = [{"Name": name, "NodeNumbers": ids, "NodeWeights": np.full(len(ids), 1 / len(ids))}
                    for name, ids in sets.items()]
    fem.modeBasis = {"matrix": phi, "type": "HCBmodes"}
    fem.metaData = {"source": "housing_models", "mesh_hash": fe.mesh.hash}
    return fem
