"""Static equilibrium of a built model: Exudyn's solver, or the Newton iteration with
non-constant bearing laws (`bearing_state.solve_nonlinear_static`)."""

from __future__ import annotations

import warnings

import exudyn as exu
import numpy as np

from ..errors import SolverError
from .bearing_state import bearing_displacement, is_native, solve_nonlinear_static
from .laws import BEARING_TO_MODEL
from .settings import solver_settings


def solve(model: BuiltModel) -> tuple[np.ndarray, dict]:
    """Coordinates and bearing loads of the static equilibrium (model in its static phase).

    Parameters
    ----------
    model : BuiltModel
        The model.

    Returns
    -------
    tuple
        (all ODE2 coordinates (m, rad), bearing name -> 6-vector load on the bearing in
        model coordinates (N, N m)).
    """
    laws = {n: model.box.bearings[n].stiffness for n in model.registry.bearings}
    native = all(is_native(law) for law in laws.values())
    q = exudyn_static(model) if native else nonlinear_static(model)
    if not np.all(np.isfinite(q)):
        raise SolverError("static solution is not finite", cause="nan")
    out = exu.OutputVariableType
    loads = {}
    for name, part in model.registry.bearings.items():
        if is_native(laws[name]):
            loads[name] = np.concatenate([model.mbs.GetObjectOutput(part.item, out.ForceLocal),
                                          model.mbs.GetObjectOutput(part.item, out.TorqueLocal)])
        else:  # load on the bearing = minus the reaction on the inner ring
            load = np.zeros(6)
            load[list(BEARING_TO_MODEL)] = -laws[name].forces(
                bearing_displacement(model, name, q), part.extra["speed"])
            loads[name] = load
    return q, loads


def exudyn_static(model: BuiltModel) -> np.ndarray:
    """Exudyn's static solver (constant bearing laws).

    Parameters
    ----------
    model : BuiltModel
        The model.

    Returns
    -------
    numpy.ndarray
        ODE2 coordinates (m, rad).
    """
    settings = solver_settings(model.n_coordinates)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            ok = model.mbs.SolveStatic(settings)
        except Exception as exc:  # Exudyn raises its own SolverError
            raise SolverError(f"static equilibrium failed: {exc}", cause="static_newton") from None
    if not ok:
        raise SolverError("static equilibrium did not converge", cause="static_newton")
    return np.array(model.mbs.systemData.GetODE2Coordinates())


def nonlinear_static(model: BuiltModel) -> np.ndarray:
    """The Newton iteration with the exact bearing laws, its result set into Exudyn.

    Parameters
    ----------
    model : BuiltModel
        The model.

    Returns
    -------
    numpy.ndarray
        ODE2 coordinates, mesh coordinates included (m, rad).
    """
    n = model.n_coordinates
    torques = [(model.coordinate_index(model.registry.drives[role].station), torque)
               for role, torque in model.drive_torques("static").items()]
    held = model.held_coordinates("static")
    stations = solve_nonlinear_static(model, held, np.zeros(n), torques=torques)
    q = np.zeros(len(model.mbs.systemData.GetODE2Coordinates()))
    q[:n] = stations
    for name, mesh in model.registry.meshes.items():
        if mesh.coordinate_node is not None:
            q[model.mbs.GetNodeODE2Index(mesh.coordinate_node)] = model.mesh_vector(name) @ stations
    for config in (exu.ConfigurationType.Current, exu.ConfigurationType.Initial):
        model.mbs.systemData.SetODE2Coordinates(list(q), config)
    return q
