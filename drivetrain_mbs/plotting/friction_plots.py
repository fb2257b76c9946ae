"""Plots of flank-friction results (matplotlib, imported lazily)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..components.gearing.flank_friction import FlankFriction


def plot_flank_friction(result: FlankFriction, axes: Sequence[Axes] | None = None) -> Figure:
    """Friction force across the line of action and friction torques over one mesh period.

    Parameters
    ----------
    result : FlankFriction
        The data.
    axes : sequence of two matplotlib Axes, optional
        Where to draw (force, torques); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure: the force with mu F_bn marked, the torques on both gears.
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(7.0, 5.5), sharex=True)
    top, bottom = axes
    x = np.append(np.asarray(result.angle) / result.period, 1.0)

    def closed(values):
        return np.append(values, values[0])

    top.plot(x, closed(result.force), label="on gear B, along the flank motion")
    bound = result.coefficient * result.normal_force
    for level in (bound, -bound):
        top.axhline(level, color="0.5", ls=":", lw=0.8)
    top.set(ylabel="force across line of action (N)",
            title=f"flank friction, {result.label}")
    bottom.plot(x, closed(result.torque_a), label="on gear A, in its sense of rotation")
    bottom.plot(x, closed(result.torque_b), label="on gear B, in its sense of rotation")
    bottom.set(xlabel="rotation of gear A (mesh periods)",
               ylabel="friction torque (N m)", xlim=(0.0, 1.0))
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig = top.figure
    fig.tight_layout()
    return fig
