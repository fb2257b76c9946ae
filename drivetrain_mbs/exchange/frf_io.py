"""Frequency response functions in and out: `FrequencyFunctions` <-> UFF 58 (function
type 4), each FRF named by its response and its reference channel."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ModelError
from .uff_files import abscissa_of, function_set, read_sets, write_sets


@dataclass(frozen=True)
class FrequencyFunctions:
    """Complex functions of frequency (FRFs) of some response/reference pairs.

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequencies (Hz), shared by every function.
    values : dict
        Response name -> complex values, one per frequency.
    units : dict
        Response name -> unit of the function (e.g. ``"m/s^2/N"``).
    references : dict
        Response name -> name of the reference (excitation) channel.
    """

    frequency: np.ndarray
    values: dict
    units: dict
    references: dict

    def __post_init__(self):
        for name, v in self.values.items():
            if np.shape(v) != np.shape(self.frequency):
                raise ModelError(f"{np.shape(v)} values for {len(self.frequency)} frequencies",
                                 f"values.{name}")


def write_frf_uff(path: str | Path, frf: FrequencyFunctions) -> None:
    """Write FRFs as UFF 58 datasets of function type 4 (ID line 1 response, line 3
    reference, ordinate unit, exact frequency grid on ID line 5).

    Parameters
    ----------
    path : str or Path
        Target file, replaced atomically.
    frf : FrequencyFunctions
        The functions.
    """
    names = {}
    sets = []
    for name, values in frf.values.items():
        ref = str(frf.references.get(name, ""))
        node = names.setdefault(name.split(".")[0], len(names) + 1)
        ref_node = names.setdefault(ref.split(".")[0], len(names) + 1) if ref else 0
        s = function_set(name, frf.units.get(name, ""), np.asarray(values, dtype=complex),
                         frf.frequency, func_type=4, node=node, direction=0,
                         entity=name.split(".")[0], abscissa_label="frequency",
                         abscissa_unit="Hz", reference=(ref_node, 0, ref.split(".")[0] or "NONE"))
        sets.append(dict(s, id3=ref[:80]))
    write_sets(path, sets, description="frequency response functions")


def read_frf_uff(path: str | Path, *,
                 channel_map: Mapping[str, str] | None = None) -> FrequencyFunctions:
    """Read the FRFs (UFF 58, function type 4) of a file.

    Parameters
    ----------
    path : str or Path
        The file.
    channel_map : mapping of str to str, optional
        Response channel (ID line 1, or ``"<node>:<direction>"``) -> model signal name;
        when given only mapped FRFs are kept.

    Returns
    -------
    FrequencyFunctions
        The FRFs on the frequency grid of the first.
    """
    sets = [s for s in read_sets(path) if s.get("type") == 58 and s.get("func_type") == 4]
    if not sets:
        raise ModelError("no FRF dataset (58, function type 4)", f"{path}:func_type")
    frequency = abscissa_of(sets[0])
    values, units, refs = {}, {}, {}
    for s in sets:
        label = str(s.get("id1", "")).strip() or f"{s.get('rsp_node')}:{s.get('rsp_dir')}"
        name = label if channel_map is None else channel_map.get(
            label, channel_map.get(f"{s.get('rsp_node')}:{s.get('rsp_dir')}"))
        if name is None:
            continue
        if len(s["data"]) != len(frequency) or not np.allclose(abscissa_of(s), frequency,
                                                                rtol=1e-9):
            raise ModelError(f"FRF {name!r} is on another frequency grid",
                             f"{path}:datasets[{s['index']}].x")
        values[name] = np.asarray(s["data"], dtype=complex)
        units[name] = str(s.get("ordinate_axis_units_lab", "")).strip()
        refs[name] = str(s.get("id3", "")).strip() or f"{s.get('ref_node')}:{s.get('ref_dir')}"
    if not values:
        raise ModelError("no FRF of the file is in the channel map", f"{path}:channel_map")
    return FrequencyFunctions(frequency, values, units, refs)
