"""Bearing mass points (`Bearing.outer_mass`): the outer ring and bore region lumped on the
housing side, on the bore node of the flexible and coupled series couplings.

Reference: the first-order (Rayleigh) eigenvalue perturbation of K phi = w^2 M phi by a
mass change dM, d(w_i^2) = -w_i^2 phi_i^T dM phi_i / (phi_i^T M phi_i) (e.g. Géradin &
Rixen, Mechanical Vibrations, 3rd ed., 2015, sec. 5.5); for a cluster of close modes the
sum of the shifts, invariant to their mixing, is compared.
"""

import dataclasses

import numpy as np
import pytest
import scipy.linalg as la

import drivetrain_mbs as dm
from drivetrain_mbs.errors import ModelError
from drivetrain_mbs.exudyn_model import BuildOptions, build

MASS = 0.4   # kg per bearing: an outer ring of the vehicle's size with some bore wall


@pytest.fixture(scope="module")
def vehicle():
    return dm.examples.vehicle_3axis()


def _with_masses(box, mass):
    return dataclasses.replace(box, bearings=[dataclasses.replace(b, outer_mass=mass)
                                              for b in box.bearings.values()])


def _linearized(box):
    model = build(box, options=BuildOptions(housing="flexible", mesh_model="linear"))
    model.solve_static()
    m, k, _ = model.linearize()
    free = np.setdiff1d(np.arange(len(m)), model.held_coordinates("dynamic"))
    return model, m[np.ix_(free, free)], k[np.ix_(free, free)], free


@pytest.fixture(scope="module")
def linearized(vehicle):
    return _linearized(vehicle), _linearized(_with_masses(vehicle, MASS))


def test_mass_points_sit_on_the_bore_nodes(linearized):
    """The mass matrix gains m on the three translations of each bearing's bore node, and
    nothing else changes (stiffness equal)."""
    (model, m0, k0, free), (_, m1, k1, _) = linearized
    expected = np.zeros((model.n_coordinates,) * 2)
    for name in model.box.bearings:
        j = int(model.mbs.GetNodeODE2Index(model.bore_node(name)))
        expected[j:j + 3, j:j + 3] += MASS * np.eye(3)
    expected = expected[np.ix_(free, free)]
    assert np.abs(m1 - m0 - expected).max() <= 1e-12 * np.abs(m0).max()
    assert np.abs(k1 - k0).max() <= 1e-12 * np.abs(k0).max()


def test_mass_points_shift_the_frequencies_as_the_rayleigh_perturbation(linearized):
    """The lowest 12 gearbox modes (259-870 Hz) move by -0.03 to -2 % with 0.4 kg per bore;
    per cluster of close modes (gaps < 6 %) the eigen-solve's shift of w^2 equals the
    first-order perturbation within 5 % (second-order terms and neighbours further off)."""
    (_, m0, k0, _), (_, m1, _, _) = linearized
    k = 0.5 * (k0 + k0.T)
    w2, phi = la.eigh(k, m0)
    w2_new = la.eigh(k, m1, eigvals_only=True)
    count = 12
    first = -w2[:count] * np.einsum("ij,ik,kj->j", phi[:, :count], m1 - m0, phi[:, :count])
    clusters, start = [], 0
    for i in range(1, count + 1):
        if i == count or np.sqrt(w2[i] / w2[i - 1]) > 1.06:
            clusters.append(slice(start, i))
            start = i
    assert len(clusters) >= 5
    for c in clusters:
        shift = np.sum(w2_new[c] - w2[c])
        assert shift == pytest.approx(np.sum(first[c]), rel=0.05), (c, np.sqrt(w2[c]) / 2 / np.pi)
    assert np.all(w2_new[:count] < w2[:count])          # added mass lowers every frequency


def test_mass_points_in_model_files_and_input_errors(vehicle, tmp_path):
    heavy = _with_masses(vehicle, MASS)
    path = tmp_path / "heavy.toml"
    heavy.save(path)
    assert "outer_mass = 0.4" in path.read_text()
    loaded = dm.Gearbox.load(path)
    assert all(b.outer_mass == MASS for b in loaded.bearings.values())
    vehicle.save(tmp_path / "plain.toml")                # none: not written (older readers)
    assert "outer_mass" not in (tmp_path / "plain.toml").read_text()
    bearing = next(iter(vehicle.bearings.values()))
    with pytest.raises(ModelError, match=r"outer_mass"):
        dataclasses.replace(bearing, outer_mass=-1.0)
    with pytest.raises(ModelError, match=r"bearings\..*\.outer_mass.*bore node"):
        build(heavy, options=BuildOptions(housing="series", housing_series="per_bore"))
    with pytest.raises(ModelError, match=r"outer_mass.*FFRF"):
        build(heavy, options=BuildOptions(housing="flexible", housing_element="ffrf"))


def test_coupled_series_carries_the_mass_points_like_the_flexible_housing(vehicle):
    """Time integration, engine order (200 Hz): 10 kg per bore lowers the dynamic loads by
    1.1-1.7 % in both couplings; with the same masses the coupled series coupling (mass on
    its bore nodes) and the flexible one agree within 0.5 % (measured <= 0.17 %), without
    them the series coupling is more than 1 % off the heavy flexible run on A-B."""
    heavy = _with_masses(vehicle, 10.0)
    names = ("A-B.force", "C-E.force", "B2.force.y", "B5.force.x", "B8.force.y")

    def lines(box, housing):
        run = dm.simulate(box, duration=0.1, step=2e-5, discard=0.04, housing=housing,
                          progress=False)
        return {n: abs(run.harmonic(n, 200.0)) for n in names}
    flexible, series, plain = (lines(heavy, "flexible"), lines(heavy, "series"),
                               lines(vehicle, "series"))
    for n in names:
        assert series[n] == pytest.approx(flexible[n], rel=5e-3), n
    assert abs(plain["A-B.force"] / flexible["A-B.force"] - 1) > 0.01
