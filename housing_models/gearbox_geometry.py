"""Housing geometry read off a `drivetrain_mbs.Gearbox`: bores, clearances, envelope."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.errors import ModelError

from .interfaces import Bore


@dataclass(frozen=True)
class KeepOut:
    """A cylinder along z kept free of walls and webs (a shaft or gear envelope).

    Parameters
    ----------
    name : str
        What it clears, e.g. ``"gear G4"``.
    center : (float, float)
        Axis position (x, y) (m).
    radius : float
        Radius (m).
    z_range : (float, float)
        Axial extent, clearance included (m).
    margin : float, optional
        Axial clearance (m) included at each end of ``z_range``; a boss on the same
        axis may reach into it (a bearing seat beside its shaft shoulder).
    """

    name: str
    center: tuple[float, float]
    radius: float
    z_range: tuple[float, float]
    margin: float = 0.0


def bore_name(bearing) -> str:
    """The housing bore a bearing sits in: its ``bore`` field, else its own name.

    Parameters
    ----------
    bearing : drivetrain_mbs.Bearing
        The bearing.

    Returns
    -------
    str
        Bore name.
    """
    return getattr(bearing, "bore", None) or bearing.name


def bores_of(box) -> list[Bore]:
    """One `Bore` per bearing seat: centre on the shaft axis, outer radius, width.

    Parameters
    ----------
    box : drivetrain_mbs.Gearbox
        The gearbox; every bearing needs catalog data.

    Returns
    -------
    list of Bore
        Bores in bearing order (bearings naming the same bore share it).
    """
    out: dict[str, Bore] = {}
    for b in box.bearings.values():
        if b.catalog is None:
            raise ModelError("catalog data (outer diameter, width) is needed to place the "
                             "housing bore", f"bearings.{b.name}.catalog")
        shaft = box.shafts[b.shaft]
        bore = Bore(bore_name(b), tuple(shaft.point(b.position)), tuple(shaft.axis),
                    b.catalog.outer_diameter / 2, b.catalog.width)
        name = bore.name
        if name in out and out[name] != bore:
            raise ModelError(f"bearings sharing bore {name!r} must have the same seat",
                             f"bearings.{b.name}.bore")
        out[name] = bore
    for bore in out.values():
        if abs(abs(bore.axis[2]) - 1.0) > 1e-9:
            raise ModelError("generated housings need all shafts parallel to z", "shafts")
    return list(out.values())


def keep_outs_of(box, clearance: float, axial_clearance: float):
    """Clearance cylinders around every shaft and every gear's tip circle.

    Parameters
    ----------
    box : drivetrain_mbs.Gearbox
        The gearbox.
    clearance : float
        Radial clearance (m).
    axial_clearance : float
        Axial clearance beside the gear faces and shaft ends (m).

    Returns
    -------
    list of KeepOut
        Shafts first, then gears.
    """
    out = []
    for s in box.shafts.values():
        z = sorted([s.origin[2], s.origin[2] + s.axis[2] * s.length])
        r = s.outer_diameter_at(0.0, s.length) / 2 + clearance
        out.append(KeepOut(f"shaft {s.name}", (s.origin[0], s.origin[1]), r,
                           (z[0] - axial_clearance, z[1] + axial_clearance), axial_clearance))
    for g in box.gears.values():
        c = box.shafts[g.shaft].point(g.position)
        out.append(KeepOut(f"gear {g.name}", (c[0], c[1]), g.outside_diameter / 2 + clearance,
                           (c[2] - g.face_width / 2 - axial_clearance,
                            c[2] + g.face_width / 2 + axial_clearance), axial_clearance))
    return out


def envelope(box, bores, boss: float, clearance: float, wall: float):
    """Outer box corners enclosing gear tips, shafts and bosses with clearance.

    Parameters
    ----------
    box : drivetrain_mbs.Gearbox
        The gearbox.
    bores : sequence of Bore
        Its bores.
    boss : float
        Radial boss thickness (m).
    clearance : float
        Gap to the inner wall faces (m).
    wall : float
        Wall thickness (m).

    Returns
    -------
    (tuple, tuple)
        Lower and upper outer corners (m).
    """
    circles = [(k.center, k.radius) for k in keep_outs_of(box, clearance, 0.0)]
    circles += [((b.center[0], b.center[1]), b.radius + boss + clearance) for b in bores]
    c = np.array([xy for xy, _ in circles])
    r = np.array([rad for _, rad in circles])
    lo_xy, hi_xy = (c - r[:, None]).min(axis=0) - wall, (c + r[:, None]).max(axis=0) + wall
    z0 = min(b.center[2] - b.width / 2 for b in bores)
    z1 = max(b.center[2] + b.width / 2 for b in bores)
    for g in box.gears.values():
        zc = box.shafts[g.shaft].point(g.position)[2]
        if zc - g.face_width / 2 < z0 + wall or zc + g.face_width / 2 > z1 - wall:
            raise ModelError("the gear reaches into an end wall: the outer bearings must "
                             "enclose every gear", f"gears.{g.name}.position")
    return (float(lo_xy[0]), float(lo_xy[1]), float(z0)), (float(hi_xy[0]), float(hi_xy[1]),
                                                          float(z1))


def check_clearances(spec) -> None:
    """Refuse bosses that cut into another shaft's or gear's clearance, or lose their wall.

    Parameters
    ----------
    spec : HousingSpec
        The housing description.
    """
    for bore in spec.bores:
        z0, z1 = spec.boss_range(bore)
        outer = bore.radius + spec.boss
        for k in spec.keep_outs:
            d = float(np.hypot(k.center[0] - bore.center[0], k.center[1] - bore.center[1]))
            inset = k.margin if d < 1e-9 else 0.0
            if k.z_range[1] - inset <= z0 or k.z_range[0] + inset >= z1:
                continue
            if d < 1e-9:
                if k.radius >= outer:
                    raise ModelError(f"the {k.name} clearance ({k.radius * 1e3:.1f} mm) reaches "
                                     f"past the boss ({outer * 1e3:.1f} mm): the boss would hang "
                                     "free; increase the boss thickness", f"bores.{bore.name}")
            elif d < k.radius + outer:
                raise ModelError(f"the boss (outer radius {outer * 1e3:.1f} mm) cuts into the "
                                 f"{k.name} clearance (radius {k.radius * 1e3:.1f} mm, axes "
                                 f"{d * 1e3:.1f} mm apart)", f"bores.{bore.name}")
