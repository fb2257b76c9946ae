"""What a gearbox is made of: frozen dataclasses with their physics (no Exudyn).

Subpackages: `bearings` (bearings and their stiffness laws) and `gearing` (gears
and the gear mesh). Modules here: `shaft` and `shaft_fe` (shafts and their beam
model), `excitation` (operating points and engine excitation), `material`,
`mounts` (housing mounts) and `bearing_plots`. Every public name of the
subpackages a model needs is exported here.
"""

from .bearings import (AngularContactBallBearing, BallGeometry, Bearing, BearingCatalog,
                       BearingDamping, BearingStiffness, CompactError, CompactStiffness,
                       ConstantStiffness, CylindricalRollerBearing, DeepGrooveBallBearing,
                       DiagonalStiffness, LoadDistribution, PowerLaw, PowerLawStiffness,
                       ROLLING_TYPES, RollerGeometry, RollingBearing, StiffnessCurve,
                       StiffnessTable, TaperedRollerBearing)
from .bearings.bearing_types import rolling_bearing
from .excitation import EngineExcitation, OperatingPoint
from .gearing import (FaceLoadDistribution, Gear, GearPair, ISO6336Result, ISO6336Stiffness, MeshDamping,
                      MeshDampingCurve, MeshStiffness, MeshStiffnessModel, Misalignment,
                      PairModifications, PotentialEnergyStiffness, TableStiffness, ToothModification,
                      ToothPairStiffness, TransmissionError, iso6336_stiffness,
                      tooth_pair_stiffness)
from .gearing.load_distribution import load_distribution
from .gearing.flank_friction import FlankFriction, flank_friction
from .gearing import ErrorExcitation, GearErrors, error_excitation
from .gearing.mesh_damping import mesh_damping
from .gearing.mesh_models import MeshFriction
from .gearing.mesh_stiffness import mesh_stiffness
from .gearing.transmission_error import transmission_error
from drivetrain_base.material import Material
from .mounts import HousingMounts, Mount
from .shaft import Disk, Shaft, ShaftSegment

__all__ = [
    "ErrorExcitation", "GearErrors", "error_excitation",  # manufacturing deviations (issue 22)
    "AngularContactBallBearing", "BallGeometry", "Bearing", "BearingCatalog", "BearingDamping",
    "BearingStiffness", "CompactError", "CompactStiffness", "ConstantStiffness",
    "CylindricalRollerBearing", "DeepGrooveBallBearing", "DiagonalStiffness", "Disk",
    "EngineExcitation", "FaceLoadDistribution", "Gear", "GearPair", "ISO6336Result", "ISO6336Stiffness",
    "LoadDistribution", "Material", "MeshDamping", "MeshDampingCurve", "MeshStiffness",
    "MeshStiffnessModel", "Misalignment", "OperatingPoint", "PairModifications", "PotentialEnergyStiffness",
    "PowerLaw", "PowerLawStiffness", "ROLLING_TYPES", "RollerGeometry", "RollingBearing",
    "Shaft", "ShaftSegment", "StiffnessCurve", "StiffnessTable", "TableStiffness",
    "TaperedRollerBearing", "ToothModification", "ToothPairStiffness", "TransmissionError",
    "iso6336_stiffness", "load_distribution", "mesh_damping", "mesh_stiffness", "rolling_bearing",
    "tooth_pair_stiffness", "transmission_error",
    "HousingMounts", "Mount",
    "FlankFriction", "MeshFriction", "flank_friction",
]
