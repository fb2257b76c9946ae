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
