"""Interactive figures (plotly) of arrays a result or a study hands over.

The HTML study report (`drivetrain_mbs.studies.html_report`) draws with
these builders; they take plain arrays and labels, never a result object,
and return ``plotly.graph_objects.Figure`` objects. plotly is the optional
``report`` extra, imported lazily so the rest of the plotting layer works
without it.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType
from typing import Any, Literal

import numpy as np

from drivetrain_base.errors import ModelError

LineMode = Literal["lines", "markers", "lines+markers"]
"""How the samples of one line are drawn."""


def plotly_module() -> ModuleType:
    """The ``plotly.graph_objects`` module, or a ModelError naming the extra.

    Returns
    -------
    module
        ``plotly.graph_objects``.
    """
    try:
        import plotly.graph_objects as go  # lazy: an optional extra
    except ImportError:
        raise ModelError("needs plotly: pip install 'drivetrain_mbs[report]'",
                         "report") from None
    return go


def line_panels(x: np.ndarray, panels: Sequence[tuple[str, Sequence[tuple[str, np.ndarray]]]],
                *, title: str, x_label: str, y_label: str, mode: LineMode = "lines",
                x_text: Sequence[str] | None = None) -> Any:
    """Lines over a common x, one subplot per panel, the same legend for all.

    Parameters
    ----------
    x : numpy.ndarray
        Abscissa of every line (n,).
    panels : sequence of (str, sequence of (str, numpy.ndarray))
        Panel title -> lines (legend label, values (n,)); NaN samples are gaps.
    title : str
        Figure title.
    x_label : str
        Label of the x axis (with its unit).
    y_label : str
        Label of the y axes (with its unit).
    mode : {"lines", "markers", "lines+markers"}, optional
        How samples are drawn.
    x_text : sequence of str, optional
        Tick labels when x is a category index (one per sample).

    Returns
    -------
    plotly.graph_objects.Figure
        The figure; a ModelError when there is no panel or a line's length differs from x.
    """
    go = plotly_module()
    from plotly.subplots import make_subplots  # lazy: an optional extra
    if not panels:
        raise ModelError("no panel to draw", "panels")
    x = np.asarray(x)
    fig = make_subplots(rows=len(panels), cols=1, shared_xaxes=True,
                        subplot_titles=[p for p, _ in panels], vertical_spacing=0.08)
    for row, (_, lines) in enumerate(panels, start=1):
        for i, (label, values) in enumerate(lines):
            values = np.asarray(values, dtype=float)
            if values.shape != x.shape:
                raise ModelError(f"{values.shape} values for {x.shape} abscissae",
                                 f"panels.{label}")
            fig.add_trace(go.Scatter(x=x.tolist(), y=_gaps(values), mode=mode, name=label or title,
                                     legendgroup=label, showlegend=row == 1,
                                     line={"width": 1.5}, marker={"size": 5},
                                     hovertemplate=f"{label}<br>%{{x}}: %{{y:.5g}}<extra></extra>"),
                          row=row, col=1)
        fig.update_yaxes(title_text=y_label, row=row, col=1)
    fig.update_xaxes(title_text=x_label, row=len(panels), col=1)
    if x_text is not None:
        fig.update_xaxes(tickmode="array", tickvals=x.tolist(), ticktext=list(x_text))
    fig.update_layout(title=title, height=260 + 220 * len(panels), template="plotly_white",
                      margin={"l": 70, "r": 20, "t": 70, "b": 50})
    return fig


def _gaps(values: np.ndarray) -> list:
    """Values as a list with None where they are not finite (plotly's gaps)."""
    return [float(v) if np.isfinite(v) else None for v in values]
