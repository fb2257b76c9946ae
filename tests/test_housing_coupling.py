"""Housing couplings: the series law, the flexible reduced housing in statics and time
integration, its two Exudyn items, measuring-point signals and input errors.

References: the series law is checked against its closed form (two springs in series,
K (I + C K)^-1) and against finite differences; the flexible statics against the
housing's own stiffness (q = K_h^-1 sum R_b^T f_b with the bearing loads of the same
solution); the Craig-Bampton statics are exact for any number of modes (the constraint
modes carry the static response), so a housing without modes has the same statics.
"""

import dataclasses

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.bearings.series_stiffness import SeriesStiffness
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.housing import housing_coordinates, load_housing, offset_transform
from drivetrain_mbs.exudyn_model.laws import BEARING_TO_MODEL

TRANSIENT = dict(mesh_model="nonlinear", input_boundary="torque", output_boundary="speed")


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


def test_series_law_of_a_linear_bearing_is_two_springs_in_series():
    k = dm.ConstantStiffness(radial=4e8, axial=5e7, tilting=1e5)
    rng = np.random.default_rng(1)
    a = rng.normal(size=(5, 5))
    c = 1e-9 * (a @ a.T + np.eye(5))
    law = SeriesStiffness(k, c)
    kb = k.stiffness_matrix(np.zeros(5))
    expected = np.linalg.inv(np.linalg.inv(kb) + c)
    assert law.stiffness_matrix(np.zeros(5)) == pytest.approx(expected, rel=1e-9)
    u = np.array([1e-5, -2e-5, 3e-6, 1e-4, -5e-5])
    assert law.forces(u) == pytest.approx(-expected @ u, rel=1e-9)
    load = np.array([100.0, -300.0, 50.0, 2.0, 1.0])
    assert law.forces(law.displacement_for_load(load)) == pytest.approx(-load, rel=1e-9)
    assert law.carries_axial_load and law.carries_moment


def test_series_law_of_a_rolling_bearing_is_consistent():
    """Hertzian ball bearing in series with a compliance: the force solves the series
    equation, the tangent is its derivative, the load case inverts it."""
    ball = dm.examples.ev_two_stage(rolling=True).bearings["B3"].stiffness
    law = SeriesStiffness(ball, np.diag([2e-9, 2e-9, 5e-9, 1e-6, 1e-6]))
    speed = 300.0
    load = np.array([2000.0, -1500.0, 400.0, 0.0, 0.0])
    u = law.displacement_for_load(load, speed)
    assert law.forces(u, speed) == pytest.approx(-load, rel=1e-6, abs=1e-6)
    d = law.deformation(u, speed)
    assert d + law.compliance @ load == pytest.approx(u, rel=1e-9, abs=1e-15)
    h = 1e-9
    numeric = np.column_stack([(law.forces(u - h * e, speed) - law.forces(u + h * e, speed)) / (2 * h)
                               for e in np.eye(5)])
    k = law.stiffness_matrix(u, speed)
    assert k[:3, :3] == pytest.approx(numeric[:3, :3], rel=1e-4, abs=1e-3 * np.abs(k).max())


@pytest.mark.parametrize("compliance, field", [(np.ones((4, 4)), "compliance"),
                                               (np.diag([1.0, 1, 1, 1, -1]), "compliance")])
def test_series_law_rejects_bad_compliance(compliance, field):
    with pytest.raises(dm.ModelError, match=field):
        SeriesStiffness(dm.ConstantStiffness(radial=1e8), compliance)


def _housing_loads(model, static, housing, q):
    """sum R_b^T f_b of the bearing loads (load on the bearing = on the housing), moments
    moved from the bearing centres to the bore centres, housing frame. The connectors
    report loads in the frame of the (slightly rotated) bore: rotated back by the bore's
    rotation theta, (I + [theta]x) to first order."""
    f = np.zeros(housing.n_coordinates)
    for name, load in static.bearing_loads.items():
        bearing = model.box.bearings[name]
        bore = housing.bores[bearing.bore_name]
        theta = bore.rows[3:] @ q
        turn = np.eye(3) + np.array([[0, -theta[2], theta[1]], [theta[2], 0, -theta[0]],
                                     [-theta[1], theta[0], 0]])
        force, moment = (turn @ model.frame.to_housing(load[:3]),
                         turn @ model.frame.to_housing(load[3:]))
        r = np.subtract(model.box.shafts[bearing.shaft].point(bearing.position), bore.position)
        f += bore.rows.T @ np.concatenate([force, moment + np.cross(r, force)])
    return f


@pytest.mark.parametrize("modes", [40, 0])
def test_flexible_statics_equal_the_housing_stiffness(vehicle, modes):
    model = build(vehicle, options=BuildOptions(housing="flexible", housing_modes=modes))
    static = model.solve_static()
    housing = model.registry.housing.housing
    q = housing_coordinates(model, static.coordinates)
    expected = np.linalg.solve(housing.stiffness, _housing_loads(model, static, housing, q))
    assert q == pytest.approx(expected, rel=1e-6, abs=1e-9 * np.abs(expected).max())
    if modes == 0:  # Craig-Bampton statics are exact without modes: same bore motions
        full = build(vehicle, options=BuildOptions(housing="flexible", housing_modes=40))
        q_full = housing_coordinates(full, full.solve_static().coordinates)
        n = 6 * len(housing.bores)
        assert q[:n] == pytest.approx(q_full[:n], rel=1e-6, abs=1e-6 * np.abs(q_full).max())


def test_series_statics_add_the_bore_compliance(vehicle):
    """Journal displacement = bearing deflection + the bore's own compliance times the load."""
    model = build(vehicle, options=BuildOptions(housing="series", housing_series="per_bore"))
    static = model.solve_static()
    housing = load_housing(vehicle, BuildOptions())
    for name, part in model.registry.bearings.items():
        bearing = vehicle.bearings[name]
        bore = housing.bores[bearing.bore_name]
        point = vehicle.shafts[bearing.shaft].point(bearing.position)
        t = offset_transform(model.frame.rotation, np.subtract(point, bore.position))
        c = (t @ housing.bore_compliance(bearing.bore_name) @ t.T)[np.ix_(BEARING_TO_MODEL, BEARING_TO_MODEL)]
        load5 = static.bearing_loads[name][list(BEARING_TO_MODEL)]
        k = bearing.stiffness
        own = np.array([1 / k.radial, 1 / k.radial, 1 / k.axial]) * load5[:3]
        u = model.station_coordinates(part.station, static.coordinates)[list(BEARING_TO_MODEL)]
        assert u[:3] == pytest.approx(own + (c @ load5)[:3], rel=1e-6, abs=1e-12), name


def test_series_law_native_form_is_exact_for_a_linear_bearing():
    """Two linear springs in series are linear: the compact (connector) form is the law."""
    k = dm.ConstantStiffness(radial=4e8, axial=5e7, tilting=1e5)
    law = SeriesStiffness(k, np.diag([2e-9, 2e-9, 5e-9, 1e-6, 1e-6]))
    native = law.compact(300.0)
    rng = np.random.default_rng(3)
    for u in rng.normal(size=(5, 5)) * [1e-5, 1e-5, 1e-5, 1e-4, 1e-4]:
        assert native.forces(u) == pytest.approx(law.forces(u), rel=1e-9)
        assert native.stiffness_matrix(u) == pytest.approx(law.stiffness_matrix(u), rel=1e-9)


def test_series_law_native_form_of_a_rolling_bearing_is_its_tangent_at_the_point():
    ball = dm.examples.ev_two_stage(rolling=True).bearings["B3"].stiffness
    law = SeriesStiffness(ball, np.diag([2e-9, 2e-9, 5e-9, 1e-6, 1e-6]))
    u0 = law.displacement_for_load(np.array([2000.0, -1500.0, 400.0, 0.0, 0.0]), 300.0)
    native = law.compact(300.0, displacement=u0)
    assert native.forces(u0) == pytest.approx(law.forces(u0, 300.0), rel=1e-9)
    k = law.stiffness_matrix(u0, 300.0)
    assert native.stiffness_matrix(u0) == pytest.approx(k, rel=1e-9, abs=1e-9 * np.abs(k).max())


def test_per_bore_series_runs_in_time_integration(vehicle):
    """The per-bore series law is evaluated natively in a run (it used to have no native
    form, so the run failed): its mean bearing loads equal its statics."""
    options = BuildOptions(housing="series", housing_series="per_bore", **TRANSIENT)
    static = dm.static(vehicle, options=BuildOptions(housing="series", housing_series="per_bore"))
    run = dm.simulate(vehicle, duration=0.05, step=5e-5, discard=0.02, progress=False,
                      options=options)
    for name, load in static.bearings.items():
        mean = np.array([run.mean(f"{name}.force.{a}") for a in "xyz"])
        assert np.linalg.norm(mean - load.force) < 5e-3 * np.linalg.norm(load.force), name


def test_coupled_series_statics_equal_the_flexible_statics(vehicle):
    """The static housing (series, coupled) is the flexible housing's exact statics."""
    series, flexible = (dm.static(vehicle, options=BuildOptions(housing=h))
                        for h in ("series", "flexible"))
    for name, load in flexible.bearings.items():
        assert series.bearings[name].force == pytest.approx(load.force, rel=1e-6, abs=1e-3)
    for name, gear in flexible.gears.items():
        assert series.gears[name].displacement == pytest.approx(gear.displacement, rel=1e-6,
                                                                abs=1e-12)


def test_ffrf_and_matrix_housing_items_agree(vehicle):
    """Exudyn's FFRF body (frame held, super-element markers) and the constant-matrix
    element carry the same equations: the same run to solver accuracy."""
    runs = [dm.simulate(vehicle, duration=0.004, step=2e-5, progress=False, options=BuildOptions(
        housing="flexible", housing_modes=40, housing_element=element, **TRANSIENT))
        for element in ("matrix", "ffrf")]
    for name in ("A-B.force", "B5.force.x", "A.bending_acceleration",
                 "housing:top_middle.acceleration"):
        a, b = (r.signals[name] for r in runs)
        assert np.abs(a - b).max() <= 1e-4 * np.abs(a).max(), name


@pytest.fixture(scope="module")
def flexible_run(vehicle):
    return dm.simulate(vehicle, duration=0.1, step=2e-5, discard=0.04, housing="flexible",
                       progress=False)


def test_flexible_run_keeps_the_static_loads_on_average(vehicle, flexible_run):
    static = dm.static(vehicle, options=BuildOptions(housing="flexible"))
    for name, load in static.bearings.items():
        mean = np.array([flexible_run.mean(f"{name}.force.{a}") for a in "xyz"])
        assert np.linalg.norm(mean - load.force) < 5e-3 * np.linalg.norm(load.force), name


def test_series_and_flexible_agree_at_low_frequency(vehicle, flexible_run):
    """At the engine order (200 Hz, the housing's first mode at 1,033 Hz) the static
    housing and the modal housing give the same response within 1 % (measured 0.15 %);
    per-bore series coupling misses the coupling between bores (RMS 0.7-23 % and maxima
    up to 31 % off the flexible run, both largest on B9; see
    docs/housing_coupling/per_bore_series_vs_flexible/comparison.md)."""
    series = dm.simulate(vehicle, duration=0.1, step=2e-5, discard=0.04, housing="series",
                         progress=False)
    for name in ("A-B.force", "C-E.force", "B2.force.y", "B5.force.x", "B8.force.y",
                 "A.bending_acceleration", "E.speed_fluctuation"):
        a, b = (abs(r.harmonic(name, 200.0)) for r in (flexible_run, series))
        assert b == pytest.approx(a, rel=0.01), name


def test_housing_points_show_the_engine_and_mesh_orders(flexible_run):
    run = flexible_run
    names = [n for n in run.signals if n.startswith("housing:") and n.count(".") == 1]
    assert len(names) == 5 and all(run.units[n] == "m/s^2" for n in names)
    spectrum = run.spectrum("housing:top_middle.acceleration")
    f, _ = spectrum.peak(200.0, spectrum.resolution)
    assert f == pytest.approx(200.0, abs=spectrum.resolution)
    x, y, z = (run.signals[f"housing:top_middle.acceleration.{a}"] for a in "xyz")
    normal = run.signals["housing:top_middle.acceleration"]
    assert np.all(np.abs(normal) <= np.sqrt(x * x + y * y + z * z) + 1e-9)
    assert run.info["housing"] == "flexible" and run.info["housing_model"] == "vehicle_3axis"


def test_coupling_errors(vehicle):
    plain = dataclasses.replace(vehicle, housing_model=None)
    with pytest.raises(dm.ModelError, match="housing_model"):
        build(plain, options=BuildOptions(housing="series"))
    with pytest.raises(dm.ModelError, match="options.housing_modes"):
        build(vehicle, options=BuildOptions(housing="flexible", housing_modes=500))
    with pytest.raises(dm.ModelError, match="housing_series='per_bore'"):
        dm.modal(vehicle, options=BuildOptions(housing="series"))
    rolling = dataclasses.replace(dm.examples.ev_two_stage(rolling=True),
                                  housing_model="ev_two_stage")
    with pytest.raises(dm.ModelError, match="bearings.B1.stiffness: the FFRF housing element"):
        build(rolling, options=BuildOptions(housing="flexible", housing_element="ffrf"))
    with pytest.raises(dm.ModelError, match="options.housing_element"):
        BuildOptions(housing_element="shell")


@pytest.fixture(scope="module")
def rolling_housed():
    return dataclasses.replace(dm.examples.ev_two_stage(rolling=True), housing_model="ev_two_stage")


def test_rolling_bearings_on_the_flexible_housing_balance_it(rolling_housed):
    """Load- and speed-dependent bearing laws between journal and bore node: the static
    Newton iteration carries each law's reaction to both (their relative motion), so the
    housing coordinates solve K_h q = sum R_b^T f_b with the laws' loads (as for constant
    laws above), the coupled series housing has the same statics, and the loads differ from
    the rigid housing's (the bores move). The laws' loads are in the model frame (not a
    connector's rotated one); the Newton iteration loads rotations through G(theta)^T, as
    Exudyn does, a second-order difference at the bores' rotations of up to 0.5 mrad
    (measured 1.2e-4 of the largest coordinate)."""
    model = build(rolling_housed, options=BuildOptions(housing="flexible"))
    static = model.solve_static()
    housing = model.registry.housing.housing
    q = housing_coordinates(model, static.coordinates)
    f = np.zeros(housing.n_coordinates)
    for name, load in static.bearing_loads.items():
        bearing = model.box.bearings[name]
        bore = housing.bores[bearing.bore_name]
        force, moment = model.frame.to_housing(load[:3]), model.frame.to_housing(load[3:])
        r = np.subtract(model.box.shafts[bearing.shaft].point(bearing.position), bore.position)
        f += bore.rows.T @ np.concatenate([force, moment + np.cross(r, force)])
    expected = np.linalg.solve(housing.stiffness, f)
    assert np.abs(q - expected).max() < 1e-3 * np.abs(expected).max()
    series = dm.static(rolling_housed, options=BuildOptions(housing="series"))
    rigid = dm.static(rolling_housed)
    for name, load in dm.static(rolling_housed, options=BuildOptions(housing="flexible")
                                ).bearings.items():
        assert series.bearings[name].force == pytest.approx(load.force, rel=1e-6, abs=1e-3)
    assert not np.allclose(rigid.bearings["B2"].force, series.bearings["B2"].force, rtol=0.01)


def test_rolling_bearings_on_the_flexible_housing_run_about_their_statics(rolling_housed):
    """A run with the native bearing forms on the flexible housing keeps the static loads on
    average, and the linear analyses take the same model (modes below the rigid housing's)."""
    run = dm.simulate(rolling_housed, duration=0.01, step=2e-5, discard=0.004, housing="flexible",
                      progress=False)
    static = dm.static(rolling_housed, options=BuildOptions(housing="flexible"))
    for name, load in static.bearings.items():
        mean = np.array([run.mean(f"{name}.force.{a}") for a in "xyz"])
        assert np.linalg.norm(mean - load.force) < 0.01 * np.linalg.norm(load.force), name
    flexible = dm.modal(rolling_housed, options=BuildOptions(housing="flexible"))
    assert flexible.frequencies[0] < dm.modal(rolling_housed).frequencies[0]
