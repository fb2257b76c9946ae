"""Checks of analysis arguments, called at the top of each analysis before any work.

Each check takes the argument and its name (the key path of the error) and
returns it normalised, or raises `~drivetrain_mbs.errors.ModelError` naming the
argument and the reason: no KeyError, IndexError or NaN result comes out of an
analysis for bad arguments. The study-file words for damping (``"default"``,
``"none"``) and damping-study cases (``"article"``) are accepted here too, so a
call reads like its study file.
"""

from __future__ import annotations

import difflib
import math
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_choice, check_int, check_real, check_sequence
from ..choices import ResponseMethod, values
from ..components.excitation import OperatingPoint
from ..errors import ModelError
from ..gearbox import Gearbox
from .damping_spec import DampingSpec, article_cases
from housing_models import ReducedHousing

if TYPE_CHECKING:
    from collections.abc import Iterable
    from typing import Any
    from numpy.typing import ArrayLike

Stations = Sequence[tuple[str, float]]
"""Recorded stations of an analysis: (shaft name, axial position in m) pairs."""

MAX_SPEED = 1e5
"""Largest input speed magnitude (rad/s), as `OperatingPoint` (about 955,000 rpm)."""

MAX_TORQUE = 1e8
"""Largest input torque magnitude (N m), as `OperatingPoint`."""

ORDER_TO_MEAN = 10.0
"""Largest engine-order amplitude per mean input torque (-)."""

ORDER_FLOOR = 1e4
"""Engine-order amplitude accepted at any mean torque (N m): idling or lightly loaded
(rattle) cases have ripples many times their small mean torque, and no road or rail engine's
firing order comes near 10 kN m."""

BYTES_PER_VALUE = 64
"""Memory per stored sensor value and step (B): the sensor's own double, the arrays
it is collected into and the named, housing-frame signals derived from them. Measured
23 B (peak resident memory of EV runs of 8,001 and 30,001 steps, 85 values per step);
the bound keeps a margin of about 3."""


def check_box(box: Gearbox, path: str = "box") -> Gearbox:
    """The gearbox of an analysis.

    Parameters
    ----------
    box : Gearbox
        Candidate gearbox.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    Gearbox
        ``box``.
    """
    if not isinstance(box, Gearbox):
        raise ModelError(f"must be a Gearbox (dm.Gearbox.load(file) or dm.examples), got "
                         f"{type(box).__name__}", path)
    return box


def check_operating(operating: OperatingPoint, path: str = "operating") -> OperatingPoint:
    """An `OperatingPoint`.

    Parameters
    ----------
    operating : OperatingPoint
        Candidate operating point.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    OperatingPoint
        ``operating``.
    """
    if not isinstance(operating, OperatingPoint):
        raise ModelError(f"must be an OperatingPoint, got {type(operating).__name__}", path)
    return operating


def check_optional_operating(operating: object, function: str,
                             path: str = "operating") -> OperatingPoint | None:
    """The second argument of an analysis: an `OperatingPoint` or None.

    Every analysis takes ``(box, operating)`` positionally and the rest by keyword; a
    number or a sequence here is a call in an older argument order, refused with the
    keywords to use instead.

    Parameters
    ----------
    operating : OperatingPoint or None
        Candidate operating point.
    function : str
        The analysis, for the message.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    OperatingPoint or None
        ``operating``.
    """
    if operating is None:
        return None
    if not isinstance(operating, OperatingPoint):
        raise ModelError(f"must be an OperatingPoint or None, got {type(operating).__name__}: "
                         f"{function}(box, operating, *, ...) takes speeds, torques and "
                         "options by keyword only", path)
    return operating


def check_speeds(speeds: Sequence[float], path: str = "speeds", *, at_least: int = 1,
                 ascending: bool = False) -> np.ndarray:
    """Input speeds of a sweep: finite, 0 to `MAX_SPEED` rad/s.

    A sweep is linearized at one static state and takes the speed's magnitude
    for the excitation frequencies; negative speeds (reverse rotation) are
    refused rather than silently mirrored. Single operating points
    (`OperatingPoint`) may have a negative speed.

    Parameters
    ----------
    speeds : sequence of float
        Candidate speeds (rad/s).
    path : str, optional
        Argument name for errors.
    at_least : int, optional
        Smallest number of speeds (-).
    ascending : bool, optional
        Require strictly ascending speeds.

    Returns
    -------
    numpy.ndarray
        The speeds (rad/s).
    """
    if speeds is None:
        raise ModelError("give the input speeds (rad/s)", path)
    values = np.array([check_real(s, f"{path}[{i}]", unit="rad/s", minimum=-MAX_SPEED,
                                  maximum=MAX_SPEED)
                       for i, s in enumerate(check_sequence(speeds, path))], dtype=float)
    if np.any(values < 0.0):
        i = int(np.flatnonzero(values < 0.0)[0])
        raise ModelError(f"must be >= 0 rad/s, got {values[i]:g}: a speed sweep runs forward "
                         "(reverse rotation: an OperatingPoint with a negative speed in static, "
                         "modal or simulate)", f"{path}[{i}]")
    if len(values) < at_least:
        raise ModelError(f"needs at least {at_least} input speed{'s' * (at_least > 1)} (rad/s), "
                         f"got {len(values)}", path)
    if ascending and np.any(np.diff(values) <= 0.0):
        raise ModelError("must be strictly ascending", path)
    return values


def check_torque(torque: float | None, path: str = "torque") -> float | None:
    """An input torque (N m), or None for the model's operating one.

    Parameters
    ----------
    torque : float or None
        Candidate torque (N m).
    path : str, optional
        Argument name for errors.

    Returns
    -------
    float or None
        The torque.
    """
    if torque is None:
        return None
    return check_real(torque, path, unit="N m", minimum=-MAX_TORQUE, maximum=MAX_TORQUE)


def check_torques(torques: Sequence[float], path: str = "torques", *,
                  loaded: bool = False) -> np.ndarray:
    """Input torques of a study: at least one, each as `check_torque`.

    Parameters
    ----------
    torques : sequence of float
        Candidate torques (N m).
    path : str, optional
        Argument name for errors.
    loaded : bool, optional
        Refuse a zero torque (it loads no mesh, so no mesh excitation exists).

    Returns
    -------
    numpy.ndarray
        The torques (N m).
    """
    values = [check_torque(t, f"{path}[{i}]") for i, t in enumerate(check_sequence(torques, path))]
    if not values:
        raise ModelError("needs at least one input torque (N m)", path)
    if loaded and 0.0 in values:
        raise ModelError("a zero torque loads no mesh: there is no mesh excitation to damp",
                         f"{path}[{values.index(0.0)}]")
    return np.array(values, dtype=float)


def check_modes(n_modes: int | None, path: str = "n_modes") -> int | None:
    """A number of modes: None (automatic) or at least 1.

    Parameters
    ----------
    n_modes : int or None
        Candidate number (-).
    path : str, optional
        Argument name for errors.

    Returns
    -------
    int or None
        The number.
    """
    return None if n_modes is None else check_int(n_modes, path, minimum=1)


def check_damping(damping: DampingSpec | str | None, path: str = "damping") -> DampingSpec:
    """A `DampingSpec`, or a study-file word: ``"default"`` (or None) or ``"none"``.

    Parameters
    ----------
    damping : DampingSpec or str or None
        Candidate damping.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    DampingSpec
        The damping.
    """
    word = damping if isinstance(damping, str) else None
    if damping is None or word == "default":
        return DampingSpec()
    if word == "none":
        return DampingSpec.none()
    if not isinstance(damping, DampingSpec):
        raise ModelError(f"must be a DampingSpec, 'default' or 'none', got {damping!r}", path)
    return damping


def check_cases(cases: Mapping[str, Any] | str | None, path: str = "cases") -> dict:
    """Damping-study cases: None or ``"article"`` (`article_cases`), or a table
    case name -> damping (as `check_damping`), the undamped reference first.

    Parameters
    ----------
    cases : mapping or str or None
        Candidate cases.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    dict
        Case name -> DampingSpec.
    """
    if cases is None or (isinstance(cases, str) and cases == "article"):
        return article_cases()
    if not isinstance(cases, Mapping):
        raise ModelError(f"must be 'article' or a table case name -> DampingSpec, got {cases!r}",
                         path)
    if not cases:
        raise ModelError("give at least the undamped case", path)
    out = {}
    for name, spec in cases.items():
        if not isinstance(name, str) or not name:
            raise ModelError(f"case names must be text, got {name!r}", path)
        out[name] = check_damping(spec, f"{path}.{name}")
    return out


def check_method(method: object, path: str = "method") -> ResponseMethod:
    """Solution method of a forced response: ``"modal"`` or ``"direct"``.

    Parameters
    ----------
    method : str
        Candidate method.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    str
        The method.
    """
    return check_choice(method, path, values(ResponseMethod))


def check_stations(box: Gearbox, stations: object, path: str = "stations") -> tuple:
    """(shaft, position) stations: a known shaft and a position on it (m).

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    stations : sequence of (str, float)
        Candidate stations.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    tuple of (str, float)
        The stations.
    """
    out = []
    for i, item in enumerate(check_sequence(stations, path)):
        where = f"{path}[{i}]"
        if isinstance(item, (str, bytes)) or len(check_sequence(item, where)) != 2:
            raise ModelError(f"must be a (shaft, position (m)) pair, got {item!r}", where)
        shaft, position = item
        known_name(shaft, box.shafts, f"{where}[0]", "shaft")
        length = box.shafts[shaft].length
        out.append((shaft, check_real(position, f"{where}[1]", unit="m", minimum=0.0,
                                      maximum=length)))
    return tuple(out)


def check_unbalance(box: Gearbox, unbalance: Mapping[str, float] | None,
                    path: str = "unbalance") -> dict:
    """Unbalances U = m e (kg m) of named gears or disks: finite, >= 0.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    unbalance : mapping of str to float or None
        Candidate unbalances.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    dict
        Name -> unbalance (kg m).
    """
    if unbalance is None:
        return {}
    if not isinstance(unbalance, Mapping):
        raise ModelError(f"must be a table gear or disk name -> unbalance (kg m), got "
                         f"{unbalance!r}", path)
    bodies = list(box.gears) + list(getattr(box, "disks", {}))
    return {known_name(name, bodies, f"{path}.{name}", "gear or disk"):
            check_real(u, f"{path}.{name}", unit="kg m", minimum=0.0, maximum=1e3)
            for name, u in unbalance.items()}


def known_name(name: Any, names: Iterable[str], path: str, what: str) -> str:
    """A name among ``names``, with the closest ones suggested otherwise.

    Parameters
    ----------
    name : Any
        Candidate name.
    names : iterable of str
        Known names.
    path : str
        Key path for errors.
    what : str
        Kind of the named thing, e.g. ``"shaft"``.

    Returns
    -------
    str
        The name.
    """
    known = list(names)
    if isinstance(name, str) and name in known:
        return name
    folded = {k.casefold(): k for k in known}
    close = ([folded[str(name).casefold()]] if str(name).casefold() in folded
             else difflib.get_close_matches(str(name), known, n=1))
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ModelError(f"unknown {what} {name!r} (known: {', '.join(known)}){hint}", path)


def check_engine_orders(operating: OperatingPoint | None, mean_torque: float | None = None,
                        path: str = "operating.excitation") -> None:
    """Engine-order amplitudes plausible against the mean input torque.

    An order above both `ORDER_TO_MEAN` times the mean torque and `ORDER_FLOOR`
    is refused (a typing slip such as 1e12 N m otherwise runs for minutes); the
    floor keeps idling and rattle cases (small or zero mean torque, large ripple)
    valid.

    Parameters
    ----------
    operating : OperatingPoint or None
        The operating point (nothing to check without engine orders).
    mean_torque : float, optional
        Mean input torque of the analysis (N m); default the operating point's.
    path : str, optional
        Key path for errors.
    """
    excitation = getattr(operating, "excitation", None)
    if excitation is None:
        return
    mean = abs(operating.input_torque if mean_torque is None else mean_torque)
    limit = max(ORDER_TO_MEAN * mean, ORDER_FLOOR)
    for i, a in enumerate(excitation.amplitudes):
        if a > limit:
            raise ModelError(f"engine order amplitude {a:g} N m exceeds {limit:g} N m, the larger "
                             f"of {ORDER_TO_MEAN:g} times the mean input torque ({mean:g} N m) "
                             f"and {ORDER_FLOOR:g} N m; amplitudes are N m",
                             f"{path}.amplitudes[{i}]")


def check_array(value: ArrayLike, path: str, *, complex_values: bool = False) -> np.ndarray:
    """A numeric array of finite values (real, or complex when allowed).

    Parameters
    ----------
    value : array_like
        Candidate values (any unit).
    path : str
        Argument name for errors.
    complex_values : bool, optional
        Accept complex values.

    Returns
    -------
    numpy.ndarray
        The values (float, or complex).
    """
    if isinstance(value, (str, bytes, Mapping)):
        raise ModelError(f"must be numbers, got {value!r}", path)
    try:
        out = np.asarray(value, dtype=complex if complex_values else float)
    except (TypeError, ValueError) as exc:
        raise ModelError(f"must be {'numbers' if complex_values else 'real numbers'} ({exc})",
                         path) from None
    if not np.all(np.isfinite(out)):
        raise ModelError("must be finite numbers (no NaN or infinity)", path)
    return out


def check_result(value: Any, path: str, needs: tuple[str, ...], what: str, make: str) -> Any:
    """An analysis result passed on to another analysis (e.g. a `ForcedResponse`).

    Duck-typed: any object with the attributes the analysis reads will do.

    Parameters
    ----------
    value : Any
        Candidate result.
    path : str
        Argument name for errors.
    needs : tuple of str
        Attributes the analysis reads.
    what : str
        Its name, e.g. ``"a ForcedResponse"``.
    make : str
        The analysis that makes it, e.g. ``"dm.forced_response"``.

    Returns
    -------
    Any
        ``value``.
    """
    missing = [name for name in needs if not hasattr(value, name)]
    if missing:
        raise ModelError(f"must be {what} (from {make}), got {type(value).__name__} without "
                         f"{', '.join(missing)}", path)
    return value


def check_housing(housing: ReducedHousing | None, path: str = "housing") -> ReducedHousing | None:
    """A `ReducedHousing`, or None for the model's own.

    Parameters
    ----------
    housing : ReducedHousing or None
        Candidate housing.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    ReducedHousing or None
        The housing.
    """
    if housing is not None and not isinstance(housing, ReducedHousing):
        raise ModelError(f"must be a ReducedHousing (housing_models.ReducedHousing.load), got "
                         f"{type(housing).__name__}", path)
    return housing


def check_flag(value: Any, path: str) -> bool:
    """A true/false switch (numbers and text are refused).

    Parameters
    ----------
    value : Any
        Candidate value.
    path : str
        Argument name for errors.

    Returns
    -------
    bool
        The value.
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ModelError(f"must be True or False, got {value!r}", path)
    return bool(value)


def check_run(box: Gearbox, duration: object, stations: object = (), discard: object = 0.0,
              ramp_to: object = None, spectral_radius: object = 0.9,
              progress: object = None) -> tuple[float, tuple]:
    """Arguments of a time-domain run other than the step (`check_step`, `check_step_count`).

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    duration : float
        Simulated time (s), 1e-4 to 1e3 s plausible.
    stations : sequence of (str, float), optional
        Stations to record (`check_stations`).
    discard : float or "auto", optional
        Start-up time removed, less than the duration (s).
    ramp_to : float, optional
        Final input speed of a run-up (rad/s).
    spectral_radius : float, optional
        Generalized-alpha spectral radius, 0 to 1 (-).
    progress : bool or None, optional
        Progress bar switch.

    Returns
    -------
    tuple
        The duration (s) and the stations.
    """
    duration = check_real(duration, "duration", unit="s", minimum=0.0, strict_minimum=True,
                          plausible=(1e-4, 1e3))
    if discard != "auto":
        check_real(discard, "discard", unit="s", minimum=0.0, maximum=duration,
                   strict_maximum=True)
    if ramp_to is not None:
        check_real(ramp_to, "ramp_to", unit="rad/s", minimum=-MAX_SPEED, maximum=MAX_SPEED)
    check_real(spectral_radius, "spectral_radius", unit="-", minimum=0.0, maximum=1.0)
    if progress is not None:
        check_flag(progress, "progress")
    return duration, check_stations(box, stations)


def check_step(step: float, duration: float, path: str = "step") -> float:
    """A time step: > 0 and at most the duration (s).

    Parameters
    ----------
    step : float
        Candidate step (s).
    duration : float
        Simulated time (s).
    path : str, optional
        Argument name for errors.

    Returns
    -------
    float
        The step (s).
    """
    return check_real(step, path, unit="s", minimum=0.0, strict_minimum=True, maximum=duration)


def check_step_count(duration: float, step: float, values_per_step: int = 200,
                     path: str = "step") -> int:
    """Number of time steps of a run, refused when its stored signals cannot fit in memory.

    Every step stores the sensors' values (bearing loads, mesh forces, gear
    motions, probes, housing coordinates); at `BYTES_PER_VALUE` each they must
    fit in half of the machine's physical memory.

    Parameters
    ----------
    duration : float
        Simulated time (s).
    step : float
        Time step (s), given or chosen automatically.
    values_per_step : int, optional
        Stored values per step (-), see `stored_values`.
    path : str, optional
        Argument name for errors.

    Returns
    -------
    int
        The number of steps (-).
    """
    steps = int(math.ceil(duration / step - 1e-9))
    need = float(steps + 1) * values_per_step * BYTES_PER_VALUE
    have = 0.5 * _physical_memory()
    if need > have:
        raise ModelError(
            f"{steps:.3g} steps of {values_per_step} stored values need about {need / 1e9:.3g} GB, "
            f"more than half the machine's memory ({have / 1e9:.3g} GB): use a larger step or a "
            "shorter duration", path)
    return steps


def stored_values(box: Gearbox, stations: Stations = (), housing_coordinates: int = 0) -> int:
    """Values a time-domain run stores per step (estimate for `check_step_count`).

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    stations : sequence, optional
        Recorded stations.
    housing_coordinates : int, optional
        Coordinates of a flexible housing (its velocities are stored) (-).

    Returns
    -------
    int
        Time plus 21 per bearing (loads and the connector's motion,
        `TransientSolution.bearing_motion`), 6 per gear, 6 per mesh, 6 per station and
        the housing coordinates (-).
    """
    return 1 + 21 * len(box.bearings) + 6 * (len(box.gears) + len(box.meshes) + len(stations)) + (
        housing_coordinates)


def _physical_memory() -> float:
    """Physical memory of the machine (B); 16 GB when the system does not tell."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover (not POSIX)
        return 16e9
