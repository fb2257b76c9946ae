"""Reading and writing Universal Files through pyuff: datasets 58 (functions), 15 (nodes)
and 55 (data at nodes), with file errors turned into `ModelError` naming the file."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from types import ModuleType

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.version import __version__

from ..errors import ModelError

EXACT_TAG = "drivetrain_mbs abscissa"
"""Start of the ID line that carries the exact abscissa start and step: the standard
header stores them with six digits only (format E13.5)."""

SPEC_DATA_TYPES = {"m": 8, "m/s": 11, "m/s^2": 12, "N": 13, "N m": 13}
"""UFF 58 specific data types of the units the library writes (record 9, field 1)."""


def import_pyuff() -> ModuleType:
    """The pyuff module, or a `ModelError` saying which extra to install.

    Returns
    -------
    module
        pyuff.
    """
    try:
        import pyuff  # local: optional extra [exchange], only needed for Universal Files
    except ImportError:
        raise ModelError("Universal Files need pyuff: pip install 'drivetrain_mbs[exchange]'",
                         "pyuff") from None
    return pyuff


def read_sets(path: str | Path) -> list[dict]:
    """Every dataset of a Universal File (each with its position in the file as
    ``"index"``, for error messages).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    list of dict
        pyuff's dataset dictionaries, in file order.
    """
    pyuff = import_pyuff()
    path = Path(path)
    if not path.is_file():
        raise ModelError("no such file", str(path))
    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as exc:  # pyuff raises bare Exceptions on malformed files
        raise ModelError(f"not a readable Universal File ({exc})", str(path)) from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    sets = [dict(s, index=k) for k, s in enumerate(sets)]
    _check_units(sets, path)
    return sets


def _check_units(sets: list[dict], path: Path) -> None:
    """Refuse files whose units dataset (164) is not SI: values are read as SI."""
    for s in sets:
        if s.get("type") == 164 and int(s.get("units_code", 1)) != 1:
            raise ModelError(f"units {str(s.get('units_description', '')).strip()!r} (code "
                             f"{s['units_code']}); only SI files (code 1) are read",
                             f"{path}:dataset 164.units_code")


def write_sets(path: str | Path, sets: list[dict], *, description: str) -> None:
    """Write datasets to a Universal File atomically (ASCII, double precision), after a
    header (dataset 151: program, description, date) and the units (164: SI).

    Parameters
    ----------
    path : str or Path
        Target file; replaced as a whole.
    sets : list of dict
        pyuff dataset dictionaries.
    description : str
        What the file holds (dataset 151, at most 80 characters).
    """
    pyuff = import_pyuff()
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder) / "out.uff"
        pyuff.UFF(str(tmp)).write_sets(header_sets(description) + list(sets), mode="overwrite")
        atomic_write(path, tmp.read_bytes())


def header_sets(description: str) -> list[dict]:
    """Datasets 151 (header) and 164 (units: SI, factors 1) of the files the library writes.

    Parameters
    ----------
    description : str
        What the file holds.

    Returns
    -------
    list of dict
        The two datasets.
    """
    day, clock = time.strftime("%d-%b-%y"), time.strftime("%H:%M:%S")
    header = dict(type=151, model_name="drivetrain_mbs", description=description[:80],
                  db_app="drivetrain_mbs", date_db_created=day, time_db_created=clock,
                  version_db1=0, version_db2=0, file_type=0, date_db_saved=day,
                  time_db_saved=clock, program=f"drivetrain_mbs {__version__}"[:80],
                  date_db_written=day, time_db_written=clock)
    units = dict(type=164, units_code=1, units_description="SI", temp_mode=2, length=1.0,
                 force=1.0, temp=1.0, temp_offset=273.15)
    return [header, units]


def function_set(name: str, unit: str, data: np.ndarray, abscissa: np.ndarray, *,
                 func_type: int, node: int, direction: int, entity: str,
                 abscissa_label: str, abscissa_unit: str, note: str = "",
                 reference: tuple[int, int, str] = (0, 0, "NONE")) -> dict:
    """A dataset 58 dictionary for one function (time signal, spectrum, FRF, sweep).

    Parameters
    ----------
    name : str
        Signal name, written to ID line 1 (at most 80 characters).
    unit : str
        Ordinate unit label (record 9).
    data : numpy.ndarray
        Ordinates, real or complex.
    abscissa : numpy.ndarray
        Abscissae; when uniform (1e-9 relative) written as even spacing with the exact
        start and step on ID line 5.
    func_type : int
        UFF function type (1 time response, 4 FRF, 0 general).
    node, direction : int
        Response node and direction (0 scalar, 1..3 x..z, 4..6 rotations).
    entity : str
        Response entity name (at most 10 characters).
    abscissa_label, abscissa_unit : str
        Abscissa axis label and unit (record 8).
    note : str, optional
        ID line 2 (e.g. the source of a harmonic amplitude).
    reference : tuple of (int, int, str), optional
        Reference node, direction and entity (FRFs).

    Returns
    -------
    dict
        The dataset.
    """
    x = np.asarray(abscissa, dtype=float)
    even = is_uniform(x)
    exact = f"{EXACT_TAG} {float(x[0])!r} {float(x[1] - x[0])!r}" if even else ""
    out = dict(type=58, binary=0, func_type=func_type, func_id=1, ver_num=0, load_case_id=0,
               id1=name[:80], id2=note[:80], id3="", id4=unit[:80], id5=exact,
               rsp_ent_name=entity[:10] or "NONE", rsp_node=node, rsp_dir=direction,
               ref_ent_name=reference[2][:10], ref_node=reference[0], ref_dir=reference[1],
               ord_data_type=6 if np.iscomplexobj(data) else 4, abscissa_spacing=int(even),
               abscissa_min=float(x[0]), abscissa_inc=float(x[1] - x[0]) if even else 0.0,
               z_axis_value=0.0, data=np.asarray(data), x=x, byte_ordering=1, n_bytes=0)
    out.update(_axis("abscissa", 17 if abscissa_unit == "s" else 0, abscissa_label,
                     abscissa_unit))
    out.update(_axis("ordinate", SPEC_DATA_TYPES.get(unit, 0), name[:20], unit))
    out.update(_axis("orddenom", 0, "", ""))
    out.update(_axis("z_axis", 0, "", ""), z_axis_axis_lab="", z_axis_axis_units_lab="")
    return out


def _axis(prefix: str, data_type: int, label: str, unit: str) -> dict:
    """Records 8-11 of dataset 58: data type, unit exponents, label and unit."""
    labels = ({"z_axis_axis_lab": label[:20], "z_axis_axis_units_lab": unit[:20]}
              if prefix == "z_axis" else
              {f"{prefix}_axis_lab": label[:20], f"{prefix}_axis_units_lab": unit[:20]})
    return {f"{prefix}_spec_data_type": data_type, f"{prefix}_len_unit_exp": 0,
            f"{prefix}_force_unit_exp": 0, f"{prefix}_temp_unit_exp": 0, **labels}


def abscissa_of(dataset: dict) -> np.ndarray:
    """Abscissae of a dataset 58, exact when the file carries `EXACT_TAG`.

    Parameters
    ----------
    dataset : dict
        A pyuff dataset 58.

    Returns
    -------
    numpy.ndarray
        The abscissae (the dataset's abscissa unit).
    """
    x = np.asarray(dataset["x"], dtype=float)
    words = str(dataset.get("id5", "")).split()
    if str(dataset.get("id5", "")).startswith(EXACT_TAG) and len(words) == 4:
        start, step = float(words[2]), float(words[3])
        return start + step * np.arange(len(x))
    return x


def is_uniform(x: np.ndarray) -> bool:
    """Whether abscissae are increasing and evenly spaced (to 1e-9 of the step).

    Parameters
    ----------
    x : numpy.ndarray
        Abscissae (any unit), at least two.

    Returns
    -------
    bool
        True if evenly spaced.
    """
    if len(x) < 2:
        raise ModelError("a function needs at least two abscissae", "abscissa")
    d = np.diff(x)
    return bool(np.all(np.abs(d - d[0]) <= 1e-9 * abs(d[0])) and d[0] > 0)
