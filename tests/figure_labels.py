"""Readable axis labels: the checker used by the figure tests (tests/test_figures.py).

A label is readable when it names the quantity and ends with its unit in
parentheses, ``"input torque (N m)"``, or when it is one of the explicitly
unitless quantities below; internal names (``analysis.torques``,
``dynamic_factor``) and ``(-)`` are not readable.
"""

import re

UNITLESS = frozenset({
    "dynamic factor", "mode number", "static solution number",
    "damping measure: reduction of the peak dynamic factor", "load case", "signal", "damping case",
    "stiffness value (ISO 6336-1 method B)", "case", "mesh", "bearing",
    # the dimensionless study variables (drivetrain_mbs.studies.figures.QUANTITY_NAMES)
    "maximum dynamic factor (resolved)", "maximum dynamic factor on the grid",
    "undamped maximum dynamic factor (article grid)", "mesh energy share",
    "peak converged (1 = yes)", "evaluations of the peak refinement",
    "modes of the modal basis", "refinement tolerance",
    # factors on the nominal model (drivetrain_mbs.analyses.housing_effect)
    "mesh excitation scale", "engine excitation scale", "housing stiffness scale",
    "bearing stiffness scale",
    # test correlation (drivetrain_mbs.correlation)
    "coherence", "MAC",
})
"""Axis labels of quantities without a unit (counts, names, ratios)."""

_INTERNAL = (re.compile(r"[A-Za-z]\.[A-Za-z]"), re.compile(r"[a-z]{2,}_[a-z]{2,}"))


def label_problem(label: str, categorical: bool = False) -> str | None:
    """Why an axis label is not readable, or None when it is.

    A categorical axis (text tick labels: cases, signals, couplings) needs a
    name but no unit.
    """
    text = label.strip()
    if not text:
        return "no label"
    if any(p.search(re.sub(r"\([^()]*\)$", "", text)) for p in _INTERNAL):
        return f"internal name in {text!r}"
    if text in UNITLESS or categorical:
        return None
    if not re.search(r"\((?:[^()]|\([^()]*\))+\)$", text):
        return f"no unit in parentheses at the end of {text!r}"
    if text.endswith("(-)"):
        return f"'(-)' instead of a unitless name in {text!r}"
    return None


def figure_problems(fig, where: str = "") -> list[str]:
    """Every unreadable axis label of a matplotlib figure.

    The x label of an axes may be left to another axes of the same figure with
    the same x range (a column of panels labelled at the bottom); a colour bar
    needs its own label.
    """
    problems = []
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.axison]
    for ax in axes:
        name = f"{where} axes {ax.get_title() or fig.axes.index(ax)}"
        y = label_problem(ax.get_ylabel(), _categorical(ax.yaxis))
        if y:
            problems.append(f"{name}: y: {y}")
        x = ax.get_xlabel()
        if not x.strip() and _colourbar(ax):
            continue
        if not x.strip():
            x = next((o.get_xlabel() for o in axes if o is not ax and _below(o, ax)), "")
        problem = label_problem(x, _categorical(ax.xaxis))
        if problem:
            problems.append(f"{name}: x: {problem}")
        if hasattr(ax, "get_zlabel"):
            z = label_problem(ax.get_zlabel())
            if z:
                problems.append(f"{name}: z: {z}")
    return problems


def _below(other, ax) -> bool:
    """``other`` is a labelled panel under ``ax`` in the same column of one grid."""
    a, b = ax.get_subplotspec(), other.get_subplotspec()
    if a is None or b is None or a.get_gridspec() is not b.get_gridspec():
        return False
    return (a.colspan == b.colspan and b.rowspan.start > a.rowspan.start
            and bool(other.get_xlabel().strip()))


def _categorical(axis) -> bool:
    """Text tick labels (names, not numbers) on this axis."""
    texts = [t.get_text().replace("\u2212", "-") for t in axis.get_ticklabels()]
    texts = [t for t in texts if t]
    return bool(texts) and not all(re.fullmatch(r"[-+0-9.,eE\s$^{}\\mathrtx]*", t) for t in texts)


def _colourbar(ax) -> bool:
    return getattr(ax, "_colorbar", None) is not None or ax.get_label() == "<colorbar>"
