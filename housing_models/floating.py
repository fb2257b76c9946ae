"""Inertia of a housing as a free body: the data a housing on elastic mounts needs.

The grounded Craig-Bampton housing holds its feet. On elastic mounts the feet
move together with a floating frame (the feet reference interface, rigid as in
the grounded model), so the FE displacement is

    u = Phi_r r + Psi q,

r = (t, theta) the frame's small rigid motion about the housing-frame origin,
Phi_r the mesh's rigid-body modes about that origin, Psi the Craig-Bampton
basis (`housing_basis`, feet fixed to the frame) and q the coordinates of the
`ReducedHousing`. The linearized (small-motion) FFRF mass matrix follows from
the FE mass matrix M_FE:

    M = [[M_rr, M_rq], [M_qr, M_qq]],  M_rr = Phi_r^T M_FE Phi_r,  M_rq = Phi_r^T M_FE Psi,

M_qq the reduced mass of the housing; the stiffness and damping act on q only.
The span of [Phi_r, Psi] is the Craig-Bampton basis of the free housing with
the feet as one rigid interface of six coordinates, so the free-free
frequencies of this model converge to that FE model's from above.

For Exudyn's full FFRF body (`ObjectFFRFreducedOrder`) the quadratic inertia
invariants are needed as well; they follow from the second moments
``mode_products[d, e] = U_d^T M_s U_e`` and ``position_products[d, e] =
X_d^T M_s U_e``, with M_s the scalar (per-direction) FE mass matrix, U_d the
d-components of the basis and X_d the node coordinates (`ffrf_invariants`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from drivetrain_base.errors import ModelError
from drivetrain_base.rigid_motion import rigid_transfer

from .fe import rigid_body_modes
from .parts import _array


@dataclass(frozen=True, eq=False)
class FloatingTerms:
    """Rigid-body inertia and its coupling to the Craig-Bampton coordinates.

    Coordinates of the frame motion r: translations x, y, z (m) and rotations about
    x, y, z (rad) of the housing frame about its origin, in the housing frame.

    Parameters
    ----------
    rigid_mass : array_like, shape (6, 6)
        M_rr = Phi_r^T M_FE Phi_r: mass, first moments and inertia about the origin
        (kg, kg m, kg m^2).
    coupling : array_like, shape (6, m)
        M_rq = Phi_r^T M_FE Psi (kg, kg m by coordinate).
    mode_products : array_like, shape (3, 3, m, m)
        U_d^T M_s U_e per direction pair (d, e) (kg by coordinate).
    position_products : array_like, shape (3, 3, m)
        X_d^T M_s U_e per direction pair (kg m by coordinate).
    """

    rigid_mass: np.ndarray
    coupling: np.ndarray
    mode_products: np.ndarray
    position_products: np.ndarray

    def __post_init__(self) -> None:
        rr = _array(self.rigid_mass, "floating.rigid_mass", (6, 6))
        if abs(rr - rr.T).max() > 1e-9 * abs(rr).max():
            raise ModelError("must be symmetric", "floating.rigid_mass")
        if np.linalg.eigvalsh(rr).min() <= 0.0:
            raise ModelError("must be positive definite (a body with mass and inertia)",
                             "floating.rigid_mass")
        object.__setattr__(self, "rigid_mass", rr)
        rq = _array(self.coupling, "floating.coupling", (6, None))
        m = rq.shape[1]
        object.__setattr__(self, "coupling", rq)
        object.__setattr__(self, "mode_products", _array(
            self.mode_products, "floating.mode_products", (3, 3, m, m)))
        object.__setattr__(self, "position_products", _array(
            self.position_products, "floating.position_products", (3, 3, m)))

    @property
    def n_coordinates(self) -> int:
        """Number of Craig-Bampton coordinates m the terms belong to."""
        return self.coupling.shape[1]

    @property
    def mass(self) -> float:
        """Total mass (kg)."""
        return float(self.rigid_mass[0, 0])

    @property
    def center_of_mass(self) -> np.ndarray:
        """Centre of mass in the housing frame (m)."""
        s = self.rigid_mass[:3, 3:]          # = m [c]x^T = -m [c]x
        return np.array([s[1, 2], s[2, 0], s[0, 1]]) / self.mass

    @property
    def inertia(self) -> np.ndarray:
        """Inertia tensor about the housing-frame origin (kg m^2)."""
        return self.rigid_mass[3:, 3:]

    def truncated(self, n_coordinates: int) -> "FloatingTerms":
        """The terms of the first ``n_coordinates`` coordinates (nested bases).

        Parameters
        ----------
        n_coordinates : int
            Coordinates kept (-).

        Returns
        -------
        FloatingTerms
            The truncated terms.
        """
        k = n_coordinates
        return FloatingTerms(self.rigid_mass, self.coupling[:, :k],
                             self.mode_products[:, :, :k, :k], self.position_products[:, :, :k])

    def rotated(self, rotation) -> "FloatingTerms":
        """The same terms in a rotated frame (v_new = rotation @ v, same origin).

        Parameters
        ----------
        rotation : array_like, shape (3, 3)
            Orthogonal rotation matrix (-).

        Returns
        -------
        FloatingTerms
            Terms in the new frame.
        """
        R = np.asarray(rotation, dtype=float)
        r6 = np.kron(np.eye(2), R)
        return FloatingTerms(r6 @ self.rigid_mass @ r6.T, r6 @ self.coupling,
                             np.einsum("da,eb,abjk->dejk", R, R, self.mode_products),
                             np.einsum("da,eb,abk->dek", R, R, self.position_products))


def floating_terms(fe, basis: np.ndarray) -> FloatingTerms:
    """Compute the floating-frame inertia terms of an FE model and its basis.

    Parameters
    ----------
    fe : FEModel
        The assembled FE model (consistent mass matrix, node-major DOFs).
    basis : numpy.ndarray, shape (n_dofs, m)
        Craig-Bampton basis Psi (`housing_basis`).

    Returns
    -------
    FloatingTerms
        The terms about the origin of the mesh coordinates.
    """
    M = fe.mass
    nodes = fe.mesh.nodes
    phi_r = rigid_body_modes(nodes, center=np.zeros(3))
    m_phi = np.asarray(M @ basis)
    m_rigid = np.asarray(M @ phi_r)
    rigid_mass = phi_r.T @ m_rigid
    coupling = phi_r.T @ m_phi
    # the consistent mass of isotropic elements is M_s (x) I_3: (M Psi)[e::3] = M_s U_e
    off = sp.csr_matrix(M[0::3, 1::3])
    if off.nnz and abs(off).max() > 1e-12 * abs(M).max():
        raise ModelError("the mass matrix couples directions: the floating terms need a "
                         "per-direction (isotropic) mass matrix", "fe.mass")
    U = [basis[d::3] for d in range(3)]
    MU = [m_phi[e::3] for e in range(3)]
    modes = np.array([[U[d].T @ MU[e] for e in range(3)] for d in range(3)])
    X = nodes.T
    positions = np.array([[X[d] @ MU[e] for e in range(3)] for d in range(3)])
    return FloatingTerms((rigid_mass + rigid_mass.T) / 2, coupling, modes, positions)


def _skew(v: np.ndarray) -> np.ndarray:
    """Skew matrices [v]x of the columns of v (3, k) -> (3, 3k), block per column."""
    k = v.shape[1]
    out = np.zeros((3, 3, k))
    out[0, 1], out[0, 2] = -v[2], v[1]
    out[1, 0], out[1, 2] = v[2], -v[0]
    out[2, 0], out[2, 1] = -v[1], v[0]
    return out.transpose(0, 2, 1).reshape(3, 3 * k)


_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0


def ffrf_invariants(terms: FloatingTerms) -> dict[str, np.ndarray | float]:
    """The inertia parameters of Exudyn's ``ObjectFFRFreducedOrder`` from the terms.

    The definitions of ``exudyn.FEM.ObjectFFRFreducedOrderInterface`` (tilde: the
    stacked skew matrices of the node positions or of each mode column), evaluated
    from the second moments instead of the FE matrices:
    mPsiTildePsi[3j + a, k] = eps_abc A_cb[j, k], mPsiTildePsiTilde = delta_ab tr A - A_ba,
    mPhitTPsiTilde = [mPhitTPsi]x per column, mXRefTildePsi[a, k] = eps_abc B_cb[k],
    mXRefTildePsiTilde = delta_ab tr B - B_ba.

    Parameters
    ----------
    terms : FloatingTerms
        The terms (in the frame of the FFRF body).

    Returns
    -------
    dict
        ``mass`` (kg), ``inertia`` (3x3 about the origin, kg m^2), ``centerOfMass`` (m),
        ``mPsiTildePsi``, ``mPsiTildePsiTilde``, ``mPhitTPsi``, ``mPhitTPsiTilde``,
        ``mXRefTildePsi``, ``mXRefTildePsiTilde``.
    """
    A, B = terms.mode_products, terms.position_products
    m = terms.n_coordinates
    psi_psi = np.einsum("abc,cbjk->jak", _EPS, A).reshape(3 * m, m)
    trace = np.einsum("ddjk->jk", A)
    tilde = (np.einsum("ab,jk->jakb", np.eye(3), trace)
             - np.einsum("bajk->jakb", A)).reshape(3 * m, 3 * m)
    phit_psi = terms.coupling[:3]
    x_psi = np.einsum("abc,cbk->ak", _EPS, B)
    x_tilde = (np.einsum("ab,k->akb", np.eye(3), np.einsum("ddk->k", B))
               - np.einsum("bak->akb", B)).reshape(3, 3 * m)
    return {"mass": terms.mass, "inertia": terms.inertia.copy(),
            "centerOfMass": terms.center_of_mass,
            "mPsiTildePsi": psi_psi, "mPsiTildePsiTilde": tilde, "mPhitTPsi": phit_psi.copy(),
            "mPhitTPsiTilde": _skew(phit_psi), "mXRefTildePsi": x_psi,
            "mXRefTildePsiTilde": x_tilde}


def floating_housing(housing):
    """A housing with floating terms as a free body, in coordinates w = (b, r, e).

    b: the bores' absolute rigid motions (six per bore, housing frame, as in the
    grounded model), r: the frame's rigid motion about the origin, e: the modal
    coordinates. From z = (r, q) of `ReducedHousing.floating_matrices`, q = (b - G r,
    e) with G the rigid transfer to the bore centres; every rows array then gives the
    absolute motion: rows_w = [R_b, G_p - R_b G, R_e] for a point at p with rows
    R = [R_b, R_e] (feet: [0, G_f, 0], bores: the identity on their b).

    Parameters
    ----------
    housing : ReducedHousing
        The housing, with `FloatingTerms`.

    Returns
    -------
    ReducedHousing
        The free housing: mass and stiffness A^T (M, K) A (K singular: six rigid-body
        modes), the housing's damping model, rows for the absolute motion, no surface
        shapes; ``metadata["floating_frame"]`` holds the range of r.
    """
    nb = 6 * len(housing.bores)
    m = housing.n_coordinates
    G = np.vstack([rigid_transfer(b.position) for b in housing.bores.values()]).reshape(nb, 6)
    A = np.zeros((6 + m, 6 + m))               # z = A w
    A[:6, nb:nb + 6] = np.eye(6)
    A[6:6 + nb, :nb] = np.eye(nb)
    A[6:6 + nb, nb:nb + 6] = -G
    A[6 + nb:, nb + 6:] = np.eye(m - nb)
    M, K, _ = housing.floating_matrices()

    def moved(rows, position):
        transfer = rigid_transfer(position)[:rows.shape[0]]
        return np.hstack([rows[:, :nb], transfer - rows[:, :nb] @ G, rows[:, nb:]])
    ifs = [replace(i, rows=moved(i.rows, i.position)) for i in housing.interfaces.values()]
    pts = [replace(p, rows=moved(p.rows, p.position)) for p in housing.measuring_points.values()]
    c = housing.patches.centroids
    arm = np.zeros((len(c), 3, 3))
    arm[:, 0, 1], arm[:, 0, 2], arm[:, 1, 2] = c[:, 2], -c[:, 1], c[:, 0]
    arm -= arm.transpose(0, 2, 1)              # -[c]x: u = t + theta x c
    transfer = np.concatenate([np.broadcast_to(np.eye(3), arm.shape), arm], axis=2)
    rows = np.asarray(housing.patches.rows, dtype=float)
    patches = replace(housing.patches, rows=np.concatenate(
        [rows[..., :nb], transfer - rows[..., :nb] @ G, rows[..., nb:]], axis=2))
    meta = dict(housing.metadata, floating_frame=[nb, nb + 6], n_coordinates=m + 6,
                coordinates="absolute bore motions, frame motion about the origin, modes")
    return replace(housing, mass=A.T @ M @ A, stiffness=A.T @ K @ A, interfaces=ifs,
                   patches=patches, measuring_points=pts, metadata=meta,
                   surface=None if housing.surface is None else housing.surface.geometry_only(),
                   floating=None)
