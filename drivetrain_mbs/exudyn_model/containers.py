"""Exudyn matrix containers of the model's constant-matrix elements."""

from __future__ import annotations

import exudyn as exu
import numpy as np
from scipy.sparse import csr_matrix


def matrix(values: np.ndarray) -> exu.MatrixContainer:
    """An Exudyn matrix container, sparse (scipy CSR) where at most 30 % is non-zero.

    Parameters
    ----------
    values : numpy.ndarray
        Square matrix (any unit).

    Returns
    -------
    exudyn.MatrixContainer
        Sparse storage makes the per-step matrix products of the banded shaft and
        gyroscopic matrices cheaper; an all-zero matrix is stored empty.
    """
    out = exu.MatrixContainer()
    if np.count_nonzero(values) <= 0.3 * values.size:
        out.SetWithSparseMatrix(csr_matrix(values), values.shape[0], values.shape[1])
    else:
        out.SetWithDenseMatrix(values)
    return out
