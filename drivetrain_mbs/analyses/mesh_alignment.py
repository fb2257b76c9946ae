"""Mesh alignment of a gearbox: the misalignment of every mesh from the static
deflection of the whole gearbox, coupled with the flank contact.

See `drivetrain_mbs.exudyn_model.mesh_alignment` for the sign conventions of f_sh
and f_beta_y and for the iteration: deflection -> misalignment -> load distribution
over the face (`transmission_error` slice loads) -> load centre and mesh stiffness ->
deflection, until f_sh changes by less than the tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.namemap import NameMap
from drivetrain_base.validation import check_choice
from ..exudyn_model import BuildOptions, build
from ..exudyn_model.mesh_alignment import (ALIGNMENT_ITERATIONS, ALIGNMENT_POINTS,
                                           ALIGNMENT_TOLERANCE, MeshPlacement, align_meshes)
from ..exudyn_model.options import COUPLINGS
from ..errors import ModelError
from ..plotting.alignment_plots import plot_mesh_alignment
from ..results import Arrays, Tabulated, name_labels
from .argument_checks import check_box, check_optional_operating
from .static import StaticResult, static_result

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..choices import HousingCoupling
    from ..components.excitation import OperatingPoint
    from ..gearbox import Gearbox


@dataclass(frozen=True)
class MeshAlignment(Tabulated):
    """Converged misalignment and load centre of every mesh of a gearbox.

    Attributes
    ----------
    meshes : NameMap of MeshPlacement
        Per mesh: ``deflection`` (f_sh, f_beta_y), ``misalignment`` (f_sh + f_ma,
        what the contact sees), ``load_centre``, ``stiffness``, ``line_load`` over
        ``axial`` (see `MeshPlacement`).
    iterations : int
        Coupling iterations: static solutions after the first (-).
    change : float
        Largest change of any mesh's f_sh in the last iteration (m).
    tolerance : float
        Tolerance the change met (m).
    history : numpy.ndarray, shape (iterations + 1, meshes)
        f_sh of each mesh after each static solution (m).
    changes : numpy.ndarray, shape (iterations + 1,)
        Largest change of f_sh per static solution (m).
    static : StaticResult
        The static state with the meshes at their load centres.
    """

    meshes: NameMap[MeshPlacement]
    iterations: int
    change: float
    tolerance: float
    history: np.ndarray
    changes: np.ndarray
    static: StaticResult

    def misalignments(self) -> dict:
        """Misalignment each mesh's contact sees (f_sh + f_ma), by mesh name.

        Returns
        -------
        dict of str to Misalignment
            For `transmission_error(..., misalignment=)` and `mesh_stiffness`.
        """
        return {name: m.misalignment for name, m in self.meshes.items()}

    def plot(self, axes: Sequence[Axes] | None = None) -> Figure:
        """Convergence of f_sh and the line load over each face.

        Parameters
        ----------
        axes : sequence of two matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_mesh_alignment(self, axes)

    def to_arrays(self) -> Arrays:
        """Per-mesh misalignments, load centres and stiffness; the iteration history.

        Returns
        -------
        Arrays
            Variables over ``mesh`` and ``step`` (static solutions).
        """
        m = list(self.meshes.values())
        data = {
            "f_sh": (("mesh",), np.array([x.deflection.in_plane for x in m]), "m"),
            "f_beta_y": (("mesh",), np.array([x.deflection.across_plane for x in m]), "m"),
            "misalignment": (("mesh",), np.array([x.misalignment.in_plane for x in m]), "m"),
            "load_centre": (("mesh",), np.array([x.load_centre for x in m]), "m"),
            "stiffness": (("mesh",), np.array([x.stiffness for x in m]), "N/m"),
            "iterations": ((), np.array(self.iterations), "-"),
            "change": ((), np.array(self.change), "m"),
            "history": (("step", "mesh"), self.history, "m"),
            "changes": (("step",), self.changes, "m"),
        }
        coords = {"mesh": ("mesh", name_labels(self.meshes), "-"),
                  "step": ("step", np.arange(self.history.shape[0]), "-")}
        table = ("f_sh", "f_beta_y", "misalignment", "load_centre", "stiffness", "iterations",
                 "change")
        return Arrays(data, coords, table)


def mesh_alignment(box: Gearbox, operating: OperatingPoint | None = None, *,
                   housing: HousingCoupling | None = None,
                   tolerance: float = ALIGNMENT_TOLERANCE,
                   max_iterations: int = ALIGNMENT_ITERATIONS, points: int = ALIGNMENT_POINTS,
                   options: BuildOptions | None = None) -> MeshAlignment:
    """Misalignment of every mesh from the static deflection, iterated with the contact.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Input speed and torque; default the model's own.
    housing : {"rigid", "series", "flexible"} or None, optional
        Housing coupling of the static model; None takes ``options.housing``, else
        the gearbox's own.
    tolerance : float, optional
        Largest change of any mesh's f_sh at convergence (m).
    max_iterations : int, optional
        Coupling iterations allowed (-).
    points : int, optional
        Samples over the mesh period of each contact solution (-).
    options : BuildOptions, optional
        Model options (the mesh model is linear here, the meshes aligned at the start).

    Returns
    -------
    MeshAlignment
        Per-mesh misalignment, load centre and stiffness, iteration count and history.

    Raises
    ------
    SolverError
        The iteration did not converge (``cause="alignment_iteration"``).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> result = dm.mesh_alignment(dm.examples.ev_two_stage())
    >>> result.change < result.tolerance
    True
    """
    operating = check_optional_operating(operating, "mesh_alignment")
    options = BuildOptions() if options is None else options
    if not isinstance(options, BuildOptions):
        raise ModelError("must be a BuildOptions", "options")
    if housing is not None:
        check_choice(housing, "housing", COUPLINGS)
    options = replace(options, housing=housing or options.housing, mesh_model="linear",
                      mesh_misalignment="aligned")
    model = build(check_box(box), operating, options)
    solution = align_meshes(model, tolerance=tolerance, max_iterations=max_iterations,
                            points=points)
    return MeshAlignment(NameMap(solution.placements.items()), solution.iterations,
                         solution.change, solution.tolerance, solution.history,
                         solution.changes, static_result(model, solution.static))
