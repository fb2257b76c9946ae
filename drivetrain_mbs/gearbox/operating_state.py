"""Speeds, torques and static mesh loads of a gearbox at an operating point.

Lossless power flow along the torque path: every shaft on the path carries
T_s = T_in / r_s, r_s = omega_s / omega_in its signed speed ratio; shafts off
the path (idler branches without load) carry no torque.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drivetrain_base.namemap import NameMap
from .checks import mesh_frame


@dataclass(frozen=True)
class MeshState:
    """Static state of one mesh.

    Attributes
    ----------
    name : str
        Mesh name.
    driving_gear : str
        Gear on the input side of the mesh.
    mesh_frequency : float
        Tooth-mesh frequency (Hz).
    torque_a : float
        Torque of the mesh on gear A about gear A's shaft axis (N m).
    tangential_force : float
        Nominal tangential force F_t = |T_A| / (d_A / 2) at the reference
        circle, transverse plane (ISO 6336-1) (N).
    normal_force : float
        Normal tooth force along the line of action, F_bn = |T_A| / (r_bA cos(beta_b)) (N).
    flank : int
        Loaded flank of gear A (+1 or -1, see `GearPair.line_of_action`).
    line_of_action : numpy.ndarray
        Unit vector of the force of gear A on gear B, housing frame (-).
    center_direction : numpy.ndarray
        Unit vector from gear A's axis to gear B's axis (-).
    pitch_point : numpy.ndarray
        Working pitch point at the middle of the common face width, housing frame (m).
    """

    name: str
    driving_gear: str
    mesh_frequency: float
    torque_a: float
    tangential_force: float
    normal_force: float
    flank: int
    line_of_action: np.ndarray
    center_direction: np.ndarray
    pitch_point: np.ndarray


@dataclass(frozen=True)
class OperatingState:
    """Derived operating state of a gearbox.

    Attributes
    ----------
    operating : OperatingPoint
        The operating point it was derived for.
    shaft_speed : NameMap of float
        Speed of each shaft about its own axis (rad/s).
    shaft_torque : NameMap of float
        Torque carried by each shaft about its own axis (N m): the drive torque
        entering it on the torque path, 0 off the path.
    meshes : NameMap of MeshState
        Static state of each mesh.
    output_speed : float
        Output shaft speed (rad/s).
    output_torque : float
        Torque the output delivers to the load, about the output axis (N m).
    """

    operating: object
    shaft_speed: NameMap[float]
    shaft_torque: NameMap[float]
    meshes: NameMap[MeshState]
    output_speed: float
    output_torque: float


def compute_operating_state(box, op) -> OperatingState:
    """Derive shaft speeds and torques and mesh loads.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    op : OperatingPoint
        Input speed and torque.

    Returns
    -------
    OperatingState
        The derived state.
    """
    topo = box.topology
    on_path = set(topo.path)
    speed = {s: op.input_speed * r for s, r in topo.speed_ratio.items()}
    torque = {s: (op.input_torque / r if s in on_path else 0.0) for s, r in topo.speed_ratio.items()}
    meshes = {name: _mesh_state(box, box.meshes[name], topo, speed, torque) for name in box.meshes}
    out = box.output_shaft
    return OperatingState(op, NameMap(speed.items()), NameMap(torque.items()),
                          NameMap(meshes.items()), speed[out], torque[out])


def _mesh_state(box, mesh, topo, speed, torque) -> MeshState:
    ga = mesh.gear_a
    upstream = topo.upstream_gear[mesh.name]
    loaded = mesh.name in topo.path_meshes
    shaft_torque = torque[ga.shaft] if loaded else 0.0
    # the upstream gear's mesh reaction balances its shaft torque; downstream, the mesh drives
    torque_a = -shaft_torque if upstream == ga.name else shaft_torque
    flank = -1 if torque_a > 0.0 else 1
    frame = mesh_frame(box, mesh)
    e_z, e_c = frame["axis"], frame["center_direction"]
    shaft_a = box.shafts[ga.shaft]
    origin = np.array(shaft_a.origin)
    axial = frame["mid"] - origin.dot(e_z)
    pitch_point = origin + axial * e_z + mesh.working_pitch_diameters[0] / 2 * e_c
    return MeshState(
        name=mesh.name, driving_gear=upstream,
        mesh_frequency=mesh.mesh_frequency(speed[ga.shaft]),
        torque_a=torque_a,
        tangential_force=abs(torque_a) / (ga.reference_diameter / 2),
        normal_force=abs(torque_a) / (ga.base_diameter / 2 * math.cos(ga.base_helix_angle)),
        flank=flank, line_of_action=mesh.line_of_action(e_c, e_z, flank),
        center_direction=e_c, pitch_point=pitch_point)
