"""Figures of collected study results (matplotlib, imported lazily).

Two generic kinds, chosen by a variable's dimensions:

- *curves* of a variable over ``speed`` (dynamic factor, peak-to-peak bearing
  force): input speed in rpm on x, one panel per mesh or bearing, one line
  per case;
- *trends* of a per-case quantity (maximum dynamic factor, eigenfrequencies,
  bearing loads) against the first numeric study dimension, one panel per
  mesh or bearing, one line per remaining label (modes, other cases).

At most `MAX_LINES` lines per panel: further study dimensions are held at
their last value (the title says which).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from pathlib import Path
    from matplotlib.figure import Figure
    import xarray as xr

MAX_LINES = 16
"""Lines per panel before further study dimensions are held fixed (-)."""

_PANEL_DIMS = ("mesh", "bearing", "gear")

QUANTITY_NAMES = {
    "dynamic_factor": "dynamic factor",
    "max_dynamic_factor": "maximum dynamic factor (resolved)",
    "max_dynamic_factor_grid": "maximum dynamic factor on the grid",
    "undamped_baseline": "undamped maximum dynamic factor (article grid)",
    "damping_measure": "damping measure: reduction of the peak dynamic factor",
    "peak_converged": "peak converged (1 = yes)",
    "refinement_evaluations": "evaluations of the peak refinement",
    "n_modes": "modes of the modal basis",
    "tolerance": "refinement tolerance",
    "peak_speed": "speed of the resolved peak",
    "static_force": "static mesh force",
    "mesh_force": "mesh force amplitude",
    "bearing_force_p2p": "peak-to-peak bearing force",
    "max_bearing_force_p2p": "maximum peak-to-peak bearing force (resolved)",
    "max_bearing_force_p2p_grid": "maximum peak-to-peak bearing force on the grid",
    "source_frequency": "excitation frequency",
    "frequency": "eigenfrequency",
    "critical_speed": "critical speed",
    "mesh_energy": "mesh energy share",
    "erp": "equivalent radiated power",
    "erp_summed": "equivalent radiated power, summed over sources",
    "erp_db": "ERP level",
    "rms": "RMS",
    "peak_to_peak": "peak-to-peak value",
    "seconds_per_step": "computing time per step",
    # housing_effect (issue 18): changes from the rigid housing
    "group_rms_change": "mean RMS change of the group from rigid",
    "group_max_change": "mean maximum change of the group from rigid",
    "group_largest_rms_change": "largest RMS change in the group from rigid",
    "group_largest_max_change": "largest maximum change in the group from rigid",
}
"""Readable names of the study variables (the arrays of the built-in results)."""

_PATH_QUANTITIES = {
    "input_torque": ("input torque", "N m"), "torque": ("input torque", "N m"),
    "torques": ("input torque", "N m"), "speed": ("input speed", "rad/s"),
    "speeds": ("input speed", "rad/s"), "input_speed": ("input speed", "rad/s"),
    "radial": ("radial stiffness", "N/m"), "axial": ("axial stiffness", "N/m"),
    "tilting": ("tilting stiffness", "N m/rad"),
    "outer_diameter": ("outer diameter", "m"), "inner_diameter": ("inner diameter", "m"),
    "face_width": ("face width", "m"), "profile_shift": ("profile shift coefficient", ""),
    "housing": ("housing coupling", ""), "duration": ("simulated time", "s"),
    "housing_scale": ("housing stiffness scale", ""),
    "bearing_scale": ("bearing stiffness scale", ""),
    "step": ("time step", "s"), "harmonics": ("mesh harmonics", ""),
}


def quantity_label(name: str, unit: str) -> str:
    """Axis label of a study variable: its readable name and unit.

    Parameters
    ----------
    name : str
        Variable name (e.g. ``"max_dynamic_factor"``).
    unit : str
        Its unit; ``"-"`` or empty for a dimensionless quantity.

    Returns
    -------
    str
        E.g. ``"peak-to-peak bearing force (N)"``, ``"dynamic factor"``.
    """
    words = QUANTITY_NAMES.get(name, name.replace("_", " "))
    return words if unit in ("", "-") else f"{words} ({unit})"


def path_label(path: str) -> str:
    """Axis label of a study dimension (a model or analysis path), in SI.

    Parameters
    ----------
    path : str
        E.g. ``"operating.input_torque"``, ``"analysis.speeds"``,
        ``"bearings.B1.stiffness.radial"``.

    Returns
    -------
    str
        E.g. ``"input torque (N m)"``, ``"B1 radial stiffness (N/m)"``.
    """
    keys = path.replace("[", ".").replace("]", "").split(".")
    words, unit = _PATH_QUANTITIES.get(keys[-1], (keys[-1].replace("_", " "), None))
    if len(keys) > 2 and keys[0] in ("bearings", "gears", "shafts", "meshes", "mounts"):
        owner = "every " + keys[0][:-1] if keys[1] == "*" else keys[1]
        words = f"{owner} {words}"
    return words if not unit else f"{words} ({unit})"


def save_figure(fig: Figure, path: Path) -> Path:
    """Save a figure as PNG (tight layout) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : Path
        Target file.

    Returns
    -------
    Path
        ``path``.
    """
    import matplotlib.pyplot as plt
    if not fig.legends:
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _panel_dim(da, exclude) -> str | None:
    return next((d for d in _PANEL_DIMS if d in da.dims and d not in exclude), None)


def _limit_lines(da, line_dims: list, study_dims: tuple):
    """Hold study dimensions at their last label until the lines fit."""
    held = []
    for dim in reversed([d for d in line_dims if d in study_dims]):
        if _count(da, line_dims) <= MAX_LINES:
            break
        label = da[dim].values[-1]
        da = da.sel({dim: label})
        line_dims = [d for d in line_dims if d != dim]
        held.append(f"{path_label(dim) if '.' in dim else dim} = {label}")
    for dim in [d for d in line_dims if d not in study_dims]:  # modes, sources: the first ones
        if _count(da, line_dims) > MAX_LINES:
            keep = max(1, MAX_LINES // max(1, _count(da, [x for x in line_dims if x != dim])))
            da = da.isel({dim: slice(0, keep)})
    return da, line_dims, held


def _count(da, dims) -> int:
    return int(np.prod([da.sizes[d] for d in dims])) if dims else 1


def _panels(n: int, width: float = 6.0, height: float = 3.2):
    import matplotlib.pyplot as plt
    cols = min(n, 2 if n <= 4 else 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()[:n]


def _legend(fig, axes, line_dims) -> None:
    """One legend for the figure (every panel has the same lines), right of the panels."""
    for ax in axes:
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    if not line_dims or not handles:
        fig.tight_layout()
        return
    ncol = 1 + (len(handles) > 12)
    width = fig.get_figwidth()
    extra = 0.07 * max(len(str(t)) for t in labels) * ncol + 0.5  # legend width (in)
    fig.set_figwidth(width + extra)
    right = width / (width + extra)
    fig.tight_layout(rect=(0.0, 0.0, right, 1.0))
    fig.legend(handles, labels, fontsize=7, ncol=ncol,
               title=", ".join(path_label(d) if "." in d else d for d in line_dims),
               title_fontsize=7, loc="center left", bbox_to_anchor=(right, 0.5), frameon=False)


def _lines(da, line_dims):
    """(label, 1-D values) per line: every combination of the line dimensions."""
    if not line_dims:
        return [("", da)]
    stacked = da.stack(_line=line_dims).transpose("_line", ...)
    out = []
    for i in range(stacked.sizes["_line"]):
        item = stacked.isel(_line=i)
        if item.dtype.kind == "f" and np.all(np.isnan(item.values)):
            continue  # a case that did not finish
        label = ", ".join(f"{item[d].values}" for d in line_dims)
        out.append((label, item))
    return out


def curve_figure(da: xr.DataArray, study_dims: tuple, x_dim: str = "speed") -> Figure:
    """A variable over speed: panels by mesh or bearing, one line per case.

    Parameters
    ----------
    da : xarray.DataArray
        Variable with an ``x_dim`` dimension.
    study_dims : tuple of str
        The study's dimensions (held fixed first when lines are too many).
    x_dim : str, optional
        Dimension on the x axis.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    panel = _panel_dim(da, (x_dim,))
    labels = list(da[panel].values) if panel else [None]
    fig, axes = _panels(len(labels))
    unit = da.attrs.get("units", "")
    for ax, label in zip(axes, labels):
        sub = da.sel({panel: label}) if panel else da
        line_dims = [d for d in sub.dims if d != x_dim]
        sub, line_dims, held = _limit_lines(sub, line_dims, study_dims)
        x = sub["speed_rpm"].values if x_dim == "speed" and "speed_rpm" in sub.coords \
            else sub[x_dim].values
        for name, line in _lines(sub, line_dims):
            ax.plot(x, line.transpose(x_dim).values, lw=1, label=name or None)
        name = QUANTITY_NAMES.get(str(da.name), str(da.name))
        title = f"{name} {label}" if label is not None else name
        ax.set(title=title + (f" ({'; '.join(held)})" if held else ""),
               xlabel="input speed (rpm)" if x_dim == "speed" else path_label(x_dim),
               ylabel=quantity_label(str(da.name), unit))
    _legend(fig, axes, line_dims)
    return fig


def trend_figure(da: xr.DataArray, study_dims: tuple) -> Figure | None:
    """A per-case quantity against the first numeric study dimension.

    Parameters
    ----------
    da : xarray.DataArray
        Variable over study dimensions and labels (mesh, bearing, mode, ...).
    study_dims : tuple of str
        The study's dimensions.

    Returns
    -------
    matplotlib.figure.Figure or None
        The figure; None when the variable has no study dimension or is not numeric.
    """
    dims = [d for d in study_dims if d in da.dims]
    if not dims or da.dtype.kind not in "biuf":
        return None
    x_dim = next((d for d in dims if da[d].dtype.kind in "biuf"), dims[0])
    panel = _panel_dim(da, (x_dim,))
    labels = list(da[panel].values) if panel else [None]
    fig, axes = _panels(len(labels))
    numeric = da[x_dim].dtype.kind in "biuf"
    x = da[x_dim].values if numeric else np.arange(da.sizes[x_dim])
    for ax, label in zip(axes, labels):
        sub = da.sel({panel: label}) if panel else da
        line_dims = [d for d in sub.dims if d != x_dim]
        sub, line_dims, held = _limit_lines(sub, line_dims, study_dims)
        for name, line in _lines(sub, line_dims):
            ax.plot(x, line.transpose(x_dim).values, marker="o", ms=3, lw=1, label=name or None)
        if not numeric:
            ax.set_xticks(x, [str(v) for v in da[x_dim].values], rotation=30, ha="right",
                          fontsize=7)
        name = QUANTITY_NAMES.get(str(da.name), str(da.name))
        title = f"{name} {label}" if label is not None else name
        ax.set(title=title + (f" ({'; '.join(held)})" if held else ""), xlabel=path_label(x_dim),
               ylabel=quantity_label(str(da.name), da.attrs.get("units", "")))
    _legend(fig, axes, line_dims)
    return fig


def panel_lines(da: xr.DataArray, study_dims: tuple, x_dim: str) -> list[tuple[str, list, list]]:
    """The panels and lines that `curve_figure` and `trend_figure` draw, as data.

    For figure builders other than matplotlib (the HTML report's plotly
    figures): the same panels, lines and held dimensions.

    Parameters
    ----------
    da : xarray.DataArray
        Variable with an ``x_dim`` dimension.
    study_dims : tuple of str
        The study's dimensions (held fixed first when lines are too many).
    x_dim : str
        Dimension on the x axis.

    Returns
    -------
    list of (str, list of (str, numpy.ndarray), list of str)
        Per panel: its title, its lines (label, values along ``x_dim``) and
        the dimensions held fixed (``"dim = label"``).
    """
    panel = _panel_dim(da, (x_dim,))
    out = []
    for label in (list(da[panel].values) if panel else [None]):
        sub = da.sel({panel: label}) if panel else da
        sub, line_dims, held = _limit_lines(sub, [d for d in sub.dims if d != x_dim], study_dims)
        lines = [(name, line.transpose(x_dim).values) for name, line in _lines(sub, line_dims)]
        out.append((f"{da.name} {label}" if label is not None else str(da.name), lines, held))
    return out
