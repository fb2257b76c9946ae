"""What a gearbox is made of: frozen dataclasses with their physics (no Exudyn)."""

from .ball_bearing import AngularContactBallBearing, DeepGrooveBallBearing
from .bearing import Bearing, BearingCatalog, BearingDamping, BearingStiffness, ConstantStiffness
from .bearing_laws import DiagonalStiffness, PowerLawStiffness, StiffnessTable
from .bearing_results import LoadDistribution, StiffnessCurve
from .bearing_types import ROLLING_TYPES, rolling_bearing
from .compact_bearing import CompactStiffness, PowerLaw
from .compact_fit import CompactError
from .excitation import EngineExcitation, OperatingPoint
from .gear import Gear
from .gear_pair import GearPair
from .iso6336 import ISO6336Result, iso6336_stiffness
from drivetrain_base.material import Material
from .mesh_damping import MeshDamping, MeshDampingCurve, mesh_damping
from .mesh_models import (ISO6336Stiffness, MeshStiffnessModel, PotentialEnergyStiffness,
                          TableStiffness)
from .mesh_stiffness import MeshStiffness, mesh_stiffness
from .mounts import HousingMounts, Mount
from .microgeometry import PairModifications, ToothModification
from .roller_bearing import CylindricalRollerBearing, TaperedRollerBearing
from .rolling_bearing import RollingBearing
from .rolling_geometry import BallGeometry, RollerGeometry
from .shaft import Disk, Shaft, ShaftSegment
from .tooth_compliance import ToothPairStiffness, tooth_pair_stiffness
from .transmission_error import TransmissionError, transmission_error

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
