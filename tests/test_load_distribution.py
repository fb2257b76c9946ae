"""Load distribution over the face, K_Hbeta and flank pressure of a gear pair (issue 22).

References
----------
ISO 6336-1:2006 clause 7 (face load factor K_Hbeta = w_max / w_m), method C: for
the linear distribution of independent mesh springs c_gamma_beta per unit face
width under an effective misalignment F_beta_y,
K_Hbeta = 1 + F_beta_y c_gamma_beta b / (2 F_m) while the whole face carries
(K_Hbeta <= 2), else K_Hbeta = sqrt(2 F_beta_y c_gamma_beta b / F_m); annex E
derives the load distribution of the same spring model. Here F_beta_y is the
`Misalignment` F_beta_x (no running-in), F_m the normal force and c_gamma_beta
the model's own mean mesh stiffness per unit face width along the normal line of
action (`dm.mesh_stiffness(...).mean / b`), so both sides use one stiffness and
one force direction. The slices of `PotentialEnergyStiffness` are ISO's
independent springs only with ``coupling_length = 0``: the ISO checks use that,
and the last test documents what the shear coupling changes.
Hertzian pressure: Johnson, Contact Mechanics (1985) eq. 4.45,
p_0 = sqrt(w E* / (pi R)); ISO 6336-2:2006 eq. 3 / 4 give the nominal contact
stress at the pitch point, sigma_H0 = Z_H Z_E sqrt(F_t (u + 1) / (d_1 b u)) with
Z_H = sqrt(2 cos(beta_b) cos(alpha_wt) / (cos^2(alpha_t) sin(alpha_wt))) and
Z_E = sqrt(1 / (pi sum (1 - nu_i^2) / E_i)), the same Hertz formula for the whole
load on one tooth pair (Z_epsilon = Z_beta = 1 for a spur pair in single contact).
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import drivetrain_mbs as dm
from drivetrain_mbs.components.gearing.microgeometry import flank_gap
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.units import deg, mm, um

SPUR = dict(normal_module=3 * mm, pressure_angle=20 * deg, face_width=20 * mm)
NONE = dm.PairModifications()
TORQUE = 150.0  # N m on the 20-tooth pinion: F_n = 2.66 kN, about 133 N/mm


def spur_pair(**pair):
    return dm.GearPair(dm.Gear("A", 20, **SPUR), dm.Gear("B", 40, **SPUR), **pair)


def iso_face_load_factor(force, c, misalignment, width):
    """ISO 6336-1 clause 7, method C (both branches)."""
    k = 1.0 + misalignment * c * width / (2.0 * force)
    return k if k <= 2.0 else math.sqrt(2.0 * misalignment * c * width / force)


def iso_distribution(force, c, misalignment, width, z):
    """ISO's linear distribution w(z) of independent springs (annex E), the loaded part only
    when K_Hbeta > 2 (a triangle over b_cal = sqrt(2 F b / (c F_beta)))."""
    slope = c * misalignment / width
    if iso_face_load_factor(force, c, misalignment, width) <= 2.0:
        return force / width + slope * z
    loaded = math.sqrt(2.0 * force * width / (c * misalignment))
    return np.maximum(slope * (z - (width / 2.0 - loaded)), 0.0)


def independent_springs(c, gaps, force, slice_width):
    """Reference solve of independent slice springs: w_j = c max(delta - g_j, 0) with
    sum w_j db = F, delta by bracketing (scipy brentq) -- not the package's active set."""
    def excess(delta):
        return c * np.maximum(delta - gaps, 0.0).sum() * slice_width - force
    delta = brentq(excess, gaps.min(), gaps.max() + force / (c * slice_width), xtol=1e-18)
    return c * np.maximum(delta - gaps, 0.0)


@pytest.mark.parametrize("slices", [20, 40])
def test_misaligned_spur_pair_is_the_iso_linear_distribution_while_the_face_carries(slices):
    """F_beta_x = 10 um: K_Hbeta = 1.43 < 2. The period-mean line load at the slice centres
    equals ISO's line to rounding (measured 3e-16 of w_max; tolerance 5 %), and at every angle
    with that angle's stiffness c(phi). K_Hbeta: the slice value sits db/2 inside the face end,
    so it is exactly 1 + (K_ISO - 1)(1 - 1/S) (measured: 1.5 % below ISO at 20 slices, 0.75 %
    at 40; first-order convergence to ISO, within 3 % at the default 20 slices)."""
    pair, tilt = spur_pair(), 10 * um
    model = dm.PotentialEnergyStiffness(slices=slices)
    dist = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                modifications=NONE, points=36, model=model)
    unloaded = dm.mesh_stiffness(pair, points=36, model=model)
    b, force = pair.face_width, dist.force
    c = unloaded.mean / b
    expected = iso_distribution(force, c, tilt, b, dist.axial)
    assert np.abs(dist.mean_line_load - expected).max() < 0.05 * expected.max()
    assert np.allclose(dist.mean_line_load, expected, rtol=1e-12)
    for p, k in enumerate(unloaded.stiffness):  # each angle: ISO with c(phi) = k(phi) / b
        assert np.allclose(dist.line_load[p], iso_distribution(force, k / b, tilt, b, dist.axial),
                           rtol=1e-12)
    k_iso = iso_face_load_factor(force, c, tilt, b)
    assert 1.3 < k_iso < 2.0
    assert dist.face_load_factor == pytest.approx(k_iso, rel=0.03)
    assert dist.face_load_factor == pytest.approx(1.0 + (k_iso - 1.0) * (1.0 - 1.0 / slices),
                                                  rel=1e-12)
    assert dist.mean_load_centre == pytest.approx(c * tilt * b / (12.0 * force / b) * (1 - 1 / slices ** 2), rel=1e-9)


def test_partly_loaded_face_is_the_iso_triangle_at_every_angle():
    """F_beta_x = 40 um: K_Hbeta = 2.63 > 2, part of the face lifts off. At each angle the
    model is ISO's triangle with that angle's stiffness (the slice grid samples it: within 5 %
    of w_max; measured 3e-5 at 80 slices); the period-mean K_Hbeta converges to 0.8 % below
    ISO's value with the mean stiffness (the mean of triangles of c(phi) alternating between
    single and double tooth contact is not the triangle of the mean c), within 3 %
    (measured 1.6 % at 80 slices, 2.4 % at 40)."""
    pair, tilt, slices = spur_pair(), 40 * um, 80
    model = dm.PotentialEnergyStiffness(slices=slices)
    dist = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                modifications=NONE, points=36, model=model)
    unloaded = dm.mesh_stiffness(pair, points=36, model=model)
    b, force = pair.face_width, dist.force
    for p, k in enumerate(unloaded.stiffness):
        expected = iso_distribution(force, k / b, tilt, b, dist.axial)
        assert np.abs(dist.line_load[p] - expected).max() < 0.05 * expected.max()
        assert dist.line_load[p].sum() * b / slices == pytest.approx(force, rel=1e-12)
    k_iso = iso_face_load_factor(force, unloaded.mean / b, tilt, b)
    assert k_iso > 2.0 and np.all(dist.line_load[:, 0] == 0.0)
    assert dist.face_load_factor == pytest.approx(k_iso, rel=0.03)
    assert dist.face_load_factor < k_iso


@pytest.mark.parametrize("mesh", ["G1-G2", "G3-G4"])
def test_helical_ev_pairs_follow_iso_over_the_mesh_period(mesh):
    """The EV's helical pairs without their Table 2 flanks, F_beta_x = 30 um at 320 N m
    input: at one angle the inclined contact lines make the slices' stiffness uneven, but
    over the period the mean distribution is ISO's line with the mean stiffness (measured
    within 0.012 % of w_max on G1-G2, 0.04 % on G3-G4; tolerance 5 %), K_Hbeta within 3 %
    (measured 2.2 %, 1.7 % low: the slice-centre bias (K - 1)/S of 20 slices)."""
    box = dm.examples.ev_two_stage()
    pair = box.meshes[mesh]
    torque = abs(box.operating_state().meshes[mesh].torque_a)
    tilt = 30 * um
    dist = dm.load_distribution(pair, torque, misalignment=dm.Misalignment(tilt),
                                modifications=NONE, points=72)
    b, c = pair.face_width, dm.mesh_stiffness(pair, points=72).mean / pair.face_width
    expected = iso_distribution(dist.force, c, tilt, b, dist.axial)
    assert np.abs(dist.mean_line_load - expected).max() < 0.05 * expected.max()
    k_iso = iso_face_load_factor(dist.force, c, tilt, b)
    assert dist.face_load_factor == pytest.approx(k_iso, rel=0.03)
    slices = pair.stiffness.slices
    assert dist.face_load_factor == pytest.approx(1 + (k_iso - 1) * (1 - 1 / slices), rel=0.01)
    assert np.allclose(dist.line_load.sum(axis=1) * b / slices, dist.force, rtol=1e-12)


def test_a_helix_slope_equal_to_the_misalignment_centres_the_load():
    """f_Hbeta = F_beta_x cancels the tilt exactly (on gear A, on gear B, or half on each):
    the loads are the aligned pair's (K_Hbeta = 1, load centre in the middle) to rounding, and
    so are its STE and loaded stiffness; the opposite sign doubles the misalignment."""
    pair, tilt = spur_pair(), 10 * um
    tilted = dm.Misalignment(tilt)
    aligned = dm.load_distribution(pair, TORQUE, modifications=NONE, points=24)
    assert aligned.face_load_factor == pytest.approx(1.0, rel=1e-12)
    cases = [dm.PairModifications(gear_a=dm.ToothModification(helix_slope=tilt)),
             dm.PairModifications(gear_b=dm.ToothModification(helix_slope=tilt)),
             dm.PairModifications(gear_a=dm.ToothModification(helix_slope=tilt / 2),
                                  gear_b=dm.ToothModification(helix_slope=tilt / 2))]
    scale = aligned.line_load.max()
    for mods in cases:
        fixed = dm.load_distribution(pair, TORQUE, misalignment=tilted, modifications=mods,
                                     points=24)
        assert np.abs(fixed.line_load - aligned.line_load).max() < 1e-9 * scale
        assert abs(fixed.mean_load_centre) < 1e-9 * pair.face_width
    ste = dm.transmission_error(pair, TORQUE, modifications=cases[0], points=24,
                                misalignment=tilted)
    plain = dm.transmission_error(pair, TORQUE, modifications=NONE, points=24)
    assert np.abs(ste.value - plain.value).max() < 1e-9 * plain.value.max()
    assert np.allclose(ste.stiffness, plain.stiffness, rtol=1e-9)
    wrong = dm.PairModifications(gear_a=dm.ToothModification(helix_slope=-tilt))
    doubled = dm.load_distribution(pair, TORQUE, misalignment=tilted, modifications=wrong,
                                   points=24)
    twice = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(2 * tilt),
                                 modifications=NONE, points=24)
    assert np.allclose(doubled.line_load, twice.line_load, rtol=1e-9, atol=1e-9 * scale)


def test_crowning_lowers_k_h_beta_of_a_misaligned_pair_and_matches_independent_springs():
    """Under F_beta_x = 40 um a flank crowning of 10 um moves the load towards the face middle
    and lowers K_Hbeta (measured 2.58 -> 1.97 at 40 slices); aligned, the same crowning raises
    it above 1 (1.29: the price of crowning). Both against a reference solve of the independent slice springs with
    the crowned gap at every angle (1e-9 of w_max)."""
    pair, tilt, slices = spur_pair(), 40 * um, 40
    model = dm.PotentialEnergyStiffness(slices=slices)
    crowned = dm.PairModifications(gear_a=dm.ToothModification(flank_crowning=10 * um))
    plain = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                 modifications=NONE, points=24, model=model)
    crown = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                 modifications=crowned, points=24, model=model)
    assert crown.face_load_factor < 0.85 * plain.face_load_factor
    assert 0.0 < crown.mean_load_centre < plain.mean_load_centre
    unloaded = dm.mesh_stiffness(pair, points=24, model=model)
    z, b = crown.axial, pair.face_width
    gaps = 10 * um * (2 * z / b) ** 2 - tilt * z / b
    for p, k in enumerate(unloaded.stiffness):
        ref = independent_springs(k / b, gaps, crown.force, b / slices)
        assert np.abs(crown.line_load[p] - ref).max() < 1e-9 * ref.max()
    centred = dm.load_distribution(pair, TORQUE, modifications=crowned, points=24, model=model)
    assert centred.face_load_factor > 1.1 and abs(centred.mean_load_centre) < 1e-9 * b


@pytest.mark.parametrize("shape", ["linear", "arc"])
def test_end_relief_unloads_the_relieved_end_as_independent_springs_predict(shape):
    """A 15 um end relief over 4 mm at the +b/2 end of a pair tilted onto that end (F_beta_x
    = 20 um): the loads at every angle are those of independent springs with the relieved gap
    (reference solve, 1e-9 of w_max), and the end slice carries less than without relief."""
    pair, tilt, slices = spur_pair(), 20 * um, 40
    model = dm.PotentialEnergyStiffness(slices=slices)
    relief = dm.ToothModification(end_relief=(0.0, 15 * um), end_relief_length=(0.0, 4 * mm),
                                  end_relief_shape=shape)
    mods = dm.PairModifications(gear_b=relief)
    dist = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                modifications=mods, points=24, model=model)
    plain = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(tilt),
                                 modifications=NONE, points=24, model=model)
    z, b = dist.axial, pair.face_width
    gaps = flank_gap(relief, pair.gear_b, np.full(slices, 5 * mm), z, (0.0, 1.0), b) - tilt * z / b
    for p, k in enumerate(dm.mesh_stiffness(pair, points=24, model=model).stiffness):
        ref = independent_springs(k / b, gaps, dist.force, b / slices)
        assert np.abs(dist.line_load[p] - ref).max() < 1e-9 * ref.max()
    assert dist.mean_line_load[-1] < 0.7 * plain.mean_line_load[-1]
    assert dist.face_load_factor < plain.face_load_factor


def test_pitch_point_pressure_is_iso_6336_2_nominal_contact_stress():
    """Aligned spur pair without modifications: in single tooth contact at the pitch point
    the map's Hertzian pressure equals sigma_H0 = Z_H Z_E sqrt(F_t (u + 1) / (d_1 b u))
    (measured 0.05 %: the map's roll grid point nearest the pitch point is 21 um off it;
    tolerance 0.3 %), uniform across the face."""
    pair = spur_pair()
    dist = dm.load_distribution(pair, TORQUE, modifications=NONE, points=72)
    ga = pair.gear_a
    alpha = pair.working_pressure_angle
    pitch = ga.base_diameter / 2 * math.tan(alpha)
    row = np.argmin(np.abs(dist.roll - pitch))
    assert abs(dist.roll[row] - pitch) < 0.5 * (dist.roll[1] - dist.roll[0]) + 1e-12
    e, nu = ga.material.youngs_modulus, ga.material.poissons_ratio
    z_e = math.sqrt(1 / (math.pi * 2 * (1 - nu ** 2) / e))
    z_h = math.sqrt(2 / (math.cos(20 * deg) * math.sin(alpha)))  # x = 0: alpha_wt = alpha_t
    d_1, u = ga.reference_diameter, 2.0
    sigma = z_h * z_e * math.sqrt(TORQUE / (d_1 / 2) * (u + 1) / (d_1 * pair.face_width * u))
    assert np.allclose(dist.pressure[row], sigma, rtol=3e-3)
    assert np.ptp(dist.pressure[row]) < 1e-9 * sigma
    assert dist.peak_pressure > sigma  # the single-contact end of the path is more curved


def test_slice_coupling_raises_the_end_load_it_is_not_isos_independent_springs():
    """With the shear layer between slices (coupling_length lambda) a tilted face is no longer
    linear: the layer's free face ends carry a twisting reaction, a peak at the loaded end of
    width about lambda sqrt(h k_t / (1 + h k_t)) (h, k_t Hertzian compliance and tooth
    stiffness per width). K_Hbeta rises with lambda above ISO's independent springs (measured
    at 40 slices, F_beta_x = 10 um: 1.42 without, 1.49 at 1 mm, 1.61 at 2 mm), the
    distribution still sums to the mesh force and lambda -> 0 is the uncoupled result."""
    pair, tilt = spur_pair(), dm.Misalignment(10 * um)
    results = {}
    for length in (0.0, 1e-5, 1 * mm, 2 * mm):
        model = dm.PotentialEnergyStiffness(slices=40, coupling_length=length)
        results[length] = dm.load_distribution(pair, TORQUE, misalignment=tilt,
                                               modifications=NONE, points=12, model=model)
    k = [results[x].face_load_factor for x in (0.0, 1 * mm, 2 * mm)]
    assert k[0] < k[1] < k[2] and k[2] > 1.1 * k[0]
    assert results[1e-5].face_load_factor == pytest.approx(k[0], rel=1e-4)
    for dist in results.values():
        assert np.allclose(dist.line_load.sum(axis=1) * pair.face_width / 40, dist.force,
                           rtol=1e-10)


def test_microgeometry_shapes():
    """Helix slope linear and zero-mean across the face (+f/2 at +b/2); profile slope linear
    over the active profile (+f/2 at the tip); linear end relief C at the end, 0 at its
    start; arc-like end relief tangent at its start (slope 0) and C at the end."""
    gear, b = spur_pair().gear_a, 20 * mm
    active = (6 * mm, 16 * mm)
    z = np.linspace(-b / 2, b / 2, 11)

    def gap(mod, s=11 * mm, at=z):
        return flank_gap(mod, gear, np.full(np.shape(at), s), at, active, b)

    helix = gap(dm.ToothModification(helix_slope=6 * um))
    assert np.allclose(helix, 6 * um * z / b, rtol=1e-12) and helix[-1] == pytest.approx(3 * um)
    slope = dm.ToothModification(profile_slope=-4 * um)
    assert gap(slope, s=active[1], at=0.0) == pytest.approx(-2 * um)
    assert gap(slope, s=active[0], at=0.0) == pytest.approx(2 * um)
    assert gap(slope, s=11 * mm, at=0.0) == pytest.approx(0.0, abs=1e-18)
    linear = dm.ToothModification(end_relief=(5 * um, 2 * um), end_relief_length=(4 * mm, 2 * mm))
    g = gap(linear)  # z step 2 mm: -10 -8 -6 ... 8 10 mm
    assert g[0] == pytest.approx(5 * um) and g[1] == pytest.approx(2.5 * um)
    assert np.abs(g[2:-1]).max() < 1e-9 * um and g[-1] == pytest.approx(2 * um)
    arc = dm.ToothModification(end_relief=(5 * um, 0.0), end_relief_length=(4 * mm, 0.0),
                               end_relief_shape="arc")
    start = -b / 2 + 4 * mm
    assert gap(arc, at=np.array([-b / 2]))[0] == pytest.approx(5 * um, rel=1e-12)
    ahead = gap(arc, at=np.array([start - 1e-6, start]))
    assert ahead[1] == 0.0 and ahead[0] < 1e-11  # tangent: second order in the distance
    assert not arc.is_zero and dm.ToothModification().is_zero


def test_new_modifications_are_checked_and_name_the_field():
    def path(**kw):
        with pytest.raises(dm.ModelError) as info:
            dm.ToothModification(**kw)
        return info.value.path

    assert path(end_relief=(5 * um, 0.0)) == "end_relief_length[0]"
    assert path(end_relief=(5 * um,), end_relief_length=(1 * mm,)) == "end_relief"
    assert path(end_relief=(0.0, -1 * um)) == "end_relief[1]"
    assert path(end_relief_length=(0.0, 3.0)) == "end_relief_length[1]"  # 3 m: implausible
    assert path(end_relief_shape="parabolic") == "end_relief_shape"
    assert path(helix_slope=4.0) == "helix_slope"
    assert path(profile_slope=float("nan")) == "profile_slope"
    long = dm.PairModifications(gear_b=dm.ToothModification(
        end_relief=(5 * um, 5 * um), end_relief_length=(12 * mm, 9 * mm)))
    with pytest.raises(dm.ModelError) as info:
        spur_pair(modifications=long)
    assert info.value.path.endswith("modifications.gear_b.end_relief_length")
    with pytest.raises(dm.ModelError) as info:
        dm.load_distribution(spur_pair(), 0.0)
    assert info.value.path == "torque"
    with pytest.raises(dm.ModelError) as info:
        dm.load_distribution(spur_pair(), 10.0, misalignment=10e-6)
    assert info.value.path == "misalignment"


def test_new_modifications_round_trip_through_model_files(tmp_path):
    box = dm.examples.ev_two_stage()
    mesh = box.meshes["G1-G2"]
    gear_a = dataclasses.replace(mesh.modifications.gear_a, helix_slope=-4 * um,
                                 profile_slope=2 * um, end_relief=(3 * um, 0.0),
                                 end_relief_length=(4 * mm, 0.0), end_relief_shape="arc")
    mods = dataclasses.replace(mesh.modifications, gear_a=gear_a)
    changed = dataclasses.replace(box, meshes=[dataclasses.replace(m, modifications=mods)
                                               if n == "G1-G2" else m
                                               for n, m in box.meshes.items()])
    changed.save(tmp_path / "m.toml")
    again = dm.Gearbox.load(tmp_path / "m.toml")
    assert again == changed and again.meshes["G1-G2"].modifications.gear_a == gear_a
    doc = gearbox_to_dict(changed)
    doc["meshes"]["G1-G2"]["modifications"]["gear_a"]["end_relief_length"] = [0.0, 0.0]
    with pytest.raises(dm.ModelError) as info:
        gearbox_from_dict(doc)
    assert info.value.path == "meshes.G1-G2.modifications.gear_a.end_relief_length[0]"


def test_result_arrays_load_centre_and_face_stiffness():
    """The arrays carry the distributions with units; the load centre is the first moment of
    the line load, and F_beta_x > 0 moves it towards +b/2; with the whole face in contact the
    slices' stiffness per width is the unloaded mesh stiffness / b and the tangent stiffness
    the unloaded one (independent slices, no modifications)."""
    pair = spur_pair()
    dist = dm.load_distribution(pair, TORQUE, misalignment=dm.Misalignment(5 * um),
                                modifications=NONE, points=16)
    arrays = dist.to_arrays()
    assert arrays.data["line_load"][0] == ("angle", "axial") and arrays.data["line_load"][2] == "N/m"
    assert arrays.data["pressure"][0] == ("roll", "axial") and arrays.data["pressure"][2] == "Pa"
    assert float(arrays.data["face_load_factor"][1]) == dist.face_load_factor
    assert dist.roll[0] == pytest.approx(dm.components.gearing.mesh_contact.contact_path(
        pair)["start"])
    centre = (dist.line_load * dist.axial).sum(axis=1) / dist.line_load.sum(axis=1)
    assert np.allclose(dist.load_centre, centre) and np.all(dist.load_centre > 0)
    assert "face_load_factor" in dist.table()
    # the whole face carries: every slice's springs are the unloaded mesh stiffness per width
    unloaded = dm.mesh_stiffness(pair, points=16, model=dm.PotentialEnergyStiffness())
    assert np.allclose(dist.face_stiffness, unloaded.stiffness[:, None] / pair.face_width,
                       rtol=1e-12)
    assert np.allclose(dist.stiffness, unloaded.stiffness, rtol=1e-12)


@pytest.mark.parametrize("gear, sign", [("gear_a", 1.0), ("gear_b", -1.0)])
def test_profile_slope_gives_the_kinematic_transmission_error_of_a_turned_profile(gear, sign):
    """Rigid teeth (no load), f_Halpha = 4 um on one gear: in single tooth contact the
    unloaded transmission error is that tooth's gap, rising along its roll length at
    f_Halpha / (eps_alpha p_bt) (the active profile of a standard pair is the path of contact,
    eps_alpha p_bt long), so per angle step r_bA dphi f_Halpha / (eps_alpha p_bt); gear B's
    roll length falls as gear A turns (sign -1). Rounding only (1e-9 relative)."""
    pair, slope = spur_pair(), 4 * um
    mods = dm.PairModifications(**{gear: dm.ToothModification(profile_slope=slope)})
    ste = dm.transmission_error(pair, 0.0, modifications=mods, points=120)
    single = dm.mesh_stiffness(pair, points=120).pairs_in_contact == 1.0
    step = pair.gear_a.base_diameter / 2 * (ste.angle[1] - ste.angle[0])
    expected = sign * slope * step / (pair.transverse_contact_ratio * pair.base_pitch)
    pairs = single[:-1] & single[1:]
    assert pairs.sum() > 10
    assert np.allclose(np.diff(ste.no_load)[pairs], expected, rtol=1e-9)
    assert np.abs(ste.no_load).max() <= slope / 2 * (1 + 1e-12)
