"""Damping study: every damping source and their combination over torques and speeds.

Reproduces the damping article's study (its Figures 5-10 and Table 6): for each
input torque the model is re-linearized (load-dependent mesh and bearing
stiffness), the forced response is solved for every damping case, and the
*damping measure* of a case is the maximum undamped dynamic factor minus the
maximum damped one (DESIGN.md).
"""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._threads import single_blas
from .._validation import check_int
from ..components.bearing import BearingDamping
from ..errors import ModelError
from .damping_spec import DampingSpec

_ZERO_BEARING = BearingDamping((0.0,) * 3, (0.0,) * 3)


def article_cases() -> dict[str, DampingSpec]:
    """The damping article's twelve cases: undamped, three shaft, three mesh, four bearing
    levels and the combination (shaft 1e-5 s, mesh 1,000 N s/m, bearings D3).

    The article names the top shaft level (1e-5 s) and the mesh levels (500, 1,000,
    2,000 N s/m); the two lower shaft levels (1e-7 and 1e-6 s) are this library's
    choice.

    Returns
    -------
    dict
        Case name -> DampingSpec, the undamped case first.
    """
    none = dict(shaft=0.0, mesh=0.0, bearing=_ZERO_BEARING)
    cases = {"undamped": DampingSpec.none()}
    for k_w in (1e-7, 1e-6, 1e-5):
        cases[f"shaft {k_w:g} s"] = DampingSpec(**dict(none, shaft=k_w))
    for c in (500.0, 1000.0, 2000.0):
        cases[f"mesh {c:g} N s/m"] = DampingSpec(**dict(none, mesh=c))
    for preset in ("D1", "D2", "D3", "D4"):
        cases[f"bearing {preset}"] = DampingSpec(**dict(none, bearing=preset))
    cases["combined"] = DampingSpec(shaft=1e-5, mesh=1000.0, bearing="D3")
    return cases


def _group(case: str) -> str:
    return case.split(" ")[0]


@dataclass(frozen=True)
class DampingStudy:
    """Dynamic factors of every damping case over torques and speeds.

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
        (n_torques, n_cases, n_meshes, n_speeds) dynamic factors (-).
    seconds : float
        Wall time of the study (s).
    """

    torques: np.ndarray
    speeds: np.ndarray
    cases: list
    meshes: list
    dynamic_factor: np.ndarray
    seconds: float

    @property
    def maximum(self) -> np.ndarray:
        """Maximum dynamic factor over speed, (n_torques, n_cases, n_meshes) (-)."""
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
            max undamped dynamic factor - max damped one.
        """
        j = self._case(case)
        return self.maximum[:, 0, :] - self.maximum[:, j, :]

    def _case(self, case: str) -> int:
        if case not in self.cases:
            raise ModelError(f"unknown case {case!r}; cases: {', '.join(self.cases)}", "case")
        return self.cases.index(case)

    def table_rows(self, torque: float | None = None) -> list[list]:
        """Table 6 rows at one torque: case, mesh, undamped, damped, reduction, percent.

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
                ref, val = self.maximum[i, 0, m], self.maximum[i, j, m]
                rows.append([case, mesh, round(float(ref), 4), round(float(val), 4),
                             round(float(ref - val), 4), round(100 * float(ref - val) / float(ref), 2)])
        return rows

    def to_markdown(self, torque: float | None = None) -> str:
        """The Table 6 analogue as a Markdown table.

        Parameters
        ----------
        torque : float, optional
            Torque (N m); default the largest.

        Returns
        -------
        str
            Markdown text.
        """
        head = ["damping", "gear pair", "undamped", "damped", "absolute reduction", "reduction %"]
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in self.table_rows(torque)]
        return "\n".join(lines) + "\n"

    def to_csv(self, path: str | Path, torque: float | None = None) -> None:
        """Write the Table 6 analogue as CSV.

        Parameters
        ----------
        path : str or Path
            Target file.
        torque : float, optional
            Torque (N m); default the largest.
        """
        with Path(path).open("w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(["case", "mesh", "undamped", "damped", "absolute_reduction",
                             "reduction_percent"])
            writer.writerows(self.table_rows(torque))

    def plot_measure(self, group: str, axes=None):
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
        from ..plotting import plot_damping_measure
        return plot_damping_measure(self, [c for c in self.cases if _group(c) == group], axes)

    def plot_cases(self, torque: float, group: str, axes=None):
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
        from ..plotting import plot_study_cases
        i = int(np.argmin(np.abs(self.torques - torque)))
        names = [self.cases[0]] + [c for c in self.cases[1:] if _group(c) == group]
        return plot_study_cases(self, i, names, axes)


@single_blas
def damping_study(box, torques=None, speeds=None, cases: dict | None = None, harmonics: int = 2,
                  options=None, n_modes: int | None = None, progress=None) -> DampingStudy:
    """Maximum dynamic factors of every damping case over torques and speeds.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    torques : sequence of float, optional
        Input torques (N m); default 40 to 320 N m in steps of 40 (the article's).
    speeds : sequence of float, optional
        Input speeds (rad/s); default 200 speeds from 100 to 10,000 rpm.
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

    Returns
    -------
    DampingStudy
        Dynamic factors and the damping measures.
    """
    from ..components.excitation import OperatingPoint
    from .harmonic import response_of
    from .harmonic_solver import ModalSolver, mesh_sources
    from .linearization import linearize

    from . import arguments as a
    start = time.perf_counter()
    a.check_box(box)
    torques = a.check_torques(torques if torques is not None else np.arange(40.0, 321.0, 40.0),
                              loaded=True)
    speeds = a.check_speeds(
        speeds if speeds is not None else np.linspace(100, 10_000, 200) * math.pi / 30)
    cases = a.check_cases(cases)
    check_int(harmonics, "harmonics", minimum=1, maximum=20)
    a.check_modes(n_modes)
    if progress is not None and not callable(progress):
        raise ModelError(f"must be callable as progress(done, total), got {progress!r}", "progress")
    meshes = list(box.meshes)
    out = np.zeros((len(torques), len(cases), len(meshes), len(speeds)))
    for i, torque in enumerate(torques):
        lin = linearize(box, OperatingPoint(speeds[0], torque), options)
        sources = mesh_sources(lin, harmonics)
        max_f = max(s.factor for s in sources) * np.max(np.abs(speeds)) / (2 * math.pi)
        solver = ModalSolver(lin, n_modes, max_f, speed=float(np.max(np.abs(speeds))))
        for j, spec in enumerate(cases.values()):
            response = response_of(lin, speeds, sources, spec, solver=solver, bearings=False)
            for m, mesh in enumerate(meshes):
                out[i, j, m] = response.dynamic_factor[mesh]
        if progress is not None:
            progress(i + 1, len(torques))
    return DampingStudy(torques, speeds, list(cases), meshes, out, time.perf_counter() - start)
