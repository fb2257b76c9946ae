"""Rigid-body kinematics shared by the housing reduction and the housing mounts."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def rigid_transfer(point: ArrayLike) -> np.ndarray:
    """Motion of a point rigidly attached to the frame, from the frame's motion.

    Parameters
    ----------
    point : array_like, shape (3,)
        Point in the frame (m).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        G with (u_p, theta) = G (t, theta): u_p = t + theta x p.
    """
    p = np.asarray(point, dtype=float)
    skew = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
    return np.block([[np.eye(3), -skew], [np.zeros((3, 3)), np.eye(3)]])
