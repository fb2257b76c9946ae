"""Potential-energy mesh stiffness: terms, tooth geometry, contact zones, ISO, slices, API.

References
----------
Yang, D. C. H. and Lin, J. Y. (1987), "Hertzian damping, tooth friction and bending
elasticity in gear impact dynamics", J. Mech. Transm. Autom. Des. 109, 189-196:
Hertzian stiffness of a line contact k_h = pi E b / (4 (1 - nu^2)).
Tian, X. (2004), "Dynamic simulation for system response of gearbox including localized
gear faults", MSc thesis, University of Alberta: bending, shear and axial compression
energies of a tooth on its involute.
Sainsot, P., Velex, P. and Duverger, O. (2004), "Contribution of gear body to tooth
deflections - a new bidimensional analytical formula", J. Mech. Des. 126, 748-752.
ISO 6336-1:2006 clause 9.3 for c_gamma_alpha (see tests/test_iso6336.py).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.tooth_compliance import (
    ToothCompliance,
    sainsot_coefficients,
)
from drivetrain_mbs.components.gearing.tooth_profile import ToothProfile
from drivetrain_mbs.units import deg, mm

SPUR = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
PE1 = dm.PotentialEnergyStiffness(slices=1)


def spur_pair(z1=20, z2=40, bore=(0.0, 0.0), **extra):
    g = dict(SPUR, **extra)
    return dm.GearPair(dm.Gear("A", z1, bore_diameter=bore[0] * z1 * 3 * mm, **g),
                       dm.Gear("B", z2, bore_diameter=bore[1] * z2 * 3 * mm, **g))


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


def test_hertz_term_is_pi_e_b_over_4_1_minus_nu2():
    """Yang and Lin: k_h = pi E b / (4 (1 - nu^2)) exactly for two equal materials."""
    k = dm.tooth_pair_stiffness(spur_pair())
    e, nu, b = 206e9, 0.3, 20 * mm
    assert k.hertz == pytest.approx(math.pi * e * b / (4 * (1 - nu ** 2)), rel=1e-14)
    # two materials: 1/k_h = (2 / (pi b)) sum (1 - nu_i^2) / E_i
    alu = dm.Material("alu", 70e9, 0.33, 2700.0)
    pair = dm.GearPair(dm.Gear("A", 20, material=alu, **SPUR), dm.Gear("B", 40, **SPUR))
    expected = math.pi * b / (2 * ((1 - 0.33 ** 2) / 70e9 + (1 - nu ** 2) / e))
    assert dm.tooth_pair_stiffness(pair).hertz == pytest.approx(expected, rel=1e-14)
    # all terms in series
    inv = 1 / k.hertz + sum(1 / v for v in (*k.gear_a.values(), *k.gear_b.values()))
    assert k.total == pytest.approx(1 / inv)


def test_generated_fillet_meets_the_involute_at_the_form_circle(ev):
    """The rack-rounding trochoid (fillet) ends on the involute: two independent formulas."""
    for gear in list(ev.gears.values()) + [spur_pair().gear_a]:
        p = ToothProfile.of(gear)
        i = p.fillet_points - 1
        radius = math.hypot(p.y[i], p.half_thickness[i])
        assert radius == pytest.approx(p.form_radius, rel=1e-12)
        assert math.atan2(p.half_thickness[i], p.y[i]) == pytest.approx(
            float(p.flank_half_angle(radius)), abs=1e-12)
        # the first fillet point lies on the root circle at the root half angle
        assert math.hypot(p.y[0], p.half_thickness[0]) == pytest.approx(p.root_radius, rel=1e-12)
        # the tip half thickness equals the gear's own arc tooth thickness at d_a
        tip = gear.transverse_thickness_at(gear.outside_diameter) / 2
        assert p.tip_radius * float(p.flank_half_angle(p.tip_radius)) == pytest.approx(tip)


def test_beam_integrals_match_adaptive_quadrature_on_the_involute():
    """Cumulative trapezoids on the sampled tooth against scipy.quad in the roll parameter.

    The involute part of the bending, shear and axial energies (Tian 2004) from the form
    circle to the contact, integrated in t = tan(alpha_y) with exact derivatives.
    """
    gear = spur_pair().gear_a
    tc = ToothCompliance.of(gear)
    p = tc.profile
    r_b, theta_b = p.base_radius, p.base_half_angle
    s = r_b * math.tan(20 * deg) + 1.5 * mm  # above the pitch point
    alpha_m = s / r_b - theta_b
    y_m = r_b / math.cos(alpha_m)

    def point(t):
        radius = r_b * math.sqrt(1 + t * t)
        theta = theta_b - (t - math.atan(t))
        dr, dth = r_b * t / math.sqrt(1 + t * t), -t * t / (1 + t * t)
        dy = dr * math.cos(theta) - radius * math.sin(theta) * dth
        return radius * math.sin(theta), radius * math.cos(theta), dy

    t0, t1 = math.sqrt((p.form_radius / r_b) ** 2 - 1), s / r_b
    bend = quad(lambda t: (y_m - point(t)[1]) ** 2 / (2 / 3 * point(t)[0] ** 3) * point(t)[2],
                t0, t1, epsabs=0, epsrel=1e-12)[0]
    area = quad(lambda t: point(t)[2] / (2 * point(t)[0]), t0, t1, epsabs=0, epsrel=1e-12)[0]
    # the same pieces from the library's cumulative integrals
    y0 = p.y[0]
    t_form, t_c = point(t0)[1] - y0, point(t1)[1] - y0
    j = [np.interp([t_form, t_c], p.y - y0, row) for row in tc.cumulative]
    dj = [b - a for a, b in j]
    t_m = y_m - y0
    assert t_m ** 2 * dj[0] - 2 * t_m * dj[1] + dj[2] == pytest.approx(bend, rel=1e-4)
    assert dj[3] == pytest.approx(area, rel=1e-5)


def test_tooth_compliance_converges_with_profile_samples():
    """Doubling the profile samples changes the tooth compliance by less than 1e-4."""
    gear = spur_pair().gear_b
    s = np.linspace(12 * mm, 20 * mm, 7)
    coarse = ToothCompliance.of(gear).total(s)
    fine = ToothCompliance.of(gear, profile=ToothProfile.of(gear, 320, 960)).total(s)
    assert np.max(np.abs(coarse / fine - 1)) < 1e-4


def test_sainsot_coefficients_and_their_published_ranges(ev):
    """L*, M*, P*, Q* of the bored EV wheels lie in the ranges quoted with Sainsot's fit;
    the integral pinions (h_fi held at 1.4, theta_f = pi / 23) extrapolate the fit a little
    (P* = 2.06 against 2.56), as docs/mesh_stiffness.md states."""
    for name in ("G2", "G4"):
        assert ToothCompliance.of(ev.gears[name]).foundation_in_range, name
    for name in ("G1", "G3"):
        tc = ToothCompliance.of(ev.gears[name])
        assert tc.rim_ratio == 1.4 and not tc.foundation_in_range
        assert tc.foundation["P"] == pytest.approx(2.055, abs=1e-3)
    # the polynomial itself, at one hand-evaluated point
    c = sainsot_coefficients(2.0, 0.1)
    assert c["L"] == pytest.approx(-5.574e-5 / 0.01 - 1.9986e-3 * 4 - 2.3015e-4 * 20
                                   + 4.7702e-3 / 0.1 + 0.0271 * 2 + 6.8045)


@pytest.mark.parametrize("z1, z2", [(20, 40), (30, 30), (18, 60)])
def test_spur_contact_zones_match_the_geometry(z1, z2):
    """Two pairs for phi < (eps - 1) T, one pair after; the stiffness jumps exactly there."""
    pair = spur_pair(z1, z2)
    ks = dm.mesh_stiffness(pair, points=720, model=PE1)
    eps = pair.transverse_contact_ratio
    position = ks.angle / ks.period
    expected = np.where(position < eps - 1, 2, 1)
    assert np.array_equal(ks.pairs_in_contact, expected)
    assert ks.pairs_in_contact.mean() == pytest.approx(eps, abs=1.5 / 720)
    jumps = np.flatnonzero(np.abs(np.diff(ks.stiffness)) > 0.2 * ks.min)
    assert list(jumps) == [np.flatnonzero(expected == 1)[0] - 1]
    assert ks.max > 1.4 * ks.min  # double contact is much stiffer


HIGH_CONTACT = [(40, 80, 17.5, 1.25), (60, 120, 14.5, 1.35)]


@pytest.mark.parametrize("z1, z2, alpha, addendum", HIGH_CONTACT)
def test_high_contact_ratio_spur_pairs_carry_three_pairs(z1, z2, alpha, addendum):
    """Spur pairs with 2 < eps_alpha < 3 (long addenda, small pressure angle): three pairs
    for phi < (eps - 2) T, two after; the mean number of pairs is eps_alpha (the
    geometry of a transverse section, as for the two-pair case above)."""
    pair = spur_pair(z1, z2, pressure_angle=alpha * deg, addendum_coefficient=addendum,
                     dedendum_coefficient=addendum + 0.25, root_radius_coefficient=0.25)
    eps = pair.transverse_contact_ratio
    assert 2.0 < eps < 3.0
    ks = dm.mesh_stiffness(pair, points=720, model=PE1)
    expected = np.where(ks.angle / ks.period < eps - 2, 3, 2)
    assert np.array_equal(ks.pairs_in_contact, expected)
    assert ks.pairs_in_contact.mean() == pytest.approx(eps, abs=1.5 / 720)
    assert ks.max > 1.2 * ks.min  # the third pair stiffens the mesh


def test_ev_helical_pairs_average_eps_alpha_pairs(ev):
    """eps_alpha > 2: three pairs at the start of each period in a slice; the mean is eps_alpha."""
    for name, pair in ev.meshes.items():
        ks = dm.mesh_stiffness(pair, points=360)
        assert ks.pairs_in_contact.mean() == pytest.approx(pair.transverse_contact_ratio,
                                                           abs=2e-3)
        # a transverse section: contacts every base pitch along the path of contact
        g_alpha, p_bt = pair.path_of_contact, pair.base_pitch
        u = ks.angle / ks.period * p_bt
        count = sum(((u + k * p_bt) < g_alpha).astype(int) for k in range(4))
        assert count.max() == 3 and count.min() == 2
        assert (count == 3).mean() == pytest.approx(pair.transverse_contact_ratio - 2,
                                                    abs=1 / 360)


STANDARD = [(18, 60), (20, 40), (25, 50), (30, 30), (40, 80), (20, 100), (50, 50)]


@pytest.mark.parametrize("z1, z2", STANDARD)
@pytest.mark.parametrize("bore", [(0.0, 0.0), (0.3, 0.4), (0.5, 0.5)])
def test_mean_within_25_percent_of_iso_for_standard_spur_pairs(z1, z2, bore):
    """Mean of the potential-energy curve within +-25 % of ISO 6336-1 c_gamma_alpha b.

    Standard spur pairs: ISO 53 profile A, x = 0, m = 3 mm, b = 20 mm, bores from none
    (integral) to half the reference diameter. docs/mesh_stiffness.md explains where the
    two differ (the body term follows the bore, ISO's C_R does not; ISO's C_M = 0.8 is
    an empirical reduction of the theory).
    """
    pair = spur_pair(z1, z2, bore)
    ratio = dm.mesh_stiffness(pair, model=PE1).mean / dm.iso6336_stiffness(pair).mesh_stiffness
    assert 0.75 <= ratio <= 1.25, ratio


def test_helical_slice_convergence(ev):
    """Mean, min, max and ripple of the EV G1-G2 curve converge with the slice count.

    The contact line enters a slice gradually (the part of the slice inside the zone
    carries load), so the error falls with the square of the slice width: each doubling
    cuts the change by about four.
    """
    pair = ev.meshes["G1-G2"]
    stats = []
    for n in (10, 20, 40, 80, 160):
        ks = dm.mesh_stiffness(pair, points=360, model=dm.PotentialEnergyStiffness(slices=n))
        stats.append(np.array([ks.mean, ks.min, ks.max, np.ptp(ks.stiffness)]))
    steps = [np.max(np.abs(b / a - 1)) for a, b in zip(stats[:-1], stats[1:])]
    assert all(later < 0.5 * earlier for earlier, later in zip(steps[:-1], steps[1:])), steps
    assert np.max(np.abs(stats[1][:3] / stats[-1][:3] - 1)) < 1e-3  # 20 slices vs 160
    assert abs(stats[1][3] / stats[-1][3] - 1) < 0.01  # the ripple within 1 %


def test_slicing_a_spur_pair_changes_nothing():
    pair = spur_pair()
    one = dm.mesh_stiffness(pair, points=120, model=PE1)
    many = dm.mesh_stiffness(pair, points=120, model=dm.PotentialEnergyStiffness(slices=17))
    assert np.allclose(many.stiffness, one.stiffness, rtol=1e-12)


def test_slice_coupling_is_inert_under_uniform_load(ev):
    """Shear coupling (Pasternak) has no effect on equal slices; on a helical pair it only
    redistributes load along the contact line (the total changes through the Hertzian
    compliance in series, by well under 1 %)."""
    pair = spur_pair()
    plain = dm.mesh_stiffness(pair, points=60, model=dm.PotentialEnergyStiffness(slices=8))
    coupled = dm.mesh_stiffness(pair, points=60, model=dm.PotentialEnergyStiffness(
        slices=8, coupling_length=6 * mm))
    assert np.allclose(coupled.stiffness, plain.stiffness, rtol=1e-10)
    helical = ev.meshes["G3-G4"]
    free = dm.mesh_stiffness(helical, points=60)
    tied = dm.mesh_stiffness(helical, points=60, model=dm.PotentialEnergyStiffness(
        slices=20, coupling_length=5 * mm))
    assert np.allclose(tied.stiffness, free.stiffness, rtol=5e-3)
    assert not np.allclose(tied.stiffness, free.stiffness, rtol=1e-9)


def test_iso_and_table_models(ev):
    """The ISO model is flat at c_gamma_alpha b / cos^2(beta_b); a table is interpolated."""
    pair = ev.meshes["G1-G2"]
    iso = dm.mesh_stiffness(pair, model=dm.ISO6336Stiffness(), points=36)
    expected = dm.iso6336_stiffness(pair).mesh_stiffness / math.cos(pair.base_helix_angle) ** 2
    assert np.allclose(iso.stiffness, expected) and iso.model == "iso6336"
    period = 2 * math.pi / pair.gear_a.teeth
    table = dm.TableStiffness(angle=(0.0, period / 2), stiffness=(4e8, 6e8))
    ks = dm.mesh_stiffness(pair, model=table, points=8)
    assert ks.stiffness == pytest.approx([4e8, 4.5e8, 5e8, 5.5e8, 6e8, 5.5e8, 5e8, 4.5e8])
    assert dm.mesh_stiffness(spur_pair()).model == "iso6336"  # a pair without a model


def test_harmonics_reconstruct_and_at_is_periodic(ev):
    pair = ev.meshes["G1-G2"]
    for points in (360, 361):
        ks = dm.mesh_stiffness(pair, points=points)
        c = ks.harmonics(points // 2)
        assert np.allclose(ks.series(ks.angle, points // 2), ks.stiffness, rtol=1e-12)
        assert c[0].imag == 0 and c[0].real == pytest.approx(ks.mean)
    low = ks.harmonics(3)
    assert abs(low[1]) > 0 and low.shape == (4,)
    phi = np.array([[0.1, 1.0], [2.0, -3.0]]) * ks.period
    assert ks.at(phi).shape == (2, 2)
    assert np.allclose(ks.at(phi + 7 * ks.period), ks.at(phi))
    assert np.allclose(ks.at(ks.angle), ks.stiffness)
    assert isinstance(ks.at(0.0), float)
    with pytest.raises(dm.ModelError):
        ks.harmonics(points)


def test_plot_and_bad_input(ev):
    import matplotlib
    matplotlib.use("Agg")
    pair = ev.meshes["G3-G4"]
    ax = dm.mesh_stiffness(pair, points=36).plot()
    assert ax.get_ylabel() == "stiffness (N/um)"
    with pytest.raises(dm.ModelError) as info:
        dm.mesh_stiffness(pair, points=3)
    assert info.value.path == "points"
    with pytest.raises(dm.ModelError) as info:
        dm.mesh_stiffness(pair, model="potential_energy")
    assert info.value.path == "model"
    with pytest.raises(dm.ModelError) as info:
        dm.PotentialEnergyStiffness(slices=0)
    assert info.value.path == "slices"
    with pytest.raises(dm.ModelError) as info:
        dm.TableStiffness(angle=(0.0, 0.1), stiffness=(1e8,))
    assert info.value.path == "stiffness"


def test_undercut_gear_is_refused_by_the_potential_energy_model():
    pair = spur_pair(14, 14)
    with pytest.raises(dm.ModelError, match="undercut") as info:
        dm.mesh_stiffness(pair, model=PE1)
    assert info.value.path == "gears.A.profile_shift"
    assert dm.mesh_stiffness(pair).mean > 0  # ISO still works
