"""Involute functions used by the gear geometry (ISO 21771 notation)."""

from __future__ import annotations

import math


def inv(angle: float) -> float:
    """Involute function inv(alpha) = tan(alpha) - alpha.

    Parameters
    ----------
    angle : float
        Pressure angle alpha (rad), 0 <= alpha < pi/2.

    Returns
    -------
    float
        inv(alpha) (rad).
    """
    return math.tan(angle) - angle


def inv_inverse(value: float) -> float:
    """Angle alpha whose involute function equals ``value``.

    Newton iteration from Cheng's starting value; converges to machine
    precision in a few steps for 0 <= value < 1.

    Parameters
    ----------
    value : float
        inv(alpha) (rad), >= 0.

    Returns
    -------
    float
        alpha (rad).
    """
    if value < 0.0:
        raise ValueError("inv_inverse needs a non-negative value")
    if value == 0.0:
        return 0.0
    # starting value: alpha ~ (3 inv)^(1/3) for small angles, bounded below pi/2
    alpha = min((3.0 * value) ** (1.0 / 3.0), 1.5)
    for _ in range(60):
        f = math.tan(alpha) - alpha - value
        df = math.tan(alpha) ** 2
        step = f / df
        alpha_new = alpha - step
        if alpha_new <= 0.0:
            alpha_new = alpha / 2.0
        elif alpha_new >= math.pi / 2.0:
            alpha_new = (alpha + math.pi / 2.0) / 2.0
        if abs(alpha_new - alpha) < 1e-15:
            return alpha_new
        alpha = alpha_new
    return alpha


def roll_length(radius: float, base_radius: float) -> float:
    """Length of the line of action from the base-circle tangent point to a circle.

    Parameters
    ----------
    radius : float
        Radius of the circle reached (m), >= ``base_radius``.
    base_radius : float
        Base-circle radius (m).

    Returns
    -------
    float
        sqrt(r^2 - r_b^2) (m).
    """
    return math.sqrt(max(radius * radius - base_radius * base_radius, 0.0))
