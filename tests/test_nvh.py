"""Housing noise: equivalent radiated power (ERP) in the frequency and time domains.

References: ERP = f_RLF / 2 rho c sum A v^2 (the damping article's eq. 3): a plate of
patches vibrating in phase with normal velocity amplitude v radiates 1/2 rho c A v^2
(plane-wave radiation, e.g. Fahy & Gardonio, Sound and Structural Vibration, 2nd ed.,
Sec. 3.2, with the radiation efficiency 1); decibels re 1e-12 W by hand. The housing
alone under bearing forces is checked against the housing's own bore compliance
(`ReducedHousing.bore_compliance`, a separate solve), the time domain against the
frequency domain of the same linear model.
"""

import math
import types

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions
from drivetrain_mbs.exudyn_model.mesh_law import MeshLaw
from drivetrain_mbs.units import rpm

FLEXIBLE = BuildOptions(housing="flexible")


def test_erp_of_a_plate_vibrating_in_phase():
    rng = np.random.default_rng(0)
    areas = rng.uniform(1e-4, 4e-4, size=50)
    v = 2e-3
    assert dm.erp(areas, np.full(50, v)) == pytest.approx(0.5 * 1.204 * 343.0 * areas.sum() * v * v)
    assert dm.erp(areas, np.full(50, 1j * v), rho=1.0, c=340.0, loss_factor=0.5) == \
        pytest.approx(0.25 * 340.0 * areas.sum() * v * v)
    normals = np.tile([0.0, 0.0, 1.0], (50, 1))
    per_patch = dm.surface_erp(areas, normals, np.tile([0.3 * v, 0.0, v], (50, 1)))
    assert per_patch.sum() == pytest.approx(dm.erp(areas, np.full(50, v)))


def test_tangential_rigid_motion_radiates_nothing():
    """A rigid translation along x: faces whose normals are perpendicular to x give zero
    ERP, faces normal to x radiate 1/2 rho c A v^2."""
    housing = dm.examples.ev_two_stage()  # its catalog housing carries the patches
    import housing_models as hm
    patches = hm.catalog.load(housing.housing_model).patches
    v = np.tile([1e-3, 0.0, 0.0], (len(patches.areas), 1))
    per_patch = dm.surface_erp(patches.areas, patches.normals, v)
    side = np.abs(patches.normals[:, 0]) < 1e-9
    assert side.sum() > 10 and np.all(per_patch[side] == 0.0)
    facing = np.abs(np.abs(patches.normals[:, 0]) - 1.0) < 1e-9
    assert per_patch[facing].sum() == pytest.approx(dm.erp(patches.areas[facing],
                                                           np.full(facing.sum(), 1e-3)))


def test_rigid_translation_of_the_free_housing_radiates_only_from_faces_normal_to_it():
    """The same check through the housing's own kinematics. The free EV catalog housing
    (`ReducedHousing.floating_housing`, 12 modes): the null-space vector of its stiffness
    whose frame motion is a unit translation along x moves every bore by that translation
    and has the kinetic energy of the whole mass moving at unit speed (w^T M w = m, the
    FE mass stored at the reduction). Taken as a harmonic housing response of amplitude X
    at f through `erp_spectrum` (normal velocity i omega N q, N the patch normal rows): the
    patches whose normals are perpendicular to x (|n_x| < 1e-9, faces normal to y or z)
    radiate nothing, below 1e-12 of the x-facing patches (measured 2e-18: the patch rows
    are kept in single precision), and each x-facing patch (|n_x| = 1) radiates
    1/2 rho c A (omega X)^2, eq. 3 with the velocity amplitude (rel 1e-6, measured 6e-8).
    Moving at a constant velocity V through `erp_history` (the instantaneous plane-wave
    power): rho c A V^2 per x-facing patch, zero on the others."""
    import scipy.linalg as la

    import housing_models as hm
    free = hm.catalog.load("ev_two_stage").truncated(12).floating_housing()
    frame = slice(free.coordinate_names().index("frame.ux"),
                  free.coordinate_names().index("frame.rz") + 1)
    rigid = la.null_space(free.stiffness)
    assert rigid.shape[1] == 6
    w = rigid @ np.linalg.solve(rigid[frame], [1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    for name in free.bores:
        assert w[free.bore_slice(name)] == pytest.approx([1, 0, 0, 0, 0, 0], abs=1e-9), name
    assert w @ free.mass @ w == pytest.approx(free.metadata["total_mass"], rel=1e-9)

    X, f = 2e-6, 800.0
    response = types.SimpleNamespace(
        housing_response=(X * w).astype(complex)[None, None, :], housing=free,
        speeds=np.array([3000 * rpm]), sources=[types.SimpleNamespace(name="h1")],
        excitation_frequencies=lambda: np.array([[f]]))
    every = dm.Region(exterior_only=False)
    spectrum = dm.erp_spectrum(response, region=every)
    normals, areas = free.patches.normals[spectrum.patches], free.patches.areas[spectrum.patches]
    side = np.abs(normals[:, 0]) < 1e-9
    facing = np.abs(np.abs(normals[:, 0]) - 1.0) < 1e-9
    assert side.sum() > 100 and facing.sum() > 50
    assert np.all(np.abs(normals[side][:, 1:]).max(axis=1) > 1 - 1e-9)  # along y or z
    per_patch = spectrum.per_patch[0, 0]
    v = 2 * math.pi * f * X
    assert per_patch[facing] == pytest.approx(0.5 * 1.204 * 343.0 * areas[facing] * v * v,
                                              rel=1e-6)
    assert per_patch[side].sum() < 1e-12 * per_patch[facing].sum()

    V = 1e-3
    run = types.SimpleNamespace(time=np.linspace(0.0, 1e-3, 4), info={},
                                housing_velocity=np.tile(V * w, (4, 1)))
    history = dm.erp_history(run, housing=free, region=every)
    instant = history.field_at(5e-4).values[history.patches]
    assert instant[facing] == pytest.approx(1.204 * 343.0 * areas[facing] * V * V, rel=1e-6)
    assert instant[side].sum() < 1e-12 * instant[facing].sum()


def test_decibels_by_hand():
    assert dm.erp_db(1e-3) == pytest.approx(90.0)
    assert dm.erp_db(2e-12) == pytest.approx(10 * math.log10(2))   # 3.0103 dB
    assert dm.erp_db(1.0, reference=1e-3) == pytest.approx(30.0)
    assert dm.erp_db([1e-12, 1e-10]) == pytest.approx([0.0, 20.0])
    with pytest.raises(dm.ModelError, match="negative"):
        dm.erp_db(-1.0)
    with pytest.raises(dm.ModelError, match="one velocity per patch"):
        dm.erp([1.0, 1.0], [1.0])


def test_time_and_frequency_domain_erp_agree():
    """A linear model (constant mesh stiffness, transmission-error harmonics, the same
    damping) with the flexible housing at the EV's nominal speed: the mean ERP(t) of the
    steady state equals the frequency-domain ERP summed over the harmonics within 3 %
    (measured 0.4 % at 1e-5 s, 2.2 % at 2e-5 s)."""
    box = dm.examples.ev_two_stage()
    speed, c = 2742 * rpm, 1500.0
    spec = dm.DampingSpec(shaft=0.0, mesh=c, bearing="D4")
    fr = dm.forced_response(box, speeds=[speed], harmonics=2, damping=spec, options=FLEXIBLE)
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
    frequency = dm.erp_spectrum(fr)
    history = dm.erp_history(run)
    assert history.mean == pytest.approx(frequency.summed[0], rel=0.03)
    for name in box.meshes:  # the coupled model itself agrees (forced response vs run)
        j = [s.mesh for s in fr.sources].index(name)
        f = fr.sources[j].factor * speed / (2 * math.pi)
        assert abs(run.harmonic(f"{name}.force", f)) == pytest.approx(abs(fr.mesh_force[name][0, j]),
                                                                      rel=0.02)
    eq3 = dm.erp_history(run, convention="eq3")
    assert eq3.mean == pytest.approx(0.5 * history.mean)
    t_max, p_max = history.max_instant()
    assert p_max == pytest.approx(history.total.max())
    assert history.field_at().total == pytest.approx(p_max)
    assert len(history.plot().axes) == 1


@pytest.fixture(scope="module")
def ev_sweep():
    """Damped and undamped forced responses of the EV axle with its flexible housing."""
    box = dm.examples.ev_two_stage()
    speeds = np.linspace(1000, 6000, 60) * rpm
    damped = dm.forced_response(box, speeds=speeds, options=FLEXIBLE)
    undamped = dm.forced_response(box, speeds=speeds, options=FLEXIBLE,
                                  damping=dm.DampingSpec.none())
    return box, damped, undamped


def test_damping_lowers_the_erp_at_the_critical_speed(ev_sweep, tmp_path):
    box, damped, undamped = ev_sweep
    a = dm.erp_spectrum(damped, label="damped")
    b = dm.erp_spectrum(undamped, label="undamped")
    critical = b.peak_speed()
    i = int(np.argmin(np.abs(a.speeds - critical)))
    assert a.summed[i] < 0.5 * b.summed[i]
    assert np.all(a.db() <= b.db() + 1.0)  # damping never adds noise (1 dB of grid slack)
    field_b = b.field_at(critical)
    assert field_b.total == pytest.approx(b.summed[i])
    dens = field_b.density[field_b.patches]
    order = np.argsort(dens)[::-1]
    top = order[:len(order) // 10]
    assert field_b.values[field_b.patches][top].sum() > 0.3 * field_b.total  # it radiates locally
    import meshio
    mesh = meshio.read(field_b.to_vtu(tmp_path / "erp.vtu"))
    assert len(mesh.cell_data["erp_density_W_m2"][0]) == len(mesh.cells[0].data)
    assert np.nanmax(mesh.cell_data["erp_density_W_m2"][0]) > 0
    fig = a.plot(others=[b])
    assert len(fig.axes) == 1
    from drivetrain_mbs.plotting.erp_plots import plot_erp_fields
    assert len(plot_erp_fields([field_b, a.field_at(critical)]).axes) == 3


def test_housing_alone_under_bearing_forces_equals_the_bore_compliance(ev_sweep):
    """One bearing's force on the housing alone: the bore moves by its own compliance."""
    box, damped, _ = ev_sweep
    housing = damped.linearization.model.registry.housing.housing
    force = np.zeros((3, 1, 3), dtype=complex)
    force[:, 0] = [[100.0, -50j, 20.0], [0.0, 80.0, 0.0], [30.0, 30.0, -10j]]
    fake = types.SimpleNamespace(
        linearization=damped.linearization, speeds=np.array([1000, 3000, 5000]) * rpm,
        sources=[damped.sources[0]], bearing_force={"B5": force},
        excitation_frequencies=lambda: np.array([[500.0], [1500.0], [2500.0]]))
    result = dm.housing_response(fake)
    bearing = box.bearings["B5"]
    r = np.subtract(box.shafts[bearing.shaft].point(bearing.position),
                    housing.bores["B5"].position)
    for i, f in enumerate((500.0, 1500.0, 2500.0)):
        wrench = np.concatenate([force[i, 0], np.cross(r, force[i, 0])])
        expected = housing.bore_compliance("B5", f) @ wrench
        assert housing.bores["B5"].rows @ result.housing_response[i, 0] == pytest.approx(expected)
    spectrum = dm.erp_spectrum(result)
    assert spectrum.total.shape == (3, 1) and np.all(spectrum.total > 0)


def test_damping_article_route_converges_to_the_coupled_model_for_a_stiff_housing(tmp_path):
    """Bearing loads of the rigid-housing response applied to the housing alone (the
    damping article's procedure) against the coupled flexible model. The difference is
    the housing's feedback on the shafts, proportional to its compliance: with the
    housing 100 times stiffer they still differ by up to a factor 3 at single lines
    (the housing's radiating motion is a small residual of large, nearly balancing
    bearing loads), 10,000 times stiffer within 3 % (measured 2.9 %), so the error
    falls like the compliance. 5 % modal damping keeps resonances broad."""
    import dataclasses

    import housing_models as hm
    box = dm.examples.ev_two_stage()
    speeds = np.array([1500.0, 3000.0, 4500.0]) * rpm
    spec = dm.DampingSpec(modal_ratio=0.05)
    worst = {}
    for scale in (100.0, 1e4):
        stiff = hm.catalog.load(box.housing_model)
        stiff = dataclasses.replace(stiff, stiffness=scale * stiff.stiffness)
        stiff_box = dataclasses.replace(
            box, housing_model=str(stiff.save(tmp_path / f"stiff_{int(scale)}")))
        rigid = dm.forced_response(stiff_box, speeds=speeds, damping=spec)
        alone = dm.erp_spectrum(dm.housing_response(rigid))
        coupled = dm.erp_spectrum(dm.forced_response(stiff_box, speeds=speeds, damping=spec,
                                                     options=FLEXIBLE))
        worst[scale] = np.max(np.abs(np.log(alone.total / coupled.total)))
    assert worst[1e4] < math.log(1.03)
    assert worst[1e4] < worst[100.0] / 20


def test_regions_and_modes(ev_sweep):
    box, damped, _ = ev_sweep
    full = dm.erp_spectrum(damped)
    near = dm.Region.near_bearings(box, ["B7", "B8"], radius=0.08)
    part = dm.erp_spectrum(damped, region=near)
    assert 0 < len(part.patches) < len(full.patches)
    assert np.all(part.summed <= full.summed * (1 + 1e-12))
    housing = damped.linearization.model.registry.housing.housing
    same = dm.erp_spectrum(damped, modes=housing.n_modes)
    assert same.summed == pytest.approx(full.summed)
    assert not np.allclose(dm.erp_spectrum(damped, modes=0).summed, full.summed)
    boxed = dm.Region(lower=(-1, -1, -1), upper=(1, 1, 1), exterior_only=False)
    assert len(dm.erp_spectrum(damped, region=boxed).patches) == len(housing.patches.areas)
    with pytest.raises(dm.ModelError, match="no surface patch"):
        dm.erp_spectrum(damped, region=dm.Region(center=(5, 5, 5), radius=0.01))
    with pytest.raises(dm.ModelError, match="radius"):
        dm.Region(center=(0, 0, 0))
    with pytest.raises(dm.ModelError, match="modes"):
        dm.erp_spectrum(damped, modes=10_000)


def test_time_domain_regions_and_modes():
    """`erp_history` options on a short run of the EV with its flexible housing (0.01 s).
    ERP(t) is a sum over patches (eq. 3 of `nvh`, instantaneous): a region's ERP(t) equals,
    at every instant, the sum of the ERP its patches have in the whole housing's history
    (1e-10), so it is at most the whole housing's (the region near the output bearings
    peaks under half of it; measured 6 %); ``modes=k`` is the ERP of the same run with the
    velocities of the modes above k set to zero (1e-10): all modes give the full result,
    0 or 5 modes a different one (mean ERP below 0.8 of the full; measured 0.31, 0.50)."""
    import dataclasses
    box = dm.examples.ev_two_stage()
    run = dm.simulate(box, duration=0.01, step=5e-5, housing="flexible", progress=False)
    full = dm.erp_history(run)
    near = dm.Region.near_bearings(box, ["B7", "B8"], radius=0.08)
    part = dm.erp_history(run, region=near)
    assert 0 < len(part.patches) < len(full.patches)
    inside = np.searchsorted(full.patches, part.patches)
    assert np.array_equal(full.patches[inside], part.patches)
    areas = full.housing.patches.areas[part.patches]
    summed = full.factor * full.normal_velocity[:, inside] ** 2 @ areas
    assert part.total == pytest.approx(summed, rel=1e-10)
    assert np.all(part.total <= full.total * (1 + 1e-12))
    assert part.total.max() < 0.5 * full.total.max()
    housing = full.housing
    assert dm.erp_history(run, modes=housing.n_modes).total == pytest.approx(full.total, rel=1e-10)
    n_bore = 6 * len(housing.bores)
    for k in (0, 5):
        velocity = run.housing_velocity.copy()
        velocity[:, n_bore + k:] = 0.0
        fewer = dm.erp_history(run, modes=k)
        zeroed = dm.erp_history(dataclasses.replace(run, housing_velocity=velocity))
        assert fewer.total == pytest.approx(zeroed.total, rel=1e-10), k
        assert fewer.mean < 0.8 * full.mean, k


def test_errors_without_a_housing():
    rigid = dm.forced_response(dm.examples.ev_two_stage(), speeds=[3000 * rpm])
    with pytest.raises(dm.ModelError, match="flexible housing"):
        dm.erp_spectrum(rigid)
    run = dm.simulate(dm.examples.ev_two_stage(), duration=0.002, step=1e-4, progress=False)
    with pytest.raises(dm.ModelError, match="flexible housing"):
        dm.erp_history(run)
