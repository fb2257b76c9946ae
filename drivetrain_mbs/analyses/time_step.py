"""The time step of a time-domain run: chosen from the content it must resolve.

Exudyn's generalized-alpha (Arnold-Bruels form, the equations of motion held at
the step's end, spectral radius rho_inf) turns a harmonic of frequency f into the
steady state of the continuous model driven at f (1 + eps): with Omega = 2 pi f h,
z = exp(i Omega) and the method's parameters, velocity and acceleration of the
discrete steady state are S1 x and S2 x with S1, S2 rational in z (`frequency_error`),
and eps = sqrt(-S2 h^2) / Omega - 1 ~ Omega^2 / 12 (rho_inf = 0.9: 1.169 % error
of S2 at 24 samples per period, the trapezoidal rule 1.154 %). The error of a
steady response depends on the excitation's frequencies, not on the model's
modes: a mode above the content answers quasi-statically, its start-up
vibration is damped. So the step resolves

- the mesh excitation: mesh frequency times the highest harmonic of the mesh
  law whose stiffness or transmission-error coefficient reaches `HARMONIC_FLOOR`
  of its largest (at the highest speed of a run-up), at least the mesh frequency;
- the engine orders at the highest speed;
- the requested output band (``band``), and with it every retained mode below it;

at a frequency error of `PERIOD_ERROR` (0.5 %: 25.9 samples per period at rho_inf = 0.9).
An acceleration amplitude moves by its FRF's log-slope s times eps (s = 2 on a
stiffness line, larger near a resonance); measured on vehicle_3axis the change per
halving is 3/4 s eps with s = 0.6-0.8 (gear bending) and 1.8-2.3 (housing points)
(docs/housing_coupling.md, "Choice of the step").
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from drivetrain_base.text_table import table
from ..errors import ModelError, ResolutionWarning
from ..plotting.time_plots import plot_step_convergence
from ..results import Arrays, FieldsFile, Tabulated
from ..signal_names import of_kind

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike
    from ..exudyn_model.model import BuiltModel
    from .time_response import TimeResponse

PERIOD_ERROR = 0.005
"""Frequency (period) error of the integrator at the highest resolved frequency, auto step."""
WARN_ERROR = 0.01
"""Frequency error at the content above which a user's step warns (twice `PERIOD_ERROR`)."""
HARMONIC_FLOOR = 1e-3
"""Mesh-law harmonics below this fraction of the largest one are not resolved content."""


@dataclass(frozen=True)
class StepChoice:
    """How the time step of a run was chosen and what it resolves.

    Attributes
    ----------
    step : float
        The step (s).
    source : {"auto", "user"}
        Chosen from the content, or given by the user.
    frequency : float
        Highest frequency of the run's content (Hz).
    content : str
        What that frequency is (e.g. ``"mesh C-E harmonic 8"``, ``"band"``).
    frequency_error : float
        Relative frequency (period) error of the integrator there at this step (-).
    resolving_step : float
        The step whose frequency error there is `PERIOD_ERROR` (s).
    highest_mode : float or None
        Highest retained housing mode (Hz), resolved only if below ``frequency``;
        None without a flexible housing.
    """

    step: float
    source: Literal["auto", "user"]
    frequency: float
    content: str
    frequency_error: float
    resolving_step: float
    highest_mode: float | None = None

    def describe(self) -> str:
        """One line: the step, its source and what it resolves.

        Returns
        -------
        str
            The text.
        """
        if self.frequency <= 0.0:
            return (f"step {self.step:.3g} s ({self.source}); the run has no mesh, engine-order "
                    "or band frequency to check it against")
        mode = ("" if self.highest_mode is None else
                f"; highest housing mode {self.highest_mode:.0f} Hz "
                + ("resolved" if self.highest_mode <= self.frequency else "not resolved "
                   "(above the content: quasi-static, damped)"))
        return (f"step {self.step:.3g} s ({self.source}) for {self.frequency:.0f} Hz "
                f"({self.content}): {1 / (self.frequency * self.step):.1f} samples per period"
                f", {_error_text(self.frequency_error, 2)}{mode}")

    def as_info(self) -> dict:
        """The choice as plain JSON-able values (`TimeResponse.info` keys).

        Returns
        -------
        dict
            ``step``, ``step_source``, ``step_frequency``, ``step_content``,
            ``step_frequency_error``, ``step_resolving``, ``highest_housing_mode``.
        """
        return {"step": self.step, "step_source": self.source,
                "step_frequency": self.frequency, "step_content": self.content,
                "step_frequency_error": self.frequency_error,
                "step_resolving": (self.resolving_step if math.isfinite(self.resolving_step)
                                   else None),
                "highest_housing_mode": self.highest_mode}


def _error_text(error: float, digits: int = 1) -> str:
    """The frequency error in words: a percentage, or that the step cannot carry the frequency."""
    if not math.isfinite(error):
        return "the integrator cannot represent that frequency at this step (near or past Nyquist)"
    return f"frequency error {100 * error:.{digits}f} %"


def frequency_error(omega_h: float | ArrayLike,
                    spectral_radius: float = 0.9) -> float | np.ndarray:
    """Relative frequency error of generalized-alpha at Omega = 2 pi f h.

    Parameters
    ----------
    omega_h : float or array_like
        Omega = 2 pi f h, radians per step (-).
    spectral_radius : float, optional
        rho_inf of the method (-).

    Returns
    -------
    float or numpy.ndarray
        |eps|: the discrete steady state is the continuous one at f (1 + eps),
        eps = sqrt(-S2 h^2) / Omega - 1 complex (its imaginary part the numerical
        damping, below 1 % of eps at rho_inf = 0.9 and 6 samples per period or more)
        (-); infinite at two samples per period or fewer (Omega >= pi).
    """
    rho = float(spectral_radius)
    am, af = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
    gamma = 0.5 + af - am
    beta = 0.25 * (gamma + 0.5) ** 2
    w = np.asarray(omega_h, dtype=float)
    z = np.exp(1j * w)
    d = ((1 - gamma) + gamma * z) + ((0.5 - beta) + beta * z) * (z - 1)
    s2 = (z - 1) ** 2 / d * ((1 - am) * z + am) / ((1 - af) * z + af)   # acceleration / x, h^2
    with np.errstate(all="ignore"):
        out = np.abs(np.sqrt(-s2 + 0j) / w - 1.0)
    out = np.where(w < math.pi, out, np.inf)      # two samples a period or fewer: aliased
    return float(out) if out.ndim == 0 else out


def resolving_step(frequency: float, spectral_radius: float = 0.9,
                   tolerance: float = PERIOD_ERROR) -> float:
    """The largest step whose frequency error at a frequency is a tolerance.

    Parameters
    ----------
    frequency : float
        Frequency (Hz).
    spectral_radius : float, optional
        rho_inf of the method (-).
    tolerance : float, optional
        Frequency error (-).

    Returns
    -------
    float
        The step (s).
    """
    lo, hi = 1e-4, 3.0                     # Omega bracket: eps(1e-4) ~ 1e-9, eps(3) >> 1
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if frequency_error(mid, spectral_radius) < tolerance else (lo, mid)
    return lo / (2 * math.pi * frequency)


def content_frequency(model: BuiltModel, speed_factor: float = 1.0,
                      band: float | None = None) -> tuple[float, str]:
    """Highest frequency a run of a built model must resolve, and what it is.

    Parameters
    ----------
    model : BuiltModel
        The model (its mesh laws and operating point).
    speed_factor : float, optional
        Highest speed of the run over the operating point's (a run-up's end) (-).
    band : float, optional
        Requested output band (Hz).

    Returns
    -------
    (float, str)
        Frequency (Hz) and its description.
    """
    candidates = [(0.0, "none")]
    linear = model.options.mesh_model == "linear"      # no mesh-law harmonics act
    for name, mesh in model.registry.meshes.items():
        f = speed_factor * mesh.law.mesh_frequency / (2 * math.pi)
        top = 1 if linear else _highest_harmonic(mesh.law)
        candidates.append((f * top, f"mesh {name} harmonic {top}"))
    excitation = model.operating.excitation
    if excitation is not None and len(excitation.orders):
        top = max(excitation.orders)
        candidates.append((speed_factor * top * model.operating.input_speed / (2 * math.pi),
                           f"engine order {top:g}"))
    if band is not None:
        candidates.append((float(band), "band"))
    return max(candidates)


def _highest_harmonic(law) -> int:
    """Highest significant harmonic of a mesh law's stiffness and excitation (at least 1)."""
    top = 1
    for series in (law.stiffness_harmonics, law.ste_harmonics):
        size = np.abs(np.asarray(series, dtype=complex))
        if size.size and size.max() > 0.0:
            top = max(top, int(np.nonzero(size >= HARMONIC_FLOOR * size.max())[0][-1]) + 1)
    return top


def choose_step(model: BuiltModel, step: float | None, *, speed_factor: float = 1.0,
                band: float | None = None, spectral_radius: float = 0.9,
                max_step: float = math.inf) -> StepChoice:
    """The run's step: chosen from the content, or the user's checked against it.

    Parameters
    ----------
    model : BuiltModel
        The model.
    step : float or None
        The user's step (s); None chooses it.
    speed_factor : float, optional
        Highest speed of the run over the operating point's (-).
    band : float, optional
        Requested output band (Hz).
    spectral_radius : float, optional
        rho_inf of the integrator (-).
    max_step : float, optional
        Largest automatic step (s).

    Returns
    -------
    StepChoice
        The choice. A user step whose frequency error at the content exceeds
        `WARN_ERROR` warns (`ResolutionWarning`) naming the step, the frequency
        and the step that resolves it.
    """
    frequency, content = content_frequency(model, speed_factor, band)
    if frequency <= 0.0:
        if step is None:
            raise ModelError("the run has no mesh, engine-order or band frequency to choose "
                             "its step for: give the step (s) or a band (Hz)", "step")
        return StepChoice(float(step), "user", 0.0, content, 0.0, math.inf, _highest_mode(model))
    fine = resolving_step(frequency, spectral_radius)
    chosen = min(fine, max_step) if step is None else float(step)
    error = frequency_error(2 * math.pi * frequency * chosen, spectral_radius)
    if step is not None and error > WARN_ERROR:
        warnings.warn(f"step {chosen:.3g} s under-resolves {frequency:.0f} Hz ({content}): "
                      f"{1 / (frequency * chosen):.1f} samples per period, {_error_text(error)}; "
                      f"step={fine:.3g} s (or step=None) resolves it",
                      ResolutionWarning, stacklevel=3)
    return StepChoice(chosen, "auto" if step is None else "user", frequency, content,
                      error, fine, _highest_mode(model))


def _highest_mode(model) -> float | None:
    entry = model.registry.housing
    if entry is None or entry.massless or not entry.housing.n_modes:
        return None
    used = entry.housing
    return float(np.max(used.eigenfrequencies()))


CHECK_WINDOW = 0.02
"""Simulated time of the half-step rerun of ``simulate(check_step=True)`` (s)."""
ORDER = 2
"""Convergence order of the accelerations' RMS in the step (generalized-alpha; measured
ratios of 2.7-5.2 per halving on vehicle_3axis, docs/housing_coupling.md)."""


@dataclass(frozen=True)
class StepConvergence(Tabulated, FieldsFile):
    """Step convergence of a run: acceleration RMS at its step and at half of it.

    Both runs start from the static state and cover ``[0, window]``; RMS about
    the mean over that window.

    Attributes
    ----------
    step : float
        The run's step (s).
    window : float
        Simulated time compared (s).
    names : tuple of str
        Signals compared (gear bending and housing-point normal accelerations).
    rms : tuple of float
        Their RMS at ``step`` (m/s^2).
    rms_half : tuple of float
        Their RMS at ``step / 2`` (m/s^2).
    """

    step: float
    window: float
    names: tuple
    rms: tuple
    rms_half: tuple

    @property
    def change(self) -> np.ndarray:
        """Relative change of each RMS from the step to half of it (-)."""
        a, b = np.asarray(self.rms, dtype=float), np.asarray(self.rms_half, dtype=float)
        return (b - a) / np.where(b != 0.0, b, 1.0)

    @property
    def error(self) -> np.ndarray:
        """Richardson estimate of the run's relative error per signal, order `ORDER` (-)."""
        return -self.change * 2 ** ORDER / (2 ** ORDER - 1)

    def largest(self) -> tuple[str, float]:
        """The signal with the largest estimated error and that error.

        Returns
        -------
        (str, float)
            Name and relative error (-).
        """
        k = int(np.argmax(np.abs(self.error)))
        return self.names[k], float(self.error[k])

    def summary(self) -> str:
        """Table of the RMS at both steps, their change and the estimated error.

        Returns
        -------
        str
            Plain text.
        """
        rows = [[n, f"{a:.4g}", f"{b:.4g}", f"{100 * c:+.2f}", f"{100 * e:+.2f}"]
                for n, a, b, c, e in zip(self.names, self.rms, self.rms_half, self.change,
                                         self.error)]
        name, worst = self.largest()
        head = (f"step convergence over {self.window:g} s, step {self.step:.3g} s against "
                f"{self.step / 2:.3g} s: largest estimated error {100 * abs(worst):.2f} % "
                f"({name})\n")
        return head + table(["signal", f"RMS {self.step:.3g} s", f"RMS {self.step / 2:.3g} s",
                             "change %", "error % (Richardson)"], rows)

    def as_info(self) -> dict:
        """Plain JSON-able values (`TimeResponse.info["step_convergence"]`).

        Returns
        -------
        dict
            The fields.
        """
        return {"step": self.step, "window": self.window, "names": list(self.names),
                "rms": [float(v) for v in self.rms], "rms_half": [float(v) for v in self.rms_half]}

    @classmethod
    def from_info(cls, info: dict) -> "StepConvergence":
        """The estimate from `as_info` values.

        Parameters
        ----------
        info : dict
            Values written by `as_info`.

        Returns
        -------
        StepConvergence
            The estimate.
        """
        return cls(float(info["step"]), float(info["window"]), tuple(info["names"]),
                   tuple(info["rms"]), tuple(info["rms_half"]))

    def to_arrays(self) -> Arrays:
        """RMS at the step and at half of it, their change and the error estimate.

        Returns
        -------
        Arrays
            ``rms``, ``rms_half`` (m/s^2), ``change`` and ``error`` (-) over
            ``signal``; scalars ``step`` and ``window`` (s).
        """
        data = {"rms": (("signal",), np.asarray(self.rms, dtype=float), "m/s^2"),
                "rms_half": (("signal",), np.asarray(self.rms_half, dtype=float), "m/s^2"),
                "change": (("signal",), self.change, "-"),
                "error": (("signal",), self.error, "-"),
                "step": ((), np.array(self.step), "s"), "window": ((), np.array(self.window), "s")}
        coords = {"signal": ("signal", np.array(self.names, dtype=str), "-")}
        return Arrays(data, coords, ("rms", "rms_half", "error"))

    def plot(self, ax: Axes | None = None) -> Figure:
        """RMS of every compared signal at the step and at half of it.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_step_convergence(self, ax)


def acceleration_signals(run: TimeResponse) -> list[str]:
    """Signals a step check compares: gear bending and housing-point normal accelerations.

    Parameters
    ----------
    run : TimeResponse
        A run.

    Returns
    -------
    list of str
        Signal names.
    """
    keep = set(of_kind(run.signals, "gear", "bending_acceleration")
               + of_kind(run.signals, "housing", "acceleration", None))
    return [n for n in run.signals if n in keep]


def compare_steps(run: TimeResponse, half: TimeResponse, window: float,
                  start: float = 0.0) -> StepConvergence:
    """Step convergence from a run and a rerun at half its step over ``[start, start + window]``.

    Parameters
    ----------
    run, half : TimeResponse
        The run (nothing discarded before ``start``) and its rerun at half the step.
    window : float
        Simulated time compared (s).
    start : float, optional
        Beginning of the compared time (s): 0 for runs from the static state, the
        discard of runs started in the steady state.

    Returns
    -------
    StepConvergence
        The estimate.
    """
    names = acceleration_signals(run)

    def rms(r, n):
        x = r.signals[n][r.time <= start + window * (1 + 1e-9)]
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    return StepConvergence(float(run.info["step"]), float(window), tuple(names),
                           tuple(rms(run, n) for n in names), tuple(rms(half, n) for n in names))


def describe_run(info: dict, convergence: StepConvergence | None = None) -> str:
    """How a run was computed, in words, from its `TimeResponse.info`.

    Parameters
    ----------
    info : dict
        The run's metadata.
    convergence : StepConvergence, optional
        Its step-convergence estimate.

    Returns
    -------
    str
        Plain text, one item per line.
    """
    lines = [f"model {info.get('model')}, housing {info.get('housing')}, "
             f"{info.get('duration', 0.0):g} s simulated, first {info.get('discarded', 0.0):g} s "
             "discarded"]
    if info.get("start") == "steady":
        lines[0] = (f"model {info.get('model')}, housing {info.get('housing')}, started in "
                    f"the linear steady state at {info.get('simulated_from', 0.0):g} s, "
                    f"simulated to {info.get('duration', 0.0):g} s, signals before "
                    f"{info.get('discarded', 0.0):g} s discarded")
    if "step_source" in info:
        resolving = info["step_resolving"]
        lines.append(StepChoice(info["step"], info["step_source"], info["step_frequency"],
                                info["step_content"], info["step_frequency_error"],
                                math.inf if resolving is None else resolving,
                                info.get("highest_housing_mode")).describe())
    else:
        lines.append(f"step {info.get('step', float('nan')):.3g} s")
    if convergence is not None:
        name, error = convergence.largest()
        lines.append(f"step convergence: largest estimated acceleration-RMS error "
                     f"{100 * abs(error):.2f} % ({name}; {convergence.step / 2:.3g} s rerun over "
                     f"{convergence.window:g} s)")
    else:
        lines.append("step convergence: not estimated (simulate(check_step=True))")
    lines.append(f"boundaries: input {info.get('input_boundary')}, output "
                 f"{info.get('output_boundary')}; mesh model {info.get('mesh_model')}")
    lines.append(_bearing_text(info))
    return "\n".join(lines)


def _bearing_text(info: dict) -> str:
    choice = info.get("bearing_law_choice") or {}
    head = f"bearing laws: {info.get('bearing_laws')}"
    if not choice:
        return head + " (every bearing law constant: native springs)"

    def error(v):
        return "fails" if v is None else f"{100 * v:.1f} %"

    parts = [f"{n} {c['law']} (compact {error(c.get('compact'))}, tangent "
             f"{error(c.get('tangent'))})" for n, c in choice.items()]
    return head + "; stiffness error near the static load: " + ", ".join(parts)
