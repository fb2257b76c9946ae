"""The result protocol (drivetrain_mbs.results): every public result has plot, table, to_arrays.

The result classes are found, not listed: every class that a public function or
method of the package names first under "Returns" in its docstring is either a
result (it must satisfy `Result`) or one of `NOT_RESULTS` (models, options,
solver internals, items of a result), so a new result without the protocol,
or a new returned class nobody classified, fails here. Each result is then
built (cheaply) and its ``to_arrays()``, ``table()`` and ``plot()`` are run; the
figures' axis labels are checked (tests/figure_labels.py), and the results
that are plain data go through ``save``/``load`` unchanged.
"""

import dataclasses
import importlib
import inspect
import math
import pkgutil
import re

import matplotlib
import numpy as np
import pytest
from threadpoolctl import threadpool_limits

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from figure_labels import figure_problems  # noqa: E402

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.analyses.signals import Waterfall  # noqa: E402
from drivetrain_mbs.correlation import compare_modes, correlate, estimate_frf  # noqa: E402
from drivetrain_mbs.errors import ModelError  # noqa: E402
from drivetrain_mbs.results import Arrays, Result, SavedResult  # noqa: E402
from drivetrain_mbs.studies import Study  # noqa: E402
from drivetrain_mbs.units import mm, rpm  # noqa: E402

NOT_RESULTS = {
    # models, their parts and options: inputs of an analysis, not its outcome
    "Gearbox", "BuildOptions", "DampingSpec", "OperatingPoint", "PairModifications",
    "RollingBearing", "CompactStiffness", "Mount", "ShaftSegment", "BallGeometry",
    "RollerGeometry", "PointContact", "Source", "MeshLaw", "MeshGrid", "Topology",
    "OperatingState", "BearingDamping", "Material", "Region", "ToothProfile", "ToothCompliance",
    "ShaftModel", "ModelFrame", "FrictionEntry", "Misalignment",
    # a parsed signal name (drivetrain_mbs.signal_names), a value type of the API
    "SignalName",
    # data-exchange containers (drivetrain_mbs.exchange): the content of a file read or
    # about to be written, converted to and from the results above
    "FrequencyFunctions", "HarmonicAmplitudes", "ModeSet",
    # exceptions built by error helpers
    "ModelError",
    # the built model and its registry (exudyn_model), solver internals and intermediates
    "BuiltModel", "Station", "HousingEntry", "MountedHousingEntry", "StaticSolution",
    "TransientSolution", "SteadyState", "AlignmentSolution", "Linearization", "ContactSolution", "PeriodSolution",
    "ToothPairStiffness", "StepChoice", "Refinement", "LoadedContact",
    # the reduced basis of a speed sweep and its intermediate solution (analyses.modal_basis)
    "SpeedBasis", "BearingChanges", "ReducedSweep",
    # items inside a result (a peak, a crossing), shown by the result's own table
    "Peak", "ResolvedPeak", "Crossing",
    # the study machinery: a study (its `results()` is an xarray Dataset), its cases, report
    "Study", "Case", "Axis", "AnalysisEntry", "RunReport", "Arrays",
}
"""Classes returned by public functions that are not results, with the reason per group."""

EXPECTED = {
    "ForcedResponse", "ModalResult", "CampbellResult", "DampingStudy", "StaticResult",
    "TimeResponse", "Comparison", "ErpSpectrum", "ErpHistory", "ErpField", "HousingResponse",
    "LoadDistribution", "StiffnessCurve", "ISO6336Result", "MeshDampingCurve", "MeshStiffness",
    "TransmissionError", "CompactError", "StepConvergence", "Spectrum", "Waterfall",
    "Correlation", "FRFEstimate", "ModeComparison", "FaceLoadDistribution", "FlankFriction",
    "ErrorExcitation", "MeshAlignment", "HousingEffect",
}
"""Results the issue names (and those found today): the search must find at least these."""

SAVED = {"FlankFriction", "LoadDistribution", "FaceLoadDistribution", "StiffnessCurve", "ISO6336Result", "MeshDampingCurve",
         "MeshStiffness", "TransmissionError", "CompactError", "StepConvergence", "Spectrum",
         "Waterfall", "TimeResponse"}
"""Results that are plain data and round-trip through a file (`SavedResult`)."""


def _returned_classes() -> dict[str, type]:
    """Classes of the package named first under "Returns" by a public function or method."""
    modules, classes = [], {}
    for info in pkgutil.walk_packages(dm.__path__, "drivetrain_mbs."):
        if info.name.endswith("__main__"):
            continue  # the examples' __main__ writes the model files
        module = importlib.import_module(info.name)
        modules.append(module)
        classes.update({n: o for n, o in vars(module).items()
                        if inspect.isclass(o) and o.__module__ == module.__name__})
    found = {}
    for module in modules:
        if any(part.startswith("_") for part in module.__name__.split(".")):
            continue
        for function in _public_callables(module):
            for name in _returned_names(function.__doc__):
                if name in classes:
                    found[name] = classes[name]
    return found


def _public_callables(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj):
            yield obj
        elif inspect.isclass(obj):
            for attr, member in vars(obj).items():
                member = getattr(member, "__func__", member)
                if not attr.startswith("_") and inspect.isfunction(member):
                    yield member


def _returned_names(doc: str | None) -> list[str]:
    match = re.search(r"\n\s*Returns\n\s*-+\n\s*(.+)", doc or "")
    if not match:
        return []
    line = match.group(1).split(":", 1)[-1]  # "name : Type" or "Type"
    return re.findall(r"\b[A-Z]\w+", line)


def test_every_public_result_class_follows_the_protocol():
    found = _returned_classes()
    unclassified = sorted(set(found) - EXPECTED - NOT_RESULTS)
    assert not unclassified, (f"returned by public functions but neither a result (EXPECTED) "
                              f"nor in NOT_RESULTS: {unclassified}")
    assert EXPECTED <= set(found), f"not found as returned classes: {EXPECTED - set(found)}"
    missing = {name: [m for m in ("plot", "table", "to_arrays")
                      if not callable(getattr(found[name], m, None))]
               for name in EXPECTED}
    assert not {k: v for k, v in missing.items() if v}, missing
    assert all(issubclass(found[name], Result) for name in EXPECTED)
    assert all(issubclass(found[name], SavedResult) for name in SAVED)


# ------------------------------------------------------------------ building each result
@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


@pytest.fixture(autouse=True)
def one_blas_thread():
    with threadpool_limits(limits=1):
        yield


def _run(seconds: float = 0.02, n: int = 2000) -> dm.TimeResponse:
    """A synthetic run: a 450 Hz mesh force and a 900 Hz acceleration at 3,000 rpm."""
    t = np.linspace(0.0, seconds, n)
    signals = {"G1-G2.force": 1e4 + 300.0 * np.sin(2 * math.pi * 450.0 * t),
               "G1.bending_acceleration": 5.0 * np.sin(2 * math.pi * 900.0 * t)}
    speed = np.full(n, 3000 * rpm)
    return dm.TimeResponse(t, signals, {"G1-G2.force": "N", "G1.bending_acceleration": "m/s^2"},
                           speed, speed * t, {"mesh_frequencies": {"G1-G2": 450.0}})


def _component_results(ev):
    pair = ev.meshes["G1-G2"]
    law = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, ball_count=10,
                                   ball_diameter=12.7 * mm, designation="6210")
    return {
        "ISO6336Result": dm.iso6336_stiffness(pair),
        "MeshStiffness": dm.mesh_stiffness(pair, points=36),
        "MeshDampingCurve": dm.mesh_damping(pair, "proportional", damping_ratio=0.07,
                                            points=36),
        "TransmissionError": dm.transmission_error(pair, 200.0, points=24),
        "FlankFriction": dm.flank_friction(pair, 200.0, friction=0.05, points=24),
        "StiffnessCurve": law.stiffness_curve([1e3, 4e3], [0.0, 6000 * rpm]),
        "LoadDistribution": law.load_distribution([4e3, 0.0, 0.0, 0.0, 0.0]),
        "CompactError": law.compact_error(),
        "FaceLoadDistribution": dm.load_distribution(pair, 200.0, points=24,
                                                     misalignment=dm.Misalignment(8e-6)),
        "ErrorExcitation": dm.error_excitation(dataclasses.replace(pair, gear_a=dataclasses.replace(
            pair.gear_a, errors=dm.GearErrors(eccentricity=10e-6, single_pitch=3e-6))), 200.0,
            points=24),
    }


def _time_results():
    run = _run()
    other = dm.TimeResponse(run.time, {k: 1.1 * v for k, v in run.signals.items()}, run.units,
                            run.input_speed, run.input_angle, run.info)
    conv = dm.StepConvergence(1e-5, 0.01, ("G1.bending_acceleration",),
                                                 (5.0,), (5.01,))
    return {"TimeResponse": run, "Comparison": dm.compare(run, other, labels=("a", "b")),
            "StepConvergence": conv, "Spectrum": run.spectrum("G1-G2.force"),
            "Waterfall": Waterfall(np.array([300.0, 310.0]), np.array([0.0, 450.0, 900.0]),
                                   np.ones((2, 3)))}


def _analysis_results(ev):
    speeds = np.linspace(2000, 6000, 5) * rpm
    flexible = dm.forced_response(ev, speeds=speeds, options=dm.BuildOptions(housing="flexible"),
                                  resolve=False)
    spectrum = dm.erp_spectrum(flexible, resolve=False)
    housing = spectrum.housing
    patches = np.arange(len(housing.patches.areas))
    history = dm.ErpHistory(
        np.linspace(0.0, 0.01, 4), np.full((4, len(patches)), 1e-3), housing, patches, 415.0,
        "synthetic")
    return {"StaticResult": dm.static(ev), "ModalResult": dm.modal(ev, max_frequency=3000.0),
            "CampbellResult": dm.campbell(ev, speeds=speeds, n_modes=6),
            "ForcedResponse": dm.forced_response(ev, speeds=speeds),
            "DampingStudy": dm.damping_study(ev, torques=[160.0], speeds=speeds),
            "ErpSpectrum": spectrum, "ErpField": spectrum.field_at(4000 * rpm),
            "ErpHistory": history, "HousingResponse": dm.housing_response(flexible),
            "MeshAlignment": dm.mesh_alignment(ev),
            "HousingEffect": dm.housing_effect(ev, speeds=speeds[:2], harmonics=1,
                                               mesh_scales=[0.5, 1.0], engine_scales=[1.0],
                                               window=0.01)}


def _correlation_results(modal):
    """Correlation results of synthetic data: a run against a scaled copy, white-noise FRF."""
    run = _run()
    other = dm.TimeResponse(run.time, {k: 1.1 * v for k, v in run.signals.items()}, run.units,
                            run.input_speed, run.input_angle, run.info)
    rng = np.random.default_rng(7)
    t = np.arange(8192) / 8192.0
    force = rng.standard_normal(t.size)
    noisy = dm.TimeResponse(t, {"B1.force.x": force, "B1.force.y": 2.0 * force
                                + 0.1 * rng.standard_normal(t.size)},
                            {"B1.force.x": "N", "B1.force.y": "N"}, np.zeros(t.size),
                            np.zeros(t.size), {})
    return {"Correlation": correlate(run, other, pairs={n: n for n in run.signals}),
            "FRFEstimate": estimate_frf(noisy, "B1.force.x", ["B1.force.y"],
                                        segment_length=512),
            "ModeComparison": compare_modes(modal, modal)}


@pytest.fixture(scope="module")
def results(ev):
    with threadpool_limits(limits=1):
        found = {**_component_results(ev), **_time_results(), **_analysis_results(ev)}
        return {**found, **_correlation_results(found["ModalResult"])}


def test_the_built_results_are_the_expected_classes(results):
    assert set(results) == EXPECTED
    assert {type(r).__name__ for r in results.values()} == EXPECTED


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_to_arrays_table_and_plot(results, name):
    result = results[name]
    arrays = result.to_arrays()
    assert isinstance(arrays, Arrays) and arrays.data
    ds = arrays.to_dataset()  # labelled: every dimension has a size, units on every variable
    assert all("units" in ds[v].attrs for v in ds.data_vars)
    text = result.table()
    assert isinstance(text, str) and len(text.splitlines()) >= 3
    plt.close("all")
    drawn = result.plot()
    fig = drawn if isinstance(drawn, matplotlib.figure.Figure) else drawn.figure
    fig.canvas.draw()
    assert not figure_problems(fig, name), figure_problems(fig, name)
    plt.close("all")


def test_tables_show_the_arrays_values(results):
    """The generic table is the arrays' table variables, value by value."""
    curve = results["StiffnessCurve"]
    text = curve.table()
    for value in curve.stiffness.ravel():
        assert f"{value:.6g}" in text
    assert "speed_rpm" not in text and "load 1000" in text
    first = results["StaticResult"].table().splitlines()[2].split()
    load = results["StaticResult"].bearings[first[2].rstrip(",")]
    assert float(first[-2]) == pytest.approx(load.force[0], rel=1e-5)
    with pytest.raises(ModelError, match="no variable 'stifness'"):
        curve.table(["stifness"])


@pytest.mark.parametrize("name", sorted(SAVED - {"TimeResponse"}))
def test_plain_results_round_trip_through_a_file(results, name, tmp_path):
    result = results[name]
    path = result.save(tmp_path / name)
    again = type(result).load(path)
    before, after = result.to_arrays(), again.to_arrays()
    assert before.data.keys() == after.data.keys()
    for key, (dims, values, unit) in before.data.items():
        assert after.data[key][0] == dims and after.data[key][2] == unit
        np.testing.assert_array_equal(after.data[key][1], values)
    assert not list(tmp_path.glob(".tmp-*"))  # written atomically, nothing left over


def test_a_time_response_round_trips_through_its_two_files(results, tmp_path):
    run = results["TimeResponse"]
    run.save(tmp_path / "run")
    again = dm.TimeResponse.load(tmp_path / "run")
    for key, (_, values, _) in run.to_arrays().data.items():
        np.testing.assert_array_equal(again.to_arrays().data[key][1], values, err_msg=key)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.json", "run.npz"]


def test_a_result_file_of_another_class_or_schema_is_refused(results, tmp_path):
    path = results["StiffnessCurve"].save(tmp_path / "curve")
    with pytest.raises(ModelError, match="not LoadDistribution"):
        type(results["LoadDistribution"]).load(path)
    path.write_bytes(path.read_bytes()[:100])
    with pytest.raises(ModelError, match="cannot read"):
        type(results["StiffnessCurve"]).load(path)


# ------------------------------------------------------------------ studies store to_arrays()
@pytest.mark.parametrize("analysis, arguments, direct", [
    ("static", {}, lambda box: dm.static(box)),
    ("modal", {"max_frequency": 3000.0}, lambda box: dm.modal(box, max_frequency=3000.0)),
    ("forced_response", {"speeds": [2000 * rpm, 4500 * rpm], "damping": "none"},
     lambda box: dm.forced_response(box, speeds=[2000 * rpm, 4500 * rpm],
                                    damping=dm.DampingSpec.none())),
])
def test_a_study_stores_what_the_result_to_arrays_returns(ev, tmp_path, analysis, arguments,
                                                          direct):
    study = Study(analysis, ev, store=tmp_path / "store", **arguments)
    study.run()
    _, stored = study.store.read(study.cases[0].key)
    expected = direct(ev).to_arrays()
    assert stored.data.keys() == expected.data.keys() and stored.table == expected.table
    for key, (dims, values, unit) in expected.data.items():
        assert stored.data[key][0] == dims and stored.data[key][2] == unit, key
        np.testing.assert_array_equal(stored.data[key][1], values, err_msg=key)
    for key, (dim, values, unit) in expected.coords.items():
        assert stored.coords[key][0] == dim and stored.coords[key][2] == unit, key
        np.testing.assert_array_equal(stored.coords[key][1], values, err_msg=key)
