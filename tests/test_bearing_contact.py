"""Hertz contact and rolling-bearing internal geometry against standards and closed forms.

References
----------
- K. L. Johnson, *Contact Mechanics* (Cambridge, 1985), eqs. 4.22-4.23:
  sphere on a flat, a^3 = 3 P R / (4 E*), delta = a^2 / R, p_0 = 3 P / (2 pi a^2).
- ISO 76:2006, *Rolling bearings - Static load ratings*, Table 1: the factor
  f_0 of radial deep-groove ball bearings versus gamma = D_w cos(a) / d_m,
  computed by the standard for a contact pressure of 4,200 MPa at
  Q_max = 5 C_0 / (Z cos a) with groove radii 0.52 D_w (inner) and 0.53 D_w
  (outer) and steel of E = 207 GPa, nu = 0.3; printed to one decimal.
- Harris and Kotzalas, *Rolling Bearing Analysis* (5th ed., 2007), vol. 1,
  ch. 6: Palmgren's line contact, K = 8.06e4 l^(8/9) N/mm^(10/9) per contact.
- Catalog data (SKF): 6210 (10 balls of 12.7 mm, C_0 = 23.2 kN), 6310 (8 of
  19.05 mm, 38 kN), 6205 (9 of 7.938 mm, 7.8 kN).
"""

import math

import pytest

from drivetrain_mbs.components.bearings.hertz import (
    PointContact,
    ball_raceway_contacts,
    line_contact_constant,
    reduced_modulus,
    series_constant,
)
from drivetrain_mbs.components.bearings.rolling_geometry import ball_geometry, roller_geometry
from drivetrain_mbs.errors import ModelError

E207 = reduced_modulus(207e9, 0.3)

# ISO 76:2006 Table 1, radial ball bearings (deep groove): gamma -> f_0
ISO76_F0 = {0.02: 15.1, 0.05: 15.7, 0.09: 16.5, 0.10: 16.4, 0.12: 15.9, 0.14: 15.4, 0.16: 14.9,
            0.18: 14.4, 0.20: 14.0, 0.22: 13.5, 0.24: 13.0, 0.26: 12.5, 0.30: 11.6}


def test_sphere_on_flat_matches_johnson():
    e_star = 0.5 * E207
    for radius, load in ((0.005, 100.0), (0.0127, 5000.0)):
        contact = PointContact(1.0 / radius + 1.0 / radius, 0.0, E207)
        # a sphere of radius R on a flat: 1/R_x + 1/R_y = 2 / R
        a = (3 * load * radius / (4 * e_star)) ** (1 / 3)
        assert contact.deflection(load) == pytest.approx(a * a / radius, rel=1e-12)
        assert contact.semi_axes(load)[0] == pytest.approx(a, rel=1e-12)
        assert contact.max_pressure(load) == pytest.approx(3 * load / (2 * math.pi * a * a),
                                                           rel=1e-12)
        assert contact.load_for_pressure(contact.max_pressure(load)) == pytest.approx(load)


def test_elliptic_contact_is_consistent():
    """Load-deflection constant, semi-axes and pressure agree with each other off the circle."""
    inner, outer = ball_raceway_contacts(0.0127, 0.07, 0.0, 0.52, 0.53, E207)
    for c in (inner, outer):
        assert c.ellipticity > 5.0
        q = 3000.0
        assert c.load_deflection_constant * c.deflection(q) ** 1.5 == pytest.approx(q)
        a, b = c.semi_axes(q)
        assert a / b == pytest.approx(c.ellipticity)
        assert c.max_pressure(q) == pytest.approx(1.5 * q / (math.pi * a * b))
    assert inner.max_pressure(3000.0) > outer.max_pressure(3000.0)


@pytest.mark.parametrize("gamma", sorted(ISO76_F0))
def test_iso76_static_load_factor_f0(gamma):
    """f_0 = Q(4,200 MPa) / (5 D_w^2) (N, mm) reproduces ISO 76 Table 1 to its printed digit."""
    d_w = 0.01
    inner, outer = ball_raceway_contacts(d_w, d_w / gamma, 0.0, 0.52, 0.53, E207)
    q = min(c.load_for_pressure(4200e6) for c in (inner, outer))
    assert q / 5.0 / (d_w * 1e3) ** 2 == pytest.approx(ISO76_F0[gamma], abs=0.051)


def test_palmgren_line_contact_constant():
    for length_mm in (1.0, 10.0, 25.0):
        k = line_contact_constant(length_mm * 1e-3) / 1e3 ** (10 / 9)
        assert k == pytest.approx(8.06e4 * length_mm ** (8 / 9), rel=2e-3)
    assert series_constant(2.0, 2.0, 1.5) == pytest.approx(2.0 / 2 ** 1.5)


@pytest.mark.parametrize("bore, outer, c0, count, diameter", [
    (50, 90, 23.2e3, 10, 12.7), (50, 110, 38.0e3, 8, 19.05), (25, 52, 7.8e3, 9, 7.938)])
def test_catalog_static_ratings_follow_from_the_internal_geometry(bore, outer, c0, count,
                                                                    diameter):
    """ISO 76's definition with the manufacturer's balls gives the catalog C_0 within 1.5 %."""
    g = ball_geometry(bore * 1e-3, outer * 1e-3, c0, 0.0, E207, count=count,
                      diameter=diameter * 1e-3)
    assert g.static_load_rating(E207) == pytest.approx(c0, rel=0.015)


@pytest.mark.parametrize("bore, outer, c0, count, diameter", [
    (50, 90, 23.2e3, 10, 12.7), (50, 110, 38.0e3, 8, 19.05), (25, 52, 7.8e3, 9, 7.938)])
def test_estimated_ball_geometry(bore, outer, c0, count, diameter):
    """From d, D and C_0 alone: C_0 reproduced exactly, count within one ball, size within 8 %."""
    g = ball_geometry(bore * 1e-3, outer * 1e-3, c0, 0.0, E207)
    assert g.static_load_rating(E207) == pytest.approx(c0, rel=1e-9)
    assert abs(g.count - count) <= 1
    assert g.diameter == pytest.approx(diameter * 1e-3, rel=0.08)
    assert set(g.estimated) >= {"ball_count", "ball_diameter", "pitch_diameter"}


def test_estimated_roller_geometry():
    g = roller_geometry(0.08, 0.11, 0.02, 132e3, math.radians(15))
    assert g.static_load_rating() == pytest.approx(132e3, rel=1e-9)
    assert g.length < 0.02 and g.count * g.diameter < math.pi * g.pitch_diameter
    with pytest.raises(ModelError) as info:
        roller_geometry(0.08, 0.11, 0.02, 900e3, math.radians(15))
    assert info.value.path == "static_load_rating"
