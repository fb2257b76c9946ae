"""Mesh models in model files: round trips of every model, and errors with key paths."""

import copy
import dataclasses

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict


@pytest.fixture(scope="module")
def box():
    return dm.examples.ev_two_stage()


def _with_mesh(box, name, **changes):
    meshes = [dataclasses.replace(m, **changes) if n == name else m
              for n, m in box.meshes.items()]
    return dataclasses.replace(box, meshes=meshes)


@pytest.mark.parametrize("model", [
    None, dm.ISO6336Stiffness(application_factor=1.25, web_ratio=0.3),
    dm.PotentialEnergyStiffness(slices=12, plane_strain=True, coupling_length=4e-3),
    dm.TableStiffness(angle=(0.0, 0.1, 0.2), stiffness=(4e8, 5e8, 4.5e8)),
])
def test_stiffness_models_round_trip(tmp_path, box, model):
    changed = _with_mesh(box, "G1-G2", stiffness=model,
                         damping=dm.MeshDamping("time_varying", damping_ratio=0.05,
                                                inertia_a=2e-4))
    changed.save(tmp_path / "m.toml")
    again = dm.Gearbox.load(tmp_path / "m.toml")
    assert again == changed
    assert again.meshes["G1-G2"].stiffness == model
    assert again.meshes["G3-G4"].modifications == box.meshes["G3-G4"].modifications


def test_ev_file_carries_table_2(box):
    doc = gearbox_to_dict(box)
    mesh = doc["meshes"]["G1-G2"]
    assert mesh["stiffness"] == {"type": "potential_energy", "slices": 20,
                                 "plane_strain": False, "coupling_length": 0.0}
    assert mesh["modifications"]["gear_a"]["tip_relief_start"] == 0.0692
    assert mesh["modifications"]["gear_b"]["flank_crowning"] == 8e-06


def test_mesh_model_errors_name_the_key_path(box):
    doc = gearbox_to_dict(box)

    def error(mutate):
        d = copy.deepcopy(doc)
        mutate(d["meshes"]["G1-G2"])
        with pytest.raises(dm.ModelError) as info:
            gearbox_from_dict(d)
        return info.value

    assert error(lambda m: m["stiffness"].update(type="fem")).path == "meshes.G1-G2.stiffness.type"
    assert error(lambda m: m["stiffness"].update(slices=2.5)).path == \
        "meshes.G1-G2.stiffness.slices"
    assert error(lambda m: m["stiffness"].update(plane_strain="yes")).path == \
        "meshes.G1-G2.stiffness.plane_strain"
    err = error(lambda m: m["modifications"]["gear_a"].update(tip_relief=10.0))
    assert err.path == "meshes.G1-G2.modifications.gear_a.tip_relief" and "um" in str(err)
    assert error(lambda m: m["modifications"]["gear_b"].update(
        tip_relief_start=0.5)).path == "meshes.G1-G2.modifications.gear_b.tip_relief_start"
    assert error(lambda m: m["modifications"].update(gear_c={})).path == \
        "meshes.G1-G2.modifications.gear_c"
    assert error(lambda m: m.update(damping={"model": "constant", "coefficient": -1.0})).path \
        == "meshes.G1-G2.damping.coefficient"
    period = 2 * 3.141592653589793 / 23
    assert error(lambda m: m.update(stiffness={"type": "table", "angle": [0.0, period],
                                               "stiffness": [1e8, 2e8]})).path == \
        "meshes.G1-G2.stiffness.angle"


def test_backlash_round_trips_and_is_checked(tmp_path, box):
    changed = _with_mesh(box, "G1-G2", backlash=60e-6)
    changed.save(tmp_path / "m.toml")
    assert "backlash = 6e-05" in (tmp_path / "m.toml").read_text()
    again = dm.Gearbox.load(tmp_path / "m.toml")
    assert again == changed and again.meshes["G1-G2"].backlash == 60e-6
    assert again.meshes["G3-G4"].backlash is None
    doc = gearbox_to_dict(box)
    for bad, why in ((-1e-5, "must be > 0"), (0.06, "mm")):
        doc["meshes"]["G1-G2"]["backlash"] = bad
        with pytest.raises(dm.ModelError, match="meshes.G1-G2.backlash") as info:
            gearbox_from_dict(doc)
        assert info.value.path == "meshes.G1-G2.backlash", why
