"""A study's results as one self-contained HTML page (plotly figures, tables, metadata).

``drivetrain-mbs study STUDY.toml --report`` (or `write_html_report`) writes
``report.html``: plotly.js is inlined (the page needs no network and no
Python), then the study's metadata (model, analysis, grid, arguments,
versions, date, case states), how the numbers were computed (the analysis's
own notes and a caption per figure), the case table, the analysis's own table
(``damping_study``: the Table 6 analogue) and one interactive figure per
table variable: curves over speed and trends against the first numeric study
dimension, the same panels and lines as the PNG figures
(`drivetrain_mbs.studies.figures.panel_lines`).

Each figure is a ``<div class="dm-figure" data-figure=NAME>``; when the page
has loaded, ``<body data-layout=...>`` holds the page height and each
figure's box (CSS pixels), so an automated check can find the figures on a
screenshot (tests/test_html_report.py does so in headless Chromium).
"""

from __future__ import annotations

import datetime as _dt
import html
import json
import platform
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.version import __version__
from ..analyses.damping_study import DampingStudy
from ..plotting.interactive import line_panels, plotly_module
from .collect import table_variables
from .figures import panel_lines
from .reports import damping_study_of

if TYPE_CHECKING:
    import xarray as xr
    from .study import Study

REPORT_SCHEMA = 1
"""Version of the page's layout (``<meta name="drivetrain-mbs-report-schema">``)."""

_VERSIONS = ("exudyn", "numpy", "scipy", "xarray", "plotly")
_DAMPING_HEAD = ("damping", "gear pair", "undamped (article grid)", "damped (resolved)",
                 "damped (grid only)", "peak speed (rpm)", "absolute reduction", "reduction %")


def write_html_report(study: Study, path: str | Path) -> Path:
    """Write the study's HTML report (atomically).

    Parameters
    ----------
    study : Study
        The study (its store holds the cases; unfinished cases show as such).
    path : str or Path
        Target file; its folder is created when missing.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, report_html(study).encode("utf-8"))
    return path


def report_html(study: Study) -> str:
    """The study's report as the text of one self-contained HTML page.

    Parameters
    ----------
    study : Study
        The study.

    Returns
    -------
    str
        The page.
    """
    ds = study.results()
    figures = report_figures(study, ds)
    body = [f"<h1>{_e(study.name)}</h1>", _section("Study", _kv_table(report_metadata(study, ds))),
            _section("How the numbers were computed", _list(computation_notes(study, ds))),
            _section("Cases", _case_table(study))]
    own = _analysis_table(study, ds)
    if own:
        body.append(_section(*own))
    body.append(_section("Figures", "\n".join(_figure_html(i, n, c, f)
                                              for i, (n, c, f) in enumerate(figures))))
    return _page(study.name, "\n".join(body))


def report_figures(study: Study, ds: xr.Dataset) -> list[tuple[str, str, object]]:
    """One plotly figure per numeric table variable, with its caption.

    Parameters
    ----------
    study : Study
        The study.
    ds : xarray.Dataset
        Its collected results.

    Returns
    -------
    list of (str, str, plotly.graph_objects.Figure)
        Variable name, caption (what is drawn and how), figure.
    """
    out = []
    for name in table_variables(study):
        da = ds[name]
        if da.dtype.kind not in "biuf" or np.all(np.isnan(np.asarray(da.values, dtype=float))):
            continue
        made = _curve(da, study.dims) if "speed" in da.dims else _trend(da, study.dims)
        if made is not None:
            out.append((name, *made))
    return out


def _curve(da, dims):
    x = da["speed_rpm"].values if "speed_rpm" in da.coords else da["speed"].values
    x_label = "input speed (rpm)" if "speed_rpm" in da.coords else "speed"
    return _draw(da, dims, "speed", np.asarray(x, dtype=float), x_label, "lines", None)


def _trend(da, dims):
    study_dims = [d for d in dims if d in da.dims]
    if not study_dims:
        return None
    x_dim = next((d for d in study_dims if da[d].dtype.kind in "biuf"), study_dims[0])
    numeric = da[x_dim].dtype.kind in "biuf"
    x = np.asarray(da[x_dim].values, dtype=float) if numeric else np.arange(da.sizes[x_dim])
    text = None if numeric else [str(v) for v in da[x_dim].values]
    return _draw(da, dims, x_dim, x, x_dim, "lines+markers", text)


def _draw(da, dims, x_dim, x, x_label, mode, text):
    unit = da.attrs.get("units", "")
    panels = panel_lines(da, dims, x_dim)
    held = sorted({h for _, _, hs in panels for h in hs})
    line_dims = [d for d in da.dims if d != x_dim and d not in ("mesh", "bearing", "gear")]
    fig = line_panels(x, [(title, lines) for title, lines, _ in panels], title=str(da.name),
                      x_label=x_label, y_label=f"{da.name} ({unit})", mode=mode, x_text=text)
    caption = (f"{da.name} ({unit}) against {x_label}: {len(panels)} panel(s), one line per "
               f"{', '.join(line_dims) or 'case'}" + (f"; held: {'; '.join(held)}" if held else ""))
    return caption, fig


def report_metadata(study: Study, ds: xr.Dataset) -> dict[str, str]:
    """What was studied, with what, when: the report's first table.

    Parameters
    ----------
    study : Study
        The study.
    ds : xarray.Dataset
        Its collected results.

    Returns
    -------
    dict of str to str
        Label -> text.
    """
    status = study.status()
    seconds = np.nansum(study.table()["seconds"].astype(float))
    grid = "; ".join(f"{a.path}: {len(a.values)} values ({_short(a.labels)})" for a in study.axes)
    meta = {"study": study.name, "analysis": study.entry.name,
            "model": f"{study.base_model.get('name', '')}: "
                     f"{' '.join(str(study.base_model.get('description', '')).split())}",
            "grid": grid or "none", "explicit cases": str(len(study.explicit)),
            "arguments": "; ".join(f"{k} = {_short(v)}" for k, v in study.arguments.items())
                         or "defaults",
            "cases": f"{len(study.cases)}: {status['done']} done, {status['failed']} failed, "
                     f"{status['missing']} missing; {seconds:.1f} s of computing",
            "result store": str(study.store.root),
            "written": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "drivetrain_mbs": __version__, "python": platform.python_version()}
    meta.update({name: _version(name) for name in _VERSIONS})
    return meta


def computation_notes(study: Study, ds: xr.Dataset) -> list[str]:
    """How the report's numbers were computed, one sentence each.

    Parameters
    ----------
    study : Study
        The study.
    ds : xarray.Dataset
        Its collected results.

    Returns
    -------
    list of str
        The analysis's summary line and, where the analysis has its own
        result (``damping_study``), its ``describe()`` notes.
    """
    doc = (study.entry.function.__doc__ or "").strip().split("\n\n")[0]
    notes = [f"Each case runs {study.entry.name} ({' '.join(doc.split())}) on the base model "
             "with the case's overrides; results are collected over the study's dimensions "
             "(an unfinished case has no line over speed and a gap in trends)."]
    result = damping_study_of(ds) if study.entry.name == "damping_study" else None
    if isinstance(result, DampingStudy):
        notes += result.describe().splitlines()
    return notes


def _analysis_table(study, ds):
    """(title, HTML) of the analysis's own table, or None."""
    result = damping_study_of(ds) if study.entry.name == "damping_study" else None
    if result is None:
        return None
    nominal = (study.base_model.get("operating") or {}).get("input_torque",
                                                             float(result.torques[-1]))
    rows = result.table_rows(nominal)
    head = "".join(f"<th>{_e(h)}</th>" for h in _DAMPING_HEAD)
    cells = "".join("<tr>" + "".join(f"<td>{_e(v)}</td>" for v in row) + "</tr>" for row in rows)
    return (f"Table 6 analogue at {nominal:g} N m",
            f'<table class="data"><thead><tr>{head}</tr></thead><tbody>{cells}</tbody></table>')


def _case_table(study) -> str:
    """The case table as HTML, empty cells where a case has no value (not "None")."""
    table = study.table().drop(columns=["key", "model_hash"]).astype(object)
    return table.where(table.notna(), "").to_html(classes="data")


def _figure_html(index: int, name: str, caption: str, fig) -> str:
    div = f"dm-figure-{index}"
    spec = fig.to_json()
    return (f'<figure><div id="{div}" class="dm-figure" data-figure="{_e(name)}"></div>'
            f"<figcaption>{_e(caption)}</figcaption></figure>\n"
            f'<script type="application/json" id="{div}-spec">{_script_safe(spec)}</script>')


_STYLE = """body{font-family:sans-serif;margin:2em auto;max-width:1100px;color:#222}
table{border-collapse:collapse;font-size:13px;margin:.5em 0}td,th{border:1px solid #ccc;
padding:2px 6px;text-align:left}figure{margin:1.5em 0}figcaption{font-size:13px;color:#555}
.dm-figure{width:100%}"""

_RENDER = """(function(){
  const figs = Array.from(document.querySelectorAll('.dm-figure'));
  const done = figs.map(function(div){
    const spec = JSON.parse(document.getElementById(div.id + '-spec').textContent);
    return Plotly.newPlot(div, spec.data, spec.layout, {displaylogo: false, responsive: true});
  });
  Promise.all(done).then(function(){
    const boxes = figs.map(function(div){
      const r = div.getBoundingClientRect();
      return {figure: div.dataset.figure, x: r.left + window.scrollX, y: r.top + window.scrollY,
              width: r.width, height: r.height};
    });
    document.body.dataset.layout = JSON.stringify(
      {height: document.documentElement.scrollHeight, figures: boxes});
  });
})();"""


def _page(title: str, body: str) -> str:
    plotly_module()
    from plotly.offline import get_plotlyjs  # lazy: an optional extra
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f'<meta name="drivetrain-mbs-report-schema" content="{REPORT_SCHEMA}">'
            f"<title>{_e(title)}</title><style>{_STYLE}</style>"
            f"<script>{get_plotlyjs()}</script></head>\n<body>\n{body}\n"
            f"<script>{_RENDER}</script>\n</body></html>\n")


def _section(title: str, content: str) -> str:
    return f"<section><h2>{_e(title)}</h2>\n{content}\n</section>"


def _kv_table(rows: dict) -> str:
    cells = "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in rows.items())
    return f'<table class="meta">{cells}</table>'


def _list(items: list[str]) -> str:
    return "<ul>" + "".join(f"<li>{_e(item)}</li>" for item in items) + "</ul>"


def _e(value) -> str:
    return html.escape(str(value))


def _script_safe(text: str) -> str:
    """JSON text that cannot close its ``<script>`` element."""
    return text.replace("</", "<\\/")


def _short(value) -> str:
    """A value as short text: long lists as their count and range."""
    if isinstance(value, (list, tuple)) and len(value) > 6:
        numbers = [v for v in value if isinstance(v, (int, float))]
        if len(numbers) == len(value):
            return f"{len(value)} values, {min(numbers):.6g} .. {max(numbers):.6g}"
        return f"{len(value)} values: {', '.join(map(str, value[:3]))}, ..."
    if isinstance(value, (list, tuple)):
        return ", ".join(map(str, value))
    return json.dumps(value) if isinstance(value, dict) else str(value)


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"
