"""Named signals of a time-domain run from the model's raw histories (housing frame)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from ..exudyn_model.housing import surface_normal

from ..signal_names import SignalName
from .stiffness_signals import stiffness_signals

if TYPE_CHECKING:
    from ..exudyn_model.model import BuiltModel
    from ..exudyn_model.time_integration import TransientSolution


def named_signals(model: BuiltModel, raw: TransientSolution) -> tuple[dict, dict]:
    """Gear, mesh, bearing (loads, stiffness, bore deformation), probe, housing-point and
    mount signals with their units.

    Parameters
    ----------
    model : BuiltModel
        The model that ran.
    raw : TransientSolution
        Its raw histories (model frame).

    Returns
    -------
    tuple of dict
        (signal name -> samples, signal name -> unit); names as in `TimeResponse`.
    """
    signals, units = {}, {}

    def put(name: SignalName, values, unit: str) -> None:
        key = str(name)
        signals[key], units[key] = np.asarray(values, dtype=float), unit

    _gears(model, raw, put)
    for mesh, force in raw.mesh_forces.items():
        put(SignalName("mesh", mesh, "force"), force, "N")
    _bearings(model, raw, put)
    stiffness_signals(model, raw, put)
    for (shaft, position), hist in raw.stations.items():
        u = model.frame.to_housing(hist[:, :3])
        for k, axis in enumerate("xyz"):
            put(SignalName("probe", f"{shaft}@{position * 1e3:g}", "u", axis), u[:, k], "m")
    _housing_points(model, raw, put)
    for foot, loads in raw.mount_loads.items():   # a housing on mounts: load on each mount
        f = model.frame.to_housing(loads[:, :3])
        for k, axis in enumerate("xyz"):
            put(SignalName("mount", foot, "force", axis), f[:, k], "N")
    return signals, units


def _gears(model, raw, put) -> None:
    """Accelerations, bending acceleration along the first mesh's line of action, torsion."""
    box = model.box
    for gear, hist in raw.gears.items():
        acc = model.frame.to_housing(hist[:, :3])
        for k, axis in enumerate("xyz"):
            put(SignalName("gear", gear, "acceleration", axis), acc[:, k], "m/s^2")
        mesh = next((m for m, p in box.meshes.items() if gear in (p.gear_a.name, p.gear_b.name)),
                    None)
        if mesh is not None:
            n = model.state.meshes[mesh].line_of_action
            axis = np.array(box.shafts[box.gears[gear].shaft].axis)
            n_t = n - n.dot(axis) * axis
            put(SignalName("gear", gear, "bending_acceleration"), acc @ (n_t / np.linalg.norm(n_t)),
                "m/s^2")
        spin = hist[:, 3] * model.registry.shafts[box.gears[gear].shaft].direction
        put(SignalName("gear", gear, "speed_fluctuation"), spin - spin.mean(), "rad/s")


def _bearings(model, raw, put) -> None:
    """Bearing force components, axial and radial parts."""
    box = model.box
    for bearing, loads in raw.bearing_loads.items():
        f = model.frame.to_housing(loads[:, :3])
        axis = np.array(box.shafts[box.bearings[bearing].shaft].axis)
        axial = f @ axis
        for k, name in enumerate("xyz"):
            put(SignalName("bearing", bearing, "force", name), f[:, k], "N")
        put(SignalName("bearing", bearing, "force", "axial"), axial, "N")
        put(SignalName("bearing", bearing, "force", "radial"),
            np.linalg.norm(f - np.outer(axial, axis), axis=1), "N")


def _housing_points(model, raw, put) -> None:
    """Measuring-point accelerations of a coupled housing: normal component and x, y, z."""
    if not raw.housing_points:
        return
    housing = model.registry.housing.housing
    for name, acc in raw.housing_points.items():
        normal = surface_normal(housing, housing.measuring_points[name].position)
        put(SignalName("housing", name, "acceleration"), acc @ normal, "m/s^2")
        for k, axis in enumerate("xyz"):
            put(SignalName("housing", name, "acceleration", axis), acc[:, k], "m/s^2")
