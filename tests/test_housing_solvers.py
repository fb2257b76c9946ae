"""Sparse factorisations and assembly of the housing reduction (issue 20): results unchanged.

The assembly straight into the CSR pattern and the PARDISO factorisation replaced a
chunk-by-chunk sparse summation and CHOLMOD. The reduced ring housing of every element type
keeps the frequencies of the previous code (recorded from commit a880d07, cholespy CHOLMOD +
ARPACK) within 1e-10; every factorisation gives them; the fixed-interface eigenpairs equal a
dense LAPACK eigen-solve of the same matrices.
"""

import importlib.util

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp

from drivetrain_mbs import ModelError, SolverError
from housing_models import assemble, reduce_housing, select_interfaces
from housing_models.reduction import ring_constraints
from housing_models.solvers import factorize, lowest_modes, sparse_solver
from housing_models.structured import ring_mesh

from housing_cases import ALUMINIUM, RING_BORE, RING_FOOT, ring_fe

HAVE_PARDISO = importlib.util.find_spec("pypardiso") is not None
SOLVERS = ["cholmod", "superlu"] + (["pardiso"] if HAVE_PARDISO else [])

# First six frequencies (Hz) of reduce_housing(ring_fe(kind), [RING_BORE], [RING_FOOT], 12)
# computed by the code of commit a880d07 (before issue 20): the regression reference.
PREVIOUS = {
    "tetra10": [2171.3780415115543, 2407.1886218633, 4094.0774187913044,
                15879.79420908408, 16169.835850113675, 16689.790191512144],
    "hexahedron20": [2149.086284505002, 2393.498252422632, 4070.496930258316,
                     15818.860326798527, 16113.030796971041, 16669.6964704206],
    "tetra": [2850.2008121685035, 3069.3344278743593, 5163.901426421523,
              17640.236592516027, 18576.504654303255, 18877.15727788818],
    "hexahedron": [2351.6171068775284, 2656.6190782635667, 4335.373852457647,
                   16883.09182049274, 17256.670586763943, 17308.57843625103],
}


@pytest.mark.parametrize("kind", sorted(PREVIOUS))
def test_reduced_ring_housing_keeps_the_previous_frequencies(kind):
    """Assembly and default factorisation changed; the reduced frequencies did not (1e-10)."""
    housing = reduce_housing(ring_fe(kind), [RING_BORE], [RING_FOOT], 12, n_shapes=0)
    assert np.allclose(housing.eigenfrequencies(6), PREVIOUS[kind], rtol=1e-10, atol=0)


@pytest.mark.parametrize("solver", SOLVERS)
def test_every_factorisation_gives_the_same_reduced_housing(solver):
    housing = reduce_housing(ring_fe(), [RING_BORE], [RING_FOOT], 12, n_shapes=0, solver=solver)
    assert np.allclose(housing.eigenfrequencies(6), PREVIOUS["tetra10"], rtol=1e-10, atol=0)
    reference = reduce_housing(ring_fe(), [RING_BORE], [RING_FOOT], 12, n_shapes=0,
                               solver="superlu")
    scale = abs(reference.bore_compliance("B1")).max()
    assert abs(housing.bore_compliance("B1") - reference.bore_compliance("B1")).max() \
        < 1e-10 * scale


def _interior(fe):
    sets = select_interfaces(fe.mesh, [RING_BORE], [RING_FOOT])
    T, bore = ring_constraints(fe.mesh.nodes, sets, [RING_BORE], [RING_FOOT])
    K, M = (T.T @ fe.stiffness @ T).tocsr(), (T.T @ fe.mass @ T).tocsr()
    inner = np.setdiff1d(np.arange(K.shape[0]), bore)
    return K[inner][:, inner].tocsr(), M[inner][:, inner].tocsr()


@pytest.mark.parametrize("solver", SOLVERS)
def test_fixed_interface_modes_equal_a_dense_eigen_solve(solver):
    """Shift-invert Lanczos on the sparse factor vs LAPACK's dense generalized eigh of the same
    fixed-interface matrices (1,911 DOFs): eigenvalues 1e-10, modes 1e-8 (MAC)."""
    K, M = _interior(assemble(ring_mesh(0.04, 0.06, 0.03, 1, 24, 3, "tetra10"), ALUMINIUM))
    assert K.shape[0] > 1000
    w2, V = lowest_modes(K, M, 10, factorize(K, solver))
    w2_full, V_full = la.eigh(K.toarray(), M.toarray(), subset_by_index=[0, 9])
    assert np.allclose(w2, w2_full, rtol=1e-10, atol=0)
    mac = np.abs(np.einsum("ij,ij->j", V, M @ V_full))
    assert np.all(abs(mac - 1) < 1e-8)


def test_assembled_matrices_are_exactly_symmetric_with_sorted_indices():
    fe = ring_fe("hexahedron20")
    for A in (fe.stiffness, fe.mass):
        assert A.has_sorted_indices
        assert abs(A - A.T).max() == 0.0
    # the mass couples only equal directions: 3 entries per node pair, as before
    pairs = sp.csr_matrix((np.ones(fe.mass.nnz), fe.mass.indices, fe.mass.indptr)).nnz
    assert fe.stiffness.nnz == 3 * pairs


def test_factorize_checks_its_choice_and_refuses_a_singular_matrix():
    with pytest.raises(ModelError, match="solver"):
        factorize(sp.eye(1000, format="csr"), "mumps")
    K, _ = _interior(ring_fe())
    for solver in ["cholmod"] + (["pardiso"] if HAVE_PARDISO else []):
        with pytest.raises(SolverError):                  # -K: negative definite
            factorize((-K).tocsr(), solver)(np.ones(K.shape[0]))


def test_auto_takes_pardiso_exactly_when_it_is_installed():
    assert sparse_solver() == ("pardiso" if HAVE_PARDISO else "cholmod")
