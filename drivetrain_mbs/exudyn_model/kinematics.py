"""Small-motion kinematics of the model's stations: shaft orientation and mesh rows."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

SHAFT_FLIP = np.diag([-1.0, 1.0, -1.0, -1.0, 1.0, -1.0])
"""Station coordinates of a shaft pointing along -x in model coordinates: 180 deg about y."""


def shaft_transform(n_stations: int, direction: float) -> np.ndarray:
    """Shaft coordinates -> model coordinates of a shaft's stations.

    Parameters
    ----------
    n_stations : int
        Number of stations of the shaft (-).
    direction : float
        +1 if the shaft axis is the model x axis, -1 if opposite (-).

    Returns
    -------
    numpy.ndarray, shape (6 n, 6 n)
        T with q_model = T q_shaft (the identity, or `SHAFT_FLIP` per station).
    """
    return np.kron(np.eye(n_stations), np.eye(6) if direction > 0 else SHAFT_FLIP)


def mesh_coefficients(contact: ArrayLike, line_of_action: ArrayLike, center_a: ArrayLike,
                      center_b: ArrayLike) -> np.ndarray:
    """Mesh compression per unit motion of the two gear stations (12 values).

    delta = n . (u_A + theta_A x r_A) - n . (u_B + theta_B x r_B), r = contact - centre:
    the linearized kinematics of the flanks along the fixed line of action.

    Parameters
    ----------
    contact : array_like, shape (3,)
        Pitch point (model frame, m).
    line_of_action : array_like, shape (3,)
        Unit direction of the force of gear A on gear B (model frame, -).
    center_a, center_b : array_like, shape (3,)
        Station points of gear A and gear B (model frame, m).

    Returns
    -------
    numpy.ndarray, shape (12,)
        Coefficients on (u, theta) of station A then station B (-, m/rad).
    """
    n = np.asarray(line_of_action, dtype=float)
    contact = np.asarray(contact, dtype=float)
    arm_a, arm_b = contact - center_a, contact - center_b
    return np.concatenate([n, np.cross(arm_a, n), -n, -np.cross(arm_b, n)])
