"""Frame rotations of harmonic amplitudes keep their phase (complex in, complex out).

Reference: linearity of a rotation, R z = R Re(z) + i R Im(z). Before this was kept,
the forced response's bearing forces and point responses lost their imaginary parts
in the housing frame (the peak-to-peak bearing forces of the EV gearbox came out up to
half too small).
"""

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs.exudyn_model.frame import ModelFrame
from drivetrain_mbs.units import rpm


def test_rotation_of_complex_vectors_is_linear():
    frame = ModelFrame.for_axis((0.0, 0.6, 0.8))
    z = np.array([[1 + 2j, -0.5j, 3.0], [0.2, 1j, -1 - 1j]])
    np.testing.assert_allclose(frame.to_housing(z),
                               frame.to_housing(z.real) + 1j * frame.to_housing(z.imag))
    np.testing.assert_allclose(frame.to_model(frame.to_housing(z)), z, atol=1e-14 * np.abs(z).max())
    assert frame.to_housing([1, 0, 0]).dtype == float


def test_bearing_forces_keep_their_phase():
    box = dm.examples.ev_two_stage()
    fr = dm.forced_response(box, speeds=np.array([1500.0, 4500.0]) * rpm)
    force = fr.bearing_force["B5"]
    assert np.abs(force.imag).max() > 0.1 * np.abs(force).max()
    # p2p = 2 sum_s ||F_s||, with the complex norm, not the real part's
    np.testing.assert_allclose(fr.bearing_force_p2p["B5"],
                               2 * np.sqrt((np.abs(force) ** 2).sum(axis=2)).sum(axis=1))
