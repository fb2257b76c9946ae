"""Result of a time-domain run: named signals with units, statistics, spectra, files."""

from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.text_table import table
from ..errors import ModelError
from ..plotting.time_plots import plot_comprehensive_stiffness, plot_signals
from ..signal_names import SignalName, of_kind, parse_signal
from ..results import Arrays, Tabulated
from .erp_history import erp_history
from .signals import Spectrum, Waterfall, amplitude_spectrum, order_spectrum, waterfall
from .time_step import StepConvergence, describe_run

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

SCHEMA_VERSION = 1
"""Version of the time-response file layout."""


@dataclass(frozen=True)
class TimeResponse(Tabulated):
    """Named signals of a time-domain run.

    Signal names: ``<gear>.acceleration.x|y|z`` (m/s^2, housing frame),
    ``<gear>.bending_acceleration`` (m/s^2, the transverse acceleration along the
    gear's first mesh line of action), ``<gear>.speed_fluctuation`` (rad/s, about
    the shaft's own axis, mean removed), ``<mesh>.force`` (N, normal force),
    ``<bearing>.force.x|y|z``, ``.radial``, ``.axial`` (N, on the bearing,
    housing frame), ``probe:<shaft>@<mm>.u.x|y|z`` (m) for probes and, with a
    flexible housing, ``housing:<point>.acceleration`` (m/s^2, along the outward
    surface normal) and ``housing:<point>.acceleration.x|y|z`` for each of its
    measuring points.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times (s).
    signals : dict
        Signal name -> samples.
    units : dict
        Signal name -> unit.
    input_speed : numpy.ndarray
        Nominal input speed at each sample (rad/s).
    input_angle : numpy.ndarray
        Nominal input shaft angle at each sample (rad).
    info : dict
        Run metadata (model, housing, step and how it was chosen, step-convergence
        estimate, bearing-law forms, boundaries, steady-state time, cost per step,
        mesh frequencies, engine orders), plain JSON-able values; `describe` puts
        it in words.
    housing_velocity : numpy.ndarray or None
        With a flexible housing: (n, m) velocities of its own coordinates
        (bore-centre motions in the housing frame, modal), the input of
        `drivetrain_mbs.erp_history` (m/s, rad/s, 1/s).
    """

    time: np.ndarray
    signals: dict
    units: dict
    input_speed: np.ndarray
    input_angle: np.ndarray
    info: dict = field(default_factory=dict)
    housing_velocity: np.ndarray | None = field(default=None, repr=False)

    def __getitem__(self, component: str) -> SimpleNamespace:
        """Signals of one gear, mesh or bearing as attributes.

        Parameters
        ----------
        component : str
            Gear, mesh or bearing name.

        Returns
        -------
        types.SimpleNamespace
            E.g. ``run["G1"].acceleration`` (n, 3), ``run["B3"].force`` (n, 3),
            ``run["G1-G2"].force`` (n,).
        """
        parts = {n: parse_signal(n) for n in self.signals}
        names = [n for n, p in parts.items() if p is not None and p.owner == component]
        if not names:
            raise KeyError(f"no signals of {component!r}")
        out = {}
        for name in names:
            part = parts[name]
            if part.axis in ("x", "y", "z"):
                out.setdefault(part.quantity, {})[part.axis] = self.signals[name]
            else:
                out[part.field] = self.signals[name]
        for key, value in list(out.items()):
            if isinstance(value, dict):
                out[key] = np.column_stack([value["x"], value["y"], value["z"]])
        return SimpleNamespace(**out)

    def _signal(self, name: str) -> np.ndarray:
        if name in self.signals:
            return self.signals[name]
        if name + ".radial" in self.signals:  # "B3.force" -> its radial magnitude
            return self.signals[name + ".radial"]
        known = ", ".join(sorted(self.signals)[:12])
        raise ModelError(f"unknown signal {name!r} (for example {known}, ...)", "signal")

    def rms(self, name: str) -> float:
        """RMS of a signal about its mean.

        Parameters
        ----------
        name : str
            Signal name; a bearing's ``"<B>.force"`` means its radial force.

        Returns
        -------
        float
            The value (the signal's unit).
        """
        x = self._signal(name)
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    def max(self, name: str) -> float:
        """Largest absolute value of a signal.

        Parameters
        ----------
        name : str
            Signal name; a bearing's ``"<B>.force"`` means its radial force.

        Returns
        -------
        float
            The value (the signal's unit).
        """
        return float(np.max(np.abs(self._signal(name))))

    def peak_to_peak(self, name: str) -> float:
        """Peak-to-peak value of a signal.

        Parameters
        ----------
        name : str
            Signal name; a bearing's ``"<B>.force"`` means its radial force.

        Returns
        -------
        float
            The value (the signal's unit).
        """
        return float(np.ptp(self._signal(name)))

    def harmonic(self, name: str, frequency: float) -> complex:
        """Complex amplitude of one frequency component (least-squares fit).

        Fits mean + a cos(2 pi f t) + b sin(2 pi f t) over the whole run, so the
        frequency need not fall on an FFT line.

        Parameters
        ----------
        name : str
            Signal name.
        frequency : float
            Frequency (Hz).

        Returns
        -------
        complex
            a - i b: the signal is Re(A exp(i 2 pi f t)) about its mean (the signal's unit).
        """
        phase = 2.0 * np.pi * float(frequency) * self.time
        basis = np.column_stack([np.ones_like(phase), np.cos(phase), np.sin(phase)])
        coef = np.linalg.lstsq(basis, self._signal(name), rcond=None)[0]
        return complex(coef[1], -coef[2])

    def mean(self, name: str) -> float:
        """Mean of a signal.

        Parameters
        ----------
        name : str
            Signal name; a bearing's ``"<B>.force"`` means its radial force.

        Returns
        -------
        float
            The value (the signal's unit).
        """
        return float(np.mean(self._signal(name)))

    def spectrum(self, name: str, window: str = "hann") -> Spectrum:
        """Amplitude spectrum of a signal.

        Parameters
        ----------
        name : str
            Signal name; a bearing's ``"<B>.force"`` means its radial force.
        window : {"hann", "rect"}, optional
            Window.

        Returns
        -------
        Spectrum
            Frequencies (Hz) and amplitudes (the signal's unit).
        """
        return amplitude_spectrum(self.time, self._signal(name), window)

    def order_spectrum(self, name: str, points_per_revolution: int = 256) -> Spectrum:
        """Spectrum over orders of the input shaft (angle-domain resampling).

        Parameters
        ----------
        name : str
            Signal name.
        points_per_revolution : int, optional
            Samples per input revolution (-).

        Returns
        -------
        Spectrum
            Orders (-) and amplitudes (the signal's unit).
        """
        return order_spectrum(self.time, self._signal(name), self.input_angle,
                              points_per_revolution)

    def waterfall(self, name: str, slices: int = 20) -> Waterfall:
        """Slice spectra against input speed (run-ups).

        Parameters
        ----------
        name : str
            Signal name.
        slices : int, optional
            Number of slices (-).

        Returns
        -------
        Waterfall
            Speeds, frequencies and amplitudes.
        """
        return waterfall(self.time, self._signal(name), self.input_speed, slices)

    def summary(self) -> str:
        """Table of every signal: unit, mean, maximum, RMS and peak-to-peak.

        Returns
        -------
        str
            Plain-text table.
        """
        rows = [[n, self.units.get(n, ""), f"{np.mean(x):.4g}", f"{self.max(n):.4g}",
                 f"{self.rms(n):.4g}", f"{self.peak_to_peak(n):.4g}"]
                for n, x in self.signals.items()]
        return table(["signal", "unit", "mean", "max |x|", "RMS (dynamic)", "p2p"], rows)

    def step_convergence(self) -> StepConvergence | None:
        """The step-convergence estimate of the run (``simulate(check_step=True)``).

        Returns
        -------
        StepConvergence or None
            Acceleration RMS at the run's step and at half of it; None if not computed.
        """
        data = self.info.get("step_convergence")
        return None if data is None else StepConvergence.from_info(data)

    def describe(self) -> str:
        """How the run was computed: step and what it resolves, its convergence,
        bearing-law forms, boundaries, housing and duration.

        Returns
        -------
        str
            Plain text, one item per line.
        """
        return describe_run(self.info, self.step_convergence())

    def plot(self, names: Sequence[str] | None = None, spectrum: bool = False,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Time histories (or spectra) of some signals, one panel each.

        Parameters
        ----------
        names : sequence of str, optional
            Signals; default the mesh forces.
        spectrum : bool, optional
            Plot amplitude spectra instead of time histories.
        axes : sequence of matplotlib Axes, optional
            One per signal; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        names = names or of_kind(self.signals, "mesh")
        return plot_signals({"": self}, names, spectrum, axes)

    def plot_stiffness(self, bearings: Sequence[str] | None = None, axis: str = "radial",
                       axes: Sequence[Axes] | None = None) -> Figure:
        """Bearing and comprehensive stiffness and bore deformation over time (the
        housing-coupling paper's Fig. 12; `drivetrain_mbs.analyses.stiffness_signals`).

        Parameters
        ----------
        bearings : sequence of str, optional
            Bearings drawn; default every bearing of the run.
        axis : {"radial", "axial", "tilt", "x", "y", "z"}, optional
            Stiffness axis drawn.
        axes : sequence of two matplotlib Axes, optional
            Where to draw (stiffness, bore deformation); new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        names = of_kind(self.signals, "bearing", "stiffness", axis)
        if not names:
            raise ModelError(f"the run has no bearing stiffness signals along {axis!r}", "axis")
        owners = [SignalName.parse(n).component for n in names]
        chosen = owners if bearings is None else list(bearings)
        for b in chosen:
            if b not in owners:
                raise ModelError(f"no bearing {b!r} in the run (one of {', '.join(owners)})",
                                 "bearings")
        return plot_comprehensive_stiffness(self, chosen, axis, axes)

    def save(self, path: str | Path) -> None:
        """Write the run as ``<path>.npz`` (arrays) and ``<path>.json`` (names, units, info).

        Each file is written atomically (`drivetrain_base.atomic_files.atomic_write`): a crash
        leaves the old file or the new one, whole.

        Parameters
        ----------
        path : str or Path
            Target path without suffix (a suffix is replaced).
        """
        base = Path(path).with_suffix("")
        names = list(self.signals)
        extra = {} if self.housing_velocity is None else {"housing_velocity": self.housing_velocity}
        buffer = io.BytesIO()
        np.savez_compressed(buffer, time=self.time, input_speed=self.input_speed,
                            input_angle=self.input_angle,
                            signals=np.array([self.signals[n] for n in names]), **extra)
        meta = {"schema_version": SCHEMA_VERSION, "names": names, "units": self.units,
                "info": self.info}
        atomic_write(base.with_suffix(".npz"), buffer.getvalue())
        atomic_write(base.with_suffix(".json"), json.dumps(meta, indent=1).encode("utf-8"))

    @classmethod
    def load(cls, path: str | Path) -> "TimeResponse":
        """Read a run written by `save`.

        Parameters
        ----------
        path : str or Path
            Path without suffix (or either file).

        Returns
        -------
        TimeResponse
            The run.
        """
        base = Path(path).with_suffix("")
        try:
            meta = json.loads(base.with_suffix(".json").read_text(encoding="utf-8"))
            arrays = np.load(base.with_suffix(".npz"), allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise ModelError(f"cannot read the time response: {exc}", str(base)) from None
        if meta.get("schema_version") != SCHEMA_VERSION:
            raise ModelError(f"unsupported schema {meta.get('schema_version')!r} (this version "
                             f"reads {SCHEMA_VERSION})", "schema_version")
        signals = dict(zip(meta["names"], arrays["signals"]))
        velocity = arrays["housing_velocity"] if "housing_velocity" in arrays.files else None
        return cls(arrays["time"], signals, meta["units"], arrays["input_speed"],
                   arrays["input_angle"], meta["info"], velocity)

    def to_arrays(self) -> Arrays:
        """Statistics of every signal of the run, their histories, and the run's figures.

        Returns
        -------
        Arrays
            ``rms``, ``max``, ``mean``, ``peak_to_peak`` over ``signal`` (each in the
            signal's own unit, the ``unit`` coordinate), ``history`` over ``signal`` x
            ``time``, ``seconds_per_step`` (s); with a flexible housing also ``erp``
            (the mean ERP of the exterior surface, W).
        """
        names = list(self.signals)
        stats = {key: np.array([getattr(self, fn)(n) for n in names])
                 for key, fn in (("rms", "rms"), ("max", "max"), ("mean", "mean"),
                                 ("peak_to_peak", "peak_to_peak"))}
        data = {key: (("signal",), values, "signal unit") for key, values in stats.items()}
        data["history"] = (("signal", "time"), np.array([self.signals[n] for n in names]),
                           "signal unit")
        data["seconds_per_step"] = ((), np.array(self.info.get("seconds_per_step", np.nan)), "s")
        if self.housing_velocity is not None:
            data["erp"] = ((), np.array(erp_history(self).mean), "W")
        coords = {"signal": ("signal", np.array(names, dtype=str), "-"),
                  "unit": ("signal", np.array([self.units.get(n, "") for n in names], dtype=str),
                           "-"),
                  "time": ("time", np.asarray(self.time, dtype=float), "s")}
        table = ("rms", "max", "peak_to_peak") + (("erp",) if "erp" in data else ())
        return Arrays(data, coords, table)


