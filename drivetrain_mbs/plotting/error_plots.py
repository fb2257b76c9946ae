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
        Stems of |c_n| (um, logarithmic) against the order of that gear's rotation.
    """
    ax = given_or_new(ax, (7.0, 3.5))
    for name, c in orders.items():
        n = np.flatnonzero(np.abs(c) > 0.0)
        n = n[n > 0]
        if len(n):
            ax.semilogy(n, np.abs(c[n]) * 1e6, "o", markersize=3, label=name)
            ax.vlines(n, 1e-9, np.abs(c[n]) * 1e6, linewidth=0.8,
                      colors=ax.get_lines()[-1].get_color())
    ax.set(xlabel="rotation order (cycles per gear revolution)",
           ylabel="transmission error amplitude (um)")
    ax.grid(True, alpha=0.3)
    if orders:
        ax.legend()
    return ax
