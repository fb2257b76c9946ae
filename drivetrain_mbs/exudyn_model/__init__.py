"""The Exudyn gearbox model: the only place that builds Exudyn items.

`build(box, operating, options)` returns a `BuiltModel` whose name registry
lets analyses address every gear, bearing, mesh and shaft station by name; its
`set_phase` switches the one Exudyn system between the static, dynamic and
transient set-ups (`Phase`, `TransientSetup`).
"""

from .builder import build
from .model import BuiltModel, StaticSolution
from .options import BuildOptions
from .phase import Phase, TransientSetup

__all__ = ["BuildOptions", "BuiltModel", "Phase", "StaticSolution", "TransientSetup", "build"]
