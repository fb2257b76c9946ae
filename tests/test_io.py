"""Model files: round trips, schema version, and errors that name the key path."""

import copy
import tomllib

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs import BearingDamping, ModelError
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import SCHEMA_VERSION, gearbox_to_dict, to_toml


@pytest.fixture(scope="module")
def ev_doc():
    return gearbox_to_dict(dm.examples.ev_two_stage())


def _error(doc) -> ModelError:
    with pytest.raises(ModelError) as info:
        gearbox_from_dict(doc)
    return info.value


@pytest.mark.parametrize("name", ["ev_two_stage", "vehicle_3axis"])
def test_round_trip_gives_an_equal_gearbox(tmp_path, name):
    box = dm.examples.BUILDERS[name]()
    path = tmp_path / "model.toml"
    box.save(path)
    again = dm.Gearbox.load(path)
    assert again == box
    again.save(tmp_path / "copy.toml")
    assert (tmp_path / "copy.toml").read_text() == path.read_text()


def test_round_trip_keeps_damping_excitation_and_defaults(tmp_path):
    import dataclasses
    box = dm.examples.vehicle_3axis()
    bearings = [dataclasses.replace(b, damping=BearingDamping.preset("D3"))
                for b in box.bearings.values()]
    box = dataclasses.replace(box, bearings=bearings)
    box.save(tmp_path / "m.toml")
    again = dm.Gearbox.load(tmp_path / "m.toml")
    assert again == box
    assert again.bearings["B1"].damping.rotational == (0.5, 0.5, 0.5)
    assert again.operating.excitation.orders == (6.0,)
    assert again.gears["A"].tip_diameter is None  # derived tips stay derived


def test_toml_writer_output_is_read_back_exactly():
    doc = {"a": 1, "b": 1e-5, "c": "x\"y\n", "d": [1.0, 2.5], "t": {"k+1": True, "u": {"v": -0.0}},
           "segments": [{"l": 0.1}, {"l": 0.2}]}
    assert tomllib.loads(to_toml(doc)) == doc


def test_unknown_key(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["gears"]["G1"]["modul"] = 2.5
    err = _error(doc)
    assert err.path == "gears.G1.modul" and "unknown key" in str(err)


def test_missing_field(ev_doc):
    doc = copy.deepcopy(ev_doc)
    del doc["gears"]["G2"]["teeth"]
    assert _error(doc).path == "gears.G2.teeth"
    doc = copy.deepcopy(ev_doc)
    del doc["bearings"]["B3"]["stiffness"]["radial"]
    assert _error(doc).path == "bearings.B3.stiffness.radial"


def test_wrong_type(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["gears"]["G1"]["teeth"] = 23.0
    assert _error(doc).path == "gears.G1.teeth"
    doc = copy.deepcopy(ev_doc)
    doc["shafts"]["input"]["segments"][2]["length"] = "27 mm"
    err = _error(doc)
    assert err.path == "shafts.input.segments[2].length" and "text" in str(err)


def test_module_in_millimetres_is_caught_with_a_hint(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["gears"]["G1"]["normal_module"] = 2.5
    err = _error(doc)
    assert err.path == "gears.G1.normal_module"
    assert "did you mean 2.5 mm = 0.0025 m" in str(err)


def test_angle_in_degrees_and_rating_in_kN_are_caught(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["gears"]["G3"]["pressure_angle"] = 20.0
    err = _error(doc)
    assert err.path == "gears.G3.pressure_angle"
    doc = copy.deepcopy(ev_doc)
    doc["bearings"]["B2"]["catalog"]["dynamic_load_rating"] = 65.0
    err = _error(doc)
    assert err.path == "bearings.B2.catalog.dynamic_load_rating" and "kN" in str(err)
    doc = copy.deepcopy(ev_doc)
    doc["bearings"]["B2"]["catalog"]["radial_clearance"] = 14.5
    assert "um" in str(_error(doc))


def test_schema_version_is_checked(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["schema_version"] = SCHEMA_VERSION + 1
    assert "newer" in str(_error(doc))
    del doc["schema_version"]
    assert _error(doc).path == "schema_version"


def test_references_are_checked(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["meshes"]["G1-G2"]["gear_b"] = "G9"
    assert _error(doc).path == "meshes.G1-G2.gear_b"
    doc = copy.deepcopy(ev_doc)
    doc["gears"]["G1"]["material"] = "unobtainium"
    assert _error(doc).path == "gears.G1.material"
    doc = copy.deepcopy(ev_doc)
    doc["bearings"]["B1"]["shaft"] = "motor"
    assert _error(doc).path == "bearings.B1.shaft"
    doc = copy.deepcopy(ev_doc)
    doc["meshes"]["G2-G1"] = doc["meshes"].pop("G1-G2")
    assert _error(doc).path == "meshes.G2-G1"
    doc = copy.deepcopy(ev_doc)
    doc["bearings"]["B1"]["stiffness"]["type"] = "magic"
    assert _error(doc).path == "bearings.B1.stiffness.type"


def test_file_level_errors(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("schema_version = 1\n[gears\n")
    with pytest.raises(ModelError, match="not valid TOML"):
        dm.Gearbox.load(bad)
    with pytest.raises(ModelError, match="cannot read"):
        dm.Gearbox.load(tmp_path / "missing.toml")
    binary = tmp_path / "bin.toml"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ModelError):
        dm.Gearbox.load(binary)


def test_materials_are_shared_by_name(ev_doc):
    doc = copy.deepcopy(ev_doc)
    doc["materials"]["steel"]["youngs_modulus"] = 210e9
    box = gearbox_from_dict(doc)
    assert box.gears["G1"].material.youngs_modulus == 210e9
    assert box.shafts["input"].material.youngs_modulus == 210e9
