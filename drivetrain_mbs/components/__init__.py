"""What a gearbox is made of: frozen dataclasses with their physics (no Exudyn)."""

from .bearings.ball_bearing import AngularContactBallBearing, DeepGrooveBallBearing
from .bearings.bearing import (
    Bearing,
    BearingCatalog,
    BearingDamping,
    BearingStiffness,
    ConstantStiffness,
)
from .bearings.bearing_laws import DiagonalStiffness, PowerLawStiffness, StiffnessTable
from .bearings.bearing_results import LoadDistribution, StiffnessCurve
from .bearings.bearing_types import ROLLING_TYPES, rolling_bearing
from .bearings.compact_bearing import CompactStiffness, PowerLaw
from .bearings.compact_check import CompactError
from .excitation import EngineExcitation, OperatingPoint
from .gearing.gear import Gear
from .gearing.gear_pair import GearPair
from .gearing.iso6336 import ISO6336Result, iso6336_stiffness
from .material import Material
from .gearing.mesh_damping import MeshDamping, MeshDampingCurve, mesh_damping
from .gearing.mesh_models import (
    ISO6336Stiffness,
    MeshStiffnessModel,
    PotentialEnergyStiffness,
    TableStiffness,
)
from .gearing.mesh_stiffness import MeshStiffness, mesh_stiffness
from .mounts import HousingMounts, Mount
from .gearing.microgeometry import PairModifications, ToothModification
from .bearings.roller_bearing import CylindricalRollerBearing, TaperedRollerBearing
from .bearings.rolling_bearing import RollingBearing
from .bearings.rolling_geometry import BallGeometry, RollerGeometry
from .shaft import Disk, Shaft, ShaftSegment
from .gearing.tooth_compliance import ToothPairStiffness, tooth_pair_stiffness
from .gearing.transmission_error import TransmissionError, transmission_error

__all__ = [
    "AngularContactBallBearing", "BallGeometry", "Bearing", "BearingCatalog", "BearingDamping",
    "BearingStiffness", "CompactError", "CompactStiffness", "ConstantStiffness",
    "CylindricalRollerBearing", "DeepGrooveBallBearing", "DiagonalStiffness", "Disk",
    "EngineExcitation", "Gear", "GearPair", "ISO6336Result", "ISO6336Stiffness",
    "LoadDistribution", "Material", "MeshDamping", "MeshDampingCurve", "MeshStiffness",
    "MeshStiffnessModel", "OperatingPoint", "PairModifications", "PotentialEnergyStiffness",
    "PowerLaw", "PowerLawStiffness", "ROLLING_TYPES", "RollerGeometry", "RollingBearing",
    "Shaft", "ShaftSegment", "StiffnessCurve", "StiffnessTable", "TableStiffness",
    "TaperedRollerBearing", "ToothModification", "ToothPairStiffness", "TransmissionError",
    "iso6336_stiffness", "mesh_damping", "mesh_stiffness", "rolling_bearing",
    "tooth_pair_stiffness", "transmission_error",
    "HousingMounts", "Mount",
]
