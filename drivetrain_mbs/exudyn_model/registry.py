"""Name registry of a built model: every named part and its Exudyn items."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ..components.shaft_fe import ShaftModel
from ..components.gearing.transmission_error import TransmissionError
from ..components.gearing.misalignment import Misalignment
from .housing_items import HousingEntry
from .mesh_friction import FrictionEntry
from .mesh_law import MeshLaw


@dataclass
class Station:
    """A shaft node.

    Attributes
    ----------
    shaft : str
        Shaft name.
    position : float
        Axial position from the shaft origin (m).
    node : int
        Exudyn node index (a `NodeRigidBodyRxyz`).
    point : numpy.ndarray
        Reference position in the model frame (m).
    """

    shaft: str
    position: float
    node: int
    point: np.ndarray


@dataclass
class ShaftEntry:
    """A shaft in the model.

    Attributes
    ----------
    name : str
        Shaft name.
    fe : ShaftModel
        Its finite-element matrices in shaft coordinates.
    stations : list of Station
        Its nodes, in the order of ``fe.positions``.
    direction : float
        +1 if the shaft axis is the model x axis, -1 if opposite (-).
    objects : list of int
        Exudyn objects of the shaft body (one super-element or the beams).
    lumped : int or None
        Exudyn `ObjectGenericODE2` carrying the inertias of the shaft's gears and
        disks and, in time integration, its gyroscopic matrix (damping matrix,
        zero in the other phases).
    """

    name: str
    fe: ShaftModel
    stations: list[Station]
    direction: float
    objects: list[int] = field(default_factory=list)
    lumped: int | None = None

    def station(self, position: float) -> Station:
        """The station at an axial position.

        Parameters
        ----------
        position : float
            Axial position from the shaft origin (m).

        Returns
        -------
        Station
            The station there (within 1 um).
        """
        return self.stations[self.fe.index(position)]


@dataclass
class Part:
    """A gear, disk or bearing attached to a station.

    Attributes
    ----------
    name : str
        Component name.
    station : Station
        Where it sits.
    item : int
        Exudyn object: the shaft's lumped-inertia element (gears, disks) or the
        connector (bearings).
    extra : dict
        Further item indices by role (markers, ground marker).
    """

    name: str
    station: Station
    item: int
    extra: dict = field(default_factory=dict)


@dataclass
class MeshEntry:
    """A gear mesh connector.

    Attributes
    ----------
    name : str
        Mesh name.
    connector : int
        Exudyn object of the mesh element (`ObjectGenericODE2` on both stations).
    line_of_action : numpy.ndarray
        Direction of the force of gear A on gear B, model frame (-).
    contact : numpy.ndarray
        Pitch point at the middle of the face, model frame (m).
    stiffness : float
        Mean mesh stiffness along the line of action (N/m).
    gears : tuple of str
        (gear A, gear B).
    law : MeshLaw
        The force law of the mesh.
    spring : int or None
        Exudyn coordinate spring on the auxiliary mesh coordinate (nonlinear
        mesh model), else None.
    coordinate_node : int or None
        Node of the auxiliary mesh coordinate (nonlinear model), else None.
    transmission_error : TransmissionError or None
        Loaded static transmission error at the static torque, if computed.
    friction : FrictionEntry or None
        Flank friction load of a pair with `GearPair.friction` (`mesh_friction`).
    misalignment : Misalignment or None
        Misalignment the mesh law was computed with (``mesh_misalignment="static"``),
        None for an aligned mesh.
    """

    name: str
    connector: int
    line_of_action: np.ndarray
    contact: np.ndarray
    stiffness: float
    gears: tuple[str, str]
    law: MeshLaw | None = None
    spring: int | None = None
    coordinate_node: int | None = None
    transmission_error: TransmissionError | None = None
    friction: FrictionEntry | None = None
    misalignment: Misalignment | None = None


@dataclass
class DriveEntry:
    """A drive (input) or load (output) station.

    Attributes
    ----------
    role : str
        ``"input"`` or ``"output"``.
    station : Station
        Where the torque acts or the torsion is held.
    constraint : int
        Exudyn `CoordinateConstraint` holding the torsion coordinate.
    load : int
        Exudyn `LoadTorqueVector` for the static torque.
    boundary : str
        ``"speed"`` or ``"torque"`` (from the build options).
    excitation : int
        Exudyn `LoadCoordinate` on the torsion coordinate for time-varying
        torques (engine orders), zero outside time integration.
    """

    role: Literal["input", "output"]
    station: Station
    constraint: int
    load: int
    boundary: Literal["speed", "torque"]
    excitation: int = -1


@dataclass
class Registry:
    """All named parts of a built model.

    Attributes
    ----------
    shafts, gears, disks, bearings, meshes : dict
        Entries by component name.
    drives : dict
        ``"input"`` and ``"output"`` drive entries.
    housing : HousingEntry or None
        The flexible housing, if coupled.
    """

    shafts: dict[str, ShaftEntry] = field(default_factory=dict)
    gears: dict[str, Part] = field(default_factory=dict)
    disks: dict[str, Part] = field(default_factory=dict)
    bearings: dict[str, Part] = field(default_factory=dict)
    meshes: dict[str, MeshEntry] = field(default_factory=dict)
    drives: dict[str, DriveEntry] = field(default_factory=dict)
    housing: HousingEntry | None = None

    def stations(self) -> list[Station]:
        """Every station of every shaft, shaft by shaft."""
        return [st for entry in self.shafts.values() for st in entry.stations]
