"""The result protocol: what every public result of the package offers.

Every result an analysis or a component returns (`ForcedResponse`,
`ModalResult`, `StiffnessCurve`, ...) has

- ``plot(...)``: a figure, drawn by a function of the plotting modules (the
  result only delegates, as python-control's results do);
- ``table(...)``: a plain-text table for reading;
- ``to_arrays()``: the result as `Arrays`, named variables over named
  dimensions with units: what a study stores per case, what ``table`` shows
  by default, and what becomes an `xarray.Dataset`;

and, where the result is plain data that can be rebuilt from a file,
``save(path)`` / ``load(path)`` (a schema version, written atomically, no
pickle). `Result` and `SavedResult` are the `typing.Protocol` forms; the test
suite checks every public result class against them.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.errors import ModelError
from drivetrain_base.text_table import table as _text_table

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    import xarray as xr
    from numpy.typing import ArrayLike


@runtime_checkable
class Result(Protocol):
    """What every public result offers (a `typing.Protocol`).

    Parameters
    ----------
    *args, **kwargs : Any
        None: a protocol only describes the methods; it is never instantiated.
    """

    def plot(self, *args: Any, **kwargs: Any) -> Any:
        """Draw the result.

        Parameters
        ----------
        *args, **kwargs : Any
            The result's own choices (what to draw, ``ax``/``axes``).

        Returns
        -------
        Any
            The matplotlib figure or axes.
        """

    def table(self, *args: Any, **kwargs: Any) -> str:
        """The result as a plain-text table.

        Parameters
        ----------
        *args, **kwargs : Any
            The result's own choices (which rows).

        Returns
        -------
        str
            The table.
        """

    def to_arrays(self) -> "Arrays":
        """The result as labelled arrays.

        Returns
        -------
        Arrays
            Named variables over named dimensions, with units.
        """


@runtime_checkable
class SavedResult(Result, Protocol):
    """A result that is plain data and round-trips through a file.

    Parameters
    ----------
    *args, **kwargs : Any
        None: a protocol only describes the methods; it is never instantiated.
    """

    def save(self, path: Any) -> Any:
        """Write the result (schema version, atomic, no pickle).

        Parameters
        ----------
        path : str or Path
            Target file.

        Returns
        -------
        Any
            None or the path written.
        """

    @classmethod
    def load(cls, path: Any) -> Any:
        """Read a result written by ``save``.

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Any
            The result.
        """


def arrays_table(arrays: "Arrays", names: Iterable[str] | None = None, *,
                 limit: int = 200) -> str:
    """Plain-text table of some variables of `Arrays`, one row per value.

    Parameters
    ----------
    arrays : Arrays
        The labelled arrays of a result.
    names : sequence of str, optional
        Variables to show; default ``arrays.table`` (else every variable).
    limit : int, optional
        Rows shown per variable before the rest are counted (-).

    Returns
    -------
    str
        Columns quantity, at (the coordinate labels), value, unit.
    """
    names = list(names or arrays.table or arrays.data)
    unknown = [n for n in names if n not in arrays.data]
    if unknown:
        raise ModelError(f"no variable {unknown[0]!r} (the result has {', '.join(arrays.data)})",
                         "names")
    rows = []
    for name in names:
        rows.extend(_variable_rows(arrays, name, limit))
    return _text_table(["quantity", "at", "value", "unit"], rows)


def _variable_rows(arrays: "Arrays", name: str, limit: int) -> list[list[str]]:
    dims, values, unit = arrays.data[name]
    labels = [_labels(arrays, dim, values.shape[i]) for i, dim in enumerate(dims)]
    units = _units(arrays, dims, unit)
    rows = []
    for index in np.ndindex(values.shape):
        if len(rows) == limit:
            rows.append([name, f"... {values.size - limit} more", "", ""])
            break
        at = ", ".join(f"{dim} {labels[i][k]}" for i, (dim, k) in enumerate(zip(dims, index)))
        rows.append([name, at, _cell(values[index]), units(index)])
    return rows


def _units(arrays: "Arrays", dims: tuple, unit: str):
    """Unit of each value: the variable's, or per signal (a ``unit`` coordinate) for
    variables in "signal unit"."""
    coord = arrays.coords.get("unit")
    if unit != "signal unit" or coord is None or coord[0] not in dims:
        return lambda index: unit
    axis = dims.index(coord[0])
    return lambda index: str(coord[1][index[axis]])


def _labels(arrays: "Arrays", dim: str, n: int) -> list[str]:
    coord = arrays.coords.get(dim)
    if coord is None or coord[0] != dim:
        return [str(k) for k in range(n)]
    return [_cell(v) for v in coord[1]]


def _cell(value) -> str:
    value = value.item() if isinstance(value, np.generic) else value
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


@dataclass(frozen=True)
class Arrays:
    """Named variables over named dimensions, with units and coordinates.

    Parameters
    ----------
    data : dict
        Variable name -> (dims, values, unit): a tuple of dimension names, a
        numpy array of that many axes (numbers, booleans or text), the unit
        text (``"-"`` when dimensionless).
    coords : dict
        Coordinate name -> (dim, values, unit): labels along a dimension
        (1-D numbers or text) or a scalar coordinate (dim ``""``).
    table : tuple of str, optional
        Variables small enough for the CSV tables of a study (-).

    Examples
    --------
    >>> import numpy as np
    >>> a = Arrays({"f": (("mode",), np.array([10.0, 20.0]), "Hz")},
    ...            {"mode": ("mode", np.array([1, 2]), "-")})
    >>> a.to_dataset()["f"].sel(mode=2).item()
    20.0
    """

    data: dict
    coords: dict = field(default_factory=dict)
    table: tuple = ()

    def __post_init__(self) -> None:
        data = {}
        for name, (dims, values, unit) in self.data.items():
            values = _plain_array(values, f"data.{name}")
            dims = tuple(dims)
            if values.ndim != len(dims):
                raise ModelError(f"{values.ndim}-D values for the dims {dims}", f"data.{name}")
            data[name] = (dims, values, str(unit))
        coords = {}
        for name, (dim, values, unit) in self.coords.items():
            values = _plain_array(values, f"coords.{name}")
            if values.ndim != (1 if dim else 0):
                raise ModelError("coordinates are 1-D along a dim, or scalars", f"coords.{name}")
            coords[name] = (str(dim), values, str(unit))
        for name in self.table:
            if name not in data:
                raise ModelError(f"no variable {name!r}", "table")
        object.__setattr__(self, "data", data)
        object.__setattr__(self, "coords", coords)
        object.__setattr__(self, "table", tuple(self.table))

    def squeeze(self, dims: Iterable[str]) -> "Arrays":
        """Drop length-1 dimensions, keeping their labels as scalar coordinates.

        Parameters
        ----------
        dims : iterable of str
            Dimensions to drop (each must have length 1 where it occurs).

        Returns
        -------
        Arrays
            The same variables without those dimensions.
        """
        dims = set(dims)
        data = {}
        for name, (d, values, unit) in self.data.items():
            axes = tuple(i for i, dim in enumerate(d) if dim in dims)
            if any(values.shape[i] != 1 for i in axes):
                raise ModelError(f"dimension of length {values.shape} cannot be dropped",
                                 f"data.{name}")
            data[name] = (tuple(x for x in d if x not in dims), values.squeeze(axis=axes), unit)
        coords = {name: (("", v[0], u) if dim in dims else (dim, v, u))
                  for name, (dim, v, u) in self.coords.items()}
        return Arrays(data, coords, self.table)

    def to_dataset(self) -> xr.Dataset:
        """This result as an `xarray.Dataset` (units in each variable's ``attrs``).

        Returns
        -------
        xarray.Dataset
            Variables and coordinates.
        """
        import xarray as xr
        data = {n: (d, v, {"units": u}) for n, (d, v, u) in self.data.items()}
        coords = {n: ((d,) if d else (), v, {"units": u}) for n, (d, v, u) in self.coords.items()}
        return xr.Dataset(data, coords=coords)

    def to_npz(self) -> tuple[dict[str, np.ndarray], dict]:
        """The arrays for `numpy.savez` and the layout (dims, units) as plain data.

        Returns
        -------
        tuple of (dict, dict)
            ``{"data/<name>": array, "coords/<name>": array}`` and
            ``{"data": {name: [dims, unit]}, "coords": {name: [dim, unit]},
            "table": [...]}``.
        """
        arrays = {f"data/{n}": v for n, (_, v, _) in self.data.items()}
        arrays.update({f"coords/{n}": v for n, (_, v, _) in self.coords.items()})
        layout = {"data": {n: [list(d), u] for n, (d, _, u) in self.data.items()},
                  "coords": {n: [d, u] for n, (d, _, u) in self.coords.items()},
                  "table": list(self.table)}
        return arrays, layout

    @classmethod
    def from_npz(cls, arrays: Mapping[str, np.ndarray], layout: dict) -> "Arrays":
        """Rebuild from the arrays of an npz file and its layout (see `to_npz`).

        Parameters
        ----------
        arrays : mapping of str to numpy.ndarray
            The npz members.
        layout : dict
            Dims and units of every variable and coordinate.

        Returns
        -------
        Arrays
            The stored result.
        """
        data = {n: (tuple(d), arrays[f"data/{n}"], u) for n, (d, u) in layout["data"].items()}
        coords = {n: (d, arrays[f"coords/{n}"], u) for n, (d, u) in layout["coords"].items()}
        return cls(data, coords, tuple(layout.get("table", ())))


def _plain_array(values, path: str) -> np.ndarray:
    """numpy array of numbers, booleans or text; no object arrays (they need pickle)."""
    arr = np.asarray(values)
    if arr.dtype == object:
        if all(isinstance(v, str) for v in arr.ravel()):
            arr = arr.astype(str)
        else:
            raise ModelError("values must be numbers, booleans or text", path)
    if arr.dtype.kind not in "biufcU":
        raise ModelError(f"unsupported array type {arr.dtype}", path)
    return arr


AXES = np.array(["x", "y", "z"])
"""Labels of the ``axis`` dimension of `Arrays` (-)."""

DOFS = np.array(["ux", "uy", "uz", "rx", "ry", "rz"])
"""Labels of the ``dof`` dimension of `Arrays` (-)."""

_RPM = np.pi / 30.0


def name_labels(mapping: Iterable[str]) -> np.ndarray:
    """Text array of the keys of a mapping (or items of a sequence), for a coordinate.

    Parameters
    ----------
    mapping : iterable of str
        Names (meshes, bearings, gears, orders...).

    Returns
    -------
    numpy.ndarray
        The names as a text array.
    """
    return np.array(list(mapping), dtype=str)


def speed_coords(speeds: ArrayLike) -> dict:
    """The ``speed`` (rad/s) and ``speed_rpm`` (rpm) coordinates of `Arrays`.

    Parameters
    ----------
    speeds : array_like
        Input speeds (rad/s).

    Returns
    -------
    dict
        Coordinate name -> (dim, values, unit).
    """
    speeds = np.asarray(speeds, dtype=float)
    return {"speed": ("speed", speeds, "rad/s"), "speed_rpm": ("speed", speeds / _RPM, "rpm")}


class Tabulated:
    """Mixin: ``table()`` from the result's own ``to_arrays()``.

    A result class that inherits it only writes ``to_arrays``; its table shows
    the variables of ``Arrays.table`` (all when empty), one value per row with
    its coordinate labels and unit.
    """

    def table(self, names: Iterable[str] | None = None) -> str:
        """The result as a plain-text table (see `arrays_table`).

        Parameters
        ----------
        names : sequence of str, optional
            Variables of ``to_arrays()``; default its table variables.

        Returns
        -------
        str
            Columns quantity, at, value, unit.
        """
        return arrays_table(self.to_arrays(), names)


FIELDS_SCHEMA = 1
"""Version of the layout written by `FieldsFile.save`."""


class FieldsFile:
    """Mixin: ``save``/``load`` of a result that is a dataclass of plain fields.

    Plain fields are numbers, text, booleans, None, numpy arrays of numbers
    or text and tuples/lists of those. One ``.npz`` file holds every array
    field and a JSON member with the class name, the schema version and the
    other fields; it is written atomically (`drivetrain_base.atomic_files`), read
    without pickle.
    """

    def save(self, path: str | Path) -> Path:
        """Write the result as ``<path>.npz`` (atomic, schema-versioned, no pickle).

        Parameters
        ----------
        path : str or Path
            Target file (the suffix becomes ``.npz``).

        Returns
        -------
        Path
            The file written.
        """
        target = Path(path).with_suffix(".npz")
        arrays, plain = {}, {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, np.ndarray):
                arrays[f"field/{f.name}"] = _plain_array(value, f.name)
            else:
                plain[f.name] = _plain_value(value, f.name)
        meta = {"schema_version": FIELDS_SCHEMA, "class": type(self).__name__, "fields": plain}
        buffer = io.BytesIO()
        np.savez_compressed(buffer, meta=np.array(json.dumps(meta)), **arrays)
        atomic_write(target, buffer.getvalue())
        return target

    @classmethod
    def load(cls, path: str | Path) -> Any:
        """Read a result written by `save`.

        Parameters
        ----------
        path : str or Path
            The file (the suffix becomes ``.npz``).

        Returns
        -------
        object
            The result, of this class.
        """
        source = Path(path).with_suffix(".npz")
        try:
            with np.load(source, allow_pickle=False) as npz:
                meta = json.loads(str(npz["meta"]))
                arrays = {k.split("/", 1)[1]: npz[k] for k in npz.files if k != "meta"}
        except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
            raise ModelError(f"cannot read the result file: {exc}", str(source)) from None
        if meta.get("schema_version") != FIELDS_SCHEMA or meta.get("class") != cls.__name__:
            raise ModelError(f"a {meta.get('class')!r} file of schema "
                             f"{meta.get('schema_version')!r}, not {cls.__name__} of schema "
                             f"{FIELDS_SCHEMA}", str(source))
        values = dict(meta["fields"], **arrays)
        kinds = {f.name: f.type for f in fields(cls)}
        return cls(**{k: (tuple(v) if isinstance(v, list) and "tuple" in str(kinds[k]) else v)
                      for k, v in values.items()})


def _plain_value(value, path: str):
    """A JSON-ready field value; ModelError for anything else."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (tuple, list)):
        return [_plain_value(v, f"{path}[{i}]") for i, v in enumerate(value)]
    raise ModelError(f"a {type(value).__name__} cannot be saved as plain data", path)
