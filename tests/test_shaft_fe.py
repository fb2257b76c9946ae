"""Timoshenko shaft elements against beam theory, with convergence.

References
----------
Timoshenko beam frequencies: simply supported uniform beam, the Timoshenko (1921)
frequency equation (Han, Benaroya & Wei, J. Sound Vib. 225 (1999) 935-988): with
k = n pi / L, rho^2 I/(kappa G) w^4 - (rho A + rho I k^2 + E I rho k^2/(kappa G)) w^2
+ E I k^4 = 0, solved exactly for the lower root. The element matrices are those of
Friswell et al., "Dynamics of Rotating Machines" (2010), Sec. 5.4 (checked to equal
the integrals of their shape functions).
Euler-Bernoulli cantilever: beta_1 L = 1.875104 (Blevins, "Formulas for natural
frequency and mode shape", Table 8-1). Uniform rod: axial f_n = (2n-1)/(4L) sqrt(E/rho)
(fixed-free), torsion f_n = (2n-1)/(4L) sqrt(G/rho).
"""

import math

import numpy as np
import pytest
from scipy.linalg import eigh

from drivetrain_mbs import Material, Shaft, ShaftSegment
from drivetrain_mbs.components.shaft_fe import ShaftModel, element_matrices, station_positions

STEEL = Material("steel", 210e9, 0.3, 7850.0)


def _frequencies(model, fixed_dofs):
    n = model.stiffness.shape[0]
    free = np.setdiff1d(np.arange(n), fixed_dofs)
    k = model.stiffness[np.ix_(free, free)]
    m = model.mass[np.ix_(free, free)]
    w2 = eigh(k, m, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0, None)) / (2 * math.pi)


def _uniform(length, d, n_el, d_i=0.0):
    shaft = Shaft("s", [ShaftSegment(length, d, d_i)], material=STEEL)
    return ShaftModel.assemble(shaft, station_positions(shaft, [], length / n_el))


def timoshenko_simply_supported(n, length, d):
    """Exact Timoshenko frequencies of a simply supported beam, mode n (bending)."""
    seg = ShaftSegment(length, d)
    e, g, rho = STEEL.youngs_modulus, STEEL.shear_modulus, STEEL.density
    a, i, kappa = seg.area, seg.second_moment, seg.shear_coefficient(0.3)
    k = n * math.pi / length
    # rho I rho/(kappa G) w^4 - (rho I + E I rho/(kappa G)) k^2 w^2 - rho A w^2 ... quadratic in w^2
    c4 = rho * i * rho / (kappa * g)
    c2 = -(rho * a + rho * i * k ** 2 + e * i * rho * k ** 2 / (kappa * g))
    c0 = e * i * k ** 4
    w2 = (-c2 - math.sqrt(c2 ** 2 - 4 * c4 * c0)) / (2 * c4)
    return math.sqrt(w2) / (2 * math.pi)


@pytest.mark.parametrize("d", [0.05, 0.2])  # slender and stubby (shear matters)
def test_simply_supported_matches_timoshenko_theory_and_converges(d):
    length = 1.0
    exact = [timoshenko_simply_supported(n, length, d) for n in (1, 2, 3)]
    errors = []
    for n_el in (4, 8, 16):
        model = _uniform(length, d, n_el)
        last = 6 * n_el
        # pinned ends for bending in x-y: u_y = 0 at both ends; everything else held except
        # theta_z; x-z plane, axial and torsion clamped so only x-y bending remains
        fixed = [0, 1, 2, 3, 4, last + 1, last + 2, last + 4]
        interior = [6 * s + c for s in range(1, n_el) for c in (0, 2, 3, 4)]
        f = _frequencies(model, fixed + interior)
        errors.append(max(abs(f[i] / exact[i] - 1) for i in range(3)))
    # the shear-corrected (interdependent-interpolation) element converges from above at
    # second order once shear matters; first order of accuracy: 16 elements within 0.6 %
    assert errors[-1] < (6e-3 if d > 0.1 else 1e-3)
    assert errors[0] > errors[1] > errors[2] > 0
    assert math.log2(errors[1] / errors[2]) > 1.8


def test_cantilever_axial_torsion_and_bending():
    length, d = 1.0, 0.05
    model = _uniform(length, d, 32)
    f = _frequencies(model, list(range(6)))
    e, g, rho = STEEL.youngs_modulus, STEEL.shear_modulus, STEEL.density
    seg = ShaftSegment(length, d)
    beam = 1.875104 ** 2 / (2 * math.pi) * math.sqrt(e * seg.second_moment / (rho * seg.area))
    assert f[0] == pytest.approx(beam, rel=2e-3)  # slender: Timoshenko within 0.2 % of E-B
    assert f[1] == pytest.approx(beam, rel=2e-3)  # both planes
    axial = math.sqrt(e / rho) / (4 * length)
    torsion = math.sqrt(g / rho) / (4 * length)
    assert np.min(np.abs(f - torsion)) / torsion < 1e-3
    assert np.min(np.abs(f - axial)) / axial < 1e-3


def test_free_free_beam_has_six_rigid_body_modes():
    model = _uniform(0.4, 0.06, 8, d_i=0.02)
    f = _frequencies(model, [])
    # zero to rounding: compare with the model's own scale, sqrt(eps) of its highest frequency
    # would already be generous (the value depends on the LAPACK build)
    assert np.all(np.abs(f[:6]) < 1e-6 * f.max()) and f[6] > 100


def test_mass_matrix_carries_the_exact_mass_and_inertia():
    shaft = Shaft("s", [ShaftSegment(0.2, 0.05), ShaftSegment(0.3, 0.04, 0.02)], material=STEEL)
    model = ShaftModel.assemble(shaft, station_positions(shaft, [0.1], 0.07))
    n = len(model.positions)
    for c in range(3):  # rigid translation
        u = np.zeros(6 * n)
        u[c::6] = 1.0
        assert u @ model.mass @ u == pytest.approx(shaft.mass, rel=1e-12)
    spin = np.zeros(6 * n)
    spin[3::6] = 1.0
    polar = sum(STEEL.density * s.polar_moment * s.length for s in shaft.segments)
    assert spin @ model.mass @ spin == pytest.approx(polar, rel=1e-12)


def test_matrices_are_symmetric_and_gyroscopic_skew():
    k, m, g = element_matrices(0.05, ShaftSegment(0.05, 0.04, 0.01), STEEL)
    assert np.allclose(k, k.T) and np.allclose(m, m.T) and np.allclose(g, -g.T)
    assert np.all(np.linalg.eigvalsh(m) > 0)


def test_gyroscopic_sign_matches_a_spinning_disk():
    """A rigid disk: I_d th_y'' + J_p Omega th_z' = M_y (angular momentum of a spin about +x).

    A short, stiff element of length L behaves like a disk of polar inertia rho J L:
    the (theta_y, theta_z) entry of G summed over both nodes equals rho J L.
    """
    length = 1e-3
    seg = ShaftSegment(length, 0.1)
    _, _, g = element_matrices(length, seg, STEEL)
    rigid_y, rigid_z = np.zeros(12), np.zeros(12)
    rigid_y[[4, 10]] = 1.0
    rigid_z[[5, 11]] = 1.0
    assert rigid_y @ g @ rigid_z == pytest.approx(STEEL.density * seg.polar_moment * length, rel=1e-3)


def test_station_positions():
    shaft = Shaft("s", [ShaftSegment(0.1, 0.05), ShaftSegment(0.05, 0.04)])
    pos = station_positions(shaft, [0.0301, 0.03010001, 0.15], 0.04)
    assert pos[0] == 0.0 and pos[-1] == shaft.length
    assert 0.1 in pos and np.any(np.isclose(pos, 0.0301))
    assert np.max(np.diff(pos)) <= 0.04 + 1e-12 and np.min(np.diff(pos)) > 1e-6
    with pytest.raises(Exception, match="> 0"):
        station_positions(shaft, [], 0.0)
