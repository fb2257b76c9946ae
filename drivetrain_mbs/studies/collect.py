"""Collecting a study's stored cases into one labelled dataset and a case table.

The labelled structure is `xarray.Dataset`: results of different cases are
aligned on their own coordinates (an outer join: a case with fewer modes is
padded with NaN) and the study's dimensions (explicit cases, grid paths) are
unstacked from the case list, so ``ds["dynamic_factor"].sel({"analysis.torque":
320.0, "mesh": "G1-G2"})`` reads as it says. Writing an own labelled structure
would repeat xarray's alignment, selection and table export; xarray (with
pandas) is the one added dependency for it.
"""

from __future__ import annotations

import numpy as np

from drivetrain_base.version import __version__

_STACK = "_case"


def finished(study) -> list:
    """(case, metadata, Arrays) of every finished case, in case order.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of tuple
        One entry per finished case.
    """
    out = []
    for case in study.cases:
        if study.store.status(case.key) == "done":
            meta, arrays = study.store.read(case.key)
            out.append((case, meta, arrays))
    return out


def collect(study):
    """Every finished case's arrays over the study's dimensions.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    xarray.Dataset
        Result variables (NaN where a case is not finished), a ``status``
        variable over the study's dims, attrs ``analysis``, ``study``,
        ``library_version``.
    """
    import xarray as xr
    done = finished(study)
    parts = [arrays.to_dataset().expand_dims({_STACK: [case.index]}) for case, _, arrays in done]
    if parts:
        ds = xr.concat(parts, dim=_STACK, join="outer", coords="different", compat="equals",
                       combine_attrs="override", data_vars="all")
    else:
        ds = xr.Dataset(coords={_STACK: np.array([], dtype=int)})
    ds = ds.reindex({_STACK: [c.index for c in study.cases]})
    ds["status"] = (_STACK, np.array([study.store.status(c.key) for c in study.cases]))
    ds = _unstack(ds, study)
    ds.attrs.update(analysis=study.entry.name, study=study.name, library_version=__version__)
    return ds


def _unstack(ds, study):
    """Replace the flat case index by the study's dimensions."""
    dims = study.dims
    labels = {d: [c.coords[d] for c in study.cases] for d in dims}
    if not dims:
        return ds.squeeze(_STACK, drop=True)
    ds = ds.assign_coords({d: (_STACK, np.array(v)) for d, v in labels.items()})
    if len(dims) == 1:
        ds = ds.swap_dims({_STACK: dims[0]}).drop_vars(_STACK)
    else:
        ds = ds.drop_vars(_STACK).set_index({_STACK: list(dims)}).unstack(_STACK)
    order = {d: list(dict.fromkeys(v)) for d, v in labels.items()}
    return ds.reindex(order).transpose(*dims, ...)


def table_variables(study) -> list[str]:
    """Variables the analysis marks for tables, over the finished cases.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    list of str
        Names, in first-seen order.
    """
    names: dict[str, None] = {}
    for case in study.cases:
        if study.store.status(case.key) == "done":
            names.update(dict.fromkeys(study.store.read_meta(case.key)["layout"].get("table", ())))
    return list(names)


def case_table(study):
    """One row per case: index, label, study coordinates, status, time, error.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    pandas.DataFrame
        Indexed by case number.
    """
    import pandas as pd
    rows = []
    for case in study.cases:
        status = study.store.status(case.key)
        row = {"index": case.index, "label": case.label, **{d: case.coords[d] for d in study.dims},
               "status": status, "key": case.key, "model_hash": case.model_hash}
        if status == "done":
            meta = study.store.read_meta(case.key)
        elif status == "failed":
            meta = study.store.read_failure(case.key)
        elif status == "damaged":  # the reading error of the unreadable file
            meta = {"message": study.store.damage(study.store.done_path(case.key))
                    or study.store.damage(study.store.failed_path(case.key))}
        else:
            meta = {}
        row.update({k: meta.get(k) for k in ("seconds", "cpu_seconds", "library_version",
                                              "host", "error_type", "path", "message")})
        rows.append(row)
    return pd.DataFrame(rows).set_index("index")
