"""Model paths: override values of a model file's nested dict by key path.

A path addresses the model-file layout of `drivetrain_mbs.gearbox.model_file` with dots
between keys and ``[i]`` for list items, e.g. ``bearings.B3.damping``,
``gears.G1.profile_shift``, ``operating.input_torque``, ``housing`` (also
``housing.coupling``) or ``shafts.input.segments[2].outer_diameter``; ``*`` in place of a component
name sets the field of every component of that section
(``bearings.*.stiffness.radial``). Every table on the way must exist; the
last key may be new (a field that the model file left at its default). The
overridden dict is then built by `~drivetrain_mbs.gearbox.gearbox_from_dict`, so
a bad value raises the usual `ModelError` naming its path.

Everything here is plain data: values are JSON-able (numbers, strings,
booleans, lists and tables), hashed through a canonical JSON text.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import json
import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError

ANALYSIS_PREFIX = "analysis."
"""Prefix of the paths that address analysis arguments instead of the model."""

_STEP = re.compile(r"^(?P<key>[^.\[\]]+)(?P<index>(\[\d+\])*)$")

ALIASES = {"housing.coupling": "housing"}
"""Other names of model paths: the housing coupling is the model file's top-level
``housing`` key."""


def split_path(path: str) -> list[str | int]:
    """The keys and list indices of a model path.

    Parameters
    ----------
    path : str
        Dotted path, e.g. ``"shafts.input.segments[2].length"``.

    Returns
    -------
    list of str or int
        Keys (str) and list indices (int) in order.

    Examples
    --------
    >>> split_path("shafts.input.segments[2].length")
    ['shafts', 'input', 'segments', 2, 'length']
    """
    if not isinstance(path, str) or not path:
        raise ModelError(f"a model path must be non-empty text, got {path!r}", "grid")
    steps: list[str | int] = []
    for part in path.split("."):
        match = _STEP.match(part)
        if match is None:
            raise ModelError("not a model path (keys separated by '.', list items as [i])", path)
        steps.append(match.group("key"))
        steps += [int(i) for i in re.findall(r"\[(\d+)\]", match.group("index"))]
    return steps


def set_path(doc: dict, path: str, value: Any) -> None:
    """Set one value in a nested model dict in place.

    Parameters
    ----------
    doc : dict
        Model-file contents (`gearbox_to_dict`), changed in place.
    path : str
        Model path; ``*`` stands for every key of a table.
    value : Any
        Plain (JSON-able) value.

    Examples
    --------
    >>> doc = {"bearings": {"B1": {"position": 0.0}, "B2": {"position": 0.1}}}
    >>> set_path(doc, "bearings.*.position", 0.2)
    >>> doc["bearings"]["B2"]["position"]
    0.2
    """
    target = ALIASES.get(path, path)
    _set(doc, split_path(target), value, path, "")


def _set(node: Any, steps: list, value: Any, path: str, where: str) -> None:
    step, rest = steps[0], steps[1:]
    if step == "*":
        if not isinstance(node, dict) or not node:
            raise ModelError(f"'*' needs a table with entries at {where or 'the top'}", path)
        for key in node:
            _set(node, [key] + rest, value, path, where)
        return
    if isinstance(step, int):
        if not isinstance(node, list) or step >= len(node):
            size = len(node) if isinstance(node, list) else "no"
            raise ModelError(f"{where} has {size} list items; no item [{step}]", path)
        child, label = (node[step] if rest else None), f"{where}[{step}]"
    else:
        if not isinstance(node, dict):
            raise ModelError(f"{where} is not a table", path)
        if rest and step not in node:
            known = ", ".join(map(str, node)) or "none"
            raise ModelError(f"no table {step!r} in {where or 'the model'} (known: {known})", path)
        child, label = node.get(step), f"{where}.{step}" if where else str(step)
    if not rest:
        node[step] = copy.deepcopy(value)
        return
    _set(child, rest, value, path, label)


def apply_overrides(doc: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict:
    """A copy of a model dict with every override applied, in order.

    Parameters
    ----------
    doc : mapping
        Model-file contents.
    overrides : mapping of str to Any
        Model path -> plain value (no ``analysis.`` paths).

    Returns
    -------
    dict
        The overridden model dict (``doc`` is left unchanged).
    """
    out = copy.deepcopy(dict(doc))
    for path, value in overrides.items():
        set_path(out, path, value)
    return out


def to_plain(value: Any, path: str) -> Any:
    """A value as plain JSON-able data: dataclasses become tables of their fields.

    Parameters
    ----------
    value : Any
        Numbers, strings, booleans, None, sequences, numpy arrays, mappings
        with text keys, or (frozen) dataclasses of those.
    path : str
        Key path for the error message.

    Returns
    -------
    Any
        The same data as dicts, lists, str, int, float, bool and None (a
        dataclass field left at None stays None: JSON null).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> to_plain(dm.BearingDamping((5.0,) * 3), "damping")
    {'translational': [5.0, 5.0, 5.0], 'rotational': [0.0, 0.0, 0.0]}
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise ModelError(f"must be finite, got {value!r}", path)
        return float(value)
    if isinstance(value, np.ndarray):
        return [to_plain(v, f"{path}[{i}]") for i, v in enumerate(value.tolist())]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_plain(getattr(value, f.name), f"{path}.{f.name}")
                for f in dataclasses.fields(value) if f.init}
    if isinstance(value, Mapping):
        for key in value:
            if not isinstance(key, str):
                raise ModelError(f"table keys must be text, got {key!r}", path)
        return {k: to_plain(v, f"{path}.{k}") for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v, f"{path}[{i}]") for i, v in enumerate(value)]
    raise ModelError(f"cannot describe {type(value).__name__} as plain data "
                     "(numbers, text, lists, tables)", path)


def canonical_json(value: Any) -> str:
    """Canonical JSON text of plain data (sorted keys, no spaces, strict).

    Parameters
    ----------
    value : Any
        Plain data.

    Returns
    -------
    str
        JSON text; equal data give equal text.
    """
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False,
                      ensure_ascii=True)


def digest(value: Any, length: int = 16) -> str:
    """Hex SHA-256 of the canonical JSON of plain data.

    Parameters
    ----------
    value : Any
        Plain data.
    length : int, optional
        Number of hex digits kept (-).

    Returns
    -------
    str
        Hash prefix.

    Examples
    --------
    >>> digest({"b": 1, "a": [1.5]}) == digest({"a": [1.5], "b": 1})
    True
    """
    return hashlib.sha256(canonical_json(value).encode("ascii")).hexdigest()[:length]


_FILE_DIGESTS: dict = {}


def file_digest(path, length: int = 16) -> str:
    """Hex SHA-256 prefix of a file's bytes, cached per path, size and modification time.

    Parameters
    ----------
    path : str or Path
        Existing file.
    length : int, optional
        Number of hex digits kept (-).

    Returns
    -------
    str
        Hash prefix.
    """
    file = Path(path).resolve()
    stat = file.stat()
    key = (str(file), stat.st_size, stat.st_mtime_ns, length)
    if key not in _FILE_DIGESTS:
        sha = hashlib.sha256()
        with open(file, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                sha.update(block)
        _FILE_DIGESTS[key] = sha.hexdigest()[:length]
    return _FILE_DIGESTS[key]
