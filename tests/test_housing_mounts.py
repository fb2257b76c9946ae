"""A flexible housing on elastic mounts: the component, the model file, the Exudyn items.

References: a very stiff housing on soft mounts against the closed-form rigid body on
springs (eigenvalues of M^-1 K, M from the FE mass properties stored at the reduction,
K = sum G^T K_f G from the mount stiffness); stiff mounts against the grounded housing
(the difference scales with the mount compliance); the static balance of the housing
(Newton-Euler: mount loads = bearing loads on the housing); the constant-matrix element
against Exudyn's FFRF body with the full inertia terms (the same linearization).
"""

import dataclasses
import json

import numpy as np
import pytest
import scipy.linalg as la

import drivetrain_mbs as dm
import housing_models as hm
from drivetrain_mbs import HousingMounts, ModelError, Mount
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.frame import ModelFrame
from drivetrain_mbs.exudyn_model.housing_mounts import add_mounted_housing, mount_loads
from drivetrain_mbs.exudyn_model.settings import solver_settings
from housing_models.storage import _checksum, housing_arrays

TRANSIENT = dict(mesh_model="nonlinear", input_boundary="torque", output_boundary="speed")
SOFT = HousingMounts(Mount((2e6, 4e6, 2e6), rotational_stiffness=50.0, damping=300.0),
                     {"foot_2": Mount(3e6, rotational_stiffness=200.0, damping=300.0)})


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


@pytest.fixture(scope="module")
def mounted(vehicle):
    return dataclasses.replace(vehicle, housing_mounts=SOFT)


# ----------------------------------------------------------------------- the component
def test_mount_values_are_checked():
    assert Mount(1e6).stiffness == (1e6, 1e6, 1e6)
    assert Mount([1e6, 2e6, 3e6], damping=[1.0, 2.0, 3.0]).damping == (1.0, 2.0, 3.0)
    with pytest.raises(ModelError, match=r"^stiffness: must be >= 0 N/m"):
        Mount(-1e6)
    with pytest.raises(ModelError, match=r"rotational_damping\[1\]: must be >= 0 N m s/rad"):
        Mount(1e6, rotational_damping=(0.0, -1.0, 0.0))
    with pytest.raises(ModelError, match="damping: must be one number or three"):
        Mount(1e6, damping=(1.0, 2.0))
    with pytest.raises(ModelError, match="stiffness: 2e-05 N/m is outside the plausible range"):
        Mount(2e-5)
    with pytest.raises(ModelError, match="default: give a default mount or a mount per foot"):
        HousingMounts()
    with pytest.raises(ModelError, match="feet.foot_1: must be a Mount"):
        HousingMounts(feet={"foot_1": 1e6})
    with pytest.raises(ModelError, match="feet: invalid name"):
        HousingMounts(feet={"foot 1": Mount(1e6)})


def test_gearbox_checks_the_mounts_against_its_housing(vehicle, tmp_path):
    with pytest.raises(ModelError, match="housing_mounts.feet.foot_9: the housing has no foot "
                                         "'foot_9' \\(feet: foot_1, foot_2, foot_3, foot_4\\)"):
        dataclasses.replace(vehicle, housing_mounts=HousingMounts(feet={"foot_9": Mount(1e6)}))
    with pytest.raises(ModelError, match="housing_mounts: mounts need a housing_model"):
        dataclasses.replace(vehicle, housing_model=None, housing="rigid", housing_mounts=SOFT)
    with pytest.raises(ModelError, match="housing_mounts.default: the mounts leave the housing "
                                         "free to move"):
        dataclasses.replace(vehicle, housing_mounts=HousingMounts(Mount((1e6, 1e6, 0.0))))
    with pytest.raises(ModelError, match="housing_mounts: must be a HousingMounts"):
        dataclasses.replace(vehicle, housing_mounts=Mount(1e6))
    # a housing file of schema 1 has no floating terms
    housing = hm.catalog.load("vehicle_3axis")
    arrays, header = housing_arrays(dataclasses.replace(housing, floating=None))
    header.pop("floating")
    header["schema_version"] = 1
    header["checksum"] = _checksum(arrays, header)
    old = tmp_path / "old.npz"
    np.savez_compressed(old, **arrays, header_json=np.frombuffer(
        json.dumps(header, sort_keys=True).encode(), np.uint8))
    grounded = dataclasses.replace(vehicle, housing_model=str(old))
    with pytest.raises(ModelError, match="housing_mounts: housing .* has no rigid-body inertia"):
        dataclasses.replace(grounded, housing_mounts=SOFT)


def test_mounts_round_trip_through_the_model_file(mounted, tmp_path):
    path = tmp_path / "mounted.toml"
    mounted.save(path)
    text = path.read_text()
    assert "[housing_mounts.default]" in text and "[housing_mounts.feet.foot_2]" in text
    assert dm.Gearbox.load(path) == mounted
    bad = text.replace("[housing_mounts.feet.foot_2]", "[housing_mounts.feet.foot_7]")
    path.write_text(bad)
    with pytest.raises(ModelError, match="housing_mounts.feet.foot_7: the housing has no foot"):
        dm.Gearbox.load(path)
    path.write_text(text.replace("rotational_stiffness = [200.0, 200.0, 200.0]",
                                 "rotational_stiffness = [200.0, -1.0, 200.0]"))
    with pytest.raises(ModelError, match=r"housing_mounts.feet.foot_2.rotational_stiffness\[1\]"):
        dm.Gearbox.load(path)
    path.write_text(text.replace("[housing_mounts.default]", "[housing_mounts.defaults]"))
    with pytest.raises(ModelError, match="housing_mounts.defaults: unknown key"):
        dm.Gearbox.load(path)


# ----------------------------------------------------------------------- rigid body on springs
def _housing_alone(housing, mounts, element):
    """The housing on its mounts in an Exudyn system of its own; its linearized M and K."""
    import exudyn as exu
    from drivetrain_mbs.exudyn_model.ground import Ground
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = Ground(mbs)
    seats = {n: (None, np.asarray(b.position)) for n, b in housing.bores.items()}
    add_mounted_housing(mbs, ground, housing, mounts, ModelFrame(np.eye(3)), seats,
                        BuildOptions(housing_element=element))
    mbs.Assemble()
    m, k = exu.ComputeLinearizedSystem(mbs, solver_settings(0),
                                       projectIntoConstraintNullspace=False)[:2]
    return np.asarray(m), np.asarray(k)


def _frequencies(m, k):
    w2 = np.sort(la.eigvals(k, m).real)
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


@pytest.mark.parametrize("element", ["matrix", "ffrf"])
def test_stiff_housing_on_soft_mounts_is_a_rigid_body_on_springs(element):
    """Vehicle housing 1e6 times stiffer (first elastic mode ~1.2 MHz) on soft, anisotropic
    mounts: the six lowest frequencies of the Exudyn model equal those of a rigid body on
    springs, eig(K, M) with M the housing's FE mass, centre of mass and inertia (stored at
    the reduction from the FE model) and K = sum_f G_f^T K_f G_f written out here, to 1e-6
    (the neglected elastic coupling is of order (f_mount / f_elastic)^2 ~ 1e-8)."""
    housing = hm.catalog.load("vehicle_3axis").truncated(20)
    stiff = dataclasses.replace(housing, stiffness=housing.stiffness * 1e6)
    meta = housing.metadata
    mass, c, inertia = meta["total_mass"], np.array(meta["center_of_mass"]), \
        np.array(meta["inertia_about_origin"])
    skew = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    m_rigid = np.block([[mass * np.eye(3), -mass * skew], [mass * skew, inertia]])
    k_rigid = np.zeros((6, 6))
    for name, foot in housing.feet.items():
        mount = SOFT.mount_for(name)
        p = np.array(foot.position)
        arm = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
        g = np.block([[np.eye(3), -arm], [np.zeros((3, 3)), np.eye(3)]])
        k_rigid += g.T @ np.diag(mount.stiffness + mount.rotational_stiffness) @ g
    expected = _frequencies(m_rigid, k_rigid)
    assert 10.0 < expected[0] and expected[-1] < 300.0
    found = _frequencies(*_housing_alone(stiff, SOFT, element))
    assert found[:6] == pytest.approx(expected, rel=1e-6)
    assert found[6] > 1e5


def test_both_items_give_the_free_housings_frequencies():
    """The housing on very soft mounts (1 N/m): the elastic frequencies of both Exudyn items
    are the free-free frequencies of the floating reduced model, to 1e-6."""
    housing = hm.catalog.load("vehicle_3axis").truncated(20)
    free = housing.free_frequencies(14)
    for element in ("matrix", "ffrf"):
        found = _frequencies(*_housing_alone(housing, HousingMounts(Mount(1.0)), element))
        assert np.all(found[:6] < 1.0)
        assert found[6:14] == pytest.approx(free[6:], rel=1e-6), element


# ----------------------------------------------------------------------- statics
@pytest.mark.parametrize("element", ["matrix", "ffrf"])
def test_stiff_mounts_recover_the_grounded_statics(vehicle, element):
    """Mounts of 1e12 N/m and 1e9 N m/rad: bearing loads within 1e-7 and gear displacements
    within 1e-4 of the grounded housing (measured 2e-9 and 9e-6; the difference scales
    with the mount compliance: 100 times softer mounts give 2e-7 and 9e-4)."""
    stiff = dataclasses.replace(vehicle, housing_mounts=HousingMounts(
        Mount(1e12, rotational_stiffness=1e9)))
    options = BuildOptions(housing="flexible", housing_modes=40, housing_element=element)
    grounded, on_mounts = (dm.static(b, options=options) for b in (vehicle, stiff))
    for name, load in grounded.bearings.items():
        assert on_mounts.bearings[name].force == pytest.approx(
            load.force, abs=1e-7 * np.abs(load.force).max()), name
    for name, gear in grounded.gears.items():
        assert on_mounts.gears[name].displacement == pytest.approx(
            gear.displacement, abs=1e-4 * np.abs(gear.displacement).max()), name
    assert not grounded.mounts and set(on_mounts.mounts) == {"foot_1", "foot_2", "foot_3",
                                                             "foot_4"}


def _bearing_loads_on_housing(model, static):
    """Bearing forces and moments about the origin on the housing, in the model frame: the
    connector loads (in the frame of their housing-side marker) turned by its rotation.
    Arms: the reference (linear element) or the current marker positions (FFRF body)."""
    import exudyn as exu
    out = exu.OutputVariableType
    force, reference, current = np.zeros(3), np.zeros(3), np.zeros(3)
    for name, part in model.registry.bearings.items():
        marker = part.extra["ground_marker"]
        turn = np.asarray(model.mbs.GetMarkerOutput(marker, out.RotationMatrix)).reshape(3, 3)
        f, m = turn @ static.bearing_loads[name][:3], turn @ static.bearing_loads[name][3:]
        force += f
        reference += np.cross(part.station.point, f) + m
        current += np.cross(model.mbs.GetMarkerOutput(marker, out.Position), f) + m
    return force, reference, current


@pytest.mark.parametrize("element", ["matrix", "ffrf"])
def test_mounted_statics_balance(mounted, element):
    """Newton-Euler for the housing: sum of mount loads = sum of bearing loads on the housing.
    Forces to 1e-9 of the largest bearing load for both items; moments about the origin:
    exactly (1e-9) in the current geometry for the FFRF body, with the reference arms
    within 1e-4 for the linear element (measured 4e-5: its rotations are small Tait-Bryan
    angles, the housing rolls 1.1 mrad here)."""
    import exudyn as exu
    model = build(mounted, options=BuildOptions(housing="flexible", housing_modes=40,
                                                housing_element=element))
    static = model.solve_static()
    loads = mount_loads(model)
    entry = model.registry.housing
    force, reference, current = _bearing_loads_on_housing(model, static)
    scale = max(np.abs(v[:3]).max() for v in static.bearing_loads.values())
    f_mounts = model.frame.to_model(sum(v[:3] for v in loads.values()))
    assert f_mounts == pytest.approx(force, abs=1e-9 * scale)
    moment = sum(np.cross(entry.feet[n], v[:3]) + v[3:] for n, v in loads.items())
    moment = model.frame.to_model(moment)
    if element == "matrix":
        assert moment == pytest.approx(reference, abs=1e-4 * np.abs(reference).max())
    else:
        out = exu.OutputVariableType
        at_feet = np.zeros(3)
        for name, connector in entry.mounts.items():
            foot = model.mbs.GetObject(connector)["markerNumbers"][1]
            f = model.mbs.GetObjectOutput(connector, out.ForceLocal)
            at_feet += np.cross(model.mbs.GetMarkerOutput(foot, out.Position), f) + \
                model.mbs.GetObjectOutput(connector, out.TorqueLocal)
        assert at_feet == pytest.approx(current, abs=1e-9 * scale)
    assert np.abs(moment).max() > 100.0          # the torque reaction goes through the mounts


def test_matrix_and_ffrf_items_have_the_same_eigenfrequencies(mounted):
    """The whole vehicle gearbox on mounts, linearized at its static state
    (exudyn.ComputeLinearizedSystem, drive torsion held): the 40 lowest frequencies of the
    constant-matrix element and of the FFRF body with full inertia terms agree to 1e-6
    (measured 1e-8: the element is the FFRF body's linearization about the frame at rest)."""
    import exudyn as exu
    found = {}
    for element in ("matrix", "ffrf"):
        model = build(mounted, options=BuildOptions(housing="flexible", housing_modes=40,
                                                    housing_element=element))
        model.solve_static()
        model.set_phase("dynamic")
        m, k = exu.ComputeLinearizedSystem(model.mbs, solver_settings(model.n_coordinates),
                                           projectIntoConstraintNullspace=False)[:2]
        keep = np.setdiff1d(np.arange(len(m)), model.held_coordinates("dynamic"))
        found[element] = _frequencies(np.asarray(m)[np.ix_(keep, keep)],
                                      np.asarray(k)[np.ix_(keep, keep)])[:40]
    assert 20.0 < found["matrix"][0] < 200.0              # the housing's mount modes first
    assert found["ffrf"] == pytest.approx(found["matrix"], rel=1e-6)


# ----------------------------------------------------------------------- time integration
def test_runs_of_both_items_agree_and_stiff_mounts_recover_the_grounded_run(vehicle, mounted):
    """4 ms from the static state (nonlinear mesh laws, engine torque): the FFRF body and the
    constant-matrix element agree within 0.5 % of each signal's static value plus its
    dynamic range (measured: dynamic parts 6e-5 to 1e-3 of the range, static mount loads
    0.37 %). Both items share their linearization (previous test, 1e-6); they differ at
    second order in the housing's 1.1 mrad static roll, which the FFRF body rotates
    exactly and the linear element, like the shafts and bearings, to first order.
    Stiff mounts converge to the grounded run linearly in their compliance: 1e13 N/m
    within 1e-4 of each signal's largest value (measured 5e-7 to 3.4e-5), ten times the
    difference at 1e12 N/m (measured ratio 10.0); the housing's own damping is off here,
    since its 2 % modal damping belongs to the free-free modes on mounts and to the
    grounded modes without."""
    def run(box, element="matrix", damping=None):
        return dm.simulate(box, duration=0.004, step=2e-5, progress=False, damping=damping,
                           options=BuildOptions(housing="flexible", housing_modes=40,
                                                housing_element=element, **TRANSIENT))
    matrix, ffrf = run(mounted), run(mounted, "ffrf")
    undamped = dm.DampingSpec(housing=False)
    grounded = run(vehicle, damping=undamped)
    names = ("A-B.force", "B5.force.x", "A.bending_acceleration", "E.speed_fluctuation",
             "housing:top_middle.acceleration", "mount:foot_1.force.y", "mount:foot_3.force.x")
    for name in names:
        a, b = matrix.signals[name], ffrf.signals[name]
        assert np.abs(a - b).max() <= 5e-3 * (abs(a[0]) + np.ptp(a)), name
    stiff = {k: run(dataclasses.replace(vehicle, housing_mounts=HousingMounts(
        Mount(k, rotational_stiffness=k * 1e-3))), damping=undamped) for k in (1e12, 1e13)}
    for name in names[:5]:
        a = grounded.signals[name]
        d12, d13 = (np.abs(a - stiff[k].signals[name]).max() / np.abs(a).max() for k in stiff)
        assert d13 <= 1e-4 and d12 / d13 == pytest.approx(10.0, rel=0.1), name
    assert matrix.info["housing_mounts"] and not grounded.info["housing_mounts"]
    assert not any(n.startswith("mount:") for n in grounded.signals)


@pytest.fixture(scope="module")
def mounted_run(mounted):
    return dm.simulate(mounted, duration=0.1, step=2e-5, discard=0.04, housing="flexible",
                       progress=False)


def test_mount_forces_are_signals_that_keep_the_static_loads(mounted, mounted_run):
    """mount:<foot>.force.x|y|z in N, the load on the mount: their mean over the last 60 ms
    equals the static mount load within 2 % of its magnitude, and the engine order shows
    (within one FFT line)."""
    run = mounted_run
    static = dm.static(mounted, options=BuildOptions(housing="flexible"))
    for foot, load in static.mounts.items():
        names = [f"mount:{foot}.force.{a}" for a in "xyz"]
        assert all(run.units[n] == "N" for n in names)
        mean = np.array([run.mean(n) for n in names])
        assert np.linalg.norm(mean - load.force) < 0.02 * np.linalg.norm(load.force), foot
    spectrum = run.spectrum("mount:foot_1.force.y")
    f, _ = spectrum.peak(200.0, spectrum.resolution)
    assert f == pytest.approx(200.0, abs=spectrum.resolution)


def test_mount_errors(vehicle, mounted):
    with pytest.raises(ModelError, match="housing_mounts: the model's housing is not on mounts"):
        mount_loads(build(vehicle, options=BuildOptions(housing="flexible")))
    # rigid and series couplings keep the housing grounded: no mount signals
    static = dm.static(mounted, options=BuildOptions(housing="series"))
    assert not static.mounts


def test_time_and_frequency_domain_agree_on_mounts():
    """The EV gearbox on mounts (2e6 N/m, 300 N s/m), linear model at its nominal speed
    (constant mesh stiffness, transmission-error harmonics, the same damping): the linear
    analyses take the mounted housing (its lowest modes are the mount modes), and the
    steady state of a run equals the forced response: dynamic mesh forces within 2 %
    (measured 0.6 and 0.9 %) and the mean ERP(t), which includes the housing's rigid
    motion, the frequency-domain ERP within 3 % (measured 1.4 %; grounded: 0.4 %,
    tests/test_nvh.py)."""
    import math

    from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
    from drivetrain_mbs.units import rpm
    box = dataclasses.replace(dm.examples.ev_two_stage(),
                              housing_mounts=HousingMounts(Mount(2e6, damping=300.0)))
    flexible = BuildOptions(housing="flexible")
    assert dm.modal(box, options=flexible).frequencies[0] < 60.0
    speed, c = 2742 * rpm, 1500.0
    spec = dm.DampingSpec(shaft=0.0, mesh=c, bearing="D4")
    fr = dm.forced_response(box, speeds=[speed], harmonics=2, damping=spec, options=flexible)
    registry = fr.linearization.model.registry
    laws = {}
    for name in box.meshes:
        sources = [s for s in fr.sources if s.mesh == name]
        laws[name] = MeshLaw(stiffness=registry.meshes[name].stiffness, damping=c,
                             mesh_frequency=sources[0].factor * speed,
                             ste_harmonics=tuple(s.excitation for s in sources))
    run = dm.simulate(box, dm.OperatingPoint(speed, box.operating.input_torque), duration=0.2,
                      step=1e-5, discard=0.1, damping=spec, progress=False,
                      options=BuildOptions(housing="flexible", mesh_model="nonlinear",
                                           mesh_laws=laws))
    for name in box.meshes:
        j = [s.mesh for s in fr.sources].index(name)
        f = fr.sources[j].factor * speed / (2 * math.pi)
        assert abs(run.harmonic(f"{name}.force", f)) == pytest.approx(
            abs(fr.mesh_force[name][0, j]), rel=0.02), name
    assert dm.erp_history(run).mean == pytest.approx(dm.erp_spectrum(fr).summed[0], rel=0.03)
