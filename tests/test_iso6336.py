"""ISO 6336-1:2006 method B tooth stiffness against published calculations and the formula.

References
----------
ISO 6336-1:2006, clause 9.3: c' = c'_th C_M C_R C_B cos(beta), c'_th = 1/q' with the
Table 8 polynomial, C_M = 0.8, C_R = 1 + ln(b_s/b) / (5 exp(s_R / (5 m_n))),
C_B = [1 + 0.5 (1.2 - h_fP/m_n)] [1 - 0.02 (20 deg - alpha_n)], the low-load factor
(F_t K_A / b / 100 N/mm)^0.25, c_gamma_alpha = c' (0.75 eps_alpha + 0.25),
c_gamma_beta = 0.85 c_gamma_alpha.

KISSsoft Release 03/2017 calculation reports (method "ISO 6336:2006 Method B") of the
NREL 5 MW reference gearbox, published in the public repository gfsReboucas/Drivetrain:
- ``@NREL_5MW/stage_03.rtf``, helical pair z = 24/95, m_n = 14 mm, alpha_n = 20 deg,
  beta = 10 deg, b = 360 mm, x = 0.48/0.6691, d_a = 380.747/1395.376 mm, a = 861 mm,
  ISO 53 profile A, webbed blanks b_s/b = 0.25, s_R/m_n = 5: z_n = 25.037/99.104,
  eps_alpha = 1.463, C_M = 0.800, C_R = 0.898, C_B = 0.975,
  c' = 13.832, c_gamma_alpha = 18.632, c_gamma_beta = 15.837 N/(mm um).
- ``@NREL_5MW/stage_01.rtf``, spur sun-planet pair z = 19/17, m_n = 45 mm, b = 491 mm,
  x = 0.6170/0.8021, d_a = 978.808/905.470 mm: eps_alpha = 1.115, C_R = 0.862
  (printed to three decimals; b_s/b = 0.25, s_R not printed), C_B = 0.975,
  c' = 12.362, c_gamma_alpha = 13.426 N/(mm um).
"""

import math

import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.iso6336 import (
    Q_COEFFICIENTS,
    basic_rack_factor,
    flexibility_q,
    gear_blank_factor,
)
from drivetrain_mbs.units import deg, mm

N_MM_UM = 1e9


@pytest.fixture(scope="module")
def nrel_stage_3():
    c = dict(normal_module=14 * mm, pressure_angle=20 * deg, helix_angle=10 * deg,
             face_width=360 * mm)
    pinion = dm.Gear("P", 24, profile_shift=0.48, hand="right", tip_diameter=380.747 * mm,
                     bore_diameter=179.10 * mm, **c)
    wheel = dm.Gear("W", 95, profile_shift=0.6691, hand="left", tip_diameter=1395.376 * mm,
                    bore_diameter=1193.32 * mm, **c)
    return dm.GearPair(pinion, wheel, center_distance=861 * mm)


@pytest.fixture(scope="module")
def nrel_stage_1():
    c = dict(normal_module=45 * mm, pressure_angle=20 * deg, face_width=491 * mm)
    sun = dm.Gear("S", 19, profile_shift=0.617, tip_diameter=978.808 * mm,
                  bore_diameter=482.33 * mm, **c)
    planet = dm.Gear("PL", 17, profile_shift=0.8021, tip_diameter=905.470 * mm,
                     bore_diameter=408.99 * mm, **c)
    return dm.GearPair(sun, planet)


def test_kisssoft_helical_report_to_1e4(nrel_stage_3):
    """stage_03.rtf (module docstring): c', c_gamma_alpha, c_gamma_beta within 1e-4."""
    iso = dm.iso6336_stiffness(nrel_stage_3, web_ratio=0.25, rim_ratio=5.0)
    assert iso.virtual_teeth == pytest.approx((25.037, 99.104), abs=6e-4)
    assert iso.transverse_contact_ratio == pytest.approx(1.463, abs=6e-4)
    assert (iso.c_m, round(iso.c_r, 3), round(iso.c_b, 3)) == (0.8, 0.898, 0.975)
    assert iso.single / N_MM_UM == pytest.approx(13.832, rel=1e-4)
    assert iso.mesh / N_MM_UM == pytest.approx(18.632, rel=1e-4)
    assert iso.c_gamma_beta / N_MM_UM == pytest.approx(15.837, rel=1e-4)
    assert iso.load_correction == 1.0 and iso.material_factor == 1.0


def test_kisssoft_spur_report_pinion_is_the_gear_with_fewer_teeth(nrel_stage_1):
    """stage_01.rtf: the 17-tooth planet is the pinion (index 1) even as gear B.

    C_R is printed as 0.862 (three decimals, +-5.8e-4 relative), so c' and
    c_gamma_alpha are compared within 1e-3 after applying it to the solid-blank values.
    """
    iso = dm.iso6336_stiffness(nrel_stage_1)
    assert iso.pinion == "PL" and iso.profile_shifts == (0.8021, 0.617)
    assert iso.transverse_contact_ratio == pytest.approx(1.115, abs=6e-4)
    assert iso.c_r == 1.0 and iso.c_b == pytest.approx(0.975)
    assert iso.single * 0.862 / N_MM_UM == pytest.approx(12.362, rel=1e-3)
    assert iso.mesh * 0.862 / N_MM_UM == pytest.approx(13.426, rel=1e-3)
    # with the wrong ordering (sun as pinion) the report is missed by 2.4 %
    wrong = N_MM_UM / flexibility_q(19, 17, 0.617, 0.8021) * 0.8 * 0.975 * 0.862
    assert abs(wrong / N_MM_UM / 12.362 - 1.0) > 0.02


def test_q_prime_polynomial_terms():
    """The dependence on z_n1, z_n2, x1, x2 that the Table 8 polynomial has, term by term."""
    c1, c2, c3, c4, c5, c6, c7, c8, c9 = Q_COEFFICIENTS
    assert flexibility_q(math.inf, math.inf, 0, 0) == pytest.approx(c1)
    # 1/z_n1 enters with C2 + C5 x1, 1/z_n2 with C3 + C7 x2
    for x1, x2 in ((0.0, 0.0), (0.5, -0.3), (-0.2, 0.4)):
        base = flexibility_q(math.inf, math.inf, x1, x2)
        assert flexibility_q(20, math.inf, x1, x2) - base == pytest.approx((c2 + c5 * x1) / 20)
        assert flexibility_q(math.inf, 50, x1, x2) - base == pytest.approx((c3 + c7 * x2) / 50)
    # the shifts enter as C4 x1 + C8 x1^2 and C6 x2 + C9 x2^2 at fixed z_n
    q0 = flexibility_q(25, 60, 0, 0)
    assert flexibility_q(25, 60, 0.4, 0) - q0 == pytest.approx(c4 * 0.4 + c5 * 0.4 / 25 + c8 * 0.16)
    assert flexibility_q(25, 60, 0, -0.5) - q0 == pytest.approx(c6 * -0.5 + c7 * -0.5 / 60
                                                                + c9 * 0.25)


def test_single_stiffness_grows_with_teeth_and_positive_pinion_shift():
    """More teeth and a positive pinion shift stiffen the pair (signs of C2, C3, C4, C5)."""
    g = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=30 * mm)

    def single(z1, z2, x1=0.0, x2=0.0):
        pair = dm.GearPair(dm.Gear("A", z1, profile_shift=x1, **g),
                           dm.Gear("B", z2, profile_shift=x2, **g))
        return dm.iso6336_stiffness(pair).single

    assert single(20, 40) < single(30, 40) < single(40, 40)
    assert single(20, 40) < single(20, 80)
    assert single(20, 40) < single(20, 40, x1=0.4)


def test_factors_and_low_load_correction():
    """C_R, C_B and the (w / 100 N/mm)^0.25 factor below 100 N/mm line load."""
    assert gear_blank_factor() == 1.0
    assert gear_blank_factor(0.25, 5.0) == pytest.approx(1 + math.log(0.25) / (5 * math.e))
    assert gear_blank_factor(0.1, 0.5) == gear_blank_factor(0.2, 1.0)  # clamped ranges
    assert basic_rack_factor(1.25, 20 * deg) == pytest.approx(0.975)
    assert basic_rack_factor(1.4, 18 * deg) == pytest.approx(0.9 * 0.96)
    g = dict(normal_module=2 * mm, pressure_angle=20 * deg, face_width=20 * mm)
    pair = dm.GearPair(dm.Gear("A", 20, **g), dm.Gear("B", 30, **g))
    full = dm.iso6336_stiffness(pair)
    # F_t = T / (d/2) = 2 * 40 N m / 0.04 m = 2000 N over 20 mm: w = 100 N/mm: no correction
    assert dm.iso6336_stiffness(pair, torque=40.0).single == pytest.approx(full.single)
    low = dm.iso6336_stiffness(pair, torque=10.0, application_factor=1.0)
    assert low.line_load == pytest.approx(25e3)
    assert low.single == pytest.approx(full.single * 0.25 ** 0.25)
    assert low.mesh / low.single == pytest.approx(0.75 * pair.transverse_contact_ratio + 0.25)


def test_ev_pair_notes_and_units():
    """The EV pair 1 lies outside the polynomial's x1 + x2 range; SI: 1 N/(mm um) = 1e9."""
    pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    iso = dm.iso6336_stiffness(pair)
    assert any("x1 + x2" in note for note in iso.notes)
    assert iso.c_b == pytest.approx(1 + 0.5 * (1.2 - 1.8))
    assert iso.mesh_stiffness == pytest.approx(iso.mesh * pair.face_width)
    assert 5e9 < iso.single < 2e10


def test_bad_arguments_are_model_errors():
    pair = dm.examples.ev_two_stage().meshes["G3-G4"]
    with pytest.raises(dm.ModelError) as info:
        dm.iso6336_stiffness(pair, application_factor=0.5)
    assert info.value.path == "application_factor"
    with pytest.raises(dm.ModelError) as info:
        dm.iso6336_stiffness("G3-G4")
    assert info.value.path == "pair"
