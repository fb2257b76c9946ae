"""A built Exudyn gearbox model: solve, linearize, read results by name."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, SolverError
from .damping import damped_law, set_bearing_damping, set_housing_damping, shaft_damping_block
from .matrices import ModelMatrices
from .registry import Registry, Station
from .time_integration import TransientSolution, _python_mesh, time_per_step  # noqa: F401 (re-exported)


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
    """

    def __init__(self, system_container, mbs, box, operating, options, frame, registry: Registry,
                 state) -> None:
        self.system_container = system_container
        self.mbs = mbs
        self.box = box
        self.operating = operating
        self.options = options
        self.frame = frame
        self.registry = registry
        self.state = state
        self._static: StaticSolution | None = None
        self._user_functions: dict = {}
        self._mesh_functions: dict = {}
        self._ramp = (0.0, 0.0)  # input angular acceleration (rad/s^2), duration (s) of a run-up
        self._damping = None  # DampingSpec of time integration (None: the components' own)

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

    def held_coordinates(self, phase: str = "dynamic") -> list[int]:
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

    def drive_torques(self, phase: str) -> dict[str, float]:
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

    # --- static solution -------------------------------------------------------------
    def _set_phase(self, phase: str) -> None:
        """Boundaries, loads, bearing laws and mesh laws of an analysis phase."""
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
        set_bearing_damping(self, phase, self._damping)  # before the laws: their functions use it
        self._set_bearing_laws(phase)
        set_housing_damping(self, phase, self._damping)
        self._set_mesh_laws(phase)
        self._set_shaft_damping(phase)
        if phase != "transient":
            from .time_integration import reset_excitations
            reset_excitations(self)

    def _set_shaft_damping(self, phase: str) -> None:
        """Gyroscopic terms and shaft material damping as damping matrices of the per-shaft
        elements, in time integration only (the linear analyses add both themselves)."""
        from .builder import matrix
        alpha, duration = self._ramp
        mean_speed = self.operating.input_speed + 0.5 * alpha * duration
        transient = phase == "transient"
        g = self.gyroscopic(mean_speed) if transient else None
        for entry in self.registry.shafts.values():
            idx = np.concatenate([np.arange(6) + self.coordinate_index(st) for st in entry.stations])
            block = g[np.ix_(idx, idx)] if g is not None else np.zeros((len(idx), len(idx)))
            material = shaft_damping_block(self, entry, self._damping) if transient else None
            if material is not None:
                block = block + material
            self.mbs.SetObjectParameter(entry.lumped, "dampingMatrix", matrix(block))

    def _set_mesh_laws(self, phase: str) -> None:
        """Nonlinear mesh model: the native MeshLaw in time integration, k_0 otherwise."""
        from exudyn.advancedUtilities import CreateSymbolicUserFunction
        for name, mesh in self.registry.meshes.items():
            if mesh.spring is None:
                continue
            if phase == "transient":
                law = self._ramped_law(name)
                key = (name, law.acceleration, law.damping, law.proportional_damping)
                if key not in self._mesh_functions:
                    self._mesh_functions[key] = (
                        CreateSymbolicUserFunction(self.mbs, law.symbolic(),
                                                   "springForceUserFunction", mesh.spring)
                        if self.options.mesh_function == "symbolic" else _python_mesh(law))
                uf = self._mesh_functions[key]
            else:
                uf = 0
            self.mbs.SetObjectParameter(mesh.spring, "springForceUserFunction", uf)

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
        from .statics import solve
        self._set_phase("static")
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
        import exudyn as exu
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
        self._set_phase("dynamic")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            m, k, d = exu.ComputeLinearizedSystem(self.mbs, solver_settings(self.n_coordinates),
                                                  projectIntoConstraintNullspace=False)[:3]
        return np.asarray(m), np.asarray(k), np.asarray(d)

    def integrate(self, duration: float, step: float, stations=(), spectral_radius: float = 0.9,
                  start_from_static: bool = True, ramp: float = 0.0, progress=None,
                  damping=None):
        """Time integration from the static equilibrium (see `transient.integrate`).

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

        Returns
        -------
        TransientSolution
            Recorded histories.
        """
        from .time_integration import integrate
        if damping is not None and getattr(damping, "modal_ratio", 0.0):
            raise ModelError("a modal damping ratio has no time-domain equivalent here; use "
                             "shaft, mesh and bearing damping", "damping.modal_ratio")
        self._damping = damping
        try:
            return integrate(self, duration, step, stations, spectral_radius, start_from_static,
                             ramp, progress)
        finally:
            self._damping = None

    def _ramped_law(self, name: str):
        """A mesh's law with the mesh-angle acceleration of the current run-up."""
        import dataclasses
        mesh = self.registry.meshes[name]
        gear = self.box.meshes[name].gear_a
        ratio = abs(self.box.topology.speed_ratio[gear.shaft])
        alpha = self._ramp[0] * np.sign(self.operating.input_speed or 1.0)
        law = damped_law(self, name, mesh.law, self._damping)
        return dataclasses.replace(law, acceleration=gear.teeth * ratio * alpha)

    def _set_bearing_laws(self, phase: str) -> None:
        from .bearing_state import set_bearing_laws
        set_bearing_laws(self, phase)



def solver_settings(n_coordinates: int = 0):
    """Exudyn simulation settings for static solves and linearization (no files, quiet).

    Parameters
    ----------
    n_coordinates : int, optional
        System size; above 600 coordinates the sparse linear solver is used.

    Returns
    -------
    exudyn.SimulationSettings
        The settings.
    """
    import exudyn as exu
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.staticSolver.verboseMode = 0
    ss.staticSolver.numberOfLoadSteps = 1
    # Residuals are forces (N). With supports near 1e12 N/m the numerical Jacobian of the
    # geometric terms limits Newton to ~1e-8 of the load: accept 1e-7 of the initial residual.
    ss.staticSolver.newton.absoluteTolerance = 1e-6
    ss.staticSolver.newton.relativeTolerance = 1e-7
    ss.linearSolver.solverType = (exu.LinearSolverType.EigenSparse if n_coordinates > 600
                                  else exu.LinearSolverType.EXUdense)
    return ss
