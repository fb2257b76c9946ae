"""Floating-frame inertia terms of the reduced housing (a housing on elastic mounts).

References: the rigid-body mass matrix against the closed-form mass and inertia of a
hollow box and against a direct quadrature of rho, rho x and rho x x^T over the
catalog mesh's elements; every FFRF inertia invariant against exudyn.FEM's
ObjectFFRFreducedOrderInterface (computed there from the full FE matrices); the
free-free frequencies of the floating reduced model against a full FE eigen-solve.
"""

import dataclasses
import json
import types

import numpy as np
import pytest

import drivetrain_mbs as dm
import housing_models as hm
from drivetrain_mbs import ModelError
from housing_models.elements import ELEMENTS
from housing_models.floating import FloatingTerms, ffrf_invariants, floating_terms
from housing_models.reduction import fem_interface, ring_constraints
from housing_models.solvers import lowest_modes
from housing_models.storage import _checksum, housing_arrays

from housing_cases import ALUMINIUM, RING_BORE, RING_FOOT, hollow_box_fe, ring_fe


def _box_moments(lo, hi, rho):
    """Mass, first moments and second moments of a solid box [lo, hi] (closed form)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    length = hi - lo
    first = (hi ** 2 - lo ** 2) / 2          # integral of x_d over its side
    second = (hi ** 3 - lo ** 3) / 3         # integral of x_d^2 over its side
    vol = np.prod(length)
    mass = rho * vol
    moment = rho * vol * first / length
    xx = np.empty((3, 3))
    for d in range(3):
        for e in range(3):
            if d == e:
                xx[d, d] = rho * vol * second[d] / length[d]
            else:
                xx[d, e] = rho * vol * first[d] * first[e] / (length[d] * length[e])
    return mass, moment, xx


def _rigid_mass(mass, moment, xx):
    """6x6 M_rr of a body from its mass, first moments m c and second moments int rho x x^T."""
    c = moment
    skew = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    inertia = np.trace(xx) * np.eye(3) - xx
    return np.block([[mass * np.eye(3), -skew], [skew, inertia]])


def test_rigid_mass_of_a_hollow_box_is_its_closed_form_mass_and_inertia():
    """Hollow box 200 x 160 x 120 mm, 20 mm walls (linear tetrahedra, whose consistent mass
    integrates x x^T exactly): M_rr = outer box minus cavity in closed form, to 1e-12."""
    fe = hollow_box_fe()
    terms = floating_terms(fe, np.zeros((fe.n_dofs, 0)))
    rho = ALUMINIUM.density
    outer = _box_moments((0, 0, 0), (0.2, 0.16, 0.12), rho)
    cavity = _box_moments((0.02, 0.02, 0.02), (0.18, 0.14, 0.10), rho)
    expected = _rigid_mass(*(a - b for a, b in zip(outer, cavity)))
    assert terms.rigid_mass == pytest.approx(expected, rel=1e-12, abs=1e-12 * expected[0, 0])
    assert terms.mass == pytest.approx(fe.total_mass(), rel=1e-12)
    assert terms.center_of_mass == pytest.approx([0.1, 0.08, 0.06], rel=1e-12)


def _quadrature_moments(mesh, rho):
    """int rho, int rho x, int rho x x^T over the elements by a 5-point-per-direction rule
    (exact for the isoparametric Tet10 maps of the mesh up to degree 9)."""
    mass, moment, xx = 0.0, np.zeros(3), np.zeros((3, 3))
    for kind, conn in mesh.blocks:
        elem = ELEMENTS[kind]
        pts, w = elem.rule(5)
        N, dN = elem.shape(pts)
        x = mesh.nodes[conn]
        xq = np.einsum("qa,ead->eqd", N, x)
        det = np.linalg.det(np.einsum("ead,qaf->eqdf", x, dN))
        wd = rho * det * w
        mass += wd.sum()
        moment += np.einsum("eq,eqd->d", wd, xq)
        xx += np.einsum("eq,eqd,eqf->df", wd, xq, xq)
    return mass, moment, xx


@pytest.mark.parametrize("name", hm.catalog.names())
def test_catalog_rigid_mass_equals_the_fe_mass_and_inertia(name):
    """The stored M_rr of each catalog housing against a direct quadrature of the mass and
    inertia over its Tet10 mesh (no mass matrix involved): within 1e-12 (measured 1e-14)."""
    housing = hm.catalog.load(name)
    mesh = hm.catalog.load_mesh(name)
    rho = housing.metadata["material"]["density"]
    expected = _rigid_mass(*_quadrature_moments(mesh, rho))
    rr = housing.floating.rigid_mass
    assert rr == pytest.approx(expected, rel=1e-12, abs=1e-12 * np.abs(expected).max())
    assert housing.floating.mass == pytest.approx(housing.metadata["total_mass"], rel=1e-12)
    assert housing.floating.center_of_mass == pytest.approx(housing.metadata["center_of_mass"],
                                                           rel=1e-9)
    # the traces of the mode products are the reduced mass matrix (sum_d U_d^T M_s U_d)
    trace = np.einsum("ddjk->jk", housing.floating.mode_products)
    assert trace == pytest.approx(housing.mass, abs=1e-12 * np.abs(housing.mass).max())


def _exudyn_invariants(fem):
    from exudyn.FEM import ObjectFFRFreducedOrderInterface
    cms = ObjectFFRFreducedOrderInterface(fem)
    return {"mass": cms.totalMass, "inertia": cms.inertiaLocal, "centerOfMass": cms.chiU,
            **{k: getattr(cms, k) for k in ("mPsiTildePsi", "mPsiTildePsiTilde", "mPhitTPsi",
                                            "mPhitTPsiTilde", "mXRefTildePsi",
                                            "mXRefTildePsiTilde")}}


@pytest.mark.parametrize("rotate", [False, True])
def test_ffrf_invariants_equal_exudyns_interface(rotate):
    """All inertia parameters of ObjectFFRFreducedOrder from the stored second moments equal
    exudyn.FEM.ObjectFFRFreducedOrderInterface(fem_interface(...)) (full FE matrices), also
    after rotating the terms into another frame (the FE model rotated instead), to 1e-12."""
    fe = ring_fe()
    fem = fem_interface(fe, [RING_BORE], [RING_FOOT], 8)
    phi = fem.modeBasis["matrix"]
    terms = floating_terms(fe, phi)
    if rotate:
        a, b = 0.7, -0.4
        R = (np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
             @ np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]]))
        terms = terms.rotated(R)
        big = np.kron(np.eye(fe.mesh.n_nodes), R)
        fem.nodes = {"Position": fe.mesh.nodes @ R.T}
        fem.modeBasis = {"matrix": big @ phi, "type": "HCBmodes"}
    ours = ffrf_invariants(terms)
    for key, ref in _exudyn_invariants(fem).items():
        ref = np.asarray(ref, dtype=float)
        assert np.shape(ours[key]) == ref.shape, key
        assert np.abs(np.asarray(ours[key]) - ref).max() <= 1e-12 * max(np.abs(ref).max(), 1e-30), key


def test_reduce_housing_stores_the_floating_terms_and_truncates_them():
    fe = ring_fe()
    housing = hm.reduce_housing(fe, [RING_BORE], [RING_FOOT], 10, n_shapes=0)
    assert housing.floating.n_coordinates == housing.n_coordinates
    small = housing.truncated(4)
    assert small.floating.n_coordinates == 10
    assert small.floating.coupling == pytest.approx(housing.floating.coupling[:, :10])
    # a nested basis: the truncated terms are those of a reduction with fewer modes
    direct = hm.reduce_housing(fe, [RING_BORE], [RING_FOOT], 4, n_shapes=0)
    assert small.floating.coupling == pytest.approx(direct.floating.coupling, rel=1e-6,
                                                    abs=1e-9 * np.abs(direct.floating.coupling).max())


def test_free_free_frequencies_of_the_ring_converge_to_the_fe_model():
    """Ring with its rigid bore ring, free: the floating reduced model's frequencies bound
    those of the full FE model (same rigid ring and tied foot) from above and fall towards
    them with more modes (Rayleigh-Ritz on nested bases); six rigid-body modes at zero."""
    fe = ring_fe()
    sets = hm.select_interfaces(fe.mesh, [RING_BORE], [RING_FOOT])
    frame = types.SimpleNamespace(name=RING_FOOT.name, center=np.zeros(3))
    T, _ = ring_constraints(fe.mesh.nodes, sets, [RING_BORE, frame], [])
    K, M = (T.T @ fe.stiffness @ T).tocsr(), (T.T @ fe.mass @ T).tocsr()
    shift = (2 * np.pi * 1000.0) ** 2
    w2, _ = lowest_modes((K + shift * M).tocsr(), M, 10)
    full = np.sqrt(np.clip(w2 - shift, 0.0, None)) / (2 * np.pi)
    errors = []
    for modes in (3, 8, 16):
        red = hm.reduce_housing(fe, [RING_BORE], [RING_FOOT], modes,
                                n_shapes=0).free_frequencies(10)
        assert np.all(red[:6] < 1e-3 * full[6])
        assert np.all(red[6:] >= full[6:] * (1 - 1e-9))
        errors.append(red[6:] / full[6:] - 1)
    assert np.all(np.diff(errors, axis=0) <= 1e-12), errors


def test_vehicle_free_free_frequencies_equal_the_full_fe_eigen_solve():
    """The floating vehicle housing (9 rigid-ring bores x 6 + 48 modes, feet as one rigid
    frame) against a free-free shift-invert eigen-solve of its full 124,296-DOF Tet10 model
    with the same rigid bore rings and the feet free (no tie): six rigid-body modes, then
    the first six elastic modes within 1 % (measured 0.17-0.33 %; with the feet tied into
    one rigid frame, the model's own assumption, 0.10-0.27 %; the seventh free-feet mode,
    1,714 Hz, moves the feet apart and is missing from the tied model: see
    docs/housing_coupling.md)."""
    name = "vehicle_3axis"
    housing = hm.catalog.load(name)
    mesh = hm.catalog.load_mesh(name)
    fe = hm.assemble(mesh, dm.Material(**housing.metadata["material"]))
    bores = [hm.Bore(b.name, b.position, b.axis, b.radius, b.width)
             for b in housing.bores.values()]
    sets = hm.select_interfaces(mesh, bores, [])
    T, _ = ring_constraints(mesh.nodes, sets, bores, [])
    K, M = (T.T @ fe.stiffness @ T).tocsr(), (T.T @ fe.mass @ T).tocsr()
    shift = (2 * np.pi * 300.0) ** 2                    # K is singular: solve K + s M
    w2, _ = lowest_modes((K + shift * M).tocsr(), M, 12)
    full = np.sqrt(np.clip(w2 - shift, 0.0, None)) / (2 * np.pi)
    reduced = housing.free_frequencies(12)
    assert np.all(full[:6] < 1.0) and np.all(reduced[:6] < 1.0)
    assert np.all(np.abs(reduced[6:] / full[6:] - 1) < 0.01), reduced[6:] / full[6:] - 1


def _schema_1_copy(housing, path):
    """The housing written in the layout of schema 1 (no floating terms)."""
    arrays, header = housing_arrays(dataclasses.replace(housing, floating=None))
    header.pop("floating")
    header["schema_version"] = 1
    header["checksum"] = _checksum(arrays, header)
    text = json.dumps(header, sort_keys=True)
    np.savez_compressed(path, **arrays, header_json=np.frombuffer(text.encode(), np.uint8))
    return path


def test_schema_1_files_are_read_without_floating_terms(tmp_path):
    housing = hm.catalog.load("ev_two_stage")
    old = hm.ReducedHousing.load(_schema_1_copy(housing, tmp_path / "old.npz"))
    assert old.floating is None and old == dataclasses.replace(housing, floating=None)
    assert old.eigenfrequencies(3) == pytest.approx(housing.eigenfrequencies(3))
    with pytest.raises(ModelError, match="floating: the housing has no floating"):
        old.free_frequencies()
    again = hm.ReducedHousing.load(housing.save(tmp_path / "new"))
    assert again == housing and again.floating is not None


def test_floating_terms_reject_bad_input():
    good = hm.catalog.load("ev_two_stage").floating
    with pytest.raises(ModelError, match="floating.rigid_mass: must be positive definite"):
        FloatingTerms(-good.rigid_mass, good.coupling, good.mode_products, good.position_products)
    with pytest.raises(ModelError, match="floating.mode_products: must have shape"):
        FloatingTerms(good.rigid_mass, good.coupling, good.mode_products[:, :, :3],
                      good.position_products)
    housing = hm.catalog.load("ev_two_stage")
    with pytest.raises(ModelError, match="floating.coupling: the floating terms have"):
        dataclasses.replace(housing, floating=good.truncated(10))


def test_free_housing_rows_give_the_absolute_motion_and_damping_spares_rigid_motion():
    """`floating_housing`: for a random state z = (r, q) every rows array (bores, feet,
    measuring points, patches) gives the motion Phi_r r + Psi q evaluated at its point,
    with the rigid transfer u = t + theta x p written out here (1e-12; patches, kept in
    single precision, 1e-6); its frequencies are the free-free ones; its damping (2 % modal
    on the free-free modes) leaves the rigid-body motion undamped and damps every elastic
    mode by 2 %."""
    import scipy.linalg as la
    housing = hm.catalog.load("vehicle_3axis").truncated(12)
    free = housing.floating_housing()
    nb = 6 * len(housing.bores)
    rng = np.random.default_rng(3)
    r, q = rng.normal(size=6) * 1e-4, rng.normal(size=housing.n_coordinates) * 1e-5

    def rigid(p):
        return r[:3] + np.cross(r[3:], p)
    shift = np.concatenate([rigid(b.position) for b in housing.bores.values()])
    rot = np.tile(r[3:], len(housing.bores)).reshape(-1, 3)
    absolute_b = q[:nb] + np.column_stack([shift.reshape(-1, 3), rot]).ravel()
    w = np.concatenate([absolute_b, r, q[nb:]])
    for name, item in housing.interfaces.items():
        expected = item.rows @ q + np.concatenate([rigid(item.position), r[3:]])
        assert free.interfaces[name].rows @ w == pytest.approx(expected, abs=1e-12 * 1e-4), name
    for name, p in housing.measuring_points.items():
        expected = p.rows @ q + rigid(p.position)
        assert free.measuring_points[name].rows @ w == pytest.approx(
            expected, abs=1e-12 * np.abs(expected).max()), name
    patches = np.asarray(housing.patches.rows, float) @ q + np.array(
        [rigid(c) for c in housing.patches.centroids])
    assert np.asarray(free.patches.rows, float) @ w == pytest.approx(
        patches, abs=1e-6 * np.abs(patches).max())
    assert free.coordinate_names()[nb:nb + 6] == [f"frame.{d}" for d in
                                                  ("ux", "uy", "uz", "rx", "ry", "rz")]
    # the six rigid-body frequencies are zero to rounding: sqrt(eps * lambda_max) / (2 pi)
    # of the problem's largest eigenvalue, which depends on the LAPACK build (1e-6 to 2e-4 Hz
    # measured), so they are compared with that scale; the elastic ones relatively
    f_free, f_ref = free.eigenfrequencies(14), housing.free_frequencies(14)
    zero = 1e-6 * housing.free_frequencies().max()
    assert np.all(np.abs(f_free[:6]) < zero) and np.all(np.abs(f_ref[:6]) < zero)
    assert f_free[6:] == pytest.approx(f_ref[6:], rel=1e-9)
    w2, modes = la.eigh(free.stiffness, free.mass)
    d = modes.T @ free.damping_matrix() @ modes
    omega = np.sqrt(w2[6:])
    assert np.abs(d[:6]).max() < 1e-6 * np.abs(d).max()
    assert np.diag(d)[6:] / (2 * omega) == pytest.approx(0.02, rel=1e-6)


def test_the_free_housing_counts_its_frame_apart_from_its_modes():
    """A free housing (`floating_housing`) has six frame coordinates after the bores: they
    are not modes, so n_modes is the grounded housing's, and the ERP's ``modes=0`` keeps
    the rigid motion (frame) while dropping every elastic mode."""
    from drivetrain_mbs.analyses.erp_spectrum import _mode_mask
    grounded = hm.catalog.load("ev_two_stage").truncated(12)
    free = grounded.floating_housing()
    assert free.is_free and not grounded.is_free
    assert free.n_modes == grounded.n_modes == 12
    assert free.coordinate_names()[6 * len(free.bores):][:7] == [
        "frame.ux", "frame.uy", "frame.uz", "frame.rx", "frame.ry", "frame.rz", "mode_1"]
    keep = np.diag(_mode_mask(free, 0))
    assert keep.sum() == 6 * len(free.bores) + 6 and keep[-12:].sum() == 0
    with pytest.raises(dm.ModelError, match="modes"):
        _mode_mask(free, 13)
    with pytest.raises(dm.ModelError, match="grounded housing"):
        free.truncated(4)
