"""Linear-elastic FE assembly: consistent mass and stiffness matrices.

Isotropic small-strain elasticity, sigma = lambda tr(eps) I + 2 mu eps, on
the elements of `housing_models.elements`. Element matrices are computed
for many elements at once (numpy einsum over elements and quadrature
points) and summed into scipy CSR matrices. Degrees of freedom are node-major:
``3 * node + direction`` (x, y, z), the layout `exudyn.FEM` expects.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from drivetrain_base.validation import check_instance, check_int
from drivetrain_base.material import Material

from .elements import ELEMENTS
from .mesh import HousingMesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

CHUNK = 4000
"""Elements per vectorised batch: bounds the memory of the element matrices."""


@dataclass(frozen=True, eq=False)
class FEModel:
    """Assembled FE matrices of a mesh.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    material : Material
        The (single) material.
    mass : scipy.sparse.csr_matrix
        Consistent mass matrix (kg), 3 DOFs per node, node-major.
    stiffness : scipy.sparse.csr_matrix
        Stiffness matrix (N/m).

    Examples
    --------
    >>> import numpy as np
    >>> from drivetrain_base.material import Material
    >>> from housing_models import assemble
    >>> from housing_models.structured import box_mesh
    >>> fe = assemble(box_mesh((0.1, 0.02, 0.01), (4, 2, 1), "tetra10"), Material.steel())
    >>> round(fe.total_mass(), 6) == round(7850 * 0.1 * 0.02 * 0.01, 6)
    True
    """

    mesh: HousingMesh
    material: Material
    mass: sp.csr_matrix
    stiffness: sp.csr_matrix

    @property
    def n_dofs(self) -> int:
        """Number of degrees of freedom (3 per node)."""
        return 3 * self.mesh.n_nodes

    def total_mass(self) -> float:
        """Mass of the body from the mass matrix: u^T M u for a unit translation (kg)."""
        u = np.zeros(self.n_dofs)
        u[0::3] = 1.0
        return float(u @ (self.mass @ u))

    def rigid_body_modes(self, center: ArrayLike | None = None) -> np.ndarray:
        """The six rigid-body displacement fields (translations, rotations about ``center``).

        Parameters
        ----------
        center : array_like, shape (3,), optional
            Rotation centre; default the node centroid (m).

        Returns
        -------
        numpy.ndarray, shape (n_dofs, 6)
            Columns: unit translations along x, y, z; unit rotations about x, y, z (m per m, m
            per rad).
        """
        return rigid_body_modes(self.mesh.nodes, center)


def rigid_body_modes(nodes: ArrayLike, center: ArrayLike | None = None) -> np.ndarray:
    """Rigid-body displacement fields u = t + theta x (p - center) of a point set.

    Parameters
    ----------
    nodes : array_like, shape (n, 3)
        Point coordinates (m).
    center : array_like, shape (3,), optional
        Rotation centre; default the centroid of the points (m).

    Returns
    -------
    numpy.ndarray, shape (3 n, 6)
        Node-major displacements for unit t_x, t_y, t_z, theta_x, theta_y, theta_z.
    """
    p = np.asarray(nodes, dtype=float)
    r = p - (p.mean(axis=0) if center is None else np.asarray(center, dtype=float))
    out = np.zeros((len(p), 3, 6))
    out[:, [0, 1, 2], [0, 1, 2]] = 1.0
    # theta x r: column for theta_k is e_k x r
    out[:, 1, 3], out[:, 2, 3] = -r[:, 2], r[:, 1]
    out[:, 0, 4], out[:, 2, 4] = r[:, 2], -r[:, 0]
    out[:, 0, 5], out[:, 1, 5] = -r[:, 1], r[:, 0]
    return out.reshape(-1, 6)


def assemble(mesh: HousingMesh, material: Material, chunk: int = CHUNK) -> FEModel:
    """Assemble the consistent mass and the stiffness matrix of a mesh.

    The sparsity pattern (node pairs sharing an element) is built once; element
    matrices, symmetrised, are summed into its 3 x 3 node blocks in element order, so
    both matrices come out exactly symmetric with sorted indices.

    Parameters
    ----------
    mesh : HousingMesh
        Solid mesh in metres.
    material : Material
        Isotropic material (E, nu, rho).
    chunk : int, optional
        Elements per vectorised batch.

    Returns
    -------
    FEModel
        Symmetric CSR matrices: mass (kg) and stiffness (N/m).
    """
    check_instance(mesh, "mesh", HousingMesh, "a HousingMesh")
    check_instance(material, "material", Material, "a Material")
    chunk = check_int(chunk, "chunk", minimum=1)
    E, nu, rho = material.youngs_modulus, material.poissons_ratio, material.density
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    indptr, indices, slots = _node_pattern(mesh)
    kblocks = np.zeros((len(indices), 3, 3))
    mnode = np.zeros(len(indices))
    for (kind, conn), slot in zip(mesh.blocks, slots):
        elem = ELEMENTS[kind]
        for start in range(0, len(conn), chunk):
            x = mesh.nodes[conn[start:start + chunk]]
            s = slot[start:start + chunk].ravel()
            np.add.at(kblocks, s, _node_blocks(_stiffness(elem, x, lam, mu)))
            np.add.at(mnode, s, _symmetric(_mass(elem, x, rho)).ravel())
    n = 3 * mesh.n_nodes
    K = sp.bsr_matrix((kblocks, indices, indptr), shape=(n, n)).tocsr()
    scalar = sp.csr_matrix((mnode, indices, indptr), shape=(mesh.n_nodes, mesh.n_nodes))
    M = sp.kron(scalar, sp.eye(3), format="csr")
    K.sort_indices()
    M.sort_indices()
    return FEModel(mesh, material, M, K)


def _node_pattern(mesh: HousingMesh) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """CSR pattern of the node graph and, per block, the slot (e, k, k) of each node pair."""
    n = np.int64(mesh.n_nodes)
    keys = [(conn[:, :, None] * n + conn[:, None, :]).astype(np.int64) for _, conn in mesh.blocks]
    unique, inverse = np.unique(np.concatenate([k.ravel() for k in keys]), return_inverse=True)
    rows, indices = np.divmod(unique, n)
    indptr = np.concatenate([[0], np.cumsum(np.bincount(rows, minlength=mesh.n_nodes))])
    bounds = np.cumsum([0] + [k.size for k in keys])
    slots = [inverse[a:b].reshape(k.shape) for a, b, k in zip(bounds[:-1], bounds[1:], keys)]
    return indptr, indices.astype(np.int32 if n < 2 ** 31 else np.int64), slots


def _symmetric(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + A.transpose(0, 2, 1))


def _node_blocks(Ke: np.ndarray) -> np.ndarray:
    """Symmetrised (e, 3k, 3k) element matrices as node-pair blocks (e k k, 3, 3)."""
    e, m = Ke.shape[0], Ke.shape[1] // 3
    blocks = _symmetric(Ke).reshape(e, m, 3, m, 3).transpose(0, 1, 3, 2, 4)
    return blocks.reshape(e * m * m, 3, 3)


def _jacobians(elem, x: np.ndarray, order: int):
    """Shape values (q, k), derivatives (q, k, 3), Jacobians (e, q, 3, 3), weights*detJ (e, q)."""
    pts, w = elem.rule(order)
    N, dN = elem.shape(pts)
    jac = np.matmul(x.transpose(0, 2, 1)[:, None], dN[None])   # dx_d / dxi_f
    return N, dN, jac, np.linalg.det(jac) * w[None]


def _stiffness(elem, x: np.ndarray, lam: float, mu: float) -> np.ndarray:
    """Element stiffness matrices (e, 3k, 3k) of isotropic elasticity."""
    _, dN, jac, wd = _jacobians(elem, x, elem.stiffness_order)
    e, q, k = len(x), dN.shape[0], elem.n_nodes
    G = np.matmul(dN[None], np.linalg.inv(jac))             # (e, q, k, 3) physical gradients
    Gw = G * wd[:, :, None, None]
    # K[a i, b j] = lam G_ai G_bj + mu G_aj G_bi + mu delta_ij G_a . G_b (summed over q)
    A = np.matmul(Gw.reshape(e, q, 3 * k).transpose(0, 2, 1), G.reshape(e, q, 3 * k))
    A = A.reshape(e, k, 3, k, 3)
    dot = np.matmul(Gw.transpose(0, 2, 1, 3).reshape(e, k, 3 * q),
                    G.transpose(0, 1, 3, 2).reshape(e, 3 * q, k))
    Ke = lam * A + mu * A.transpose(0, 1, 4, 3, 2)
    Ke += mu * dot[:, :, None, :, None] * np.eye(3)[None, None, :, None, :]
    return Ke.reshape(e, 3 * k, 3 * k)


def _mass(elem, x: np.ndarray, rho: float) -> np.ndarray:
    """Scalar element mass matrices (e, k, k): rho * integral N_a N_b."""
    N, _, _, wd = _jacobians(elem, x, elem.mass_order)
    k = elem.n_nodes
    return rho * (wd @ (N[:, :, None] * N[:, None, :]).reshape(len(N), k * k)).reshape(-1, k, k)
