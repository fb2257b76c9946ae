"""Plots of rolling-bearing results (matplotlib, imported lazily)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_new

if TYPE_CHECKING:
    from ..components.bearings.stiffness_law import CompactError
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..components.bearings.bearing_results import LoadDistribution, StiffnessCurve

_RPM = 30.0 / np.pi
_UNITS = {"radial": ("radial load F_x (N)", "radial stiffness k_xx (N/um)", 1e-6),
          "axial": ("axial load F_z (N)", "axial stiffness k_zz (N/um)", 1e-6),
          "tilting": ("tilting moment M_y (N m)", "tilting stiffness k_ryry (N m/mrad)", 1e-3)}


def plot_stiffness_curve(curve: StiffnessCurve, ax: Axes | None = None) -> Figure:
    """Tangent stiffness versus load, one line per speed, log-log.

    Parameters
    ----------
    curve : StiffnessCurve
        The data.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (6.0, 4.0))
    fig = ax.figure
    xlabel, ylabel, scale = _UNITS[curve.direction]
    for speed, row in zip(curve.speeds, curve.stiffness):
        ax.loglog(curve.loads, row * scale, marker="o", ms=3, label=f"{speed * _RPM:,.0f} rpm")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(f"{curve.bearing}: {curve.direction} stiffness")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(title="inner-ring speed")
    fig.tight_layout()
    return fig


def plot_load_distribution(dist: LoadDistribution, ax: Axes | None = None) -> Figure:
    """Element loads around the bearing as a polar bar plot.

    Parameters
    ----------
    dist : LoadDistribution
        The data.
    ax : matplotlib polar Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (5.5, 5.0), projection="polar")
    fig = ax.figure
    width = 2.0 * np.pi / dist.azimuth.size * 0.6
    ax.bar(dist.azimuth, dist.outer_load, width=width, color="0.8", label="outer raceway")
    ax.bar(dist.azimuth, dist.inner_load, width=width * 0.6, color="C0", label="inner raceway")
    for psi, load, angle in zip(dist.azimuth, dist.inner_load, dist.inner_angle):
        if load > 0.05 * dist.max_load:
            ax.annotate(f"{np.degrees(angle):.0f} deg", (psi, load), fontsize=7, ha="center")
    ax.set_xlabel("azimuth of the rolling element (deg)")
    ax.set_ylabel("normal contact load (N)", labelpad=28)
    ax.set_title(f"{dist.bearing}: element loads\nmax {dist.max_load:,.0f} N, "
                 f"{dist.loaded_elements} loaded, {dist.speed * _RPM:,.0f} rpm", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(-0.15, 1.02), fontsize=8)
    return fig


def plot_compact_error(error: CompactError, ax: Axes | None = None) -> Figure:
    """Force, displacement and stiffness error of a compact law per load case.

    Parameters
    ----------
    error : CompactError
        Errors of a compact law against its full law.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (7.0, 3.5))
    x = np.arange(len(error.labels))
    for k, (name, values) in enumerate((("force error", error.force_error),
                                        ("displacement error", error.displacement_error),
                                        ("stiffness error", error.stiffness_error))):
        ax.bar(x + (k - 1) * 0.27, 100.0 * np.asarray(values), 0.27, label=name)
    ax.set_xticks(x, error.labels, rotation=30, ha="right", fontsize=7)
    ax.set(xlabel="load case", ylabel="relative error of the compact law (%)")
    ax.legend(fontsize=8)
    ax.figure.tight_layout()
    return ax.figure
