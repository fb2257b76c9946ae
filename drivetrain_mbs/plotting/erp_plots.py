"""Plots of housing noise results: ERP against speed, ERP over time, ERP contours."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_new

if TYPE_CHECKING:
    from ..analyses.housing_response import HousingResponse
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..analyses.erp_field import ErpField
    from ..analyses.erp_history import ErpHistory
    from ..analyses.erp_spectrum import ErpSpectrum


def _level(power):
    """ERP level (dB re 1e-12 W, the reference of `drivetrain_mbs.erp_db`) of positive powers."""
    level = 10.0 * np.log10(np.asarray(power, dtype=float) / 1e-12)
    return float(level) if level.ndim == 0 else level


def plot_erp_spectrum(spectra: Sequence[ErpSpectrum], ax: Axes | None = None,
                      db: bool = True) -> Figure:
    """ERP against input speed for one or more cases; the first also per source.

    Parameters
    ----------
    spectra : sequence of ErpSpectrum
        Cases (e.g. damped, undamped).
    ax : matplotlib Axes, optional
        Where to draw; new figure when omitted.
    db : bool, optional
        Levels in dB re 1e-12 W (else W on a log axis).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 4.2))

    def scale(p):
        return _level(np.maximum(p, 1e-30)) if db else p

    for k, spec in enumerate(spectra):
        rpm = spec.speeds * 30 / math.pi
        line, = ax.plot(rpm, scale(spec.summed), lw=1.6, label=f"{spec.label or 'ERP'} (sum)")
        if k == 0:
            for j, name in enumerate(spec.labels):
                ax.plot(rpm, scale(spec.total[:, j]), lw=0.8, ls="--", color=line.get_color(),
                        alpha=0.5 + 0.5 * (j == 0), label=f"{spec.label} {name}".strip())
    ax.set(xlabel="input speed (rpm)", ylabel="ERP (dB re 1 pW)" if db else "ERP (W)",
           title="Equivalent radiated power of the housing")
    if not db:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.figure.tight_layout()
    return ax.figure


def plot_erp_history(histories: Sequence[ErpHistory], ax: Axes | None = None,
                     log: bool | None = None) -> Figure:
    """ERP(t) of one or more time-domain cases (the damping article's Figure 15 style).

    Parameters
    ----------
    histories : sequence of ErpHistory
        Cases.
    ax : matplotlib Axes, optional
        Where to draw; new figure when omitted.
    log : bool, optional
        Logarithmic ERP axis; default when the cases' mean ERP differ by more than
        a factor of 30.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 3.8))
    means = [max(h.mean, 1e-300) for h in histories]
    if log is None:
        log = max(means) > 30 * min(means)
    for h in histories:
        ax.plot(h.time, h.total, lw=0.8, label=h.label or None)
        t_max, p_max = h.max_instant()
        ax.plot([t_max], [p_max], "o", ms=4, color=ax.lines[-1].get_color())
    ax.set(xlabel="time (s)", ylabel="ERP (W)", title="ERP over time (dot: T_max)")
    if log:
        ax.set_yscale("log")
    ax.grid(True, alpha=0.3)
    if any(h.label for h in histories):
        ax.legend(fontsize=8)
    ax.figure.tight_layout()
    return ax.figure


def plot_erp_fields(fields: Sequence[ErpField], axes: Sequence[Axes] | None = None,
                    vmax: float | None = None, db: bool = True, span: float = 60.0) -> Figure:
    """ERP density contours on the housing surface, side by side on one colour scale.

    Parameters
    ----------
    fields : sequence of ErpField
        Cases (e.g. undamped and damped at the same speed).
    axes : sequence of matplotlib 3-D Axes, optional
        One per field; new figure when omitted.
    vmax : float, optional
        Top of the colour scale (W/m^2); default the largest density of all fields.
    db : bool, optional
        Colour by the density level, dB re 1e-12 W per m^2 (else linear in W/m^2).
    span : float, optional
        Range of the dB colour scale below its top (dB).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors
    if axes is None:
        fig = plt.figure(figsize=(6.0 * len(fields) + 1.2, 5.6))
        width = 0.86 / len(fields)
        axes = [fig.add_axes([0.02 + i * width, 0.04, width, 0.84], projection="3d")
                for i in range(len(fields))]
    densities = [f.triangle_density() for f in fields]
    missing = [np.isnan(d) for d in densities]
    top = vmax or max(float(np.nanmax(d)) for d in densities) or 1.0
    if db:
        densities = [_level(np.maximum(np.nan_to_num(d, nan=0.0), 1e-30)) for d in densities]
        norm = colors.Normalize(_level(top) - span, _level(top))
    else:
        norm = colors.Normalize(0.0, top)
    for ax, f, dens, off in zip(axes, fields, densities, missing):
        s = f.housing.surface
        x = np.asarray(s.points, dtype=float)
        poly = ax.plot_trisurf(x[:, 0], x[:, 2], x[:, 1], triangles=s.triangles, linewidth=0,
                               antialiased=False, shade=False)
        face = cm.inferno(norm(dens))
        face[off] = (0.8, 0.8, 0.8, 1.0)  # not in the selected region
        poly.set_facecolor(face)
        ax.set_box_aspect(np.ptp(x[:, [0, 2, 1]], axis=0))
        ax.view_init(*_view(f))
        ax.set(xlabel="housing x (m)", ylabel="housing z (m)", zlabel="housing y (m)")
        ax.set_title(f"{f.title}\nERP {f.total:.3g} W", fontsize=9)
    fig = axes[0].figure
    cax = fig.add_axes([0.91, 0.2, 0.015, 0.6])
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap="inferno"), cax=cax,
                 label="ERP density (dB re 1 pW/m²)" if db else "ERP density (W/m²)")
    return fig


def _view(field) -> tuple[float, float]:
    """(elevation, azimuth) looking at the ERP-weighted outward normal of a field, or the
    default front view when that normal is weak (sources all around)."""
    p = field.housing.patches
    n = (field.values[field.patches, None] * p.normals[field.patches]).sum(axis=0)
    total = field.values[field.patches].sum()
    if total <= 0 or np.linalg.norm(n) < 0.3 * total:
        return 25.0, -60.0
    d = n / np.linalg.norm(n)
    plotted = np.array([d[0], d[2], d[1]])  # drawn axes: x, z, y (y up)
    # keep a slanted view so that the box stays readable
    elev = float(np.clip(np.degrees(np.arcsin(plotted[2])), -10.0, 60.0)) or 20.0
    azim = float(np.degrees(np.arctan2(plotted[1], plotted[0])))
    return elev, azim


def plot_housing_response(response: HousingResponse, ax: Axes | None = None) -> Figure:
    """Norm of the housing coordinates against input speed, one line per source.

    Parameters
    ----------
    response : HousingResponse
        Harmonic response of the housing.
    ax : matplotlib Axes, optional
        Where to draw; new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 4.0))
    rpm = np.asarray(response.speeds) * 30 / math.pi
    norm = np.linalg.norm(np.asarray(response.housing_response), axis=2)
    for j, source in enumerate(response.sources):
        ax.semilogy(rpm, norm[:, j], lw=1.0, label=f"excitation {source.name}")
    ax.set(xlabel="input speed (rpm)",
           ylabel="housing coordinate amplitude, 2-norm (m, rad or -)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax.figure
