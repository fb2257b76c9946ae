"""Time-domain runs: `dm.simulate` and `dm.compare`."""

from __future__ import annotations

import dataclasses
import math
import sys
import time as _time
import warnings
from typing import TYPE_CHECKING

from drivetrain_base.validation import check_choice, check_real
from ..choices import HousingCoupling, RunStart, values
from ..errors import ModelError, ResolutionWarning
from ..exudyn_model import BuildOptions, build
from . import argument_checks as checks
from .argument_checks import Stations, check_box, check_result
from .comparison import Comparison
from .run_signals import named_signals
from .signals import steady_state_time
from .time_response import TimeResponse
from .time_step import CHECK_WINDOW, choose_step, compare_steps

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    from ..components.excitation import OperatingPoint
    from ..gearbox import Gearbox
    from .damping_spec import DampingSpec


def simulate(box: Gearbox, operating: OperatingPoint | None = None, *, duration: float = 0.1,
             step: float | None = None, housing: HousingCoupling | None = None,
             stations: Stations = (), discard: float | str = 0.0, ramp_to: float | None = None,
             options: BuildOptions | None = None, progress: bool | None = None,
             spectral_radius: float = 0.9, damping: DampingSpec | str | None = None,
             band: float | None = None, check_step: bool | float = False,
             start: RunStart = "static") -> TimeResponse:
    """Time-domain run of the gearbox model from its static equilibrium or steady state.

    The nonlinear mesh laws (time-varying stiffness, transmission-error excitation,
    damping, backlash) act natively; an operating point's engine orders drive the
    input; a speed ramp (``ramp_to``) makes a run-up.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Speed, torque and engine orders; default the model's own.
    duration : float, optional
        Simulated time (s); keyword only, as every argument after ``operating``.
    step : float, optional
        Time step (s); default chosen from the content the run must resolve (the
        highest significant mesh harmonic, engine order at the highest speed, the
        ``band``; see `drivetrain_mbs.analyses.time_step`). A step that
        under-resolves that content warns (`ResolutionWarning`).
    housing : {"rigid", "series", "flexible"} or None, optional
        Housing coupling (see `BuildOptions.housing`); default the gearbox's. The
        flexible coupling adds the housing's measuring-point accelerations.
    stations : sequence of (str, float), optional
        (shaft, position) stations whose displacements are recorded (-, m); their
        signals are named ``probe:<shaft>@<mm>.u.x|y|z``.
    discard : float or "auto", optional
        Start-up time removed from the result (s); ``"auto"`` removes everything
        before the detected steady state.
    ramp_to : float, optional
        Input speed at the end of the run for a linear run-up (rad/s).
    options : BuildOptions, optional
        Model options; default the nonlinear mesh model, torque-driven input and
        speed-held output when the operating point has engine orders, else the
        reverse.
    progress : bool, optional
        Show a progress bar; default when the standard error is a terminal.
    spectral_radius : float, optional
        Generalized-alpha spectral radius at infinite frequency (-).
    damping : DampingSpec or {"default", "none"}, optional
        Shaft, mesh and bearing damping; default ``DampingSpec()``, the default of
        the frequency-domain forced response, so both domains describe one model.
        Its ``modal_ratio`` must be 0 (no time-domain equivalent).
    band : float, optional
        Highest frequency of the output the step must resolve (Hz), with the modes
        below it; default the excitation's content only.
    check_step : bool or float, optional
        Rerun the first ``CHECK_WINDOW`` (0.02 s; a float: this many seconds) at
        half the step and record the acceleration RMS at both steps
        (`TimeResponse.step_convergence`).
    start : {"static", "steady"}, optional
        ``"static"``: from the static equilibrium at rest at t = 0. ``"steady"``
        (constant speed only): from the linear steady state of the engine orders and
        mesh laws (`drivetrain_mbs.exudyn_model.steady_state`) at
        ``discard - STEADY_SETTLE`` (or 0), so the start-up is not simulated; the
        signals before ``discard`` are removed as with ``"static"``. Recorded in
        ``info["start"]`` and ``info["simulated_from"]``.

    Returns
    -------
    TimeResponse
        Gear, mesh and bearing signals.
    """
    check_box(box)
    op = checks.check_optional_operating(operating, "simulate") or box.operating
    if op is None:
        raise ModelError("no operating point given and the model has none", "operating")
    duration, stations, damping = _checked(box, op, duration, step, stations, discard, ramp_to,
                                           spectral_radius, progress, damping)
    if band is not None:
        band = check_real(band, "band", unit="Hz", minimum=0.0, strict_minimum=True)
    window = _check_window(check_step, duration)
    t0 = _start_time(start, discard, ramp_to)
    options = _options(op, options, housing)
    model = build(box, op, options)
    ramp = 0.0 if ramp_to is None else (check_real(ramp_to, "ramp_to", unit="rad/s")
                                        - op.input_speed) / duration
    choice = choose_step(model, step, speed_factor=_speed_factor(op, ramp, duration),
                         band=band, spectral_radius=spectral_radius, max_step=duration / 100)
    step = choice.step
    _check_step_count(box, duration, step, stations)
    bar = _Progress(duration) if (progress if progress is not None else sys.stderr.isatty()) else None
    raw = model.integrate(duration - (t0 or 0.0), step, stations=stations,
                          spectral_radius=spectral_radius, ramp=ramp, progress=bar,
                          damping=damping, steady_from=t0)
    if bar is not None:
        bar.close()
    run = _response(model, raw, op, ramp, choice, duration)
    run.info.update(start=start, simulated_from=float(t0 or 0.0))
    if window is None:
        return _discarded(run, discard)
    rerun = (box, op, window, step, options, spectral_radius, damping, ramp)
    return _step_checked(run, rerun, window, discard, steady=t0 is not None)


def _step_checked(run: TimeResponse, rerun: tuple, window: float, discard,
                  steady: bool) -> TimeResponse:
    """The run, discarded, with the step-convergence estimate of its half-step rerun
    (``rerun``: the arguments of `_half_step_run`) in ``info``: from rest over the
    first ``window`` seconds, started steady over the ``window`` after the discard."""
    if not steady:
        convergence = compare_steps(run, _half_step_run(*rerun), window)
        run = _discarded(run, discard)
    else:
        run = _discarded(run, discard)
        begin = float(run.info["discarded"])
        convergence = compare_steps(run, _half_step_run(*rerun, discard=begin), window,
                                    start=begin)
    return dataclasses.replace(run, info=dict(run.info, step_convergence=convergence.as_info()))


STEADY_SETTLE = 0.02
"""Time simulated before the end of the discarded start-up in a run started in the steady
state (s): the linearization's error (parametric mesh-stiffness terms, nonlinear
bearings) decays in it. vehicle_3axis: the statistics of the kept signals move by
< 0.1 % between 0 and 0.05 s of it (docs/housing_coupling.md)."""


def _start_time(start, discard, ramp_to) -> float | None:
    """Start time of a steady-state start (s), None for a start from the static state."""
    check_choice(start, "start", values(RunStart))
    if start == "static":
        return None
    if ramp_to is not None:
        raise ModelError("a run-up has no steady state: use start='static'", "start")
    return 0.0 if discard == "auto" else max(0.0, float(discard) - STEADY_SETTLE)


def _check_window(check_step, duration: float) -> float | None:
    """Simulated time of the half-step rerun, None without one (s)."""
    if check_step is False or check_step is None:
        return None
    if check_step is True:
        return min(CHECK_WINDOW, duration)
    return check_real(check_step, "check_step", unit="s", minimum=0.0, strict_minimum=True,
                      maximum=duration)


def _speed_factor(op, ramp: float, duration: float) -> float:
    """Highest input speed of the run over the operating point's (-)."""
    start = abs(op.input_speed)
    end = abs(op.input_speed + ramp * duration)
    return max(1.0, end / start) if start > 0.0 else 1.0


def _half_step_run(box, op, window: float, step: float, options, spectral_radius: float,
                   damping, ramp: float, discard: float | None = None) -> TimeResponse:
    """The run's first ``window`` seconds again at half its step (same model, same ramp);
    with ``discard``: started steady, the ``window`` seconds after that discard."""
    steady = {} if discard is None else {"start": "steady", "discard": discard}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ResolutionWarning)
        return simulate(box, op, duration=(discard or 0.0) + window, step=step / 2,
                        options=options, progress=False, spectral_radius=spectral_radius,
                        damping=damping,
                        ramp_to=None if ramp == 0.0 else op.input_speed + ramp * window,
                        **steady)


def _checked(box, op, duration, step, stations, discard, ramp_to, spectral_radius, progress,
             damping):
    """The arguments of `simulate`, checked before any work (see `arguments`); a given step
    also against the memory its step count needs."""
    checks.check_operating(op)
    duration, stations = checks.check_run(box, duration, stations, discard, ramp_to,
                                          spectral_radius, progress)
    checks.check_engine_orders(op)
    if step is not None:
        _check_step_count(box, duration, checks.check_step(step, duration), stations)
    return duration, stations, checks.check_damping(damping)


def _check_step_count(box, duration: float, step: float, stations) -> None:
    """Refuse a run whose stored signals would not fit in memory (given or chosen step)."""
    checks.check_step_count(duration, step, checks.stored_values(box, stations))


def default_options(operating: OperatingPoint) -> BuildOptions:
    """Build options of a time-domain run at an operating point.

    The nonlinear mesh model; with engine orders a torque-driven input and a
    speed-held output (the engine drives, the vehicle inertia holds the speed),
    else the reverse (a speed-held motor against a torque load).

    Parameters
    ----------
    operating : OperatingPoint
        The operating point.

    Returns
    -------
    BuildOptions
        The options.
    """
    engine = operating.excitation is not None
    return BuildOptions(mesh_model="nonlinear", input_boundary="torque" if engine else "speed",
                        output_boundary="speed" if engine else "torque")


def _options(op, options, housing):
    if options is None:
        options = default_options(op)
    if not hasattr(options, "mesh_model"):
        raise ModelError("must be a BuildOptions", "options")
    if housing is not None:
        options = dataclasses.replace(options, housing=housing)
    if op.excitation is not None and options.input_boundary != "torque":
        raise ModelError("engine orders act on a torque-driven input: use "
                         "BuildOptions(input_boundary='torque')", "options.input_boundary")
    return options


class _Progress:
    """Progress on standard error: a bar on a terminal, a line per 10 % otherwise."""

    def __init__(self, duration: float) -> None:
        self.duration, self.start = duration, _time.perf_counter()
        self.tty = sys.stderr.isatty()
        self.next_line = 0.1

    def __call__(self, t: float) -> None:
        done = min(t / self.duration, 1.0)
        elapsed = _time.perf_counter() - self.start
        eta = f"ETA {elapsed / done * (1 - done):5.1f} s" if done >= 0.01 else "ETA   ..."
        if self.tty:
            bar = "#" * int(30 * done)
            sys.stderr.write(f"\r[{bar:<30s}] {100 * done:5.1f} %  t = {t:.4f} s  {eta}")
        elif done >= self.next_line - 1e-9:
            sys.stderr.write(f"  {100 * done:5.1f} %  t = {t:.4f} s  {eta}\n")
            self.next_line += 0.1
        sys.stderr.flush()

    def close(self) -> None:
        self(self.duration)
        if self.tty:
            sys.stderr.write("\n")


def _response(model, raw, op, ramp: float, choice, duration: float) -> TimeResponse:
    """Named housing-frame signals from the raw model-frame histories."""
    box, t = model.box, raw.time
    signals, units = named_signals(model, raw)
    speed = op.input_speed + ramp * t
    angle = op.input_speed * t + 0.5 * ramp * t * t
    info = {"model": box.name, "housing": model.options.housing or box.housing,
            "housing_model": box.housing_model, **choice.as_info(),
            "input_boundary": model.options.input_boundary,
            "output_boundary": model.options.output_boundary,
            "mesh_model": model.options.mesh_model, "bearing_laws": model.options.bearing_laws,
            "bearing_law_choice": _bearing_choice(model),
            "housing_mounts": bool(raw.mount_loads),
            "duration": duration, "input_torque": op.input_torque,
            "input_speed_start": op.input_speed, "ramp": ramp,
            "seconds_per_step": raw.seconds_per_step,
            "mesh_frequencies": {m: s.mesh_frequency for m, s in model.state.meshes.items()},
            "engine_orders": list(op.excitation.orders) if op.excitation else [],
            "discarded": 0.0}
    if raw.housing_velocity is not None:
        used = model.registry.housing.housing   # on mounts: the free housing (6 frame coordinates)
        info["housing_modes"] = int(used.n_modes)
    first_mesh = next(iter(raw.mesh_forces), None)
    if first_mesh is not None and ramp == 0.0:
        info["steady_from"] = steady_state_time(t, raw.mesh_forces[first_mesh])
    return TimeResponse(t, signals, units, speed, angle, info, raw.housing_velocity)


def _bearing_choice(model) -> dict:
    """Per bearing the native form chosen (``"auto"``) and both forms' stiffness errors;
    a form that could not carry the loads has error None (JSON-able)."""
    return {name: {k: (v if isinstance(v, str) or math.isfinite(v) else None)
                   for k, v in choice.items()}
            for name, choice in model.bearing_law_choice.items()}


def _discarded(run: TimeResponse, discard) -> TimeResponse:
    if discard == "auto":
        start = run.info.get("steady_from")
        if start is None:
            raise ModelError("no steady state detected: simulate longer or give discard in s",
                             "discard")
    else:
        start = check_real(discard, "discard", unit="s", minimum=0.0,
                           maximum=float(run.time[-1]), strict_maximum=True)
    if start == 0.0:
        return run
    keep = run.time >= start
    info = dict(run.info, discarded=float(start))
    signals = {n: x[keep] - (x[keep].mean() if n.endswith(".speed_fluctuation") else 0.0)
               for n, x in run.signals.items()}
    velocity = None if run.housing_velocity is None else run.housing_velocity[keep]
    return TimeResponse(run.time[keep], signals, run.units,
                        run.input_speed[keep], run.input_angle[keep], info, velocity)


def compare(run_a: TimeResponse, run_b: TimeResponse, labels: tuple[str, str] = ("a", "b"),
            signals: Sequence[str] | None = None) -> Comparison:
    """Maximum and RMS of each signal in two runs and their percent change.

    Parameters
    ----------
    run_a, run_b : TimeResponse
        The runs (the change is from a to b).
    labels : (str, str), optional
        Names of the runs.
    signals : sequence of str, optional
        Signals compared; default those of both runs.

    Returns
    -------
    Comparison
        The table (the housing-coupling paper's Tables 5-7 style), with spectra.
    """
    for key, run in (("run_a", run_a), ("run_b", run_b)):
        check_result(run, key, ("signals", "units", "max", "rms"), "a TimeResponse",
                     "dm.simulate")
    names = list(signals) if signals is not None else [n for n in run_a.signals
                                                       if n in run_b.signals]
    rows = []
    for n in names:
        ma, mb, ra, rb = run_a.max(n), run_b.max(n), run_a.rms(n), run_b.rms(n)
        rows.append((n, run_a.units.get(n, ""), ma, mb, _change(ma, mb), ra, rb, _change(ra, rb)))
    return Comparison(tuple(labels), rows, run_a, run_b)


def _change(a: float, b: float) -> float:
    return 100.0 * (b - a) / a if a else math.nan
