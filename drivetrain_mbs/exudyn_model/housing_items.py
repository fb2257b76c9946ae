"""Exudyn items of a reduced housing shared by its couplings: the entry of a built model,
bore nodes, modal node, constant-matrix element and the rigid offset transform.

Used by the grounded housing (`housing`), the FFRF body (`housing_ffrf`) and the housing
on mounts (`housing_mounts`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from housing_models.reduced import ReducedHousing
from numpy.typing import ArrayLike

from .frame import ModelFrame


def offset_transform(rotation: np.ndarray, offset: ArrayLike) -> np.ndarray:
    """Six bore coordinates (housing frame, at the bore centre) -> a point's, model frame.

    Parameters
    ----------
    rotation : numpy.ndarray, shape (3, 3)
        v_model = rotation @ v_housing (-).
    offset : array_like, shape (3,)
        Point minus bore centre, housing frame (m).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        T with (u_p, theta)_model = T (t, theta)_housing; u_p = t + theta x r.
    """
    r = np.asarray(offset, dtype=float)
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    rigid = np.block([[np.eye(3), -skew], [np.zeros((3, 3)), np.eye(3)]])
    r6 = np.kron(np.eye(2), rotation)
    return r6 @ rigid


@dataclass
class HousingEntry:
    """The flexible housing in a built model.

    Attributes
    ----------
    housing : ReducedHousing
        The reduced housing.
    element : int
        Exudyn object (generic element or FFRF body).
    nodes : list of int
        Exudyn nodes whose coordinates are the housing's, in order.
    markers : dict
        Bearing name -> rigid marker its connector acts on.
    transform : numpy.ndarray
        T, Exudyn node coordinates = T @ housing coordinates.
    size : int
        Number of ODE2 coordinates of the housing nodes (-).
    skip : int
        Leading node coordinates that are not housing coordinates (the held FFRF
        frame) (-).
    massless : bool
        The static housing of the coupled series coupling (no mass: Exudyn's
        initial accelerations are then not computed, the run starts at rest).
    bearing_nodes : dict
        Bearing name -> its bore node (``"matrix"`` element only).
    damping_off : bool
        The housing's own damping is switched off (a time integration with
        ``DampingSpec(housing=False)``).
    own_damping : numpy.ndarray or None
        The housing's damping on its coordinates when it is not
        ``housing.damping_matrix()``: the coupled series coupling's static housing
        carries the full housing's damping on the bore coordinates
        (`housing.static_damping`).
    """

    housing: ReducedHousing
    element: int
    nodes: list[int]
    markers: dict = field(default_factory=dict)
    transform: np.ndarray | None = None
    size: int = 0
    skip: int = 0
    massless: bool = False
    bearing_nodes: dict = field(default_factory=dict)
    damping_off: bool = False
    own_damping: np.ndarray | None = None

    def damping_matrix(self) -> np.ndarray:
        """The housing's own damping on its coordinates (N s/m by coordinate).

        Returns
        -------
        numpy.ndarray, shape (m, m)
            `own_damping` if set, else the housing model's damping matrix.
        """
        return self.housing.damping_matrix() if self.own_damping is None else self.own_damping

    def housing_coordinates(self, q_nodes: np.ndarray) -> np.ndarray:
        """Housing coordinates from the Exudyn node coordinates (any trailing shape).

        Parameters
        ----------
        q_nodes : numpy.ndarray, shape (size, ...)
            Node coordinates (m, rad, modal).

        Returns
        -------
        numpy.ndarray
            Housing coordinates q (bore motions in the housing frame, modal).
        """
        return np.linalg.solve(self.transform, np.asarray(q_nodes)[self.skip:])

    def set_damping(self, mbs: exu.MainSystem, damping: np.ndarray) -> None:
        """Set the housing's damping matrix on its Exudyn item.

        Parameters
        ----------
        mbs : exudyn.MainSystem
            The system.
        damping : numpy.ndarray, shape (m, m)
            Damping on the housing coordinates (N s/m by coordinate).
        """
        if self.skip == 0:  # the constant-matrix element, on the node coordinates
            t_inv = np.linalg.inv(self.transform)
            mbs.SetObjectParameter(self.element, "dampingMatrix",
                                   exu.MatrixContainer(t_inv.T @ damping @ t_inv))
        else:
            mbs.SetObjectParameter(self.element, "dampingMatrixReduced",
                                   exu.MatrixContainer(damping))


def bore_nodes(mbs: exu.MainSystem, housing: ReducedHousing, frame: ModelFrame,
               seats: dict) -> tuple[list, list, dict, dict]:
    """One rigid node per bore at its bearing's centre (model frame) and the bearing markers.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.
    seats : dict
        Bore name -> (bearing name or None, bearing centre in the housing frame (m)).

    Returns
    -------
    (list, list, dict, dict)
        Per bore the 6x6 `offset_transform` (node coordinates = T bore-centre motion),
        the nodes, bearing name -> marker, and bearing name -> node.
    """
    transforms, nodes, markers, bearing_nodes = [], [], {}, {}
    for bore_name, bore in housing.bores.items():
        bearing, point = seats[bore_name]
        transforms.append(offset_transform(frame.rotation, point - bore.position))
        node = mbs.AddNode(ii.NodeRigidBodyRxyz(
            referenceCoordinates=[float(c) for c in frame.to_model(point)] + [0.0, 0.0, 0.0]))
        nodes.append(node)
        if bearing is not None:
            markers[bearing] = mbs.AddMarker(ii.MarkerNodeRigid(nodeNumber=node))
            bearing_nodes[bearing] = node
    return transforms, nodes, markers, bearing_nodes


def modal_node(mbs: exu.MainSystem, count: int) -> int:
    """A generic node for ``count`` modal coordinates, at rest.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    count : int
        Number of coordinates (-).

    Returns
    -------
    int
        The node.
    """
    return mbs.AddNode(ii.NodeGenericODE2(
        numberOfODE2Coordinates=count, referenceCoordinates=[0.0] * count,
        initialCoordinates=[0.0] * count, initialCoordinates_t=[0.0] * count))


DECOUPLE_MODAL_MASS = True
"""Give the modal node coordinates y = q + M_qq^-1 M_qb x_b (`mass_decoupled`), so that
the element's mass matrix has no coupling block between the modal node and the others.
Exudyn assembles the non-zero entries of a constant mass matrix into the sparse system
matrix and multiplies it in every residual; a dense 94 x 94 entry there costs about 4
times one of the element's dense K or D (measured, ``python
benchmarks/housing_transient.py``). False: the Craig-Bampton modal coordinates on the
modal node (the benchmark's baseline)."""

MASS_ZERO = 1e-12
"""Entries of the element's mass matrix below this fraction of sqrt(M_ii M_jj) are set to
exactly zero (round-off of the transform) and so leave Exudyn's sparse mass matrix (-)."""


def mass_decoupled(transform: np.ndarray, mass: np.ndarray, count: int) -> np.ndarray:
    """The transform with the last ``count`` node coordinates mass-decoupled from the rest.

    Parameters
    ----------
    transform : numpy.ndarray
        T, node coordinates x = T z (-, m).
    mass : numpy.ndarray
        M on z (kg by coordinate).
    count : int
        Coordinates of the last node (the modal node), 0 for none (-).

    Returns
    -------
    numpy.ndarray
        P T, P = [[I, 0], [G, I]] with G = M_ll^-1 M_lr of M on x: the last node then
        carries y = x_l + G x_r and M on (x_r, y) is block diagonal, diag(M_rr - M_rl G,
        M_ll) (the other nodes' coordinates unchanged). T itself without a modal node,
        with a singular M_ll (massless housing) or with `DECOUPLE_MODAL_MASS` False.
    """
    t_inv = np.linalg.inv(transform)
    m_x = t_inv.T @ mass @ t_inv
    n = len(m_x) - count
    if not DECOUPLE_MODAL_MASS or count == 0 or not np.any(m_x[n:, n:]):
        return transform
    p = np.eye(len(m_x))
    p[n:, :n] = np.linalg.solve(m_x[n:, n:], m_x[n:, :n])
    return p @ transform


def _drop_round_off(a: np.ndarray) -> np.ndarray:
    """A mass matrix with its round-off entries (`MASS_ZERO`) set to exactly zero."""
    d = np.sqrt(np.abs(np.diag(a)))
    out = np.array(a)
    out[np.abs(out) <= MASS_ZERO * np.outer(d, d)] = 0.0
    return out


def matrix_element(mbs: exu.MainSystem, nodes: list[int], transform: np.ndarray,
                   mass: np.ndarray, stiffness: np.ndarray, damping: np.ndarray) -> int:
    """Constant-matrix element of (M, K, D) on housing coordinates z, nodes x = T z.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    nodes : list of int
        The element's nodes, whose coordinates are x.
    transform : numpy.ndarray
        T (-, m).
    mass, stiffness, damping : numpy.ndarray
        Matrices on z (kg, N/m, N s/m by coordinate).

    Returns
    -------
    int
        The `ObjectGenericODE2` carrying T^-T (M, K, D) T^-1.
    """
    t_inv = np.linalg.inv(transform)

    def moved(a):
        return exu.MatrixContainer(t_inv.T @ a @ t_inv)
    return mbs.AddObject(ii.ObjectGenericODE2(
        nodeNumbers=nodes, massMatrix=exu.MatrixContainer(_drop_round_off(t_inv.T @ mass @ t_inv)),
        stiffnessMatrix=moved(stiffness),
        dampingMatrix=moved(damping)))
