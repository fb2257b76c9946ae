"""Gears and the gear mesh: geometry, mesh stiffness, damping and transmission error.

This package owns what a `GearPair` is and what its mesh does, without Exudyn.
Layout:

- Geometry: `gear` (`Gear`), `gear_pair` (`GearPair`), `involute` (the involute
  function and roll lengths), `tooth_profile`, `microgeometry` (tooth
  modifications, `PairModifications`), `misalignment` (`Misalignment`, the
  mesh misalignment F_beta_x as a gap across the face), `gear_errors`
  (`GearErrors`: pitch deviations and eccentricity of one gear).
- The models a pair carries: `mesh_models` (stiffness models `ISO6336Stiffness`,
  `PotentialEnergyStiffness`, `TableStiffness`, the `MeshDamping` and `MeshFriction`
  specs),
  checked against the pair in `gear_pair`.
- Mesh physics: `iso6336` (ISO 6336-1 method B), `tooth_compliance` (the
  potential-energy tooth pair), `mesh_contact` and `contact_solver` (the loaded
  contact over the face), `mesh_stiffness` (k(phi)), `mesh_damping` (c(phi)),
  `transmission_error` (the static transmission error), `load_distribution` (the
  line load along the face, K_Hbeta and the flank pressure), `flank_friction`
  (Coulomb friction on the flanks from the loaded contact), `error_excitation`
  (the transmission error of the gears' deviations, periodic in the gear angles),
  `periodic` (curves over one mesh period).

The functions named like their modules (`mesh_damping`, `mesh_stiffness`,
`transmission_error`, `load_distribution`) are exported by `drivetrain_mbs.components`, not here, so
that ``gearing.mesh_damping`` and the others stay the modules.
"""

from .error_excitation import ErrorExcitation, error_excitation
from .gear import Gear
from .gear_errors import GearErrors
from .gear_pair import GearPair
from .iso6336 import ISO6336Result, iso6336_stiffness
from .load_distribution import FaceLoadDistribution
from .mesh_damping import MeshDampingCurve
from .mesh_models import (ISO6336Stiffness, MeshDamping, MeshStiffnessModel,
                          PotentialEnergyStiffness, TableStiffness)
from .mesh_stiffness import MeshStiffness
from .microgeometry import PairModifications, ToothModification
from .misalignment import Misalignment
from .periodic import PeriodicCurve
from .tooth_compliance import ToothPairStiffness, tooth_pair_stiffness
from .transmission_error import TransmissionError

__all__ = [
    "ErrorExcitation", "FaceLoadDistribution", "Gear", "GearErrors", "GearPair", "ISO6336Result",
    "ISO6336Stiffness", "MeshDamping", "MeshDampingCurve",
    "MeshStiffness", "MeshStiffnessModel", "Misalignment", "PairModifications", "PeriodicCurve",
    "PotentialEnergyStiffness", "TableStiffness", "ToothModification", "ToothPairStiffness",
    "TransmissionError", "error_excitation", "iso6336_stiffness", "tooth_pair_stiffness",
]
