"""Cost per time step of a model and its split into housing, mesh laws, bearings, shafts.

For benchmarks only: every figure is a measured wall time of short runs of model
variants built from the same gearbox (the cheapest of ``repeats`` runs):

- housing: the run minus the same run with a rigid housing;
- mesh laws: rigid housing, nonlinear mesh laws minus linear mesh elements;
- bearings: the marginal cost of the bearing connectors, measured by adding a
  second connector per bearing with 1e-9 of its stiffness and damping (the same
  work, no change to the motion);
- shafts and solver: the rest (shaft and inertia elements, linear mesh
  elements, drives, the factorization and time-integration overhead).
"""

from __future__ import annotations

import dataclasses
import warnings

import exudyn.itemInterface as ii
import numpy as np

from ..gearbox import Gearbox
from .builder import build
from .model import BuiltModel
from .options import BuildOptions


def seconds_per_step(model: BuiltModel, duration: float, step: float, repeats: int = 2) -> float:
    """Cheapest measured wall time per step of short runs of a built model (s).

    Parameters
    ----------
    model : BuiltModel
        The model.
    duration : float
        Simulated time of each run (s).
    step : float
        Time step (s).
    repeats : int, optional
        Runs measured (-).

    Returns
    -------
    float
        Seconds per step.
    """
    return min(model.integrate(duration, step).seconds_per_step for _ in range(repeats))


def duplicate_bearings(model: BuiltModel, scale: float = 1e-9) -> None:
    """Add a second, scaled-down connector beside every bearing connector (benchmarks).

    Parameters
    ----------
    model : BuiltModel
        The model; it is changed.
    scale : float, optional
        Factor on stiffness and damping of the copies (-).
    """
    for part in model.registry.bearings.values():
        params = model.mbs.GetObject(part.item)
        k = scale * np.asarray(params["stiffness"])
        d = scale * np.asarray(params["damping"])
        model.mbs.AddObject(ii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=list(params["markerNumbers"]), stiffness=k.tolist(), damping=d.tolist()))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        model.mbs.Assemble()


def step_cost_split(box: Gearbox, options: BuildOptions, duration: float = 0.01,
                    step: float = 2e-5) -> dict:
    """Cost per step of a run and its split (see the module documentation).

    Parameters
    ----------
    box : Gearbox
        The gearbox (with its operating point).
    options : BuildOptions
        Options of the full run (housing coupling, nonlinear mesh model).
    duration : float, optional
        Simulated time of each measured run (s).
    step : float, optional
        Time step (s).

    Returns
    -------
    dict
        Seconds per step: ``total``, ``housing``, ``mesh_laws``, ``bearings``,
        ``shafts_and_solver``.
    """
    total = seconds_per_step(build(box, options=options), duration, step)
    rigid = dataclasses.replace(options, housing="rigid")
    t_rigid = seconds_per_step(build(box, options=rigid), duration, step)
    linear = dataclasses.replace(rigid, mesh_model="linear")
    t_linear = seconds_per_step(build(box, options=linear), duration, step)
    doubled = build(box, options=linear)
    duplicate_bearings(doubled)
    bearings = max(seconds_per_step(doubled, duration, step) - t_linear, 0.0)
    return {"total": total, "housing": total - t_rigid, "mesh_laws": t_rigid - t_linear,
            "bearings": bearings, "shafts_and_solver": t_linear - bearings}
