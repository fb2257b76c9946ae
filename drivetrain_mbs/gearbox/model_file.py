"""Model files: a `Gearbox` as TOML, with a schema version.

Layout (all values SI: m, kg, s, N, rad, Pa)::

    schema_version = 1
    name = "ev_two_stage"
    input_shaft = "input"
    output_shaft = "output"
    housing_model = "ev_two_stage"   (optional: catalog housing or housing file; a
                                      relative path is relative to the model file)
    [housing_mounts]       optional: [.default] and [.feet.<foot>] mounts (stiffness,
                           rotational_stiffness, damping, rotational_damping)
    [operating]            input_speed, input_torque, [operating.excitation]
    [materials.<name>]     youngs_modulus, poissons_ratio, density
    [shafts.<name>]        origin, axis, material, [[shafts.<name>.segments]]
    [gears.<name>]         shaft, position, teeth, normal_module, ...,
                           [.errors] pitch deviations and eccentricity (`GearErrors`)
    [meshes."<a>-<b>"]     gear_a, gear_b, center_distance, backlash, [.stiffness]
                           type = "iso6336" | "potential_energy" | "table",
                           [.modifications.gear_a/gear_b], [.damping], [.friction],
                           [.manufacturing_misalignment] in_plane, across_plane
    [bearings.<name>]      shaft, position, [bore], [outer_mass], [.stiffness]
                           type = "constant" (or any law's kind, nested curves as
                           sub-tables), [.catalog], [.damping]
    [disks.<name>]         shaft, position, mass, polar_inertia, diametral_inertia

Every problem (invalid TOML, an unknown key, a missing field, a wrong type, a
value in the wrong unit scale, a broken reference) raises `ModelError` with
the key path, e.g. ``gears.G1.normal_module``.

`save_gearbox` writes atomically (a temporary file in the same folder,
flushed, renamed over the target) and seals the file: its first line names a
seal (a hash of the model text) and its last line, ``# end of model <seal>``,
closes it. A sealed file that lacks its closing line was cut short (an
interrupted copy or write) and is refused, since TOML cut at a line boundary
still parses, with fields silently at their defaults. Editing a sealed file
by hand is fine (the seal is not a checksum of the current text); files
without a seal (hand-written, older versions) load as before.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import re
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import components  # noqa: F401  (imports, and so registers, every stiffness law)
from drivetrain_base.atomic_files import atomic_write
from ..components.bearings.bearing import (
    Bearing,
    BearingCatalog,
    BearingDamping,
    BearingStiffness,
)
from ..components.excitation import EngineExcitation, OperatingPoint
from ..components.gearing.gear import Gear
from ..components.gearing.gear_errors import GearErrors
from ..components.gearing.gear_pair import GearPair
from drivetrain_base.material import Material
from ..components.gearing.mesh_damping import MeshDamping
from ..components.gearing.mesh_models import MeshFriction, MeshStiffnessModel
from ..components.gearing.microgeometry import PairModifications, ToothModification
from ..components.gearing.misalignment import Misalignment
from ..components.mounts import HousingMounts, Mount
from ..components.shaft import Disk, Shaft, ShaftSegment
from ..errors import ModelError
from housing_models.catalog import NAMES

SCHEMA_VERSION = 1
"""Version of the model-file layout written by this library."""

_TOP_KEYS = {"schema_version", "name", "description", "input_shaft", "output_shaft",
             "housing", "operating", "materials", "shafts", "gears", "meshes", "bearings",
             "disks", "housing_model", "housing_mounts"}
_HEADER = ("# drivetrain_mbs gearbox model. Units are SI throughout: m, kg, s, N, rad, Pa\n"
           "# (speeds rad/s, stiffness N/m and N m/rad, damping N s/m and N m s/rad).\n")
_SEAL = re.compile(r"^# sealed (?P<seal>[0-9a-f]{16}): the file ends with the line "
                   r"'# end of model (?P=seal)'$", re.MULTILINE)


# --------------------------------------------------------------------- reading
def read_model_file(path: str | Path) -> dict[str, Any]:
    """Read and validate a gearbox model file into the fields of a `Gearbox`.

    Parameters
    ----------
    path : str or Path
        TOML model file.

    Returns
    -------
    dict
        The keyword arguments of `Gearbox` (``drivetrain_mbs.gearbox.load_gearbox``
        builds the model from them).
    """
    file = Path(path)
    try:
        text = file.read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelError(f"cannot read the model file: {exc.strerror or exc}", str(file)) from None
    except UnicodeDecodeError:
        raise ModelError("the model file is not UTF-8 text", str(file)) from None
    _check_sealed(text, str(file))
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"not valid TOML: {exc}", str(file)) from None
    return gearbox_fields(doc, folder=file.parent)


def _check_sealed(text: str, where: str) -> None:
    """A file `save_gearbox` sealed must still end with its closing line."""
    head = _SEAL.search(text[:2000])
    if head is None:
        return
    if f"\n# end of model {head['seal']}" not in text:
        raise ModelError(f"the file is cut short: it was saved by drivetrain_mbs with the "
                         f"seal {head['seal']} but lacks its last line '# end of model "
                         f"{head['seal']}' (an interrupted write or copy); its values cannot "
                         "be trusted", where)


def gearbox_fields(doc: Mapping[str, Any], folder: str | Path | None = None) -> dict[str, Any]:
    """Validate the parsed contents of a model file into the fields of a `Gearbox`.

    Parameters
    ----------
    doc : mapping
        Parsed TOML document.
    folder : str or Path, optional
        Folder a relative ``housing_model`` path is relative to (the model
        file's); by default the working directory.

    Returns
    -------
    dict
        The keyword arguments of `Gearbox` (``drivetrain_mbs.gearbox.gearbox_from_dict``
        builds the model from them).
    """
    doc = _as_table(doc, "")
    _check_keys(doc, "", _TOP_KEYS, {"schema_version", "shafts", "bearings"})
    _check_schema(doc["schema_version"])
    materials = {name: _build(Material, dict(_fields_of(t, f"materials.{name}", Material),
                                              name=name), f"materials.{name}", named=True)
                 for name, t in _named_tables(doc, "materials")}
    shafts = [_shaft(name, t, materials) for name, t in _named_tables(doc, "shafts")]
    gears = {name: _gear(name, t, materials) for name, t in _named_tables(doc, "gears")}
    meshes = [_mesh(name, t, gears) for name, t in _named_tables(doc, "meshes")]
    bearings = [_bearing(name, t) for name, t in _named_tables(doc, "bearings")]
    disks = [_build(Disk, dict(_fields_of(t, f"disks.{name}", Disk), name=name),
                    f"disks.{name}", named=True) for name, t in _named_tables(doc, "disks")]
    kwargs = {key: doc[key] for key in ("name", "description", "input_shaft", "output_shaft",
                                        "housing", "housing_model") if key in doc}
    if folder is not None and "housing_model" in kwargs:
        kwargs["housing_model"] = _housing_file(kwargs["housing_model"], Path(folder))
    if "operating" in doc:
        kwargs["operating"] = _operating(doc["operating"])
    if "housing_mounts" in doc:
        kwargs["housing_mounts"] = _mounts(doc["housing_mounts"])
    return dict(shafts=shafts, gears=list(gears.values()), meshes=meshes,
                bearings=bearings, disks=disks, **kwargs)


def _check_schema(value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ModelError(f"must be a whole number, got {value!r}", "schema_version")
    if value > SCHEMA_VERSION:
        raise ModelError(f"the file has schema {value}, written by a newer drivetrain_mbs; "
                         f"this version reads schema {SCHEMA_VERSION}", "schema_version")
    if value < 1:
        raise ModelError(f"unknown schema {value}", "schema_version")


def _as_table(value: Any, path: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ModelError(f"must be a table, got {type(value).__name__}", path or "model")
    return value


def _check_keys(table: Mapping, path: str, allowed: set[str], required: set[str]) -> None:
    where = (lambda k: f"{path}.{k}" if path else k)
    for key in table:
        if key not in allowed:
            raise ModelError(f"unknown key; expected one of {', '.join(sorted(allowed))}", where(key))
    for key in sorted(required):
        if key not in table:
            raise ModelError("missing field", where(key))


def _named_tables(doc: Mapping, section: str):
    tables = _as_table(doc.get(section, {}), section)
    for name, table in tables.items():
        yield name, _as_table(table, f"{section}.{name}")


def _init_fields(cls) -> tuple[set[str], set[str]]:
    """(all init field names, required ones) of a dataclass."""
    fields = [f for f in dataclasses.fields(cls) if f.init]
    required = {f.name for f in fields if f.default is dataclasses.MISSING
                and f.default_factory is dataclasses.MISSING}
    return {f.name for f in fields}, required


def _fields_of(table: Mapping, path: str, cls, exclude=("name",), extra=()) -> dict:
    allowed, required = _init_fields(cls)
    allowed = (allowed - set(exclude)) | set(extra)
    _check_keys(table, path, allowed, required - set(exclude))
    return dict(table)


def _build(cls, kwargs: dict, path: str, named: bool = False):
    """Construct a component; relative error paths of unnamed parts go under ``path``."""
    try:
        return cls(**kwargs)
    except ModelError as exc:
        raise (exc if named else exc.under(path)) from None


def _material(value: Any, path: str, materials: dict[str, Material]) -> Material:
    if not isinstance(value, str):
        raise ModelError(f"must name a material, got {value!r}", path)
    if value in materials:
        return materials[value]
    if value == "steel":
        return Material.steel()
    raise ModelError(f"unknown material {value!r} (defined: {', '.join(materials) or 'none'})", path)


def _shaft(name: str, table: Mapping, materials) -> Shaft:
    path = f"shafts.{name}"
    kwargs = _fields_of(table, path, Shaft)
    if "material" in kwargs:
        kwargs["material"] = _material(kwargs["material"], f"{path}.material", materials)
    segs = kwargs["segments"]
    if not isinstance(segs, list):
        raise ModelError("must be a list of segment tables", f"{path}.segments")
    kwargs["segments"] = [
        _build(ShaftSegment, _fields_of(_as_table(s, f"{path}.segments[{i}]"),
                                        f"{path}.segments[{i}]", ShaftSegment, exclude=()),
               f"{path}.segments[{i}]") for i, s in enumerate(segs)]
    return _build(Shaft, dict(kwargs, name=name), path, named=True)


def _gear(name: str, table: Mapping, materials) -> Gear:
    path = f"gears.{name}"
    kwargs = _fields_of(table, path, Gear)
    if "material" in kwargs:
        kwargs["material"] = _material(kwargs["material"], f"{path}.material", materials)
    if "errors" in kwargs:
        sub = _as_table(kwargs["errors"], f"{path}.errors")
        kwargs["errors"] = _build(GearErrors, _fields_of(sub, f"{path}.errors", GearErrors,
                                                         exclude=()), f"{path}.errors")
    return _build(Gear, dict(kwargs, name=name), path, named=True)


def _mesh(name: str, table: Mapping, gears: dict[str, Gear]) -> GearPair:
    path = f"meshes.{name}"
    kwargs = _fields_of(table, path, GearPair, exclude=())
    for key in ("gear_a", "gear_b"):
        ref = kwargs[key]
        if not isinstance(ref, str) or ref not in gears:
            raise ModelError(f"unknown gear {ref!r} (known: {', '.join(gears) or 'none'})",
                             f"{path}.{key}")
        kwargs[key] = gears[ref]
    expected = f"{kwargs['gear_a'].name}-{kwargs['gear_b'].name}"
    if name != expected:
        raise ModelError(f"a mesh is named after its gears: expected {expected!r}", path)
    if "stiffness" in kwargs:
        kwargs["stiffness"] = _typed(kwargs["stiffness"], f"{path}.stiffness",
                                     _kinds(MeshStiffnessModel), "mesh stiffness model")
    if "modifications" in kwargs:
        sub = _as_table(kwargs["modifications"], f"{path}.modifications")
        mods = _fields_of(sub, f"{path}.modifications", PairModifications, exclude=())
        for key in list(mods):
            gear = _as_table(mods[key], f"{path}.modifications.{key}")
            mods[key] = _build(ToothModification, _fields_of(
                gear, f"{path}.modifications.{key}", ToothModification, exclude=()),
                f"{path}.modifications.{key}")
        kwargs["modifications"] = _build(PairModifications, mods, f"{path}.modifications")
    for key, cls in (("damping", MeshDamping), ("friction", MeshFriction),
                     ("manufacturing_misalignment", Misalignment)):
        if key in kwargs:
            sub = _as_table(kwargs[key], f"{path}.{key}")
            kwargs[key] = _build(cls, _fields_of(sub, f"{path}.{key}", cls, exclude=()),
                                 f"{path}.{key}")
    return _build(GearPair, kwargs, path, named=True)


def _kinds(base: type) -> dict[str, type]:
    """kind -> class of every subclass of ``base`` that names its kind."""
    laws, todo = {}, list(base.__subclasses__())
    while todo:
        cls = todo.pop()
        todo.extend(cls.__subclasses__())
        if cls.kind:
            laws[cls.kind] = cls
    return laws


def _typed(value: Any, path: str, laws: dict[str, type], what: str):
    """Build a component from a table with ``type = <kind>``."""
    table = _as_table(value, path)
    kind = table.get("type")
    if not isinstance(kind, str) or kind not in laws:
        raise ModelError(f"unknown {what} {kind!r}; known: {', '.join(sorted(laws))}",
                         f"{path}.type")
    body = {k: v for k, v in table.items() if k != "type"}
    law = laws[kind]
    body = _fields_of(body, path, law, exclude=())
    for key, cls in getattr(law, "nested", {}).items():  # sub-tables, e.g. power-law curves
        if key in body:
            body[key] = _build(cls, _fields_of(_as_table(body[key], f"{path}.{key}"),
                                               f"{path}.{key}", cls, exclude=()), f"{path}.{key}")
    return _build(law, body, path)


def _bearing(name: str, table: Mapping) -> Bearing:
    path = f"bearings.{name}"
    kwargs = _fields_of(table, path, Bearing)
    kwargs["stiffness"] = _typed(kwargs["stiffness"], f"{path}.stiffness",
                                 _kinds(BearingStiffness), "stiffness law")
    for key, cls in (("catalog", BearingCatalog), ("damping", BearingDamping)):
        if key in kwargs:
            sub = _as_table(kwargs[key], f"{path}.{key}")
            kwargs[key] = _build(cls, _fields_of(sub, f"{path}.{key}", cls, exclude=()),
                                 f"{path}.{key}")
    return _build(Bearing, dict(kwargs, name=name), path, named=True)


def _operating(value: Any) -> OperatingPoint:
    table = _as_table(value, "operating")
    kwargs = _fields_of(table, "operating", OperatingPoint, exclude=())
    if "excitation" in kwargs:
        sub = _as_table(kwargs["excitation"], "operating.excitation")
        kwargs["excitation"] = _build(
            EngineExcitation, _fields_of(sub, "operating.excitation", EngineExcitation, exclude=()),
            "operating.excitation")
    return _build(OperatingPoint, kwargs, "operating", named=True)


def _housing_file(reference: Any, folder: Path) -> Any:
    """A relative housing-file path made absolute against the model file's folder."""
    if not isinstance(reference, str) or reference in NAMES or Path(reference).is_absolute():
        return reference
    return str((folder / reference).resolve())


def _relative_housing(reference: str, folder: Path) -> str:
    """A housing-file path written relative to the model file's folder where it can be."""
    if reference in NAMES:
        return reference
    try:
        return Path(os.path.relpath(Path(reference).resolve(), folder.resolve())).as_posix()
    except ValueError:  # another drive (Windows)
        return reference


def _mounts(value: Any) -> HousingMounts:
    path = "housing_mounts"
    table = _fields_of(_as_table(value, path), path, HousingMounts, exclude=())

    def mount(sub: Any, where: str) -> Mount:
        return _build(Mount, _fields_of(_as_table(sub, where), where, Mount, exclude=()), where)
    if "default" in table:
        table["default"] = mount(table["default"], f"{path}.default")
    if "feet" in table:
        table["feet"] = {name: mount(sub, f"{path}.feet.{name}")
                         for name, sub in _as_table(table["feet"], f"{path}.feet").items()}
    return _build(HousingMounts, table, path)


# --------------------------------------------------------------------- writing
def gearbox_to_dict(box: Gearbox) -> dict[str, Any]:
    """The model-file contents of a gearbox, as plain TOML-ready data.

    Parameters
    ----------
    box : Gearbox
        The model.

    Returns
    -------
    dict
        Nested dictionaries, lists, strings and numbers.
    """
    doc: dict[str, Any] = {"schema_version": SCHEMA_VERSION, "name": box.name}
    if box.description:
        doc["description"] = box.description
    doc.update(input_shaft=box.input_shaft, output_shaft=box.output_shaft, housing=box.housing)
    if box.housing_model is not None:
        doc["housing_model"] = box.housing_model
    if box.operating is not None:
        doc["operating"] = _plain(box.operating)
    if box.housing_mounts is not None:
        doc["housing_mounts"] = _plain(box.housing_mounts)
    materials = {c.material.name: c.material for group in (box.shafts, box.gears)
                 for c in group.values()}
    doc["materials"] = {n: _plain(m, skip=("name",)) for n, m in materials.items()}
    doc["shafts"] = {n: _plain(s, skip=("name",)) for n, s in box.shafts.items()}
    doc["gears"] = {n: _plain(g, skip=("name",)) for n, g in box.gears.items()}
    doc["meshes"] = {n: _plain(m) for n, m in box.meshes.items()}
    doc["bearings"] = {n: _plain(b, skip=("name",)) for n, b in box.bearings.items()}
    if box.disks:
        doc["disks"] = {n: _plain(d, skip=("name",)) for n, d in box.disks.items()}
    return doc


def _plain(obj: Any, skip: tuple[str, ...] = ()) -> dict[str, Any]:
    """Dataclass -> dict of plain values, without the fields in ``skip``."""
    out: dict[str, Any] = {}
    if isinstance(obj, (BearingStiffness, MeshStiffnessModel)):
        out["type"] = obj.kind
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if f.init and f.name not in skip and value is not None:
            out[f.name] = _value(value)
    return out


def _value(value: Any) -> Any:
    """A field value as plain data: materials and gears are referenced by name."""
    if isinstance(value, (Material, Gear)):
        return value.name
    if dataclasses.is_dataclass(value):
        return _plain(value)
    if isinstance(value, Mapping):
        return {k: _value(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [_value(v) for v in value]
    return value


def save_gearbox(box: Gearbox, path: str | Path) -> None:
    """Write a gearbox to a TOML model file.

    Parameters
    ----------
    box : Gearbox
        The model.
    path : str or Path
        Target file, replaced atomically (a crash leaves the old file or the
        new one, whole). A housing file (``housing_model`` a path, relative to the
        working directory in the model object) is written relative to the
        target's folder, so the pair can move together.
    """
    doc = gearbox_to_dict(box)
    if "housing_model" in doc:
        doc["housing_model"] = _relative_housing(doc["housing_model"], Path(path).parent)
    body = to_toml(doc)
    seal = hashlib.sha256(body.encode("utf-8")).hexdigest()[:16]
    text = (f"{_HEADER}# sealed {seal}: the file ends with the line '# end of model {seal}'\n"
            f"{body}# end of model {seal}\n")
    try:
        atomic_write(path, text.encode("utf-8"))
    except OSError as exc:
        raise ModelError(f"cannot write the model file: {exc.strerror or exc}",
                         str(path)) from None


_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def to_toml(doc: Mapping[str, Any]) -> str:
    """Render nested plain data as TOML: tables as sections, lists inline.

    Parameters
    ----------
    doc : mapping
        Strings, numbers, booleans, lists and nested mappings.

    Returns
    -------
    str
        TOML text that `tomllib` reads back to equal data.
    """
    lines: list[str] = []
    _toml_table((), doc, lines)
    return "\n".join(lines).lstrip("\n") + "\n"


def _toml_table(keys: tuple[str, ...], table: Mapping[str, Any], lines: list[str]) -> None:
    leaves = [(k, v) for k, v in table.items() if not isinstance(v, Mapping)]
    if leaves and keys:
        lines += ["", "[" + ".".join(_toml_key(k) for k in keys) + "]"]
    lines += [f"{_toml_key(k)} = {_toml_value(v)}" for k, v in leaves]
    for k, v in table.items():
        if isinstance(v, Mapping):
            _toml_table(keys + (k,), v, lines)


def _toml_key(key: str) -> str:
    return key if _BARE_KEY.match(key) else json.dumps(key, ensure_ascii=False)


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("nan" if value != value else
                                                         ("inf" if value > 0 else "-inf"))
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(v)}"
                                for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        if value and isinstance(value[0], Mapping):
            inner = ",\n".join("    " + _toml_value(v) for v in value)
            return "[\n" + inner + ",\n]"
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} to TOML")
