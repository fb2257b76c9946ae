"""Housing models: FE mesh -> matrices -> Craig-Bampton reduced housing.

The housing side of drivetrain_mbs:

- `read_mesh` (meshio: Gmsh, Abaqus, VTU/VTK, Nastran), `HousingMesh`;
  `structured` meshes of boxes, tubes and rings without a mesher;
- `assemble`: linear-elastic consistent mass and stiffness (Tet4, Tet10,
  Hex8, Hex20) as sparse matrices;
- `Bore`, `Foot`: interfaces found by geometry;
- `craig_bampton` for plain matrices (`read_fe_matrix`: Abaqus / Ansys matrix
  files through Exudyn's readers; `nastran_files`: BDF meshes with their
  material, DMIG and OP4 matrices through pyNastran, the ``nastran`` extra), `reduce_housing` for a housing with
  rigid-ring bores and fixed feet (native or through `exudyn.FEM`);
  `fem_interface` hands the same basis to Exudyn's FFRF tools;
- `ReducedHousing`: the coupling-ready model (save/load, eigenfrequencies,
  bore compliance, mode plots, VTU export);
- `generate` (needs the ``mesh`` extra, gmsh): parametric thin-walled
  housings; `catalog`: the bundled housings of the example gearboxes.

>>> import housing_models
>>> housing = housing_models.catalog.load("vehicle_3axis")
>>> housing.n_coordinates == 6 * len(housing.bores) + housing.n_modes
True
"""

from . import structured
from .reduction_pipeline import reduce_housing
from .craig_bampton import CraigBamptonResult, craig_bampton
from .fe import FEModel, assemble, rigid_body_modes
from .interfaces import Bore, Foot, select_interfaces
from .matrix_files import read_fe_matrix
from .mesh import HousingMesh, check_elements, mesh_from_arrays, read_mesh
from .parts import HousingDamping, InterfacePoint, MeasuringPoint, SurfacePatches
from .reduced import ReducedHousing, SurfaceShapes
from .reduction import fem_interface, housing_basis
from . import catalog  # noqa: E402  (needs ReducedHousing)

__all__ = [
    "Bore", "CraigBamptonResult", "FEModel", "Foot", "HousingDamping", "HousingMesh",
    "InterfacePoint", "MeasuringPoint", "ReducedHousing", "SurfacePatches", "SurfaceShapes",
    "assemble", "catalog", "check_elements", "craig_bampton", "fem_interface", "housing_basis",
    "mesh_from_arrays", "read_fe_matrix", "read_mesh", "reduce_housing", "rigid_body_modes",
    "select_interfaces",
    "structured",
]
