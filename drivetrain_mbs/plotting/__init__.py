"""Plots of model descriptions and results (matplotlib, imported lazily).

Result objects delegate their ``plot()`` here, so nothing else imports
matplotlib. The package imports no analysis or result module: every function
takes arrays or a result duck-typed by the attributes it reads. Model layout,
static, modal, Campbell, forced-response and damping-study figures are here;
`erp_plots` (housing noise), `time_plots` (time histories, waterfalls),
`bearing_plots` (stiffness curves, load distributions), `contact_plots` (gear
flank pressure and the line load along the face) hold the others, and `axes`
the choice between the caller's axes and a new figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .axes import given_or_grid, given_or_new

if TYPE_CHECKING:
    from ..components.gearing.iso6336 import ISO6336Result
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..analyses.campbell import CampbellResult
    from ..analyses.damping_study import DampingStudy
    from ..analyses.forced_response import ForcedResponse
    from ..analyses.modal import ModalResult
    from ..analyses.static import StaticResult
    from ..components.gearing.periodic import PeriodicCurve
    from ..gearbox import Gearbox

_MM = 1e-3


def _frame(box) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Common axis e_z of the (parallel) shafts and two transverse unit vectors."""
    e_z = np.array(box.shafts[box.input_shaft].axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(e_z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e_x = helper - helper.dot(e_z) * e_z
    e_x /= np.linalg.norm(e_x)
    return e_x, np.cross(e_z, e_x), e_z


def plot_layout(box: Gearbox, axes: Sequence[Axes] | None = None) -> Figure:
    """Draw a gearbox: end view of the gears and shafts, developed side view.

    Parameters
    ----------
    box : Gearbox
        The model.
    axes : sequence of two matplotlib Axes, optional
        Where to draw (end view, side view); a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Rectangle

    if axes is None:
        fig, axes = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1, 1.6]})
    end, side = axes
    e_x, e_y, e_z = _frame(box)
    origin = np.array(box.shafts[box.input_shaft].origin)
    # end view: pitch and tip circles, shaft centres
    for gear in box.gears.values():
        centre = np.array(box.shafts[gear.shaft].origin) - origin
        xy = (centre.dot(e_x) / _MM, centre.dot(e_y) / _MM)
        end.add_patch(Circle(xy, gear.outside_diameter / 2 / _MM, fill=False, lw=1.2))
        end.add_patch(Circle(xy, gear.reference_diameter / 2 / _MM, fill=False, ls=":", lw=0.8))
        end.annotate(gear.name, xy, xytext=(xy[0], xy[1] + gear.reference_diameter / 4 / _MM),
                     ha="center")
    for shaft in box.shafts.values():
        c = np.array(shaft.origin) - origin
        end.plot(c.dot(e_x) / _MM, c.dot(e_y) / _MM, "k+", ms=10)
    end.set_aspect("equal")
    end.autoscale_view()
    end.set(title="End view (tip and reference circles)", xlabel="transverse position x (mm)",
            ylabel="transverse position y (mm)")
    _side_view(box, side, e_x, e_y, e_z, origin, Rectangle)
    return end.figure


def _side_view(box, ax, e_x, e_y, e_z, origin, rectangle) -> None:
    """Each shaft drawn at its transverse distance from the input axis."""
    levels = {}
    for name, shaft in box.shafts.items():
        c = np.array(shaft.origin) - origin
        levels[name] = float(np.hypot(c.dot(e_x), c.dot(e_y))) / _MM
    for name, shaft in box.shafts.items():
        z0 = (np.array(shaft.origin) - origin).dot(e_z) * np.sign(np.dot(shaft.axis, e_z)) / _MM
        y = levels[name]
        for seg, a, _ in zip(shaft.segments, shaft.boundaries[:-1], shaft.boundaries[1:]):
            ax.add_patch(rectangle((z0 + a / _MM, y - seg.outer_diameter / 2 / _MM), seg.length / _MM,
                                   seg.outer_diameter / _MM, fc="0.85", ec="0.3", lw=0.6))
        ax.annotate(name, (z0, y), xytext=(z0 - 5, y), ha="right", va="center")
        for comp in box.components_on(name):
            z = z0 + comp.position / _MM
            if hasattr(comp, "face_width"):
                w, h, style = comp.face_width / _MM, comp.reference_diameter / _MM, dict(fc="C0", alpha=0.5)
            elif hasattr(comp, "stiffness"):
                w = max(comp.width / _MM, 4.0)
                h = (comp.catalog.outer_diameter if comp.catalog else
                     shaft.outer_diameter_at(comp.position) * 1.6) / _MM
                style = dict(fc="C3", alpha=0.6)
            else:
                w, h, style = 3.0, shaft.outer_diameter_at(comp.position) * 2.5 / _MM, dict(fc="C2")
            ax.add_patch(rectangle((z - w / 2, y - h / 2), w, h, **style))
            ax.annotate(comp.name, (z, y + h / 2), ha="center", va="bottom", fontsize=8)
    ax.autoscale_view()
    ax.set(title="Side view (shafts at their distance from the input axis)",
           xlabel="axial position (mm)", ylabel="distance from input axis (mm)")


def _axes_per_shaft(names, axes, height=2.2):
    return list(given_or_grid(axes, len(names), 1, (8, height * len(names))))


def plot_frequencies(result: ModalResult, ax: Axes | None = None) -> Figure:
    """Eigenfrequency of every mode, one marker per mode, coloured by mode kind.

    Parameters
    ----------
    result : ModalResult
        Modal analysis result.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (7, 3.5))
    numbers = np.arange(1, len(result.frequencies) + 1)
    kinds = np.array(result.kinds, dtype=str)
    for kind in dict.fromkeys(kinds):
        chosen = kinds == kind
        ax.plot(numbers[chosen], np.asarray(result.frequencies)[chosen], "o", label=f"{kind} mode")
    ax.set(xlabel="mode number", ylabel="eigenfrequency (Hz)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax.figure


def plot_mode(result: ModalResult, index: int, axes: Sequence[Axes] | None = None) -> Figure:
    """Mode shape along each shaft: both lateral directions, axial and torsion.

    Parameters
    ----------
    result : ModalResult
        Modal analysis result.
    index : int
        Mode index (0-based).
    axes : sequence of matplotlib Axes, optional
        One per shaft; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    model = result.linearization.model
    phi = result.shapes[:, index]
    names = list(model.registry.shafts)
    axes = _axes_per_shaft(names, axes)
    rows = {name: np.array([np.real(model.station_coordinates(st, phi))
                            for st in model.registry.shafts[name].stations]) for name in names}
    scale_u = max(np.abs(r[:, :3]).max() for r in rows.values()) or 1.0
    scale_t = max(np.abs(r[:, 3]).max() for r in rows.values()) or 1.0
    for ax, name in zip(axes, names):
        entry = model.registry.shafts[name]
        pos = np.array([st.position for st in entry.stations]) / _MM
        u = rows[name]
        for col, label in ((1, "bending XY (u_y)"), (2, "bending YZ (u_z)"), (0, "axial (u_x)")):
            ax.plot(pos, u[:, col] / scale_u, label=label)
        ax.plot(pos, u[:, 3] / scale_t, "k--", lw=1, label="torsion (theta_x, own scale)")
        ax.set(ylabel=f"{name}: shape (normalised)", ylim=(-1.1, 1.1))
        ax.axhline(0.0, color="0.6", lw=0.5)
    axes[0].set_title(f"mode {index + 1}: {result.frequencies[index]:.1f} Hz, "
                      f"{result.labels[index]}")
    axes[0].legend(fontsize=7, ncol=4)
    axes[-1].set_xlabel("position along the shaft (mm)")
    return axes[0].figure


def plot_deflections(result: StaticResult, ax: Axes | None = None) -> Figure:
    """Static radial deflection of every shaft against position.

    Parameters
    ----------
    result : StaticResult
        Static analysis result.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (8, 4))
    for name, rows in result.deflections.items():
        radial = np.linalg.norm(rows[:, 1:4], axis=1)
        ax.plot(rows[:, 0] / _MM, radial / 1e-6, marker=".", label=name)
    ax.set(xlabel="position along the shaft (mm)", ylabel="radial deflection (um)",
           title="Static shaft deflection")
    ax.legend()
    return ax.figure


def plot_campbell(result: CampbellResult, ax: Axes | None = None) -> Figure:
    """Campbell diagram: tracked branches, excitation order lines, crossings.

    Parameters
    ----------
    result : CampbellResult
        Campbell analysis result.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (9, 6))
    rpm = result.speeds * 30 / np.pi
    ax.plot(rpm, result.frequencies, color="C0", lw=1)
    top = float(result.frequencies.max()) * 1.05
    for name, per_speed in result.orders.items():
        ax.plot(rpm, per_speed * result.speeds, ls="--", lw=1, label=name)
    if result.crossings:
        ax.plot([c.speed * 30 / np.pi for c in result.crossings],
                [c.frequency for c in result.crossings], "kx", ms=4, label="crossings")
    ax.set(xlabel="input speed (rpm)", ylabel="frequency (Hz)", ylim=(0, top),
           title="Campbell diagram")
    ax.legend(fontsize=8)
    return ax.figure


_CURVE_SCALES = {"N/m": (1e-6, "N/um"), "m": (1e6, "um"), "N s/m": (1.0, "N s/m")}


def plot_periodic_curve(curve: PeriodicCurve, ax: Axes | None = None) -> Axes:
    """Plot a mesh-periodic result (stiffness, transmission error, damping) over one period.

    Parameters
    ----------
    curve : PeriodicCurve
        A result with ``angle``, ``teeth`` and its sampled quantity.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.axes.Axes
        The axes.
    """
    ax = given_or_new(ax, (7, 3.5))
    scale, unit = _CURVE_SCALES.get(curve._unit, (1.0, curve._unit))
    position = np.asarray(curve.angle) / curve.period
    ax.plot(np.append(position, 1.0), np.append(curve.samples, curve.samples[0]) * scale,
            label=getattr(curve, "label", "") or None)
    ax.set(xlabel="rotation of gear A (mesh periods)",
           ylabel=f"{curve._quantity.replace('_', ' ')} ({unit})", xlim=(0.0, 1.0))
    ax.grid(True, alpha=0.3)
    if getattr(curve, "label", ""):
        ax.legend()
    return ax


def plot_iso6336(result: ISO6336Result, ax: Axes | None = None) -> Figure:
    """Single stiffness c' and mesh stiffness c_gamma_alpha of ISO 6336-1, per face width.

    Parameters
    ----------
    result : ISO6336Result
        Tooth stiffness values of a gear pair.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    ax = given_or_new(ax, (5, 3.5))
    names = ["single c' (theoretical)", "single c'", "mesh c_gamma_alpha", "c_gamma_beta"]
    values = np.array([result.theoretical_single, result.single, result.mesh,
                       result.c_gamma_beta]) * 1e-9  # N/m^2 -> N/(mm um)
    ax.bar(np.arange(4), values)
    ax.set_xticks(np.arange(4), names, rotation=20, ha="right", fontsize=8)
    ax.set(xlabel="stiffness value (ISO 6336-1 method B)",
           ylabel="stiffness per face width (N/(mm um))")
    ax.figure.tight_layout()
    return ax.figure


def plot_dynamic_factor(responses: dict, axes: Sequence[Axes] | None = None) -> Figure:
    """Dynamic factor against input speed, one panel per mesh, one curve per response.

    The curves are on the response's grid; a triangle marks each resolved maximum
    (`ForcedResponse.maximum`), at the top edge with its value when it is above the curves.

    Parameters
    ----------
    responses : dict
        Label -> ForcedResponse (same meshes); an empty label draws no legend.
    axes : sequence of matplotlib Axes, optional
        One per mesh; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the damping article's Figures 4-7 and 11 style).
    """
    first = next(iter(responses.values()))
    meshes = list(first.mesh_force)
    axes = given_or_grid(axes, 1, len(meshes), (6 * len(meshes), 4))
    for ax, mesh in zip(axes, meshes):
        marks = []
        for label, response in responses.items():
            line, = ax.plot(response.speeds * 30 / np.pi, response.dynamic_factor[mesh], lw=1,
                            label=label or None)
            if response.refinement is not None:
                peak = response.resolved_peaks(mesh, count=1)[0]
                marks.append((peak.speed * 30 / np.pi, peak.value, line.get_color()))
        _mark_peaks(ax, marks)
        ax.set(title=f"Dynamic factor {mesh}", xlabel="input speed (rpm)", ylabel="dynamic factor")
        ax.grid(True, alpha=0.3)
        if any(responses):
            ax.legend(fontsize=8)
    return axes[0].figure


def _mark_peaks(ax, marks) -> None:
    """Resolved maxima (rpm, value, colour) as triangles; those above the curves' range at its
    top edge with their value written, so the grid curves stay readable."""
    ax.relim()
    ax.autoscale_view()
    low, high = ax.get_ylim()
    top = high + 0.05 * (high - low)
    above = 0
    for speed, value, color in marks:
        if not np.isfinite(speed) or not np.isfinite(value):
            continue
        shown = min(value, top)
        ax.plot([speed], [shown], marker="v" if value <= top else "^", color=color, ms=5, ls="")
        if value > top:
            ax.annotate(f"{value:.3g}", (speed, shown), textcoords="offset points",
                        xytext=(5, -10 - 9 * above), fontsize=7, color=color)
            above += 1
    ax.set_ylim(low, top + 0.03 * (high - low))


def plot_bearing_p2p(response: ForcedResponse, ax: Axes | None = None) -> Figure:
    """Peak-to-peak bearing forces against input speed.

    Parameters
    ----------
    response : ForcedResponse
        Forced response.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the damping article's Figures 12-13 style).
    """
    ax = given_or_new(ax, (8, 4.5))
    rpm = response.speeds * 30 / np.pi
    for name, p2p in response.bearing_force_p2p.items():
        ax.plot(rpm, p2p, lw=1, label=name)
    ax.set(title="Peak-to-peak bearing forces", xlabel="input speed (rpm)",
           ylabel="peak-to-peak bearing force (N)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return ax.figure


def plot_damping_measure(study: DampingStudy, cases: Sequence[str],
                         axes: Sequence[Axes] | None = None) -> Figure:
    """Damping measure of some cases against input torque, one panel per mesh.

    Parameters
    ----------
    study : DampingStudy
        Damping study result.
    cases : sequence of str
        Case names.
    axes : sequence of matplotlib Axes, optional
        One per mesh; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the damping article's Figures 8-10 style).
    """
    axes = given_or_grid(axes, 1, len(study.meshes), (6 * len(study.meshes), 4))
    for m, (ax, mesh) in enumerate(zip(axes, study.meshes)):
        for case in cases:
            ax.plot(study.torques, study.measure(case)[:, m], marker="o", label=case)
        ax.set(title=f"Damping measure {mesh}", xlabel="input torque (N m)",
               ylabel="damping measure: reduction of the peak dynamic factor")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return axes[0].figure


def plot_study_cases(study: DampingStudy, torque_index: int, cases: Sequence[str],
                     axes: Sequence[Axes] | None = None) -> Figure:
    """Dynamic factor against speed for some cases of a damping study at one torque.

    The curves are on the study's grid; a triangle marks each case's resolved maximum,
    at the top edge with its value when it is above the curves (none undamped: inf).

    Parameters
    ----------
    study : DampingStudy
        Damping study result.
    torque_index : int
        Index into ``study.torques``.
    cases : sequence of str
        Case names.
    axes : sequence of matplotlib Axes, optional
        One per mesh; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure (the damping article's Figures 5-7 style).
    """
    axes = given_or_grid(axes, 1, len(study.meshes), (6 * len(study.meshes), 4))
    rpm = study.speeds * 30 / np.pi
    for m, (ax, mesh) in enumerate(zip(axes, study.meshes)):
        marks = []
        for case in cases:
            j = study.cases.index(case)
            line, = ax.plot(rpm, study.dynamic_factor[torque_index, j, m], lw=1, label=case)
            marks.append((study.peak_speed[torque_index, j, m] * 30 / np.pi,
                          study.maximum[torque_index, j, m], line.get_color()))
        _mark_peaks(ax, marks)
        ax.set(title=f"{mesh} at {study.torques[torque_index]:g} N m", xlabel="input speed (rpm)",
               ylabel="dynamic factor")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    return axes[0].figure
