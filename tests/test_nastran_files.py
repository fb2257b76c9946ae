"""Housings from Nastran files (pyNastran): BDF meshes, DMIG and OP4 matrices.

The files are written by the tests themselves with pyNastran's writer. The reference for the
BDF import is meshio's independent Nastran reader on the same file (issue 19 acceptance: the
same first eigenfrequencies within 0.1 %); the reference for the matrix files is the in-memory
matrix that was written (DMIG keeps 10 significant digits in its 16-character fields, OP4
ASCII double precision 16).
"""

import numpy as np
import pytest

pytest.importorskip("pyNastran")
from pyNastran.bdf.bdf import BDF  # noqa: E402

from drivetrain_base.errors import ModelError  # noqa: E402
from drivetrain_base.material import Material  # noqa: E402
from housing_models import (Bore, Foot, assemble, catalog, craig_bampton,  # noqa: E402
                            read_mesh, reduce_housing, structured)
from housing_models import nastran_files as nf  # noqa: E402

LENGTHS = (0.2, 0.05, 0.04)
DIVISIONS = (6, 2, 2)
N_MODES = 6
RING_BORE = Bore("B1", (0.0, 0.0, 0.015), (0.0, 0.0, 1.0), 0.04, 0.03)   # as tests/housing_cases
RING_FOOT = Foot("F1", (-0.021, -0.061, -0.001), (0.021, -0.0575, 0.031))


def _clamped_face(mesh):
    """DOFs of the nodes on x = 0, the interface of the reduction."""
    nodes = np.flatnonzero(np.isclose(mesh.nodes[:, 0], 0.0, atol=1e-6 * max(LENGTHS)))
    return (3 * nodes[:, None] + np.arange(3)).ravel()


def _reduced_frequencies(mesh, material):
    fe = assemble(mesh, material)
    return craig_bampton(fe.mass, fe.stiffness, _clamped_face(mesh), N_MODES)\
        .fixed_interface_frequencies


@pytest.mark.parametrize("element", ["tetra", "tetra10", "hexahedron", "hexahedron20"])
def test_box_bdf_imports_and_reduces_like_meshio(tmp_path, element):
    mesh = structured.box_mesh(LENGTHS, DIVISIONS, element)
    material = Material.aluminium()
    file = nf.write_bdf(tmp_path / "box.bdf", mesh, material)
    ours = nf.read_bdf(file)
    theirs = read_mesh(file)                      # meshio's reader, independent of pyNastran
    assert ours.mesh.cell_types == (element,)
    assert ours.mesh.n_nodes == theirs.n_nodes == mesh.n_nodes
    assert ours.material == Material("mat1_1", 71e9, 0.33, 2710.0)
    f_ours = _reduced_frequencies(ours.mesh, ours.material)
    f_meshio = _reduced_frequencies(theirs, material)
    np.testing.assert_allclose(f_ours, f_meshio, rtol=1e-3)       # acceptance: 0.1 %
    # GRIDs in 16-character fields: the file reproduces the in-memory mesh itself
    np.testing.assert_allclose(f_ours, _reduced_frequencies(mesh, material), rtol=1e-9)
    if element in ("tetra10", "hexahedron20"):
        # Euler-Bernoulli cantilever, 1st bending in the 40 mm direction: (1.8751^2 / 2 pi)
        # sqrt(E h^2 / (12 rho L^4)) = 826.8 Hz; shear (L/h = 5) lowers it by ~0.5 %
        h, length = LENGTHS[2], LENGTHS[0]
        euler = 1.8751 ** 2 / (2 * np.pi) * np.sqrt(71e9 * h ** 2 / (12 * 2710.0 * length ** 4))
        assert f_ours[0] == pytest.approx(euler, rel=0.02)
    # density read: the consistent mass integrates to rho V exactly
    assert assemble(ours.mesh, ours.material).total_mass() == \
        pytest.approx(2710.0 * np.prod(LENGTHS), rel=1e-12)


def test_grid_ids_map_to_nodes_whatever_their_order(tmp_path):
    mesh = structured.box_mesh(LENGTHS, (3, 1, 1), "tetra10")
    ids = 1000 + 7 * np.arange(mesh.n_nodes)[::-1]          # descending, gaps
    read = nf.read_bdf(nf.write_bdf(tmp_path / "ids.bdf", mesh, Material.steel(), grid_ids=ids))
    for node in (0, 5, mesh.n_nodes - 1):
        np.testing.assert_allclose(read.mesh.nodes[read.node_index(ids[node])], mesh.nodes[node],
                                   atol=1e-12 * max(LENGTHS))
    np.testing.assert_allclose(_reduced_frequencies(read.mesh, read.material),
                               _reduced_frequencies(mesh, Material.steel()), rtol=1e-9)
    with pytest.raises(ModelError, match="GRID 3 is not a node"):
        read.node_index(3)


def _mm_deck(path, mesh):
    """The box in N, mm, t, written with pyNastran directly (MAT1 in N/mm^2 and t/mm^3)."""
    model = BDF(debug=None)
    for i, xyz in enumerate(mesh.nodes * 1e3, start=1):
        model.add_grid(i, list(xyz))
    model.add_mat1(1, 71e3, None, 0.33, rho=2.71e-9)
    model.add_psolid(1, 1)
    for eid, cell in enumerate(mesh.blocks[0][1] + 1, start=1):
        model.add_chexa(eid, 1, [int(n) for n in cell])
    model.write_bdf(str(path), size=16)
    return path


def test_a_deck_in_mm_reads_with_scales(tmp_path):
    mesh = structured.box_mesh(LENGTHS, DIVISIONS, "hexahedron")
    file = _mm_deck(tmp_path / "mm.bdf", mesh)
    read = nf.read_bdf(file, scale=1e-3, stress_scale=1e6, density_scale=1e12)
    assert read.material.youngs_modulus == pytest.approx(71e9, rel=1e-12)
    assert read.material.density == pytest.approx(2710.0, rel=1e-12)
    np.testing.assert_allclose(_reduced_frequencies(read.mesh, read.material),
                               _reduced_frequencies(mesh, Material.aluminium()), rtol=1e-9)
    with pytest.raises(ModelError, match="scale=0.001") as info:
        nf.read_bdf(file)
    assert info.value.path.endswith("scale")
    with pytest.raises(ModelError, match="did you mean 71000 MPa") as info:
        nf.read_bdf(file, scale=1e-3)
    assert info.value.path.endswith("youngs_modulus")


def test_dmig_round_trip_and_craig_bampton_on_its_labels(tmp_path):
    read = nf.read_bdf(nf.write_bdf(tmp_path / "b.bdf",
                                    structured.box_mesh(LENGTHS, (4, 1, 1), "tetra10"),
                                    Material.steel()))
    fe = assemble(read.mesh, read.material)
    dofs = nf.fe_dofs(read.grid_ids)
    file = nf.write_dmig(tmp_path / "km.pch", {"KAAX": (fe.stiffness, dofs),
                                               "maax": (fe.mass, dofs)})
    back = nf.read_dmig(file)
    assert set(back) == {"KAAX", "MAAX"}
    for name, original in (("KAAX", fe.stiffness), ("MAAX", fe.mass)):
        assert back[name].dofs == dofs
        scale = abs(original).max()
        assert abs(back[name].matrix - original).max() <= 1e-9 * scale   # 10 digits kept
    face = _clamped_face(read.mesh)
    labels = [dofs[i] for i in face]
    k, m = back["KAAX"], back["MAAX"]
    from_file = craig_bampton(m.matrix, k.matrix, k.dof_index(labels), N_MODES)
    native = craig_bampton(fe.mass, fe.stiffness, face, N_MODES)
    # 1e-10 relative entry errors, amplified by K's condition (lambda_max / lambda_min ~ 1e3)
    np.testing.assert_allclose(from_file.fixed_interface_frequencies,
                               native.fixed_interface_frequencies, rtol=1e-6)
    np.testing.assert_allclose(from_file.stiffness, native.stiffness,
                               atol=1e-6 * abs(native.stiffness).max())
    with pytest.raises(ModelError, match=r"no row \(1, 4\)"):
        k.dof_index([(1, 4)])


def test_dmig_pairs_in_either_triangle_are_mirrored_and_must_agree(tmp_path):
    """IFO=6 gives each off-diagonal pair once; a deck may mix the triangles."""
    model = BDF(debug=None)
    cols = [(1, 1), (1, 1), (1, 2), (1, 3), (1, 3)]
    rows = [(1, 1), (1, 2), (1, 2), (1, 2), (1, 3)]       # (1,2)-(1,3) in the upper triangle
    model.add_dmig("KMIX", 6, 2, 2, 0, None, cols, rows, Real=[4.0, -1.0, 5.0, -2.0, 6.0])
    model.add_dmig("KBAD", 6, 2, 2, 0, None, [(1, 1), (1, 2), (1, 1), (1, 2)],
                   [(1, 2), (1, 1), (1, 1), (1, 2)], Real=[-1.0, -1.5, 4.0, 5.0])
    model.write_bdf(str(tmp_path / "mix.pch"), size=16)
    mixed = nf.read_dmig(tmp_path / "mix.pch", names=["KMIX"])["KMIX"]
    np.testing.assert_array_equal(mixed.matrix.toarray(),
                                  [[4.0, -1.0, 0.0], [-1.0, 5.0, -2.0], [0.0, -2.0, 6.0]])
    err = _error(nf.read_dmig, tmp_path / "mix.pch", names=["KBAD"])
    assert err.path.endswith("DMIG.KBAD") and "not symmetric" in str(err)


def test_op4_round_trip_of_reduced_matrices(tmp_path):
    fe = assemble(structured.box_mesh(LENGTHS, (4, 1, 1), "hexahedron20"), Material.steel())
    cb = craig_bampton(fe.mass, fe.stiffness, _clamped_face(fe.mesh), N_MODES)
    file = nf.write_op4(tmp_path / "cb.op4", {"KAA": cb.stiffness, "MAA": cb.mass})
    back = nf.read_op4(file)
    assert list(back) == ["KAA", "MAA"]
    for name, original in (("KAA", cb.stiffness), ("MAA", cb.mass)):
        assert back[name].shape == original.shape
        assert abs(back[name] - original).max() <= 1e-14 * abs(original).max()
    assert set(nf.read_op4(file, names=["maa"])) == {"MAA"}
    with pytest.raises(ModelError, match="no matrix KGG"):
        nf.read_op4(file, names=["KGG"])


def _edited(tmp_path, old, new, name="bad.bdf"):
    good = nf.write_bdf(tmp_path / "good.bdf", structured.box_mesh(LENGTHS, (2, 1, 1), "tetra"),
                        Material.steel())
    text = good.read_text()
    assert old in text
    (tmp_path / name).write_text(text.replace(old, new, 1))
    return tmp_path / name


def _error(call, *args, **kwargs) -> ModelError:
    with pytest.raises(ModelError) as info:
        call(*args, **kwargs)
    return info.value


def test_bad_bdf_files_are_model_errors_naming_card_and_field(tmp_path):
    assert "no such Nastran file" in str(_error(nf.read_bdf, tmp_path / "none.bdf"))
    garbled = _edited(tmp_path, "GRID*                  2                              0.",
                      "GRID*                  2                             abc")
    err = _error(nf.read_bdf, garbled)
    assert err.path.endswith("GRID.2") and "field #3" in str(err)
    err = _error(nf.read_bdf, _edited(tmp_path, "PSOLID         1       1",
                                      "PSOLID         1       1\nPSOLID         2       1"
                                      "\nCPENTA        99       2       1       2       3"
                                      "       4       5       6"))
    assert err.path.endswith("CPENTA") and "ignore_cards=('CPENTA',)" in str(err)
    rbe2 = _edited(tmp_path, "PSOLID         1       1", "PSOLID         1       1\n"
                   "RBE2         100       1  123456       2       3", name="rbe2.bdf")
    assert _error(nf.read_bdf, rbe2).path.endswith("RBE2")
    assert nf.read_bdf(rbe2, ignore_cards=["rbe2"]).mesh.n_elements == 12
    shell = _edited(tmp_path, "PSOLID         1       1", "PSOLID         1       1\n"
                    "PSHELL         3       1    .002", name="shell.bdf")
    (tmp_path / "shell.bdf").write_text(shell.read_text().replace("CTETRA         2       1",
                                                                   "CTETRA         2       3", 1))
    assert "a PSHELL, not a PSOLID" in str(_error(nf.read_bdf, tmp_path / "shell.bdf"))
    err = _error(nf.read_bdf, _edited(tmp_path, "CTETRA         2       1",
                                      "CTETRA         2       5"))
    assert err.path.endswith("PSOLID.5")
    err = _error(nf.read_bdf, _edited(tmp_path, "CTETRA         2       1       1",
                                      "CTETRA         2       1     999"))
    assert err.path.endswith("CTETRA.2.G") and "GRID 999" in str(err)
    no_rho = _edited(tmp_path, "    7850.", "")
    assert _error(nf.read_bdf, no_rho).path.endswith("MAT1.1.RHO")
    two = _edited(tmp_path, "PSOLID         1       1",
                  "PSOLID         1       1\nPSOLID         2       2\n"
                  + "".join(f"{v:>8}" for v in ("MAT1    ", 2, "7.e10", "", ".3", "2700.")))
    (tmp_path / "two.bdf").write_text(two.read_text().replace("CTETRA         2       1",
                                                               "CTETRA         2       2", 1))
    assert _error(nf.read_bdf, tmp_path / "two.bdf").path.endswith("PSOLID.MID")


def test_a_partial_quadratic_tetra_is_refused_with_its_id(tmp_path):
    good = nf.write_bdf(tmp_path / "good.bdf", structured.box_mesh(LENGTHS, (2, 1, 1),
                                                                    "tetra10"), Material.steel())
    lines = good.read_text().splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("CTETRA         1 "))
    lines[first + 1] = lines[first + 1][:-8]                     # drop the 10th node (G10)
    partial = tmp_path / "partial.bdf"
    partial.write_text("\n".join(lines) + "\n")
    err = _error(nf.read_bdf, partial)
    assert err.path.endswith("CTETRA.1.G") and "has 9 nodes" in str(err)


def test_a_catalog_housing_goes_out_and_back_through_op4(tmp_path):
    """Data out: a ReducedHousing's matrices for another code, unchanged on reading back."""
    housing = catalog.load("ev_two_stage")
    file = nf.write_op4(tmp_path / "ev.op4", {"KAA": housing.stiffness, "MAA": housing.mass})
    back = nf.read_op4(file)
    np.testing.assert_array_equal(back["KAA"], housing.stiffness)
    np.testing.assert_array_equal(back["MAA"], housing.mass)


def test_grids_in_local_coordinate_systems_land_in_the_basic_one(tmp_path):
    """GRIDs in a rotated, shifted CORD2R (and one in a CORD2C) give the mesh written in basic
    coordinates and so the same frequencies; the local coordinates (~0.3 m) keep 10 digits in
    their 16-character fields: 1e-9 of the box size, frequencies 1e-7."""
    mesh = structured.box_mesh(LENGTHS, (3, 1, 1), "tetra10")
    origin, angle = np.array([0.3, -0.1, 0.05]), np.radians(30.0)
    ex, ez = np.array([np.cos(angle), np.sin(angle), 0.0]), np.array([0.0, 0.0, 1.0])
    axes = np.array([ex, np.cross(ez, ex), ez])
    model = BDF(debug=None)
    model.add_cord2r(5, list(origin), list(origin + ez), list(origin + ex))
    model.add_cord2c(6, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    for nid, xyz in enumerate(mesh.nodes, start=1):
        if nid == 1:                                  # cylindrical: r, theta (deg), z
            r, theta = np.hypot(*xyz[:2]), np.degrees(np.arctan2(xyz[1], xyz[0]))
            model.add_grid(nid, [r, theta, xyz[2]], cp=6)
        else:
            model.add_grid(nid, list(axes @ (xyz - origin)), cp=5)
    model.add_mat1(1, 71e9, None, 0.33, rho=2710.0)
    model.add_psolid(1, 1)
    for eid, cell in enumerate(mesh.blocks[0][1] + 1, start=1):
        model.add_ctetra(eid, 1, [int(n) for n in cell])
    model.write_bdf(str(tmp_path / "local.bdf"), size=16, is_double=True)
    read = nf.read_bdf(tmp_path / "local.bdf")
    np.testing.assert_allclose(read.mesh.nodes, mesh.nodes, atol=1e-9 * max(LENGTHS))
    np.testing.assert_allclose(_reduced_frequencies(read.mesh, read.material),
                               _reduced_frequencies(mesh, Material.aluminium()), rtol=1e-7)


def test_grid_in_an_undefined_system_and_bad_matrices_are_refused(tmp_path):
    local = _edited(tmp_path, "GRID*                  3                              0.",
                    "GRID*                  3               4              0.")
    err = _error(nf.read_bdf, local)
    assert err.path.endswith("GRID.3.CP") and "does not define" in str(err)
    square = BDF(debug=None)
    square.add_dmig("KX", 1, 2, 2, 0, None, [(1, 1), (1, 1)], [(1, 1), (1, 2)], Real=[1.0, 2.0])
    square.write_bdf(str(tmp_path / "sq.pch"), size=16)
    assert _error(nf.read_dmig, tmp_path / "sq.pch").path.endswith("DMIG.KX")
    assert "no DMIG MAAX" in str(_error(nf.read_dmig, tmp_path / "sq.pch", names=["MAAX"]))
    (tmp_path / "junk.op4").write_text("this is not an OP4 file\n")
    assert _error(nf.read_op4, tmp_path / "junk.op4").path == str(tmp_path / "junk.op4")
    assert _error(nf.write_op4, tmp_path / "x.op4", {"TOO_LONG_NAME": np.eye(2)}).path == \
        "matrices"
    unsymmetric = np.array([[1.0, 2.0], [0.0, 1.0]])
    assert _error(nf.write_dmig, tmp_path / "u.pch",
                  {"K": (unsymmetric, [(1, 1), (1, 2)])}).path == "matrices.K"


@pytest.mark.parametrize("element", ["tetra10", "hexahedron20"])
def test_ring_housing_from_bdf_reduces_to_the_same_reduced_housing(tmp_path, element):
    """BDF -> read_bdf -> reduce_housing (rigid-ring bore, fixed foot) gives the ReducedHousing
    of the same file read by meshio: frequencies and bore compliance (acceptance 0.1 %)."""
    mesh = structured.ring_mesh(0.04, 0.06, 0.03, 2, 16, 3, element)
    file = nf.write_bdf(tmp_path / "ring.bdf", mesh, Material.aluminium())
    deck = nf.read_bdf(file)
    housings = [reduce_housing(assemble(m, deck.material), [RING_BORE], [RING_FOOT], 8,
                               n_shapes=0) for m in (deck.mesh, read_mesh(file))]
    ours, meshio_path = housings
    np.testing.assert_allclose(ours.eigenfrequencies(), meshio_path.eigenfrequencies(),
                               rtol=1e-3)
    compliance = meshio_path.bore_compliance("B1")
    np.testing.assert_allclose(ours.bore_compliance("B1"), compliance, rtol=1e-3,
                               atol=1e-9 * abs(compliance).max())


def test_nastran_matrices_on_the_deck_mesh_reduce_to_the_same_housing(tmp_path):
    """fe_model_from_dmig: K and M from DMIG (GRID ids descending, so the DMIG row order is
    not the mesh order) on the BDF mesh -> reduce_housing equals the native reduction of the
    same mesh (frequencies 1e-6: the DMIG keep 10 digits, see the DMIG test)."""
    mesh = structured.ring_mesh(0.04, 0.06, 0.03, 2, 16, 3, "tetra10")
    ids = 10 * np.arange(mesh.n_nodes, 0, -1)
    deck = nf.read_bdf(nf.write_bdf(tmp_path / "ring.bdf", mesh, Material.aluminium(),
                                    grid_ids=ids))
    fe = assemble(mesh, Material.aluminium())
    dofs = nf.fe_dofs(ids)                               # the original mesh's node order
    matrices = nf.read_dmig(nf.write_dmig(tmp_path / "ring.pch", {
        "KAAX": (fe.stiffness, dofs), "MAAX": (fe.mass, dofs)}))
    from_nastran = nf.fe_model_from_dmig(deck, matrices["KAAX"], matrices["MAAX"])
    housings = [reduce_housing(model, [RING_BORE], [RING_FOOT], 8, n_shapes=0)
                for model in (from_nastran, fe)]
    np.testing.assert_allclose(housings[0].eigenfrequencies(), housings[1].eigenfrequencies(),
                               rtol=1e-6)
    compliance = housings[1].bore_compliance("B1")
    np.testing.assert_allclose(housings[0].bore_compliance("B1"), compliance, rtol=1e-5,
                               atol=1e-9 * abs(compliance).max())
    short = nf.NastranMatrix("KAAX", matrices["KAAX"].matrix[:-3, :-3],
                             matrices["KAAX"].dofs[:-3])
    with pytest.raises(ModelError, match="has no row for") as info:
        nf.fe_model_from_dmig(deck, short, matrices["MAAX"])
    assert info.value.path == "stiffness"
