"""`dm.linearize` / `Linearization`: the reduced matrices and the named output rows.

References
----------
- M is the kinetic-energy matrix (T = q'^T M q' / 2 > 0 for every motion), so symmetric
  positive definite; K of conservative elements is symmetric (Maxwell-Betti); the
  gyroscopic matrix is skew-symmetric (it does no work, q'^T G q' = 0), and for a rigid
  tilt of a whole shaft it couples the two tilts by Omega (J_p,shaft + sum J_p,gears),
  J_p,shaft = rho J L (Friswell, Penny, Garvey & Lees, "Dynamics of Rotating Machines",
  CUP 2010, Sect. 2.4 and 5.4).
- The input speed boundary holds the input torsion coordinate: it is not in `free`.
- Mesh row: the static mesh compression is F/k_0 with the rigid-body normal force
  F = T_A / (r_bA cos(beta_b)).
- Station rows, spur single stage (gear centred between bearings 80 mm apart, shaft
  held in torsion at x = 0): gear deflection F L^3/(48 E I) + F L/(4 kappa G A) + F/(2 k)
  and section rotation at the supports F L^2/(16 E I) (Roark's Formulas, 8th ed.,
  Table 8.1 case 1e, with the Timoshenko shear term; the rotation needs no shear term,
  psi' = M/(E I)); gear torsion T a/(G J), a = 50 mm (Roark, Table 10.1 case 1).
- Bearing rows: Hooke's law of the constant bearing law, F_r = k_r u_r, F_a = k_a u_a.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import rpm
from test_gearbox import single_stage

SINGLE_OP = dm.OperatingPoint(1000 * rpm, 100.0)
MODELS = {"single_stage": lambda: dm.linearize(single_stage(), SINGLE_OP),
          "ev": lambda: dm.linearize(dm.examples.ev_two_stage()),
          "ev_rolling": lambda: dm.linearize(dm.examples.ev_two_stage(rolling=True))}


@pytest.fixture(scope="module", params=list(MODELS))
def lin(request):
    return MODELS[request.param]()


@pytest.fixture(scope="module")
def single():
    return MODELS["single_stage"]()


@pytest.fixture(scope="module")
def ev():
    return MODELS["ev"]()


def test_held_coordinates_are_absent(lin):
    """The input speed boundary holds the input station's torsion: it, and only it, is
    missing from `free`, and every reduced matrix has the size of `free`."""
    model = lin.model
    held = [model.coordinate_index(model.registry.drives["input"].station) + 3]
    assert model.options.input_boundary == "speed" and model.options.output_boundary == "torque"
    assert list(lin.free) == sorted(set(range(model.n_coordinates)) - set(held))
    assert lin.size == model.n_coordinates - 1
    for matrix in (lin.mass, lin.stiffness, lin.damping, lin.gyroscopic):
        assert matrix.shape == (lin.size, lin.size)
    full = lin.expand(np.ones(lin.size))
    assert full[held].tolist() == [0.0] and np.count_nonzero(full) == lin.size


def test_mass_and_stiffness_symmetric_mass_positive_definite(lin):
    """M = M^T > 0 and K = K^T (K > 0 too: the held input torsion and the bearings leave no
    rigid-body motion). Exudyn's K of the constant-law models is symmetric to the last bit;
    the ball bearings' tangents at speed (centrifugal and gyroscopic ball loads) are not,
    by 6e-7 of max|K| on the rolling EV, which the symmetrization discards."""
    m_raw, k_raw, _ = lin.model.linearize()
    asymmetry = np.abs(k_raw - k_raw.T).max() / np.abs(k_raw).max()
    constant = all(isinstance(b.stiffness, dm.ConstantStiffness)
                   for b in lin.model.box.bearings.values())
    assert asymmetry <= (1e-14 if constant else 1e-5)
    assert np.array_equal(lin.stiffness, lin.stiffness.T)
    assert np.array_equal(lin.mass, lin.mass.T)
    np.linalg.cholesky(lin.mass)  # raises unless positive definite
    eig_m = np.linalg.eigvalsh(lin.mass)
    assert eig_m[0] > 1e-12 * eig_m[-1]
    assert np.linalg.eigvalsh(lin.stiffness)[0] > 0.0


def test_gyroscopic_matrix_is_skew_and_carries_the_polar_inertia(lin):
    """G = -G^T, and a rigid tilt of each shaft sees Omega (rho J L + sum J_p,gears)."""
    g = lin.gyroscopic
    assert np.array_equal(g, -g.T) and np.abs(g).max() > 0.0
    model, box = lin.model, lin.model.box
    for name, entry in model.registry.shafts.items():
        tilt_y, tilt_z = np.zeros(model.n_coordinates), np.zeros(model.n_coordinates)
        for st in entry.stations:  # model x is the shaft axis: u = theta x (p - p_0)
            i, arm = model.coordinate_index(st), st.point - entry.stations[0].point
            tilt_y[i:i + 3], tilt_y[i + 4] = np.cross([0.0, 1.0, 0.0], arm), 1.0
            tilt_z[i:i + 3], tilt_z[i + 5] = np.cross([0.0, 0.0, 1.0], arm), 1.0
        shaft = box.shafts[name]
        polar = sum(shaft.material.density * seg.polar_moment * seg.length
                    for seg in shaft.segments)
        polar += sum(p.extra["polar_inertia"] for p in model.registry.gears.values()
                     if p.station.shaft == name)
        coupling = tilt_y[lin.free] @ g @ tilt_z[lin.free]
        omega = model.state.shaft_speed[name] * entry.direction
        assert coupling == pytest.approx(omega * polar, rel=1e-9)


def test_mesh_row_gives_the_static_mesh_deflection(lin):
    """c . q_static = F/k_0 with the rigid-body F = T_A/(r_bA cos(beta_b)), as dm.static reports."""
    q = lin.static.coordinates[lin.free]
    result = dm.static(lin.model.box, lin.model.operating)
    for name, mesh in lin.model.registry.meshes.items():
        delta = lin.mesh_row(name) @ q
        assert delta == pytest.approx(lin.model.state.meshes[name].normal_force / mesh.stiffness,
                                      rel=1e-9)
        assert delta == pytest.approx(result.meshes[name].deflection, rel=1e-9)


def test_station_rows_give_the_beam_deflection(single):
    """Single stage: gear deflection, support rotation and gear torsion of the input shaft
    against the beam and torsion formulas (module docstring)."""
    box = single.model.box
    q = single.static.coordinates[single.free]
    shaft = box.shafts["in"]
    seg, mat = shaft.segments[0], shaft.material
    e, g = mat.youngs_modulus, mat.shear_modulus
    force, span = single.static.mesh_forces["G1-G2"], 0.08
    kappa = seg.shear_coefficient(mat.poissons_ratio)
    beam = (force * span ** 3 / (48 * e * seg.second_moment)
            + force * span / (4 * kappa * g * seg.area) + force / (2 * 2e8))
    gear = single.station_rows("in", 0.05) @ q
    assert np.linalg.norm(gear[:3]) == pytest.approx(beam, rel=1e-9)
    assert abs(gear[3]) == pytest.approx(100.0 * 0.05 / (g * seg.polar_moment), rel=1e-9)
    rotation = force * span ** 2 / (16 * e * seg.second_moment)
    assert np.abs(gear[4:]).max() < 1e-9 * rotation  # mid-span: no tilt by symmetry
    for position in (0.01, 0.09):  # the bearings
        support = single.station_rows("in", position) @ q
        assert np.hypot(support[4], support[5]) == pytest.approx(rotation, rel=1e-9)


def test_station_rows_give_the_static_deflection_lines(ev):
    """EV: every station's rows pick the deflection line of dm.static (three shafts)."""
    q = ev.static.coordinates[ev.free]
    result = dm.static(ev.model.box)
    frame = ev.model.frame
    for name, line in result.deflections.items():
        scale = np.abs(line[:, 1:4]).max(), np.abs(line[:, 4:7]).max()
        for row in line:
            u = ev.station_rows(name, row[0]) @ q
            assert np.abs(frame.to_housing(u[:3]) - row[1:4]).max() < 1e-9 * scale[0]
            assert np.abs(frame.to_housing(u[3:]) - row[4:7]).max() < 1e-9 * scale[1]


@pytest.mark.parametrize("which", ["single_stage", "ev"])
def test_bearing_rows_give_the_bearing_deflection(which, single, ev):
    """Constant laws, rigid housing: k_r u_r and k_a u_a of the rows' journal motion are the
    bearing loads dm.static reports."""
    lin = single if which == "single_stage" else ev
    box, frame = lin.model.box, lin.model.frame
    q = lin.static.coordinates[lin.free]
    result = dm.static(box, lin.model.operating)
    for name, bearing in box.bearings.items():
        u = frame.to_housing((lin.bearing_rows(name) @ q)[:3])
        axis = np.array(box.shafts[bearing.shaft].axis)
        force = result.bearings[name].force
        law = bearing.stiffness
        assert law.radial * (u - (u @ axis) * axis) == pytest.approx(
            force - (force @ axis) * axis, rel=1e-9, abs=1e-9 * np.linalg.norm(force))
        assert law.axial * (u @ axis) == pytest.approx(force @ axis, rel=1e-9,
                                                       abs=1e-9 * np.linalg.norm(force))
