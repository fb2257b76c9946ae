"""Study files: a `Study` described in TOML.

Layout (values SI unless a ``unit`` is given)::

    schema_version = 1
    name = "ev_damping"
    description = "..."
    model = "ev_two_stage"          # example name, or a model file relative to this file

    [analysis]                      # the analysis and its arguments for every case
    name = "damping_study"
    speeds = { linspace = [100.0, 10000.0, 200], unit = "rpm" }

    [grid]                          # path -> values: a list, a table label -> value,
    "analysis.torques" = [40.0, 80.0, 120.0]         # or { linspace/values = ..., unit = ... }

    [[cases]]                       # explicit cases (optional), combined with the grid
    label = "soft bearings"
    "bearings.*.stiffness.radial" = 2e8

A quantity may be written ``{ value = 2.5, unit = "mm" }``, a list of them
``{ values = [...], unit = "deg" }`` or ``{ linspace = [start, stop, n],
unit = "rpm" }``; ``unit`` is a name from `drivetrain_mbs.units`.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError
from .. import examples, units
from .study import Study

STUDY_SCHEMA = 1
"""Version of the study-file layout read by this library."""

_TOP = {"schema_version", "name", "description", "model", "analysis", "grid", "cases"}
_QUANTITY = ({"value"}, {"values"}, {"linspace"})


def bundled_studies() -> tuple[str, ...]:
    """Names of the study files shipped with the library.

    Returns
    -------
    tuple of str
        E.g. ``("ev_damping", "vehicle_3axis_response")``.
    """
    folder = resources.files("drivetrain_mbs.examples").joinpath("studies")
    return tuple(sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml")))


def study_file(name: str) -> Path:
    """Path of a bundled study file.

    Parameters
    ----------
    name : str
        One of `bundled_studies`.

    Returns
    -------
    Path
        The TOML file inside the installed package.
    """
    if name not in bundled_studies():
        raise ModelError(f"unknown study {name!r}; bundled: {', '.join(bundled_studies())}",
                         "study")
    return Path(str(resources.files("drivetrain_mbs.examples").joinpath("studies",
                                                                        f"{name}.toml")))


def study_name(source: str | Path) -> str:
    """The ``name`` of a study file (or bundled study), without building the study.

    Parameters
    ----------
    source : str or Path
        Study file or bundled name.

    Returns
    -------
    str
        Its name (the file stem when it has none).
    """
    path = _resolve(source)
    try:
        name = tomllib.loads(path.read_text(encoding="utf-8")).get("name", path.stem)
    except (OSError, tomllib.TOMLDecodeError):
        name = path.stem
    return str(name)


def _resolve(source: str | Path) -> Path:
    path = Path(source)
    if not path.exists() and str(source) in bundled_studies():
        path = study_file(str(source))
    return path


def load_study(source: str | Path, store=None, grid=None, **overrides):
    """Read a study file (or a bundled study by name) into a `Study`.

    Parameters
    ----------
    source : str or Path
        TOML study file, or the name of a bundled study.
    store : str or Path, optional
        Result store folder; default a temporary folder.
    grid : mapping, optional
        Grid dimensions replacing (or adding to) the file's, by path.
    **overrides : Any
        Analysis arguments replacing the file's (e.g. shorter ``speeds``).

    Returns
    -------
    Study
        The study.
    """
    path = _resolve(source)
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ModelError(f"cannot read the study file: {exc.strerror or exc}", str(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"not valid TOML: {exc}", str(path)) from None
    try:
        analysis, model, parsed_grid, cases, args = _parse(doc, path.parent)
    except ModelError as exc:
        raise ModelError(exc.reason, f"{path.name}: {exc.path}" if exc.path else path.name) from None
    args.update(overrides)
    grid = {**parsed_grid, **dict(grid or {})}
    return Study(analysis, model, grid=grid, cases=cases, store=store,
                 name=doc.get("name", path.stem), arguments=args)


def _parse(doc: Mapping, folder: Path):
    for key in doc:
        if key not in _TOP:
            raise ModelError(f"unknown key; expected one of {', '.join(sorted(_TOP))}", key)
    version = doc.get("schema_version")
    if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version <= STUDY_SCHEMA:
        raise ModelError(f"must be a schema version from 1 to {STUDY_SCHEMA}, got {version!r}",
                         "schema_version")
    table = doc.get("analysis")
    if not isinstance(table, Mapping) or not isinstance(table.get("name"), str):
        raise ModelError("needs a table with the analysis 'name'", "analysis")
    args = {k: quantity(v, f"analysis.{k}") for k, v in table.items() if k != "name"}
    model = doc.get("model", "ev_two_stage")
    if not isinstance(model, str):
        raise ModelError("must name an example or a model file", "model")
    if model not in examples.BUILDERS:
        model = str((folder / model).resolve())
    grid = doc.get("grid", {})
    if not isinstance(grid, Mapping):
        raise ModelError("must be a table of path -> values", "grid")
    grid = {path: _axis(spec, f"grid.{path}") for path, spec in grid.items()}
    cases = doc.get("cases")
    if cases is not None:
        if not isinstance(cases, list):
            raise ModelError("must be an array of tables ([[cases]])", "cases")
        cases = [{k: quantity(v, f"cases[{i}].{k}") for k, v in _table(c, f"cases[{i}]").items()}
                 for i, c in enumerate(cases)]
    return table["name"], model, grid, cases, args


def _table(value: Any, path: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise ModelError("must be a table", path)
    return value


def _axis(spec: Any, path: str):
    if _is_quantity(spec) and not {"value"} <= set(spec):
        return quantity(spec, path)
    if isinstance(spec, Mapping):
        return {k: quantity(v, f"{path}.{k}") for k, v in spec.items()}
    if isinstance(spec, list):
        return [quantity(v, f"{path}[{i}]") for i, v in enumerate(spec)]
    raise ModelError("must be a list of values, a table label -> value, or a range "
                     "{ linspace = [start, stop, n], unit = ... }", path)


def _is_quantity(value: Any) -> bool:
    return isinstance(value, Mapping) and any(
        set(value) in (q, q | {"unit"}) for q in _QUANTITY)


def quantity(value: Any, path: str) -> Any:
    """A value of a study file in SI: quantities with a ``unit`` converted.

    Parameters
    ----------
    value : Any
        Plain value, or ``{value = x, unit = u}``, ``{values = [...], unit = u}``,
        ``{linspace = [start, stop, n], unit = u}``.
    path : str
        Key path for errors.

    Returns
    -------
    Any
        The value (a float or a list of floats for quantities).

    Examples
    --------
    >>> quantity({"linspace": [100, 300, 3], "unit": "rpm"}, "speeds")  # doctest: +ELLIPSIS
    [10.47..., 20.94..., 31.41...]
    """
    if not _is_quantity(value):
        return value
    factor = _unit(value.get("unit"), f"{path}.unit")
    try:
        if "value" in value:
            return float(value["value"]) * factor
        if "values" in value:
            return [float(v) * factor for v in value["values"]]
        start, stop, num = value["linspace"]
        return [float(v) * factor for v in np.linspace(float(start), float(stop), int(num))]
    except (TypeError, ValueError):
        raise ModelError("needs numbers (linspace = [start, stop, n])", path) from None


def _unit(name: Any, path: str) -> float:
    if name is None:
        return 1.0
    if not isinstance(name, str) or name not in units.__all__:
        raise ModelError(f"unknown unit {name!r}; known: {', '.join(units.__all__)}", path)
    return float(getattr(units, name))
