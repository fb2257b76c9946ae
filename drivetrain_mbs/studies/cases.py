"""Study cases: a Cartesian grid and/or explicit cases of path overrides.

A grid maps paths to the values they take (a list, or a table label ->
value); explicit cases are tables path -> value with an optional ``label``.
Every explicit case is combined with every grid point. Paths under
``analysis.`` set analysis arguments, all others the model (see
`drivetrain_mbs.studies.paths`). A `Case` is plain, JSON-able data.
"""

from __future__ import annotations

import copy
import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from housing_models.catalog import resolve

from drivetrain_base.version import __version__
from ..errors import ModelError
from .paths import (ANALYSIS_PREFIX, apply_overrides, digest, file_digest, set_path, split_path,
                    to_plain)

CASE_DIM = "case"
"""Dimension of the explicit cases in collected results."""

_LABEL = "label"


@dataclass(frozen=True)
class Axis:
    """One grid dimension: a path, its values and their coordinate labels.

    Parameters
    ----------
    path : str
        Model path or ``analysis.<argument>``; also the dimension name.
    values : tuple
        Plain values, in order.
    labels : tuple
        Coordinate label of each value: the value itself when all values are
        numbers or all are text, else the table keys or short JSON texts (-).
    """

    path: str
    values: tuple
    labels: tuple


@dataclass(frozen=True)
class Case:
    """One case of a study: a plain, JSON-able description.

    Parameters
    ----------
    index : int
        Position in the study (-).
    label : str
        Readable name.
    coords : dict
        Dimension -> coordinate label of this case (grid paths, ``case``).
    overrides : dict
        Model path -> plain value.
    arguments : dict
        Analysis argument -> plain value (the study's, with this case's).
    model_hash : str
        Hash of the overridden model-file dict.
    key : str
        Hash of analysis, model hash and arguments: the case's file name.
    """

    index: int
    label: str
    coords: dict
    overrides: dict
    arguments: dict
    model_hash: str
    key: str

    def description(self) -> dict:
        """The case as plain data (what the result store records).

        Returns
        -------
        dict
            label, coords, overrides, arguments, model_hash, key.
        """
        return {"index": self.index, "label": self.label, "coords": self.coords,
                "overrides": self.overrides, "arguments": self.arguments,
                "model_hash": self.model_hash, "key": self.key}


def grid_axes(grid: Mapping[str, Any] | None) -> list[Axis]:
    """The dimensions of a grid specification.

    Parameters
    ----------
    grid : mapping or None
        Path -> list of values, or path -> table label -> value.

    Returns
    -------
    list of Axis
        In the order given.
    """
    axes = []
    for path, spec in (grid or {}).items():
        split_path(path)
        where = f"grid.{path}"
        if isinstance(spec, Mapping):
            labels = tuple(str(k) for k in spec)
            values = tuple(to_plain(v, f"{where}.{k}") for k, v in spec.items())
        elif isinstance(spec, (Sequence, np.ndarray)) and not isinstance(spec, str):
            values = tuple(to_plain(v, f"{where}[{i}]") for i, v in enumerate(spec))
            labels = _labels(values)
        else:
            raise ModelError("must be a list of values or a table label -> value", where)
        if not values:
            raise ModelError("needs at least one value", where)
        if len(set(labels)) != len(labels):
            raise ModelError("the values (or labels) must differ from each other", where)
        axes.append(Axis(path, values, labels))
    return axes


def _labels(values: tuple) -> tuple:
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return values
    if all(isinstance(v, str) for v in values):
        return values
    texts = [json.dumps(v, separators=(",", ":")) for v in values]
    return tuple(t if len(t) <= 32 else f"#{i}" for i, t in enumerate(texts))


def explicit_cases(cases) -> list[tuple[str, dict]]:
    """(label, overrides) of explicit cases.

    Parameters
    ----------
    cases : sequence of mapping, or mapping of label to mapping, or None
        Each case a table path -> value, with an optional ``label``.

    Returns
    -------
    list of (str, dict)
        Unique labels and the plain overrides.
    """
    if cases is None:
        return []
    items = list(cases.items()) if isinstance(cases, Mapping) else [
        (None, c) for c in cases]
    out, seen = [], set()
    for i, (label, case) in enumerate(items):
        where = f"cases[{i}]"
        if not isinstance(case, Mapping):
            raise ModelError("must be a table of path -> value", where)
        case = dict(case)
        given = case.pop(_LABEL, None)
        overrides = {}
        for path, value in case.items():
            split_path(path)
            overrides[path] = to_plain(value, f"{where}.{path}")
        label = label if label is not None else given
        label = str(label) if label is not None else (_short(overrides) or f"case {i + 1}")
        if label in seen:
            raise ModelError(f"the label {label!r} is used twice", f"{where}.label")
        seen.add(label)
        out.append((label, overrides))
    return out


def _short(overrides: dict) -> str:
    text = ", ".join(f"{p}={json.dumps(v, separators=(',', ':'))}" for p, v in overrides.items())
    return text if len(text) <= 60 else ""


def build_cases(entry, base_doc: dict, axes: list[Axis], explicit: list[tuple[str, dict]],
                arguments: dict) -> list[Case]:
    """Every case of a study: explicit cases x grid points.

    Parameters
    ----------
    entry : AnalysisEntry
        The analysis.
    base_doc : dict
        Base model-file dict.
    axes : list of Axis
        Grid dimensions.
    explicit : list of (str, dict)
        Explicit cases (empty: the grid alone).
    arguments : dict
        The study's plain analysis arguments.

    Returns
    -------
    list of Case
        In order: explicit case outermost, then the grid in row-major order.
    """
    entry.check_arguments(arguments)
    out = []
    points = list(itertools.product(*[range(len(a.values)) for a in axes]))
    for label, fixed in (explicit or [(None, {})]):
        for point in points:
            overrides, coords = dict(fixed), {}
            if label is not None:
                coords[CASE_DIM] = label
            for axis, j in zip(axes, point):
                if axis.path in overrides:
                    raise ModelError(f"set by the grid and by the case {label!r}", axis.path)
                overrides[axis.path] = axis.values[j]
                coords[axis.path] = axis.labels[j]
            out.append(_case(entry, base_doc, len(out), label, coords, overrides, arguments))
    return out


def _case(entry, base_doc, index, label, coords, overrides, arguments) -> Case:
    model = {p: v for p, v in overrides.items() if not p.startswith(ANALYSIS_PREFIX)}
    args = copy.deepcopy(arguments)
    for path, value in overrides.items():
        if path.startswith(ANALYSIS_PREFIX):
            try:  # analysis.<argument> or a path into a table argument (analysis.damping.mesh)
                set_path(args, path[len(ANALYSIS_PREFIX):], value)
            except ModelError as exc:
                raise ModelError(exc.reason, path) from None
    entry.check_arguments(args)
    doc = apply_overrides(base_doc, model)
    model_hash = digest(doc)
    key = digest({"analysis": entry.name, "model": model_hash, "arguments": args,
                  **inputs_beyond_the_model(doc)})
    text = ", ".join(f"{k}={v}" for k, v in coords.items() if k != CASE_DIM)
    name = label if not text else (f"{label}, {text}" if label else text)
    return Case(index, name or "base", coords, model, args, model_hash, key)


def inputs_beyond_the_model(doc: Mapping[str, Any]) -> dict:
    """What a case's result depends on besides its model dict and arguments.

    A case key covers them, so that a study rerun after an upgrade of
    drivetrain_mbs, or after the housing file was re-reduced under the same
    name, computes its cases again instead of reusing old results.

    Parameters
    ----------
    doc : dict
        The case's model-file dict.

    Returns
    -------
    dict
        ``library`` (the drivetrain_mbs version) and, with a housing model,
        ``housing_file`` (SHA-256 prefix of the file's bytes, or ``"missing"``
        when it cannot be found: the case then fails and says why).
    """
    out = {"library": __version__}
    reference = doc.get("housing_model")
    if reference is not None:
        try:
            out["housing_file"] = file_digest(resolve(reference))
        except (ModelError, OSError):
            out["housing_file"] = "missing"
    return out
