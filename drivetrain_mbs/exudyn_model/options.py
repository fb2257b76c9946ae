"""Options of the Exudyn gearbox model."""

from __future__ import annotations

from dataclasses import dataclass

from drivetrain_base.validation import check_choice, check_int, check_real
from ..choices import (Boundary, DofSet, HousingCoupling, HousingElement, MeshFunction, MeshMisalignment, MeshModel,
                       SeriesCoupling, ShaftElement, values)
from ..components.bearings.stiffness_law import BEARING_LAW_MODES, BearingLawMode
from ..errors import ModelError
from .mesh_law import MeshLaw

SHAFT_ELEMENTS = values(ShaftElement)
"""Shaft element kinds: consistent Timoshenko super-elements or Exudyn's beams."""
BOUNDARIES = values(Boundary)
"""Drive boundary kinds: prescribed speed (torsion held) or prescribed torque (free)."""
COUPLINGS = values(HousingCoupling)
"""Housing couplings: rigid ground, bearings in series with the bore compliance, or the
reduced elastic housing as part of the model."""
SERIES_COUPLINGS = values(SeriesCoupling)
"""Series couplings: the static housing with coupling between bores, or each bore alone."""
HOUSING_ELEMENTS = values(HousingElement)
"""Exudyn item of a flexible housing (grounded or on mounts): constant-matrix element on bore
nodes, or `ObjectFFRFreducedOrder` with super-element markers."""
MESH_MODELS = values(MeshModel)
"""Mesh elements: linear mean stiffness, or the full `MeshLaw` for time integration."""
MESH_MISALIGNMENTS = values(MeshMisalignment)
"""Mesh laws of the dynamic model: aligned, or with the static misalignment."""
DOF_SETS = values(DofSet)
"""Coordinates kept in linear analyses: all six per station, or the torsion only."""
MESH_FUNCTIONS = values(MeshFunction)
"""How the nonlinear mesh law is evaluated: Exudyn symbolic (native) or Python callback."""


@dataclass(frozen=True)
class BuildOptions:
    """How a gearbox becomes an Exudyn model.

    Parameters
    ----------
    max_element_length : float, optional
        Largest shaft element length after subdivision (m).
    shaft_elements : {"timoshenko", "beam3d"}, optional
        ``"timoshenko"``: each shaft is one constant-matrix super-element
        (`ObjectGenericODE2`) of consistent Timoshenko beam elements with cubic
        shape functions (small deformation, exact static shape functions);
        ``"beam3d"``: Exudyn's geometrically exact beams
        (`ObjectBeamGeometricallyExact`, linear interpolation: use a finer
        ``max_element_length``). Both give bending in two planes, torsion and
        axial motion; see docs/exudyn_model.md for the measured comparison.
    housing : {"rigid", "series", "flexible"} or None, optional
        Housing coupling; None takes the gearbox's own ``housing``. ``"rigid"``:
        bearings on ground; ``"series"``: bearings in series with the housing's
        static compliance (no housing inertia; the housing-coupling paper's
        comprehensive stiffness, see ``housing_series``); ``"flexible"``: the gearbox's
        `housing_model` (a `ReducedHousing`) in the model, bearings on its bores,
        feet grounded or on the gearbox's `housing_mounts`. See docs/exudyn_model.md.
    housing_series : {"coupled", "per_bore"}, optional
        The ``"series"`` coupling: ``"coupled"`` (default) the housing's exact
        static stiffness on massless bore nodes, coupling between bores included
        (constant bearing laws); ``"per_bore"`` each bearing law in series with
        its own bore's compliance only (`SeriesStiffness`; any law, following
        load and speed). See docs/housing_coupling.md for how much they differ.
    housing_element : {"matrix", "ffrf"}, optional
        Exudyn item of a flexible housing: ``"matrix"`` (default) one
        constant-matrix element (`ObjectGenericODE2`) on a rigid node per bore
        and a modal node, the Craig-Bampton equations exactly; ``"ffrf"``
        Exudyn's `ObjectFFRFreducedOrder` with its frame held, bearings on
        `MarkerSuperElementRigid` markers over virtual bore points (same
        equations, about 23 times the cost per step with 6-point markers; for
        comparison). On mounts the FFRF body's frame is free, with its full
        inertia terms, and the matrix element adds the frame's rigid motion
        (docs/housing_coupling.md).
    housing_points : int, optional
        Virtual points per bore marker of the ``"ffrf"`` element (-): 6 on the
        bore axes, or more on a ring (the many-node marker of a naive build).
    housing_modes : int or None, optional
        Fixed-interface housing modes kept (-); None keeps all of the file.
    input_boundary : {"speed", "torque"}, optional
        ``"speed"`` holds the torsion of the input station (a prescribed speed
        in vibration terms); ``"torque"`` leaves it free (torque driven). With
        engine orders the forced response takes ``"speed"`` as the mean speed
        only and frees the torsion (their torque acts on it), and `simulate`
        requires ``"torque"``; see docs/exudyn_model.md.
    output_boundary : {"speed", "torque"}, optional
        Same for the output station.
    input_position : float or None, optional
        Axial position of the drive on the input shaft (m); default 0.
    output_position : float or None, optional
        Axial position of the load on the output shaft (m); default its end.
    mesh_model : {"linear", "nonlinear"}, optional
        ``"linear"``: each mesh is k_0 c c^T (statics, linearization, linear time
        runs); ``"nonlinear"``: an auxiliary mesh coordinate with the `MeshLaw`
        (time-varying stiffness, transmission error, damping, backlash) evaluated
        natively in time integration (the statics use k_0).
    bearing_laws : {"auto", "compact", "exact", "tangent", "stepwise"}, optional
        Non-constant bearing laws in time integration: per bearing the better of
        the two native forms near the static load (default), their compact closed
        form evaluated natively, the full law in a Python user function (the
        reference, slow), the tangent at the static state, or the full law
        re-linearized at the start of every step (native within the step; see
        `drivetrain_mbs.exudyn_model.bearing_transient`).
    mesh_laws : mapping of str to MeshLaw, optional
        Mesh laws by mesh name replacing the default ones (`mesh_law_for`: the
        pair's stiffness model at the static torque with its mesh harmonics, the
        transmission-error excitation of a potential-energy pair, the pair's
        mesh damping if it has one; no backlash).
    mesh_function : {"symbolic", "python"}, optional
        Evaluation of the nonlinear mesh law: Exudyn's symbolic user function
        (native, default) or a Python callback (for comparison; slower).
    mesh_harmonics : int, optional
        Mesh harmonics kept in the stiffness and transmission-error series (-).
    mesh_misalignment : {"aligned", "static"}, optional
        ``"aligned"`` (default): the mesh laws of aligned pairs, the mesh force at
        the middle of the face. ``"static"``: first the alignment of the gearbox
        (`dm.mesh_alignment` with its default tolerance: f_sh from the static
        deflection plus the pairs' f_ma, iterated with the contact), then every
        mesh element at its load centre and the laws (loaded stiffness and
        transmission error of potential-energy pairs) from the contact with that
        misalignment; `forced_response`, `simulate` and `linearize` use them
        through the built model.
    dofs : {"all", "torsion"}, optional
        Coordinates of the linear analyses (modal, Campbell, forced response):
        all six per station, or only the torsion (a torsional vibration model;
        the statics stay three-dimensional).
    """

    max_element_length: float = 0.025
    shaft_elements: ShaftElement = "timoshenko"
    housing: HousingCoupling | None = None
    housing_series: SeriesCoupling = "coupled"
    housing_element: HousingElement = "matrix"
    housing_points: int = 6
    housing_modes: int | None = None
    input_boundary: Boundary = "speed"
    output_boundary: Boundary = "torque"
    input_position: float | None = None
    output_position: float | None = None
    mesh_model: MeshModel = "linear"
    mesh_laws: dict | None = None
    bearing_laws: BearingLawMode = "auto"
    mesh_function: MeshFunction = "symbolic"
    mesh_harmonics: int = 8
    dofs: DofSet = "all"
    mesh_misalignment: MeshMisalignment = "aligned"

    def __post_init__(self) -> None:
        object.__setattr__(self, "max_element_length", check_real(
            self.max_element_length, "options.max_element_length", unit="m", minimum=0.0,
            strict_minimum=True, plausible=(1e-4, 10.0)))
        check_choice(self.shaft_elements, "options.shaft_elements", SHAFT_ELEMENTS)
        if self.housing is not None:
            check_choice(self.housing, "options.housing", COUPLINGS)
        check_choice(self.housing_series, "options.housing_series", SERIES_COUPLINGS)
        check_choice(self.housing_element, "options.housing_element", HOUSING_ELEMENTS)
        check_int(self.housing_points, "options.housing_points", minimum=3, maximum=2000)
        if self.housing_modes is not None:
            check_int(self.housing_modes, "options.housing_modes", minimum=0, maximum=5000)
        check_choice(self.input_boundary, "options.input_boundary", BOUNDARIES)
        check_choice(self.output_boundary, "options.output_boundary", BOUNDARIES)
        check_choice(self.mesh_model, "options.mesh_model", MESH_MODELS)
        check_choice(self.mesh_function, "options.mesh_function", MESH_FUNCTIONS)
        check_choice(self.bearing_laws, "options.bearing_laws", BEARING_LAW_MODES)
        check_choice(self.dofs, "options.dofs", DOF_SETS)
        check_choice(self.mesh_misalignment, "options.mesh_misalignment", MESH_MISALIGNMENTS)
        check_int(self.mesh_harmonics, "options.mesh_harmonics", minimum=0, maximum=50)
        if self.mesh_laws is not None:
            if not hasattr(self.mesh_laws, "items"):
                raise ModelError("must map mesh names to MeshLaw objects", "options.mesh_laws")
            for name, law in self.mesh_laws.items():
                if not isinstance(law, MeshLaw):
                    raise ModelError("must be a MeshLaw", f"options.mesh_laws.{name}")
        for key in ("input_position", "output_position"):
            if getattr(self, key) is not None:
                object.__setattr__(self, key, check_real(getattr(self, key), f"options.{key}",
                                                         unit="m", minimum=0.0))
