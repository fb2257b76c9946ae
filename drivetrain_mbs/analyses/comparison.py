"""Comparison of two time-domain runs (the housing-coupling paper's Tables 5-7)."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.text_table import table
from ..plotting.time_plots import plot_signals
from ..results import Arrays

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure



@dataclass(frozen=True)
class Comparison:
    """Maximum and RMS of signals in two runs, with percent changes.

    Attributes
    ----------
    labels : tuple of str
        Names of run a and run b.
    rows : list of tuple
        (signal, unit, max a, max b, max change %, RMS a, RMS b, RMS change %).
    run_a, run_b : TimeResponse
        The runs.
    """

    labels: tuple
    rows: list
    run_a: object
    run_b: object

    def _header(self) -> list[str]:
        a, b = self.labels
        return ["signal", "unit", f"max {a}", f"max {b}", "max change %", f"RMS {a}", f"RMS {b}",
                "RMS change %"]

    def _cells(self) -> list[list[str]]:
        return [[r[0], r[1]] + [f"{v:.4g}" for v in r[2:4]] + [f"{r[4]:+.1f}"]
                + [f"{v:.4g}" for v in r[5:7]] + [f"{r[7]:+.1f}"] for r in self.rows]

    def table(self) -> str:
        """Plain-text table.

        Returns
        -------
        str
            One row per signal.
        """
        return table(self._header(), self._cells())

    def to_markdown(self) -> str:
        """Markdown table.

        Returns
        -------
        str
            One row per signal.
        """
        lines = ["| " + " | ".join(self._header()) + " |", "|" + "---|" * 8]
        lines += ["| " + " | ".join(c) + " |" for c in self._cells()]
        return "\n".join(lines) + "\n"

    def to_csv(self, path: str | Path) -> None:
        """Write the table as CSV.

        Parameters
        ----------
        path : str or Path
            Target file.
        """
        with Path(path).open("w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(self._header())
            writer.writerows([list(r) for r in self.rows])

    def plot_spectra(self, names: Sequence[str], axes: Sequence[Axes] | None = None) -> Figure:
        """Spectra of both runs overlaid (the paper's Figures 21-23 style).

        Parameters
        ----------
        names : sequence of str
            Signals.
        axes : sequence of matplotlib Axes, optional
            One per signal; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        runs = dict(zip(self.labels, (self.run_a, self.run_b)))
        return plot_signals(runs, list(names), True, axes)

    def plot(self, names: Sequence[str] | None = None,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Spectra of both runs overlaid (see `plot_spectra`).

        Parameters
        ----------
        names : sequence of str, optional
            Signals; default those of the table.
        axes : sequence of matplotlib Axes, optional
            One per signal; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return self.plot_spectra(names or [r[0] for r in self.rows], axes)

    def to_arrays(self) -> Arrays:
        """Maxima, RMS and their changes per signal and run.

        Returns
        -------
        Arrays
            ``max``, ``rms`` over ``signal`` x ``run`` (the signal's unit, the
            ``unit`` coordinate), ``max_change``, ``rms_change`` over ``signal`` (%).
        """
        rows = self.rows
        data = {"max": (("signal", "run"), np.array([[r[2], r[3]] for r in rows]).reshape(-1, 2),
                        "signal unit"),
                "max_change": (("signal",), np.array([r[4] for r in rows], dtype=float), "%"),
                "rms": (("signal", "run"), np.array([[r[5], r[6]] for r in rows]).reshape(-1, 2),
                        "signal unit"),
                "rms_change": (("signal",), np.array([r[7] for r in rows], dtype=float), "%")}
        coords = {"signal": ("signal", np.array([r[0] for r in rows], dtype=str), "-"),
                  "unit": ("signal", np.array([r[1] for r in rows], dtype=str), "-"),
                  "run": ("run", np.array(self.labels, dtype=str), "-")}
        return Arrays(data, coords, tuple(data))
