"""Rolling bearings: catalog data, stiffness laws, their damping and results.

This package owns every bearing law a `Bearing` can carry and the physics behind
it; nothing here knows Exudyn. Layout:

- `bearing`: `Bearing`, `BearingCatalog` and the `ConstantStiffness` law;
  `stiffness_law`: the `BearingStiffness` interface every law implements, the
  time-integration modes `BearingLawMode` and a compact form's `CompactError`;
  `bearing_damping`: `BearingDamping`.
- Rolling-element laws: `rolling_bearing` (the common `RollingBearing`),
  `ball_bearing`, `roller_bearing`, their geometry (`rolling_geometry`), Hertz
  contact (`hertz`), the equilibrium solve (`bearing_solver`), the element
  kernels in numpy (`ball_kernel`, `roller_kernel`) with numba twins
  (`ball_jit`, `roller_jit`), and `bearing_types` (`rolling_bearing` by type name).
- Data and closed-form laws: `bearing_laws` (tables, power laws, diagonal),
  `compact_bearing` (`CompactStiffness`, the native closed form) fitted by
  `compact_fit` and judged by `CompactError` (`stiffness_law`), and
  `series_stiffness` (a law in series with a housing support).
- Results: `bearing_results` (`LoadDistribution`, `StiffnessCurve`).

The factory function `rolling_bearing` (module `bearing_types`) is exported by
`drivetrain_mbs.components`, not here, so that ``bearings.rolling_bearing``
stays the module.
"""

from .ball_bearing import AngularContactBallBearing, DeepGrooveBallBearing
from .bearing import Bearing, BearingCatalog, ConstantStiffness, is_constant
from .bearing_damping import BearingDamping
from .bearing_laws import DiagonalStiffness, PowerLawStiffness, StiffnessTable
from .bearing_results import LoadDistribution, StiffnessCurve
from .bearing_types import ROLLING_TYPES
from .compact_bearing import ChannelLaw, CompactStiffness, PowerLaw
from .compact_fit import fit_compact
from .roller_bearing import CylindricalRollerBearing, TaperedRollerBearing
from .rolling_bearing import RollingBearing
from .rolling_geometry import BallGeometry, RollerGeometry
from .series_stiffness import SeriesStiffness
from .stiffness_law import (BEARING_LAW_MODES, BearingLawMode, BearingStiffness, CompactError,
                            JointStiffnessLaw)

__all__ = [
    "AngularContactBallBearing", "BEARING_LAW_MODES", "BallGeometry", "Bearing",
    "BearingCatalog", "BearingDamping", "BearingLawMode", "BearingStiffness", "ChannelLaw",
    "CompactError", "CompactStiffness", "ConstantStiffness", "CylindricalRollerBearing",
    "JointStiffnessLaw",
    "DeepGrooveBallBearing", "DiagonalStiffness", "LoadDistribution", "PowerLaw",
    "PowerLawStiffness", "ROLLING_TYPES", "RollerGeometry", "RollingBearing",
    "SeriesStiffness", "StiffnessCurve", "StiffnessTable", "TaperedRollerBearing",
    "fit_compact", "is_constant",
]
