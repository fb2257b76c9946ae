"""Analysis arguments as plain data, and back.

A study case carries its analysis arguments as JSON-able values; each
registered analysis names a decoder for the arguments that are objects
(`DampingSpec`, `BuildOptions`, damping-study cases). Decoders take the plain
value and its key path (``analysis.damping``) and raise `ModelError` there.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..errors import ModelError
from ..analyses.damping_spec import DampingSpec
from ..components.bearings.bearing import BearingDamping
from ..components.gearing.mesh_damping import MeshDamping
from ..analyses.damping_spec import article_cases
from ..exudyn_model.options import BuildOptions


def _rebuild(cls, value: Any, path: str, exclude=()):
    if not isinstance(value, Mapping):
        raise ModelError(f"must be a table of {cls.__name__} fields, got {value!r}", path)
    for key in exclude:
        if key in value:
            raise ModelError("cannot be given in a study (not plain data)", f"{path}.{key}")
    try:
        return cls(**value)
    except TypeError as exc:
        raise ModelError(f"not {cls.__name__} fields: {exc}", path) from None


def decode_damping(value: Any, path: str = "analysis.damping"):
    """A `DampingSpec` from plain data.

    Parameters
    ----------
    value : str or mapping or None
        ``"none"`` (undamped), ``"default"`` (`DampingSpec()`), None (default
        too), or a table of the fields ``shaft`` (s, one value or three),
        ``mesh`` (N s/m, a table of `MeshDamping` fields, or ``"model"`` for
        each pair's own), ``bearing`` (a preset ``"D1"``-``"D4"``, a table of
        `BearingDamping` fields, or ``"model"``) and ``modal_ratio`` (-).
    path : str, optional
        Key path for errors.

    Returns
    -------
    DampingSpec
        The damping.

    Examples
    --------
    >>> decode_damping({"shaft": 1e-5, "mesh": 1000.0, "bearing": "D3"}).bearing.translational
    (5.0, 5.0, 5.0)
    """
    if value is None or value == "default":
        return DampingSpec()
    if value == "none":
        return DampingSpec.none()
    if not isinstance(value, Mapping):
        raise ModelError(f"must be 'none', 'default' or a table of damping fields, got {value!r}",
                         path)
    fields = dict(value)
    for key, cls in (("mesh", MeshDamping), ("bearing", BearingDamping)):
        sub = fields.get(key)
        if sub == "model":
            fields[key] = None
        elif isinstance(sub, Mapping):
            fields[key] = _under(lambda: _rebuild(cls, sub, f"{path}.{key}"), f"{path}.{key}")
    try:
        return _rebuild(DampingSpec, fields, path)
    except ModelError as exc:
        raise _reroot(exc, "damping", path) from None


def decode_cases(value: Any, path: str = "analysis.cases") -> dict:
    """Damping-study cases from plain data.

    Parameters
    ----------
    value : str or mapping or None
        ``"article"`` or None for the damping article's twelve cases, or a
        table case name -> damping (as `decode_damping`), the undamped
        reference first.
    path : str, optional
        Key path for errors.

    Returns
    -------
    dict
        Case name -> DampingSpec.
    """
    if value is None or value == "article":
        return article_cases()
    if not isinstance(value, Mapping) or not value:
        raise ModelError("must be 'article' or a table case name -> damping", path)
    return {str(name): decode_damping(spec, f"{path}.{name}") for name, spec in value.items()}


def decode_options(value: Any, path: str = "analysis.options"):
    """`BuildOptions` from a table of its fields (``mesh_laws`` excluded).

    Parameters
    ----------
    value : mapping or None
        Field values; None for the defaults.
    path : str, optional
        Key path for errors.

    Returns
    -------
    BuildOptions or None
        The options.
    """
    if value is None:
        return None
    try:
        return _rebuild(BuildOptions, value, path, exclude=("mesh_laws",))
    except ModelError as exc:
        raise _reroot(exc, "options", path) from None


def decode_points(value: Any, path: str = "analysis.points") -> tuple:
    """Response points from plain data: a list of [shaft, position (m)] pairs.

    Parameters
    ----------
    value : sequence
        ``[["input", 0.1], ...]`` (-, m).
    path : str, optional
        Key path for errors.

    Returns
    -------
    tuple of (str, float)
        The points.
    """
    if not isinstance(value, (list, tuple)):
        raise ModelError("must be a list of [shaft, position] pairs", path)
    out = []
    for i, item in enumerate(value):
        if not (isinstance(item, (list, tuple)) and len(item) == 2 and isinstance(item[0], str)):
            raise ModelError(f"must be [shaft, position (m)], got {item!r}", f"{path}[{i}]")
        out.append((item[0], float(item[1])))
    return tuple(out)


def _under(build, path: str):
    try:
        return build()
    except ModelError as exc:
        if exc.path.startswith(path):
            raise
        raise exc.under(path) from None


def _reroot(exc: ModelError, own: str, path: str) -> ModelError:
    """Move an error path from the component's own root (``damping.x``) to ``path.x``."""
    if exc.path.startswith(path):
        return exc
    rest = exc.path[len(own):] if exc.path.startswith(own) else (
        f".{exc.path}" if exc.path else "")
    return ModelError(exc.reason, path + rest)
