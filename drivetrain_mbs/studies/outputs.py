"""A study's tables (CSV) and figures (PNG) in one folder.

- ``cases.csv``: one row per case (label, study coordinates, status, time,
  library version, error type, key path and message of failures);
- ``<dims>.csv``: the variables the analysis marks for tables, in long form
  (one row per value, a column per dimension and coordinate), one table per
  set of dimensions (``mesh_speed.csv``: the dynamic factor over mesh and
  speed for every case);
- ``<variable>.png``: curves of the variables over speed and trends of the
  per-case quantities against the first numeric study dimension (see
  `drivetrain_mbs.studies.figures`);
- whatever the analysis's own report adds (``damping_study``: the Table 6
  analogue and the damping article's figures).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .collect import table_variables
from .figures import curve_figure, save_figure, trend_figure


def write_tables(study, ds, folder: Path) -> list[Path]:
    """Write ``cases.csv`` and the long-form CSV tables of the table variables.

    Variables over the same dimensions share one table, named after those
    dimensions besides the study's (``mesh.csv``, ``mode.csv``,
    ``mesh_speed.csv``; ``summary.csv`` for per-case scalars).

    Parameters
    ----------
    study : Study
        The study.
    ds : xarray.Dataset
        Its collected results.
    folder : Path
        Target folder.

    Returns
    -------
    list of Path
        Files written.
    """
    out = [folder / "cases.csv"]
    study.table().to_csv(out[0])
    groups: dict[tuple, list[str]] = {}
    for name in table_variables(study):
        groups.setdefault(tuple(d for d in ds[name].dims if d not in study.dims), []).append(name)
    for own, names in groups.items():
        sub = ds[names]
        for name in names:  # complex values as two real columns
            if np.iscomplexobj(sub[name].values):
                sub = sub.assign({f"{name}_real": sub[name].real, f"{name}_imag": sub[name].imag})
                sub = sub.drop_vars(name)
        path = folder / f"{'_'.join(own) or 'summary'}.csv"
        sub.to_dataframe().to_csv(path)
        out.append(path)
    return out


def write_figures(study, ds, folder: Path) -> list[Path]:
    """Write the generic figures of the table variables.

    Parameters
    ----------
    study : Study
        The study.
    ds : xarray.Dataset
        Its collected results.
    folder : Path
        Target folder.

    Returns
    -------
    list of Path
        Files written.
    """
    out = []
    for name in table_variables(study):
        da = ds[name]
        if da.dtype.kind not in "biuf" or np.all(np.isnan(da.values)):
            continue
        fig = curve_figure(da, study.dims) if "speed" in da.dims else trend_figure(da, study.dims)
        if fig is None:
            continue
        out.append(save_figure(fig, folder / f"{name}.png"))
    return out


def write_outputs(study, folder: Path) -> list[Path]:
    """Tables, figures and the analysis's own report of a study.

    Parameters
    ----------
    study : Study
        The study.
    folder : Path
        Target folder (created when missing).

    Returns
    -------
    list of Path
        Files written.
    """
    folder.mkdir(parents=True, exist_ok=True)
    ds = study.results()
    out = write_tables(study, ds, folder) + write_figures(study, ds, folder)
    if study.entry.report is not None and (ds["status"] == "done").any():
        out += study.entry.report(study, ds, folder)
    return out
