"""Plots of the gear-flank contact: pressure map over the flank, line load along the face.

matplotlib is imported lazily (through `given_or_grid`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid

if TYPE_CHECKING:
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..components.gearing.load_distribution import FaceLoadDistribution

_MM = 1e-3


def plot_face_load(dist: FaceLoadDistribution, axes: Sequence[Axes] | None = None) -> Figure:
    """Hertzian pressure over gear A's flank and the line load along the face.

    Left: the pressure map, face position (across) against roll length on gear A
    (up the profile), as the flank stress maps of the damping article's Fig. 2.
    Right: the line load along the face, mean over the mesh period and its
    envelope, with K_Hbeta in the title.

    Parameters
    ----------
    dist : FaceLoadDistribution
        The distribution (duck-typed: ``axial``, ``roll``, ``pressure``,
        ``mean_line_load``, ``max_line_load``, ``face_load_factor``, ``label``).
    axes : sequence of two matplotlib Axes, optional
        Where to draw (map, line load); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    flank, line = given_or_grid(axes, 1, 2, (11.0, 4.2))
    z = np.asarray(dist.axial) / _MM
    mesh = flank.pcolormesh(z, np.asarray(dist.roll) / _MM, np.asarray(dist.pressure) / 1e6,
                            shading="nearest", cmap="viridis")
    bar = flank.figure.colorbar(mesh, ax=flank)
    bar.set_label("Hertzian pressure p0 (MPa)")
    flank.set(xlabel="face position from the middle (mm)",
              ylabel="roll length on gear A (mm)",
              title=f"Flank pressure, max {dist.peak_pressure / 1e6:,.0f} MPa")
    line.plot(z, np.asarray(dist.mean_line_load) * _MM, marker=".", label="mean over the period")
    line.plot(z, np.asarray(dist.max_line_load) * _MM, ls="--", label="maximum over the period")
    line.set(xlabel="face position from the middle (mm)", ylabel="line load (N/mm)",
             title=f"K_Hbeta = {dist.face_load_factor:.3f}  ({dist.label})", ylim=(0.0, None))
    line.grid(True, alpha=0.3)
    line.legend(fontsize=8)
    flank.figure.tight_layout()
    return flank.figure
