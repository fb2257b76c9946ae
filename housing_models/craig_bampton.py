"""Craig-Bampton reduction of plain mass and stiffness matrices.

For matrices from any FE code (Abaqus or Ansys matrix files through
Exudyn's readers, `exudyn.FEM.FEMinterface.ReadMassMatrixFromAbaqus`, ...):
the boundary degrees of freedom are kept as physical coordinates, the
interior ones are replaced by the static constraint modes
Psi = -K_ii^-1 K_ib and the lowest ``n_modes`` fixed-interface modes
(K_ii phi = omega^2 M_ii phi, boundary held). Reduced coordinates
q = (u_b, eta): u = T q with T = [[I, 0], [Psi, Phi]] in (boundary,
interior) order, scattered back to the original DOF order.

Reference: R. R. Craig, M. C. C. Bampton, "Coupling of substructures for
dynamic analyses", AIAA Journal 6 (1968) 1313-1319.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import scipy.sparse as sp

from drivetrain_base.validation import check_choice, check_int
from drivetrain_base.errors import ModelError

from .solvers import SPARSE_SOLVERS, factorize, lowest_modes, single_openblas

if TYPE_CHECKING:
    from collections.abc import Sequence
    from numpy.typing import ArrayLike
    from scipy.sparse import spmatrix

    from .solvers import SparseSolver


@dataclass(frozen=True, eq=False)
class CraigBamptonResult:
    """A Craig-Bampton reduced model.

    Attributes
    ----------
    mass : numpy.ndarray, shape (m, m)
        Reduced mass matrix T^T M T (kg, in the units of the input).
    stiffness : numpy.ndarray, shape (m, m)
        Reduced stiffness matrix T^T K T (N/m, in the units of the input).
    transformation : numpy.ndarray, shape (n, m)
        u = T q; columns: one per boundary DOF, then the fixed-interface modes (-).
    boundary_dofs : numpy.ndarray
        The kept DOFs, in the order of the first coordinates.
    fixed_interface_frequencies : numpy.ndarray
        Frequencies of the kept fixed-interface modes (Hz).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    transformation: np.ndarray
    boundary_dofs: np.ndarray
    fixed_interface_frequencies: np.ndarray

    @property
    def n_modes(self) -> int:
        """Number of fixed-interface modes kept."""
        return len(self.fixed_interface_frequencies)


def _as_matrix(A, path: str, n: int | None = None):
    if sp.issparse(A):
        A = sp.csr_matrix(A, dtype=float)
        finite = np.isfinite(A.data).all()
    else:
        A = np.asarray(A, dtype=float)
        finite = np.isfinite(A).all()
    if A.ndim != 2 or A.shape[0] != A.shape[1] or (n is not None and A.shape[0] != n):
        raise ModelError(f"must be a square matrix{'' if n is None else f' of size {n}'}, "
                         f"got shape {A.shape}", path)
    if not finite:
        raise ModelError("contains non-finite entries", path)
    asym = abs(A - A.T).max()
    if asym > 1e-9 * max(abs(A).max(), 1e-300):
        raise ModelError("must be symmetric", path)
    return A


def craig_bampton(M: ArrayLike | spmatrix, K: ArrayLike | spmatrix, boundary_dofs: Sequence[int],
                  n_modes: int, *, solver: SparseSolver = "auto") -> CraigBamptonResult:
    """Craig-Bampton reduction: boundary DOFs kept, interior by constraint + fixed-interface modes.

    Parameters
    ----------
    M : array_like or scipy.sparse matrix, shape (n, n)
        Symmetric mass matrix (kg).
    K : array_like or scipy.sparse matrix, shape (n, n)
        Symmetric stiffness matrix (N/m); K_ii must be positive definite.
    boundary_dofs : sequence of int
        DOF indices kept as physical coordinates (unique).
    n_modes : int
        Number of fixed-interface modes (0 gives the Guyan reduction).
    solver : {"auto", "pardiso", "cholmod", "superlu"}, optional
        Sparse factorisation of K_ii (`housing_models.solvers.factorize`).

    Returns
    -------
    CraigBamptonResult
        Reduced matrices, transformation and fixed-interface frequencies.

    Examples
    --------
    Keeping every interior mode is an exact change of coordinates:

    >>> import numpy as np
    >>> from housing_models import craig_bampton
    >>> K = np.array([[2., -1, 0], [-1, 2, -1], [0, -1, 1]]); M = np.eye(3)
    >>> cb = craig_bampton(M, K, [2], 2)
    >>> w_full = np.linalg.eigvalsh(K); w_cb = np.linalg.eigvals(np.linalg.solve(cb.mass, cb.stiffness))
    >>> bool(np.allclose(np.sort(w_cb.real), w_full))
    True
    """
    K = _as_matrix(K, "K")
    n = K.shape[0]
    M = _as_matrix(M, "M", n)
    b = np.asarray(boundary_dofs)
    if b.ndim != 1 or not np.issubdtype(b.dtype, np.integer) and b.size:
        raise ModelError("must be a list of whole-number DOF indices", "boundary_dofs")
    b = b.astype(np.int64)
    if b.size and (b.min() < 0 or b.max() >= n):
        raise ModelError(f"indices must lie in 0..{n - 1}", "boundary_dofs")
    if len(np.unique(b)) != len(b):
        raise ModelError("indices must be unique", "boundary_dofs")
    interior = np.setdiff1d(np.arange(n), b)
    n_modes = check_int(n_modes, "n_modes", minimum=0, maximum=len(interior))
    check_choice(solver, "solver", SPARSE_SOLVERS)
    with single_openblas():
        T, w2 = _basis(M, K, b, interior, n_modes, solver)
    Mr = T.T @ (M @ T)
    Kr = T.T @ (K @ T)
    return CraigBamptonResult(np.asarray((Mr + Mr.T) / 2), np.asarray((Kr + Kr.T) / 2), T, b,
                              np.sqrt(np.abs(w2)) / (2 * np.pi))


def _block(A, rows, cols):
    return A[rows][:, cols] if sp.issparse(A) else A[np.ix_(rows, cols)]


def _basis(M, K, b: np.ndarray, interior: np.ndarray, n_modes: int, solver: str):
    """T (n, len(b) + n_modes) and the fixed-interface omega^2."""
    n = K.shape[0]
    Kii = _block(K, interior, interior)
    Mii = _block(M, interior, interior)
    Kib = _block(K, interior, b)
    solve = factorize(Kii, solver) if len(interior) else None
    T = np.zeros((n, len(b) + n_modes))
    T[b, np.arange(len(b))] = 1.0
    if len(interior) == 0:
        return T, np.zeros(0)
    kib = Kib.toarray() if sp.issparse(Kib) else np.asarray(Kib)
    if len(b):
        T[interior, :len(b)] = -solve(kib).reshape(len(interior), len(b))
    w2, phi = lowest_modes(Kii, Mii, n_modes, solve)
    T[interior, len(b):] = phi
    return T, w2
