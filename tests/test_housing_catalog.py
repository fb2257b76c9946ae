"""Bundled housings: reduction accuracy against the full FE model, files, plots, exports."""

import json
import zipfile

import meshio
import numpy as np
import pytest

import drivetrain_mbs as dm
import housing_models as hm
from drivetrain_mbs import ModelError
from housing_models.reduction import ring_constraints
from housing_models.solvers import lowest_modes
from housing_models.spec import HousingSpec
from housing_models.storage import SCHEMA_VERSION, read_header


@pytest.mark.parametrize("name", hm.catalog.names())
def test_catalog_housing_describes_its_gearbox(name):
    box = dm.examples.BUILDERS[name]()
    housing = hm.catalog.load(name)
    assert list(housing.bores) == list(box.bearings)
    for bearing in box.bearings.values():
        bore = housing.bores[bearing.name]
        assert np.allclose(bore.position, box.shafts[bearing.shaft].point(bearing.position))
        assert bore.radius == bearing.catalog.outer_diameter / 2
    assert len(housing.feet) == 4 and housing.n_modes == 48
    assert set(housing.measuring_points) >= {"top_middle", "bottom_middle", "right_middle",
                                             "rib_right"}
    assert all(p.offset < 0.006 for p in housing.measuring_points.values())
    assert housing.patches.exterior.all() and len(housing.patches) > 300
    meta = housing.metadata
    assert meta["units"].startswith("SI") and meta["element_types"] == ["tetra10"]
    assert meta["total_mass"] == pytest.approx(housing.metadata["total_mass"])
    assert 15.0 < meta["total_mass"] < 40.0
    f = housing.eigenfrequencies(1)[0]
    assert 300.0 < f < 2000.0                      # plausible for a cast gearbox housing


def test_catalog_reduction_reproduces_the_full_fe_eigen_solve():
    """First 8 eigenfrequencies of the bundled EV housing, feet fixed and bores rigid rings:
    the shipped Craig-Bampton model (8 bores x 6 + 48 fixed-interface modes) against a
    sparse shift-invert eigen-solve of the same 119,193-DOF Tet10 model rebuilt from the
    shipped mesh. Measured: 0.02-0.21 % (the vehicle housing, 9 bores + 48 modes: 0.06-0.49 %,
    see docs/housing.md). Required: within 1 %."""
    name = "ev_two_stage"
    housing = hm.catalog.load(name)
    mesh = hm.catalog.load_mesh(name)
    assert mesh.hash == housing.metadata["mesh_hash"]
    fe = hm.assemble(mesh, dm.Material(**housing.metadata["material"]))
    assert fe.total_mass() == pytest.approx(housing.metadata["total_mass"], rel=1e-12)
    bores = [hm.Bore(b.name, b.position, b.axis, b.radius, b.width)
             for b in housing.bores.values()]
    feet = HousingSpec.for_gearbox(dm.examples.ev_two_stage()).foot_interfaces()
    sets = hm.select_interfaces(mesh, bores, feet)
    assert [len(sets[n]) for n in housing.interfaces] == [i.n_nodes for i in
                                                           housing.interfaces.values()]
    T, _ = ring_constraints(mesh.nodes, sets, bores, feet)
    w2, _ = lowest_modes((T.T @ fe.stiffness @ T).tocsr(), (T.T @ fe.mass @ T).tocsr(), 8)
    full = np.sqrt(w2) / (2 * np.pi)
    reduced = housing.eigenfrequencies(8)
    assert np.all(reduced >= full * (1 - 1e-9))
    assert np.all(reduced / full - 1 < 0.01), reduced / full - 1


def test_save_load_round_trip_is_equal(tmp_path):
    housing = hm.catalog.load("vehicle_3axis")
    path = housing.save(tmp_path / "copy")
    assert path.name == "copy.npz"
    back = hm.ReducedHousing.load(path)
    assert back == housing
    assert np.array_equal(back.mass, housing.mass) and back.metadata == housing.metadata
    assert back.patches.rows.dtype == np.float32 and back.surface.shapes.dtype == np.float16
    assert back.truncated(10) == housing.truncated(10)
    assert back.truncated(10) != housing


def _rewrite(src, dst, change):
    """Copy an npz, passing each member's bytes through change(name, bytes)."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w") as zout:
        for item in zin.infolist():
            zout.writestr(item, change(item.filename, zin.read(item.filename)))


def _header_member(data: bytes, edit) -> bytes:
    import io
    arr = np.load(io.BytesIO(data), allow_pickle=False)
    header = edit(json.loads(bytes(arr).decode()))
    out = io.BytesIO()
    np.save(out, np.frombuffer(json.dumps(header).encode(), np.uint8))
    return out.getvalue()


def test_tampered_newer_and_foreign_files_are_refused(tmp_path):
    src = hm.catalog.path("ev_two_stage")

    def bump(name, data):
        return _header_member(data, lambda h: dict(h, schema_version=SCHEMA_VERSION + 1)) \
            if name == "header_json.npy" else data
    _rewrite(src, tmp_path / "newer.npz", bump)
    with pytest.raises(ModelError, match=f"schema_version: the file has schema {SCHEMA_VERSION + 1}, "
                                         "written by a newer drivetrain_mbs; this version reads "
                                         f"schema {SCHEMA_VERSION}"):
        hm.ReducedHousing.load(tmp_path / "newer.npz")

    def stiffer(name, data):
        if name != "stiffness.npy":
            return data
        import io
        k = np.load(io.BytesIO(data), allow_pickle=False) * 1.01
        out = io.BytesIO()
        np.save(out, k)
        return out.getvalue()
    _rewrite(src, tmp_path / "tampered.npz", stiffer)
    with pytest.raises(ModelError, match="do not match the file's checksum: the file was modified"):
        hm.ReducedHousing.load(tmp_path / "tampered.npz")

    def moved(name, data):
        def edit(h):
            h["interfaces"][0]["position"][0] += 0.001
            return h
        return _header_member(data, edit) if name == "header_json.npy" else data
    _rewrite(src, tmp_path / "moved.npz", moved)
    with pytest.raises(ModelError, match="checksum"):
        hm.ReducedHousing.load(tmp_path / "moved.npz")

    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ModelError, match="not a housing file"):
        hm.ReducedHousing.load(tmp_path / "other.npz")
    (tmp_path / "junk.npz").write_bytes(b"junk")
    with pytest.raises(ModelError, match="cannot read the housing file"):
        hm.ReducedHousing.load(tmp_path / "junk.npz")
    assert read_header(src)["schema_version"] == SCHEMA_VERSION


def _flip_byte(file, member, where):
    """Flip one byte of a member's stored (compressed) data, ``where`` in [0, 1)."""
    raw = bytearray(file.read_bytes())
    with zipfile.ZipFile(file) as z:
        info = z.getinfo(member)
    name_len, extra_len = np.frombuffer(raw[info.header_offset + 26:info.header_offset + 30],
                                        "<u2")
    start = info.header_offset + 30 + int(name_len) + int(extra_len)
    raw[start + int(where * info.compress_size)] ^= 0xFF
    file.write_bytes(bytes(raw))


@pytest.mark.parametrize("member", ["stiffness.npy", "patch_rows.npy", "header_json.npy"])
@pytest.mark.parametrize("where", [0.001, 0.5])    # zlib.error / zipfile's "Bad CRC-32"
def test_a_byte_damaged_file_is_a_model_error_naming_the_file(tmp_path, member, where):
    file = hm.catalog.load("ev_two_stage").truncated(4).save(tmp_path / "small")
    hm.ReducedHousing.load(file)
    _flip_byte(file, member, where)
    with pytest.raises(ModelError, match="cannot read the housing file: it is damaged") as err:
        hm.ReducedHousing.load(file)
    assert err.value.path == str(file)
    if member == "header_json.npy":
        with pytest.raises(ModelError, match="damaged"):
            read_header(file)
    else:                                   # the header alone is still readable
        assert read_header(file)["name"] == hm.catalog.load("ev_two_stage").name


def test_mode_plot_and_vtu_export(tmp_path):
    housing = hm.catalog.load("ev_two_stage")
    fig = housing.plot_mode(0)
    assert "550" in fig.axes[0].get_title() or "mode 1" in fig.axes[0].get_title()
    path = housing.export_vtu(tmp_path / "modes.vtu", count=3)
    mesh = meshio.read(path)
    assert len(mesh.point_data) == 3 and mesh.cells[0].type == "triangle"
    first = next(iter(mesh.point_data.values()))
    assert np.linalg.norm(first, axis=1).max() == pytest.approx(1.0, rel=1e-3)
    with pytest.raises(ModelError, match="index: must be <= 19"):
        housing.plot_mode(20)
