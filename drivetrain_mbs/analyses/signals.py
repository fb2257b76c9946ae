"""Signal processing of time histories: spectra, order spectra, waterfalls, steady state."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelError
from ..plotting.time_plots import plot_spectrum, plot_waterfall
from ..results import Arrays, FieldsFile, Tabulated, speed_coords

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure


@dataclass(frozen=True)
class Spectrum(Tabulated, FieldsFile):
    """Single-sided amplitude spectrum.

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequencies (Hz), or orders (-) for an order spectrum.
    amplitude : numpy.ndarray
        Amplitude of each line (the signal's unit).
    resolution : float
        Line spacing (Hz or orders).
    """

    frequency: np.ndarray
    amplitude: np.ndarray
    resolution: float

    def peak(self, near: float, width: float | None = None) -> tuple[float, float]:
        """Largest line within a band around a frequency.

        Parameters
        ----------
        near : float
            Band centre (Hz or orders).
        width : float, optional
            Half width of the band (Hz or orders); default two lines.

        Returns
        -------
        tuple of float
            (frequency, amplitude) of the largest line there.
        """
        width = 2 * self.resolution if width is None else width
        band = np.abs(self.frequency - near) <= width
        if not np.any(band):
            raise ModelError(f"no spectral line within {width:g} of {near:g}", "near")
        i = np.flatnonzero(band)[np.argmax(self.amplitude[band])]
        return float(self.frequency[i]), float(self.amplitude[i])

    def to_arrays(self) -> Arrays:
        """Amplitude per line.

        Returns
        -------
        Arrays
            ``amplitude`` over ``line`` (the signal's unit) and the ``frequency``
            coordinate (Hz, or orders for an order spectrum), ``resolution``.
        """
        data = {"amplitude": (("line",), np.asarray(self.amplitude), "signal unit"),
                "resolution": ((), np.array(self.resolution), "Hz or order")}
        coords = {"frequency": ("line", np.asarray(self.frequency, dtype=float), "Hz or order")}
        return Arrays(data, coords, ("resolution",))

    def plot(self, ax: Axes | None = None, order: bool = False,
             unit: str = "signal unit") -> Figure:
        """Amplitude against frequency (or order).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.
        order : bool, optional
            The spectrum is an order spectrum (x axis in orders).
        unit : str, optional
            Unit of the amplitude, for the axis label.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_spectrum(self, ax, order, unit)


def amplitude_spectrum(time: np.ndarray, values: np.ndarray, window: str = "hann") -> Spectrum:
    """Amplitude spectrum of a uniformly sampled signal (mean removed).

    Parameters
    ----------
    time : numpy.ndarray
        Sample times, uniform (s).
    values : numpy.ndarray
        Samples (any unit).
    window : {"hann", "rect"}, optional
        Window; amplitudes are corrected by the window's coherent gain.

    Returns
    -------
    Spectrum
        Amplitudes of the harmonic components (the signal's unit).
    """
    values = np.asarray(values, dtype=float)
    if len(values) < 8:
        raise ModelError("needs at least 8 samples", "values")
    dt = float(time[1] - time[0])
    w = np.hanning(len(values)) if window == "hann" else np.ones(len(values))
    if window not in ("hann", "rect"):
        raise ModelError(f"unknown window {window!r}; use 'hann' or 'rect'", "window")
    spectrum = np.fft.rfft((values - values.mean()) * w)
    amplitude = 2.0 * np.abs(spectrum) / w.sum()
    frequency = np.fft.rfftfreq(len(values), dt)
    return Spectrum(frequency, amplitude, float(frequency[1]))


def order_spectrum(time: np.ndarray, values: np.ndarray, angle: np.ndarray,
                   points_per_revolution: int = 64) -> Spectrum:
    """Order spectrum: the signal resampled at equal angles of a reference shaft.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times (s).
    values : numpy.ndarray
        Samples (any unit).
    angle : numpy.ndarray
        Nominal rotation angle of the reference shaft at each sample (rad), increasing.
    points_per_revolution : int, optional
        Angular resampling density (-); orders up to half of it are resolved.

    Returns
    -------
    Spectrum
        Amplitudes per order of the reference shaft (the signal's unit).
    """
    revolutions = (angle - angle[0]) / (2 * np.pi)
    total = revolutions[-1]
    if total < 1.0:
        raise ModelError("the reference shaft turns less than one revolution", "angle")
    grid = np.arange(0.0, total, 1.0 / points_per_revolution)
    resampled = np.interp(grid, revolutions, values)
    spec = amplitude_spectrum(grid, resampled)
    return Spectrum(spec.frequency, spec.amplitude, spec.resolution)


def steady_state_time(time: np.ndarray, values: np.ndarray, windows: int = 10,
                      tolerance: float = 0.02) -> float | None:
    """Start of the steady state: the RMS of each later window within a tolerance of the last.

    Parameters
    ----------
    time : numpy.ndarray
        Sample times (s).
    values : numpy.ndarray
        Samples (any unit).
    windows : int, optional
        Number of equal windows the run is cut into (-).
    tolerance : float, optional
        Relative RMS tolerance (-).

    Returns
    -------
    float or None
        Start time of the first window from which the signal is steady (s); None if
        even the last two windows differ or the run has fewer than two samples per window.
    """
    if len(values) < 2 * windows:  # too short a run to judge
        return None
    chunks = np.array_split(np.asarray(values, dtype=float), windows)
    starts = [time[0]] + [time[sum(len(c) for c in chunks[:i])] for i in range(1, windows)]
    rms = np.array([np.sqrt(np.mean((c - c.mean()) ** 2)) for c in chunks])
    ref = max(rms[-1], 1e-300)
    steady = np.abs(rms / ref - 1.0) <= tolerance
    if not steady[-2]:
        return None
    first = windows - 1
    while first > 0 and steady[first - 1]:
        first -= 1
    return float(starts[first])


@dataclass(frozen=True)
class Waterfall(Tabulated, FieldsFile):
    """Spectra of consecutive slices of a run-up.

    Attributes
    ----------
    speed : numpy.ndarray
        Mean input speed of each slice (rad/s).
    frequency : numpy.ndarray
        Frequencies of the slice spectra (Hz).
    amplitude : numpy.ndarray
        (n_slices, n_frequencies) amplitudes (the signal's unit).
    """

    speed: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray

    def plot(self, ax: Axes | None = None, orders: Sequence[tuple[str, float]] = (),
             unit: str = "signal unit") -> Figure:
        """Colour map of the slice spectra against input speed, with order lines.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; new figure when omitted.
        orders : sequence of (str, float), optional
            (label, frequency per unit input speed in Hz per rad/s) lines.
        unit : str, optional
            Unit of the amplitude, for the colour bar's label.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_waterfall(self, ax, orders, unit)

    def to_arrays(self) -> Arrays:
        """Slice spectra over speed and frequency.

        Returns
        -------
        Arrays
            ``amplitude`` over ``speed`` x ``frequency`` (the signal's unit).
        """
        coords = dict(speed_coords(self.speed),
                      frequency=("frequency", np.asarray(self.frequency, dtype=float), "Hz"))
        return Arrays({"amplitude": (("speed", "frequency"), np.asarray(self.amplitude),
                                     "signal unit")}, coords)


def waterfall(time: np.ndarray, values: np.ndarray, speed: np.ndarray,
              slices: int = 20) -> Waterfall:
    """Spectra of consecutive, equal slices of a run (Hann window each).

    Parameters
    ----------
    time : numpy.ndarray
        Sample times (s).
    values : numpy.ndarray
        Samples (any unit).
    speed : numpy.ndarray
        Input speed at each sample (rad/s).
    slices : int, optional
        Number of slices (-).

    Returns
    -------
    Waterfall
        Slice spectra.
    """
    n = len(values) // slices
    if n < 16:
        raise ModelError("too few samples per slice; use fewer slices", "slices")
    spectra, speeds = [], []
    for i in range(slices):
        part = slice(i * n, (i + 1) * n)
        spectra.append(amplitude_spectrum(time[part], values[part]).amplitude)
        speeds.append(float(np.mean(speed[part])))
    freq = np.fft.rfftfreq(n, float(time[1] - time[0]))
    return Waterfall(np.array(speeds), freq, np.array(spectra))
