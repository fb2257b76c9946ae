"""Studies: model paths, cases, the result store, serial runs, resume, failures, collection.

The physics is the analyses' own (tested in their files); here the reference
is the analysis called directly: a study's stored and collected arrays must
equal the result objects' values exactly, case by case.
"""

import json
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.studies import Arrays, ResultStore, Study, registered
from drivetrain_mbs.studies.paths import apply_overrides, digest, set_path, split_path
from drivetrain_mbs.studies.store import STORE_SCHEMA, decode_case, encode_case
from drivetrain_mbs.units import rpm

SPEEDS = list(np.linspace(500.0, 9000.0, 12) * rpm)


def one_thread():
    """Direct references run with one BLAS thread, as study cases do (threads=1): another
    thread count changes the summation order and so the last digits."""
    from threadpoolctl import threadpool_limits
    return threadpool_limits(limits=1)


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


# ------------------------------------------------------------------ model paths
def test_paths_set_nested_values_lists_and_wildcards(ev):
    doc = gearbox_to_dict(ev)
    out = apply_overrides(doc, {"bearings.*.stiffness.radial": 1.5e8,
                                "bearings.B3.stiffness.radial": 2.5e8,
                                "shafts.input.segments[1].outer_diameter": 0.05,
                                "gears.G1.face_width": 0.024, "housing": "rigid"})
    assert doc == gearbox_to_dict(ev), "the base dict must stay unchanged"
    radial = {n: b["stiffness"]["radial"] for n, b in out["bearings"].items()}
    assert radial.pop("B3") == 2.5e8 and set(radial.values()) == {1.5e8}
    assert out["shafts"]["input"]["segments"][1]["outer_diameter"] == 0.05
    box = dm.gearbox.gearbox_from_dict(out)
    assert box.gears["G1"].face_width == 0.024
    assert box.bearings["B3"].stiffness.radial == 2.5e8
    shifted = apply_overrides(doc, {"gears.G1.profile_shift": 0.1})  # breaks the center distance
    with pytest.raises(dm.ModelError, match="meshes.G1-G2.center_distance: center distance"):
        dm.gearbox.gearbox_from_dict(shifted)
    assert split_path('meshes.G1-G2.damping') == ["meshes", "G1-G2", "damping"]
    assert apply_overrides(doc, {"housing.coupling": "series"})["housing"] == "series"


@pytest.mark.parametrize("path, match", [
    ("bearings.B33.damping", r"bearings.B33.damping: no table 'B33' in bearings \(known: B1"),
    ("shafts.input.segments[9].length", r"segments\[9\].length: shafts.input.segments has \d+ "),
    ("gears..teeth", "not a model path"),
    ("operating.excitation.orders", "no table 'excitation' in operating"),
])
def test_paths_that_address_nothing_raise_model_errors(ev, path, match):
    with pytest.raises(dm.ModelError, match=match):
        set_path(gearbox_to_dict(ev), path, 1.0)


def test_digest_is_canonical_and_rejects_non_json():
    assert digest({"a": [1.0, {"b": "x"}], "c": 2}) == digest({"c": 2, "a": [1.0, {"b": "x"}]})
    assert digest({"a": 1.0}) != digest({"a": 1.0000000001})
    with pytest.raises(ValueError):
        digest({"a": math.nan})


# ------------------------------------------------------------------------ cases
def test_grid_and_explicit_cases_are_plain_json(ev):
    study = Study("forced_response", ev, grid={"analysis.torque": [160.0, 320.0],
                                              "analysis.damping": {"none": "none",
                                                                   "D3": {"bearing": "D3"}}},
                  cases=[{"label": "nominal"}, {"label": "stiff B3",
                                                "bearings.B3.stiffness.radial": 4e8}],
                  speeds=SPEEDS, damping=dm.DampingSpec())
    assert study.dims == ("case", "analysis.torque", "analysis.damping")
    assert len(study.cases) == 8
    first, last = study.cases[0], study.cases[-1]
    assert first.coords == {"case": "nominal", "analysis.torque": 160.0, "analysis.damping": "none"}
    assert last.overrides == {"bearings.B3.stiffness.radial": 4e8}
    assert last.arguments["damping"] == {"bearing": "D3"} and last.arguments["torque"] == 320.0
    for case in study.cases:  # every description survives JSON unchanged
        assert json.loads(json.dumps(case.description())) == case.description()
    assert len({c.key for c in study.cases}) == 8
    assert len({c.model_hash for c in study.cases}) == 2
    # the same case in another study has the same key (content-addressed store)
    again = Study("forced_response", ev, grid={"analysis.torque": [320.0]},
                  cases=[{"bearings.B3.stiffness.radial": 4e8, "analysis.damping": {"bearing": "D3"}}],
                  speeds=SPEEDS, damping=dm.DampingSpec())
    assert again.cases[0].key == last.key


def test_case_keys_change_with_the_library_version_and_the_housing_file(ev, tmp_path,
                                                                        monkeypatch):
    """Old results are not reused after an upgrade or a re-reduced housing of the same name."""
    import dataclasses
    import shutil

    from housing_models.catalog import path as catalog_path

    from drivetrain_mbs.studies import cases as case_module
    housing = tmp_path / "housing.npz"
    shutil.copyfile(catalog_path("ev_two_stage"), housing)
    box = dataclasses.replace(ev, housing_model=str(housing))

    def key():
        return Study("modal", box, store=tmp_path / "store").cases[0].key

    first = key()
    assert key() == first  # stable: a stopped study resumes on its stored cases
    monkeypatch.setattr(case_module, "__version__", "99.0")
    assert key() != first
    monkeypatch.undo()
    assert key() == first
    with open(housing, "ab") as handle:  # new bytes under the same name
        handle.write(b"\0")
    assert key() != first
    housing.unlink()
    assert key() != first  # a missing file: the case is keyed apart (and fails when run)


def test_case_definitions_that_cannot_work_fail_at_construction(ev):
    with pytest.raises(dm.ModelError, match="analysis.speed: forced_response takes no argument"):
        Study("forced_response", ev, grid={"analysis.speed": [1.0]})
    with pytest.raises(dm.ModelError, match="bearings.B9.damping: no table 'B9'"):
        Study("modal", ev, grid={"bearings.B9.damping": [None]})
    with pytest.raises(dm.ModelError, match="housing: set by the grid and by the case"):
        Study("modal", ev, grid={"housing": ["rigid"]}, cases=[{"housing": "rigid"}])
    with pytest.raises(dm.ModelError, match="is not a registered analysis"):
        Study("frequency_sweep", ev)
    with pytest.raises(dm.ModelError, match="grid.operating.input_torque: needs at least one"):
        Study("modal", ev, grid={"operating.input_torque": []})
    with pytest.raises(dm.ModelError, match="analysis.linearization: forced_response takes no"):
        Study(dm.forced_response, ev, linearization=None)


def test_registry_holds_the_existing_analyses():
    assert {"static", "modal", "campbell", "forced_response", "damping_study"} <= set(registered())


# ------------------------------------------------------------------------ store
def test_case_files_are_npz_without_pickle_with_a_schema(tmp_path):
    arrays = Arrays({"f": (("mode",), np.array([1.5, 2.5]), "Hz"),
                     "label": (("mode",), np.array(["a", "bb"]), "-"),
                     "z": (("mode", "axis"), np.array([[1 + 2j, 3j], [0j, 1.0]]), "N")},
                    {"mode": ("mode", np.array([1, 2]), "-"), "speed": ("", np.array(3.0), "rad/s")},
                    table=("f",))
    store = ResultStore(tmp_path)
    path = store.write_done("k1", encode_case({"case": {"key": "k1"}}, arrays))
    with np.load(path, allow_pickle=False) as npz:  # loads without pickle
        assert "__meta__" in npz.files
    meta, back = decode_case(path)
    assert meta["schema_version"] == STORE_SCHEMA and meta["case"] == {"key": "k1"}
    for name, (dims, values, unit) in arrays.data.items():
        assert back.data[name][0] == dims and back.data[name][2] == unit
        np.testing.assert_array_equal(back.data[name][1], values)
    assert back.table == ("f",) and float(back.coords["speed"][1]) == 3.0
    assert [p.name for p in (tmp_path / "cases").iterdir()] == ["k1.npz"]  # no temporary left
    with pytest.raises(dm.ModelError, match="values must be numbers, booleans or text"):
        Arrays({"x": (("n",), np.array([{}], dtype=object), "-")})


def test_store_rejects_files_of_a_newer_schema(tmp_path):
    store = ResultStore(tmp_path)
    store.write_failed("k", {"message": "x"})
    record = json.loads(store.failed_path("k").read_text())
    record["schema_version"] = STORE_SCHEMA + 1
    store.failed_path("k").write_text(json.dumps(record))
    with pytest.raises(dm.ModelError, match="newer drivetrain_mbs"):
        store.read_failure("k")


# ------------------------------------------------------------- running, results
def test_serial_study_equals_the_analysis_called_directly(ev, tmp_path):
    """Stored, collected forced-response arrays equal `dm.forced_response` exactly."""
    torques = [120.0, 320.0]
    study = Study(dm.forced_response, ev, grid={"analysis.torque": torques},
                  store=tmp_path, speeds=SPEEDS)
    report = study.run()
    assert (report.computed, report.reused, report.failed) == (2, 0, 0)
    ds = study.results()
    for torque in torques:
        with one_thread():
            direct = dm.forced_response(ev, torque=torque, speeds=SPEEDS)
        sel = ds.sel({"analysis.torque": torque})
        for mesh in direct.mesh_force:
            np.testing.assert_array_equal(sel["dynamic_factor"].sel(mesh=mesh).values,
                                          direct.dynamic_factor[mesh])
            np.testing.assert_array_equal(sel["mesh_force"].sel(mesh=mesh).values,
                                          direct.mesh_force[mesh])
        np.testing.assert_array_equal(sel["bearing_force_p2p"].sel(bearing="B5").values,
                                      direct.bearing_force_p2p["B5"])
    np.testing.assert_allclose(ds["speed_rpm"].values, np.asarray(SPEEDS) / rpm)
    assert ds["dynamic_factor"].attrs["units"] == "-" and ds["bearing_force"].attrs["units"] == "N"
    assert list(ds["status"].values) == ["done", "done"]
    again = study.run()
    assert (again.computed, again.reused) == (0, 2), "a rerun recomputes nothing"


def test_bad_input_is_a_recorded_failure_and_the_others_finish(ev, tmp_path):
    study = Study("static", ev, store=tmp_path,
                  grid={"bearings.B3.stiffness.radial": [2e8, -5.0, 3e8]})
    report = study.run()
    assert (report.computed, report.failed) == (2, 1)
    (record,) = study.failures()
    assert record["error_type"] == "ModelError"
    assert record["path"] == "bearings.B3.stiffness.radial"
    assert record["message"].startswith("bearings.B3.stiffness.radial: must be > 0")
    assert "Traceback" in record["traceback"] and record["case"]["coords"] == {
        "bearings.B3.stiffness.radial": -5.0}
    ds = study.results()
    radial = ds["bearing_radial"].sel(bearing="B3")
    assert np.isnan(radial.sel({"bearings.B3.stiffness.radial": -5.0}))
    with one_thread():
        direct = dm.static(dm.gearbox.gearbox_from_dict(
            apply_overrides(gearbox_to_dict(ev), {"bearings.B3.stiffness.radial": 3e8})))
    assert radial.sel({"bearings.B3.stiffness.radial": 3e8}) == direct.bearings["B3"].radial
    table = study.table()
    assert list(table["status"]) == ["done", "failed", "done"]
    assert table["error_type"].iloc[1] == "ModelError"
    skip = study.run()
    assert (skip.computed, skip.failed, skip.skipped_failed) == (0, 0, 1)
    retry = study.run(retry_failed=True)
    assert (retry.computed, retry.failed, retry.reused) == (0, 1, 2)


def test_one_run_at_a_time_per_store(ev, tmp_path):
    """A live holder refuses a second run; a killed run's lock is taken over; none is left."""
    import os
    import socket
    import subprocess
    import sys

    from drivetrain_mbs.studies import StoreLocked
    study = Study("modal", ev, grid={"bearings.B1.stiffness.radial": [2e8]},
                  store=tmp_path / "s")
    lock = tmp_path / "s" / "run.lock"
    here = socket.gethostname()
    lock.write_text(json.dumps({"pid": os.getpid(), "host": here, "started": "now"}))
    with pytest.raises(StoreLocked, match=f"process {os.getpid()} on ") as info:
        study.run()
    assert info.value.path == "store" and isinstance(info.value, dm.ModelError)
    lock.write_text(json.dumps({"pid": 1, "host": here + "-elsewhere", "started": "now"}))
    with pytest.raises(StoreLocked, match="elsewhere"):
        study.run()  # another host's process cannot be checked: refused
    assert not (tmp_path / "s" / "cases").exists() or not list((tmp_path / "s" / "cases").iterdir())
    gone = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    lock.write_text(json.dumps({"pid": int(gone.stdout), "host": here, "started": "then"}))
    report = study.run()  # the holder no longer exists: a killed run
    assert report.computed == 1 and not lock.exists()


def test_interrupted_serial_study_resumes_with_the_missing_cases(ev, tmp_path):
    """A case raising KeyboardInterrupt mid-run (Ctrl-C): finished cases stay, rerun does the rest."""
    import study_helpers  # noqa: F401  (registers interrupting_static)
    marker = tmp_path / "stop"
    marker.touch()
    torques = [100.0, 150.0, 200.0, 250.0]
    cases = [{"operating.input_torque": t} for t in torques]
    cases[2].update({"analysis.marker": str(marker), "analysis.how": "interrupt"})
    study = Study("interrupting_static", ev, cases=cases, store=tmp_path / "store")
    with pytest.raises(KeyboardInterrupt):
        study.run()
    assert study.status() == {"done": 2, "failed": 0, "missing": 2}
    stored = {p.name for p in study.store.cases.iterdir()}
    assert stored == {f"{c.key}.npz" for c in study.cases[:2]}
    for case in study.cases[:2]:
        meta, _ = study.store.read(case.key)
        assert meta["case"]["key"] == case.key and meta["library_version"] == dm.__version__
    (study.store.cases / ".tmp-half-written.npz.x").write_bytes(b"\0" * 10)
    report = study.run()
    assert (report.computed, report.reused, report.failed) == (2, 2, 0)
    assert not list(study.store.cases.glob(".tmp-*")), "leftover temporary files are removed"
    ds = study.results()
    for case, torque in zip(study.cases, torques):
        with one_thread():
            direct = dm.static(ev, dm.OperatingPoint(ev.operating.input_speed, torque))
        got = ds["mesh_force"].sel(case=case.label, mesh="G1-G2")
        assert got == direct.meshes["G1-G2"].force


def test_reopened_study_reads_the_same_results(ev, tmp_path):
    study = Study("modal", ev, grid={"operating.input_torque": [320.0]}, store=tmp_path,
                  name="reopen", max_frequency=2000.0)
    study.run()
    again = Study.open(tmp_path)
    assert again.name == "reopen" and [c.key for c in again.cases] == [c.key for c in study.cases]
    assert again.results().identical(study.results())
