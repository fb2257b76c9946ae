"""Housing files: one ``.npz`` with numeric arrays and a JSON header, no pickle.

The member ``header_json`` (``header_json.npy`` in the archive, the UTF-8 JSON
text as a ``uint8`` array) holds ``format``, ``schema_version``, names,
positions, the damping model, the metadata and a SHA-256 checksum over every
array (name, dtype, shape, bytes) and the rest of the header. Reading uses
``numpy.load(..., allow_pickle=False)``; a file of a newer schema, a modified,
truncated or byte-damaged file, or a file of another kind raises `ModelError`.
"""

from __future__ import annotations

import hashlib
import json
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from drivetrain_mbs.errors import ModelError

from .floating import FloatingTerms
from .parts import HousingDamping, InterfacePoint, MeasuringPoint, SurfacePatches

SCHEMA_VERSION = 2
"""Version of the housing file layout written by this library (2: optional floating-frame
inertia terms ``floating_*``; schema 1 files are read without them)."""
_FLOATING = ("rigid_mass", "coupling", "mode_products", "position_products")
FORMAT = "drivetrain_mbs.reduced_housing"
"""Value of the header's ``format`` field."""
_HEADER = "header_json"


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
    np.savez_compressed(file, **arrays, **{_HEADER: np.frombuffer(text.encode(), np.uint8)})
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


def load_housing(path: str | Path):
    """Read a housing file written by `save_housing`.

    Parameters
    ----------
    path : str or Path
        Housing file.

    Returns
    -------
    ReducedHousing
        The housing.
    """
    from .reduced import ReducedHousing, SurfaceShapes
    file = Path(path)
    header, arrays = _read(file, with_arrays=True)
    stored = header.pop("checksum", None)
    if stored != _checksum(arrays, header):
        raise ModelError("the contents do not match the file's checksum: the file was "
                         "modified or damaged after it was written", str(file))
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
        return ReducedHousing(header["name"], arrays["mass"], arrays["stiffness"], ifs, patches,
                              pts, surface, HousingDamping(**header["damping"]),
                              header["metadata"], floating)
    except (KeyError, TypeError, IndexError) as exc:
        raise ModelError(f"incomplete housing file ({type(exc).__name__}: {exc})",
                         str(file)) from None
    except ModelError as exc:
        raise ModelError(exc.reason, f"{file}: {exc.path}") from None
