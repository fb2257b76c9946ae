"""Labelled arrays of one analysis result: what a study stores per case.

`Arrays` is the plain form of a result: named variables over named
dimensions, each with its unit, and coordinate labels along the dimensions
(speeds, mesh and bearing names, mode numbers). It holds only numbers and
text, so it goes into an ``.npz`` file without pickle, and it becomes an
`xarray.Dataset` with `to_dataset`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelError

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping
    import xarray as xr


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
