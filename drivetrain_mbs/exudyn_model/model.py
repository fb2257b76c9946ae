"""A built Exudyn gearbox model: solve, linearize, read results by name."""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from drivetrain_base.validation import check_choice
from ..components.excitation import OperatingPoint
from ..errors import ModelError
from ..gearbox import Gearbox
from ..gearbox.operating_state import OperatingState
from .bearing_state import set_bearing_laws
from .containers import matrix
from .damping import damped_law, set_bearing_damping, set_housing_damping, shaft_damping_block
from .frame import ModelFrame
from .matrices import ModelMatrices
from .mesh_friction import set_friction_load
from .mesh_law import MeshLaw
from .options import BuildOptions
from .phase import PHASES, Phase, TransientSetup
from .registry import Registry, Station
from .settings import solver_settings
from .statics import solve
from .time_integration import (TransientSolution, engine_order_function, integrate,
                               set_dalembert)


@dataclass(frozen=True)
class StaticSolution:
    """Raw static solution: all ODE2 coordinates and connector loads.

    Attributes
    ----------
    coordinates : numpy.ndarray
        ODE2 coordinates (model frame; m, rad).
    bearing_loads : dict
        Bearing name -> 6-vector of the load the shaft puts on the bearing,
        (F_x, F_y, F_z, M_x, M_y, M_z) in model coordinates (N, N m).
    mesh_forces : dict
        Mesh name -> compressive normal force along the line of action (N).
    """

    coordinates: np.ndarray
    bearing_loads: dict
    mesh_forces: dict


class BuiltModel(ModelMatrices):
    """The Exudyn model of a gearbox and its name registry.

    Created by `build`; analyses use its methods, so that no code outside
    `drivetrain_mbs.exudyn_model` needs Exudyn item or coordinate numbers.

    One Exudyn system serves every analysis: `set_phase` switches it between the
    static, dynamic (linearization) and transient (time integration) set-ups
    (`drivetrain_mbs.exudyn_model.phase`); `solve_static`, `linearize` and
    `integrate` set their phase themselves.

    Parameters
    ----------
    system_container : exudyn.SystemContainer
        Keeps the Exudyn system alive.
    mbs : exudyn.MainSystem
        The assembled system.
    box : Gearbox
        The gearbox it models.
    operating : OperatingPoint
        Operating point it was built for.
    options : BuildOptions
        Build options.
    frame : ModelFrame
        Housing <-> model frame rotation.
    registry : Registry
        Named parts.
    state : OperatingState
        Speeds, torques and mesh loads at the operating point.

    Attributes
    ----------
    system_container, mbs, box, operating, options, frame, registry, state
        The parameters, unchanged for the model's life.

    Notes
    -----
    The model's changing state, all of it private and declared in ``__init__``:
    the static solution (`static_solution`), the phase last set up (`phase`) and
    the transient set-up it was set up with (`transient_setup`), the native
    bearing forms chosen by ``bearing_laws="auto"`` (`bearing_law_choice`), the
    engine-order load function of the current run, the updates a run calls every
    step (`step_functions`), and caches of Exudyn user functions
    (`cached_user_function`) and shaft stiffness matrices.
    """

    def __init__(self, system_container: exu.SystemContainer, mbs: exu.MainSystem,
                 box: Gearbox, operating: OperatingPoint, options: BuildOptions,
                 frame: ModelFrame, registry: Registry, state: OperatingState) -> None:
        self.system_container = system_container
        self.mbs = mbs
        self.box = box
        self.operating = operating
        self.options = options
        self.frame = frame
        self.registry = registry
        self.state = state
        self._static: StaticSolution | None = None
        self._phase: Phase | None = None
        self._transient = TransientSetup()
        self._bearing_law_choice: dict[str, dict] = {}
        self._excitation_function: object | None = None  # engine-order load of a run
        self._user_functions: dict[Hashable, object] = {}  # Exudyn user functions by key
        self._shaft_stiffness: dict[str, np.ndarray] = {}  # `shaft_stiffness` by group
        self._step_functions: dict[str, Callable[[float], object]] = {}  # run updates per step

    # --- declared state ---------------------------------------------------------------
    @property
    def static_solution(self) -> StaticSolution | None:
        """The last static solution (`solve_static`), None before the first."""
        return self._static

    @property
    def phase(self) -> Phase | None:
        """The phase the Exudyn system was last set up for (`set_phase`), None before."""
        return self._phase

    @property
    def transient_setup(self) -> TransientSetup:
        """Run-up and damping the transient phase was last set up with (default: none)."""
        return self._transient

    @property
    def bearing_law_choice(self) -> dict[str, dict]:
        """Bearing name -> native form chosen by ``bearing_laws="auto"`` and both forms'
        stiffness errors, ``{"law": "compact" or "tangent", "compact": e, "tangent": e}``
        (fractions; inf where a form failed), filled by the transient set-up (a copy)."""
        return dict(self._bearing_law_choice)

    def record_bearing_law_choice(self, name: str, choice: dict) -> None:
        """Record the native form chosen for a bearing (see `bearing_law_choice`).

        Parameters
        ----------
        name : str
            Bearing name.
        choice : dict
            ``{"law": ..., "compact": error, "tangent": error}``.
        """
        self._bearing_law_choice[name] = dict(choice)

    @property
    def step_functions(self) -> tuple[Callable[[float], object], ...]:
        """Updates a run calls at the start of every time step, as f(t) (`set_step_function`)."""
        return tuple(self._step_functions.values())

    def set_step_function(self, key: str, function: Callable[[float], object] | None) -> None:
        """Register (or with None remove) an update called at the start of every time step.

        Parameters
        ----------
        key : str
            What the update belongs to (e.g. ``"bearing_laws"``).
        function : callable or None
            Called as function(t) (s) before each step of a run.
        """
        if function is None:
            self._step_functions.pop(key, None)
        else:
            self._step_functions[key] = function

    def cached_user_function(self, key: Hashable, create: Callable[[], object]) -> object:
        """An Exudyn user function of this model, created once per key.

        Symbolic user functions are compiled against the system; the cache keeps
        each alive and avoids rebuilding it on every transient set-up.

        Parameters
        ----------
        key : hashable
            What the function depends on (e.g. mesh name and law parameters).
        create : callable
            Called without arguments to make the function the first time.

        Returns
        -------
        object
            The cached function.
        """
        if key not in self._user_functions:
            self._user_functions[key] = create()
        return self._user_functions[key]

    # --- coordinates ----------------------------------------------------------------
    @property
    def n_coordinates(self) -> int:
        """Number of structural ODE2 coordinates: the stations', then a flexible housing's (-)."""
        housing = self.registry.housing
        return 6 * len(self.registry.stations()) + (0 if housing is None else housing.size)

    def coordinate_index(self, station: Station) -> int:
        """First ODE2 coordinate index of a station.

        Parameters
        ----------
        station : Station
            A station of the registry.

        Returns
        -------
        int
            Index of u_x; the station's six coordinates follow in `DOFS` order.
        """
        return int(self.mbs.GetNodeODE2Index(station.node))

    def station_indices(self, stations: Sequence[Station]) -> np.ndarray:
        """The ODE2 indices of several stations' coordinates, station by station.

        Parameters
        ----------
        stations : sequence of Station
            Stations of the registry (e.g. a shaft's).

        Returns
        -------
        numpy.ndarray of int, shape (6 n,)
            Six indices per station, in `DOFS` order.
        """
        return np.concatenate([np.arange(6) + self.coordinate_index(st) for st in stations])

    def station_coordinates(self, station: Station, q: np.ndarray) -> np.ndarray:
        """The six coordinates of a station in a coordinate vector (m, rad).

        Parameters
        ----------
        station : Station
            The station.
        q : numpy.ndarray
            Full ODE2 coordinate (or mode-shape) vector (m, rad).

        Returns
        -------
        numpy.ndarray, shape (6,) or (6, ...)
            (u_x, u_y, u_z, theta_x, theta_y, theta_z) in the model frame.
        """
        i = self.coordinate_index(station)
        return q[i:i + 6]

    def held_coordinates(self, phase: Phase = "dynamic") -> list[int]:
        """Coordinates held by the drive boundaries.

        Parameters
        ----------
        phase : {"dynamic", "transient", "static"}
            ``"dynamic"`` (linearization) and ``"transient"`` (time integration):
            the build options' speed boundaries; ``"static"``: one end only, the
            input if it is a speed boundary, else the output, which reacts the
            torque applied at the other end.

        Returns
        -------
        list of int
            ODE2 indices (torsion coordinates of the drive stations).
        """
        drives = self.registry.drives
        if phase == "static":
            end = "input" if drives["input"].boundary == "speed" else "output"
            return [self.coordinate_index(drives[end].station) + 3]
        return [self.coordinate_index(d.station) + 3 for d in drives.values()
                if d.boundary == "speed"]

    def drive_torques(self, phase: Phase) -> dict[str, float]:
        """Torques applied at the drive stations about the model x axis (N m).

        Parameters
        ----------
        phase : {"static", "dynamic", "transient"}
            Analysis phase: statics load the free end, linearization nothing,
            time integration every torque boundary.

        Returns
        -------
        dict
            ``{"input": T, "output": T}`` in model coordinates (N m).
        """
        drives, reg = self.registry.drives, self.registry
        t_in = self.operating.input_torque * reg.shafts[drives["input"].station.shaft].direction
        out_shaft = drives["output"].station.shaft
        t_out = -self.state.shaft_torque[out_shaft] * reg.shafts[out_shaft].direction
        held = set(self.held_coordinates(phase))
        torques = {"input": 0.0, "output": 0.0}
        if phase == "dynamic":
            return torques
        for role, value in (("input", t_in), ("output", t_out)):
            if self.coordinate_index(drives[role].station) + 3 not in held:
                torques[role] = value
        if phase == "static" and torques["input"] and torques["output"]:
            torques["output"] = 0.0  # both ends free: the output torsion is held in statics
        return torques

    def mesh_force(self, name: str, q: np.ndarray) -> float:
        """Compressive mesh force of a static state (N).

        Parameters
        ----------
        name : str
            Mesh name.
        q : numpy.ndarray
            ODE2 coordinates (m, rad); station coordinates first.

        Returns
        -------
        float
            k_0 c . q (N).
        """
        mesh = self.registry.meshes[name]
        return mesh.stiffness * float(self.mesh_vector(name) @ q[:self.n_coordinates])

    # --- phases -----------------------------------------------------------------------
    def set_phase(self, phase: Phase, setup: TransientSetup | None = None) -> None:
        """Set up boundaries, loads, bearing, mesh and shaft laws for an analysis phase.

        Parameters
        ----------
        phase : {"static", "dynamic", "transient"}
            The phase (`drivetrain_mbs.exudyn_model.phase`).
        setup : TransientSetup, optional
            Run-up and damping of a ``"transient"`` phase; default none (constant
            speed, the components' own damping). Only the transient phase takes one.
        """
        check_choice(phase, "phase", PHASES)
        if setup is not None and phase != "transient":
            raise ModelError("only the transient phase takes a TransientSetup", "setup")
        self._phase = phase
        if phase == "transient":
            self._transient = TransientSetup() if setup is None else setup
        damping = self._transient.damping if phase == "transient" else None
        self._set_drives(phase)
        set_bearing_damping(self, phase, damping)  # before the laws: their functions use it
        set_bearing_laws(self, phase)
        set_housing_damping(self, phase, damping)
        self._set_mesh_laws(phase)
        self._set_shaft_damping(phase)
        if phase == "transient":
            self._set_excitations(self._transient.ramp)
        else:
            self._reset_excitations()

    def _set_drives(self, phase: Phase) -> None:
        """Drive constraints (held from the static state) and static torque loads."""
        drives = self.registry.drives
        held = set(self.held_coordinates(phase))
        q = None if self._static is None else self._static.coordinates
        for d in drives.values():
            i = self.coordinate_index(d.station) + 3
            self.mbs.SetObjectParameter(d.constraint, "activeConnector", i in held)
            self.mbs.SetObjectParameter(d.constraint, "offset",
                                        0.0 if q is None or phase == "static" else float(q[i]))
        for role, torque in self.drive_torques(phase).items():
            self.mbs.SetLoadParameter(drives[role].load, "loadVector", [torque, 0.0, 0.0])

    def _set_shaft_damping(self, phase: Phase) -> None:
        """Gyroscopic terms and shaft material damping as damping matrices of the per-shaft
        elements, in time integration only (the linear analyses add both themselves)."""
        setup = self._transient
        mean_speed = self.operating.input_speed + setup.mean_speed_increase
        transient = phase == "transient"
        g = self.gyroscopic(mean_speed) if transient else None
        for entry in self.registry.shafts.values():
            idx = self.station_indices(entry.stations)
            block = g[np.ix_(idx, idx)] if g is not None else np.zeros((len(idx), len(idx)))
            material = shaft_damping_block(self, entry, setup.damping) if transient else None
            if material is not None:
                block = block + material
            self.mbs.SetObjectParameter(entry.lumped, "dampingMatrix", matrix(block))

    def _set_mesh_laws(self, phase: Phase) -> None:
        """Nonlinear mesh model: the native MeshLaw in time integration, k_0 otherwise; flank
        friction (`mesh_friction`) in time integration only."""
        for name, mesh in self.registry.meshes.items():
            if mesh.friction is not None:
                set_friction_load(self, name,
                                  self._ramped_law(name) if phase == "transient" else None)
            if mesh.spring is None:
                continue
            uf = self._mesh_function(name, mesh.spring) if phase == "transient" else 0
            self.mbs.SetObjectParameter(mesh.spring, "springForceUserFunction", uf)

    def _mesh_function(self, name: str, spring: int) -> object:
        """The spring user function of a nonlinear mesh in the current run-up."""
        law = self._ramped_law(name)
        key = ("mesh", name, law.acceleration, law.damping, law.proportional_damping)
        if self.options.mesh_function == "symbolic":
            return self.cached_user_function(key, lambda: CreateSymbolicUserFunction(
                self.mbs, law.symbolic(), "springForceUserFunction", spring))
        return self.cached_user_function(key, law.python_function)

    def _ramped_law(self, name: str) -> MeshLaw:
        """A mesh's law with the mesh-angle acceleration of the current run-up."""
        mesh = self.registry.meshes[name]
        gear = self.box.meshes[name].gear_a
        ratio = abs(self.box.topology.speed_ratio[gear.shaft])
        alpha = self._transient.ramp * np.sign(self.operating.input_speed or 1.0)
        law = damped_law(self, name, mesh.law, self._transient.damping)
        return dataclasses.replace(law, acceleration=gear.teeth * ratio * alpha)

    def _set_excitations(self, ramp: float) -> None:
        """Engine-order input torque (native symbolic load) and d'Alembert loads of a run-up."""
        drive = self.registry.drives["input"]
        function = engine_order_function(self, ramp)
        if function is not None:
            self._excitation_function = function
            self.mbs.SetLoadParameter(drive.excitation, "loadUserFunction", function)
        set_dalembert(self, ramp)

    def _reset_excitations(self) -> None:
        """Remove the time-integration loads (engine orders, d'Alembert) for the other phases."""
        if self._excitation_function is not None:
            self.mbs.SetLoadParameter(self.registry.drives["input"].excitation,
                                      "loadUserFunction", 0)
            self._excitation_function = None
        set_dalembert(self, 0.0)

    # --- analyses ---------------------------------------------------------------------
    def solve_static(self) -> StaticSolution:
        """Static equilibrium under the operating torque (one drive end held).

        Constant bearing laws: Exudyn's static solver. Any other law: the exact
        law in a Newton iteration on the station coordinates
        (`bearing_state.solve_nonlinear_static`), the result set into Exudyn.

        Returns
        -------
        StaticSolution
            Coordinates, bearing loads and mesh forces.
        """
        self.set_phase("static")
        q, loads = solve(self)
        meshes = {name: self.mesh_force(name, q) for name in self.registry.meshes}
        self._static = StaticSolution(q, loads, meshes)
        return self._static

    def linearize(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass, stiffness and damping matrices at the current state (all coordinates).

        Returns
        -------
        tuple of numpy.ndarray
            (M, K, D), each (n_coordinates, n_coordinates), in ODE2 coordinates,
            no constraints applied (see `held_coordinates`).
        """
        housing = self.registry.housing
        if housing is not None and (housing.massless or not housing.bearing_nodes):
            raise ModelError("linear analyses take the rigid, per-bore series or flexible "
                             "coupling with the 'matrix' element (the coupled series housing "
                             "is massless, the FFRF body has a held frame): use "
                             "housing_series='per_bore' or housing_element='matrix'",
                             "options.housing")
        if self.options.mesh_model != "linear":
            raise ModelError("linearization needs the linear mesh model "
                             "(BuildOptions(mesh_model='linear'))", "options.mesh_model")
        self.set_phase("dynamic")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            m, k, d = exu.ComputeLinearizedSystem(self.mbs, solver_settings(self.n_coordinates),
                                                  projectIntoConstraintNullspace=False)[:3]
        return np.asarray(m), np.asarray(k), np.asarray(d)

    def integrate(self, duration: float, step: float,
                  stations: Sequence[tuple[str, float]] = (), spectral_radius: float = 0.9,
                  start_from_static: bool = True, ramp: float = 0.0,
                  progress: Callable[[float], object] | None = None,
                  damping: DampingSpec | None = None,
                  steady_from: float | None = None) -> TransientSolution:
        """Time integration from the static equilibrium (see `time_integration.integrate`).

        Parameters
        ----------
        duration : float
            Simulated time (s).
        step : float
            Fixed time step (s).
        stations : sequence of (str, float), optional
            (shaft, position) pairs whose coordinates are recorded (-, m).
        spectral_radius : float, optional
            Generalized-alpha spectral radius at infinite frequency (-).
        start_from_static : bool, optional
            Start from the static solution (solved first if needed) at rest.
        ramp : float, optional
            Angular acceleration of the nominal input speed for a run-up (rad/s^2).
        progress : callable, optional
            Called as progress(t) about a hundred times during the run (s).
        damping : DampingSpec, optional
            Damping of the run (shafts, meshes, bearings; see `damping`); default the
            components' own damping only.
        steady_from : float, optional
            Start at this time in the linear steady state (`steady_state`) and
            integrate ``duration`` from there (s); default from the static state at t = 0.

        Returns
        -------
        TransientSolution
            Recorded histories.
        """
        if damping is not None and getattr(damping, "modal_ratio", 0.0):
            raise ModelError("a modal damping ratio has no time-domain equivalent here; use "
                             "shaft, mesh and bearing damping", "damping.modal_ratio")
        setup = TransientSetup(float(ramp), float(duration), damping)
        return integrate(self, setup, step, stations, spectral_radius, start_from_static,
                         progress, steady_from)
