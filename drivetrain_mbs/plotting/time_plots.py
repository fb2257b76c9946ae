"""Plots of time-domain runs: signals and spectra of one or more runs, run-up waterfalls."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid, given_or_new

if TYPE_CHECKING:
    from ..analyses.time_step import StepConvergence
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..analyses.signals import Spectrum, Waterfall


def signal_label(name: str) -> str:
    """Readable words of a signal name: ``"G1.bending_acceleration"`` -> ``"G1 bending acceleration"``.

    Parameters
    ----------
    name : str
        A signal of a `TimeResponse` (``<item>.<quantity>[.<part>]``).

    Returns
    -------
    str
        The item and the quantity in words.
    """
    item, _, rest = name.partition(".")
    return f"{item} {rest.replace('.', ' ').replace('_', ' ')}".strip()




def plot_signals(runs: dict, names: Sequence[str], spectrum: bool = False,
                 axes: Sequence[Axes] | None = None, max_frequency: float | None = None) -> Figure:
    """Time histories or amplitude spectra of signals of one or more runs.

    Parameters
    ----------
    runs : dict
        Label -> TimeResponse; an empty label draws no legend.
    names : sequence of str
        Signal names, one panel each.
    spectrum : bool, optional
        Draw amplitude spectra instead of time histories.
    axes : sequence of matplotlib Axes, optional
        One per signal; a new figure when omitted.
    max_frequency : float, optional
        Upper end of the spectrum axis (Hz); default just above the 4th harmonic
        of the highest mesh frequency of the runs. Spectra use a logarithmic
        amplitude axis (four decades below the largest line).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    names = list(names)
    axes = given_or_grid(axes, len(names), 1, (9, 2.6 * len(names)))
    for ax, name in zip(axes, names):
        for label, run in runs.items():
            unit = run.units.get(name, run.units.get(name + ".radial", ""))
            if spectrum:
                spec = run.spectrum(name)
                ax.plot(spec.frequency, spec.amplitude, lw=0.8, label=label or None)
                ax.set(xlabel="frequency (Hz)", ylabel=f"{signal_label(name)} amplitude ({unit})")
                mesh = max(run.info.get("mesh_frequencies", {}).values(), default=None)
                top = max_frequency or (4.3 * mesh if mesh else float(spec.frequency[-1]))
                ax.set_xlim(0.0, min(top, float(spec.frequency[-1])))
                ax.set_yscale("log")
                peak = max(float(spec.amplitude.max()), ax.get_ylim()[1] if ax.lines[:-1] else 0.0)
                ax.set_ylim(1e-4 * peak, 2.0 * peak)
            else:
                ax.plot(run.time, run._signal(name), lw=0.6, label=label or None)
                ax.set(xlabel="time (s)", ylabel=f"{signal_label(name)} ({unit})")
        ax.set_title(name, fontsize=9)
        ax.grid(True, alpha=0.3)
        if any(runs):
            ax.legend(fontsize=8, title="run")
    axes[0].figure.tight_layout()
    return axes[0].figure


def plot_waterfall(result: Waterfall, ax: Axes | None = None,
                   orders: Sequence[tuple[str, float]] = (),
                   unit: str = "signal unit") -> Figure:
    """Colour map of slice spectra against input speed, with order lines.

    Parameters
    ----------
    result : Waterfall
        Slice spectra of a run-up.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.
    orders : sequence of (str, float), optional
        (label, Hz per rad/s of input speed) lines.
    unit : str, optional
        Unit of the amplitude, for the colour bar's label.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 5))
    rpm = result.speed * 30 / np.pi
    mesh = ax.pcolormesh(rpm, result.frequency, result.amplitude.T, shading="nearest", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label=f"amplitude ({unit})")
    for label, per_speed in orders:
        ax.plot(rpm, per_speed * result.speed, "w--", lw=0.8)
        ax.annotate(label, (rpm[-1], per_speed * result.speed[-1]), color="w", fontsize=7)
    ax.set(xlabel="input speed (rpm)", ylabel="frequency (Hz)", title="Waterfall",
           ylim=(0, result.frequency[-1]))
    return ax.figure


def plot_spectrum(spectrum: Spectrum, ax: Axes | None = None, order: bool = False,
                  unit: str = "signal unit") -> Figure:
    """Amplitude against frequency (or order) of one spectrum.

    Parameters
    ----------
    spectrum : Spectrum
        An amplitude or order spectrum.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.
    order : bool, optional
        The x axis is in orders of the input speed (else Hz).
    unit : str, optional
        Unit of the amplitude, for the axis label.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 3.5))
    ax.plot(spectrum.frequency, spectrum.amplitude, lw=0.8)
    ax.set(xlabel="order of the input speed (-)" if order else "frequency (Hz)",
           ylabel=f"amplitude ({unit})")
    ax.grid(True, alpha=0.3)
    return ax.figure


def plot_step_convergence(convergence: StepConvergence,
                          ax: Axes | None = None) -> Figure:
    """RMS of every compared signal at the run's step and at half of it.

    Parameters
    ----------
    convergence : StepConvergence
        The step check of a run.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 3.5))
    x = np.arange(len(convergence.names))
    ax.bar(x - 0.2, convergence.rms, 0.4, label=f"step {convergence.step:.3g} s")
    ax.bar(x + 0.2, convergence.rms_half, 0.4, label=f"half step {convergence.step / 2:.3g} s")
    ax.set_xticks(x, convergence.names, rotation=30, ha="right", fontsize=7)
    ax.set(xlabel="signal", ylabel="acceleration RMS (m/s^2)")
    ax.legend(fontsize=8)
    ax.figure.tight_layout()
    return ax.figure


def plot_comprehensive_stiffness(run: object, bearings: Sequence[str], axis: str = "radial",
                                 axes: Sequence[Axes] | None = None) -> Figure:
    """Time-varying bearing and comprehensive stiffness and bore deformation of a run (the
    housing-coupling paper's Fig. 12).

    Parameters
    ----------
    run : TimeResponse
        A run with ``<B>.stiffness.<axis>`` signals (and, with a housing,
        ``<B>.comprehensive_stiffness.<axis>`` and ``<B>.bore_deformation.radial``).
    bearings : sequence of str
        Bearings drawn, one line pair each.
    axis : {"radial", "axial", "tilt", "x", "y", "z"}, optional
        Stiffness axis drawn (`drivetrain_mbs.signal_names`).
    axes : sequence of two matplotlib Axes, optional
        Where to draw (stiffness, bore deformation); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    bearings = list(bearings)
    axes = given_or_grid(axes, 2, 1, (8, 6))
    scale, unit = (1e-3, "N m/mrad") if axis == "tilt" else (1e-6, "N/um")
    for n, bearing in enumerate(bearings):
        colour = f"C{n % 10}"
        axes[0].plot(run.time, run.signals[f"{bearing}.stiffness.{axis}"] * scale, lw=0.8,
                     color=colour, ls="--", label=f"{bearing} bearing")
        series = run.signals.get(f"{bearing}.comprehensive_stiffness.{axis}")
        if series is not None:
            axes[0].plot(run.time, series * scale, lw=0.8, color=colour,
                         label=f"{bearing} comprehensive")
        bore = run.signals.get(f"{bearing}.bore_deformation.radial")
        if bore is not None:
            axes[1].plot(run.time, bore * 1e6, lw=0.8, color=colour, label=bearing)
    axes[0].set(xlabel="time (s)", ylabel=f"{axis} stiffness ({unit})",
                title="bearing and comprehensive stiffness")
    axes[1].set(xlabel="time (s)", ylabel="radial bore deformation (um)",
                title="bore deformation at the bearing")
    for ax in axes[:2]:
        ax.grid(True, alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=8, ncol=2)
    axes[0].figure.tight_layout()
    return axes[0].figure
