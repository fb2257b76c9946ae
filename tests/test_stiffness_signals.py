"""Bearing stiffness, comprehensive stiffness and bore deformation of a run (issue 18), and
exact bearing laws following the shaft speed of a run-up.

References: the comprehensive stiffness of a linear bearing is two springs in series,
K (I + C K)^-1, and the per-bore bore deformation is the bore's compliance times the load
on it (u_h = C F_housing, `SeriesStiffness`), both closed forms checked against the run's
own load sensors; the acceptance case (the housing-coupling paper's comprehensive
stiffness, its Fig. 12) takes the vehicle gearbox with load- and speed-dependent ball
bearing laws (`DeepGrooveBallBearing.from_catalog` of each bearing's catalog entry)
evaluated exactly in series with their bores: over a steady run the stiffness signals'
mean equals the tangent at the static state within 1 % (the vibration about it is
small, so the mean of a smooth function is its value at the mean to second order).
"""

import warnings

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.analyses.damping_spec import DampingSpec
from drivetrain_mbs.analyses.run_signals import named_signals
from drivetrain_mbs.analyses.stiffness_signals import bearing_history, directional
from drivetrain_mbs.errors import ResolutionWarning
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.bearing_state import bearing_displacement
from drivetrain_mbs.exudyn_model.housing import bearing_compliance
from drivetrain_mbs.exudyn_model.laws import BEARING_TO_MODEL
from drivetrain_mbs.signal_names import SignalName

TRANSIENT = dict(mesh_model="nonlinear", input_boundary="torque", output_boundary="speed")
IDX = list(BEARING_TO_MODEL)


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


def _run(box, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)   # coarse steps on purpose
        return dm.simulate(box, progress=False, **kw)


def test_signal_names_of_the_stiffness_outputs():
    name = SignalName.parse("B3.comprehensive_stiffness.radial")
    assert (name.kind, name.component, name.quantity, name.axis) == (
        "bearing", "B3", "comprehensive_stiffness", "radial")
    assert SignalName.parse("B3.stiffness.tilt").quantity == "stiffness"
    assert SignalName.parse("B-1.bore_deformation.z").axis == "z"
    with pytest.raises(dm.ModelError, match="signal.axis"):
        SignalName("bearing", "B3", "bore_deformation", "tilt")


def test_constant_bearings_in_series_with_their_bores(vehicle):
    """Per-bore series with constant laws: the comprehensive stiffness is the closed form
    K (I + C K)^-1 at every instant (no signal: it is constant), and the bore moves by its
    compliance times the load the bearing puts on it (no damping: the bearing's damper acts
    in parallel to the series springs, its force does not load the bore)."""
    options = BuildOptions(housing="series", housing_series="per_bore", **TRANSIENT)
    model = build(vehicle, options=options)
    model.solve_static()
    raw = model.integrate(0.006, 5e-5, damping=DampingSpec.none())
    signals, units = named_signals(model, raw)
    assert units["B3.bore_deformation.radial"] == "m"
    assert not [n for n in signals if "stiffness" in n]
    for name, bearing in model.box.bearings.items():
        law = bearing.stiffness                       # SeriesStiffness(ConstantStiffness, C)
        k_b = law.law.stiffness_matrix(np.zeros(5))
        assert not k_b[3:].any()                      # no tilting stiffness: 3x3 closed form
        k_s = np.linalg.inv(np.linalg.inv(k_b[:3, :3]) + law.compliance[:3, :3])
        speeds = np.full(len(raw.time), 100.0)
        got_b, got_s, _ = bearing_history(model, name, raw.bearing_motion[name], speeds)
        assert np.abs(got_s[:, :3, :3] - k_s).max() < 1e-9 * np.abs(k_s).max(), name
        assert np.array_equal(got_b[-1], k_b)
        load = model.frame.to_housing(raw.bearing_loads[name][:, :3])
        bore = np.column_stack([signals[f"{name}.bore_deformation.{a}"] for a in "xyz"])
        expected = load @ _housing_frame(model, law.compliance[:3, :3]).T
        assert np.abs(bore - expected).max() < 1e-6 * np.abs(expected).max(), name


def _housing_frame(model, k_law3):
    """A law-frame (x, y radial, z axial) 3x3 matrix in the housing frame."""
    k_model = np.zeros((3, 3))
    move = list(BEARING_TO_MODEL[:3])
    k_model[np.ix_(move, move)] = k_law3
    r = model.frame.rotation
    return r.T @ k_model @ r


@pytest.fixture(scope="module")
def ball_vehicle(vehicle):
    return dm.examples.vehicle_3axis(rolling=True)


def test_exact_comprehensive_stiffness_mean_is_the_static_tangent(ball_vehicle):
    """Acceptance (issue 18): the vehicle with load-dependent laws, per-bore series, exact
    laws: bearing and comprehensive stiffness vary in time (peak-to-peak 5-19 % radially,
    19-53 % axially) and their mean over 40 ms of steady run equals the tangent at the static
    state within 1 % (measured: radial 0.2-0.8 %, axial under more than 1 kN 0.3-0.8 %).
    Not asserted, since the mean of a strongly nonlinear stiffness is not its value at the
    mean: the axial stiffness of B4-B6 (axial loads 32-374 N, up to 2.7 % off) and the tilt
    stiffness (up to 50 % off on B5; the law at the run's mean displacement is within 0.6 %
    of the static tangent there): docs/housing_coupling.md."""
    options = BuildOptions(housing="series", housing_series="per_bore", bearing_laws="exact",
                           **TRANSIENT)
    run = _run(ball_vehicle, duration=0.05, step=5e-5, discard=0.01, options=options)
    model = build(ball_vehicle, options=options)
    static = model.solve_static()
    checked = 0
    for name, part in model.registry.bearings.items():
        law, speed = model.box.bearings[name].stiffness, part.extra["speed"]
        u5 = bearing_displacement(model, name, static.coordinates)
        tangents = {"stiffness": law.law.stiffness_matrix(law.deformation(u5, speed), speed),
                    "comprehensive_stiffness": law.stiffness_matrix(u5, speed)}
        load = static.bearing_loads[name][IDX]
        n = load[:2] / np.linalg.norm(load[:2])
        for quantity, k in tangents.items():
            expected = {"radial": n @ k[:2, :2] @ n}
            if abs(load[2]) > 1e3:
                expected["axial"] = k[2, 2]
            for axis, value in expected.items():
                signal = run.signals[f"{name}.{quantity}.{axis}"]
                assert np.ptp(signal) > 0.01 * value, (name, quantity, axis)  # time-varying
                error = abs(signal.mean() / value - 1.0)
                assert error < 0.01, (name, quantity, axis, error)
                checked += 1
    assert checked == 2 * (9 + 6)


@pytest.fixture(scope="module")
def ramp_run():
    """EV axle, rolling laws evaluated exactly, a run-up from 2,742 to 20,000 rpm in 20 ms
    without damping (a connector's load is then its law's reaction alone): the model, its
    raw histories and its named signals."""
    box = dm.examples.ev_two_stage(rolling=True)
    model = build(box, options=BuildOptions(bearing_laws="exact"))
    model.solve_static()
    duration, speed_0 = 0.02, box.operating.input_speed
    ramp = (2094.4 - speed_0) / duration
    raw = model.integrate(duration, 2e-5, ramp=ramp, damping=DampingSpec.none())
    signals, _ = named_signals(model, raw)
    return box, model, raw, signals, speed_0 + ramp * raw.time


def test_run_up_stiffness_follows_the_instantaneous_speed(ramp_run):
    """A run-up's stiffness signal is the law at the sample's displacement and its shaft's
    instantaneous speed (the ball bearings soften with speed: centrifugal element loads),
    not at the start speed; the connectors' loads follow the same law."""
    box, model, raw, signals, input_speed = ramp_run
    ratio = box.topology.speed_ratio
    for i in (len(raw.time) // 2, len(raw.time) - 1):
        for name in ("B1", "B3", "B5"):
            law, shaft = box.bearings[name].stiffness, box.bearings[name].shaft
            w_t, w_0 = ratio[shaft] * input_speed[i], ratio[shaft] * input_speed[0]
            u5 = raw.bearing_motion[name][i, :6][IDX]
            k_t, k_0 = law.stiffness_matrix(u5, w_t), law.stiffness_matrix(u5, w_0)
            signal = signals[f"{name}.stiffness.axial"][i]
            # the speed matters (axial: 1.4 % on B1, 0.2 % on B5 at 20,000 rpm; B3 radial 5 %)
            # and the signal has it
            assert abs(k_0[2, 2] - k_t[2, 2]) > 1e-3 * k_t[2, 2] or i < len(raw.time) - 1
            assert abs(signal - k_t[2, 2]) < 1e-3 * abs(k_0[2, 2] - k_t[2, 2]), (name, i)
            # the connector carried the law at the instantaneous speed, not the start speed
            load = raw.bearing_loads[name][i][IDX]
            f_t, f_0 = law.forces(u5, w_t), law.forces(u5, w_0)
            assert np.linalg.norm(load[:3] + f_t[:3]) < 1e-3 * np.linalg.norm(
                f_t[:3] - f_0[:3]), (name, i)


def test_directional_stiffness_along_the_load(vehicle):
    """The radial stiffness signal is n^T K n along the radial load: for a diagonal K and a
    load at 30 degrees, k_xx cos^2 + k_yy sin^2; without load the mean of both."""
    model = build(vehicle)
    k = np.zeros((2, 5, 5))
    k[:, 0, 0], k[:, 1, 1], k[:, 2, 2] = 3e8, 1e8, 2e7
    loads = np.zeros((2, 6))
    loads[0, IDX[0]], loads[0, IDX[1]] = np.cos(np.pi / 6), np.sin(np.pi / 6)
    out = directional(model, k, loads * 1e3)
    assert out["radial"] == pytest.approx([3e8 * 0.75 + 1e8 * 0.25, 2e8], rel=1e-12)
    assert out["axial"] == pytest.approx([2e7, 2e7], rel=1e-12)


def test_stiffness_figure_has_named_axes_with_units(vehicle):
    """The Fig. 12-like figure of a per-bore series run: stiffness and bore deformation
    panels with units; a bearing the run does not have is refused by name."""
    import matplotlib
    matplotlib.use("Agg")
    from figure_labels import figure_problems
    options = BuildOptions(housing="series", housing_series="per_bore", bearing_laws="exact",
                           **TRANSIENT)
    run = _run(dm.examples.vehicle_3axis(rolling=True), duration=0.002, step=5e-5,
               options=options)
    fig = run.plot_stiffness(["B3", "B7"])
    assert not figure_problems(fig, "stiffness")
    assert len(fig.axes[0].lines) == 4 and len(fig.axes[1].lines) == 2
    with pytest.raises(dm.ModelError, match="bearings"):
        run.plot_stiffness(["B99"])
    with pytest.raises(dm.ModelError, match="axis"):
        run.plot_stiffness(axis="spin")


@pytest.mark.parametrize("coupling", ["series", "flexible"])
def test_bore_deformation_is_the_bore_node_motion(vehicle, coupling):
    """Coupled series and flexible housings: the bore deformation signal (journal motion less
    the connector's) is the bore node's displacement (the run starts from the statics, whose
    bore node coordinates are the reference), and the comprehensive stiffness is the bearing
    in series with its own bore, K (I + C K)^-1 (the paper's definition)."""
    options = BuildOptions(housing=coupling, **TRANSIENT)
    run = _run(vehicle, duration=0.002, step=5e-5, options=options)
    model = build(vehicle, options=options)
    q = model.solve_static().coordinates
    scale = 0.0
    for name, node in model.registry.housing.bearing_nodes.items():
        i = model.mbs.GetNodeODE2Index(node)
        expected = model.frame.to_housing(q[i:i + 3])
        got = np.array([run.signals[f"{name}.bore_deformation.{a}"][0] for a in "xyz"])
        scale = max(scale, np.abs(expected).max())
        assert np.abs(got - expected).max() < 1e-6 * np.abs(expected).max(), name
        k_b = model.box.bearings[name].stiffness.stiffness_matrix(np.zeros(5))
        c = bearing_compliance(model.box, model.registry.housing.housing, model.frame, name)
        k_s = np.linalg.inv(np.linalg.inv(k_b[:3, :3]) + c[:3, :3])
        _, got, _ = bearing_history(model, name, np.zeros((1, 15)), np.zeros(1))
        assert np.abs(got[0, :3, :3] - k_s).max() < 1e-9 * np.abs(k_s).max(), name
    assert scale > 1e-6          # the bores move by micrometres
