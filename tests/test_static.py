"""Static load analysis against hand calculations and equilibrium.

Hand formulas: spur pair bearing loads F_t/2 and F_r/2 = F_t tan(alpha_w)/2 for a gear
centred between two bearings; gear deflection of a simply supported Timoshenko shaft
under a central load, F L^3/(48 E I) + F L/(4 kappa G A), plus the support compliance
F/(2 k) (Roark's Formulas, 8th ed., Table 8.1 case 1e, and Timoshenko shear term).
"""

import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import deg, mm, rpm
from test_gearbox import single_stage


def test_spur_pair_bearing_loads_and_mesh_force():
    box = single_stage()
    result = dm.static(box, dm.OperatingPoint(1000 * rpm, 100.0))
    pair = box.meshes["G1-G2"]
    f_t = 100.0 / (box.gears["G1"].reference_diameter / 2)
    f_r = f_t * math.tan(pair.working_pressure_angle)
    for name in ("B1", "B2", "B3", "B4"):
        load = result.bearings[name]
        assert load.radial == pytest.approx(math.hypot(f_t, f_r) / 2, rel=2e-3)
        assert abs(load.axial) < 1e-6 * load.radial
    mesh = result.meshes["G1-G2"]
    assert mesh.force == pytest.approx(mesh.nominal_force, rel=1e-9)
    assert mesh.deflection == pytest.approx(mesh.force / mesh.stiffness)
    assert mesh.misalignment < 1e-9  # symmetric layout: no tilt in the plane of action


def test_gear_deflection_matches_beam_theory():
    box = single_stage()
    result = dm.static(box, dm.OperatingPoint(0.0, 100.0),
                       options=dm.BuildOptions(max_element_length=0.005))
    gear = box.gears["G1"]
    shaft = box.shafts["in"]
    seg = shaft.segments[0]
    force = result.meshes["G1-G2"].force
    e, g = shaft.material.youngs_modulus, shaft.material.shear_modulus
    span = 0.08  # bearings at 10 and 90 mm, gear in the middle
    kappa = seg.shear_coefficient(shaft.material.poissons_ratio)
    beam = force * span ** 3 / (48 * e * seg.second_moment) + force * span / (4 * kappa * g * seg.area)
    support = force / (2 * 2e8)
    u = np.linalg.norm(result.gears["G1"].displacement)
    assert u == pytest.approx(beam + support, rel=2e-3)


def test_ev_equilibrium_of_every_shaft():
    """Sum of bearing forces on a shaft = sum of the mesh forces its gears receive."""
    box = dm.examples.ev_two_stage()
    result = dm.static(box)
    state = box.operating_state()
    for shaft in box.shafts:
        bearing_sum = sum(result.bearings[b].force for b, brg in box.bearings.items()
                          if brg.shaft == shaft)
        mesh_sum = np.zeros(3)
        for name, pair in box.meshes.items():
            f = result.meshes[name].force * state.meshes[name].line_of_action  # on gear B
            if pair.gear_b.shaft == shaft:
                mesh_sum += f
            if pair.gear_a.shaft == shaft:
                mesh_sum -= f
        assert bearing_sum == pytest.approx(mesh_sum, abs=1e-6 * np.linalg.norm(mesh_sum))


def _shaft_moments(model, solution, result, coordinate_moments=False) -> dict:
    """Per shaft (moment sum about its origin, largest single moment), housing frame (N m)."""
    from drivetrain_mbs.exudyn_model.bearing_state import tait_bryan_g
    box, q = model.box, solution.coordinates
    state = box.operating_state(model.operating)

    def second_order(station, tau):  # (G(theta)^T - I) tau of a moment on a station
        g = tait_bryan_g(model.station_coordinates(station, q)[3:])
        tau = model.frame.to_model(tau)
        return model.frame.to_housing(g.T @ tau - tau)

    out = {}
    for name, shaft in box.shafts.items():
        origin, axis = np.array(shaft.point(0.0)), np.array(shaft.axis)
        terms, extra = [], np.zeros(3)
        for b, brg in box.bearings.items():
            if brg.shaft == name:  # the bearing's reaction on the shaft, at its station
                load = result.bearings[b]
                terms += [-np.cross(np.array(shaft.point(brg.position)) - origin, load.force),
                          -load.moment]
                extra += second_order(model.registry.bearings[b].station, -load.moment)
        for m, pair in box.meshes.items():
            f = result.meshes[m].force * state.meshes[m].line_of_action  # on gear B
            arm = state.meshes[m].pitch_point - origin
            terms += [sign * np.cross(arm, f)
                      for gear, sign in ((pair.gear_a, -1), (pair.gear_b, 1)) if gear.shaft == name]
        drives = {box.input_shaft: ("input", box.operating.input_torque),
                  box.output_shaft: ("output", -state.shaft_torque[box.output_shaft])}
        if name in drives:
            role, torque = drives[name]
            terms.append(torque * axis)  # motor torque (held input) or load torque (output)
            if model.drive_torques("static")[role]:  # applied as a load, not a held coordinate
                extra += second_order(model.registry.drives[role].station, torque * axis)
        total = np.sum(terms, axis=0) + (extra if coordinate_moments else 0.0)
        out[name] = total, max(np.linalg.norm(t) for t in terms)
    return out


@pytest.mark.parametrize("rolling", [False, True])
def test_ev_moment_equilibrium_of_every_shaft(rolling):
    """Moments about each shaft's origin (Newton-Euler statics of the shaft as a free body):
    bearing reactions -F_b at the bearing stations and -M_b, mesh forces -/+F n at the
    pitch points (mid-face, where the mesh element acts), the motor torque T_in on the
    input (held in torsion) and the load torque -T_out on the output sum to zero.

    The helical meshes tilt the shafts, and Exudyn loads a node's Tait-Bryan rotation
    coordinates with G(theta)^T tau, not tau, so the sum with undeformed arms leaves the
    second-order terms (G^T - I) tau: T_out sin(theta_y) = 2,853 N m x 2.7e-5 rad =
    0.076 N m at the output drive and, with the rolling laws, also the bearing moments (up
    to 184 N m) times the windup (up to 2.4e-3 rad): 0.24 N m on the output shaft, 5.9e-5
    of its largest moment (4,067 N m). Tolerance 1e-4 of the largest moment; with the
    (G^T - I) tau terms added the sum vanishes to 1e-9 of it (measured 1e-12).
    Forces: test_ev_equilibrium_of_every_shaft, test_hertzian_bearing_laws_reach_equilibrium.
    """
    from drivetrain_mbs.analyses.static import static_result
    box = dm.examples.ev_two_stage(rolling=rolling)
    model = dm.exudyn_model.build(box)
    solution = model.solve_static()
    result = static_result(model, solution)
    for name, (total, scale) in _shaft_moments(model, solution, result).items():
        assert np.linalg.norm(total) < 1e-4 * scale, name
    for name, (total, scale) in _shaft_moments(model, solution, result, True).items():
        assert np.linalg.norm(total) < 1e-9 * scale, name


def test_ev_helical_axial_loads():
    """Axial bearing load of each shaft = the axial components of its mesh forces."""
    box = dm.examples.ev_two_stage()
    result = dm.static(box)
    f12 = result.meshes["G1-G2"].force
    beta_b = box.meshes["G1-G2"].base_helix_angle
    axial_input = sum(result.bearings[b].axial for b in ("B1", "B2", "B3", "B4"))
    assert abs(axial_input) == pytest.approx(f12 * math.sin(beta_b), rel=1e-6)
    for load in result.bearings.values():
        assert load.stiffness.shape == (5, 5) and load.stiffness[0, 0] > 0


def test_static_plot():
    result = dm.static(dm.examples.vehicle_3axis())
    fig = result.plot()
    assert len(fig.axes[0].lines) == 3


@pytest.fixture(scope="module")
def ev_rolling_static():
    return dm.static(dm.examples.ev_two_stage(rolling=True))


def test_hertzian_bearing_laws_reach_equilibrium(ev_rolling_static):
    """Rolling-element laws (zero stiffness at zero load, clearances): the Newton iteration with
    the exact laws balances every shaft, and each bearing's load is its law's reaction."""
    box = dm.examples.ev_two_stage(rolling=True)
    result = ev_rolling_static
    state = box.operating_state()
    for shaft in box.shafts:
        bearing_sum = sum(result.bearings[b].force for b, brg in box.bearings.items()
                          if brg.shaft == shaft)
        mesh_sum = np.zeros(3)
        for name, pair in box.meshes.items():
            f = result.meshes[name].force * state.meshes[name].line_of_action
            mesh_sum += f if pair.gear_b.shaft == shaft else 0.0
            mesh_sum -= f if pair.gear_a.shaft == shaft else 0.0
        assert np.linalg.norm(bearing_sum - mesh_sum) < 1e-3 * np.linalg.norm(mesh_sum)
    for name, load in result.bearings.items():
        assert np.isfinite(load.radial) and load.radial < 50e3
        assert np.all(np.linalg.eigvalsh(load.stiffness[:3, :3] + load.stiffness[:3, :3].T) > -1e-6)


def test_hertzian_laws_tangent_is_used_in_the_modes(ev_rolling_static):
    modes = dm.modal(dm.examples.ev_two_stage(rolling=True))
    assert modes.kinds[0] == "axial" and 200 < modes.frequencies[0] < 800
