"""Data laws (diagonal, power law, tables), the compact native form, model files.

The power law is checked against its definition k = a F^n; the table law
against its nodes and against direct numerical integration of
delta = int dF / k(F); the compact form against the full laws it is fitted
to, and its symbolic expression (built with ``exudyn.symbolic``) against its
numeric forces.
"""

import dataclasses
import math
import types

import numpy as np
import pytest
from scipy.integrate import quad

import drivetrain_mbs as dm
from drivetrain_mbs import ModelError
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.units import deg, mm, rpm

B6210 = dm.DeepGrooveBallBearing(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, ball_count=10,
                                 ball_diameter=12.7 * mm, designation="6210")
TABLE = dm.StiffnessTable(speeds=(0.0, 2000 * rpm, 4000 * rpm),
                          radial=((1.0e8, 2.0e8, 3.0e8), (1.2e8, 2.2e8, 3.2e8),
                                  (1.4e8, 2.6e8, 3.4e8)),
                          axial=((1e7, 3e7, 4e7),) * 3, tilting=(1e4, 2e4, 3e4),
                          loads=(100.0, 2000.0, 8000.0))


def _fd(law, u, speed=0.0, h=1e-9):
    out = np.zeros((5, 5))
    for j in range(5):
        e = np.zeros(5)
        e[j] = h
        out[:, j] = -(law.forces(u + e, speed) - law.forces(u - e, speed)) / (2 * h)
    return out


def test_diagonal_law():
    law = dm.DiagonalStiffness(2e8, 1e8, 3e7, 1e4, 2e4)
    u = np.array([1e-6, 2e-6, -1e-6, 1e-4, -1e-4])
    assert np.allclose(law.forces(u), -np.array([200.0, 200.0, -30.0, 1.0, -2.0]))
    assert np.allclose(law.displacement_for_load(-law.forces(u)), u)
    assert law.carries_axial_load and law.carries_moment
    assert not dm.DiagonalStiffness(2e8, 1e8).carries_axial_load
    with pytest.raises(ModelError) as info:
        dm.DiagonalStiffness(2e8, 1e8).displacement_for_load([0, 0, 5.0, 0, 0])
    assert info.value.path == "load"
    with pytest.raises(ModelError) as info:
        dm.DiagonalStiffness(2e8, -1.0)
    assert info.value.path == "y"


@pytest.mark.parametrize("n", [0.0, 1 / 3, 0.1, 0.5])
def test_power_law_stiffness_is_a_times_f_to_the_n(n):
    law = dm.PowerLawStiffness(radial_coefficient=3e8 / 1000.0 ** n, radial_exponent=n,
                               axial_coefficient=1e8 / 1000.0 ** n, axial_exponent=n)
    for f in (50.0, 1000.0, 20000.0):
        k = law.stiffness_at([f, 0, 0, 0, 0])
        assert k[0, 0] == pytest.approx(3e8 * (f / 1000.0) ** n, rel=1e-8)
        assert law.stiffness_at([0, 0, f, 0, 0])[2, 2] == pytest.approx(1e8 * (f / 1000) ** n,
                                                                       rel=1e-8)
    u = np.array([5e-6, -3e-6, 2e-6, 0.0, 0.0])
    assert np.allclose(law.stiffness_matrix(u), _fd(law, u), rtol=1e-6, atol=1.0)


def test_power_law_validation():
    with pytest.raises(ModelError) as info:
        dm.PowerLawStiffness(radial_coefficient=1e7, radial_exponent=1.0)
    assert info.value.path == "radial_exponent"


def test_table_law_interpolates_speed_and_integrates_load():
    """Between rows linear in speed; along load the tangent is k(F) at the load itself."""
    speed = 1000 * rpm  # halfway between the first two rows
    for f, k_expected in ((100.0, 1.1e8), (2000.0, 2.1e8), (8000.0, 3.1e8), (5000.0, 2.6e8),
                          (20000.0, 3.1e8)):
        assert TABLE.stiffness_at([f, 0, 0, 0, 0], speed)[0, 0] == pytest.approx(k_expected)
    # deflection = integral of dF / k(F) (k constant below the first node)
    def k_of(f):
        return np.interp(f, (0.0, 100.0, 2000.0, 8000.0), (1.1e8, 1.1e8, 2.1e8, 3.1e8))
    delta = quad(lambda f: 1.0 / k_of(f), 0.0, 5000.0, points=(100.0, 2000.0))[0]
    assert TABLE.displacement_for_load([5000.0, 0, 0, 0, 0], speed)[0] == pytest.approx(delta)
    assert TABLE.stiffness_at([0, 0, 0, 0, 1.0], 3000 * rpm)[4, 4] == pytest.approx(2.5e4)
    assert TABLE.stiffness_at([0, 0, 0, 0, 1.0], 9000 * rpm)[4, 4] == pytest.approx(3e4)  # clamped
    u = np.array([12e-6, 5e-6, 3e-6, 1e-4, 0.0])
    assert np.allclose(TABLE.stiffness_matrix(u, speed), _fd(TABLE, u, speed), rtol=1e-5)


def test_table_law_without_loads_and_errors():
    law = dm.StiffnessTable(speeds=(0.0, 100.0), radial=(1e8, 2e8), axial=(1e7, 1e7))
    assert law.stiffness_matrix(np.zeros(5), 50.0)[0, 0] == pytest.approx(1.5e8)
    assert not law.carries_moment and law.carries_axial_load
    for kwargs, path in ((dict(speeds=(0.0, 0.0), radial=(1e8, 1e8)), "speeds"),
                         (dict(speeds=(0.0,), radial=(1e8, 2e8)), "radial"),
                         (dict(speeds=(0.0,), radial=((1e8,),), loads=(1.0, 2.0)), "radial[0]"),
                         (dict(speeds=(0.0,), radial=(0.0,)), "radial")):
        with pytest.raises(ModelError) as info:
            dm.StiffnessTable(**kwargs)
        assert info.value.path == path


def test_data_laws_compact_exactly():
    for law in (dm.ConstantStiffness(2e8, 3e7, 1e4), dm.DiagonalStiffness(2e8, 1e8, 3e7, 1e4, 2e4),
                dm.PowerLawStiffness(2e7, 1 / 3, 1e7, 1 / 3, 1e4),
                dm.StiffnessTable(speeds=(0.0, 1000.0), radial=(1e8, 2e8), tilting=(1e3, 2e3))):
        compact = law.compact(speed=500.0)
        for u in (np.array([3e-6, -1e-6, 2e-6, 1e-4, 2e-4]), np.array([4e-5, 2e-5, 0, 0, 0])):
            assert np.allclose(compact.forces(u), law.forces(u, 500.0), rtol=1e-9, atol=1e-9)
        assert law.compact_error(500.0).max_force_error < 1e-9


def test_compact_fit_of_a_deep_groove_bearing():
    """Radial power law 1.5 without gap at zero clearance; radial cases within 0.5 %."""
    compact = B6210.compact()
    assert compact.radial.exponent == pytest.approx(1.5, abs=1e-6)
    assert abs(compact.radial.gap) < 1e-9
    report = B6210.compact_error()
    radial = [i for i, label in enumerate(report.labels) if label.startswith("radial")]
    assert report.force_error[radial].max() < 0.005
    assert "force %" in report.summary()


def test_compact_fit_at_an_operating_point_is_exact_there():
    """Force and tangent of the full law at the operating point; near it within a few %."""
    for law, u0 in ((B6210, [15e-6, 0, 0, 0, 0]),
                    (dm.AngularContactBallBearing(50 * mm, 90 * mm, 20 * mm, 40e3, 30e3),
                     [20e-6, 0, 25e-6, 0, 0]),
                    (dm.TaperedRollerBearing(80 * mm, 110 * mm, 20 * mm, 77e3, 132e3),
                     [10e-6, 0, 20e-6, 0, 0])):
        for speed in (0.0, 6000 * rpm):
            compact = law.compact(speed, displacement=u0)
            f, k = law.forces_and_stiffness(u0, speed)
            f_c, k_c = compact.forces_and_stiffness(u0)
            assert np.allclose(f_c, f, rtol=1e-9, atol=1e-6)
            assert np.allclose(k_c, k, rtol=1e-9, atol=1e-3 * np.abs(k).max())
            report = law.compact_error(speed, compact=compact)
            vibration = [i for i, s in enumerate(report.labels) if "um" in s]
            assert report.force_error[vibration].max() < 0.01


def test_compact_error_summary_names_cases_without_an_equilibrium():
    """A compact angular-contact fit cannot carry 1.25 x its load at speed: said in words."""
    law = dm.AngularContactBallBearing(50 * mm, 90 * mm, 20 * mm, 40e3, 30e3, ball_count=16,
                                       ball_diameter=11 * mm, contact_angle=40 * deg)
    compact = law.compact(6000 * rpm, displacement=[15e-6, 0, 20e-6, 0, 0])
    report = law.compact_error(6000 * rpm, compact=compact)
    failed = [label for label, d in zip(report.labels, report.displacement_error)
              if not np.isfinite(d)]
    assert failed and "1.2 x operating load" in failed
    text = report.summary()
    assert "nan" not in text and "no equil." in text
    assert text.count("no equil.") == len(failed) + 1  # the rows and the footnote


def test_compact_expression_evaluates_like_the_forces():
    """The connector's symbolic form: exudyn.symbolic and plain math give the numeric forces."""
    compact = B6210.compact(speed=3000 * rpm, displacement=[12e-6, 3e-6, 4e-6, 1e-4, 0])
    u = [14e-6, -2e-6, 6e-6, 2e-4, -1e-4]
    plain = types.SimpleNamespace(sqrt=math.sqrt, max=max, pow=math.pow)
    assert np.allclose([float(e) for e in compact.expression(u, plain)], compact.forces(u),
                       rtol=1e-9, atol=1e-9)
    esym = pytest.importorskip("exudyn").symbolic
    values = [esym.Real(v) for v in u]
    out = [e.Evaluate() if hasattr(e, "Evaluate") else float(e)
           for e in compact.expression(values, esym)]
    assert np.allclose(out, compact.forces(u), rtol=1e-9, atol=1e-9)


def test_compact_law_validation_and_tangent():
    law = dm.CompactStiffness(radial=dm.PowerLaw(2e10, 1.5, 4e-6),
                              axial_positive=dm.PowerLaw(1e10, 1.5, -2e-6),
                              tilting=dm.PowerLaw(1e7, 1.2, 1e-4))
    u = np.array([9e-6, 4e-6, 3e-6, 3e-4, 2e-4])
    assert np.allclose(law.stiffness_matrix(u), _fd(law, u), rtol=1e-6)
    assert law.forces([0, 0, 0, 0, 0])[2] == pytest.approx(-1e10 * (2e-6) ** 1.5)  # preload
    with pytest.raises(ModelError) as info:
        dm.PowerLaw(1e10, 0.5)
    assert info.value.path == "exponent"
    with pytest.raises(ModelError) as info:
        dm.CompactStiffness(matrix=((0.0,) * 5,) * 4)
    assert info.value.path == "matrix"


def _rolling_box():
    box = dm.examples.ev_two_stage(rolling=True)
    bearings = list(box.bearings.values())
    laws = {"B3": dm.AngularContactBallBearing(45 * mm, 85 * mm, 19 * mm, 40e3, 28e3,
                                               contact_angle=25 * deg, axial_clearance=-5e-6,
                                               orientation=-1),
            "B4": dm.CylindricalRollerBearing(45 * mm, 85 * mm, 19 * mm, 60e3, 60e3, slices=12),
            "B5": dm.DiagonalStiffness(2e8, 1.5e8, 3e7, 1e4, 2e4),
            "B6": dm.PowerLawStiffness(2e7, 1 / 3, 1e7, 1 / 3, 1e4),
            "B2": TABLE, "B8": B6210.compact(1000.0, load=[2000.0, 0, 300.0, 0, 0])}
    new = [dataclasses.replace(b, stiffness=laws.get(b.name, b.stiffness)) for b in bearings]
    return dataclasses.replace(box, bearings=new)


def test_every_law_round_trips_through_a_model_file(tmp_path):
    box = _rolling_box()
    box.save(tmp_path / "m.toml")
    again = dm.Gearbox.load(tmp_path / "m.toml")
    assert again == box
    assert again.bearings["B8"].stiffness.radial == box.bearings["B8"].stiffness.radial
    again.save(tmp_path / "copy.toml")
    assert (tmp_path / "copy.toml").read_text() == (tmp_path / "m.toml").read_text()


def test_model_file_errors_inside_laws_name_the_key():
    doc = gearbox_to_dict(_rolling_box())
    bad = dict(doc)
    bad["bearings"] = {**doc["bearings"], "B8": {**doc["bearings"]["B8"]}}
    stiff = dict(doc["bearings"]["B8"]["stiffness"])
    stiff["radial"] = {**stiff["radial"], "coefficent": 1.0}
    bad["bearings"]["B8"]["stiffness"] = stiff
    with pytest.raises(ModelError) as info:
        gearbox_from_dict(bad)
    assert info.value.path == "bearings.B8.stiffness.radial.coefficent"
    stiff["radial"] = {"coefficient": 1e10, "exponent": 5.0}
    with pytest.raises(ModelError) as info:
        gearbox_from_dict(bad)
    assert info.value.path == "bearings.B8.stiffness.radial.exponent"
    ball = dict(doc["bearings"]["B1"]["stiffness"], ball_diameter=30e-3)
    bad["bearings"]["B1"] = {**doc["bearings"]["B1"], "stiffness": ball}
    with pytest.raises(ModelError) as info:
        gearbox_from_dict(bad)
    assert info.value.path == "bearings.B1.stiffness.ball_diameter"
