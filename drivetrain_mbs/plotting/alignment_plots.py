"""Plots of the mesh alignment of a gearbox (matplotlib, imported lazily)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..analyses.mesh_alignment import MeshAlignment


def plot_mesh_alignment(result: MeshAlignment, axes: Sequence[Axes] | None = None) -> Figure:
    """Convergence of the coupling iteration and the line load over each face.

    Parameters
    ----------
    result : MeshAlignment
        The alignment.
    axes : sequence of two matplotlib Axes, optional
        Where to draw (convergence, line loads); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax_c, ax_w = given_or_grid(axes, 1, 2, (11.0, 4.0))
    steps = np.arange(result.history.shape[0])
    for j, name in enumerate(result.meshes):
        ax_c.plot(steps, result.history[:, j] / 1e-6, marker="o", label=f"{name} f_sh")
        mesh = result.meshes[name]
        if mesh.line_load.size:
            ax_w.plot(mesh.axial / 1e-3, mesh.line_load / 1e3, marker=".", label=name)
            ax_w.axvline(mesh.load_centre / 1e-3, ls=":", color=ax_w.lines[-1].get_color())
    ax_c.set(xlabel="static solution number", ylabel="deflection misalignment f_sh (um)",
             title=f"Coupling: {result.iterations} iterations, "
                   f"last change {result.change / 1e-9:.2g} nm")
    ax_w.set(xlabel="axial position from the face middle (mm)",
             ylabel="line load, mean over the mesh period (N/mm)",
             title="Line load over the face (dotted: load centre)")
    for ax in (ax_c, ax_w):
        ax.legend()
    return ax_c.figure
