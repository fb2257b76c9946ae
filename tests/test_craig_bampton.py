"""Plain-matrix Craig-Bampton reduction against hand-derived textbook results."""

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp

from drivetrain_mbs import ModelError
from housing_models import craig_bampton

# Three equal masses m in a chain, springs k from the wall to mass 1, 1-2 and 2-3; the free
# tip (DOF 2) is the boundary. Craig & Bampton (1968), worked by hand:
#   fixed-interface modes (tip held): omega^2 = k/m and 3k/m, phi = [1, +-1] / sqrt(2m);
#   constraint mode: Psi = -K_ii^-1 K_ib = [1/3, 2/3];
#   K_red = diag(k/3, k/m, 3k/m);  M_bb = m (1 + 1/9 + 4/9) = 14m/9,
#   M_b1 = phi_1^T M_ii Psi = sqrt(m/2),  M_b2 = -sqrt(m/2)/3,  M_qq = I.
m, k = 2.0, 3.0
K = k * np.array([[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
M = m * np.eye(3)


def _signs(cb):
    """Flip each modal column so that its first interior entry is positive."""
    T = cb.transformation.copy()
    s = np.ones(T.shape[1])
    s[1:] = np.sign(T[0, 1:])
    S = np.diag(s)
    return S @ cb.mass @ S, S @ cb.stiffness @ S, T @ S


def test_three_mass_chain_reduced_matrices_match_the_hand_derivation():
    cb = craig_bampton(M, K, [2], 2)
    Mr, Kr, T = _signs(cb)
    assert np.allclose(T[:, 0], [1 / 3, 2 / 3, 1.0], atol=1e-14)
    assert np.allclose(T[:2, 1:], np.array([[1, 1], [1, -1]]) / np.sqrt(2 * m), atol=1e-14)
    assert np.allclose(Kr, np.diag([k / 3, k / m, 3 * k / m]), atol=1e-13)
    expected_M = np.array([[14 * m / 9, np.sqrt(m / 2), -np.sqrt(m / 2) / 3],
                           [np.sqrt(m / 2), 1.0, 0.0],
                           [-np.sqrt(m / 2) / 3, 0.0, 1.0]])
    assert np.allclose(Mr, expected_M, atol=1e-13)
    assert np.allclose(cb.fixed_interface_frequencies,
                       np.sqrt([k / m, 3 * k / m]) / (2 * np.pi), rtol=1e-13)


def test_with_every_interior_mode_the_chain_frequencies_are_exact():
    """Fixed-free chain of N equal masses: omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2N + 1)))."""
    cb = craig_bampton(M, K, [2], 2)
    w = np.sqrt(la.eigh(cb.stiffness, cb.mass, eigvals_only=True))
    exact = 2 * np.sqrt(k / m) * np.sin(np.array([1, 3, 5]) * np.pi / 14)
    assert np.allclose(w, exact, rtol=1e-13)


def test_guyan_and_one_mode_reductions_match_their_closed_forms():
    """Guyan: omega^2 = (k/3) / (14m/9). One mode: the roots of
    (k/3 - 14 m l / 9)(k/m - l) - l^2 m/2 = 0, upper bounds of the exact values."""
    guyan = craig_bampton(M, K, [2], 0)
    assert guyan.stiffness[0, 0] == pytest.approx(k / 3, rel=1e-14)
    assert guyan.mass[0, 0] == pytest.approx(14 * m / 9, rel=1e-14)
    one = craig_bampton(M, K, [2], 1)
    lam = la.eigh(one.stiffness, one.mass, eigvals_only=True)
    # 19/18 m l^2 - (k/3 + 14k/9) l + k^2/(3m) = 0  (multiplied out)
    roots = np.sort(np.roots([19 * m / 18, -(k / 3 + 14 * k / 9), k ** 2 / (3 * m)]))
    assert np.allclose(lam, roots, rtol=1e-12)
    exact = (2 * np.sqrt(k / m) * np.sin(np.pi / 14)) ** 2
    assert exact < lam[0] < exact * 1.01


def test_sparse_input_and_scattered_boundary_dofs():
    """A free-free 6-DOF chain with both ends as boundary: sparse and dense inputs agree and the
    reduction with all interior modes keeps the full spectrum (including the rigid mode)."""
    n = 6
    Kd = np.diag(np.r_[1, 2 * np.ones(n - 2), 1]) - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1)
    Md = np.diag(np.linspace(1.0, 2.0, n))
    a = craig_bampton(sp.csr_matrix(Md), sp.csr_matrix(Kd), [5, 0], 4)
    b = craig_bampton(Md, Kd, [5, 0], 4)
    assert np.allclose(np.abs(a.transformation), np.abs(b.transformation), atol=1e-12)
    assert np.allclose(a.boundary_dofs, [5, 0])
    assert np.allclose(la.eigh(a.stiffness, a.mass, eigvals_only=True),
                       la.eigh(Kd, Md, eigvals_only=True), atol=1e-12)


def test_bad_input_is_a_model_error():
    with pytest.raises(ModelError, match="boundary_dofs: indices must be unique"):
        craig_bampton(M, K, [2, 2], 1)
    with pytest.raises(ModelError, match="boundary_dofs: indices must lie in 0..2"):
        craig_bampton(M, K, [3], 1)
    with pytest.raises(ModelError, match="n_modes: must be <= 2"):
        craig_bampton(M, K, [2], 3)
    with pytest.raises(ModelError, match="K: must be symmetric"):
        craig_bampton(M, K + np.triu(np.ones((3, 3)), 1), [2], 1)
    with pytest.raises(ModelError, match="M: must be a square matrix of size 3"):
        craig_bampton(np.eye(2), K, [2], 1)


def _write_coordinates(path, matrix, triangle):
    """Abaqus FORMAT=COORDINATE style: 'row col value', 1-based; one triangle or both."""
    rows, cols = np.nonzero(matrix)
    keep = {"lower": rows >= cols, "full": np.ones_like(rows, dtype=bool)}[triangle]
    lines = [f"{r + 1} {c + 1} {float(matrix[r, c])!r}" for r, c in zip(rows[keep], cols[keep])]
    path.write_text("\n".join(lines) + "\n")


def _write_mmf(path, matrix):
    """Ansys Matrix Market (symmetric: the lower triangle), 1-based."""
    rows, cols = np.nonzero(np.tril(matrix))
    body = [f"{r + 1} {c + 1} {float(matrix[r, c])!r}" for r, c in zip(rows, cols)]
    path.write_text("%%MatrixMarket matrix coordinate real symmetric\n% exported\n"
                    f"{len(matrix)} {len(matrix)} {len(body)}\n" + "\n".join(body) + "\n")


@pytest.mark.parametrize("form", ["abaqus lower", "abaqus full", "ansys_mmf"])
def test_matrices_from_fe_code_files_reduce_like_the_arrays(tmp_path, form):
    """Matrices exported by Abaqus (coordinate format, one triangle or both) or Ansys
    (Matrix Market), read through Exudyn's readers by `read_fe_matrix`, are the original
    symmetric matrices, and `craig_bampton` of them is the reduction of the arrays (the
    textbook chain above, plus a 6-DOF chain with two boundary DOFs)."""
    from housing_models import read_fe_matrix
    k6 = 1e6 * (2 * np.eye(6) - np.eye(6, k=1) - np.eye(6, k=-1))
    k6[-1, -1] = 1e6
    m6 = np.diag([1.0, 2.0, 1.5, 1.0, 0.5, 2.5])
    for mass, stiffness, boundary, modes in ((M, K, [2], 2), (m6, k6, [2, 5], 3)):
        files = {}
        for name, matrix in (("m", mass), ("k", stiffness)):
            files[name] = tmp_path / f"{name}{len(matrix)}.txt"
            if form == "ansys_mmf":
                _write_mmf(files[name], matrix)
            else:
                _write_coordinates(files[name], matrix, form.split()[1])
        fmt = "ansys_mmf" if form == "ansys_mmf" else "abaqus"
        m_read, k_read = (read_fe_matrix(files[n], fmt, size=len(mass)) for n in ("m", "k"))
        assert np.array_equal(m_read.toarray(), mass) and np.array_equal(k_read.toarray(), stiffness)
        a, b = craig_bampton(m_read, k_read, boundary, modes), craig_bampton(mass, stiffness,
                                                                            boundary, modes)
        assert np.allclose(a.fixed_interface_frequencies, b.fixed_interface_frequencies, rtol=1e-12)
        assert np.allclose(a.stiffness, b.stiffness, rtol=1e-12, atol=1e-9)
        assert np.allclose(np.abs(a.transformation), np.abs(b.transformation), atol=1e-12)


def test_bad_fe_matrix_files_are_model_errors(tmp_path):
    from housing_models import read_fe_matrix
    bad = tmp_path / "bad.txt"
    bad.write_text("1 1 2.0\n1 2 -1.0\n2 1 -0.5\n2 2 1.0\n")
    with pytest.raises(ModelError, match="not symmetric"):
        read_fe_matrix(bad)
    with pytest.raises(ModelError, match="unknown format"):
        read_fe_matrix(bad, "nastran")
    with pytest.raises(ModelError, match="no such matrix file"):
        read_fe_matrix(tmp_path / "none.txt")
    with pytest.raises(ModelError, match="exceeds the given size"):
        read_fe_matrix(bad, size=1)
