"""drivetrain_mbs: gearbox vibration and noise (NVH) simulation on Exudyn.

One gearbox model for static, modal, forced-response and time-domain
analyses. All quantities are SI; `drivetrain_mbs.units` has ``mm``, ``deg``,
``rpm`` and friends for readable input.

>>> import drivetrain_mbs as dm
>>> box = dm.examples.ev_two_stage()
>>> round(box.meshes["G1-G2"].transverse_contact_ratio, 3)
2.048
"""

from . import units
from drivetrain_base.version import __version__
from .components import (Bearing, BearingCatalog, BearingDamping, BearingStiffness,
                         ConstantStiffness, Disk, EngineExcitation, Gear, GearPair, Material,
                         OperatingPoint, Shaft, ShaftSegment)
from .components import (AngularContactBallBearing, CompactStiffness, CylindricalRollerBearing,
                         DeepGrooveBallBearing, DiagonalStiffness, PowerLaw, PowerLawStiffness,
                         RollingBearing, StiffnessTable, TaperedRollerBearing, rolling_bearing)
from .components import (FaceLoadDistribution, ISO6336Result, ISO6336Stiffness, MeshDamping, MeshDampingCurve,
                         MeshStiffness, MeshStiffnessModel, Misalignment, PairModifications,
                         PotentialEnergyStiffness, TableStiffness, ToothModification,
                         ToothPairStiffness, TransmissionError, iso6336_stiffness,
                         load_distribution, mesh_damping, mesh_stiffness, tooth_pair_stiffness,
                         transmission_error)
from .components import HousingMounts, Mount
from .components import FlankFriction, MeshFriction, flank_friction
from .components import ErrorExcitation, GearErrors, error_excitation
from .errors import ModelError, ResolutionWarning, SolverError
from .gearbox import Gearbox
from drivetrain_base.namemap import NameMap
from .gearbox.operating_state import MeshState, OperatingState
from . import examples  # noqa: E402  (needs Gearbox)
from .analyses import (CampbellResult, DampingSpec, DampingStudy, ForcedResponse,  # noqa: E402
                       Linearization, ModalResult, StaticResult, TimeResponse, campbell, compare,
                       damping_study, forced_response, linearize, modal, simulate, static)
from .analyses import (ErpField, ErpHistory, ErpSpectrum, HousingResponse, Region,  # noqa: E402
                       erp, erp_db, erp_history, erp_spectrum, housing_response,
                       surface_erp)
from .analyses import HousingEffect, housing_effect  # noqa: E402
from .analyses.time_step import StepChoice, StepConvergence  # noqa: E402
from .analyses.mesh_alignment import MeshAlignment, mesh_alignment  # noqa: E402
from .components.bearings.series_stiffness import SeriesStiffness  # noqa: E402
from .exudyn_model import BuildOptions  # noqa: E402
from .studies import Study, StudyInterrupted, load_study, register_analysis  # noqa: E402

__all__ = [
    "DampingSpec", "DampingStudy", "ForcedResponse", "damping_study", "forced_response",
    "TimeResponse", "compare", "simulate", "SeriesStiffness",
    # the housing effect's sensitivity (issue 18)
    "HousingEffect", "housing_effect",
    # the time step of time-domain runs (issue 15)
    "ResolutionWarning", "StepChoice", "StepConvergence",
    # housing noise (issue 9)
    "ErpField", "ErpHistory", "ErpSpectrum", "HousingResponse", "Region", "erp", "erp_db",
    "erp_history", "erp_spectrum", "housing_response", "surface_erp",
    "AngularContactBallBearing", "CompactStiffness", "CylindricalRollerBearing",
    "DeepGrooveBallBearing", "DiagonalStiffness", "PowerLaw", "PowerLawStiffness",
    "RollingBearing", "StiffnessTable", "TaperedRollerBearing", "rolling_bearing",
    "BuildOptions", "CampbellResult", "Linearization", "ModalResult", "StaticResult", "campbell",
    "linearize", "modal", "static",
    "Bearing", "BearingCatalog", "BearingDamping", "BearingStiffness", "ConstantStiffness",
    "Disk", "EngineExcitation", "Gear", "GearPair", "Gearbox", "Material", "MeshState",
    "ModelError", "NameMap", "OperatingPoint", "OperatingState", "Shaft", "ShaftSegment",
    "SolverError", "__version__", "examples", "units",
    # mesh stiffness, transmission error and mesh damping (issue 3)
    "ISO6336Result", "ISO6336Stiffness", "MeshDamping", "MeshDampingCurve", "MeshStiffness",
    "MeshStiffnessModel", "Misalignment", "PairModifications", "PotentialEnergyStiffness", "TableStiffness",
    "ToothModification", "ToothPairStiffness", "TransmissionError", "iso6336_stiffness",
    "mesh_damping", "mesh_stiffness", "tooth_pair_stiffness", "transmission_error",
    # load distribution over the face, K_Hbeta, flank pressure (issue 22)
    "FaceLoadDistribution", "load_distribution",
    # flank friction (issue 22)
    "FlankFriction", "MeshFriction", "flank_friction",
    # manufacturing deviations as excitation (issue 22)
    "ErrorExcitation", "GearErrors", "error_excitation",
    # housing on elastic mounts (issue 8)
    "HousingMounts", "Mount",
    # mesh alignment from the static deflection (issue 22)
    "MeshAlignment", "mesh_alignment",
    # studies (issue 10)
    "Study", "StudyInterrupted", "load_study", "register_analysis",
]
