"""Figures of the housing-effect sensitivity: changes from the rigid housing as maps."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid, given_or_new

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

GROUP_LABELS = {"bending_acceleration": "gear bending acceleration",
                "speed_fluctuation": "speed fluctuation",
                "bearing_force": "radial bearing force"}
"""Axis text of the paper's signal groups."""
LEVELS = (0.0, 50.0, 100.0)
"""Contours drawn on a map: the sign change and the paper's +50 % and +100 % (%)."""
COLOUR_LIMIT = 150.0
"""Largest change the colours tell apart (%): beyond, resonance crossings of several
hundred percent would leave the paper's range (+50 to +100 %) in one colour."""


def _positions(values: np.ndarray, log: bool) -> np.ndarray:
    """Where a map's points are drawn: at their values when evenly spaced, else evenly.

    Parameters
    ----------
    values : numpy.ndarray
        The parameter values (-).
    log : bool
        Logarithmic spacing was asked for (evenly in log counts as even).

    Returns
    -------
    numpy.ndarray
        ``values`` itself, or 0, 1, 2, ... (the caller labels the ticks).
    """
    values = np.asarray(values, dtype=float)
    if len(values) < 3:
        return values
    steps = np.diff(np.log(values) if log and np.all(values > 0) else values)
    if np.all(steps > 0) and steps.max() <= 1.5 * steps.min():
        return values
    return np.arange(len(values), dtype=float)


def plot_change_map(values: np.ndarray, x: np.ndarray, y: np.ndarray, xlabel: str,
                    ylabel: str, title: str, ax: Axes | None = None,
                    logx: bool = False, logy: bool = False) -> Axes:
    """A change (%) over two parameters, with the 0, +50 and +100 % contours.

    Parameters
    ----------
    values : numpy.ndarray
        Change (%), shape (len(y), len(x)); points that are not finite are left blank.
    x, y : numpy.ndarray
        Parameter values along the columns and rows.
    xlabel, ylabel : str
        Axis texts with units.
    title : str
        Panel title.
    ax : matplotlib Axes, optional
        Where to draw; new figure when omitted.
    logx, logy : bool, optional
        The values are meant on a logarithmic scale: evenly spaced in log, they are
        drawn at their logs' positions; values not evenly spaced (either way) are
        drawn at even positions with their values as tick labels.

    Returns
    -------
    matplotlib.axes.Axes
        The panel.
    """
    ax = given_or_new(ax, (5.0, 4.0))
    v = np.where(np.isfinite(values), values, np.nan)  # no excitation at all: left blank
    limit = max(float(np.nanmax(np.abs(v))) if np.isfinite(v).any() else 0.0, 1e-12)
    limit = min(limit, COLOUR_LIMIT)
    px, py = (_positions(a, log) for a, log in ((x, logx), (y, logy)))
    mesh = ax.pcolormesh(px, py, v, cmap="RdBu_r", vmin=-limit, vmax=limit, shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label="change from rigid housing (%)", extend="both")
    if len(x) > 1 and len(y) > 1:
        levels = [lv for lv in LEVELS if np.nanmin(v) < lv < np.nanmax(v)]
        if levels:
            styles = {0.0: "-", 50.0: "--", 100.0: ":"}
            lines = ax.contour(px, py, v, levels=levels, colors="k",
                               linestyles=[styles[lv] for lv in levels])
            ax.clabel(lines, fmt="%+.0f %%", fontsize=7)
    for set_ticks, set_labels, p, a in ((ax.set_xticks, ax.set_xticklabels, px, x),
                                        (ax.set_yticks, ax.set_yticklabels, py, y)):
        if p is not a:   # drawn evenly: label the points with their values
            set_ticks(p)
            set_labels([f"{value:g}" for value in a])
    if px is x and logx:
        ax.set_xscale("log")
    if py is y and logy:
        ax.set_yscale("log")
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    return ax


def plot_housing_effect(change: np.ndarray, groups: Sequence[str], speeds: np.ndarray,
                        mesh_scales: np.ndarray, engine_scales: np.ndarray, title: str,
                        axes: Sequence[Axes] | None = None) -> Figure:
    """Group changes of one housing-effect result, one panel per signal group.

    With several speeds: maps over input speed and mesh scale at the engine scale
    nearest 1; with one speed: maps over mesh and engine scale.

    Parameters
    ----------
    change : numpy.ndarray
        (group, speed, mesh scale, engine scale) change (%).
    groups : sequence of str
        Group names (keys of `GROUP_LABELS`).
    speeds : numpy.ndarray
        Input speeds (rad/s).
    mesh_scales, engine_scales : numpy.ndarray
        Excitation factors (-).
    title : str
        What is compared.
    axes : sequence of matplotlib Axes, optional
        One per group; new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    axes = given_or_grid(axes, 1, len(groups), (5.0 * len(groups), 4.0))
    e = int(np.argmin(np.abs(np.asarray(engine_scales) - 1.0)))
    for ax, g, c in zip(axes, groups, change):
        name = f"{GROUP_LABELS[g]}: {title}"
        if len(speeds) > 1:
            plot_change_map(c[:, :, e].T, np.abs(speeds) * 30 / np.pi, mesh_scales,
                            "input speed (rpm)", "mesh excitation scale",
                            f"{name}, engine x{engine_scales[e]:g}", ax)
        else:
            plot_change_map(c[0].T, mesh_scales, engine_scales, "mesh excitation scale",
                            "engine excitation scale", name, ax)
    return axes[0].figure
