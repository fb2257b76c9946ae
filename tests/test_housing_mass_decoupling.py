"""The housing element's modal node on mass-decoupled coordinates (`mass_decoupled`).

Reference: a change of coordinates x' = P x leaves the equations of motion the same
(M' = P^-T M P^-1, K' likewise); so the housing's generalized eigenvalues (K, M) are
invariant, the element's mass matrix on (bore nodes, y) is block diagonal by
construction (y = q + M_qq^-1 M_qb x_b), and a time integration with the decoupled
element equals one with the Craig-Bampton modal coordinates to solver accuracy
(relative Newton tolerance 1e-6).
"""

import dataclasses

import numpy as np
import pytest
import scipy.linalg

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model import BuildOptions, build, housing_items
from drivetrain_mbs.exudyn_model.housing_items import mass_decoupled

OPTIONS = BuildOptions(housing="flexible", housing_modes=40, mesh_model="nonlinear",
                       input_boundary="torque", output_boundary="speed")
SIGNALS = ("A-B.force", "C-E.force", "B5.force.x", "A.bending_acceleration",
           "E.bending_acceleration", "housing:top_middle.acceleration",
           "housing:rib_right.acceleration")


def _random_housing(n_bore: int = 12, n_modes: int = 5):
    rng = np.random.default_rng(3)
    a = rng.standard_normal((n_bore + n_modes,) * 2)
    mass = a @ a.T + np.eye(len(a))
    k = rng.standard_normal((n_bore + n_modes,) * 2)
    return mass, k @ k.T + np.eye(len(a))


def test_decoupled_mass_is_block_diagonal_and_the_eigenvalues_stay():
    mass, stiffness = _random_housing()
    t = np.eye(len(mass))
    rotation = np.linalg.qr(np.random.default_rng(4).standard_normal((3, 3)))[0]
    t[:6, :6] = scipy.linalg.block_diag(rotation, rotation)     # a bore node, rotated
    t2 = mass_decoupled(t, mass, 5)
    t_inv = np.linalg.inv(t2)
    m_x, k_x = t_inv.T @ mass @ t_inv, t_inv.T @ stiffness @ t_inv
    scale = np.abs(m_x).max()
    assert np.abs(m_x[-5:, :-5]).max() <= 1e-12 * scale
    assert np.allclose(t2[:-5], t[:-5])                 # bore rows (node coordinates) unchanged
    expected = scipy.linalg.eigvalsh(stiffness, mass)
    assert scipy.linalg.eigvalsh(k_x, m_x) == pytest.approx(expected, rel=1e-10)


def test_no_modal_node_or_no_mass_keeps_the_transform():
    mass, _ = _random_housing()
    t = np.eye(len(mass))
    assert mass_decoupled(t, mass, 0) is t
    assert mass_decoupled(t, np.zeros_like(mass), 5) is t


@pytest.mark.parametrize("mounted", [False, True])
def test_decoupled_element_runs_as_the_coupled_one(monkeypatch, mounted):
    box = dm.examples.vehicle_3axis()
    if mounted:
        box = dataclasses.replace(box, housing_mounts=dm.HousingMounts(
            dm.Mount(2e6, damping=300.0)))
    runs, nonzeros = [], []
    for flag in (False, True):
        monkeypatch.setattr(housing_items, "DECOUPLE_MODAL_MASS", flag)
        model = build(box, options=OPTIONS)
        element = model.mbs.GetObject(model.registry.housing.element)
        nonzeros.append(np.count_nonzero(np.asarray(element["massMatrix"].GetPythonObject())))
        runs.append(dm.simulate(box, duration=0.004, step=2e-5, progress=False, options=OPTIONS))
    assert nonzeros[1] < 0.5 * nonzeros[0]
    for name in SIGNALS:
        a, b = (r.signals[name] for r in runs)
        assert np.abs(a - b).max() <= 1e-5 * np.abs(a).max(), name
