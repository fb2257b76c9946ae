"""Mass and stiffness matrices exported by another FE code, for `craig_bampton`.

Exudyn's readers do the parsing (`exudyn.FEM`): Abaqus ``*MATRIX OUTPUT,
FORMAT=COORDINATE`` files (``row column value`` per line, 1-based; Abaqus
writes one triangle of a symmetric matrix) through
``FEMinterface.ReadStiffnessMatrixFromAbaqus``, and Ansys Matrix Market files
(``*EXPORT, ..., MMF``) through ``ReadMatrixFromAnsysMMF``. `read_fe_matrix`
returns the full symmetric sparse matrix either way: a matrix stored as one
triangle is mirrored (its diagonal once), a full one is checked for symmetry.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp

from drivetrain_base.errors import ModelError

FORMATS = ("abaqus", "ansys_mmf")
"""Matrix file formats `read_fe_matrix` reads."""


def read_fe_matrix(path: str | Path, format: str = "abaqus", size: int | None = None):
    """A symmetric FE matrix from an Abaqus coordinate or Ansys Matrix Market file.

    Parameters
    ----------
    path : str or Path
        The file.
    format : {"abaqus", "ansys_mmf"}, optional
        Its format.
    size : int, optional
        Matrix dimension (-); default the largest index in the file.

    Returns
    -------
    scipy.sparse.csr_matrix
        The full symmetric matrix (units of the file: kg or N/m in SI exports).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> file = pathlib.Path(tempfile.mkdtemp()) / "k.mtx"
    >>> _ = file.write_text("1 1 2.0\\n2 1 -1.0\\n2 2 1.0\\n")   # lower triangle, 1-based
    >>> read_fe_matrix(file).toarray().tolist()
    [[2.0, -1.0], [-1.0, 1.0]]
    """
    file = Path(path)
    if format not in FORMATS:
        raise ModelError(f"unknown format {format!r}; known: {', '.join(FORMATS)}", "format")
    if not file.is_file():
        raise ModelError("no such matrix file", str(file))
    try:
        triplets = _triplets(file, format)
    except (OSError, ValueError, IndexError) as exc:
        raise ModelError(f"cannot read the {format} matrix file: {exc}", str(file)) from None
    if triplets.size == 0:
        raise ModelError("the matrix file has no entries", str(file))
    rows, cols = triplets[:, 0].astype(np.int64), triplets[:, 1].astype(np.int64)
    if rows.min() < 0 or cols.min() < 0:
        raise ModelError("indices must be 1-based and positive", str(file))
    n = int(max(rows.max(), cols.max())) + 1 if size is None else int(size)
    if n <= max(rows.max(), cols.max()):
        raise ModelError(f"an index exceeds the given size {n}", str(file))
    matrix = sp.coo_matrix((triplets[:, 2], (rows, cols)), shape=(n, n)).tocsr()
    return _symmetric(matrix, file)


def _triplets(file: Path, format: str) -> np.ndarray:
    """(row, column, value) rows, 0-based, as Exudyn's readers give them."""
    from exudyn import FEM
    if format == "ansys_mmf":
        return np.atleast_2d(np.asarray(FEM.ReadMatrixFromAnsysMMF(str(file)), dtype=float))
    fem = FEM.FEMinterface()
    fem.ReadStiffnessMatrixFromAbaqus(str(file))
    coo = sp.coo_matrix(fem.stiffnessMatrix)
    return np.column_stack([coo.row, coo.col, coo.data])


def _symmetric(matrix, file: Path):
    """Mirror a one-triangle matrix; check a full one for symmetry."""
    upper, lower = sp.triu(matrix, 1), sp.tril(matrix, -1)
    if upper.nnz == 0 or lower.nnz == 0:            # one triangle stored
        return (matrix + upper.T + lower.T).tocsr()
    scale = max(abs(matrix).max(), 1e-300)
    if abs(matrix - matrix.T).max() > 1e-9 * scale:
        raise ModelError("the matrix holds both triangles but is not symmetric", str(file))
    return matrix
