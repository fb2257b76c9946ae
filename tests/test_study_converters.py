"""Converters of analysis results to labelled arrays, checked against the result objects.

Reference: each analysis called directly (one BLAS thread, as in a study
case); the arrays must hold exactly its values under the right labels.
"""

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

import drivetrain_mbs as dm
from drivetrain_mbs.studies import Study, analysis_entry, load_study
from drivetrain_mbs.studies.converters import (campbell_arrays, modal_arrays, static_arrays)
from drivetrain_mbs.studies.reports import damping_study_of
from drivetrain_mbs.units import rpm


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


@pytest.fixture(autouse=True)
def one_blas_thread():
    """Direct references with one BLAS thread, as study cases run."""
    with threadpool_limits(limits=1):
        yield


def test_static_arrays(ev):
    result = dm.static(ev)
    ds = static_arrays(result).to_dataset()
    for name, load in result.bearings.items():
        np.testing.assert_array_equal(ds["bearing_force"].sel(bearing=name).values, load.force)
        assert ds["bearing_tilting"].sel(bearing=name) == load.tilting
    for name, load in result.meshes.items():
        assert ds["mesh_misalignment"].sel(mesh=name) == load.misalignment
    line = result.deflections["intermediate"]
    np.testing.assert_array_equal(ds["deflection_intermediate"].values, line[:, 1:])
    np.testing.assert_array_equal(ds["intermediate_position"].values, line[:, 0])
    assert ds["gear_tilt"].sel(gear="G3", axis="y") == result.gears["G3"].tilt[1]


def test_modal_arrays(ev):
    result = dm.modal(ev, max_frequency=4000.0)
    ds = modal_arrays(result).to_dataset()
    np.testing.assert_array_equal(ds["frequency"].values, result.frequencies)
    assert list(ds["label"].values) == result.labels
    assert list(ds["mode"].values) == list(range(1, len(result.frequencies) + 1))
    np.testing.assert_array_equal(ds["critical_speed"].sel(mesh="G3-G4").values,
                                  result.critical_speeds("G3-G4", 1))
    j = int(np.argmax([e["G1-G2"] for e in result.mesh_energy]))
    assert ds["mesh_energy"].sel(mesh="G1-G2").isel(mode=j) == result.mesh_energy[j]["G1-G2"]


def test_campbell_arrays(ev):
    speeds = np.linspace(1000, 8000, 4) * rpm
    result = dm.campbell(ev, speeds=speeds, n_modes=6)
    ds = campbell_arrays(result).to_dataset()
    np.testing.assert_array_equal(ds["frequency"].values, result.frequencies)
    assert list(ds["order"].values) == list(result.orders)
    assert len(ds["crossing"]) == len(result.crossings)
    assert ds["mac_min"] == result.mac_min


def test_sweep_argument_given_per_case_loses_its_dimension(ev):
    """A grid over analysis.speeds (one speed per case) equals one sweep over the same speeds."""
    speeds = [2000 * rpm, 4500 * rpm]
    study = Study("forced_response", ev, grid={"analysis.speeds": speeds}, damping="none")
    study.run()
    ds = study.results()
    assert "speed" not in ds["dynamic_factor"].dims
    direct = dm.forced_response(ev, speeds=speeds, damping=dm.DampingSpec.none())
    for i, speed in enumerate(speeds):
        np.testing.assert_allclose(ds["dynamic_factor"].sel({"analysis.speeds": speed, "mesh": "G1-G2"}),
                                   direct.dynamic_factor["G1-G2"][i], rtol=1e-12)


def test_damping_study_spread_over_cases_equals_the_single_analysis(ev):
    """The bundled EV study on short settings, put back together, is `dm.damping_study`."""
    speeds = list(np.linspace(1000, 9000, 9) * rpm)
    study = load_study("ev_damping", speeds=speeds)
    study = Study("damping_study", ev, grid={"analysis.torques": [80.0, 320.0]},
                  arguments=dict(study.arguments))
    assert study.arguments["cases"] == "article" and len(study.arguments["speeds"]) == 9
    study.run()
    rebuilt = damping_study_of(study.results())
    direct = dm.damping_study(ev, torques=[80.0, 320.0], speeds=speeds)
    assert rebuilt.cases == direct.cases and rebuilt.meshes == direct.meshes
    np.testing.assert_array_equal(rebuilt.torques, direct.torques)
    np.testing.assert_array_equal(rebuilt.dynamic_factor, direct.dynamic_factor)
    assert rebuilt.to_markdown(320.0) == direct.to_markdown(320.0)


def test_analysis_arguments_decode_to_the_objects(ev):
    entry = analysis_entry("forced_response")
    kwargs, squeeze = entry.decode({"damping": {"shaft": [1e-5, 0.0, 0.0], "mesh": "model",
                                                "bearing": {"translational": [1.0, 1.0, 2.0]}},
                                    "options": {"max_element_length": 0.02},
                                    "stations": [["input", 0.1]], "speeds": 300.0})
    assert kwargs["damping"] == dm.DampingSpec(shaft=(1e-5, 0.0, 0.0), mesh=None,
                                               bearing=dm.BearingDamping((1.0, 1.0, 2.0)))
    assert kwargs["options"] == dm.BuildOptions(max_element_length=0.02)
    assert kwargs["stations"] == (("input", 0.1),) and kwargs["speeds"] == [300.0]
    assert squeeze == ("speed",)
    with pytest.raises(dm.ModelError, match="analysis.damping.shaft.1.: must be >= 0"):
        entry.decode({"damping": {"shaft": [1e-5, -1.0, 0.0]}})
    with pytest.raises(dm.ModelError, match="analysis.damping.bearing.translational"):
        entry.decode({"damping": {"bearing": {"translational": [1.0, -1.0, 0.0]}}})
    with pytest.raises(dm.ModelError, match="analysis.options.mesh_laws: cannot be given"):
        entry.decode({"options": {"mesh_laws": {}}})
    with pytest.raises(dm.ModelError, match=r"analysis.cases.mine.mesh: must be >= 0"):
        analysis_entry("damping_study").decode({"cases": {"mine": {"mesh": -3.0}}})


def test_forced_response_with_the_flexible_housing_carries_its_erp():
    """ERP against speed in a study: with options.housing = "flexible" the case arrays hold
    `erp_spectrum` of the same forced response (per source, summed, dB), exactly."""
    import dataclasses
    box = dataclasses.replace(dm.examples.ev_two_stage(), housing_model="ev_two_stage")
    speeds = [3000 * rpm, 5600 * rpm]
    options = {"housing": "flexible", "housing_modes": 12}
    study = Study("forced_response", box, arguments={"speeds": speeds, "options": options})
    study.run()
    ds = study.results()
    direct = dm.forced_response(box, speeds=speeds,
                                options=dm.BuildOptions(housing="flexible", housing_modes=12))
    spectrum = dm.erp_spectrum(direct)
    np.testing.assert_allclose(ds["erp"].values, spectrum.total, rtol=1e-10)
    np.testing.assert_allclose(ds["erp_summed"].values, spectrum.summed, rtol=1e-10)
    np.testing.assert_allclose(ds["erp_db"].values, spectrum.db(), rtol=1e-10)
    assert ds["erp"].attrs.get("units", "W") == "W" and np.all(ds["erp_summed"].values > 0)
    plain = Study("forced_response", dm.examples.ev_two_stage(), arguments={"speeds": speeds[:1]})
    plain.run()
    assert "erp" not in plain.results()
