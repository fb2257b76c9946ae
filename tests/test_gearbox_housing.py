"""A gearbox may reference an elastic housing; bearings name their bore."""

import dataclasses

import pytest

import drivetrain_mbs as dm
import housing_models as hm
from drivetrain_mbs import ModelError


def _with_bearing(box, name, **changes):
    bearings = [dataclasses.replace(b, **changes) if b.name == name else b
                for b in box.bearings.values()]
    return dataclasses.replace(box, bearings=bearings)


def test_examples_accept_their_catalog_housing():
    for name in hm.catalog.names():
        box = dataclasses.replace(dm.examples.BUILDERS[name](), housing_model=name)
        assert box.housing_model == name and box.housing == "rigid"
        assert all(b.bore_name == b.name for b in box.bearings.values())


def test_an_unknown_bore_is_an_error_naming_the_bearing():
    box = dataclasses.replace(dm.examples.ev_two_stage(), housing_model="ev_two_stage")
    with pytest.raises(ModelError, match=r"^bearings\.B3\.bore: housing 'ev_two_stage' has no "
                                         r"bore 'B9' \(bores: B1, B2, .*B8\)"):
        _with_bearing(box, "B3", bore="B9")


def test_a_bore_elsewhere_or_of_another_size_is_refused():
    box = dataclasses.replace(dm.examples.ev_two_stage(), housing_model="ev_two_stage")
    with pytest.raises(ModelError, match=r"bearings\.B1\.bore: the bearing centre is 153\.50 mm "
                                         r"from the centre of bore 'B2'"):
        _with_bearing(box, "B1", bore="B2")
    b3 = box.bearings["B3"]
    with pytest.raises(ModelError, match=r"bearings\.B4\.bore: the bearing centre is 71\.00 mm"):
        _with_bearing(box, "B4", bore="B3")
    assert b3.bore_name == "B3"


def test_housing_model_references_are_checked():
    box = dm.examples.ev_two_stage()
    with pytest.raises(ModelError, match=r"housing_model: 'nowhere\.npz' is neither a catalog "
                                         r"housing \(ev_two_stage, vehicle_3axis\)"):
        dataclasses.replace(box, housing_model="nowhere.npz")
    with pytest.raises(ModelError, match="housing_model: must be a catalog housing name or a "
                                         "file path"):
        dataclasses.replace(box, housing_model=3)
    with pytest.raises(ModelError, match=r"bearings\.B1\.bore: invalid name"):
        _with_bearing(box, "B1", bore="seat 1")
    # the vehicle housing has B9 but its bores sit elsewhere
    with pytest.raises(ModelError, match=r"bearings\.B\d\.bore: the bearing centre is"):
        dataclasses.replace(box, housing_model="vehicle_3axis")


def test_housing_file_reference_and_model_file_round_trip(tmp_path):
    file = hm.catalog.load("ev_two_stage").save(tmp_path / "my_housing")
    box = dataclasses.replace(dm.examples.ev_two_stage(), housing_model=str(file))
    box = _with_bearing(box, "B2", bore="B2")
    path = tmp_path / "model.toml"
    box.save(path)
    text = path.read_text()
    assert 'housing_model = "my_housing.npz"' in text and 'bore = "B2"' in text
    assert text.count('bore = "') == 1          # only the bearing that names its bore
    assert dm.Gearbox.load(path) == box
    plain = tmp_path / "plain.toml"
    dataclasses.replace(dm.examples.ev_two_stage(), housing_model=None).save(plain)
    assert "housing_model" not in plain.read_text()


def test_a_relative_housing_file_is_relative_to_the_model_file(tmp_path, monkeypatch):
    """A model file and its housing file move together; the working directory does not matter."""
    folder = tmp_path / "project"
    (folder / "housings").mkdir(parents=True)
    hm.catalog.load("ev_two_stage").save(folder / "housings" / "box")
    monkeypatch.chdir(folder)
    box = dataclasses.replace(dm.examples.ev_two_stage(), housing_model="housings/box.npz")
    (folder / "models").mkdir()
    box.save(folder / "models" / "ev.toml")
    assert 'housing_model = "../housings/box.npz"' in (folder / "models" / "ev.toml").read_text()
    moved = tmp_path / "moved"
    folder.rename(moved)
    monkeypatch.chdir(tmp_path)           # neither the old folder nor the model's
    loaded = dm.Gearbox.load(moved / "models" / "ev.toml")
    assert loaded.housing_model == str((moved / "housings" / "box.npz").resolve())
    assert hm.catalog.housing_header(loaded.housing_model)["name"]
