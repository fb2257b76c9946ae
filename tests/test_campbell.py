"""Campbell diagram: modal-reduction accuracy, tracking, order-line crossings, speed-dependent
bearings.

The reference is a direct (unreduced) complex eigen-solve of the same model at each
checked speed (`drivetrain_mbs.analyses.modal.modes_of`).
"""

import dataclasses
from typing import ClassVar

import numpy as np
import pytest

import drivetrain_mbs as dm
from drivetrain_mbs.units import rpm
from test_rotor_modal import friswell_rotor

OPTIONS = dm.BuildOptions(max_element_length=0.125, input_boundary="torque")


def test_reduced_campbell_matches_direct_solves():
    box = friswell_rotor()
    # from 100 rpm: at standstill the isotropic rotor's mode pairs are degenerate and any
    # basis of a pair is a mode, so the MAC to the whirling pair is 0.5 by construction
    speeds = np.linspace(100.0, 6000.0, 31) * rpm
    result = dm.campbell(box, speeds=speeds, options=OPTIONS, n_modes=12)
    assert result.mac_min > 0.9
    direct = dm.modal(box, dm.OperatingPoint(speeds[-1], 0.0), options=OPTIONS)
    lateral_direct = np.sort([f for f, k in zip(direct.frequencies, direct.kinds)
                              if k.startswith("bending")])[:6]
    top = np.sort(result.frequencies[-1])
    for f in lateral_direct:
        assert np.min(np.abs(top - f)) / f < 1e-4


def test_whirl_branches_split_with_speed():
    box = friswell_rotor()
    speeds = np.linspace(0.0, 4000.0, 21) * rpm
    result = dm.campbell(box, speeds=speeds, options=OPTIONS, n_modes=8)
    first = [j for j in range(8) if abs(result.frequencies[0, j] - 86.66 / 2 / np.pi) < 0.1]
    assert len(first) == 2
    ends = sorted(result.frequencies[-1, first])
    assert ends[0] == pytest.approx(85.39 / 2 / np.pi, rel=2e-3)  # backward (Friswell 5.9.1)
    assert ends[1] == pytest.approx(87.80 / 2 / np.pi, rel=2e-3)  # forward


def test_ev_campbell_orders_and_crossings():
    box = dm.examples.ev_two_stage()
    speeds = np.linspace(100, 10_000, 40) * rpm
    result = dm.campbell(box, speeds=speeds, n_modes=10)
    assert set(result.orders) == {"G1-G2 x1", "G1-G2 x2", "G3-G4 x1", "G3-G4 x2"}
    assert result.orders["G1-G2 x1"] == pytest.approx(23 / (2 * np.pi))
    assert result.crossings
    for c in result.crossings:
        assert c.frequency == pytest.approx(result.orders[c.order] * c.speed)
        j = c.mode
        assert result.frequencies[:, j].min() - 1 <= c.frequency <= result.frequencies[:, j].max() + 1
    fig = result.plot()
    assert fig.axes[0].get_xlabel() == "input speed (rpm)"


@dataclasses.dataclass(frozen=True)
class SpeedStiffening(dm.ConstantStiffness):
    """Test law: radial stiffness grows linearly with speed."""

    kind: ClassVar[str] = "test_speed_stiffening"
    per_speed: float = 0.0

    def stiffness_matrix(self, displacement=None, speed=0.0):
        k = super().stiffness_matrix()
        k[:2, :2] *= 1.0 + self.per_speed * abs(speed)
        return k


def test_speed_dependent_bearings_change_the_campbell_like_a_direct_solve():
    box = friswell_rotor()
    law = SpeedStiffening(radial=1e6, axial=1e6, per_speed=2e-3)
    box = dataclasses.replace(box, bearings=[dataclasses.replace(b, stiffness=law)
                                             for b in box.bearings.values()])
    speeds = np.array([0.0, 2000.0, 4000.0]) * rpm
    result = dm.campbell(box, speeds=speeds, options=OPTIONS, n_modes=6)
    direct = dm.modal(box, dm.OperatingPoint(speeds[-1], 0.0), options=OPTIONS)
    lateral = np.sort([f for f, k in zip(direct.frequencies, direct.kinds) if k.startswith("bending")])[:4]
    top = np.sort(result.frequencies[-1])
    for f in lateral:
        assert np.min(np.abs(top - f)) / f < 1e-3
    first_lateral = lambda f: np.sort(f[f > 1.0])[0]  # skip the free torsion (0 Hz)
    assert first_lateral(result.frequencies[-1]) > 1.05 * first_lateral(result.frequencies[0])


def test_bad_speeds():
    with pytest.raises(dm.ModelError):
        dm.campbell(friswell_rotor(), speeds=[1.0])
    with pytest.raises(dm.ModelError):
        dm.campbell(friswell_rotor(), speeds=[3.0, 1.0])


# --- the reduced basis against the full problem (issue 20) -------------------------------
# The reference is dm.modal at the same speed: the model built and linearized there and the
# dense eigen-solve of the full first-order system, none of campbell's reduction machinery.

DEFAULT = dm.BuildOptions(input_boundary="torque")  # 0.025 m elements: 366 coordinates


def _direct(box, speed, n, torque=0.0, options=None):
    return np.sort(dm.modal(box, dm.OperatingPoint(speed, torque), options=options).frequencies)[:n]


def _relative(f, g):
    return float(np.max(np.abs(f - g) / np.maximum(g, 0.5)))  # rigid modes against 0.5 Hz


def test_friswell_reduced_equals_the_full_problem_over_the_sweep():
    box = friswell_rotor()
    speeds = np.linspace(0.0, 10_000.0, 11) * rpm
    result = dm.campbell(box, speeds=speeds, options=DEFAULT, n_modes=12)
    assert result.basis_size < 60  # of 366 coordinates
    assert result.reduction_error <= 1e-5  # the default tolerance, at the checked speed
    assert result.checked_speeds.tolist() == [speeds[-1]]
    for i in (1, 5, 10):
        assert _relative(np.sort(result.frequencies[i]), _direct(box, speeds[i], 12, options=DEFAULT)) < 1e-4


def test_the_reported_reduction_error_is_the_error_against_a_direct_solve():
    box = friswell_rotor()
    speeds = np.linspace(0.0, 10_000.0, 5) * rpm
    result = dm.campbell(box, speeds=speeds, options=DEFAULT, n_modes=12, basis_size=20)
    measured = _relative(np.sort(result.frequencies[-1]), _direct(box, speeds[-1], 12, options=DEFAULT))
    assert measured > 1e-4  # 20 rest modes are too few at 10,000 rpm: the check can fail
    assert result.reduction_error == pytest.approx(measured, rel=1e-6)


def test_ev_reduced_equals_the_full_problem():
    box = dm.examples.ev_two_stage()
    speeds = np.linspace(100, 10_000, 12) * rpm
    result = dm.campbell(box, speeds=speeds, n_modes=10)
    torque = box.operating.input_torque
    for i in (5, 11):
        assert _relative(np.sort(result.frequencies[i]), _direct(box, speeds[i], 10, torque)) < 1e-4
    assert result.reduction_error <= 1e-5


def test_basis_convergence_is_monotone_and_reported():
    """Error at 10,000 rpm against the basis size: Friswell rotor, 12 branches."""
    box = friswell_rotor()
    speeds = np.array([0.0, 10_000.0]) * rpm
    sizes = (16, 24, 32, 48)
    errors = [dm.campbell(box, speeds=speeds, options=DEFAULT, n_modes=12, basis_size=n).reduction_error
              for n in sizes]
    assert all(a > b for a, b in zip(errors, errors[1:])), errors
    assert errors[0] > 1e-4 and errors[-1] < 1e-6, errors
    auto = dm.campbell(box, speeds=speeds, options=DEFAULT, n_modes=12)
    assert auto.reduction_error <= 1e-5 and auto.basis_size <= 48
    tight = dm.campbell(box, speeds=speeds, options=DEFAULT, n_modes=12, tolerance=1e-7)
    assert tight.reduction_error <= 1e-7 and tight.basis_size > auto.basis_size


def test_speed_dependent_bearings_get_static_corrections():
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.analyses.modal_basis import reduced_sweep
    box = friswell_rotor()
    law = SpeedStiffening(radial=1e6, axial=1e6, per_speed=2e-3)
    box = dataclasses.replace(box, bearings=[dataclasses.replace(b, stiffness=law)
                                             for b in box.bearings.values()])
    speeds = np.linspace(0.0, 4000.0, 9) * rpm
    lin = linearize(box, dm.OperatingPoint(0.0, 0.0), options=OPTIONS)
    red = reduced_sweep(lin, speeds, 8)
    assert red.basis.static_corrections > 0
    assert red.error <= 1e-5
    for i in (4, 8):
        direct = _direct(box, speeds[i], 8, options=OPTIONS)
        assert _relative(red.frequencies[i], direct) < 1e-4


def test_whirl_is_labelled_from_standstill_on():
    box = friswell_rotor()
    speeds = np.linspace(0.0, 4000.0, 9) * rpm
    result = dm.campbell(box, speeds=speeds, options=OPTIONS, n_modes=8)
    assert set(result.whirl[0]) == {""}  # no spin, no whirl
    direct = dm.modal(box, dm.OperatingPoint(speeds[-1], 0.0), options=OPTIONS)
    bending = 0
    for f, w in zip(result.frequencies[-1], result.whirl[-1]):
        k = int(np.argmin(np.abs(direct.frequencies - f)))
        if direct.kinds[k].startswith("bending"):  # dm.modal names the whirl of bending modes
            assert w == direct.whirl[k] != ""
            bending += 1
    assert bending == 5 and sorted(set(result.whirl[-1]) - {""}) == ["backward", "forward"]


def test_bad_tolerance():
    with pytest.raises(dm.ModelError, match="tolerance"):
        dm.campbell(friswell_rotor(), speeds=[0.0, 100.0], tolerance=0.0)


def test_full_problem_by_arnoldi_equals_the_dense_solve():
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.analyses.modal import _complex_modes
    from drivetrain_mbs.analyses.modal_basis import full_frequencies, rest_modes
    for box, op in ((friswell_rotor(), dm.OperatingPoint(0.0, 0.0)), (dm.examples.ev_two_stage(), None)):
        lin = linearize(box, op, options=OPTIONS if op is not None else None)
        scale = float(np.sqrt(rest_modes(lin)[0][-1]))
        speed = 10_000 * rpm
        g = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
        dense, _ = _complex_modes(lin.mass, lin.damping + speed * g, lin.stiffness, scale=scale)
        arnoldi = full_frequencies(lin, speed, 15, scale)
        assert _relative(arnoldi, dense[:15]) < 1e-8


def test_vectorized_whirl_equals_the_station_loop():
    """The whirl of dm.modal's shapes against its definition, summed station by station."""
    result = dm.modal(friswell_rotor(), dm.OperatingPoint(4000 * rpm, 0.0), options=OPTIONS)
    model = result.linearization.model
    for j, kind in enumerate(result.kinds):
        shape = result.shapes[:, j]
        total = 0.0
        for name, entry in model.registry.shafts.items():
            spin = np.sign(model.state.shaft_speed[name] * entry.direction)
            for st in entry.stations:
                u = model.station_coordinates(st, shape)
                total += spin * float(np.imag(np.conj(u[1]) * u[2]))
        expected = "" if abs(total) < 1e-12 * np.vdot(shape, shape).real else (
            "forward" if total < 0 else "backward")
        assert result.whirl[j] == (expected if kind.startswith("bending") else "")


def test_damped_rotor_takes_the_first_order_path_and_matches_the_full_problem():
    """Bearing damping makes the reduced problem non-Hermitian: the general solver's path."""
    box = friswell_rotor()
    damping = dm.BearingDamping(translational=(200.0, 200.0, 200.0))
    box = dataclasses.replace(box, bearings=[dataclasses.replace(b, damping=damping)
                                             for b in box.bearings.values()])
    speeds = np.linspace(0.0, 8000.0, 5) * rpm
    result = dm.campbell(box, speeds=speeds, options=OPTIONS, n_modes=8)
    assert result.reduction_error <= 1e-5
    direct = _direct(box, speeds[-1], 8, options=OPTIONS)
    assert _relative(np.sort(result.frequencies[-1]), direct) < 1e-4
    undamped = dm.campbell(friswell_rotor(), speeds=speeds, options=OPTIONS, n_modes=8)
    assert not np.allclose(result.frequencies, undamped.frequencies, rtol=1e-7)  # damping is there


def test_hermitian_sweep_with_rigid_modes_that_precess_at_speed():
    """Two rigid coordinates coupled gyroscopically: 4 zero eigenvalues at rest, 2 at speed.

    Exact: at rest 0, 0 and the elastic mode; at speed Omega the two constant
    displacements stay rigid-body modes and a precession at Omega g appears (s^2 + s Omega
    G = 0 on the rigid pair). The batched Hermitian path must match the dense first-order
    solve, which has no padding to get wrong.
    """
    from drivetrain_mbs.analyses.modal import _complex_modes, _select_modes
    from drivetrain_mbs.analyses.modal_basis import SpeedBasis, _gyroscopic, _stiffness_root, sweep
    w3, g = 2 * np.pi * 10.0, 3.0
    gyro = np.array([[0.0, g, 0.0], [-g, 0.0, 0.0], [0.0, 0.0, 0.0]])
    basis = SpeedBasis(np.eye(3), np.array([0.0, 0.0, w3 ** 2]), gyro, np.zeros((3, 3)), np.eye(3), w3)
    speeds = np.array([0.0, 1.0])
    stiffness = np.broadcast_to(np.diag(basis.stiffness), (2, 3, 3))
    freqs, _ = sweep(basis, speeds, stiffness, 3)
    assert freqs[0] == pytest.approx([0.0, 0.0, 10.0], abs=1e-9)
    assert freqs[1] == pytest.approx([0.0, 0.0, g / (2 * np.pi)], abs=1e-9)
    for i, speed in enumerate(speeds):  # every mode, not only the lowest three
        s, vectors = _gyroscopic(basis, speeds, _stiffness_root(stiffness))
        every, _ = _select_modes(s[i], vectors[i], basis.scale)
        dense, _ = _complex_modes(np.eye(3), speed * gyro, np.diag(basis.stiffness), scale=w3)
        assert len(every) == len(dense) == 3 + i
        assert every == pytest.approx(dense, abs=1e-9)


def test_ev_with_rolling_bearings_reduced_equals_its_full_problem():
    """Speed-dependent rolling-element laws: the full problem keeps the first speed's static
    state and takes each bearing's tangent at every speed about it (as before the reduction;
    dm.modal at a speed re-solves the static state there, see docs/modal.md)."""
    from drivetrain_mbs.analyses.linearization import linearize
    from drivetrain_mbs.analyses.modal_basis import full_frequencies, rest_modes
    box = dm.examples.ev_two_stage_rolling()
    speeds = np.linspace(100, 10_000, 12) * rpm
    result = dm.campbell(box, speeds=speeds, n_modes=10)
    assert result.reduction_error <= 1e-5
    lin = linearize(box, dm.OperatingPoint(speeds[0], box.operating.input_torque))
    assert lin.speed_dependent
    scale = float(np.sqrt(rest_modes(lin)[0][-1]))
    for i in (3, 7):  # speeds the campbell did not check
        assert _relative(np.sort(result.frequencies[i]), full_frequencies(lin, speeds[i], 10, scale)) < 1e-4
