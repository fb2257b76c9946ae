"""Property tests: malformed models and parameters always end in a ModelError naming the field.

Mutated model files (any leaf replaced by any TOML value, keys deleted or
added) and malformed constructor arguments must never escape as an exception
from numpy, Python or deeper: only `ModelError`, whose path names the field
(for a value of the wrong type, exactly the mutated field).
"""

import copy
import dataclasses
import math
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

import drivetrain_mbs as dm
from drivetrain_mbs import (Bearing, BearingCatalog, ConstantStiffness, Disk, Gear, Material,
                            ModelError, OperatingPoint, ShaftSegment)
from drivetrain_mbs.gearbox import gearbox_from_dict
from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from drivetrain_mbs.units import deg, mm

BOX = dm.examples.ev_two_stage()
DOC = gearbox_to_dict(BOX)


def _leaves(node, prefix=()):
    """(key path tuple, value) of every scalar or list in a document."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, prefix + (k,))
    elif isinstance(node, list) and node and isinstance(node[0], dict):
        for i, v in enumerate(node):
            yield from _leaves(v, prefix + (i,))
    else:
        yield prefix, node


def _tables(node, prefix=()):
    if isinstance(node, dict):
        yield prefix, node
        for k, v in node.items():
            yield from _tables(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _tables(v, prefix + (i,))


LEAVES = list(_leaves(DOC))
TABLES = [p for p, _ in _tables(DOC)]


def dotted(keys) -> str:
    out = ""
    for k in keys:
        out += f"[{k}]" if isinstance(k, int) else (f".{k}" if out else k)
    return out


def _get(doc, keys):
    for k in keys:
        doc = doc[k]
    return doc


def _kind(value) -> str:
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number" if isinstance(value, float) else "int"
    return type(value).__name__


toml_values = st.recursive(
    st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
              st.text(max_size=8), st.booleans()),
    lambda inner: st.one_of(st.lists(inner, max_size=4),
                            st.dictionaries(st.text(min_size=1, max_size=6), inner, max_size=3)),
    max_leaves=6)


def _load(doc):
    """Load, returning the ModelError (or None); any other exception fails the test."""
    try:
        gearbox_from_dict(doc)
    except ModelError as exc:
        assert exc.path, f"ModelError without a path: {exc}"
        return exc
    return None


@given(st.sampled_from(LEAVES), toml_values)
def test_any_leaf_replaced_by_any_value(leaf, value):
    keys, original = leaf
    doc = copy.deepcopy(DOC)
    _get(doc, keys[:-1])[keys[-1]] = value
    err = _load(doc)
    type_changed = _kind(value) != _kind(original) and not (
        _kind(original) == "number" and _kind(value) == "int")
    if type_changed and isinstance(original, (int, float)) and not isinstance(original, bool):
        assert err is not None and err.path.startswith(dotted(keys)), (dotted(keys), err)


def _required_keys(keys) -> set[str] | None:
    """Keys a component table of DOC must hold (fields of its class without a default, and
    ``type`` of a typed table); None for collections of named tables."""
    if keys == ("operating",):
        cls = type(BOX.operating)
    elif keys[0] == "materials" and len(keys) == 2:
        cls = Material
    elif len(keys) >= 2 and keys[0] in ("shafts", "gears", "meshes", "bearings", "disks"):
        obj = getattr(BOX, keys[0])[keys[1]]
        for k in keys[2:]:
            obj = obj[k] if isinstance(k, int) else getattr(obj, k)
        cls = type(obj)
    else:
        return None
    required = {f.name for f in dataclasses.fields(cls) if f.init and f.name != "name"
                and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}
    return required | ({"type"} & set(_get(DOC, keys)))


def test_required_keys_are_known_for_the_component_tables():
    assert _required_keys(("gears", "G1")) == {"teeth", "normal_module", "pressure_angle",
                                               "face_width"}
    assert _required_keys(("bearings", "B1", "stiffness")) >= {"type", "radial"}
    assert _required_keys(("shafts", "input", "segments", 0)) == {"length", "outer_diameter"}
    assert _required_keys(("gears",)) is None


@given(st.sampled_from([p for p in TABLES if p]), st.data())
def test_any_key_deleted_or_added(table_keys, data):
    doc = copy.deepcopy(DOC)
    table = _get(doc, table_keys)
    if isinstance(table, dict) and table and data.draw(st.booleans()):
        key = data.draw(st.sampled_from(sorted(table)))
        del table[key]
        err = _load(doc)
        required = _required_keys(table_keys)
        if required is not None and key in required:
            where = dotted(table_keys + (key,))
            assert err is not None, f"deleting the required key {where} was accepted"
            assert err.path in (where, dotted(table_keys)), (where, str(err))
    elif isinstance(table, dict):
        table["zz_unknown"] = 1.0
        err = _load(doc)
        where = dotted(table_keys + ("zz_unknown",))
        assert err is not None, f"the unknown key {where} was accepted"
        assert err.path.endswith("zz_unknown") or err.path.startswith(dotted(table_keys)), (
            where, str(err))


GEARS = ["G1", "G2", "G3", "G4"]


@given(st.sampled_from(GEARS), st.integers(-50, 2))
def test_zero_or_negative_teeth(gear, teeth):
    doc = copy.deepcopy(DOC)
    doc["gears"][gear]["teeth"] = teeth
    assert _load(doc).path == f"gears.{gear}.teeth"


@given(st.sampled_from([k for k, v in LEAVES if isinstance(v, float)]))
def test_nan_anywhere(keys):
    doc = copy.deepcopy(DOC)
    _get(doc, keys[:-1])[keys[-1]] = math.nan
    err = _load(doc)
    assert err.path == dotted(keys) and "finite" in str(err)


@given(st.sampled_from(GEARS), st.floats(0.5, 40.0))
def test_module_in_millimetres(gear, module):
    doc = copy.deepcopy(DOC)
    doc["gears"][gear]["normal_module"] = module
    err = _load(doc)
    assert err.path == f"gears.{gear}.normal_module" and "mm" in str(err)


@given(st.floats(-1, 1), st.floats(-1, 1))
def test_non_parallel_meshed_shafts(ax, ay):
    doc = copy.deepcopy(DOC)
    if math.hypot(ax, ay) < 1e-3:
        ax = 0.1
    doc["shafts"]["intermediate"]["axis"] = [ax, ay, 1.0]
    assert _load(doc).path == "meshes.G1-G2"


@given(st.sampled_from(GEARS), st.floats(0.0, 5.0), st.booleans())
def test_gear_off_the_shaft(gear, distance, beyond_end):
    doc = copy.deepcopy(DOC)
    shaft = doc["shafts"][doc["gears"][gear]["shaft"]]
    length = sum(seg["length"] for seg in shaft["segments"])
    half = doc["gears"][gear]["face_width"] / 2
    position = length - half + 1e-6 + distance if beyond_end else half - 1e-6 - distance
    doc["gears"][gear]["position"] = position
    assert _load(doc).path == f"gears.{gear}.position"


@given(st.sampled_from([f"B{i}" for i in range(1, 9)]), st.text(min_size=1, max_size=10))
def test_unknown_bearing_reference(bearing, shaft):
    doc = copy.deepcopy(DOC)
    if shaft in doc["shafts"]:
        shaft += "_x"
    doc["bearings"][bearing]["shaft"] = shaft
    assert _load(doc).path == f"bearings.{bearing}.shaft"


# --- malformed constructor arguments (Python API) ------------------------------------
bad_numbers = st.one_of(st.just(math.nan), st.just(math.inf), st.just(-1.0), st.just(0.0),
                        st.text(max_size=5), st.booleans(), st.lists(st.floats(), max_size=2),
                        st.none())

GEAR_OK = dict(name="G", teeth=20, normal_module=2 * mm, pressure_angle=20 * deg,
               face_width=20 * mm)
CASES = {
    Gear: (GEAR_OK, ["teeth", "normal_module", "pressure_angle", "face_width"]),
    ShaftSegment: (dict(length=0.1, outer_diameter=0.05), ["length", "outer_diameter"]),
    Material: (dict(name="m", youngs_modulus=2e11, poissons_ratio=0.3, density=7800.0),
               ["youngs_modulus", "poissons_ratio", "density"]),
    ConstantStiffness: (dict(radial=1e8), ["radial"]),
    BearingCatalog: (dict(bore=0.05, outer_diameter=0.09, width=0.02, dynamic_load_rating=3e4,
                          static_load_rating=2e4), ["bore", "outer_diameter", "width",
                                                    "dynamic_load_rating"]),
    Disk: (dict(name="D", shaft="s", position=0.1, mass=2.0, polar_inertia=0.01,
                diametral_inertia=0.01), ["mass"]),
    OperatingPoint: (dict(input_speed=100.0, input_torque=10.0), ["input_speed", "input_torque"]),
}


@given(st.sampled_from(sorted(CASES, key=lambda c: c.__name__)), st.data())
def test_malformed_parameters_name_the_field(cls, data):
    base, fields = CASES[cls]
    field = data.draw(st.sampled_from(fields))
    value = data.draw(bad_numbers)
    kwargs = dict(base, **{field: value})
    if type(value) is float and value in (0.0, -1.0) and (cls is OperatingPoint
                                                          or field == "poissons_ratio"):
        return  # standstill, reverse speed or torque, nu = 0 are valid
    with pytest.raises(ModelError) as info:
        cls(**kwargs)
    assert re.search(rf"(^|\.){field}(\[|$)", info.value.path), info.value.path


@given(st.sampled_from(["radial", "axial", "tilting"]), bad_numbers)
def test_bearing_stiffness_inside_a_bearing_names_the_full_path(field, value):
    doc = copy.deepcopy(DOC)
    doc["bearings"]["B5"]["stiffness"][field] = value
    if value is None:
        del doc["bearings"]["B5"]["stiffness"][field]
    err = _load(doc)
    if type(value) is float and value == 0.0 and field != "radial":
        assert err is None or err.path == "shafts.intermediate"
    elif value is not None or field == "radial":
        assert err.path == f"bearings.B5.stiffness.{field}"
