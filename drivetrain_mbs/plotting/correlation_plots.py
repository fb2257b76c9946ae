"""Plots of test correlation: overlaid signal pairs, MAC matrices, estimated FRFs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid, given_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


def plot_overlay(curves: Sequence, labels: tuple[str, str], xlabel: str, *, log: bool = False,
                 axes: Sequence[Axes] | None = None) -> Figure:
    """Pairs of curves drawn over each other, one panel per pair.

    Parameters
    ----------
    curves : sequence of tuple
        Per panel ``(title, unit, (x_a, y_a), (x_b, y_b))``: the two sides' abscissae
        (s, Hz or orders) and values (the unit).
    labels : tuple of str
        Legend names of the two sides.
    xlabel : str
        Abscissa label.
    log : bool, optional
        Logarithmic value axis (spectra).
    axes : sequence of matplotlib Axes, optional
        One per panel; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    axes = given_or_grid(axes, len(curves), 1, (9, 2.6 * len(curves)))
    for ax, (title, unit, side_a, side_b) in zip(axes, curves):
        for (x, y), label, style in ((side_a, labels[0], "-"), (side_b, labels[1], "--")):
            ax.plot(x, y, style, lw=0.9, label=label)
        if log:
            ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(f"{'amplitude' if log else 'signal'} ({unit})")
        ax.legend(fontsize=8)
    axes[len(curves) - 1].set_xlabel(xlabel)
    return axes[0].figure


def plot_mac(matrix: np.ndarray, reference_frequencies: np.ndarray,
             other_frequencies: np.ndarray, labels: tuple[str, str], *, ax: Axes | None = None) -> Figure:
    """MAC matrix as a colour map, each cell annotated with its value.

    Parameters
    ----------
    matrix : numpy.ndarray, shape (n_ref, n_other)
        MAC values (-).
    reference_frequencies : numpy.ndarray
        Frequencies of the reference modes, the rows (Hz).
    other_frequencies : numpy.ndarray
        Frequencies of the other modes, the columns (Hz).
    labels : tuple of str
        Names of the two mode sets.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    n, m = matrix.shape
    ax = given_or_new(ax, (1.2 + 0.5 * m, 1.0 + 0.45 * n))
    image = ax.imshow(matrix, vmin=0.0, vmax=1.0, cmap="viridis", aspect="auto")
    if n * m <= 400:
        for (i, j), value in np.ndenumerate(matrix):
            ax.text(j, i, f"{value:.2f}", ha="center", va="center", fontsize=6,
                    color="k" if value > 0.6 else "w")
    ax.set_xticks(range(m), [f"{f:.0f}" for f in other_frequencies], rotation=90, fontsize=7)
    ax.set_yticks(range(n), [f"{f:.0f}" for f in reference_frequencies], fontsize=7)
    ax.set_xlabel(f"{labels[1]} modes (Hz)")
    ax.set_ylabel(f"{labels[0]} modes (Hz)")
    ax.figure.colorbar(image, ax=ax, label="MAC")
    return ax.figure


def plot_frf(frequency: np.ndarray, h1: np.ndarray, h2: np.ndarray, coherence: np.ndarray,
             titles: Sequence[str], units: Sequence[str], *, max_frequency: float | None = None,
             axes: Sequence[Axes] | None = None) -> Figure:
    """Magnitude of H1 and H2 over the coherence, per response.

    Parameters
    ----------
    frequency : numpy.ndarray
        Frequency lines (Hz).
    h1 : numpy.ndarray, shape (n_responses, n_lines)
        H1 estimates (the FRF unit).
    h2 : numpy.ndarray, shape (n_responses, n_lines)
        H2 estimates (the FRF unit).
    coherence : numpy.ndarray, shape (n_responses, n_lines)
        Coherence (-).
    titles : sequence of str
        Panel title per response.
    units : sequence of str
        FRF unit per response.
    max_frequency : float, optional
        Upper end of the frequency axis (Hz); default the last line.
    axes : sequence of matplotlib Axes, optional
        Two per response (magnitude, coherence); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    n = len(h1)
    axes = given_or_grid(axes, 2 * n, 1, (9, 3.4 * n))
    top = frequency[-1] if max_frequency is None else max_frequency
    band = (frequency > 0) & (frequency <= top)
    for k in range(n):
        mag, coh = axes[2 * k], axes[2 * k + 1]
        mag.semilogy(frequency[band], np.abs(h1[k][band]), lw=0.9, label="H1")
        mag.semilogy(frequency[band], np.abs(h2[k][band]), "--", lw=0.9, label="H2")
        mag.set_title(titles[k], fontsize=9)
        mag.set_ylabel(f"|H| ({units[k]})")
        mag.legend(fontsize=8)
        coh.plot(frequency[band], coherence[k][band], lw=0.9)
        coh.set_ylim(0.0, 1.05)
        coh.set_ylabel("coherence")
    axes[2 * n - 1].set_xlabel("frequency (Hz)")
    return axes[0].figure
