"""Plots of the gears' manufacturing-deviation excitation (matplotlib, imported lazily)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_error_orders(orders: Mapping[str, np.ndarray], ax: Axes | None = None) -> Axes:
    """Amplitudes of the deviations' transmission error over each gear's rotation orders.

    Parameters
    ----------
    orders : mapping of str to numpy.ndarray
        Gear name -> complex coefficients c_n by order n = 0, 1, ... (m).
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.axes.Axes
        Stems of |c_n| (um, logarithmic, down to 1e-7 of the largest) against the
        order of that gear's rotation.
    """
    ax = given_or_new(ax, (7.0, 4.0))
    amplitudes = {name: np.abs(c) * 1e6 for name, c in orders.items()}
    top = max((float(a[1:].max()) for a in amplitudes.values() if len(a) > 1), default=0.0)
    floor = 1e-7 * top  # numerical zeros (e.g. the mesh orders of a mean-free pattern) left out
    for name, a in amplitudes.items():
        n = np.flatnonzero(a > floor)
        n = n[n > 0]
        if len(n):
            ax.semilogy(n, a[n], "o", markersize=3, label=name)
            ax.vlines(n, floor, a[n], linewidth=0.8, colors=ax.get_lines()[-1].get_color())
    ax.set(xlabel="rotation order (cycles per gear revolution)",
           ylabel="transmission error amplitude (um)")
    ax.grid(True, alpha=0.3)
    if orders:
        ax.legend()
    return ax
