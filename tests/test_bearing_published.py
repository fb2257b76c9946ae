"""Rolling-bearing laws against published stiffness formulas and catalog internal geometry.

References
----------
- Gargiulo's stiffness formulas as given by Friswell, Penny, Garvey and
  Lees, *Dynamics of Rotating Machines* (Cambridge University Press, 2010),
  pp. 182-185, and implemented in ROSS (``ross.BallBearingElement``,
  ``ross.RollerBearingElement``): stiffness along a radial load F (SI units)
  k = 13e6 Z^(2/3) D_w^(1/3) F^(1/3) cos^(5/3)(a) for ball bearings and
  k = 1e9 Z^0.9 L^0.8 F^0.1 cos^1.9(a) for roller bearings; across the load
  the roller-bearing stiffness is 0.49, 0.66 and 0.74 of it for 8, 12 and
  16 rollers, the ball-bearing one 0.46 for 8 balls. The formulas fix one
  groove conformity for all bearings; no accuracy is stated.
- Internal geometry of deep-groove ball bearings: SKF 6203 (8 balls of
  0.2656 in on a 1.122 in pitch circle) and 6205 (9 of 0.3126 in on
  1.537 in), as the Case Western Reserve University Bearing Data Center
  lists them for its test rig; the 209 of Harris and Kotzalas, *Rolling
  Bearing Analysis* (5th ed., 2007), vol. 1, ch. 2 examples (9 balls of
  12.7 mm, raceways 52.291 and 77.706 mm); the 6210 and 6310 of the damping
  article's Table 3 (10 of 12.7 mm, 8 of 19.05 mm: with them its axial
  clearances follow from its radial ones). Catalog dimensions and ratings:
  SKF.
"""

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import mm

INCH = 25.4 * mm


def _gargiulo_ball(count, diameter, load):
    return 13e6 * count ** (2 / 3) * diameter ** (1 / 3) * load ** (1 / 3)


def _gargiulo_roller(count, length, load):
    return 1e9 * count ** 0.9 * length ** 0.8 * load ** 0.1


def test_ball_bearing_stiffness_brackets_gargiulo_and_scales_as_it():
    """Gargiulo's constant lies between grooves of 0.515 and 0.52 D_w; the scaling is exact.

    Measured: k / k_Gargiulo = 1.022 for 0.515 grooves and 0.956 for 0.52
    grooves, the same to 0.3 % for 8-16 balls, 7.9-12.7 mm and 500-5,000 N
    (the Z^(2/3) D^(1/3) F^(1/3) of zero-clearance Hertz contact).
    """
    ratios = {0.515: [], 0.52: []}
    for count, ball in ((8, 12.7 * mm), (12, 10 * mm), (16, 10 * mm), (9, 7.94 * mm)):
        for f in ratios:
            law = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3,
                                           ball_count=count, ball_diameter=ball,
                                           inner_conformity=f, outer_conformity=f)
            for load in (500.0, 2000.0, 5000.0):
                k = law.stiffness_at([0.0, load, 0, 0, 0])[1, 1]
                ratios[f].append(k / _gargiulo_ball(count, ball, load))
    for values in ratios.values():
        assert np.ptp(values) <= 3e-3 * np.mean(values)
    assert np.mean(ratios[0.52]) < 1.0 < np.mean(ratios[0.515])
    assert np.mean(ratios[0.52]) == pytest.approx(1.0, abs=0.06)


def test_ball_bearing_cross_stiffness_of_eight_balls():
    """Across the load, 8 balls with one on the load line: 0.46 of the load-line stiffness.

    Friswell et al. list 0.64 and 0.73 for 12 and 16 balls; zero-clearance
    point contacts give 0.555 and 0.595 here, and no ball count can exceed
    the continuous load zone's B(3/4, 3/2) / B(7/4, 1/2) = 0.667, so those
    two entries are not zero-clearance values and are not tested.
    """
    law = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, ball_count=8,
                                   ball_diameter=12.7 * mm)
    k = law.stiffness_at([0.0, 3000.0, 0, 0, 0])
    assert k[0, 0] / k[1, 1] == pytest.approx(0.46, abs=0.005)
    many = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, ball_count=40,
                                    ball_diameter=4 * mm).stiffness_at([0.0, 3000.0, 0, 0, 0])
    assert 0.6 < many[0, 0] / many[1, 1] < 0.667


@pytest.mark.parametrize("count, ratio", [(8, 0.49), (12, 0.66), (16, 0.74)])
def test_roller_bearing_stiffness_follows_gargiulo(count, ratio):
    """Along the load within 4 % of Gargiulo's formula, across it within 4 % of the table.

    Measured: 1.029-1.030 along the load (Palmgren's line-contact law,
    `hertz.line_contact_constant`), across it 0.503-0.505, 0.646-0.649 and
    0.716-0.719 for 8, 12 and 16 rollers at 1-20 kN.
    """
    length = {8: 20 * mm, 12: 16 * mm, 16: 12 * mm}[count]
    law = dm.CylindricalRollerBearing(50 * mm, 90 * mm, 20 * mm, 64e3, 69.5e3,
                                      roller_count=count, roller_diameter=10 * mm,
                                      roller_length=length)
    for load in (1000.0, 5000.0, 20000.0):
        k = law.stiffness_at([0.0, load, 0, 0, 0])
        assert k[1, 1] / _gargiulo_roller(count, length, load) == pytest.approx(1.0, rel=0.04)
        assert k[0, 0] / k[1, 1] == pytest.approx(ratio, rel=0.04)


# designation: bore, outer diameter, width (mm), C, C_0 (N), balls, ball diameter, pitch (mm)
PUBLISHED = {
    "6203": (17, 40, 12, 9.95e3, 4.75e3, 8, 0.2656 * 25.4, 1.122 * 25.4),
    "6205": (25, 52, 15, 14.8e3, 7.8e3, 9, 0.3126 * 25.4, 1.537 * 25.4),
    "6209": (45, 85, 19, 35.1e3, 21.6e3, 9, 12.7, 0.5 * (52.291 + 77.706)),
    "6210": (50, 90, 20, 37.1e3, 23.2e3, 10, 12.7, 70.0),
    "6310": (50, 110, 27, 65.0e3, 38.0e3, 8, 19.05, 80.0),
}


@pytest.mark.parametrize("name", PUBLISHED)
def test_iso76_definition_turns_published_internals_into_the_catalog_c0(name):
    """The estimate's basis: 4,200 MPa at Q_max = 5 C_0 / Z with 0.52 / 0.53 grooves.

    Measured: 4,763, 7,872, 20,416, 23,226 and 37,886 N against the
    catalog's 4,750, 7,800, 21,600, 23,200 and 38,000 N (within 6 %).
    """
    d, big_d, width, c, c0, count, ball, pitch = PUBLISHED[name]
    law = dm.DeepGrooveBallBearing(d * mm, big_d * mm, width * mm, c, c0, ball_count=count,
                                   ball_diameter=ball * mm, pitch_diameter=pitch * mm)
    assert law.geometry.static_load_rating(law.modulus) == pytest.approx(c0, rel=0.06)


@pytest.mark.parametrize("name", PUBLISHED)
def test_estimated_ball_geometry_against_published_internals(name):
    """From catalog data alone: ball count within one, diameter within 7 %, stiffness within 8 %.

    Measured: 6203 and 6205 exact in count, diameter within 0.3 % and
    stiffness within 0.1 %; the 209, 6210 and 6310 (balls of 0.32 (D - d))
    get one ball more, 3-7 % smaller, and 4-7 % stiffer. The ball
    proportions of the five are 0.293-0.318 of D - d (the estimate starts
    from 0.30, `rolling_geometry.BALL_PROPORTION`).
    """
    d, big_d, width, c, c0, count, ball, pitch = PUBLISHED[name]
    estimated = dm.DeepGrooveBallBearing(d * mm, big_d * mm, width * mm, c, c0)
    actual = dm.DeepGrooveBallBearing(d * mm, big_d * mm, width * mm, c, c0, ball_count=count,
                                      ball_diameter=ball * mm, pitch_diameter=pitch * mm)
    g = estimated.geometry
    assert abs(g.count - count) <= 1
    assert g.diameter == pytest.approx(ball * mm, rel=0.07)
    assert {"ball_count", "ball_diameter", "pitch_diameter"} <= set(g.estimated)
    for load, row in (([0.2 * c0, 0, 0, 0, 0], 0), ([0.02 * c0, 0, 0.06 * c0, 0, 0], 2)):
        k_est = estimated.stiffness_at(load)[row, row]
        k_act = actual.stiffness_at(load)[row, row]
        assert k_est == pytest.approx(k_act, rel=0.08)
