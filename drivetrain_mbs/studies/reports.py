"""Analysis-specific outputs of a study, beyond the generic tables and figures.

``damping_study``: a study that spreads the damping article's torques over
its cases (grid ``analysis.torques``) is put back together as one
`DampingStudy`, whose Table 6 analogue and figures are written exactly as
``drivetrain-mbs run damping-study`` writes them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analyses.damping_study import DampingStudy
from .figures import save_figure as _save

_OWN = ("damping", "mesh", "speed")


def damping_study_of(ds, seconds: float = 0.0):
    """The `DampingStudy` of collected damping-study results over one torque dimension.

    Parameters
    ----------
    ds : xarray.Dataset
        Collected results of a ``damping_study`` study.
    seconds : float, optional
        Computing time to record (s).

    Returns
    -------
    DampingStudy or None
        None unless the dynamic factor has exactly one dimension besides
        damping, mesh and speed (the torque, as the analysis's own ``torque``
        or as the study's grid dimension), with at least one finished torque.
    """
    df = ds["dynamic_factor"]
    extra = [d for d in df.dims if d not in _OWN]
    if len(extra) != 1 or df[extra[0]].dtype.kind not in "iuf":
        return None
    torque = extra[0]
    done = ds.dropna(torque, how="all", subset=["dynamic_factor"])
    if done.sizes[torque] == 0:
        return None

    def values(name, *dims):
        return done[name].transpose(torque, *dims).values

    zero = dict.fromkeys(z for text in values("zero_sources") for z in str(text).split("; ") if z)
    return DampingStudy(np.asarray(done[torque].values, dtype=float),
                        np.asarray(ds["speed"].values, dtype=float),
                        [str(c) for c in ds["damping"].values], [str(m) for m in ds["mesh"].values],
                        values("dynamic_factor", *_OWN), float(seconds),
                        values("max_dynamic_factor", "damping", "mesh"),
                        values("peak_speed", "damping", "mesh"),
                        values("peak_converged", "damping", "mesh") > 0.5,
                        values("refinement_evaluations", "damping").astype(int),
                        values("undamped_baseline", "mesh"),
                        values("n_modes").astype(int), str(values("input_boundary")[0]),
                        tuple(zero), float(values("tolerance")[0]))


def damping_report(study, ds, folder: Path) -> list[Path]:
    """Table 6 analogue (CSV, Markdown) and the article's figures of a damping study.

    Parameters
    ----------
    study : Study
        The study (its base model's operating torque picks the table's torque).
    ds : xarray.Dataset
        Its collected results.
    folder : Path
        Target folder.

    Returns
    -------
    list of Path
        Files written (none when the results do not form one damping study).
    """
    table = study.table()
    result = damping_study_of(ds, float(np.nansum(table["seconds"].astype(float))))
    if result is None:
        return []
    operating = study.base_model.get("operating") or {}
    nominal = operating.get("input_torque", float(result.torques[-1]))
    out = [folder / "damping_table.csv", folder / "damping_table.md"]
    result.to_csv(out[0], nominal)
    out[1].write_text(result.to_markdown(nominal), encoding="utf-8")
    groups = dict.fromkeys(c.split(" ")[0] for c in result.cases[1:])
    for group in groups:
        if group != "combined":
            out.append(_save(result.plot_measure(group), folder / f"damping_measure_{group}.png"))
        out.append(_save(result.plot_cases(nominal, group), folder / f"dynamic_factor_{group}.png"))
    return out
