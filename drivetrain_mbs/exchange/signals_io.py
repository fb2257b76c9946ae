"""Time signals in and out: `TimeResponse` <-> UFF 58 and CSV with a unit header, and a
channel map from measured channels to model signal names."""

from __future__ import annotations

import io
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Literal, get_args

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.validation import check_choice, check_real

from ..analyses.time_response import TimeResponse
from ..errors import ModelError
from .uff_files import abscissa_of, function_set, is_uniform, read_sets, write_sets

SCHEMA_VERSION = 1
"""Version of the library's CSV signal layout (comment line 1)."""

SPEED = "input.speed"
"""Channel name of the input speed (rad/s): written from, and read into, `input_speed`."""

ANGLE = "input.angle"
"""Channel name of the input shaft angle (rad): written from, and read into, `input_angle`."""

DIRECTIONS = {"x": 1, "y": 2, "z": 3}
"""UFF response direction of a signal name's last part (others are scalar, 0)."""

TIME_UNITS = {"s": 1.0, "ms": 1e-3}
"""Accepted units of a CSV file's time column and their factor to seconds."""

TO_SI = {"g": ("m/s^2", 9.80665), "mm/s^2": ("m/s^2", 1e-3), "mm/s": ("m/s", 1e-3),
         "mm": ("m", 1e-3), "um": ("m", 1e-6), "kN": ("N", 1e3), "rpm": ("rad/s", math.pi / 30)}
"""Measurement units the readers convert to the model's SI units: unit -> (SI unit,
factor); g is standard gravity, 9.80665 m/s^2 (ISO 80000-3). Other units are kept."""

Delimiter = Literal[",", ";", "\t"]
"""Column separators a CSV file may use."""


def write_signals_uff(path: str | Path, run: TimeResponse) -> None:
    """Write every signal of a run, and its input speed and angle, as UFF 58 time responses.

    Each signal is one dataset: ID line 1 the signal name, ID line 4 and the ordinate
    label its unit, the response node the index of its component (gear, mesh, bearing,
    point; numbered in order of appearance, from 1), the direction from its ``.x|y|z``
    suffix (else 0), the exact start and step of time on ID line 5.

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    run : TimeResponse
        The run.
    """
    channels = {**run.signals, SPEED: run.input_speed, ANGLE: run.input_angle}
    units = {**run.units, SPEED: "rad/s", ANGLE: "rad"}
    nodes: dict[str, int] = {}
    sets = []
    for name, values in channels.items():
        entity, direction = _entity(name)
        node = nodes.setdefault(entity, len(nodes) + 1)
        sets.append(function_set(name, units.get(name, ""), np.asarray(values, dtype=float),
                                 run.time, func_type=1, node=node, direction=direction,
                                 entity=entity, abscissa_label="time", abscissa_unit="s"))
    write_sets(path, sets, description="time signals")


def read_signals_uff(path: str | Path, *, channel_map: Mapping[str, str] | None = None,
                     input_speed: float | None = None) -> TimeResponse:
    """Read the time responses (function type 1) of a UFF 58 file as a `TimeResponse`;
    units of `TO_SI` are converted to SI.

    Parameters
    ----------
    path : str or Path
        The file.
    channel_map : mapping of str to str, optional
        Measured channel -> model signal name (e.g. ``{"acc 12": "housing:P1.acceleration"}``).
        A channel is named by its ID line 1, or by ``"<node>:<direction>"`` (e.g.
        ``"12:3"``); mapped channels keep only the mapped ones, unmapped files keep every
        channel under its ID line 1.
    input_speed : float, optional
        Constant input speed of the measurement (rad/s) when no channel is mapped to
        ``"input.speed"``.

    Returns
    -------
    TimeResponse
        Signals with their units; ``info`` names the file and how input speed was known.
    """
    sets = [s for s in read_sets(path) if s.get("type") == 58 and s.get("func_type") == 1]
    if not sets:
        raise ModelError("no time-response dataset (58, function type 1)", f"{path}:func_type")
    time = abscissa_of(sets[0])
    if not is_uniform(time):
        raise ModelError("time signals must be evenly sampled",
                         f"{path}:datasets[{sets[0]['index']}].x")
    signals, units = {}, {}
    for s in sets:
        name = _mapped(s, channel_map)
        if name is not None:
            signals[name] = _samples(s, time, path)
            units[name] = str(s.get("ordinate_axis_units_lab", "")).strip()
    return _response(time, signals, units, str(path), input_speed, channel_map)


def _samples(dataset: dict, time: np.ndarray, path) -> np.ndarray:
    """Real samples of a time-response dataset on the shared time grid."""
    where = f"{path}:datasets[{dataset['index']}]"
    if len(dataset["data"]) != len(time) or not np.allclose(abscissa_of(dataset), time,
                                                             rtol=1e-9):
        raise ModelError("channel sampled differently from the first", f"{where}.x")
    data = np.asarray(dataset["data"])
    if np.iscomplexobj(data) and np.any(data.imag != 0):
        raise ModelError("a time response with complex samples", f"{where}.data")
    return data.real.astype(float)


def write_signals_csv(path: str | Path, run: TimeResponse) -> None:
    """Write a run as CSV: a schema comment, a name row, a unit row, one row per sample.

    Columns: ``time`` (s), every signal, ``input.speed`` (rad/s), ``input.angle`` (rad);
    values with 17 significant digits (exact round trip).

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    run : TimeResponse
        The run.
    """
    names = ["time", *run.signals, SPEED, ANGLE]
    units = ["s", *(run.units.get(n, "") for n in run.signals), "rad/s", "rad"]
    data = np.column_stack([run.time, *run.signals.values(), run.input_speed, run.input_angle])
    atomic_write(path, csv_text(names, units, data).encode("utf-8"))


def csv_text(names: list[str], units: list[str], data: np.ndarray) -> str:
    """CSV text with the library's header: schema comment, names row, units row.

    Parameters
    ----------
    names, units : list of str
        Column names and units (no commas).
    data : numpy.ndarray, shape (n_rows, n_columns)
        Values.

    Returns
    -------
    str
        The text.
    """
    for text in (*names, *units):
        if "," in text:
            raise ModelError(f"a CSV column name or unit contains a comma: {text!r}", "names")
    out = io.StringIO()
    out.write(f"# drivetrain_mbs csv schema {SCHEMA_VERSION}\n")
    out.write(",".join(names) + "\n" + ",".join(units) + "\n")
    np.savetxt(out, data, delimiter=",", fmt="%.17g")
    return out.getvalue()


def read_csv_table(path: str | Path, *,
                   delimiter: Delimiter = ",") -> tuple[list[str], list[str], np.ndarray]:
    """Names, units and values of a CSV file with a unit header.

    Lines starting with ``#`` are comments; the first other line holds the column
    names, the second their units, the rest numbers.

    Parameters
    ----------
    path : str or Path
        The file.
    delimiter : {",", ";", "\\t"}, optional
        Column separator.

    Returns
    -------
    tuple
        (names, units, values (n_rows, n_columns)).
    """
    try:
        lines = [ln for ln in Path(path).read_text(encoding="utf-8").splitlines()
                 if ln.strip() and not ln.startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelError(f"cannot read the CSV file ({exc})", str(path)) from None
    if len(lines) < 3:
        raise ModelError("needs a name row, a unit row and data", f"{path}:header")
    check_choice(delimiter, "delimiter", get_args(Delimiter))
    names, units = ([c.strip() for c in line.split(delimiter)] for line in lines[:2])
    if len(units) != len(names):
        raise ModelError(f"{len(units)} units for {len(names)} columns", f"{path}:units")
    try:
        data = np.loadtxt(io.StringIO("\n".join(lines[2:])), delimiter=delimiter, ndmin=2)
    except ValueError as exc:
        raise ModelError(f"non-numeric data ({exc})", f"{path}:data") from None
    if data.shape[1] != len(names):
        raise ModelError(f"{data.shape[1]} values per row for {len(names)} columns", f"{path}:data")
    return names, units, data


def read_signals_csv(path: str | Path, *, channel_map: Mapping[str, str] | None = None,
                     input_speed: float | None = None,
                     delimiter: Delimiter = ",") -> TimeResponse:
    """Read time signals from CSV with a unit header (first column time, ``s`` or ``ms``);
    units of `TO_SI` are converted to SI.

    Parameters
    ----------
    path : str or Path
        The file (as written by `write_signals_csv`, or a measurement's export).
    channel_map : mapping of str to str, optional
        Column name -> model signal name; when given only mapped columns are kept.
    input_speed : float, optional
        Constant input speed (rad/s) when no column maps to ``"input.speed"``.
    delimiter : {",", ";", "\\t"}, optional
        Column separator.

    Returns
    -------
    TimeResponse
        Signals with their units.
    """
    names, units, data = read_csv_table(path, delimiter=delimiter)
    if units[0] not in TIME_UNITS:
        raise ModelError(f"the first column must be time in s or ms, not {units[0]!r}",
                         f"{path}:units[0]")
    signals, out_units = {}, {}
    for k in range(1, len(names)):
        name = names[k] if channel_map is None else channel_map.get(names[k])
        if name is not None:
            signals[name], out_units[name] = data[:, k], units[k]
    return _response(data[:, 0] * TIME_UNITS[units[0]], signals, out_units, str(path),
                     input_speed, channel_map)


def _response(time, signals, units, source, input_speed, channel_map) -> TimeResponse:
    """A `TimeResponse` of read channels in SI; the speed and angle channels become its
    inputs."""
    if channel_map is not None and not signals:
        raise ModelError("no channel of the file is in the channel map", f"{source}:channel_map")
    if input_speed is not None:
        check_real(input_speed, "input_speed", unit="rad/s")
    for name in signals:
        units[name], factor = TO_SI.get(units[name], (units[name], 1.0))
        signals[name] = signals[name] * factor
    for name, unit in ((SPEED, "rad/s"), (ANGLE, "rad")):
        if name in signals and units[name] != unit:
            raise ModelError(f"{name} must be in {unit} (or rpm), not {units[name]!r}",
                             f"{source}:units.{name}")
    speed, angle = signals.pop(SPEED, None), signals.pop(ANGLE, None)
    units.pop(SPEED, None), units.pop(ANGLE, None)
    how = "channel"
    if speed is None:
        how = "not measured" if input_speed is None else "given"
        speed = np.full(len(time), 0.0 if input_speed is None else float(input_speed))
    if angle is None:
        angle = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(time))])
    info = {"model": "measurement", "source": source, "input_speed": how}
    return TimeResponse(time, signals, units, speed, angle, info)


def _mapped(dataset: dict, channel_map: Mapping[str, str] | None) -> str | None:
    """Model name of a UFF channel: by ID line 1, then ``node:direction``; None if unmapped."""
    label = str(dataset.get("id1", "")).strip()
    key = f"{dataset.get('rsp_node')}:{dataset.get('rsp_dir')}"
    if channel_map is None:
        return label or key
    return channel_map.get(label, channel_map.get(key))


def _entity(name: str) -> tuple[str, int]:
    """Component part of a signal name and the UFF direction of its axis suffix."""
    base, _, axis = name.rpartition(".")
    if axis in DIRECTIONS and base:
        return base.split(".")[0], DIRECTIONS[axis]
    return name.split(".")[0], 0
