"""Damping study: every damping source and their combination over torques and speeds.

Reproduces the damping article's study (its Figures 5-10 and Table 6): for each
input torque the model is re-linearized (load-dependent mesh and bearing
stiffness), the forced response is solved for every damping case, and the
*damping measure* of a case is the undamped baseline minus the case's maximum
dynamic factor.

Every maximum is resolved between the grid speeds (`peaks.refine_maxima`): the
resonances are a few rpm wide, so a grid maximum mostly says where the grid
points fell. An undamped maximum is unbounded (``inf``); the *undamped baseline*
is therefore defined on the damping article's published grid, 200 speeds from
100 to 10,000 rpm (`ARTICLE_SPEEDS`), fixed whatever grid the study is given,
which is what the article's own undamped values are.
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .._threads import single_blas
from drivetrain_base.text_table import table as _text_table
from drivetrain_base.validation import check_int
from ..components.excitation import OperatingPoint
from ..errors import ModelError
from ..plotting import plot_damping_measure, plot_study_cases
from ..results import Arrays, speed_coords
from . import argument_checks as checks
from .damping_spec import DampingSpec
from .forced_response import response_of
from .harmonic_solver import ModalSolver, mesh_sources, zero_sources
from .linearization import linearize
from .peaks import TOLERANCE

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..exudyn_model import BuildOptions
    from ..gearbox import Gearbox

ARTICLE_SPEEDS = np.linspace(100.0, 10_000.0, 200) * math.pi / 30
"""The damping article's speed grid, 200 speeds from 100 to 10,000 rpm (rad/s): where the
undamped baseline is evaluated (an undamped resonance peak is unbounded)."""


def _group(case: str) -> str:
    return case.split(" ")[0]


@dataclass(frozen=True)
class DampingStudy:
    """Dynamic factors of every damping case over torques and speeds, with resolved maxima.

    Attributes
    ----------
    torques : numpy.ndarray
        Input torques (N m).
    speeds : numpy.ndarray
        Input speeds (rad/s).
    cases : list of str
        Case names (the first is the undamped reference).
    meshes : list of str
        Mesh names.
    dynamic_factor : numpy.ndarray
        (n_torques, n_cases, n_meshes, n_speeds) dynamic factors on the grid (-).
    seconds : float
        Wall time of the study (s).
    resolved : numpy.ndarray
        (n_torques, n_cases, n_meshes) maxima resolved between the grid speeds
        (-); ``inf`` for a case without damping.
    peak_speed : numpy.ndarray
        (n_torques, n_cases, n_meshes) speed of each resolved maximum (rad/s).
    converged : numpy.ndarray
        (n_torques, n_cases, n_meshes) whether its refinement converged (bool).
    evaluations : numpy.ndarray
        (n_torques, n_cases) extra speeds the refinement evaluated (-).
    baseline : numpy.ndarray
        (n_torques, n_meshes) the reference's maximum: the undamped dynamic
        factor on `ARTICLE_SPEEDS` (the article's grid, whatever ``speeds``),
        or the reference case's resolved maximum when it is damped (-).
    n_modes : numpy.ndarray
        (n_torques,) basis size of the modal solution (-).
    input_boundary : str
        The model's ``options.input_boundary``.
    zero_sources : tuple of str
        Excitations that are zero at some torque ("G1-G2 (unloaded mesh)", ...).
    tolerance : float
        Relative change at which a peak's refinement stopped (-).
    """

    torques: np.ndarray
    speeds: np.ndarray
    cases: list
    meshes: list
    dynamic_factor: np.ndarray
    seconds: float
    resolved: np.ndarray
    peak_speed: np.ndarray
    converged: np.ndarray
    evaluations: np.ndarray
    baseline: np.ndarray
    n_modes: np.ndarray
    input_boundary: str = "speed"
    zero_sources: tuple = ()
    tolerance: float = TOLERANCE

    @property
    def maximum(self) -> np.ndarray:
        """Resolved maximum dynamic factor, (n_torques, n_cases, n_meshes) (-); inf undamped."""
        return self.resolved

    @property
    def maximum_grid(self) -> np.ndarray:
        """Largest dynamic factor on the speed grid alone, (n_torques, n_cases, n_meshes) (-)."""
        return self.dynamic_factor.max(axis=3)

    def measure(self, case: str) -> np.ndarray:
        """Damping measure of a case at every torque, (n_torques, n_meshes) (-).

        Parameters
        ----------
        case : str
            Case name.

        Returns
        -------
        numpy.ndarray
            Undamped baseline - the case's resolved maximum (0 for the reference).
        """
        j = self._case(case)
        return np.zeros_like(self.baseline) if j == 0 else self.baseline - self.maximum[:, j, :]

    def describe(self) -> str:
        """How the study was computed: grid, baseline, refinement, basis, boundary.

        Returns
        -------
        str
            A few lines of text.
        """
        rpm = self.speeds * 30 / math.pi
        damped = self.converged[:, 1:] if len(self.cases) > 1 else self.converged
        undamped = not np.all(np.isfinite(self.resolved[:, 0]))
        lines = [
            f"speed grid: {len(rpm)} speeds, {rpm.min():,.6g} to {rpm.max():,.6g} rpm (curves on "
            f"the grid); every maximum resolved between the grid speeds to {self.tolerance:g} "
            f"(relative change of the dynamic part), {int(self.evaluations.sum())} extra speeds, "
            f"{'all converged' if np.all(damped) else f'{int(np.sum(~damped))} NOT converged'}",
            ("undamped: resolved maxima are inf (no damping bounds a resonance); the 'undamped' "
             "column is the maximum on the article's grid, 200 speeds 100-10,000 rpm, whatever "
             "the study's grid; reductions = that baseline - the resolved damped maximum")
            if undamped else "reference case damped: its resolved maximum is the baseline",
            f"modal solution, {'/'.join(str(n) for n in sorted(set(self.n_modes.tolist())))} "
            f"basis vectors; input boundary: {self.input_boundary}",
        ]
        lines += [f"source {name}: zero at this point" for name in self.zero_sources]
        return "\n".join(lines)

    def _case(self, case: str) -> int:
        if case not in self.cases:
            raise ModelError(f"unknown case {case!r}; cases: {', '.join(self.cases)}", "case")
        return self.cases.index(case)

    def table_rows(self, torque: float | None = None) -> list[list]:
        """Table 6 rows at one torque, one per damped case and mesh.

        Columns: case, mesh, undamped baseline (the article's grid), damped
        (resolved), damped on the grid alone, speed of the resolved peak (rpm),
        absolute reduction and percent (baseline - resolved damped).

        Parameters
        ----------
        torque : float, optional
            Torque (N m); default the largest.

        Returns
        -------
        list of list
            One row per damped case and mesh.
        """
        i = int(np.argmax(self.torques)) if torque is None else int(
            np.argmin(np.abs(self.torques - torque)))
        rows = []
        for j, case in enumerate(self.cases[1:], start=1):
            for m, mesh in enumerate(self.meshes):
                ref, val = float(self.baseline[i, m]), float(self.maximum[i, j, m])
                rows.append([case, mesh, round(ref, 4), round(val, 4),
                             round(float(self.maximum_grid[i, j, m]), 4),
                             round(float(self.peak_speed[i, j, m]) * 30 / math.pi, 1),
                             round(ref - val, 4), round(100 * (ref - val) / ref, 2)])
        return rows

    _HEAD = ("damping", "gear pair", "undamped (article grid)", "damped (resolved)",
             "damped (grid only)", "peak speed (rpm)", "absolute reduction", "reduction %")

    def to_markdown(self, torque: float | None = None) -> str:
        """The Table 6 analogue as a Markdown table, with how it was computed below it.

        Parameters
        ----------
        torque : float, optional
            Torque (N m); default the largest.

        Returns
        -------
        str
            Markdown text.
        """
        lines = ["| " + " | ".join(self._HEAD) + " |", "|" + "---|" * len(self._HEAD)]
        lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in self.table_rows(torque)]
        notes = [f"- {line}" for line in self.describe().splitlines()]
        return "\n".join(lines + [""] + notes) + "\n"

    def to_csv(self, path: str | Path, torque: float | None = None) -> None:
        """Write the Table 6 analogue as CSV, how it was computed in leading ``#`` lines.

        Parameters
        ----------
        path : str or Path
            Target file.
        torque : float, optional
            Torque (N m); default the largest.
        """
        with Path(path).open("w", newline="", encoding="utf-8") as f:
            f.writelines(f"# {line}\n" for line in self.describe().splitlines())
            writer = csv.writer(f)
            writer.writerow(["case", "mesh", "undamped_article_grid", "damped_resolved",
                             "damped_grid", "peak_speed_rpm", "absolute_reduction",
                             "reduction_percent"])
            writer.writerows(self.table_rows(torque))

    def plot_measure(self, group: str, axes: Sequence[Axes] | None = None) -> Figure:
        """Damping measure against torque for the cases of a group (Figures 8-10 style).

        Parameters
        ----------
        group : {"shaft", "mesh", "bearing"}
            Damping source.
        axes : sequence of matplotlib Axes, optional
            One per mesh; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_damping_measure(self, [c for c in self.cases if _group(c) == group], axes)

    def plot_cases(self, torque: float, group: str, axes: Sequence[Axes] | None = None) -> Figure:
        """Dynamic factor against speed for the undamped and a group's cases (Figures 5-7).

        Parameters
        ----------
        torque : float
            Torque (N m).
        group : {"shaft", "mesh", "bearing", "combined"}
            Damping source.
        axes : sequence of matplotlib Axes, optional
            One per mesh; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        i = int(np.argmin(np.abs(self.torques - torque)))
        names = [self.cases[0]] + [c for c in self.cases[1:] if _group(c) == group]
        return plot_study_cases(self, i, names, axes)

    def to_arrays(self) -> Arrays:
        """Dynamic factors of every damping case, their resolved maxima and damping measures.

        Returns
        -------
        Arrays
            Variables over ``torque``, ``damping`` (the case names, undamped
            first), ``mesh`` and ``speed``: ``max_dynamic_factor`` is the maximum
            resolved between the grid speeds (inf undamped), ``max_dynamic_factor_grid``
            the grid's own, ``undamped_baseline`` the undamped maximum on the
            article's grid, ``damping_measure`` baseline - resolved maximum.
        """
        measure = np.stack([self.measure(case) for case in self.cases], axis=1)
        n = len(self.torques)
        dims = ("torque", "damping", "mesh")
        data = {
            "dynamic_factor": (dims + ("speed",), self.dynamic_factor, "-"),
            "max_dynamic_factor": (dims, self.maximum, "-"),
            "max_dynamic_factor_grid": (dims, self.maximum_grid, "-"),
            "peak_speed": (dims, self.peak_speed, "rad/s"),
            "peak_converged": (dims, self.converged.astype(float), "-"),
            "undamped_baseline": (("torque", "mesh"), self.baseline, "-"),
            "damping_measure": (dims, measure, "-"),
            "refinement_evaluations": (("torque", "damping"), self.evaluations.astype(float), "-"),
            "n_modes": (("torque",), self.n_modes.astype(float), "-"),
            "input_boundary": (("torque",), np.array([self.input_boundary] * n), "-"),
            "zero_sources": (("torque",), np.array(["; ".join(self.zero_sources)] * n), "-"),
            "tolerance": (("torque",), np.full(n, self.tolerance), "-"),
        }
        coords = dict(speed_coords(self.speeds), torque=("torque", self.torques, "N m"),
                      damping=("damping", np.array(self.cases, dtype=str), "-"),
                      mesh=("mesh", np.array(self.meshes, dtype=str), "-"))
        table = ("max_dynamic_factor", "max_dynamic_factor_grid", "peak_speed",
                 "undamped_baseline", "damping_measure")
        return Arrays(data, coords, table)

    def plot(self, group: str | None = None, torque: float | None = None,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Damping measure against torque (Figures 8-10), or one torque's cases (Figures 5-7).

        Parameters
        ----------
        group : {"shaft", "mesh", "bearing", "combined"}, optional
            Damping source; default every damped case.
        torque : float, optional
            With it, the dynamic factor against speed at this torque (N m)
            (see `plot_cases`); default the damping measure (see `plot_measure`).
        axes : sequence of matplotlib Axes, optional
            One per mesh; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        cases = [c for c in self.cases[1:] if group is None or _group(c) == group]
        if torque is None:
            return plot_damping_measure(self, cases, axes)
        i = int(np.argmin(np.abs(self.torques - torque)))
        return plot_study_cases(self, i, [self.cases[0]] + cases, axes)

    def table(self, torque: float | None = None) -> str:
        """Plain-text form of `table_rows` (the article's Table 6 layout).

        Parameters
        ----------
        torque : float, optional
            One torque (N m); default every torque.

        Returns
        -------
        str
            One row per case and mesh.
        """
        headers = ["case", "mesh", "undamped (article grid)", "damped (resolved)", "damped (grid)",
                   "peak speed (rpm)", "reduction", "reduction (%)"]
        rows = [[c if isinstance(c, str) else f"{c:.4g}" for c in r]
                for r in self.table_rows(torque)]
        return _text_table(headers, rows)


@single_blas
def damping_study(box: Gearbox, *, torques: ArrayLike | None = None,
                  speeds: ArrayLike | None = None, cases: Mapping | str | None = None,
                  harmonics: int = 2, options: BuildOptions | None = None,
                  n_modes: int | None = None, progress: Callable[[int, int], object] | None = None,
                  tolerance: float = TOLERANCE) -> DampingStudy:
    """Resolved maximum dynamic factors of every damping case over torques and speeds.

    A sweep over the input torque: it takes no operating point, and every argument
    after ``box`` by keyword.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    torques : sequence of float, optional
        Input torques (N m); default 40 to 320 N m in steps of 40 (the article's).
    speeds : sequence of float, optional
        Input speeds (rad/s) of the curves; default `ARTICLE_SPEEDS`. The maxima
        are resolved between them and do not depend on them.
    cases : dict or "article", optional
        Case name -> DampingSpec (or ``"default"``/``"none"``), the undamped
        reference first; default (or ``"article"``) `article_cases`.
    harmonics : int, optional
        Mesh harmonics (-).
    options : BuildOptions, optional
        Model options.
    n_modes : int, optional
        Modes of the modal solution.
    progress : callable, optional
        Called as progress(done, total) after each torque.
    tolerance : float, optional
        Relative change of a peak value at which its refinement stops (-).

    Returns
    -------
    DampingStudy
        Dynamic factors, resolved maxima, the baseline and the damping measures.
    """
    start = time.perf_counter()
    checks.check_box(box)
    torques = checks.check_torques(torques if torques is not None else np.arange(40.0, 321.0, 40.0),
                              loaded=True)
    speeds = checks.check_speeds(speeds if speeds is not None else ARTICLE_SPEEDS)
    cases = checks.check_cases(cases)
    check_int(harmonics, "harmonics", minimum=1, maximum=20)
    checks.check_modes(n_modes)
    if progress is not None and not callable(progress):
        raise ModelError(f"must be callable as progress(done, total), got {progress!r}", "progress")
    parts = []
    for i, torque in enumerate(torques):
        parts.append(_one_torque(box, torque, speeds, cases, harmonics, options, n_modes,
                                 tolerance))
        if progress is not None:
            progress(i + 1, len(torques))
    stacked = {key: np.array([p[key] for p in parts]) for key in parts[0] if key not in (
        "boundary", "zero")}
    zero = tuple(dict.fromkeys(name for p in parts for name in p["zero"]))
    return DampingStudy(torques, speeds, list(cases), list(box.meshes), stacked["df"],
                        time.perf_counter() - start, stacked["resolved"], stacked["speed"],
                        stacked["converged"], stacked["evaluations"], stacked["baseline"],
                        stacked["n_modes"], parts[0]["boundary"], zero, float(tolerance))


def _one_torque(box, torque, speeds, cases, harmonics, options, n_modes, tolerance) -> dict:
    """Every case at one torque: grid curves, resolved maxima, the baseline."""
    lin = linearize(box, OperatingPoint(speeds[0], torque), options=options)
    sources = mesh_sources(lin, harmonics)
    top = max(float(np.max(np.abs(speeds))), float(ARTICLE_SPEEDS[-1]))
    max_f = max(s.factor for s in sources) * top / (2 * math.pi)
    solver = ModalSolver(lin, n_modes, max_f, speed=top)
    meshes = list(box.meshes)
    out = dict(df=[], resolved=[], speed=[], converged=[], evaluations=[])
    for spec in cases.values():
        r = response_of(lin, speeds, sources, spec, solver=solver, bearings=False, resolve=True,
                        tolerance=tolerance)
        out["df"].append([r.dynamic_factor[m] for m in meshes])
        out["resolved"].append([r.maximum[m] for m in meshes])
        ref = r.refinement
        out["speed"].append(ref.speed[:len(meshes)] if ref else [math.nan] * len(meshes))
        out["converged"].append([bool(p[0].converged) if p else True for p in ref.peaks]
                                if ref else [False] * len(meshes))
        out["evaluations"].append(ref.evaluations if ref else 0)
        if len(out["df"]) == 1:
            out["baseline"] = _baseline(r, lin, sources, spec, solver, speeds, meshes)
    return dict(out, n_modes=len(solver.omega2), boundary=lin.model.options.input_boundary,
                zero=tuple(zero_sources(sources, lin)))


def _baseline(reference, lin, sources, spec, solver, speeds, meshes) -> list[float]:
    """The reference's maximum: resolved when damped, else on the article's grid."""
    if reference.bounded:
        return [reference.maximum[m] for m in meshes]
    if len(speeds) == len(ARTICLE_SPEEDS) and np.allclose(speeds, ARTICLE_SPEEDS, rtol=1e-12):
        on_grid = reference
    else:
        on_grid = response_of(lin, ARTICLE_SPEEDS, sources, spec, solver=solver, bearings=False)
    return [float(np.max(on_grid.dynamic_factor[m])) for m in meshes]
