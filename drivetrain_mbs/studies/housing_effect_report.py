"""The map of a ``housing_effect`` study: where the housing raises or lowers each signal group.

`housing_effect_map` flattens the collected group changes (every study dimension,
speed, mesh and engine scale) into one long table; `housing_effect_report` writes
it as ``housing_effect_map.csv``, a summary ``housing_effect_map.md`` (per compared
coupling and group: range of the change, share of the map above 0 and above
+50 %, the point of the largest rise) and maps
``housing_effect_map_<coupling>_<x>_<y>.png`` of the mean RMS change of each group
over the parameter pairs of `PAIRS`, the others held at 1 (scales) and at the base
model's input speed.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from ..plotting.housing_effect_plots import GROUP_LABELS, plot_change_map
from .figures import path_label, save_figure

if TYPE_CHECKING:
    import xarray as xr
    from .study import Study

VARIABLES = ("group_rms_change", "group_max_change", "group_largest_rms_change",
             "group_largest_max_change")
"""Group changes in the map (mean over the group's signals, or its largest) (%)."""
OWN = ("compared", "group", "speed", "mesh_scale", "engine_scale")


def housing_effect_map(ds: xr.Dataset) -> tuple[list[str], list[list]]:
    """The study's group changes as one long table.

    Parameters
    ----------
    ds : xarray.Dataset
        Collected results of a ``housing_effect`` study.

    Returns
    -------
    tuple of (list of str, list of list)
        Header and rows: study coordinates, compared coupling, group, speed (rpm),
        mesh scale, engine scale, then the four `VARIABLES` (%).
    """
    study = [d for d in ds[VARIABLES[0]].dims if d not in OWN]
    table = ds[list(VARIABLES)].to_dataframe().reset_index()
    table["speed_rpm"] = table["speed"] * 30.0 / np.pi
    header = study + ["compared", "group", "speed_rpm", "mesh_scale", "engine_scale",
                      *VARIABLES]
    rows = table[header].dropna(subset=list(VARIABLES), how="all").values.tolist()
    return header, rows


def housing_effect_report(study: Study, ds: xr.Dataset, folder: str | Path) -> list[Path]:
    """Write the map table, its summary and the map figures of a housing-effect study.

    Parameters
    ----------
    study : Study
        The study (its base model's input speed is the speed held in the maps).
    ds : xarray.Dataset
        Its collected results.
    folder : str or Path
        Output folder.

    Returns
    -------
    list of Path
        The files written.
    """
    folder = Path(folder)
    header, rows = housing_effect_map(ds)
    written = [_write_csv(folder / "housing_effect_map.csv", header, rows)]
    text = _summary(header, rows)
    atomic_write(folder / "housing_effect_map.md", text.encode())
    written.append(folder / "housing_effect_map.md")
    speed = study.base_model.get("operating", {}).get("input_speed")
    for coupling in ds["compared"].values:
        for name, figure in _map_figures(ds, str(coupling), speed):
            written.append(save_figure(figure, folder / f"housing_effect_map_{coupling}_{name}.png"))
    return written


def _write_csv(path: Path, header: list[str], rows: list[list]) -> Path:
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(header)
    writer.writerows([[f"{v:.6g}" if isinstance(v, float) else v for v in r] for r in rows])
    atomic_write(path, buffer.getvalue().encode())
    return path


def _summary(header: list[str], rows: list[list]) -> str:
    """Per coupling and group: range, share above 0 and +50 %, where the largest rise is."""
    col = {h: i for i, h in enumerate(header)}
    study = header[:col["compared"]]
    lines = ["| compared | group | statistic | min % | max % | share > 0 | share >= +50 % "
             "| largest rise at |", "|---|---|---|---|---|---|---|---|"]
    keys = sorted({(r[col["compared"]], r[col["group"]]) for r in rows})
    for coupling, group in keys:
        sel = [r for r in rows if r[col["compared"]] == coupling and r[col["group"]] == group]
        for var in VARIABLES:
            v = np.array([r[col[var]] for r in sel], dtype=float)
            v, sel_v = v[np.isfinite(v)], [r for r, ok in zip(sel, np.isfinite(v)) if ok]
            if not len(v):
                continue
            top = sel_v[int(np.argmax(v))]
            where = ", ".join(f"{h}={top[col[h]]:g}" for h in study + ["speed_rpm", "mesh_scale",
                                                                       "engine_scale"])
            lines.append(f"| {coupling} | {group} | {var} | {v.min():+.1f} | {v.max():+.1f} | "
                         f"{np.mean(v > 0):.0%} | {np.mean(v >= 50):.0%} | {where} |")
    return "\n".join(lines) + "\n"


PAIRS = (("analysis.housing_scale", "analysis.bearing_scale"), ("speed", "mesh_scale"),
         ("mesh_scale", "engine_scale"), ("speed", "analysis.housing_scale"))
"""Parameter pairs of the map figures (x, y), drawn where both vary in the study."""


def _map_figures(ds: xr.Dataset, coupling: str, speed: float | None) -> list:
    """Mean RMS change per group over each pair of `PAIRS` present, the rest held nominal."""
    import matplotlib.pyplot as plt
    change = ds["group_rms_change"].sel(compared=coupling)
    figures = []
    for pair in PAIRS:
        if not all(d in change.dims and change.sizes[d] > 1 for d in pair):
            continue
        held = {d: _nominal(change[d].values, speed if d == "speed" else 1.0)
                for d in change.dims if d not in pair and d != "group"}
        fig, axes = plt.subplots(1, len(GROUP_LABELS), figsize=(5.2 * len(GROUP_LABELS), 4.4),
                                 squeeze=False)
        fixed = ", ".join(f"{_label(d).split(' (')[0]} {_shown(d, v):g}"
                          for d, v in held.items())
        for ax, group in zip(axes[0], GROUP_LABELS):
            part = change.sel(group=group).sel(held).transpose(*pair[::-1])
            x, y = (_shown(d, np.asarray(part[d].values, dtype=float)) for d in pair)
            plot_change_map(part.values, x, y, _label(pair[0]), _label(pair[1]),
                            f"{GROUP_LABELS[group]}: {coupling} vs rigid, RMS", ax,
                            logx=_spread(x), logy=_spread(y))
        fig.suptitle(f"held: {fixed}", fontsize=9)
        fig.tight_layout()
        figures.append(("_".join(d.split(".")[-1] for d in pair), fig))
    return figures


def _shown(dim: str, value):
    """Speeds in rpm on the figures, everything else as stored."""
    return value * 30.0 / np.pi if dim == "speed" else value


def _nominal(values: np.ndarray, target: float | None):
    """The value nearest the target (1 for scales, the model's speed), else the middle one."""
    values = np.asarray(values)
    if values.dtype.kind not in "iuf" or target is None:
        return values[len(values) // 2]
    return values[int(np.argmin(np.abs(values - target)))]


def _spread(values: np.ndarray) -> bool:
    return bool(np.all(values > 0) and values.max() / values.min() >= 10.0)


def _label(dim: str) -> str:
    names = {"speed": "input speed (rpm)", "mesh_scale": "mesh excitation scale",
             "engine_scale": "engine excitation scale",
             "analysis.housing_scale": "housing stiffness scale",
             "analysis.bearing_scale": "bearing stiffness scale"}
    return names.get(dim, path_label(dim))
