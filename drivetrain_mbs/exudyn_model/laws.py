"""Stiffness values the builder needs from the component laws."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..components.bearings.bearing import BearingStiffness
from ..components.bearings.bearing_damping import BearingDamping

# bearing frame (x, y radial, z axial, tilt x, tilt y) -> model coordinates
# (u_x axial, u_y, u_z, theta_x spin, theta_y, theta_z)
BEARING_TO_MODEL = (1, 2, 0, 4, 5)
"""Model coordinate index of each bearing-frame coordinate."""


def bearing_stiffness_6x6(law: BearingStiffness, load: ArrayLike | None = None,
                          speed: float = 0.0) -> np.ndarray:
    """Tangent bearing stiffness in model coordinates, spin left free.

    Parameters
    ----------
    law : BearingStiffness
        The bearing's stiffness law.
    load : array_like, shape (5,), optional
        Bearing load (F_x, F_y, F_z, M_x, M_y) in the bearing frame (N, N m);
        default none.
    speed : float, optional
        Shaft speed (rad/s).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        Stiffness on (u_x, u_y, u_z, theta_x, theta_y, theta_z) (N/m, N m/rad).
    """
    k5 = law.stiffness_at(np.zeros(5) if load is None else load, speed)
    out = np.zeros((6, 6))
    idx = list(BEARING_TO_MODEL)
    out[np.ix_(idx, idx)] = k5
    return out


def bearing_damping_6x6(damping: BearingDamping) -> np.ndarray:
    """A viscous bearing damping in model coordinates (spin included).

    Parameters
    ----------
    damping : BearingDamping
        Translational (x, y radial, z axial) and rotational components.

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        Damping on (u_x, u_y, u_z, theta_x, theta_y, theta_z) (N s/m, N m s/rad).
    """
    idx = list(BEARING_TO_MODEL) + [3]
    out = np.zeros((6, 6))
    out[np.ix_(idx, idx)] = damping.matrix()
    return out


def bearing_user_function(law: BearingStiffness, speed: float,
                          damping: ArrayLike | None = None,
                          acceleration: float = 0.0) -> Callable:
    """Exudyn spring-force user function evaluating a bearing law exactly.

    Parameters
    ----------
    law : BearingStiffness
        The law.
    speed : float
        Shaft speed at t = 0 (rad/s).
    damping : array_like, shape (6, 6), optional
        The connector's damping matrix (N s/m, N m s/rad); read from the
        call's argument when omitted (a conversion per call).
    acceleration : float, optional
        Angular acceleration of the shaft in a run-up (rad/s^2): the law is
        evaluated at the instantaneous speed ``speed + acceleration * t``.

    Returns
    -------
    callable
        ``f(mbs, t, item, displacement, rotation, velocity, angularVelocity, stiffness,
        damping, rotJ0, rotJ1, offset)`` returning the 6-vector connector load
        (F, M) in model coordinates; the shaft receives its negative.
    """
    idx = list(BEARING_TO_MODEL)
    # a rolling law's own evaluation without the per-call argument checks of `law.forces`
    # (which also takes the speed's magnitude)
    model = getattr(law, "_model", None)
    evaluate = ((lambda u, w: model.evaluate(u, abs(w))[0]) if hasattr(model, "evaluate")
                else law.forces)
    fixed = None if damping is None else np.array(damping, dtype=float)
    w0, alpha = float(speed), float(acceleration)

    def force(mbs, t, item, displacement, rotation, velocity, angular_velocity, stiffness,
              damping, rot0, rot1, offset):
        u6 = np.array((*displacement, *rotation))
        v6 = np.array((*velocity, *angular_velocity))
        out = (np.asarray(damping) if fixed is None else fixed) @ v6
        out[idx] -= evaluate(u6[idx], w0 + alpha * t)
        return out.tolist()

    return force
