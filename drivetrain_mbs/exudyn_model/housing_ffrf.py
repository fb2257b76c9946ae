"""The flexible housing as Exudyn's `ObjectFFRFreducedOrder` (see `housing`)."""

from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np
from housing_models.reduced import ReducedHousing
from numpy.typing import ArrayLike

from .frame import ModelFrame
from .ground import Ground
from .housing_items import HousingEntry, modal_node, offset_transform


def virtual_points(radius: float, axis: ArrayLike, count: int) -> np.ndarray:
    """Offsets of the virtual points of a bore marker from its centre (housing frame).

    Parameters
    ----------
    radius : float
        Bore radius (m).
    axis : array_like, shape (3,)
        Bore axis (-).
    count : int
        Number of points: 6 on the coordinate axes at +-radius, or a ring of
        ``count`` points on the bore circle (-).

    Returns
    -------
    numpy.ndarray, shape (count, 3)
        Offsets (m); their mean is zero.
    """
    if count == 6:
        return np.vstack([radius * np.eye(3), -radius * np.eye(3)])
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    phi = 2 * np.pi * np.arange(count) / count
    return radius * (np.outer(np.cos(phi), e1) + np.outer(np.sin(phi), e2))


def bore_clusters(housing: ReducedHousing, frame: ModelFrame, seats: dict,
                  points: int) -> dict:
    """Virtual points of each bearing's bore: positions and rows, model frame.

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.
    seats : dict
        Bore name -> (bearing name or None, bearing centre in the housing frame (m)).
    points : int
        Virtual points per bore (-).

    Returns
    -------
    dict
        Bearing name -> (positions (k, 3) (m), rows (3 k, m) (m)) in the model frame.
    """
    clusters = {}
    for bore_name, bore in housing.bores.items():
        bearing, point = seats[bore_name]
        if bearing is None:
            continue
        offsets = virtual_points(bore.radius, bore.axis, points)
        rows = [offset_transform(frame.rotation, point + r - np.asarray(bore.position))[:3]
                @ bore.rows for r in offsets]
        clusters[bearing] = (frame.to_model(point + offsets), np.vstack(rows))
    return clusters


_COUPLING = ("mPsiTildePsi", "mPsiTildePsiTilde", "mPhitTPsi", "mPhitTPsiTilde",
             "mXRefTildePsi", "mXRefTildePsiTilde")


def held_frame_inertia(m: int) -> dict:
    """Inertia parameters of an FFRF body whose frame is held: unit mass, zero coupling.

    Parameters
    ----------
    m : int
        Number of reduced coordinates (-).

    Returns
    -------
    dict
        ``mass``, ``inertia``, ``centerOfMass`` and zero coupling matrices.
    """
    shapes = ((3 * m, m), (3 * m, 3 * m), (3, m), (3, 3 * m), (3, m), (3, 3 * m))
    out = {"mass": 1.0, "inertia": np.eye(3), "centerOfMass": np.zeros(3)}
    out.update({k: np.zeros(shape) for k, shape in zip(_COUPLING, shapes)})
    return out


def ffrf_body(mbs: exu.MainSystem, housing: ReducedHousing, clusters: dict,
              inertia: dict | None = None,
              damping: np.ndarray | None = None) -> tuple[int, int, int, dict]:
    """An `ObjectFFRFreducedOrder` on a rigid frame node at the model origin.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    housing : ReducedHousing
        The housing (reduced mass, stiffness, damping).
    clusters : dict
        Name -> (positions (k, 3) (m), rows (3 k, m) (m)) of virtual points in the model
        frame; one `MarkerSuperElementRigid` each.
    inertia : dict, optional
        Rigid-body and inertia-coupling parameters of the body (`ffrf_invariants`, model
        frame); default a unit mass with zero coupling (exact for a held frame only).
    damping : numpy.ndarray, optional
        Damping on the reduced coordinates (N s/m by coordinate); default the housing's.

    Returns
    -------
    (int, int, int, dict)
        Frame node, modal node, body and the markers by cluster name.
    """
    m = housing.n_coordinates
    frame_node = mbs.AddNode(ii.NodeRigidBodyRxyz(referenceCoordinates=[0.0] * 6))
    modal = modal_node(mbs, m)
    inertia = held_frame_inertia(m) if inertia is None else inertia
    ids, positions, rows = {}, [], []
    for name, (points, block) in clusters.items():
        ids[name] = list(range(len(positions), len(positions) + len(points)))
        positions.extend(points)
        rows.append(block)
    body = mbs.AddObject(ii.ObjectFFRFreducedOrder(
        nodeNumbers=[frame_node, modal], massMatrixReduced=exu.MatrixContainer(housing.mass),
        stiffnessMatrixReduced=exu.MatrixContainer(housing.stiffness),
        dampingMatrixReduced=exu.MatrixContainer(housing.damping_matrix() if damping is None
                                                  else damping),
        modeBasis=np.vstack(rows), referencePositions=np.concatenate(positions),
        computeFFRFterms=True, mass=float(inertia["mass"]),
        inertia=np.asarray(inertia["inertia"]).tolist(),
        centerOfMass=[float(c) for c in inertia["centerOfMass"]],
        **{k: np.asarray(inertia[k]) for k in _COUPLING},
        visualization=ii.VObjectFFRFreducedOrder(show=False)))
    markers = {name: mbs.AddMarker(ii.MarkerSuperElementRigid(
        bodyNumber=body, meshNodeNumbers=k, weightingFactors=[1.0 / len(k)] * len(k),
        offset=[0.0, 0.0, 0.0])) for name, k in ids.items()}
    return frame_node, modal, body, markers


def add_ffrf_housing(mbs: exu.MainSystem, ground: Ground, housing: ReducedHousing,
                     frame: ModelFrame, seats: dict, points: int) -> HousingEntry:
    """Reduced housing as an FFRF body with a held frame and super-element bore markers.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system.
    ground : Ground
        Ground body and coordinate marker.
    housing : ReducedHousing
        The housing.
    frame : ModelFrame
        Model frame.
    seats : dict
        Bore name -> (bearing name or None, bearing centre in the housing frame (m)).
    points : int
        Virtual points per bore marker (-).

    Returns
    -------
    HousingEntry
        Items and markers; the housing coordinates are the modal node's.
    """
    m = housing.n_coordinates
    frame_node, modal, body, markers = ffrf_body(mbs, housing,
                                                 bore_clusters(housing, frame, seats, points))
    for i in range(6):
        held = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=frame_node, coordinate=i))
        mbs.AddObject(ii.CoordinateConstraint(markerNumbers=[ground.coordinate, held]))
    # Exudyn coordinates: the held frame, then the housing's own
    return HousingEntry(housing, body, [frame_node, modal], markers, np.eye(m), m + 6, skip=6)
