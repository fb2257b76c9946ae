"""Comprehensive damping of the series housing couplings: bearing and housing dampers in
series, from the same `DampingSpec` as the flexible housing.

References: two Kelvin-Voigt elements in series have the complex stiffness
Z = Z_1 Z_2 / (Z_1 + Z_2), Z_i = k_i + i w d_i (e.g. Lakes, Viscoelastic Materials,
2009, ch. 2); the first-order term in i w of that expression is the closed form
d_1 (k_2 / (k_1 + k_2))^2 + d_2 (k_1 / (k_1 + k_2))^2 that `series_damping` generalizes.
The flexible housing's dynamic stiffness on its bores is the Schur complement of
K + i w D - w^2 M over the modal coordinates, computed here directly.
"""

import dataclasses

import numpy as np
import pytest
from housing_models.parts import HousingDamping

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build
from drivetrain_mbs.exudyn_model.housing import load_housing, static_damping
from drivetrain_mbs.exudyn_model.housing_items import offset_transform
from drivetrain_mbs.exudyn_model.laws import BEARING_TO_MODEL, bearing_damping_6x6
from drivetrain_mbs.exudyn_model.series_damping import series_damping, series_impedance

TRANSIENT = dict(mesh_model="nonlinear", input_boundary="torque", output_boundary="speed")
IDX = list(BEARING_TO_MODEL)


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


@pytest.fixture(scope="module")
def housing(vehicle):
    return load_housing(vehicle, BuildOptions())


def test_series_damping_of_two_scalar_kelvin_voigt_elements():
    k_b, d_b, k_h, d_h = 4e8, 300.0, 6e8, 900.0
    expected = d_b * (k_h / (k_b + k_h)) ** 2 + d_h * (k_b / (k_b + k_h)) ** 2
    got = series_damping(np.array([[k_b]]), np.array([[1 / k_h]]), np.array([[d_b]]),
                         np.array([[d_h / k_h ** 2]]))
    assert got[0, 0] == pytest.approx(expected, rel=1e-12)
    w = 2 * np.pi * 1.0      # loss factors 5e-6 and 9e-6: the first-order term
    z = (k_b + 1j * w * d_b) * (k_h + 1j * w * d_h) / (k_b + k_h + 1j * w * (d_b + d_h))
    assert z.imag / w == pytest.approx(expected, rel=1e-8)


def test_series_damping_keeps_a_free_direction_s_damper():
    """A direction the bearing does not carry (K_b = 0) keeps its damper: in series with
    the much stiffer housing it is the damper alone (exact impedance at low frequency)."""
    k_b = np.diag([4e8, 0.0])
    c, c_d = np.array([[2e-9, 3e-10], [3e-10, 1e-8]]), np.diag([1e-15, 2e-15])
    d_b = np.diag([10.0, 7.0])
    d_s = series_damping(k_b, c, d_b, c_d)
    w = 2 * np.pi * 0.5
    z = series_impedance(k_b, d_b, c - 1j * w * c_d, w)
    assert d_s == pytest.approx(z.imag / w, rel=1e-6, abs=1e-9 * np.abs(d_s).max())
    assert d_s[1, 1] == pytest.approx(7.0, rel=1e-6)


def test_static_damping_is_the_flexible_housing_s_low_frequency_damping(housing):
    """Im Z_b(w) / w of the flexible housing's bore dynamic stiffness -> D_bb; at the
    engine order (200 Hz, first mode 1,033 Hz) within a few percent of its largest entry."""
    m = 6 * len(housing.bores)
    d_bb = static_damping(housing)
    for f, tol in ((20.0, 1e-3), (200.0, 0.05)):
        w = 2 * np.pi * f
        z = housing.stiffness + 1j * w * housing.damping_matrix() - w ** 2 * housing.mass
        schur = z[:m, :m] - z[:m, m:] @ np.linalg.solve(z[m:, m:], z[m:, :m])
        err = np.abs(schur.imag / w - d_bb).max() / np.abs(d_bb).max()
        assert err < tol, (f, err)


def test_per_bore_damping_is_the_exact_series_impedance(vehicle, housing):
    """Per-bore comprehensive damping = Im Z_s / w of the bearing in series with its bore's
    damped (massless) compliance R (K + i w D)^-1 R^T, computed from the housing matrices,
    at the engine order and at the first mesh frequency (the terms left out are of second
    order in the loss factors; measured <= 3.4e-5 of the largest entry at 200 Hz and
    <= 1.0e-3 at 1,100 Hz, the real part within 2.1e-4 of K_s); without the housing's
    damping, the bearing damper in series with the bore's spring."""
    model = build(vehicle, options=BuildOptions(housing="series", housing_series="per_bore"))
    model.solve_static()
    spec = dm.DampingSpec()
    d_b = bearing_damping_6x6(spec.bearing)[np.ix_(IDX, IDX)]
    for name in ("B1", "B5", "B9"):
        bearing = model.box.bearings[name]
        bore = housing.bores[bearing.bore_name]
        t = offset_transform(model.frame.rotation, np.subtract(
            vehicle.shafts[bearing.shaft].point(bearing.position), bore.position))
        k_b = bearing.stiffness.law.stiffness_matrix(np.zeros(5))
        k_s = bearing.stiffness.stiffness_matrix(np.zeros(5))
        for on in (True, False):
            d_s = model.bearing_damping(name, spec.bearing, housing=on)[1][np.ix_(IDX, IDX)]
            for f, tol in ((200.0, 1e-3), (1100.0, 3e-3)):
                w = 2 * np.pi * f
                a = housing.stiffness + 1j * w * (housing.damping_matrix() if on else 0.0)
                c6 = bore.rows @ np.linalg.solve(a, bore.rows.T.astype(complex))
                z = series_impedance(k_b, d_b, (t @ c6 @ t.T)[np.ix_(IDX, IDX)], w)
                err = np.abs(z.imag / w - d_s).max() / np.abs(d_s).max()
                assert err < tol, (name, on, f)
                assert np.abs(z.real - k_s).max() < tol * np.abs(k_s).max(), (name, on, f)
        # the housing's damper dominates the D4 bearings' (10 N s/m) in series, and acts
        # without a bearing damper too: D_s = (bearing part) + (bore part)
        d_on = model.bearing_damping(name, spec.bearing)[1][np.ix_(IDX, IDX)]
        assert np.all(np.diag(d_on)[:2] > 4 * np.diag(d_s)[:2]), name
        d_bore = model.bearing_damping(name, None)[1][np.ix_(IDX, IDX)]
        assert np.abs(d_bore + d_s - d_on).max() <= 1e-9 * np.abs(d_on).max(), name
        assert not np.any(model.bearing_damping(name, None, housing=False)[1]), name


@pytest.fixture(scope="module")
def damped_box(vehicle, housing, tmp_path_factory):
    """The vehicle with a strongly damped housing (loss factor w beta = 0.2 at 200 Hz), so
    that the housing's damping changes the engine-order response by 0.5-20 %."""
    path = tmp_path_factory.mktemp("housing") / "damped.npz"
    damped = dataclasses.replace(housing, damping=HousingDamping(modal_ratio=0.02, beta=1.6e-4))
    return dataclasses.replace(vehicle, housing_model=str(damped.save(path)))


SIGNALS = ("A-B.force", "C-E.force", "B2.force.y", "B5.force.x", "B8.force.y", "B9.force.y")


def _engine_order(box, housing, on):
    run = dm.simulate(box, duration=0.1, step=2e-5, discard=0.04, housing=housing,
                      damping=dm.DampingSpec(housing=on), progress=False,
                      options=BuildOptions(**TRANSIENT))
    return {name: run.harmonic(name, 200.0) for name in SIGNALS}


def test_series_and_flexible_agree_with_the_same_housing_damping(damped_box):
    """Acceptance (issue 18): coupled series and flexible couplings with the same damping
    agree at the engine order within 1 % (forces, time integration; measured <= 0.15 %),
    and the series coupling's damping-only change (housing damping on minus off, complex
    harmonic) is the flexible's within 10 % (measured 0.4-6 %). Without the housing's
    damping the series coupling misses it (B9: -17 %)."""
    flex_on, flex_off, series_on, series_off = (
        _engine_order(damped_box, h, on) for h in ("flexible", "series") for on in (True, False))
    for name in SIGNALS:
        assert abs(series_on[name]) == pytest.approx(abs(flex_on[name]), rel=0.01), name
        delta_flex, delta_series = flex_on[name] - flex_off[name], series_on[name] - series_off[name]
        assert abs(delta_series - delta_flex) < 0.1 * abs(delta_flex), name
    assert abs(series_off["B9.force.y"]) < 0.9 * abs(flex_on["B9.force.y"])
