"""Signal correlation: RMS and maximum of simulated against measured signals.

The housing-coupling paper's Table 4 compares, at each measuring point, the RMS
of the simulated and of the measured acceleration and their percent error;
`correlate` gives that table for any pairs of signals, with the maximum as well,
and draws the pairs over each other (time, spectrum, order spectrum).

Percent error = 100 (simulated - measured) / measured: positive when the model
over-predicts. RMS is taken about each signal's mean (the dynamic part), the
maximum is the largest absolute value, both over the chosen time window.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..analyses.signals import amplitude_spectrum, order_spectrum
from ..errors import ModelError
from drivetrain_base.text_table import table
from ..plotting.correlation_plots import plot_overlay
from ..results import Arrays
from .channels import check_labels, check_run, samples, unit_of

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

PlotDomain = Literal["time", "spectrum", "orders"]
"""What `Correlation.plot` draws: time histories, amplitude spectra or order spectra."""


@dataclass(frozen=True)
class SignalPair:
    """One simulated signal against its measured counterpart.

    Attributes
    ----------
    simulated : str
        Signal name in the simulated run.
    measured : str
        Signal name in the measured run (the channel).
    unit : str
        Common unit.
    rms_simulated : float
        RMS of the simulated signal about its mean (the unit).
    rms_measured : float
        RMS of the measured signal about its mean (the unit).
    max_simulated : float
        Largest absolute simulated value (the unit).
    max_measured : float
        Largest absolute measured value (the unit).
    """

    simulated: str
    measured: str
    unit: str
    rms_simulated: float
    rms_measured: float
    max_simulated: float
    max_measured: float

    @property
    def rms_error(self) -> float:
        """RMS error, 100 (simulated - measured) / measured; NaN for a zero measurement (%)."""
        return _percent(self.rms_simulated, self.rms_measured)

    @property
    def max_error(self) -> float:
        """Maximum error, 100 (simulated - measured) / measured; NaN for a zero measurement (%)."""
        return _percent(self.max_simulated, self.max_measured)


def _percent(simulated: float, measured: float) -> float:
    return float("nan") if measured == 0 else 100.0 * (simulated - measured) / measured


@dataclass(frozen=True)
class Correlation:
    """Simulated against measured signals: the paper's Table 4 and overlays.

    Attributes
    ----------
    pairs : tuple of SignalPair
        One entry per compared pair, in the order given.
    window : tuple of float
        Time window the numbers are taken over (s).
    simulated : object
        The simulated run (``time``, ``signals``, ``units``).
    measured : object
        The measured run, of the same form.
    labels : tuple of str
        Names of the two sides in tables and figures.
    """

    pairs: tuple
    window: tuple
    simulated: Any = field(repr=False)
    measured: Any = field(repr=False)
    labels: tuple = ("simulated", "measured")

    def table(self) -> str:
        """RMS and maximum of each pair, both sides and the percent errors.

        Returns
        -------
        str
            Plain-text table like the housing-coupling paper's Table 4.
        """
        sim, meas = self.labels
        rows = [[p.simulated, p.measured, p.unit, f"{p.rms_simulated:.4g}",
                 f"{p.rms_measured:.4g}", f"{p.rms_error:+.1f}", f"{p.max_simulated:.4g}",
                 f"{p.max_measured:.4g}", f"{p.max_error:+.1f}"] for p in self.pairs]
        return table(["signal", "channel", "unit", f"RMS {sim}", f"RMS {meas}", "RMS error %",
                      f"max {sim}", f"max {meas}", "max error %"], rows)

    def to_arrays(self) -> Arrays:
        """The table as labelled arrays over ``pair`` (the result protocol).

        Returns
        -------
        Arrays
            ``rms_simulated``, ``rms_measured``, ``max_simulated``, ``max_measured``
            (each pair's unit, the ``unit`` coordinate), ``rms_error``, ``max_error`` (%).
        """
        keys = ("rms_simulated", "rms_measured", "max_simulated", "max_measured")
        data = {k: (("pair",), np.array([getattr(p, k) for p in self.pairs]), "pair unit")
                for k in keys}
        data.update({k: (("pair",), np.array([getattr(p, k) for p in self.pairs]), "%")
                     for k in ("rms_error", "max_error")})
        coords = {"pair": ("pair", np.array([p.simulated for p in self.pairs], dtype=str), "-"),
                  "channel": ("pair", np.array([p.measured for p in self.pairs], dtype=str), "-"),
                  "unit": ("pair", np.array([p.unit for p in self.pairs], dtype=str), "-")}
        return Arrays(data, coords, tuple(data))

    def describe(self) -> str:
        """How the numbers were computed.

        Returns
        -------
        str
            Plain text, one item per line.
        """
        t0, t1 = self.window
        return "\n".join([
            f"time window {t0:.6g} s to {t1:.6g} s on both sides",
            "RMS about each signal's mean; maximum = largest absolute value",
            f"error = 100 ({self.labels[0]} - {self.labels[1]}) / {self.labels[1]} (%)"])

    def plot(self, *, domain: PlotDomain = "time", points_per_revolution: int = 256,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Each pair drawn over each other, one panel per pair.

        Parameters
        ----------
        domain : {"time", "spectrum", "orders"}, optional
            Time histories, amplitude spectra (Hann window) or order spectra of the
            input shaft (both runs need ``input_angle``, rad).
        points_per_revolution : int, optional
            Angle-domain samples per input revolution for order spectra (-).
        axes : sequence of matplotlib Axes, optional
            One per pair; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        if domain not in ("time", "spectrum", "orders"):
            raise ModelError(f"must be 'time', 'spectrum' or 'orders', got {domain!r}",
                             "domain")
        curves = [(f"{p.simulated} / {p.measured}", p.unit,
                   self._curve(self.simulated, p.simulated, domain, points_per_revolution),
                   self._curve(self.measured, p.measured, domain, points_per_revolution))
                  for p in self.pairs]
        xlabel = {"time": "time (s)", "spectrum": "frequency (Hz)", "orders": "order (-)"}
        return plot_overlay(curves, self.labels, xlabel[domain], log=domain != "time",
                            axes=axes)

    def _curve(self, run: Any, name: str, domain: str, points: int):
        time, values = _windowed(run, name, self.window)
        if domain == "time":
            return time, values
        if domain == "spectrum":
            spec = amplitude_spectrum(time, values)
            return spec.frequency, spec.amplitude
        angle = getattr(run, "input_angle", None)
        if angle is None:
            raise ModelError("an order spectrum needs the run's input_angle (rad)", "domain")
        keep = _mask(run.time, self.window)
        spec = order_spectrum(time, values, np.asarray(angle)[keep], points)
        return spec.frequency, spec.amplitude


def _mask(time: np.ndarray, window: tuple) -> np.ndarray:
    time = np.asarray(time, dtype=float)
    return (time >= window[0]) & (time <= window[1])


def _windowed(run: Any, name: str, window: tuple) -> tuple[np.ndarray, np.ndarray]:
    keep = _mask(run.time, window)
    return np.asarray(run.time, dtype=float)[keep], samples(run, name, "pairs")[keep]


def _pair_list(pairs: Any) -> list[tuple[str, str]]:
    if isinstance(pairs, Mapping):
        items = list(pairs.items())
    elif isinstance(pairs, Sequence) and not isinstance(pairs, str):
        items = [(p, p) if isinstance(p, str) else tuple(p) for p in pairs]
    else:
        raise ModelError("must map simulated names to measured names, or list names or "
                         "(simulated, measured) pairs", "pairs")
    if not items:
        raise ModelError("needs at least one pair", "pairs")
    for item in items:
        if len(item) != 2 or not all(isinstance(n, str) and n for n in item):
            raise ModelError(f"{item!r} is not a (simulated, measured) pair of names", "pairs")
    return items


def _window(simulated: Any, measured: Any, window: Any) -> tuple[float, float]:
    t0 = max(float(simulated.time[0]), float(measured.time[0]))
    t1 = min(float(simulated.time[-1]), float(measured.time[-1]))
    if window is not None:
        if len(window) != 2 or not window[0] < window[1]:
            raise ModelError("must be (start, end) with start < end (s)", "window")
        t0, t1 = max(t0, float(window[0])), min(t1, float(window[1]))
    if not t0 < t1:
        raise ModelError(f"the two runs share no time (simulated {simulated.time[0]:.6g}-"
                         f"{simulated.time[-1]:.6g} s, measured {measured.time[0]:.6g}-"
                         f"{measured.time[-1]:.6g} s)", "window")
    return t0, t1


def _pair(simulated: Any, measured: Any, names: tuple[str, str], window: tuple) -> SignalPair:
    sim_name, meas_name = names
    unit, meas_unit = unit_of(simulated, sim_name), unit_of(measured, meas_name)
    if unit != meas_unit:
        raise ModelError(f"units differ: {sim_name!r} in {unit!r}, {meas_name!r} in "
                         f"{meas_unit!r}", f"pairs.{sim_name}")
    stats = []
    for run, name in ((simulated, sim_name), (measured, meas_name)):
        values = _windowed(run, name, window)[1]
        if values.size < 2:
            raise ModelError(f"fewer than two samples of {name!r} in the window", "window")
        if not np.all(np.isfinite(values)):
            raise ModelError(f"{name!r} has NaN or infinite samples in the window",
                             f"pairs.{sim_name}")
        stats.append((float(np.std(values)), float(np.max(np.abs(values)))))
    return SignalPair(sim_name, meas_name, unit, stats[0][0], stats[1][0], stats[0][1],
                      stats[1][1])


def correlate(simulated: Any, measured: Any, *, pairs: Any,
              window: tuple[float, float] | None = None,
              labels: tuple[str, str] = ("simulated", "measured")) -> Correlation:
    """Compare signals of a simulated and a measured run (or of two models).

    Parameters
    ----------
    simulated : object
        Run with ``time`` (s), ``signals`` (name -> samples) and ``units`` (name ->
        unit): a `TimeResponse` or measured data read into that form.
    measured : object
        Run of the same form; its sampling may differ from the simulated one.
    pairs : mapping or sequence
        Simulated name -> measured name, or a sequence of names (the same on both
        sides) or of (simulated, measured) tuples. A bearing's ``"<B>.force"`` means
        its radial force, as in `TimeResponse`.
    window : tuple of float, optional
        (start, end) time window (s); default the time both runs cover.
    labels : tuple of str, optional
        Names of the two sides in tables and figures.

    Returns
    -------
    Correlation
        RMS and maximum of each pair, both sides, percent errors; `Correlation.plot`
        overlays them.
    """
    check_run(simulated, "simulated")
    check_run(measured, "measured")
    check_labels(labels)
    span = _window(simulated, measured, window)
    rows = tuple(_pair(simulated, measured, names, span) for names in _pair_list(pairs))
    return Correlation(rows, span, simulated, measured, labels)
