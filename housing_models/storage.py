"""Housing files: one ``.npz`` with numeric arrays and a JSON header, no pickle.

The member ``header_json`` (``header_json.npy`` in the archive, the UTF-8 JSON
text as a ``uint8`` array) holds ``format``, ``schema_version``, names,
positions, the damping model, the metadata and a SHA-256 checksum over every
array (name, dtype, shape, bytes) and the rest of the header. Reading uses
``numpy.load(..., allow_pickle=False)``; a file of a newer schema, a modified,
truncated or byte-damaged file, or a file of another kind raises `ModelError`.

A file that reads back whole is also checked as physics (a checksum only says
the file is what its writer wrote): the header lists as many interfaces and
measuring points as the arrays hold rows for; the mass matrix is symmetric
positive definite (the floating one too, when stored); the stiffness matrix is
symmetric positive semi-definite with as many rigid-body modes as the
interface conditions leave: none with the feet fixed, six for a free housing
(`ReducedHousing.floating_housing`) or one without feet. Eigenvalues are
judged on the matrix scaled to a unit diagonal, against its largest one
(`PHYSICS_RTOL`), never absolutely. `save_housing` writes atomically.
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from drivetrain_base.atomic_files import atomic_write
from drivetrain_base.errors import ModelError

from .floating import FloatingTerms
from .parts import HousingDamping, InterfacePoint, MeasuringPoint, SurfacePatches, SurfaceShapes

SCHEMA_VERSION = 2
"""Version of the housing file layout written by this library (2: optional floating-frame
inertia terms ``floating_*``; schema 1 files are read without them)."""
_FLOATING = ("rigid_mass", "coupling", "mode_products", "position_products")
FORMAT = "drivetrain_mbs.reduced_housing"
"""Value of the header's ``format`` field."""
_HEADER = "header_json"
PHYSICS_RTOL = 1e-8
"""Eigenvalues of a unit-diagonal-scaled matrix below this fraction of its largest are zero."""
_ZIP, _NPY = b"PK\x03\x04", b"\x93NUMPY"


def housing_arrays(housing) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """The arrays and the JSON-ready header of a housing (without checksum).

    Parameters
    ----------
    housing : ReducedHousing
        The housing.

    Returns
    -------
    (dict, dict)
        Arrays by member name, and the header.
    """
    m = housing.n_coordinates
    ifs, pts = list(housing.interfaces.values()), list(housing.measuring_points.values())
    arrays = {
        "mass": housing.mass, "stiffness": housing.stiffness,
        "interface_rows": np.array([i.rows for i in ifs]).reshape(len(ifs), 6, m),
        "point_rows": np.array([p.rows for p in pts]).reshape(len(pts), 3, m),
        "patch_centroids": housing.patches.centroids, "patch_areas": housing.patches.areas,
        "patch_normals": housing.patches.normals, "patch_rows": housing.patches.rows,
        "patch_exterior": housing.patches.exterior,
    }
    if housing.surface is not None:
        s = housing.surface
        arrays.update(surface_points=s.points, surface_triangles=s.triangles,
                      surface_frequencies=s.frequencies, surface_shapes=s.shapes)
    if housing.floating is not None:
        arrays.update({f"floating_{k}": getattr(housing.floating, k) for k in _FLOATING})
    header = {
        "format": FORMAT, "schema_version": SCHEMA_VERSION, "name": housing.name,
        "floating": housing.floating is not None,
        "damping": {"modal_ratio": housing.damping.modal_ratio, "alpha": housing.damping.alpha,
                    "beta": housing.damping.beta},
        "interfaces": [{"name": i.name, "kind": i.kind, "position": list(i.position),
                        "axis": None if i.axis is None else list(i.axis), "radius": i.radius,
                        "width": i.width, "n_nodes": i.n_nodes} for i in ifs],
        "measuring_points": [{"name": p.name, "position": list(p.position),
                              "requested": None if p.requested is None else list(p.requested)}
                             for p in pts],
        "metadata": housing.metadata,
    }
    return {k: np.ascontiguousarray(v) for k, v in arrays.items()}, header


def _checksum(arrays: dict[str, np.ndarray], header: dict[str, Any]) -> str:
    h = hashlib.sha256(json.dumps(header, sort_keys=True).encode())
    for key in sorted(arrays):
        a = np.ascontiguousarray(arrays[key])
        h.update(f"{key}|{a.dtype.str}|{a.shape}".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def save_housing(housing, path: str | Path) -> Path:
    """Write a housing file.

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    path : str or Path
        Target; ``.npz`` is appended if missing.

    Returns
    -------
    Path
        The written file.
    """
    file = Path(path)
    if file.suffix != ".npz":
        file = file.with_name(file.name + ".npz")
    arrays, header = housing_arrays(housing)
    header["checksum"] = _checksum(arrays, header)
    text = json.dumps(header, sort_keys=True, allow_nan=False)
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays, **{_HEADER: np.frombuffer(text.encode(), np.uint8)})
    atomic_write(file, buffer.getvalue())
    return file


def read_header(path: str | Path) -> dict[str, Any]:
    """The JSON header of a housing file (names, metadata), without loading the matrices.

    Parameters
    ----------
    path : str or Path
        Housing file.

    Returns
    -------
    dict
        The header; schema and format are checked.
    """
    return _read(Path(path), with_arrays=False)[0]


_DAMAGE = (OSError, EOFError, zipfile.BadZipFile, zlib.error, ValueError)
"""What numpy, zipfile and zlib raise for a truncated or byte-damaged archive (a flipped
byte in a member gives ``BadZipFile`` "Bad CRC-32" or ``zlib.error``)."""


def _read(file: Path, with_arrays: bool) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The checked header and (if asked) every array of a housing file; `ModelError`
    naming the file when it cannot be read."""
    try:
        _check_magic(file)
        data = np.load(file, allow_pickle=False)
        if not isinstance(data, np.lib.npyio.NpzFile):      # a plain .npy array
            raise ModelError("not a housing file (one array, not an .npz archive)", str(file))
        with data:
            if _HEADER not in data.files:
                raise ModelError("not a housing file (no header)", str(file))
            header = json.loads(bytes(data[_HEADER]).decode("utf-8"))
            arrays = {k: data[k] for k in data.files if k != _HEADER} if with_arrays else {}
    except ModelError:
        raise
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        raise ModelError(f"cannot read the housing file: {exc.strerror}", str(file)) from None
    except _DAMAGE as exc:
        raise ModelError(f"cannot read the housing file: it is damaged or not a housing "
                         f".npz archive ({_kind(exc)}: {exc})", str(file)) from None
    _check_header(header, str(file))
    return header, arrays


def _check_magic(file: Path) -> None:
    """A file that is neither a zip (npz) nor an npy array is named for what it is."""
    with open(file, "rb") as f:
        start = f.read(8)
    if start.startswith(_ZIP) or start.startswith(_NPY):
        return
    if not start:
        raise ModelError("cannot read the housing file: it is empty", str(file))
    try:
        start.decode("utf-8")
        what = "a text file"
    except UnicodeDecodeError:
        what = "binary data of another kind"
    raise ModelError(f"cannot read the housing file: it is {what} (starts with {start!r}), "
                     "not a housing .npz archive", str(file))


def _kind(exc: Exception) -> str:
    kind = type(exc)
    return kind.__name__ if kind.__module__ == "builtins" else f"{kind.__module__}.{kind.__name__}"


def _check_header(header: Any, where: str) -> None:
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise ModelError(f"not a housing file (format is not {FORMAT!r})", where)
    version = header.get("schema_version")
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise ModelError(f"invalid schema_version {version!r}", f"{where}: schema_version")
    if version > SCHEMA_VERSION:
        raise ModelError(f"the file has schema {version}, written by a newer drivetrain_mbs; "
                         f"this version reads schema {SCHEMA_VERSION}",
                         f"{where}: schema_version")


def load_housing(path: str | Path, housing_class: type):
    """Read a housing file written by `save_housing`.

    Parameters
    ----------
    path : str or Path
        Housing file.
    housing_class : type
        The class to build, `ReducedHousing` (passed in by ``ReducedHousing.load``:
        this module sits below the class, which uses it to save and compare).

    Returns
    -------
    ReducedHousing
        The housing.
    """
    file = Path(path)
    header, arrays = _read(file, with_arrays=True)
    stored = header.pop("checksum", None)
    if stored != _checksum(arrays, header):
        raise ModelError("the contents do not match the file's checksum: the file was "
                         "modified or damaged after it was written", str(file))
    _check_counts(header, arrays, str(file))
    try:
        ifs = [InterfacePoint(i["name"], i["kind"], tuple(i["position"]), arrays["interface_rows"][k],
                              axis=None if i["axis"] is None else tuple(i["axis"]),
                              radius=i["radius"], width=i["width"], n_nodes=i["n_nodes"])
               for k, i in enumerate(header["interfaces"])]
        pts = [MeasuringPoint(p["name"], tuple(p["position"]), arrays["point_rows"][k],
                              None if p["requested"] is None else tuple(p["requested"]))
               for k, p in enumerate(header["measuring_points"])]
        patches = SurfacePatches(arrays["patch_centroids"], arrays["patch_areas"],
                                 arrays["patch_normals"], arrays["patch_rows"],
                                 arrays["patch_exterior"])
        surface = None
        if "surface_points" in arrays:
            surface = SurfaceShapes(arrays["surface_points"], arrays["surface_triangles"],
                                    arrays["surface_frequencies"], arrays["surface_shapes"])
        floating = None
        if header.get("floating", False):
            floating = FloatingTerms(*(arrays[f"floating_{k}"] for k in _FLOATING))
        housing = housing_class(header["name"], arrays["mass"], arrays["stiffness"], ifs,
                                 patches, pts, surface, HousingDamping(**header["damping"]),
                                 header["metadata"], floating)
    except (KeyError, TypeError, IndexError) as exc:
        raise ModelError(f"incomplete housing file ({type(exc).__name__}: {exc})",
                         str(file)) from None
    except ModelError as exc:
        raise ModelError(exc.reason, f"{file}: {exc.path}") from None
    check_physics(housing, str(file))
    return housing


def _check_counts(header: dict, arrays: dict, where: str) -> None:
    """The header names exactly as many interfaces and points as the arrays have rows for."""
    for section, member in (("interfaces", "interface_rows"), ("measuring_points", "point_rows")):
        named, rows = header.get(section), arrays.get(member)
        if not isinstance(named, list) or rows is None:
            continue  # reported as an incomplete file
        if len(named) != len(rows):
            raise ModelError(f"header and arrays disagree: the header lists {len(named)} "
                             f"{section}, the array {member} holds rows for {len(rows)}",
                             f"{where}: {section}")


def check_physics(housing, where: str) -> None:
    """Mass positive definite, stiffness positive semi-definite with the implied rigid modes.

    Parameters
    ----------
    housing : ReducedHousing
        The housing read from a file.
    where : str
        The file (for the error's key path).
    """
    _definite(housing.mass, f"{where}: mass", "mass matrix")
    if housing.floating is not None:
        _definite(housing.floating_matrices()[0], f"{where}: floating", "floating mass matrix")
    rigid = 6 if housing.is_free or not housing.feet else 0
    zero = _semi_definite(housing.stiffness, f"{where}: stiffness")
    if zero != rigid:
        held = ("free (no fixed feet): six rigid-body modes" if rigid else
                f"held at its {len(housing.feet)} fixed feet: no rigid-body mode")
        raise ModelError(f"check 'stiffness rigid-body modes' failed: the stiffness matrix has "
                         f"{zero} zero eigenvalues, but the housing is {held}", f"{where}: "
                         "stiffness")


def _scaled_eigenvalues(A: np.ndarray, where: str, what: str) -> np.ndarray:
    d = np.diag(A)
    if not np.all(np.isfinite(A)):
        raise ModelError(f"check '{what} finite' failed: it holds NaN or infinite values", where)
    bad = np.flatnonzero(d <= 0.0)
    if bad.size:
        raise ModelError(f"check '{what} positive diagonal' failed: diagonal entry {bad[0]} is "
                         f"{d[bad[0]]:.6g} (a kinetic or strain energy cannot be <= 0)", where)
    s = 1.0 / np.sqrt(d)
    return np.linalg.eigvalsh(A * np.outer(s, s))


def _definite(A: np.ndarray, where: str, what: str) -> None:
    w = _scaled_eigenvalues(A, where, what)
    if w[0] <= PHYSICS_RTOL * w[-1]:
        raise ModelError(f"check '{what} positive definite' failed: smallest eigenvalue of the "
                         f"unit-diagonal scaled matrix {w[0]:.3g}, largest {w[-1]:.3g}", where)


def _semi_definite(A: np.ndarray, where: str) -> int:
    """Number of zero eigenvalues; `ModelError` when the matrix is indefinite."""
    w = _scaled_eigenvalues(A, where, "stiffness matrix")
    if w[0] < -PHYSICS_RTOL * w[-1]:
        raise ModelError(f"check 'stiffness matrix positive semi-definite' failed: eigenvalue "
                         f"{w[0]:.3g} of the unit-diagonal scaled matrix (largest {w[-1]:.3g}) "
                         "is negative", where)
    return int(np.sum(w <= PHYSICS_RTOL * w[-1]))
