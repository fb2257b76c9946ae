"""Study files: the bundled studies build valid cases; units, ranges and errors of the format."""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.studies import bundled_studies, load_study
from drivetrain_mbs.studies.paths import apply_overrides
from drivetrain_mbs.units import rpm


def test_bundled_ev_damping_study_is_the_articles_study():
    assert set(bundled_studies()) >= {"ev_damping", "vehicle_3axis_response"}
    study = load_study("ev_damping")
    assert study.entry.name == "damping_study" and study.dims == ("analysis.torques",)
    assert [c.coords["analysis.torques"] for c in study.cases] == list(np.arange(40.0, 321.0, 40.0))
    speeds = np.array(study.arguments["speeds"])
    assert len(speeds) == 200
    np.testing.assert_allclose(speeds[[0, -1]], [100 * rpm, 10_000 * rpm], rtol=1e-15)
    assert study.arguments["cases"] == "article" and study.arguments["harmonics"] == 2


def test_bundled_vehicle_study_cases_build_valid_models():
    study = load_study("vehicle_3axis_response")
    assert study.dims == ("case", "analysis.torque") and len(study.cases) == 15
    radial, housing = {}, {}
    for case in study.cases:
        box = gearbox_from_dict(apply_overrides(study.base_model, case.overrides))
        radial[case.coords["case"]] = {n: b.stiffness.radial for n, b in box.bearings.items()}
        housing[case.coords["case"]] = box.housing
    assert housing["bundled housing, flexible"] == "flexible"
    assert housing["bundled housing, per bore in series"] == "series"
    k_h = 1e9  # the series stiffness k_b k_h / (k_b + k_h) of the file's comment, to 4 digits
    for name, k_b in (("B1", 4e8), ("B2", 6e8)):
        assert radial["bore 1e9 N/m in series"][name] == pytest.approx(
            k_b * k_h / (k_b + k_h), rel=2e-4)
    assert radial["rigid housing"]["B8"] == 6e8 and radial["bore 4e8 N/m in series"]["B8"] == 2.4e8


def test_units_ranges_and_overrides(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text("""
schema_version = 1
model = "ev_two_stage"
[analysis]
name = "forced_response"
speeds = { values = [1000.0, 2000.0], unit = "rpm" }
[grid]
"gears.G1.face_width" = { values = [24.0, 25.0], unit = "mm" }
"analysis.torque" = { linspace = [100.0, 300.0, 3] }
""")
    study = load_study(path, grid={"analysis.torque": [320.0]}, harmonics=1)
    assert study.name == "s" and len(study.cases) == 2
    assert study.cases[0].overrides == {"gears.G1.face_width": 0.024}
    assert study.arguments == {"speeds": [1000 * rpm, 2000 * rpm], "harmonics": 1}
    assert study.cases[1].arguments["torque"] == 320.0


@pytest.mark.parametrize("text, match", [
    ('schema_version = 1\n[analysis]\nname = "modal"\nfoo = { value = 1, unit = "furlong" }',
     r"s.toml: analysis.foo.unit: unknown unit 'furlong'"),
    ('schema_version = 1\nmodels = "x"\n[analysis]\nname = "modal"', r"s.toml: models: unknown key"),
    ('schema_version = 9\n[analysis]\nname = "modal"', r"s.toml: schema_version: must be"),
    ('schema_version = 1\n[grid]\nhousing = ["rigid"]', r"s.toml: analysis: needs a table"),
    ('schema_version = 1\n[analysis]\nname = "modal"\n[grid]\nhousing = "rigid"',
     r"s.toml: grid.housing: must be a list of values"),
])
def test_study_file_errors_name_the_file_and_key(tmp_path, text, match):
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(dm.ModelError, match=match):
        load_study(path)


def test_model_file_next_to_the_study_file(tmp_path):
    box = dm.examples.vehicle_3axis()
    (tmp_path / "models").mkdir()
    box.save(tmp_path / "models" / "truck.toml")
    (tmp_path / "s.toml").write_text('schema_version = 1\nmodel = "models/truck.toml"\n'
                                     '[analysis]\nname = "static"\n'
                                     '[grid]\nhousing = ["rigid", "floating"]\n')
    study = load_study(tmp_path / "s.toml")
    assert gearbox_from_dict(study.base_model) == box
    study.run()  # no such housing coupling: a recorded failure naming the path
    (failure,) = study.failures()
    assert failure["path"] == "housing" and "floating" in failure["case"]["label"]
