"""Bundled housings of the example gearboxes: mesh and reduced model.

- ``ev_two_stage``: around `drivetrain_mbs.examples.ev_two_stage` (bores B1-B8);
- ``vehicle_3axis``: around `drivetrain_mbs.examples.vehicle_3axis` (bores B1-B9).

Each ships as ``<name>_mesh.vtu`` (the Tet10 mesh, metres) and ``<name>.npz``
(the `ReducedHousing`). Both are generated from the example gearboxes by
`drivetrain_mbs.examples.housings` (needs gmsh, the ``mesh`` extra; it lives on
the drivetrain_mbs side because it builds the example gearboxes)::

    python -m drivetrain_mbs.examples.housings

`housing_header` reads the names and bore positions of a catalog housing or
of a housing file without loading its matrices (the `Gearbox` checks use it).
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

from drivetrain_base.errors import ModelError

from ..mesh import HousingMesh, read_mesh
from ..reduced import ReducedHousing
from ..storage import read_header

NAMES = ("ev_two_stage", "vehicle_3axis")
"""Names of the bundled housings (the example gearboxes they belong to)."""


def folder() -> Path:
    """Folder of the bundled housing files.

    Returns
    -------
    Path
        The installed ``housing_models/catalog`` folder.
    """
    return Path(str(resources.files(__name__)))


def names() -> tuple[str, ...]:
    """Names of the bundled housings.

    Returns
    -------
    tuple of str
        Catalog names.
    """
    return NAMES


def _check(name: str) -> str:
    if name not in NAMES:
        raise ModelError(f"unknown catalog housing {name!r}; known: {', '.join(NAMES)}",
                         "housing_model")
    return name


def path(name: str) -> Path:
    """File of a bundled reduced housing.

    Parameters
    ----------
    name : str
        Catalog name.

    Returns
    -------
    Path
        The ``.npz`` file.
    """
    return folder() / f"{_check(name)}.npz"


def mesh_path(name: str) -> Path:
    """File of a bundled housing mesh (Tet10, metres).

    Parameters
    ----------
    name : str
        Catalog name.

    Returns
    -------
    Path
        The ``.vtu`` file.
    """
    return folder() / f"{_check(name)}_mesh.vtu"


def resolve(reference: str | Path) -> Path:
    """The housing file a reference means: a catalog name or a path.

    Parameters
    ----------
    reference : str or Path
        Catalog name (``"ev_two_stage"``) or path of a housing file.

    Returns
    -------
    Path
        Existing file.
    """
    if isinstance(reference, str) and reference in NAMES:
        return path(reference)
    file = Path(reference)
    if not file.is_file():
        raise ModelError(f"{str(reference)!r} is neither a catalog housing ({', '.join(NAMES)}) "
                         "nor an existing housing file", "housing_model")
    return file


def load(name: str) -> ReducedHousing:
    """Load a bundled reduced housing.

    Parameters
    ----------
    name : str
        Catalog name.

    Returns
    -------
    ReducedHousing
        The housing.
    """
    return ReducedHousing.load(path(name))


def load_mesh(name: str) -> HousingMesh:
    """Load a bundled housing mesh.

    Parameters
    ----------
    name : str
        Catalog name.

    Returns
    -------
    HousingMesh
        The Tet10 mesh.
    """
    return read_mesh(mesh_path(name))


def housing_header(reference: str | Path) -> dict:
    """Header (names, interface positions, metadata) of a catalog housing or housing file.

    Parameters
    ----------
    reference : str or Path
        Catalog name or file path.

    Returns
    -------
    dict
        The file's JSON header; cached per file and modification time.
    """
    file = resolve(reference).resolve()
    try:
        return _header(str(file), file.stat().st_mtime_ns)
    except ModelError as exc:
        raise ModelError(exc.reason, f"housing_model ({exc.path})") from None


@lru_cache(maxsize=32)
def _header(file: str, mtime: int) -> dict:
    return read_header(file)
