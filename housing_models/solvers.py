"""Sparse symmetric positive-definite solves and lowest eigenpairs.

One factorisation serves both Craig-Bampton steps: the static constraint
modes and the shift-invert eigen-solve for the fixed-interface modes.

Factorisation (`factorize`, ``solver="auto"`` takes the first available):

- ``"pardiso"``: Intel MKL PARDISO's supernodal Cholesky (``mtype=2``, METIS
  ordering, no iterative refinement) through `pypardiso` (the optional
  ``pardiso`` extra); multi-threaded, on optimised BLAS;
- ``"cholmod"``: CHOLMOD's sparse Cholesky with a METIS ordering through the
  `cholespy` package (a dependency; its wheel bundles the reference BLAS, so
  it is several times slower on large 3-D meshes);
- ``"superlu"``: SuperLU with the minimum-degree ordering of A^T + A (scipy).

Eigen-solve (`lowest_modes`): scipy's ARPACK shift-invert Lanczos
(``tol=1e-10``), one solve per Lanczos vector. (A block Lanczos variant, solving
16 right-hand sides at once, was measured on the 124k-DOF vehicle housing: 3 times
cheaper per right-hand side with PARDISO but 4.8 times as many of them for 48
modes, so ARPACK stays.)
"""

from __future__ import annotations

import weakref
from contextlib import contextmanager
from functools import lru_cache
from typing import TYPE_CHECKING, Callable, Literal

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from drivetrain_base.errors import SolverError
from drivetrain_base.validation import check_choice
from threadpoolctl import ThreadpoolController

if TYPE_CHECKING:
    from collections.abc import Iterator
    from typing import Any
    from scipy.sparse import spmatrix

SparseSolver = Literal["auto", "pardiso", "cholmod", "superlu"]
"""Sparse factorisation choice of `factorize`."""
SPARSE_SOLVERS = ("auto", "pardiso", "cholmod", "superlu")
"""Values of `SparseSolver`."""
DENSE_LIMIT = 600
"""Matrices up to this size are solved densely (LAPACK)."""


@contextmanager
def single_openblas() -> Iterator[None]:
    """Run the enclosed code with numpy's and scipy's OpenBLAS on one thread.

    The reductions' dense products and ARPACK's vector work are small next to the
    sparse factorisation, and OpenBLAS threads waiting beside the PARDISO (OpenMP)
    threads compete for the same cores: on the busy 2-core machine a 63k-DOF reduction
    took 49-64 s with both thread pools and 6-12 s with ``OPENBLAS_NUM_THREADS=1``
    (15-21 s with this run-time limit, in later and busier runs: noisy figures).
    The sparse solver keeps its own threads.

    Yields
    ------
    None
    """
    with ThreadpoolController().select(internal_api="openblas").limit(limits=1):
        yield


def factorize(A: spmatrix | np.ndarray, solver: SparseSolver = "auto"
              ) -> Callable[[np.ndarray], np.ndarray]:
    """Factorise a symmetric positive-definite matrix.

    Parameters
    ----------
    A : scipy.sparse matrix or numpy.ndarray, shape (n, n)
        The matrix (both triangles stored).
    solver : {"auto", "pardiso", "cholmod", "superlu"}, optional
        Sparse factorisation (see the module docstring); ``"auto"`` takes PARDISO if
        `pypardiso` is installed, else CHOLMOD. Matrices up to `DENSE_LIMIT` and
        dense input are factorised by LAPACK whatever the choice.

    Returns
    -------
    callable
        ``solve(b)`` for b of shape (n,) or (n, k).
    """
    check_choice(solver, "solver", SPARSE_SOLVERS)
    n = A.shape[0]
    if n <= DENSE_LIMIT or not sp.issparse(A):
        dense = A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)
        try:
            factor = la.cho_factor(dense)
        except la.LinAlgError:
            raise SolverError("the matrix is not positive definite: the structure is not "
                              "held (missing or insufficient constraints?)") from None
        return lambda b: la.cho_solve(factor, b)
    if solver == "auto":
        solver = sparse_solver()
    if solver == "pardiso":
        return _pardiso(A)
    if solver == "cholmod":
        return _cholmod(A)
    lu = sla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A")
    return lu.solve


@lru_cache(maxsize=1)
def sparse_solver() -> Literal["pardiso", "cholmod", "superlu"]:
    """The sparse factorisation ``solver="auto"`` uses here.

    Returns
    -------
    str
        ``"pardiso"`` if `pypardiso` and its MKL load, else ``"cholmod"`` if `cholespy`
        imports, else ``"superlu"``.
    """
    try:
        import pypardiso
        pypardiso.PyPardisoSolver()
        return "pardiso"
    except (ImportError, OSError):
        pass
    try:
        import cholespy  # noqa: F401
        return "cholmod"
    except ImportError:  # pragma: no cover - cholespy is a declared dependency
        return "superlu"


_PARDISO_SETTINGS = {1: 1, 2: 2, 8: 0, 10: 8, 21: 1, 25: 2}
"""iparm (1-based) of the PARDISO Cholesky: own settings, METIS, no iterative refinement
(an SPD Cholesky needs none), default pivot perturbation, parallel triangular solves."""


def _pardiso(A) -> Callable[[np.ndarray], np.ndarray]:
    import pypardiso

    upper = sp.triu(A, format="csr").astype(np.float64)
    upper.sort_indices()
    pardiso = pypardiso.PyPardisoSolver(mtype=2)
    for key, value in _PARDISO_SETTINGS.items():
        pardiso.set_iparm(key, value)
    try:
        pardiso.factorize(upper)
    except pypardiso.pardiso_wrapper.PyPardisoError as exc:
        pardiso.free_memory(everything=True)
        raise SolverError(f"the PARDISO Cholesky factorisation failed ({exc}): the matrix is "
                          "not positive definite (missing constraints?)") from None

    def solve(b: np.ndarray) -> np.ndarray:
        out = pardiso.solve(upper, np.asarray(b, dtype=np.float64))
        return _finite(out)

    weakref.finalize(solve, pardiso.free_memory, True)
    return solve


def _cholmod(A) -> Callable[[np.ndarray], np.ndarray]:
    import cholespy

    n = A.shape[0]
    coo = sp.coo_matrix(A)
    try:
        chol = cholespy.CholeskySolverD(n, coo.row.astype(np.int32), coo.col.astype(np.int32),
                                        coo.data.astype(np.float64), cholespy.MatrixType.COO)
    except (ValueError, RuntimeError) as exc:
        raise SolverError(f"the sparse Cholesky factorisation failed ({exc}): the matrix is "
                          "not positive definite (missing constraints?)") from None
    del coo

    def solve(b: np.ndarray) -> np.ndarray:
        rhs = np.ascontiguousarray(b, dtype=np.float64)
        out = np.zeros_like(rhs)
        chol.solve(rhs, out)
        return _finite(out)

    return solve


def _finite(out: np.ndarray) -> np.ndarray:
    if not np.isfinite(out).all():
        raise SolverError("the sparse Cholesky solve returned non-finite values: the "
                          "matrix is singular (missing constraints?)")
    return out


def lowest_modes(K: spmatrix | np.ndarray, M: spmatrix | np.ndarray, count: int,
                 solve: Callable[..., Any] | None = None) -> tuple[np.ndarray, np.ndarray]:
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
