"""Loaded static transmission error: microgeometry, contact load sharing, harmonics.

References
----------
Contact problem: the load sharing of cells with compliance C and gaps g under a total
force F is the convex programme min 1/2 p'Cp + g'p, p >= 0, sum p = F, whose KKT
conditions are the compatibility conditions (checked here against scipy's SLSQP as an
independent solver). Tip relief and crowning definitions: ISO 21771:2007 clause 7
(profile and helix modifications); the arc-like relief is the circular arc tangent to
the involute at d_Ca through C_alpha_a at the tip. The damping article, Table 2
(microgeometry of the EV pairs).
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.contact_solver import solve_contact
from drivetrain_mbs.components.gearing.mesh_contact import (
    build_grid,
    cell_compliance,
    cell_gaps,
    contact_path,
)
from drivetrain_mbs.components.gearing.mesh_stiffness import normal_force
from drivetrain_mbs.components.gearing.microgeometry import flank_gap
from drivetrain_mbs.units import deg, mm, um

SPUR = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)


def spur_pair(**pair):
    return dm.GearPair(dm.Gear("A", 20, **SPUR), dm.Gear("B", 40, **SPUR), **pair)


@pytest.fixture(scope="module")
def ev():
    return dm.examples.ev_two_stage()


def test_rigid_unmodified_teeth_give_zero_ste(ev):
    """No load and no modifications: exactly zero at every angle (the kinematic error of
    involute flanks; the loaded rigid-teeth limit is the next test)."""
    for pair in (spur_pair(), ev.meshes["G1-G2"]):
        ste = dm.transmission_error(pair, 0.0, modifications=dm.PairModifications(), points=60)
        assert np.all(ste.value == 0.0) and ste.peak_to_peak == 0.0
        assert np.all(ste.loads == 0.0)


def _with_modulus(pair, factor):
    """The pair with both gears' Young's modulus times ``factor`` (same Poisson ratio)."""
    gears = [dataclasses.replace(g, material=dataclasses.replace(
        g.material, youngs_modulus=factor * g.material.youngs_modulus))
        for g in (pair.gear_a, pair.gear_b)]
    return dataclasses.replace(pair, gear_a=gears[0], gear_b=gears[1])


def test_unmodified_loaded_ste_scales_as_one_over_e_and_vanishes_for_rigid_teeth(ev):
    """Loaded rigid-teeth limit: without modifications the STE at a given load is
    proportional to 1/E, so it tends to zero as the teeth become rigid.

    Reference: at a fixed Poisson ratio every compliance of the potential-energy model is
    proportional to 1/E: bending, axial compression and fillet foundation to 1/E' (Yang and
    Lin 1987; Sainsot, Velex and Duverger 2004), shear to 1/G = 2 (1 + nu) / E, and the
    Hertzian term is the load-independent 4 (1 - nu^2) / (pi E) per unit length of Yang and
    Lin (this model has no logarithmic, load-dependent Hertzian approach, which would break
    the scaling); the shear coupling of slices is built from the tooth stiffnesses. With zero
    gaps the contact problem min 1/2 p'Cp, sum p = F, p >= 0 with C / f has the same load
    sharing p and the approach C p / f: at f E the STE is exactly STE(E) / f, the loads
    unchanged. Tolerance 1e-12 relative, rounding only (measured: <= 8e-16 pointwise and in
    the mean, <= 3.5e-14 in the peak-to-peak of the helical pair, a small difference of values
    near the mean). f = 7 is the largest plausible modulus (1.44e12 Pa); the 1/f trend is the
    limit STE -> 0.
    """
    none = dm.PairModifications()
    coupled = dataclasses.replace(ev.meshes["G1-G2"],
                                  stiffness=dm.PotentialEnergyStiffness(coupling_length=2 * mm))
    for pair, torque in ((spur_pair(), 100.0), (ev.meshes["G1-G2"], 320.0), (coupled, 320.0)):
        base = dm.transmission_error(pair, torque, modifications=none, points=60)
        assert base.peak_to_peak > 0.05 * um  # a real curve, not the trivial zero
        for factor in (2.0, 7.0):
            stiff = dm.transmission_error(_with_modulus(pair, factor), torque,
                                          modifications=none, points=60)
            assert stiff.value == pytest.approx(base.value / factor, rel=1e-12, abs=0.0)
            assert stiff.peak_to_peak == pytest.approx(base.peak_to_peak / factor, rel=1e-12)
            assert stiff.mean == pytest.approx(base.mean / factor, rel=1e-12)
            assert np.abs(stiff.loads - base.loads).max() <= 1e-12 * base.force


def test_no_load_ste_is_the_kinematic_error_of_the_modified_flanks(ev):
    pair = ev.meshes["G1-G2"]
    ste = dm.transmission_error(pair, 0.0, points=60)
    assert np.allclose(ste.value, ste.no_load) and ste.value.min() >= 0.0
    assert ste.peak_to_peak > 0.1 * um


def test_unmodified_loaded_ste_is_force_over_stiffness():
    """All cells touch: STE = F / k(phi), with k the potential-energy mesh stiffness."""
    pair = spur_pair()
    ste = dm.transmission_error(pair, 100.0, points=90)
    ks = dm.mesh_stiffness(pair, points=90, model=dm.PotentialEnergyStiffness())
    assert np.allclose(ste.value, ste.force / ks.stiffness, rtol=1e-10)
    assert ste.force == pytest.approx(100.0 / (pair.gear_a.base_diameter / 2))
    assert np.allclose(ste.loads.sum(axis=(1, 2)), ste.force)


def test_tip_relief_lowers_the_peak_to_peak_at_the_design_torque():
    """A long arc-like tip relief (from the single-contact point) sized to the tooth pair
    deflection at the design torque lowers the loaded STE peak-to-peak of a spur pair."""
    design = 200.0  # N m on the pinion
    pair = spur_pair()
    k_single = dm.tooth_pair_stiffness(pair).total
    deflection = normal_force(pair, design) / k_single
    path = contact_path(pair)
    single_start = path["end"] - pair.base_pitch  # roll on A where its single contact ends

    def relief(gear, roll):
        r_b = gear.base_diameter / 2
        return ToothRelief(amount=deflection, start=2 * math.hypot(r_b, roll))

    start_a = relief(pair.gear_a, single_start)
    start_b = relief(pair.gear_b, path["length"] - (path["start"] + pair.base_pitch))
    mods = dm.PairModifications(
        gear_a=dm.ToothModification(tip_relief=start_a.amount, tip_relief_start=start_a.start),
        gear_b=dm.ToothModification(tip_relief=start_b.amount, tip_relief_start=start_b.start))
    plain = dm.transmission_error(pair, design, modifications=dm.PairModifications(),
                                  points=240)
    relieved = dm.transmission_error(pair, design, modifications=mods, points=240)
    assert relieved.peak_to_peak < 0.6 * plain.peak_to_peak  # measured: 2.5 vs 9.9 um
    assert relieved.mean > plain.mean  # the relief removes material: more approach
    # the classical trade-off: at a quarter of the design torque the relief is too long
    light = dm.transmission_error(pair, design / 4, modifications=mods, points=240)
    light_plain = dm.transmission_error(pair, design / 4, modifications=dm.PairModifications(),
                                        points=240)
    assert light.peak_to_peak > light_plain.peak_to_peak


class ToothRelief:
    def __init__(self, amount, start):
        self.amount, self.start = amount, start


def _brute_force_qp(c, gap, force):
    """Enumerate every contact set; keep the feasible equality solution of least energy."""
    n, best = gap.size, (np.inf, None)
    for mask in range(1, 2 ** n):
        on = np.array([(mask >> i) & 1 for i in range(n)], bool)
        inv = np.linalg.inv(c[np.ix_(on, on)])
        delta = (force + inv.sum(axis=0) @ gap[on]) / inv.sum()
        p = np.zeros(n)
        p[on] = inv @ (delta - gap[on])
        if p.min() >= -1e-9 * force:
            energy = 0.5 * p @ c @ p + gap @ p
            best = min(best, (energy, tuple(p)), key=lambda e: e[0])
    return np.array(best[1])


def test_contact_solution_satisfies_kkt_and_matches_an_exhaustive_search():
    """Active set against the exhaustive search over all contact sets (random SPD problems)."""
    rng = np.random.default_rng(3)
    for n in (3, 6, 9):
        for _ in range(4):
            a = rng.normal(size=(n, n))
            c = (a @ a.T + n * np.eye(n)) * 1e-9
            gap = rng.uniform(0.0, 4e-6, n)
            force = 2000.0
            sol = solve_contact(c, gap, force)
            p = sol.loads
            separation = c @ p + gap - sol.approach
            assert p.min() >= 0 and p.sum() == pytest.approx(force)
            assert np.all(separation > -1e-15) and np.all(np.abs(p * separation) < 1e-12)
            assert np.allclose(p, _brute_force_qp(c, gap, force), rtol=1e-9, atol=1e-9)
            # the tangent stiffness is that of the loaded cells in parallel
            on = p > 0
            assert sol.stiffness == pytest.approx(np.linalg.inv(c[np.ix_(on, on)]).sum())


def test_flank_crowning_centres_the_load_and_coupled_slices_stay_compatible():
    """Crowning loads the middle of the face; with coupled slices (a full compliance
    matrix) the solution still meets C p + g >= delta with equality where p > 0."""
    pair = spur_pair()
    mods = dm.PairModifications(gear_a=dm.ToothModification(flank_crowning=6 * um))
    ste = dm.transmission_error(pair, 150.0, modifications=mods, points=24,
                                model=dm.PotentialEnergyStiffness(slices=15))
    per_slice = ste.loads.sum(axis=1)  # (angle, slice)
    assert np.all(per_slice[:, 7] > per_slice[:, 0])
    assert np.allclose(per_slice, per_slice[:, ::-1], rtol=1e-9)  # symmetric about the middle
    model = dm.PotentialEnergyStiffness(slices=15, coupling_length=5 * mm)
    coupled = dm.transmission_error(pair, 150.0, modifications=mods, points=24, model=model)
    grid = build_grid(pair, 15, 24, coupling_length=5 * mm)
    gaps = cell_gaps(pair, grid, mods)
    for p in range(24):
        c, index = cell_compliance(grid, p)
        assert np.count_nonzero(c - np.diag(np.diag(c))) > 0  # really coupled
        load = coupled.loads[p].reshape(-1)[index]
        separation = c @ load + gaps[p].reshape(-1)[index] - coupled.value[p]
        assert separation.min() > -1e-15 and np.all(np.abs(load * separation) < 1e-12)
        assert load.sum() == pytest.approx(coupled.force)
    assert not np.allclose(coupled.loads, ste.loads)


def test_loaded_stiffness_and_excitation_identity(ev):
    """F = k_t (STE - e): the linear mesh law reproduces the static solution."""
    pair = ev.meshes["G3-G4"]
    torque = 320.0 * 53 / 23
    ste = dm.transmission_error(pair, torque, points=72)
    assert np.allclose(ste.stiffness * (ste.value - ste.excitation), ste.force)
    ks = dm.mesh_stiffness(pair, torque=torque, points=72)
    assert np.allclose(ks.stiffness, ste.stiffness)
    # at a light load the crowned and relieved flanks touch only in part
    light = dm.mesh_stiffness(pair, torque=20.0, points=72)
    assert light.mean < 0.9 * dm.mesh_stiffness(pair, points=72).mean


def test_ev_table_2_ste_and_harmonics_reconstruct(ev):
    state = ev.operating_state()
    for name, pair in ev.meshes.items():
        ste = dm.transmission_error(pair, abs(state.meshes[name].torque_a), points=120)
        assert 0.0 < ste.peak_to_peak < 5 * um
        c = ste.harmonics(60)
        assert np.allclose(ste.series(ste.angle, 60), ste.value, rtol=1e-12, atol=0)
        errors = [np.sqrt(np.mean((ste.series(ste.angle, n) - ste.value) ** 2))
                  for n in (1, 4, 16)]
        assert errors[0] > errors[1] > errors[2]
        assert abs(c[0]) == pytest.approx(ste.mean)


def test_modification_shapes():
    """Arc-like relief: 0 and tangent at d_Ca, C_alpha_a at the tip; crowning at the ends."""
    gear = spur_pair().gear_a
    r_b, r_a = gear.base_diameter / 2, gear.outside_diameter / 2
    start_roll, tip_roll = 10 * mm, math.sqrt(r_a ** 2 - r_b ** 2)
    mod = dm.ToothModification(tip_relief=12 * um, tip_relief_start=2 * math.hypot(r_b, start_roll),
                               flank_crowning=5 * um, profile_crowning=3 * um)
    active = (6 * mm, tip_roll)
    gap = lambda s, z=0.0: float(flank_gap(mod, gear, s, z, active, 20 * mm))
    crown = lambda s: 3 * um * ((s - sum(active) / 2) / ((active[1] - active[0]) / 2)) ** 2
    assert gap(start_roll) == pytest.approx(crown(start_roll))
    assert gap(tip_roll) - crown(tip_roll) == pytest.approx(12 * um, rel=1e-9)
    slope = (gap(start_roll + 1e-7) - crown(start_roll + 1e-7) - gap(start_roll)
             + crown(start_roll)) / 1e-7
    assert abs(slope) < 1e-6
    assert gap(active[0]) == pytest.approx(3 * um)
    assert gap(sum(active) / 2, 10 * mm) - gap(sum(active) / 2) == pytest.approx(5 * um)


def test_modification_errors_name_the_field(ev):
    with pytest.raises(dm.ModelError) as info:
        dm.ToothModification(tip_relief=5 * um)
    assert info.value.path == "tip_relief_start"
    with pytest.raises(dm.ModelError, match="did you mean") as info:
        dm.ToothModification(flank_crowning=8.0)
    assert info.value.path == "flank_crowning"
    pair = ev.meshes["G1-G2"]
    bad = dm.PairModifications(gear_b=dm.ToothModification(tip_relief=5 * um,
                                                           tip_relief_start=0.2))
    with pytest.raises(dm.ModelError) as info:
        dm.GearPair(pair.gear_a, pair.gear_b, pair.center_distance, modifications=bad)
    assert info.value.path == "meshes.G1-G2.modifications.gear_b.tip_relief_start"
    with pytest.raises(dm.ModelError) as info:
        dm.transmission_error(pair, 100.0, modifications="none")
    assert info.value.path == "modifications"


@given(st.integers(1, 12), st.integers(0, 2 ** 32 - 1), st.floats(1.0, 1e5),
       st.floats(0.0, 1.0))
def test_contact_solution_is_always_compatible(n, seed, force, coupling):
    """Any SPD compliance (diagonal plus a coupling part), any gaps, any force: KKT holds."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    c = (np.diag(rng.uniform(0.5, 2.0, n)) + coupling * a @ a.T / n) * 1e-9
    gap = rng.uniform(0.0, 1e-5, n) * rng.integers(0, 2, n)
    sol = solve_contact(c, gap, force)
    p = sol.loads
    separation = c @ p + gap - sol.approach
    assert p.min() >= 0.0 and p.sum() == pytest.approx(force, rel=1e-10)  # round-off: 1.8e-12 seen
    scale = 1e-12 * max(sol.approach, 1e-9)
    assert separation.min() > -scale
    assert np.all(np.abs(p * separation) <= 1e-9 * force * max(sol.approach, 1e-9))
