"""A flexible housing on elastic mounts: the feet float, the housing also moves rigidly.

The reduced housing's feet are its reference interface: rigid with a floating
frame whose small motion r = (t, theta) about the housing-frame origin joins the
Craig-Bampton coordinates q (relative to the frame). The floating equations on
z = (r, q) are the small-motion FFRF equations `ReducedHousing.floating_matrices`:
M = [[M_rr, M_rq], [M_qr, M_qq]], stiffness on q. The model works with the free
housing `ReducedHousing.floating_housing` on w = (absolute bore motions, r, modes),
whose rows give absolute motion: the entry's ``housing``, so measuring points,
surface patches and housing velocities of every analysis include the rigid motion.
The mounts are spring-dampers from each foot centre, rigidly attached to the frame,
to ground.

Two Exudyn items (`BuildOptions.housing_element`):

- ``"matrix"`` (default): a frame node (`NodeRigidBodyRxyz` at the origin), one
  rigid node per bore at its bearing's centre with the bore's *absolute* motion
  (so bearing connectors and outputs stay as with the grounded housing) and the
  modal node, all in one constant-matrix `ObjectGenericODE2` carrying
  T^-T (M, K, D) T^-1, T the exact linear map from z to the node coordinates. Each
  mount acts on the frame node: its foot spring-damper moved to the frame origin,
  G^T K_f G with G the rigid transfer to the foot (exact for small motions, the
  element's own linearization). The mass matrix stays constant (a rigid body on
  the frame node would make Exudyn rebuild it every step: measured +70 % per step).
- ``"ffrf"``: Exudyn's `ObjectFFRFreducedOrder` with its frame free and the full
  inertia terms (`housing_models.floating.ffrf_invariants`: the parameters of
  ``exudyn.FEM.ObjectFFRFreducedOrderInterface``, stored with the housing),
  bearings and mounts on `MarkerSuperElementRigid` markers over virtual points.

The first is the linearization of the second about the frame at rest; both give
the same runs and eigenfrequencies (tests/test_housing_mounts.py). Linear analyses
take the first (its bore nodes carry the bearings, as for the grounded housing).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from housing_models.floating import ffrf_invariants
from housing_models.reduced import ReducedHousing

from ..components.mounts import HousingMounts, rigid_transfer
from ..errors import ModelError
from .frame import ModelFrame
from .ground import Ground
from .housing_ffrf import bore_clusters, ffrf_body
from .housing_items import HousingEntry, bore_nodes, mass_decoupled, matrix_element, modal_node
from .options import BuildOptions

FOOT_POINT_SPREAD = 0.02
"""Half distance of the six virtual points of a foot marker of the FFRF body (m)."""


@dataclass
class MountedHousingEntry(HousingEntry):
    """A flexible housing on elastic mounts in a built model.

    Node coordinates x = transform @ w, w the coordinates of the free housing
    (`ReducedHousing.floating_housing`): absolute bore motions, the frame's rigid
    motion about the housing-frame origin, modes (housing frame).

    Attributes
    ----------
    housing : ReducedHousing
        The free housing (rows give absolute motion).
    element : int
        Exudyn object: the constant-matrix element or the FFRF body.
    nodes : list of int
        Exudyn nodes whose coordinates are x, in order (the frame node first).
    markers : dict
        Bearing name -> rigid marker its connector acts on.
    transform : numpy.ndarray
        T, x = T w.
    size : int
        Number of ODE2 coordinates of the nodes, 6 + m (-).
    skip : int
        Leading node coordinates that are not in x (none) (-).
    massless : bool
        Always False.
    bearing_nodes : dict
        Bearing name -> its bore node (``"matrix"`` element only).
    damping_off : bool
        The housing's own damping is switched off.
    own_damping : numpy.ndarray or None
        Always None (the free housing's damping model).
    frame_node : int
        The frame's rigid node.
    mounts : dict
        Foot name -> mount connector (`ObjectConnectorRigidBodySpringDamper`, marker 0
        on ground, so its force is the load on the mount's support, model frame).
    feet : dict
        Foot name -> foot centre, housing frame (m).
    kind : {"matrix", "ffrf"}
        The Exudyn item; the matrix element's mounts act at the frame origin (their
        torque is about the origin), the FFRF body's at the feet.
    """

    frame_node: int = -1
    mounts: dict = field(default_factory=dict)
    feet: dict = field(default_factory=dict)
    kind: str = "matrix"

    @property
    def mounts_at_origin(self) -> bool:
        """Whether the mount connectors act at the frame origin."""
        return self.kind == "matrix"

    def set_damping(self, mbs: exu.MainSystem, damping: np.ndarray) -> None:
        """Set the housing's damping matrix on its Exudyn item.

        Parameters
        ----------
        mbs : exudyn.MainSystem
            The system.
        damping : numpy.ndarray, shape (6 + m, 6 + m)
            Damping on w (N s/m by coordinate); it must not act on the rigid motion.
        """
        if self.kind == "matrix":
            super().set_damping(mbs, damping)
            return
        t_inv = np.linalg.inv(self.transform)     # FFRF body: its modal block of x
        mbs.SetObjectParameter(self.element, "dampingMatrixReduced",
                               exu.MatrixContainer((t_inv.T @ damping @ t_inv)[6:, 6:]))


def add_mounted_housing(mbs: exu.MainSystem, ground: Ground, housing: ReducedHousing,
                        mounts: HousingMounts, frame: ModelFrame, seats: dict,
                        options: BuildOptions) -> MountedHousingEntry:
    """Add the reduced housing on its mounts, bearing markers per bore, mount connectors.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system (shaft nodes already added, so the housing coordinates follow them).
    ground : Ground
        Ground body and markers.
    housing : ReducedHousing
        The housing, with `FloatingTerms`.
    mounts : HousingMounts
        Mounts of its feet.
    frame : ModelFrame
        Model frame.
    seats : dict
        Bore name -> (bearing name or None, bearing centre in the housing frame (m)).
    options : BuildOptions
        ``housing_element`` and ``housing_points``.

    Returns
    -------
    MountedHousingEntry
        Items, markers, mount connectors and the coordinate transform.
    """
    if housing.floating is None:
        raise ModelError("the housing file has no floating (rigid-body) inertia terms: "
                         "reduce it again with this version for mounts", "housing_mounts")
    feet = {name: np.asarray(f.position, dtype=float) for name, f in housing.feet.items()}
    mounts.check_feet(feet)
    if options.housing_element == "matrix":
        entry, foot_markers = _matrix_items(mbs, housing, frame, seats, feet)
    else:
        entry, foot_markers = _ffrf_items(mbs, housing, frame, seats, feet,
                                          options.housing_points)
    entry.feet = feet
    entry.mounts = _add_mounts(mbs, ground, frame, mounts, entry, foot_markers)
    return entry


def _frame_block(nb: int, m: int, frame) -> np.ndarray:
    """x = T w with the frame node first: its six coordinates R6 r."""
    t = np.zeros((6 + m, 6 + m))
    t[:6, nb:nb + 6] = np.kron(np.eye(2), frame.rotation)
    t[6 + nb:, nb + 6:] = np.eye(m - nb)
    return t


def _matrix_items(mbs, housing, frame, seats, feet):
    free = housing.floating_housing()
    m, nb = housing.n_coordinates, 6 * len(housing.bores)
    t = _frame_block(nb, m, frame)
    frame_node = mbs.AddNode(ii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6))
    blocks, nodes, markers, bearing_nodes = bore_nodes(mbs, housing, frame, seats)
    for k, block in enumerate(blocks):                 # bore nodes: absolute bore motion
        t[6 + 6 * k:12 + 6 * k, 6 * k:6 * k + 6] = block
    nodes = [frame_node] + nodes
    if m > nb:
        nodes.append(modal_node(mbs, m - nb))
    t = mass_decoupled(t, free.mass, m - nb)
    element = matrix_element(mbs, nodes, t, free.mass, free.stiffness, free.damping_matrix())
    marker = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=frame_node))
    entry = MountedHousingEntry(free, element, nodes, markers, t, 6 + m,
                                bearing_nodes=bearing_nodes, frame_node=frame_node)
    return entry, {name: marker for name in feet}


def _ffrf_items(mbs, housing, frame, seats, feet, points: int):
    free = housing.floating_housing()
    m, nb = housing.n_coordinates, 6 * len(housing.bores)
    t = _frame_block(nb, m, frame)                     # modal node: q = (b - G r, e)
    t[6:6 + nb, :nb] = np.eye(nb)
    t[6:6 + nb, nb:nb + 6] = -np.vstack([rigid_transfer(b.position)
                                         for b in housing.bores.values()])
    clusters = bore_clusters(housing, frame, seats, points)
    offsets = np.vstack([FOOT_POINT_SPREAD * np.eye(3), -FOOT_POINT_SPREAD * np.eye(3)])
    for name, p in feet.items():                    # feet are rigid with the frame: zero rows
        clusters[f"foot:{name}"] = (frame.to_model(p + offsets), np.zeros((3 * len(offsets), m)))
    inertia = ffrf_invariants(housing.floating.rotated(frame.rotation))
    t_inv = np.linalg.inv(t)
    damping = (t_inv.T @ free.damping_matrix() @ t_inv)[6:, 6:]
    frame_node, modal, body, markers = ffrf_body(mbs, housing, clusters, inertia, damping)
    foot_markers = {name: markers.pop(f"foot:{name}") for name in feet}
    entry = MountedHousingEntry(free, body, [frame_node, modal], markers, t, 6 + m,
                                frame_node=frame_node, kind="ffrf")
    return entry, foot_markers


def _add_mounts(mbs, ground, frame, mounts, entry: MountedHousingEntry, markers) -> dict:
    """A spring-damper from ground to each mounted foot, model frame (moved to the frame
    origin if the entry's markers are there)."""
    r6 = np.kron(np.eye(2), frame.rotation)
    out = {}
    for name, point in entry.feet.items():
        mount = mounts.mount_for(name)
        if mount is None:
            continue
        g = rigid_transfer(point) if entry.mounts_at_origin else np.eye(6)
        k = r6 @ g.T @ mount.stiffness_matrix() @ g @ r6.T
        d = r6 @ g.T @ mount.damping_matrix() @ g @ r6.T
        where = np.zeros(3) if entry.mounts_at_origin else frame.to_model(point)
        out[name] = mbs.AddObject(ii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[ground.marker_at(where), markers[name]],
            stiffness=k.tolist(), damping=d.tolist()))
    return out


def mount_loads(model: BuiltModel) -> dict:
    """Loads on the mounts' supports at the model's current state, housing frame.

    Parameters
    ----------
    model : BuiltModel
        A model with a housing on mounts (after `solve_static`: the static loads).

    Returns
    -------
    dict
        Foot name -> (F_x, F_y, F_z, M_x, M_y, M_z) the housing puts on the mount, at the
        foot centre (N, N m).
    """
    entry = model.registry.housing
    if not isinstance(entry, MountedHousingEntry):
        raise ModelError("the model's housing is not on mounts (flexible coupling with "
                         "Gearbox.housing_mounts)", "housing_mounts")
    out = exu.OutputVariableType
    loads = {}
    for name, connector in entry.mounts.items():
        f = model.frame.to_housing(model.mbs.GetObjectOutput(connector, out.ForceLocal))
        m = model.frame.to_housing(model.mbs.GetObjectOutput(connector, out.TorqueLocal))
        if entry.mounts_at_origin:           # torque about the origin -> moment at the foot
            m = m - np.cross(entry.feet[name], f)
        loads[name] = np.concatenate([f, m])
    return loads
