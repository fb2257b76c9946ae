"""Time integration of a built model (generalized-alpha from the static state).

`BuiltModel.integrate` runs it; ``model: BuiltModel`` annotations here and in the
other helper modules name the model's class without importing it (its module
imports them).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from drivetrain_base.validation import check_real
from ..errors import ModelError, SolverError
from ..components.bearings.series_stiffness import SeriesStiffness
from .bearing_state import is_native
from .housing import point_accelerations
from .kinematics import mesh_coefficients, shaft_transform
from .phase import TransientSetup
from .settings import solver_settings
from .steady_state import SteadyState, steady_state

NEWTON_RELATIVE_TOLERANCE = 1e-6
"""Relative Newton tolerance of a time integration (-): a step is converged when its
residual is below this fraction of the step's initial (predictor) residual, or below the
absolute tolerance. Exudyn's default 1e-8 takes 1.9 modified-Newton iterations per step
on vehicle_3axis at 5e-6 s (every iteration one residual: mass-matrix product and every
item's forces); 1e-6 takes 1.005 and costs 0.71 times as much per step (40-mode flexible
housing), while the RMS of every gear acceleration, mesh force and housing-point
acceleration moves by at most 0.005 % (0.03 s runs; ``python
benchmarks/housing_transient.py`` prints both). A step the first iteration does not
converge still iterates."""


@dataclass(frozen=True)
class TransientSolution:
    """Raw time-integration output of a built model (model frame).

    Attributes
    ----------
    time : numpy.ndarray
        Output times (s).
    mesh_forces : dict
        Mesh name -> compressive normal force history (N).
    bearing_loads : dict
        Bearing name -> (n, 6) load histories on the bearing, model coordinates (N, N m).
    gears : dict
        Gear name -> (n, 6): translational acceleration (m/s^2) and angular velocity
        deviation from the nominal spin (rad/s) of its station.
    stations : dict
        (shaft, position) -> (n, 6) coordinate histories of the requested stations
        (m, rad; torsion as the deviation from the nominal spin).
    seconds_per_step : float
        Measured wall time per time step (s).
    housing_points : dict
        Measuring point of a flexible housing -> (n, 3) acceleration, housing frame
        (m/s^2); empty otherwise.
    housing_velocity : numpy.ndarray or None
        (n, m) velocities of the housing's own coordinates (bore-centre motions in
        the housing frame, modal) (m/s, rad/s, 1/s); None without a housing.
    mount_loads : dict
        Foot of a housing on mounts -> (n, 6) load the housing puts on the mount,
        model coordinates (N, N m); empty otherwise.
    bearing_motion : dict
        Bearing name -> (n, 15): the connector's relative displacement and rotation in
        its local frame (journal relative to the bore node or ground: what the bearing
        law sees), its relative displacement in the model frame and the journal
        station's coordinates (m, rad).
    """

    time: np.ndarray
    mesh_forces: dict
    bearing_loads: dict
    gears: dict
    stations: dict
    seconds_per_step: float
    housing_points: dict = field(default_factory=dict)
    housing_velocity: np.ndarray | None = None
    mount_loads: dict = field(default_factory=dict)
    bearing_motion: dict = field(default_factory=dict)


def integrate(model: BuiltModel, setup: TransientSetup, step: float,
              stations: Sequence[tuple[str, float]] = (), spectral_radius: float = 0.9,
              start_from_static: bool = True,
              progress: Callable[[float], object] | None = None,
              steady_from: float | None = None) -> TransientSolution:
    """Time integration (generalized-alpha) from the static equilibrium or the steady state.

    Parameters
    ----------
    model : BuiltModel
        The model.
    setup : TransientSetup
        Duration, run-up and damping of the run. A run-up's angular acceleration
        of the nominal input speed (rad/s^2): mesh and engine angles follow it,
        d'Alembert loads J alpha act on every inertia, the gyroscopic matrix is
        taken at the mean speed.
    step : float
        Fixed time step (s).
    stations : sequence of (str, float), optional
        (shaft, position) pairs whose coordinates are recorded (-, m).
    spectral_radius : float, optional
        Generalized-alpha spectral radius at infinite frequency (-).
    start_from_static : bool, optional
        Start from the static solution (solved first if needed) at rest.
    progress : callable, optional
        Called as progress(t) about a hundred times during the run (s).
    steady_from : float, optional
        Start at this time (s) in the linear steady state of the engine orders and mesh
        laws (`steady_state`; constant speed only) and integrate ``setup.duration`` from
        there; default: from the static state at rest at t = 0.

    Returns
    -------
    TransientSolution
        Recorded histories.
    """
    if (start_from_static or steady_from is not None) and model.static_solution is None:
        model.solve_static()
    if steady_from is not None and setup.ramp != 0.0:
        raise ModelError("a run-up has no steady state: start it from the static state",
                         "start")
    first = model.mbs.systemData.NumberOfSensors()
    sensors = _add_sensors(model, stations)
    try:
        return _run(model, setup, sensors, step, spectral_radius, start_from_static, progress,
                    steady_from)
    finally:  # a run's sensors go with it: kept, every later run would evaluate them too
        _remove_sensors(model, first)


def _remove_sensors(model, first: int) -> None:
    """Delete the sensors from number ``first`` on (the last ones first: no renumbering)."""
    for number in range(model.mbs.systemData.NumberOfSensors() - 1, first - 1, -1):
        model.mbs.DeleteSensor(number)


def _run(model, setup: TransientSetup, sensors: dict, step: float, spectral_radius: float,
         start_from_static: bool, progress, steady_from: float | None) -> TransientSolution:
    """The time integration of `integrate` with its sensors added."""
    duration = setup.duration
    try:
        model.set_phase("transient", setup)
        ss = _transient_settings(model, duration, step, spectral_radius)
        _set_progress(model, progress, duration)
        if steady_from is not None:
            _set_steady_start(model, ss, steady_state(model, steady_from))
        elif start_from_static:
            model.mbs.systemData.SetODE2Coordinates(list(model.static_solution.coordinates),
                                                   exu.ConfigurationType.Initial)
        start = time.perf_counter()
        ok, reason = _solve(model, ss)
        elapsed = time.perf_counter() - start
    finally:
        model.mbs.SetPreStepUserFunction(0)
    if not ok:
        raise SolverError(f"time integration failed: {reason}",
                          time=float(model.mbs.systemData.GetTime()), cause="dynamic_newton")
    return _collect(model, sensors, elapsed / max(int(round(duration / step)), 1))


def _set_steady_start(model, ss: exu.SimulationSettings, state: SteadyState) -> None:
    """Initial coordinates, velocities and start time of a run from the steady state."""
    data = model.mbs.systemData
    data.SetODE2Coordinates(list(state.coordinates), exu.ConfigurationType.Initial)
    data.SetODE2Coordinates_t(list(state.velocities), exu.ConfigurationType.Initial)
    ss.timeIntegration.startTime = state.time
    ss.timeIntegration.endTime = state.time + ss.timeIntegration.endTime


def _solve(model, settings) -> tuple[bool, str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            return bool(model.mbs.SolveDynamic(settings)), "Newton iteration did not converge"
        except Exception as exc:
            return False, str(exc)


def _set_progress(model, progress, duration: float) -> None:
    updates = model.step_functions  # e.g. bearing laws re-linearized every step
    if progress is None and not updates:
        model.mbs.SetPreStepUserFunction(0)
        return
    state = {"next": 0.0 if progress is not None else np.inf}

    def pre_step(mbs, t):
        for update in updates:
            update(t)
        if t >= state["next"]:
            progress(t)
            state["next"] = t + duration / 100.0
        return True

    model.mbs.SetPreStepUserFunction(pre_step)


def engine_order_function(model: BuiltModel, ramp: float) -> object | None:
    """The engine-order input torque as a native symbolic load function, if any.

    Parameters
    ----------
    model : BuiltModel
        The model.
    ramp : float
        Angular acceleration of the nominal input speed (rad/s^2).

    Returns
    -------
    object or None
        The ``loadUserFunction`` of the input's excitation load, T(t) = sum a_n
        cos(n phi(t) + p_n) about the model x axis; None without engine orders or
        with a speed-held input.
    """
    drive = model.registry.drives["input"]
    excitation = model.operating.excitation
    if excitation is None or drive.boundary != "torque":
        return None
    sym = exu.symbolic
    speed0 = model.operating.input_speed
    direction = model.registry.shafts[drive.station.shaft].direction
    harmonics = list(zip(excitation.orders, excitation.amplitudes, excitation.phases))

    def torque(mbs, t, load):
        phi = speed0 * t + 0.5 * ramp * t * t
        total = sym.Real(0.0)
        for n, a, p in harmonics:
            total = total + a * sym.cos(n * phi + p)
        return direction * total

    return CreateSymbolicUserFunction(model.mbs, torque, "loadUserFunction", drive.excitation)


def set_dalembert(model: BuiltModel, ramp: float) -> None:
    """Loads -M a_nom of the nominal angular acceleration on every shaft's inertia.

    Parameters
    ----------
    model : BuiltModel
        The model.
    ramp : float
        Angular acceleration of the nominal input speed (rad/s^2); 0 removes the loads.
    """
    for name, entry in model.registry.shafts.items():
        n = 6 * len(entry.stations)
        if ramp == 0.0:
            model.mbs.SetObjectParameter(entry.lumped, "forceVector", [0.0] * n)
            continue
        spin = ramp * model.box.topology.speed_ratio[name] * entry.direction
        a = np.zeros(n)
        a[3::6] = spin
        t = shaft_transform(len(entry.stations), entry.direction)
        m_shaft = t.T @ entry.fe.mass @ t
        m_lumped = np.asarray(model.mbs.GetObjectParameter(entry.lumped, "massMatrix")
                              .Convert2DenseMatrix())
        force = -(m_shaft + m_lumped) @ a
        model.mbs.SetObjectParameter(entry.lumped, "forceVector", force.tolist())


def _needs_motion(model, name: str) -> bool:
    """Whether a bearing's motion is recorded: it gives stiffness or bore-deformation signals
    (`analyses.stiffness_signals`: a housing, a series law or a load/speed-dependent law).
    Sensors cost time every step (about a sixth of a flexible-vehicle step's CPU,
    docs/housing_coupling.md "Speed"), so constant bearings in a rigid housing get none."""
    law = model.box.bearings[name].stiffness
    return (model.registry.housing is not None or isinstance(law, SeriesStiffness)
            or not is_native(law))


def _add_sensors(model, stations) -> dict:
    """Sensors (stored in memory) for bearing loads, mesh forces, gears and chosen stations."""
    out = exu.OutputVariableType
    add = (lambda **kw: model.mbs.AddSensor(ii.SensorObject(storeInternal=True, **kw)))
    node = (lambda n, kind: model.mbs.AddSensor(ii.SensorNode(
        nodeNumber=n, storeInternal=True, outputVariableType=kind)))
    sensors = {"bearings": {n: (add(objectNumber=p.item, outputVariableType=out.ForceLocal),
                                add(objectNumber=p.item, outputVariableType=out.TorqueLocal))
                            for n, p in model.registry.bearings.items()},
               "motion": {n: (add(objectNumber=p.item, outputVariableType=out.DisplacementLocal),
                              add(objectNumber=p.item, outputVariableType=out.Rotation),
                              add(objectNumber=p.item, outputVariableType=out.Displacement),
                              node(p.station.node, out.Coordinates))
                          for n, p in model.registry.bearings.items()
                          if _needs_motion(model, n)},
               "meshes": {}, "stations": {},
               "gears": {g: (node(p.station.node, out.Acceleration),
                             node(p.station.node, out.AngularVelocity))
                         for g, p in model.registry.gears.items()}}
    for name, mesh in model.registry.meshes.items():
        if mesh.spring is not None:
            sensors["meshes"][name] = add(objectNumber=mesh.spring, outputVariableType=out.Force)
        else:
            sensors["meshes"][name] = tuple(node(model.registry.gears[g].station.node,
                                                 out.Coordinates) for g in mesh.gears)
    for shaft, position in stations:
        station = model.registry.shafts[shaft].station(position)
        sensors["stations"][(shaft, position)] = node(station.node, out.Coordinates)
    if model.registry.housing is not None:
        sensors["housing"] = [node(n, out.Coordinates_tt) for n in model.registry.housing.nodes]
        sensors["housing_t"] = [node(n, out.Coordinates_t) for n in model.registry.housing.nodes]
        sensors["mounts"] = {f: (add(objectNumber=c, outputVariableType=out.ForceLocal),
                                 add(objectNumber=c, outputVariableType=out.TorqueLocal))
                             for f, c in getattr(model.registry.housing, "mounts", {}).items()}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        model.mbs.Assemble()
    return sensors


def _collect(model, sensors: dict, per_step: float) -> TransientSolution:
    """Histories from the sensors; non-finite values are a solver failure."""
    data = model.mbs.GetSensorStoredData
    bearings = {n: np.hstack([data(f)[:, 1:], data(m)[:, 1:]])
                for n, (f, m) in sensors["bearings"].items()}
    gears = {g: np.hstack([data(a)[:, 1:], data(w)[:, 1:]]) for g, (a, w) in sensors["gears"].items()}
    t = data(next(iter(sensors["gears"].values()))[0])[:, 0] if gears else None
    meshes = {}
    for name, sensor in sensors["meshes"].items():
        if isinstance(sensor, tuple):
            mesh = model.registry.meshes[name]
            sa, sb = (model.registry.gears[g].station for g in mesh.gears)
            c = mesh_coefficients(mesh.contact, mesh.line_of_action, sa.point, sb.point)
            qa, qb = (data(s)[:, 1:] for s in sensor)
            meshes[name] = mesh.stiffness * (np.hstack([qa, qb]) @ c)
        else:
            meshes[name] = data(sensor)[:, 1]
    stations = {key: data(s)[:, 1:] for key, s in sensors["stations"].items()}
    arrays = list(meshes.values()) + list(bearings.values()) + list(gears.values())
    housing, velocity = {}, None
    if "housing" in sensors:
        entry = model.registry.housing
        q_tt = np.hstack([data(s)[:, 1:] for s in sensors["housing"]])
        housing = point_accelerations(entry, q_tt)
        velocity = entry.housing_coordinates(
            np.hstack([data(s)[:, 1:] for s in sensors["housing_t"]]).T).T
        arrays += list(housing.values()) + [velocity]
    mounts = {n: np.hstack([data(f)[:, 1:], data(m)[:, 1:]])
              for n, (f, m) in sensors.get("mounts", {}).items()}
    motion = {n: np.hstack([data(s)[:, 1:] for s in group])
              for n, group in sensors["motion"].items()}
    arrays += list(mounts.values()) + list(motion.values())
    if not all(np.all(np.isfinite(v)) for v in arrays):
        raise SolverError("time integration produced non-finite values", cause="nan")
    return TransientSolution(t, meshes, bearings, gears, stations, per_step, housing, velocity,
                             mounts, motion)


def time_per_step(model: BuiltModel, n_steps: int = 500, step: float = 2e-5) -> float:
    """Measured wall time of one implicit time step of a built model (s).

    Generalized-alpha with modified Newton on the linear model in its dynamic
    phase (speed boundaries held), no loads; for benchmarks only.

    Parameters
    ----------
    model : BuiltModel
        The model.
    n_steps : int, optional
        Number of steps timed (-).
    step : float, optional
        Step size (s).

    Returns
    -------
    float
        Seconds per step.
    """
    model.set_phase("dynamic")
    ss = _time_settings(model, n_steps, step)
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        model.mbs.SolveDynamic(ss)
    return (time.perf_counter() - start) / n_steps


def _time_settings(model, n_steps: int, step: float) -> exu.SimulationSettings:
    """Quiet generalized-alpha settings with modified Newton for n steps of a given size."""
    ss = solver_settings(model.n_coordinates)
    ss.timeIntegration.numberOfSteps = n_steps
    ss.timeIntegration.endTime = n_steps * step
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.newton.useModifiedNewton = True
    ss.timeIntegration.newton.absoluteTolerance = 1e-6
    return ss


def _transient_settings(model, duration: float, step: float,
                        spectral_radius: float) -> exu.SimulationSettings:
    check_real(duration, "duration", unit="s", minimum=0.0, strict_minimum=True)
    check_real(step, "step", unit="s", minimum=0.0, strict_minimum=True, maximum=duration)
    check_real(spectral_radius, "spectral_radius", unit="-", minimum=0.0, maximum=1.0)
    ss = _time_settings(model, int(round(duration / step)), step)
    # the sparse solver halves the step cost of the EV model already (270 coordinates)
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.timeIntegration.generalizedAlpha.spectralRadius = spectral_radius
    ss.timeIntegration.newton.relativeTolerance = NEWTON_RELATIVE_TOLERANCE
    ss.solution.sensors.writePeriod = step
    housing = model.registry.housing
    if housing is not None and housing.massless:  # singular mass matrix: start at rest
        ss.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
    return ss
