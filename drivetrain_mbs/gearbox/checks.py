"""Consistency checks of a gearbox description.

Each check raises `ModelError` with the key path of the offending field, in
the order a designer would fix them: names and references first, then the
placement on the shafts, the mesh geometry, the bearing support and the
torque path.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ModelError
from .topology import Topology
from housing_models.catalog import housing_header

CENTER_DISTANCE_TOLERANCE = 1e-5
"""Largest accepted difference between shaft distance and center distance (m)."""
PARALLEL_TOLERANCE = 1e-6
"""Largest accepted angle between the axes of meshed shafts (rad)."""
FIT_TOLERANCE = 1e-4
"""Largest accepted difference between a bore and its shaft seat diameter (m)."""
_MM = 1e-3


def check_gearbox(box) -> Topology:
    """Run every consistency check on a gearbox.

    Parameters
    ----------
    box : Gearbox
        The gearbox under construction.

    Returns
    -------
    Topology
        The analysed shaft graph (it is part of the checks).
    """
    _check_unique_names(box)
    _check_materials(box)
    _check_references(box)
    for shaft in box.shafts.values():
        _check_placement(box, shaft)
    for mesh in box.meshes.values():
        _check_mesh_geometry(box, mesh)
    for shaft in box.shafts.values():
        _check_support(box, shaft)
    if box.housing_model is not None:
        _check_housing_bores(box)
        if box.housing_mounts is not None:
            _check_mounts(box)
    elif box.housing_mounts is not None:
        raise ModelError("mounts need a housing_model (a catalog name or a housing file) "
                         "whose feet they hold", "housing_mounts")
    elif box.housing != "rigid":
        raise ModelError(f"the {box.housing!r} coupling needs a housing_model (a catalog name "
                         "or a housing file)", "housing")
    return Topology.of(box)


def _check_unique_names(box) -> None:
    seen: dict[str, str] = {}
    for section in ("shafts", "gears", "bearings", "disks"):
        for name in getattr(box, section):
            if name in seen:
                raise ModelError(f"the name {name!r} is already used in {seen[name]}: names "
                                 "must be unique across shafts, gears, bearings and disks",
                                 f"{section}.{name}")
            seen[name] = section


def _check_materials(box) -> None:
    known: dict[str, object] = {}
    owners = [(f"shafts.{s.name}", s.material) for s in box.shafts.values()]
    owners += [(f"gears.{g.name}", g.material) for g in box.gears.values()]
    for owner, material in owners:
        other = known.setdefault(material.name, material)
        if other != material:
            raise ModelError(f"two different materials are named {material.name!r}",
                             f"{owner}.material")


def _check_references(box) -> None:
    for section in ("gears", "bearings", "disks"):
        for comp in getattr(box, section).values():
            if comp.shaft is None:
                raise ModelError("must name the shaft carrying it", f"{section}.{comp.name}.shaft")
            if comp.shaft not in box.shafts:
                raise ModelError(f"unknown shaft {comp.shaft!r} (known: "
                                 f"{', '.join(box.shafts)})", f"{section}.{comp.name}.shaft")
    for name, mesh in box.meshes.items():
        for key in ("gear_a", "gear_b"):
            gear = getattr(mesh, key)
            if gear.name not in box.gears:
                raise ModelError(f"unknown gear {gear.name!r}", f"meshes.{name}.{key}")
            if box.gears[gear.name] != gear:
                raise ModelError(f"gear {gear.name!r} differs from gears.{gear.name}",
                                 f"meshes.{name}.{key}")
    for key in ("input_shaft", "output_shaft"):
        value = getattr(box, key)
        if value is None:
            raise ModelError("must be given for a gearbox with several shafts", key)
        if value not in box.shafts:
            raise ModelError(f"unknown shaft {value!r} (known: {', '.join(box.shafts)})", key)
    if len(box.shafts) > 1 and box.output_shaft == box.input_shaft:
        raise ModelError(f"is the input shaft {box.input_shaft!r} as well: with several shafts "
                         "the output must be another shaft (the torque path would be empty, "
                         "ratio 1 and no mesh loaded)", "output_shaft")


def _extent(comp) -> float:
    """Axial extent of a component on its shaft (m)."""
    if hasattr(comp, "face_width"):
        return comp.face_width
    return getattr(comp, "width", 0.0)


def _check_placement(box, shaft) -> None:
    items = sorted(box.components_on(shaft.name), key=lambda c: c.position - _extent(c) / 2)
    for comp in items:
        section = _section(comp)
        half = _extent(comp) / 2
        if comp.position - half < -1e-9 or comp.position + half > shaft.length + 1e-9:
            raise ModelError(
                f"{comp.name} spans {(comp.position - half) / _MM:.2f} to "
                f"{(comp.position + half) / _MM:.2f} mm, outside shaft {shaft.name!r} "
                f"(0 to {shaft.length / _MM:.2f} mm)", f"{section}.{comp.name}.position")
        if section == "gears":
            _check_gear_seat(shaft, comp)
        elif section == "bearings":
            _check_bearing_seat(shaft, comp)
    sized = [c for c in items if _extent(c) > 0.0]
    for first, second in zip(sized[:-1], sized[1:]):
        if second.position - _extent(second) / 2 < first.position + _extent(first) / 2 - 1e-9:
            raise ModelError(f"{second.name} overlaps {first.name} on shaft {shaft.name!r}",
                             f"{_section(second)}.{second.name}.position")


def _section(comp) -> str:
    return {"Gear": "gears", "Bearing": "bearings", "Disk": "disks"}[type(comp).__name__]


def _seat_diameter(shaft, comp) -> float:
    """Largest shaft outer diameter under a component's axial extent (m)."""
    half = _extent(comp) / 2
    return shaft.outer_diameter_at(comp.position - half, comp.position + half)


def _check_gear_seat(shaft, gear) -> None:
    seat = _seat_diameter(shaft, gear)
    path = f"gears.{gear.name}"
    if gear.bore_diameter > 0.0:
        if abs(gear.bore_diameter - seat) > FIT_TOLERANCE:
            raise ModelError(f"bore {gear.bore_diameter / _MM:.2f} mm does not fit the shaft "
                             f"seat of {seat / _MM:.2f} mm on {shaft.name!r}",
                             f"{path}.bore_diameter")
    elif gear.root_diameter <= seat:
        raise ModelError(f"integral gear: root diameter {gear.root_diameter / _MM:.2f} mm is not "
                         f"above the shaft diameter {seat / _MM:.2f} mm under its face",
                         f"{path}.position")


def _check_bearing_seat(shaft, bearing) -> None:
    if bearing.catalog is None:
        return
    seat = _seat_diameter(shaft, bearing)
    if abs(bearing.catalog.bore - seat) > FIT_TOLERANCE:
        raise ModelError(f"bore {bearing.catalog.bore / _MM:.2f} mm does not fit the journal "
                         f"diameter {seat / _MM:.2f} mm of {shaft.name!r}",
                         f"bearings.{bearing.name}.catalog.bore")


def mesh_frame(box, mesh) -> dict[str, np.ndarray | float]:
    """Geometry of a mesh in the housing frame.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    mesh : GearPair
        One of its meshes.

    Returns
    -------
    dict
        ``axis`` (gear A's shaft axis), ``center_direction`` (unit vector from
        A's axis to B's, normal to the axis), ``distance`` (between the axes,
        m), ``angle`` (between the axes, rad), ``overlap`` (axial overlap of
        the faces, m) and ``mid`` (axial coordinate of the overlap centre along
        ``axis``, m).
    """
    sa, sb = box.shafts[mesh.gear_a.shaft], box.shafts[mesh.gear_b.shaft]
    e_a, e_b = np.array(sa.axis), np.array(sb.axis)
    angle = math.asin(min(float(np.linalg.norm(np.cross(e_a, e_b))), 1.0))
    c_a = np.array(sa.point(mesh.gear_a.position))
    c_b = np.array(sb.point(mesh.gear_b.position))
    offset = c_b - c_a
    radial = offset - offset.dot(e_a) * e_a
    distance = float(np.linalg.norm(radial))
    s_a, s_b = float(c_a.dot(e_a)), float(c_b.dot(e_a))
    ha, hb = mesh.gear_a.face_width / 2, mesh.gear_b.face_width / 2
    lo, hi = max(s_a - ha, s_b - hb), min(s_a + ha, s_b + hb)
    return {"axis": e_a, "center_direction": radial / distance if distance > 0 else radial,
            "distance": distance, "angle": angle, "overlap": hi - lo, "mid": 0.5 * (lo + hi)}


def _check_mesh_geometry(box, mesh) -> None:
    path = f"meshes.{mesh.name}"
    if mesh.gear_a.shaft == mesh.gear_b.shaft:
        raise ModelError(f"gears {mesh.gear_a.name} and {mesh.gear_b.name} are on the same "
                         f"shaft {mesh.gear_a.shaft!r}", path)
    frame = mesh_frame(box, mesh)
    if frame["angle"] > PARALLEL_TOLERANCE:
        raise ModelError(f"shafts {mesh.gear_a.shaft!r} and {mesh.gear_b.shaft!r} are not "
                         f"parallel ({math.degrees(frame['angle']):.4g} deg between the axes): "
                         "only parallel-axis cylindrical gears are supported", path)
    a = mesh.working_center_distance
    if abs(frame["distance"] - a) > CENTER_DISTANCE_TOLERANCE:
        raise ModelError(f"the shafts {mesh.gear_a.shaft!r} and {mesh.gear_b.shaft!r} are "
                         f"{frame['distance'] / _MM:.4f} mm apart but the pair's center "
                         f"distance is {a / _MM:.4f} mm", path)
    common = mesh.face_width
    if frame["overlap"] < common - 1e-6:
        raise ModelError(f"the faces of {mesh.gear_a.name} and {mesh.gear_b.name} overlap over "
                         f"{max(frame['overlap'], 0.0) / _MM:.2f} mm of the common face width "
                         f"{common / _MM:.2f} mm: align the gear positions", path)


def _check_support(box, shaft) -> None:
    bearings = [b for b in box.bearings.values() if b.shaft == shaft.name]
    path = f"shafts.{shaft.name}"
    if not bearings:
        raise ModelError("no bearing supports this shaft", path)
    positions = {round(b.position, 9) for b in bearings}
    if len(positions) < 2 and not any(b.stiffness.carries_moment for b in bearings):
        raise ModelError("one bearing position without tilting stiffness leaves the shaft free "
                         "to tilt: add a bearing or give it a tilting stiffness", path)
    if not any(b.stiffness.carries_axial_load for b in bearings):
        raise ModelError("no bearing on this shaft has axial stiffness: the shaft floats "
                         "axially", path)


BORE_TOLERANCE = 1e-3
"""Largest accepted distance between a bearing centre and its housing bore centre (m)."""


def _check_housing_bores(box) -> None:
    """Every bearing names a bore of the housing model, centred on it and of its size."""
    header = housing_header(box.housing_model)
    bores = {i["name"]: i for i in header["interfaces"] if i["kind"] == "bore"}
    for b in box.bearings.values():
        path = f"bearings.{b.name}.bore"
        if b.bore_name not in bores:
            raise ModelError(f"housing {box.housing_model!r} has no bore {b.bore_name!r} "
                             f"(bores: {', '.join(bores) or 'none'})", path)
        bore = bores[b.bore_name]
        offset = float(np.linalg.norm(np.subtract(box.shafts[b.shaft].point(b.position),
                                                  bore["position"])))
        if offset > BORE_TOLERANCE:
            raise ModelError(f"the bearing centre is {offset / _MM:.2f} mm from the centre of "
                             f"bore {b.bore_name!r} of housing {box.housing_model!r}", path)
        outer = None if b.catalog is None else b.catalog.outer_diameter / 2
        if outer is not None and abs(outer - bore["radius"]) > FIT_TOLERANCE:
            raise ModelError(f"bore {b.bore_name!r} has radius {bore['radius'] / _MM:.2f} mm, "
                             f"the bearing's outer radius is {outer / _MM:.2f} mm", path)


def _check_mounts(box) -> None:
    """The mounts name feet of the housing model, hold all its rigid motions, and the
    housing file has the floating-frame inertia (schema 2)."""
    header = housing_header(box.housing_model)
    if not header.get("floating", False):
        raise ModelError(f"housing {box.housing_model!r} has no rigid-body inertia terms (a "
                         "schema 1 file): reduce it again with this version for mounts",
                         "housing_mounts")
    feet = {i["name"]: i["position"] for i in header["interfaces"] if i["kind"] == "foot"}
    try:
        box.housing_mounts.check_feet(feet)
    except ModelError as exc:
        raise exc.under("housing_mounts") from None
