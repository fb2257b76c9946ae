"""Mesh damping models: the damping article's eq. 2 by hand numbers, all three models.

References
----------
The damping article (Ebrahimi), eq. 2: C = 2 xi sqrt(k m_e) with the equivalent mass
m_e = J_p J_g / (J_p r_g^2 + J_g r_p^2) of pinion and gear on their base radii (the
printed equation is dimensionally garbled; see drivetrain_mbs.components.gearing.mesh_damping).
Its three models: constant, proportional to the mean and to the time-varying stiffness.
"""

import dataclasses
import math

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.mesh_damping import equivalent_mass, ratio_damping
from drivetrain_mbs.exudyn_model.mesh_law import mesh_law_for


@pytest.fixture(scope="module")
def pair():
    return dm.examples.ev_two_stage().meshes["G1-G2"]


def test_eq_2_by_hand():
    """xi = 0.05, k = 5e8 N/m, J_p = 1e-3, J_g = 4e-3 kg m^2, r_p = 30 mm, r_g = 60 mm:
    m_e = 1 / (0.9 + 0.9) kg = 0.5556 kg, C = 0.1 sqrt(5e8 / 1.8) = 1666.67 N s/m."""
    assert ratio_damping(0.05, 5e8, 1 / 1.8) == pytest.approx(1666.6667, rel=1e-6)
    g = dict(normal_module=2e-3, pressure_angle=math.radians(20), face_width=0.02)
    hand = dm.GearPair(dm.Gear("P", 30, **g), dm.Gear("G", 60, **g))
    r_p, r_g = hand.gear_a.base_diameter / 2, hand.gear_b.base_diameter / 2
    m_e = equivalent_mass(hand, 1e-3, 4e-3)
    assert m_e == pytest.approx(1e-3 * 4e-3 / (1e-3 * r_g ** 2 + 4e-3 * r_p ** 2))
    curve = dm.mesh_damping(hand, "proportional", damping_ratio=0.05, inertia_a=1e-3,
                            inertia_b=4e-3, points=36)
    k_mean = dm.mesh_stiffness(hand, points=36).mean
    assert curve.mean == pytest.approx(2 * 0.05 * math.sqrt(k_mean * m_e))


def test_the_three_models(pair):
    const = dm.mesh_damping(pair, "constant", coefficient=1000.0, points=60)
    assert np.all(const.damping == 1000.0) and const.model == "constant"
    prop = dm.mesh_damping(pair, "proportional", damping_ratio=0.07, points=60)
    assert np.ptp(prop.damping) == 0.0
    tv = dm.mesh_damping(pair, "time_varying", damping_ratio=0.07, points=60)
    ks = dm.mesh_stiffness(pair, points=60)
    assert np.allclose(tv.damping / ks.stiffness, prop.mean / ks.mean)
    assert tv.mean == pytest.approx(prop.mean)
    assert np.ptp(tv.damping) > 0
    # the gear blanks' inertias by default
    j_a = pair.gear_a.blank_mass_properties()[1]
    j_b = pair.gear_b.blank_mass_properties()[1]
    assert prop.equivalent_mass == pytest.approx(equivalent_mass(pair, j_a, j_b))
    assert 100 < prop.mean < 1e4  # the article's typical range 1e2..1e4 N s/m


def test_pair_damping_slot_and_errors(pair):
    damped = dm.GearPair(pair.gear_a, pair.gear_b, pair.center_distance,
                         damping=dm.MeshDamping("constant", coefficient=500.0))
    assert dm.mesh_damping(damped).mean == 500.0
    with pytest.raises(dm.ModelError) as info:
        dm.mesh_damping(pair)
    assert info.value.path == "model"
    with pytest.raises(dm.ModelError) as info:
        dm.MeshDamping("proportional")
    assert info.value.path == "damping_ratio"
    with pytest.raises(dm.ModelError) as info:
        dm.MeshDamping("viscous")
    assert info.value.path == "model"
    with pytest.raises(dm.ModelError) as info:
        dm.GearPair(pair.gear_a, pair.gear_b, damping="1000")
    assert info.value.path == "meshes.G1-G2.damping"


@pytest.mark.parametrize("model", ["proportional", "time_varying"])
def test_a_precomputed_loaded_stiffness_gives_the_same_damping(model):
    """`mesh_damping(..., stiffness=transmission_error(pair, T))` equals the damping computed
    from `mesh_stiffness(pair, T)`, exactly: both are the tangent stiffness of the same loaded
    contact solution (`drivetrain_mbs.components.gearing.mesh_stiffness`, module docstring), and the
    damping reads the curve's ``stiffness`` (a `TransmissionError`'s own ``mean`` is the STE's).
    `mesh_law_for` passes its loaded curve so: the law's damping is the directly computed one.
    The crowned EV pair at its operating torque, whose loaded stiffness differs from the
    unloaded one, so that the torque matters."""
    box = dm.examples.ev_two_stage()
    state = box.operating_state().meshes["G1-G2"]
    torque = abs(state.torque_a)
    pair = dataclasses.replace(box.meshes["G1-G2"],
                               damping=dm.MeshDamping(model, damping_ratio=0.07))
    direct = dm.mesh_damping(pair, torque=torque, points=60)
    reused = dm.mesh_damping(pair, torque=torque, points=60,
                             stiffness=dm.transmission_error(pair, torque, points=60))
    assert np.array_equal(reused.damping, direct.damping)
    assert np.array_equal(reused.angle, direct.angle)
    assert reused.mean_stiffness == direct.mean_stiffness
    assert abs(dm.mesh_damping(pair, points=60).mean / direct.mean - 1.0) > 1e-3  # unloaded
    law = mesh_law_for(pair, state, points=60)
    assert law.damping == direct.mean
    assert law.proportional_damping == (model == "time_varying")
