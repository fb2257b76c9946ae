"""Forced responses out (and back): complex amplitudes per speed and source as UFF 58 and
CSV, and the bearing forces of a run or a forced response for a housing model."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drivetrain_base.atomic_files import atomic_write

from ..analyses.forced_response import ForcedResponse
from ..analyses.time_response import TimeResponse
from ..errors import ModelError
from ..gearbox import Gearbox
from .signals_io import csv_text, read_csv_table
from .uff_files import abscissa_of, function_set, read_sets, write_sets

AXES = ("x", "y", "z")
"""Component suffixes of vector quantities (housing frame)."""


@dataclass(frozen=True)
class HarmonicAmplitudes:
    """Complex amplitudes per speed and source: a `ForcedResponse` as plain arrays.

    A quantity q at input speed W and source s is Re(A[W, s] exp(i f_s W t)), f_s the
    source's `factors` entry (frequency per unit input speed).

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    sources : tuple of str
        Source names (e.g. ``"G1-G2 x1"``).
    factors : numpy.ndarray
        Excitation frequency per unit input speed of each source (-).
    values : dict
        Quantity name -> complex amplitudes (n_speeds, n_sources): ``<mesh>.force`` (N),
        ``<bearing>.force.x|y|z`` (N), ``<bearing>.moment.x|y|z`` (N m),
        ``probe:<shaft>@<mm>.u.x|y|z`` (m), ``probe:<shaft>@<mm>.theta.x|y|z`` (rad).
    units : dict
        Quantity name -> unit.
    """

    speeds: np.ndarray
    sources: tuple
    factors: np.ndarray
    values: dict
    units: dict

    def __post_init__(self):
        shape = (len(self.speeds), len(self.sources))
        if np.shape(self.factors) != (len(self.sources),):
            raise ModelError(f"{np.shape(self.factors)} factors for {shape[1]} sources", "factors")
        for name, v in self.values.items():
            if np.shape(v) != shape:
                raise ModelError(f"shape {np.shape(v)}, expected {shape}", f"values.{name}")

    def frequencies(self) -> np.ndarray:
        """Excitation frequency of each speed and source, (n_speeds, n_sources) (Hz)."""
        return np.outer(np.abs(self.speeds), self.factors) / (2 * np.pi)


def amplitudes_of(result: ForcedResponse) -> HarmonicAmplitudes:
    """The complex amplitudes of a forced response (mesh and bearing forces, bearing
    moments, points), housing frame.

    Parameters
    ----------
    result : ForcedResponse
        The response.

    Returns
    -------
    HarmonicAmplitudes
        Its arrays.
    """
    values, units = {}, {}
    for mesh, f in result.mesh_force.items():
        values[f"{mesh}.force"], units[f"{mesh}.force"] = np.asarray(f), "N"
    _vectors(values, units, result.bearing_force, "force", "N")
    if result.bearing_moment is not None:
        _vectors(values, units, result.bearing_moment, "moment", "N m")
    for (shaft, position), u in result.point_response.items():
        name = f"probe:{shaft}@{position * 1e3:g}"
        _vectors(values, units, {name: u[..., :3]}, "u", "m")
        _vectors(values, units, {name: u[..., 3:]}, "theta", "rad")
    return HarmonicAmplitudes(np.asarray(result.speeds, dtype=float),
                              tuple(s.name for s in result.sources),
                              np.array([s.factor for s in result.sources], dtype=float),
                              values, units)


def _vectors(values: dict, units: dict, source, kind: str, unit: str) -> None:
    """Split (n_speeds, n_sources, 3) arrays into ``<name>.<kind>.x|y|z`` entries."""
    for name, v in source.items():
        for k, axis in enumerate(AXES):
            values[f"{name}.{kind}.{axis}"], units[f"{name}.{kind}.{axis}"] = v[..., k], unit


def write_forced_uff(path: str | Path, result: ForcedResponse | HarmonicAmplitudes) -> None:
    """Write complex amplitudes as UFF 58: one dataset per quantity and source, over speed.

    Function type 0 (general), abscissa the input speed (rad/s), ordinate complex;
    ID line 1 the quantity, line 2 the source, line 3 ``factor=<f>`` (its frequency per
    unit input speed). An uneven speed grid is stored with the format's six digits.

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    result : ForcedResponse or HarmonicAmplitudes
        The response.
    """
    table = amplitudes_of(result) if isinstance(result, ForcedResponse) else result
    sets, nodes = [], {}
    for name, values in table.values.items():
        node = nodes.setdefault(name.split(".")[0], len(nodes) + 1)
        axis = name.rpartition(".")[2]
        for j, source in enumerate(table.sources):
            s = function_set(name, table.units.get(name, ""), values[:, j], table.speeds,
                             func_type=0, node=node, direction=AXES.index(axis) + 1
                             if axis in AXES else 0, entity=name.split(".")[0],
                             abscissa_label="input speed", abscissa_unit="rad/s", note=source)
            sets.append(dict(s, id3=f"factor={float(table.factors[j])!r}"))
    write_sets(path, sets, description="forced response: complex amplitudes over input speed")


def read_forced_uff(path: str | Path) -> HarmonicAmplitudes:
    """Read amplitudes written by `write_forced_uff`.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    HarmonicAmplitudes
        The amplitudes.
    """
    sets = [s for s in read_sets(path) if s.get("type") == 58 and s.get("func_type") == 0]
    if not sets:
        raise ModelError("no general-function dataset (58, function type 0)", f"{path}:func_type")
    speeds = abscissa_of(sets[0])
    sources, factors, columns, units = {}, {}, {}, {}
    for s in sets:
        name, source = str(s["id1"]).strip(), str(s["id2"]).strip()
        factors[source] = _factor(s, f"{path}:datasets[{s['index']}].id3")
        sources.setdefault(source, len(sources))
        if len(s["data"]) != len(speeds):
            raise ModelError(f"{name!r} has {len(s['data'])} speeds, not {len(speeds)}",
                             f"{path}:datasets[{s['index']}].data")
        columns.setdefault(name, {})[source] = np.asarray(s["data"], dtype=complex)
        units[name] = str(s.get("ordinate_axis_units_lab", "")).strip()
    return _table(speeds, list(sources), factors, columns, units, path)


def _factor(dataset: dict, where: str) -> float:
    """The source factor on ID line 3."""
    text = str(dataset.get("id3", "")).strip()
    if not text.startswith("factor="):
        raise ModelError(f"expected 'factor=<frequency per unit speed>', found {text!r}", where)
    return float(text.partition("=")[2])


def _table(speeds, sources, factors, columns, units, path) -> HarmonicAmplitudes:
    """Assemble amplitudes; every quantity must have every source."""
    values = {}
    for name, by_source in columns.items():
        missing = [s for s in sources if s not in by_source]
        if missing:
            raise ModelError(f"{name!r} lacks sources {missing}", f"{path}:{name}")
        values[name] = np.column_stack([by_source[s] for s in sources])
    return HarmonicAmplitudes(np.asarray(speeds, dtype=float), tuple(sources),
                              np.array([factors[s] for s in sources]), values, units)


def write_forced_csv(path: str | Path, result: ForcedResponse | HarmonicAmplitudes) -> None:
    """Write complex amplitudes as CSV: one row per speed and source.

    Columns: ``speed`` (rad/s), ``source`` (index into the ``# source`` comment lines),
    ``factor`` (-), ``frequency`` (Hz), then ``<quantity>.re`` and ``<quantity>.im``.

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    result : ForcedResponse or HarmonicAmplitudes
        The response.
    """
    table = amplitudes_of(result) if isinstance(result, ForcedResponse) else result
    atomic_write(path, forced_csv_text(table).encode("utf-8"))


def forced_csv_text(t: HarmonicAmplitudes) -> str:
    """The CSV text of `write_forced_csv`.

    Parameters
    ----------
    t : HarmonicAmplitudes
        The amplitudes.

    Returns
    -------
    str
        Source comment lines, then the library's CSV layout.
    """
    n, m = len(t.speeds), len(t.sources)
    names, units = ["speed", "source", "factor", "frequency"], ["rad/s", "-", "-", "Hz"]
    cols = [np.repeat(t.speeds, m), np.tile(np.arange(m), n), np.tile(t.factors, n),
            t.frequencies().reshape(-1)]
    for name, v in t.values.items():
        names += [f"{name}.re", f"{name}.im"]
        units += [t.units.get(name, "")] * 2
        cols += [v.real.reshape(-1), v.imag.reshape(-1)]
    header = "".join(f"# source {j} {s}\n" for j, s in enumerate(t.sources))
    return header + csv_text(names, units, np.column_stack(cols))


def read_forced_csv(path: str | Path) -> HarmonicAmplitudes:
    """Read amplitudes written by `write_forced_csv`.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    HarmonicAmplitudes
        The amplitudes.
    """
    names, units, data = read_csv_table(path)
    if names[:4] != ["speed", "source", "factor", "frequency"]:
        raise ModelError(f"expected columns speed, source, factor, frequency; found {names[:4]}",
                         f"{path}:header")
    text = Path(path).read_text(encoding="utf-8").splitlines()
    sources = [ln.split(" ", 3)[3] for ln in text if ln.startswith("# source ")]
    m = len(sources)
    if m == 0 or len(data) % m:
        raise ModelError(f"{len(data)} rows for {m} sources", f"{path}:source")
    speeds, factors = data[::m, 0], data[:m, 2]
    values = {names[k][:-3]: (data[:, k] + 1j * data[:, k + 1]).reshape(-1, m)
              for k in range(4, len(names), 2)}
    out_units = {names[k][:-3]: units[k] for k in range(4, len(names), 2)}
    return HarmonicAmplitudes(speeds, tuple(sources), factors, values, out_units)


def bearing_points(box: Gearbox) -> dict:
    """Bore centre of every bearing, housing frame: the shaft origin plus the bearing's
    position along the shaft axis.

    Parameters
    ----------
    box : Gearbox
        The gearbox.

    Returns
    -------
    dict
        Bearing name -> (3,) point (m).
    """
    out = {}
    for name, b in box.bearings.items():
        shaft = box.shafts[b.shaft]
        out[name] = np.asarray(shaft.origin, float) + b.position * np.asarray(shaft.axis, float)
    return out


def write_bearing_forces(path: str | Path, result: TimeResponse | ForcedResponse,
                         box: Gearbox) -> None:
    """Bearing forces for a housing model, CSV: the force the shaft exerts on the housing
    through each bearing, housing frame, applied at the bore centre.

    A run gives one row per sample (``time``, ``<B>.force.x|y|z`` in N); a forced
    response one row per speed and source with complex amplitudes (`write_forced_csv`
    layout, bearing forces and moments only). Comment lines
    ``# bearing <B> at <x> <y> <z> m`` give the bore centres (`bearing_points`).

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    result : TimeResponse or ForcedResponse
        The run or the forced response.
    box : Gearbox
        The gearbox the result belongs to (bore centres).
    """
    points = bearing_points(box)
    head = "".join(f"# bearing {n} at {p[0]!r} {p[1]!r} {p[2]!r} m\n" for n, p in points.items())
    head += "# force of the shaft on the housing, housing frame (docs/data_exchange.md)\n"
    body = (_forced_bearings(result, points) if isinstance(result, ForcedResponse)
            else _run_bearings(result, points))
    atomic_write(path, (head + body).encode("utf-8"))


def _forced_bearings(result: ForcedResponse, points: dict) -> str:
    """CSV text of the bearing forces and moments of a forced response."""
    t = amplitudes_of(result)
    keep = {n: v for n, v in t.values.items()
            if n.split(".")[0] in points and (".force." in n or ".moment." in n)}
    return forced_csv_text(HarmonicAmplitudes(t.speeds, t.sources, t.factors, keep,
                                              {n: t.units[n] for n in keep}))


def _run_bearings(run: TimeResponse, points: dict) -> str:
    """CSV text of the bearing force signals of a run."""
    names = [f"{b}.force.{a}" for b in points for a in AXES]
    missing = [n for n in names if n not in run.signals]
    if missing:
        raise ModelError(f"the run has no {missing[0]!r}", "result.signals")
    data = np.column_stack([run.time, *(run.signals[n] for n in names)])
    return csv_text(["time", *names], ["s", *["N"] * len(names)], data)
