"""Sparse symmetric positive-definite solves and lowest eigenpairs.

One factorisation serves both Craig-Bampton steps: the static constraint
modes and the shift-invert Lanczos iteration (ARPACK through scipy) for the
fixed-interface modes. The factorisation is CHOLMOD's sparse Cholesky with
a METIS ordering (through the `cholespy` package); without it, SuperLU with
the minimum-degree ordering of A^T + A (several times slower on 3-D meshes).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from drivetrain_base.errors import SolverError

DENSE_LIMIT = 600
"""Matrices up to this size are solved densely (LAPACK)."""


def factorize(A) -> Callable[[np.ndarray], np.ndarray]:
    """Factorise a symmetric positive-definite matrix.

    Parameters
    ----------
    A : scipy.sparse matrix or numpy.ndarray, shape (n, n)
        The matrix (both triangles stored).

    Returns
    -------
    callable
        ``solve(b)`` for b of shape (n,) or (n, k).
    """
    n = A.shape[0]
    if n <= DENSE_LIMIT or not sp.issparse(A):
        dense = A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)
        try:
            factor = la.cho_factor(dense)
        except la.LinAlgError:
            raise SolverError("the matrix is not positive definite: the structure is not "
                              "held (missing or insufficient constraints?)") from None
        return lambda b: la.cho_solve(factor, b)
    try:
        import cholespy
    except ImportError:  # pragma: no cover - cholespy is a declared dependency
        lu = sla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A")
        return lu.solve
    coo = sp.coo_matrix(A)
    try:
        chol = cholespy.CholeskySolverD(n, coo.row.astype(np.int32), coo.col.astype(np.int32),
                                        coo.data.astype(np.float64), cholespy.MatrixType.COO)
    except (ValueError, RuntimeError) as exc:
        raise SolverError(f"the sparse Cholesky factorisation failed ({exc}): the matrix is "
                          "not positive definite (missing constraints?)") from None

    def solve(b: np.ndarray) -> np.ndarray:
        rhs = np.ascontiguousarray(b, dtype=np.float64)
        out = np.zeros_like(rhs)
        chol.solve(rhs, out)
        if not np.isfinite(out).all():
            raise SolverError("the sparse Cholesky solve returned non-finite values: the "
                              "matrix is singular (missing constraints?)")
        return out

    return solve


def lowest_modes(K, M, count: int, solve=None) -> tuple[np.ndarray, np.ndarray]:
    """Lowest eigenpairs of K phi = omega^2 M phi, mass-normalised.

    Parameters
    ----------
    K : sparse matrix or numpy.ndarray, shape (n, n)
        Stiffness (positive definite) (N/m).
    M : sparse matrix or numpy.ndarray, shape (n, n)
        Mass (kg).
    count : int
        Number of eigenpairs.
    solve : callable, optional
        ``solve(b)`` = K^-1 b (from `factorize`), reused if given.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        omega^2 ascending (rad^2/s^2) and the modes (n, count) with phi^T M phi = I,
        each signed so that its largest component is positive (reproducible bases).
    """
    n = K.shape[0]
    if count == 0:
        return np.zeros(0), np.zeros((n, 0))
    if n <= DENSE_LIMIT or count >= n - 1:
        Kd = K.toarray() if sp.issparse(K) else np.asarray(K, dtype=float)
        Md = M.toarray() if sp.issparse(M) else np.asarray(M, dtype=float)
        w2, V = la.eigh(Kd, Md, subset_by_index=[0, count - 1])
        return w2, _signed(V)
    solve = factorize(K) if solve is None else solve
    op = sla.LinearOperator((n, n), matvec=solve, dtype=float)
    ncv = min(n, max(2 * count + 1, count + 20))
    try:
        w2, V = sla.eigsh(K, count, M, sigma=0.0, OPinv=op, which="LM", ncv=ncv, tol=1e-10,
                          v0=np.ones(n))
    except sla.ArpackNoConvergence as exc:
        raise SolverError(f"the Lanczos iteration did not converge: {exc}") from None
    order = np.argsort(w2)
    w2, V = w2[order], V[:, order]
    V = V / np.sqrt(np.einsum("ij,ij->j", V, M @ V))
    return w2, _signed(V)


def _signed(V: np.ndarray) -> np.ndarray:
    """Flip columns so that the entry of largest magnitude is positive."""
    big = V[np.argmax(np.abs(V), axis=0), np.arange(V.shape[1])]
    return V * np.where(big < 0, -1.0, 1.0)
