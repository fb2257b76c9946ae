"""Linear-elastic FE assembly: consistent mass and stiffness matrices.

Isotropic small-strain elasticity, sigma = lambda tr(eps) I + 2 mu eps, on
the elements of `housing_models.elements`. Element matrices are computed
for many elements at once (numpy einsum over elements and quadrature
points) and summed into scipy CSR matrices. Degrees of freedom are node-major:
``3 * node + direction`` (x, y, z), the layout `exudyn.FEM` expects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from drivetrain_base.validation import check_instance, check_int
from drivetrain_base.material import Material

from .elements import ELEMENTS
from .mesh import HousingMesh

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

    def rigid_body_modes(self, center=None) -> np.ndarray:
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


def rigid_body_modes(nodes, center=None) -> np.ndarray:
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
    n = 3 * mesh.n_nodes
    E, nu, rho = material.youngs_modulus, material.poissons_ratio, material.density
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    K = sp.csr_matrix((n, n))
    M = sp.csr_matrix((n, n))
    for kind, conn in mesh.blocks:
        elem = ELEMENTS[kind]
        for start in range(0, len(conn), chunk):
            c = conn[start:start + chunk]
            x = mesh.nodes[c]
            K = K + _scatter(c, _stiffness(elem, x, lam, mu), n)
            M = M + _scatter_scalar(c, _mass(elem, x, rho), n)
    K = ((K + K.T) * 0.5).tocsr()
    M = ((M + M.T) * 0.5).tocsr()
    K.sort_indices()
    M.sort_indices()
    return FEModel(mesh, material, M, K)


def _gradients(elem, x: np.ndarray, order: int):
    """Shape values (q, k), physical gradients (e, q, k, 3) and weights*detJ (e, q)."""
    pts, w = elem.rule(order)
    N, dN = elem.shape(pts)
    jac = np.einsum("ekd,qkf->eqdf", x, dN)                # dx_d / dxi_f
    det = np.linalg.det(jac)
    inv = np.linalg.inv(jac)                               # dxi_f / dx_d
    grad = np.einsum("qkf,eqfd->eqkd", dN, inv)
    return N, grad, det * w[None]


def _stiffness(elem, x: np.ndarray, lam: float, mu: float) -> np.ndarray:
    """Element stiffness matrices (e, 3k, 3k) of isotropic elasticity."""
    _, G, wd = _gradients(elem, x, elem.stiffness_order)
    k = elem.n_nodes
    Gw = G * wd[:, :, None, None]
    # K[a i, b j] = lam G_ai G_bj + mu G_aj G_bi + mu delta_ij G_a . G_b
    Ke = lam * np.einsum("eqai,eqbj->eaibj", Gw, G)
    Ke += mu * np.einsum("eqaj,eqbi->eaibj", Gw, G)
    dot = np.einsum("eqak,eqbk->eab", Gw, G)
    Ke += mu * dot[:, :, None, :, None] * np.eye(3)[None, None, :, None, :]
    return Ke.reshape(len(x), 3 * k, 3 * k)


def _mass(elem, x: np.ndarray, rho: float) -> np.ndarray:
    """Scalar element mass matrices (e, k, k): rho * integral N_a N_b."""
    N, _, wd = _gradients(elem, x, elem.mass_order)
    return rho * np.einsum("eq,qa,qb->eab", wd, N, N)


def _scatter(conn: np.ndarray, Ke: np.ndarray, n: int) -> sp.csr_matrix:
    dofs = (3 * conn[:, :, None] + np.arange(3)[None, None]).reshape(len(conn), -1)
    m = dofs.shape[1]
    rows = np.repeat(dofs, m, axis=1).ravel()
    cols = np.tile(dofs, (1, m)).ravel()
    return sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(n, n)).tocsr()


def _scatter_scalar(conn: np.ndarray, Me: np.ndarray, n: int) -> sp.csr_matrix:
    k = conn.shape[1]
    rows = np.repeat(conn, k, axis=1).ravel()
    cols = np.tile(conn, (1, k)).ravel()
    out = None
    for d in range(3):
        part = sp.coo_matrix((Me.ravel(), (3 * rows + d, 3 * cols + d)), shape=(n, n))
        out = part if out is None else out + part
    return out.tocsr()
