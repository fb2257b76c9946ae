"""Analysis arguments and solver guards (docs/reliability.md, "Analysis arguments and solver guards").

One test per reproduced defect (issue 16, items 5, 6, 7 and 9), then property-based
fuzzing: every bad argument of an analysis ends in a `ModelError` naming it, before
any work, never in another exception or a NaN result; valid arguments still run.
The gearbox and its linearization are built once per module.
"""

import math
import os
import signal

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

import drivetrain_mbs as dm
from drivetrain_mbs import ModelError, _jit
from drivetrain_mbs.analyses import argument_checks as arguments
from drivetrain_mbs.units import rpm

@pytest.fixture(scope="module")
def box():
    return dm.examples.ev_two_stage()


@pytest.fixture(scope="module")
def lin(box):
    return dm.linearize(box)


@pytest.fixture(scope="module")
def rolling():
    return dm.examples.ev_two_stage(rolling=True)


@pytest.fixture(scope="module")
def standstill(rolling):
    return dm.static(rolling, dm.OperatingPoint(0.0, 320.0))


# ------------------------------------------------------------------ reproducers
def test_nan_unbalance_is_refused_before_work(box):
    with pytest.raises(ModelError) as err:
        dm.forced_response(box, 320.0, [100.0, 200.0], unbalance={"G1": float("nan")})
    assert err.value.path == "unbalance.G1" and "finite" in err.value.reason


def test_unbalance_of_an_unknown_body_suggests_the_close_name(box):
    with pytest.raises(ModelError, match="did you mean 'G1'") as err:
        dm.forced_response(box, 320.0, [100.0], unbalance={"g1": 1e-4})
    assert err.value.path == "unbalance.g1"


@pytest.mark.parametrize("speed_rpm", [0.0019, 0.02, 0.0326, 0.0843])
def test_static_with_ball_bearings_at_crawling_speeds(rolling, standstill, speed_rpm):
    """Was ZeroDivisionError in the compiled ball law: the static state at a crawling
    speed equals the standstill one within the centrifugal load's effect (< 1e-9 N
    relative to the bearing loads at these speeds: F_c ~ m r w^2 ~ 1e-9 N)."""
    slow = dm.static(rolling, dm.OperatingPoint(speed_rpm * rpm, 320.0))
    for name, load in slow.bearings.items():
        ref = standstill.bearings[name]
        scale = max(np.abs(np.asarray(ref.force)).max(), 1.0)
        assert np.all(np.isfinite(load.force))
        assert np.abs(np.asarray(load.force) - np.asarray(ref.force)).max() <= 1e-6 * scale


_LAW_NAMES = ("B1", "B3", "B5", "B7")   # three deep-groove ball laws and a tapered roller law
_BASE = np.array([15e-6, 2e-6, 20e-6, 5e-5, -5e-5])


@pytest.mark.skipif(not _jit.enabled(), reason="numba unavailable or disabled")
@settings(max_examples=120, deadline=None)
@given(which=st.sampled_from(_LAW_NAMES), speed_rpm=st.floats(0.0, 30_000.0),
       scale=st.floats(0.0, 2.0),
       direction=st.lists(st.floats(-1.0, 1.0), min_size=5, max_size=5))
def test_compiled_bearing_laws_equal_the_numpy_ones_at_every_speed(rolling, which, speed_rpm,
                                                                     scale, direction):
    """0 to 30,000 rpm, unloaded to loaded rings: compiled = numpy kernel, both finite.

    Both kernels stop Newton's method at a residual of 1e-6 of the load scale (the
    numpy kernel over all elements, the compiled one per element), so that is the
    bound here, against the problem's scale: the largest of the bearing force and
    the element contact loads. tests/test_bearing_jit.py shows ~1e-10 at 3,000 and
    12,000 rpm; at crawling speeds the stopping rules differ most (measured, also
    before the crawling-speed fix: 1.9e-9 of the scale at 3 rpm, tangent 1.6e-5 at
    11 rpm). Ball-law tangents within 1e-4 of the largest entry (they are taken
    before the last Newton step). Roller-law tangents are only required finite: a
    lamina at contact onset has a slope proportional to approach^(1/9), so
    rounding-level differences of its approach move the tangent (2.2e-5 at
    standstill under a pure tilt), and at crawling speeds the kernels' roller
    tangents differ by up to 2e-3 of the largest entry (6e-5 rpm, half the base
    displacement, radial and tilt; the same before this module's fixes): a known
    open discrepancy."""
    law = rolling.bearings[which].stiffness
    u = _BASE * scale * np.array(direction)
    u[2] = abs(u[2]) * getattr(law, "orientation", 1) if law.carries_axial_load else 0.0
    law._model._last = None
    f1, k1, _ = law._model.evaluate(u, speed_rpm * rpm)
    os.environ[_jit.ENVIRONMENT] = "0"
    try:
        law._model._last = None
        f2, k2, e2 = law._model.evaluate(u, speed_rpm * rpm)
    finally:
        del os.environ[_jit.ENVIRONMENT]
        law._model._last = None
    assert np.all(np.isfinite(f1)) and np.all(np.isfinite(k1))
    assert np.all(np.isfinite(f2)) and np.all(np.isfinite(k2))
    scale = max(np.abs(f2).max(), np.abs(e2["load"]).max(), np.abs(e2["outer_load"]).max(), 1.0)
    assert np.abs(f1 - f2).max() <= 1e-6 * scale
    if which != "B7":
        assert np.abs(k1 - k2).max() <= 1e-4 * max(np.abs(k2).max(), 1.0)


def test_a_run_of_eight_steps_works(box):
    """Was IndexError in steady_state_time: too short to judge a steady state."""
    run = dm.simulate(box, box.operating, duration=8e-4, step=1e-4, progress=False)
    assert len(run.time) == 9 and run.info["steady_from"] is None
    assert math.isclose(run.time[-1], 8e-4, rel_tol=1e-9)


def test_a_step_count_beyond_memory_is_refused_before_work(box):
    with pytest.raises(ModelError, match="GB") as err:
        dm.simulate(box, box.operating, duration=1.0, step=1e-9, progress=False)
    assert err.value.path == "step"


def test_step_count_guard_scales_with_the_stored_values():
    values = arguments.stored_values(dm.examples.ev_two_stage())
    assert arguments.check_step_count(0.1, 2e-5, values) == 5000
    limit = 0.5 * arguments._physical_memory() / (values * arguments.BYTES_PER_VALUE)
    arguments.check_step_count(1.0, 1.0 / (0.5 * limit), values)
    with pytest.raises(ModelError):
        arguments.check_step_count(1.0, 1.0 / (2.0 * limit), values)


def test_damping_words_of_study_files_work_in_the_api(box, lin):
    speeds = [100.0, 300.0]
    for word, spec in (("default", dm.DampingSpec()), ("none", dm.DampingSpec.none())):
        a = dm.forced_response(box, speeds=speeds, damping=word, linearization=lin)
        b = dm.forced_response(box, speeds=speeds, damping=spec, linearization=lin)
        assert a.damping == spec
        for mesh in a.mesh_force:
            assert np.array_equal(a.mesh_force[mesh], b.mesh_force[mesh])


@pytest.mark.parametrize("call, path", [
    (lambda b: dm.forced_response(b, 320.0, [100.0], damping="nope"), "damping"),
    (lambda b: dm.forced_response(b, 320.0, [100.0], points=[("nope", 0.1)]), "points[0][0]"),
    (lambda b: dm.forced_response(b, 320.0, [100.0], points=[("input", 9.0)]), "points[0][1]"),
    (lambda b: dm.simulate(b, duration=1e-3, step=1e-4, probes=[("nope", 0.1)]),
     "probes[0][0]"),
    (lambda b: dm.damping_study(b, [320.0], []), "speeds"),
    (lambda b: dm.damping_study(b, [], [100.0]), "torques"),
    (lambda b: dm.damping_study(b, [0.0], [100.0]), "torques[0]"),
    (lambda b: dm.damping_study(b, [320.0], [100.0], cases="nope"), "cases"),
    (lambda b: dm.damping_study(b, [320.0], [100.0], cases={}), "cases"),
    (lambda b: dm.campbell(b, [0.0, 100.0], torque="320"), "torque"),
    (lambda b: dm.campbell(b, [-100.0, 100.0]), "speeds[0]"),
    (lambda b: dm.forced_response(b, 320.0, [-100.0, -200.0]), "speeds[0]"),
    (lambda b: dm.damping_study(b, [320.0], [100.0, -5.0]), "speeds[1]"),
    (lambda b: dm.forced_response(b, 320.0, [100.0], n_modes=0), "n_modes"),
    (lambda b: dm.forced_response(b, 320.0, [100.0], method="exact"), "method"),
    (lambda b: dm.modal(b, gyroscopic="no"), "gyroscopic"),
    (lambda b: dm.simulate(b, duration=1e-3, step=1e-4, spectral_radius=2.0),
     "spectral_radius"),
    (lambda b: dm.simulate(b, duration=1e-3, step=1e-4, discard=1e-3), "discard"),
    (lambda b: dm.simulate(b, "fast", duration=1e-3, step=1e-4), "operating"),
])
def test_bad_arguments_are_model_errors_naming_them(box, call, path):
    with pytest.raises(ModelError) as err:
        call(box)
    assert err.value.path == path


@pytest.mark.parametrize("call, path", [
    (lambda: dm.erp("x", [1.0]), "areas"),
    (lambda: dm.erp([1.0], [float("nan")]), "normal_velocity"),
    (lambda: dm.surface_erp([1.0], [[0.0, 0.0, float("inf")]], [[1.0, 0.0, 0.0]]), "normals"),
    (lambda: dm.surface_erp([-1.0], [[0.0, 0.0, 1.0]], [[1.0, 0.0, 0.0]]), "areas"),
    (lambda: dm.erp_db("x"), "power"),
    (lambda: dm.housing_response("x"), "response"),
    (lambda: dm.erp_history("x"), "run"),
    (lambda: dm.compare("a", "b"), "run_a"),
])
def test_bad_arguments_of_the_nvh_analyses(call, path):
    """Arrays with text or NaN, results of the wrong kind (was ValueError, AttributeError)."""
    with pytest.raises(ModelError) as err:
        call()
    assert err.value.path == path


def test_erp_spectrum_modes_must_be_a_whole_number(box):
    flexible = dm.forced_response(box, speeds=[300.0], options=dm.BuildOptions(housing="flexible"))
    assert np.all(np.isfinite(dm.erp_spectrum(flexible, modes=0).total))
    for bad in ("x", 2.5, True, -1):
        with pytest.raises(ModelError) as err:
            dm.erp_spectrum(flexible, modes=bad)
        assert err.value.path == "modes"
    with pytest.raises(ModelError) as err:
        dm.housing_response(flexible, housing="ev_two_stage")
    assert err.value.path == "housing"


@pytest.mark.parametrize("analysis", [dm.static, dm.modal, dm.linearize, dm.simulate,
                                      lambda b: dm.forced_response(b, 320.0, [100.0]),
                                      lambda b: dm.campbell(b, [0.0, 10.0]),
                                      lambda b: dm.damping_study(b, [320.0], [100.0])])
def test_the_gearbox_argument_is_checked(analysis):
    """Was AttributeError ('str' object has no attribute 'operating')."""
    with pytest.raises(ModelError) as err:
        analysis("ev_two_stage")
    assert err.value.path == "box"


def test_points_with_a_typo_suggest_the_shaft(box):
    with pytest.raises(ModelError, match="did you mean 'input'"):
        dm.forced_response(box, 320.0, [100.0], points=[("inptu", 0.1)])


def test_corrupt_study_json_is_a_model_error_naming_it(tmp_path):
    (tmp_path / "study.json").write_text('{"schema_version": 1, "analysis":', encoding="utf-8")
    with pytest.raises(ModelError) as err:
        dm.Study.open(tmp_path)
    assert err.value.path.endswith("study.json") and "unreadable study.json" in err.value.reason
    (tmp_path / "study.json").write_text('[1, 2]', encoding="utf-8")
    with pytest.raises(ModelError, match="no study description"):
        dm.Study.open(tmp_path)
    (tmp_path / "study.json").write_text('{"schema_version": 1}', encoding="utf-8")
    with pytest.raises(ModelError, match="incomplete"):
        dm.Study.open(tmp_path)


def test_engine_orders_far_above_the_mean_torque_are_refused():
    vehicle = dm.examples.vehicle_3axis()
    op = vehicle.operating                       # 222 N m order on 888 N m: valid
    arguments.check_engine_orders(op)
    idle = dm.OperatingPoint(op.input_speed, 20.0, op.excitation)   # 11x the mean, < 1e4 N m
    arguments.check_engine_orders(idle)          # an idling or rattle case stays valid
    slip = dm.EngineExcitation(orders=[6.0], amplitudes=[2.5e4])     # > 10x 888 N m, > 1e4
    with pytest.raises(ModelError) as err:
        dm.simulate(vehicle, dm.OperatingPoint(op.input_speed, op.input_torque, slip),
                    duration=1e-3, step=1e-4)
    assert err.value.path == "operating.excitation.amplitudes[0]"
    with pytest.raises(ModelError) as err:
        dm.EngineExcitation(orders=[6.0], amplitudes=[1e12])
    assert err.value.path == "amplitudes[0]"
    rattle = dm.OperatingPoint(op.input_speed, 0.0, op.excitation)   # zero load: the floor
    arguments.check_engine_orders(rattle)
    with pytest.raises(ModelError):
        arguments.check_engine_orders(dm.OperatingPoint(op.input_speed, 0.0, slip))


def test_a_disk_needs_a_polar_inertia():
    with pytest.raises(ModelError) as err:
        dm.Disk("D", "input", 0.1, mass=2.0, polar_inertia=0.0, diametral_inertia=0.01)
    assert err.value.path == "disks.D.polar_inertia"


def test_sigterm_of_a_study_exits_5_as_documented(tmp_path, monkeypatch, capsys):
    """The documented exit status of an interrupted study (docs/studies.md; was 143)."""
    from drivetrain_mbs.cli import main
    from drivetrain_mbs.studies.study import Study

    def killed(self, *args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        raise AssertionError("SIGTERM did not interrupt the run")

    monkeypatch.setattr(Study, "run", killed)
    previous = signal.getsignal(signal.SIGTERM)
    path = tmp_path / "s.toml"
    path.write_text('schema_version = 1\nmodel = "ev_two_stage"\n[analysis]\nname = "static"\n'
                    '[grid]\n"operating.input_torque" = [100.0]\n', encoding="utf-8")
    assert main(["study", str(path), "--workers", "1", "--out", str(tmp_path / "out")]) == 5
    assert "SIGTERM" in capsys.readouterr().err
    assert signal.getsignal(signal.SIGTERM) is previous


# ------------------------------------------------------------------ fuzzing
_FLOATS = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([-1.0, 0.0, 1e30, -1e30]))
_JUNK = st.one_of(st.none(), st.booleans(), st.text(max_size=4), _FLOATS,
                  st.dictionaries(st.text(max_size=3), st.integers(), max_size=2),
                  st.lists(st.text(max_size=3), max_size=2))
_GOOD_SPEEDS = st.lists(st.floats(0.0, 2000.0), min_size=1, max_size=3)
_SPEEDS = st.one_of(_GOOD_SPEEDS, _GOOD_SPEEDS, _JUNK, st.lists(_FLOATS, max_size=3))
_VALID = {"torque": st.one_of(st.none(), st.floats(10.0, 400.0)),
          "harmonics": st.integers(1, 3),
          "damping": st.sampled_from([None, "default", "none", dm.DampingSpec()]),
          "points": st.sampled_from([(), [("input", 0.0)]]),
          "unbalance": st.sampled_from([None, {}, {"G1": 1e-4}]),
          "n_modes": st.one_of(st.none(), st.integers(1, 80)),
          "method": st.just("modal")}
_INVALID = {"torque": st.one_of(st.text(max_size=3), st.just(float("nan")), st.just(1e30)),
            "harmonics": st.one_of(st.integers(-3, 0), st.floats(1.0, 2.0), st.booleans()),
            "damping": st.one_of(st.text(min_size=1, max_size=4).filter(lambda w: w != "none"),
                                 st.just(1.0), st.just({})),
            "points": st.one_of(st.just([("nope", 0.1)]), st.just([("input", -1.0)]),
                                st.just(["input"]), st.just([("input", float("nan"))])),
            "unbalance": st.one_of(st.just({"G1": float("nan")}), st.just({"nope": 1e-4}),
                                   st.just({"G1": -1.0}), st.just([1.0])),
            "n_modes": st.one_of(st.integers(-3, 0), st.just(2.5), st.just("10")),
            "method": st.text(max_size=6).filter(lambda m: m not in ("modal", "direct"))}


def _is_valid_speeds(speeds) -> bool:
    try:
        values = [float(s) for s in speeds]
    except (TypeError, ValueError):
        return False
    return (isinstance(speeds, list) and bool(values)
            and all(isinstance(s, float) and 0.0 <= s <= 1e5 for s in speeds))


@st.composite
def _forced_arguments(draw):
    bad = draw(st.sets(st.sampled_from(sorted(_VALID)), max_size=2))
    kwargs = {k: draw(_INVALID[k] if k in bad else _VALID[k]) for k in _VALID}
    kwargs["speeds"] = draw(_SPEEDS)
    return kwargs, bad


@settings(max_examples=60, deadline=None)
@given(case=_forced_arguments())
def test_fuzzed_forced_response_arguments(box, lin, case):
    """Bad arguments -> ModelError naming one of them; valid ones -> finite results."""
    kwargs, bad = case
    valid_speeds = _is_valid_speeds(kwargs["speeds"])
    try:
        result = dm.forced_response(box, linearization=lin, **kwargs)
    except ModelError as exc:
        event("refused")
        assert bad or not valid_speeds, f"valid arguments refused: {exc}"
        root = exc.path.split("[")[0].split(".")[0]
        assert root in set(_VALID) | {"speeds"}, exc.path
        return
    event("solved")
    assert not bad and valid_speeds, f"accepted bad arguments {sorted(bad)}"
    for mesh, force in result.mesh_force.items():
        assert np.all(np.isfinite(force)), mesh


_CHEAP_CALLS = {
    "damping_study": lambda b, v: dm.damping_study(b, torques=v, speeds=[100.0]),
    "damping_study speeds": lambda b, v: dm.damping_study(b, torques=[320.0], speeds=v),
    "damping_study cases": lambda b, v: dm.damping_study(b, [320.0], [100.0], cases=v),
    "campbell speeds": lambda b, v: dm.campbell(b, v),
    "campbell torque": lambda b, v: dm.campbell(b, [0.0, 10.0], torque=v),
    "simulate duration": lambda b, v: dm.simulate(b, duration=v, step=1e-4),
    "simulate step": lambda b, v: dm.simulate(b, duration=1e-3, step=v),
    "simulate probes": lambda b, v: dm.simulate(b, duration=1e-3, step=1e-4, probes=v),
    "modal max_frequency": lambda b, v: dm.modal(b, max_frequency=v),
}
_BAD_VALUES = st.one_of(
    st.text(max_size=4), st.booleans(), st.just(float("nan")), st.just(float("inf")),
    st.just(-1.0), st.just([]), st.just([float("nan")]), st.just([-5.0, 1.0]),
    st.just([("nope", 0.1)]), st.just({"a": 1}), st.just([[1.0, 2.0]]), st.just(1e30))


def _refused(call: str, value) -> bool:
    """Whether ``value`` is invalid for ``call`` (the cheap cases: each refusal happens
    before any model is built)."""
    if call == "simulate step":
        return not (isinstance(value, float) and 0.0 < value <= 1e-3)
    if call == "simulate duration":
        return not (isinstance(value, float) and 1e-4 <= value <= 1e3)
    if call == "modal max_frequency":
        return not (isinstance(value, float) and 0.0 < value < math.inf)
    if call == "simulate probes":
        return value != []
    if call == "damping_study":   # torques: negative ones (coasting) are valid, zero is not
        return not (isinstance(value, list) and value and all(
            isinstance(t, float) and t != 0.0 and abs(t) <= 1e8 for t in value))
    if call == "campbell torque":
        return not (isinstance(value, float) and abs(value) <= 1e8)
    return True   # the lists above are all bad for sweeps, studies and probes


@settings(max_examples=80, deadline=None)
@given(call=st.sampled_from(sorted(_CHEAP_CALLS)), value=_BAD_VALUES)
def test_fuzzed_bad_arguments_of_every_analysis_are_model_errors(box, call, value):
    if not _refused(call, value):
        return   # a valid value: running the analysis is the other tests' job
    with pytest.raises(ModelError) as err:
        _CHEAP_CALLS[call](box, value)
    root = err.value.path.split("[")[0].split(".")[0]
    assert root == call.split(" ")[-1] if " " in call else root == "torques", err.value.path
