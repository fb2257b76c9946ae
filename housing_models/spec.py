"""Parametric description of a thin-walled gearbox housing.

A `HousingSpec` is a closed box of constant wall thickness whose shafts run
along z, with

- a transverse web (bulkhead) at every group of bearing seats that overlap
  axially, unless the group sits in an end wall;
- a boss (thick ring) around every bore, spanning its seat and its web;
- the bores themselves (through holes of the bearing outer diameter);
- clearance holes cut from the walls and webs around every shaft and gear
  (`KeepOut` cylinders), made before the bosses are added;
- perimeter ribs on the outside at the web positions;
- rectangular feet (flanges) at the bottom (-y side), their bottom faces the
  mounting faces.

`HousingSpec.for_gearbox` derives all of it from a `drivetrain_mbs.Gearbox`
(bearing positions and catalog outer diameters, gear tip circles, shaft
diameters); `housing_models.generate` turns it into a Tet10 mesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_name, check_real
from drivetrain_base.errors import ModelError

from .gearbox_geometry import KeepOut, bores_of, envelope, keep_outs_of
from .interfaces import Bore, Foot

_MM = 1e-3


@dataclass(frozen=True)
class HousingSpec:
    """Geometry of a generated housing (all shafts along z, feet on the -y side).

    Parameters
    ----------
    name : str
        Housing name.
    lower, upper : (float, float, float)
        Outer corners of the box, feet and ribs excluded (m).
    wall : float
        Wall and web thickness (m).
    bores : tuple of Bore
        Bearing seats (axis along z).
    boss : float
        Radial thickness of the ring around each bore (m).
    keep_outs : tuple of KeepOut
        Clearance cylinders cut from walls and webs.
    feet : tuple of (str, (float, float, float), (float, float, float))
        Name and opposite corners of each foot block (m); the block's lowest face mounts.
    rib_height, rib_thickness : float
        Perimeter rib height above the walls and thickness (m).
    """

    name: str
    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    wall: float
    bores: tuple[Bore, ...]
    boss: float
    keep_outs: tuple[KeepOut, ...] = ()
    feet: tuple[tuple[str, tuple, tuple], ...] = ()
    rib_height: float = 0.0
    rib_thickness: float = 0.0

    def __post_init__(self) -> None:
        check_name(self.name, "name")
        for key in ("wall", "boss"):
            check_real(getattr(self, key), key, unit="m", minimum=0.0, strict_minimum=True,
                       plausible=(5e-4, 0.2))
        for bore in self.bores:
            if abs(abs(bore.axis[2]) - 1.0) > 1e-9:
                raise ModelError("generated housings need bores along z", f"bores.{bore.name}.axis")
        if not self.feet:
            raise ModelError("a housing needs at least one foot", "feet")

    @property
    def webs(self) -> list[tuple[float, float]]:
        """Axial ranges (z0, z1) of the transverse webs (m)."""
        z0, z1 = self.lower[2], self.upper[2]
        webs = []
        for group in _seat_groups(self.bores):
            zc = float(np.mean([b.center[2] for b in group]))
            if zc - self.wall / 2 < z0 + self.wall or zc + self.wall / 2 > z1 - self.wall:
                continue                    # carried by an end wall
            webs.append((zc - self.wall / 2, zc + self.wall / 2))
        return webs

    def boss_range(self, bore: Bore) -> tuple[float, float]:
        """Axial extent of a bore's boss: its seat, reaching its web or end wall (m).

        Parameters
        ----------
        bore : Bore
            One of the spec's bores.

        Returns
        -------
        (float, float)
            z range (m).
        """
        lo, hi = bore.center[2] - bore.width / 2, bore.center[2] + bore.width / 2
        supports = self.webs + [(self.lower[2], self.lower[2] + self.wall),
                                (self.upper[2] - self.wall, self.upper[2])]
        web = min(supports, key=lambda w: abs((w[0] + w[1]) / 2 - bore.center[2]))
        return min(lo, web[0]), max(hi, web[1])

    def foot_interfaces(self, tolerance: float = 1e-5) -> list[Foot]:
        """The mounting faces of the feet as `Foot` interfaces.

        Parameters
        ----------
        tolerance : float, optional
            Half thickness of the selection boxes (m).

        Returns
        -------
        list of Foot
            One per foot block: its bottom face.
        """
        return [Foot(name, (lo[0] - tolerance, lo[1] - tolerance, lo[2] - tolerance),
                     (hi[0] + tolerance, lo[1] + tolerance, hi[2] + tolerance))
                for name, lo, hi in self.feet]

    @classmethod
    def for_gearbox(cls, box, *, name: str | None = None, wall: float = 8 * _MM,
                    boss: float = 10 * _MM, clearance: float = 8 * _MM,
                    axial_clearance: float = 3 * _MM,
                    rib_height: float = 10 * _MM, rib_thickness: float = 6 * _MM,
                    foot_size: tuple[float, float] = (40 * _MM, 60 * _MM),
                    foot_thickness: float = 14 * _MM) -> "HousingSpec":
        """A housing around a gearbox whose shafts are all parallel to z.

        Parameters
        ----------
        box : drivetrain_mbs.Gearbox
            The gearbox; every bearing needs catalog data (outer diameter, width).
        name : str, optional
            Housing name; default the gearbox name.
        wall : float, optional
            Wall thickness (m).
        boss : float, optional
            Radial boss thickness around the bores (m).
        clearance : float, optional
            Radial gap between gear tips, shafts and bosses and the walls (m).
        axial_clearance : float, optional
            Axial gap beside gear faces and shaft ends kept free of webs and bosses (m).
        rib_height, rib_thickness : float, optional
            Perimeter ribs (m).
        foot_size : (float, float), optional
            Extent of each foot flange beyond the side wall (x) and along z (m).
        foot_thickness : float, optional
            Foot flange thickness (m).

        Returns
        -------
        HousingSpec
            The housing description.
        """
        bores = bores_of(box)
        keep_outs = keep_outs_of(box, clearance, axial_clearance)
        lo, hi = envelope(box, bores, boss, clearance, wall)
        feet = _corner_feet(lo, hi, wall, foot_size, foot_thickness)
        return cls(name or box.name, lo, hi, wall, tuple(bores), boss, tuple(keep_outs),
                   tuple(feet), rib_height, rib_thickness)


def _seat_groups(bores) -> list[list[Bore]]:
    """Bores grouped by axially overlapping seats."""
    items = sorted(bores, key=lambda b: b.center[2] - b.width / 2)
    groups: list[list[Bore]] = []
    end = -np.inf
    for b in items:
        lo, hi = b.center[2] - b.width / 2, b.center[2] + b.width / 2
        if groups and lo < end:
            groups[-1].append(b)
            end = max(end, hi)
        else:
            groups.append([b])
            end = hi
    return groups


def _corner_feet(lo, hi, wall, size, thickness):
    """Four flanges at the bottom corners, reaching out along x."""
    feet = []
    reach, length = size
    for k, (x0, x1) in enumerate(((lo[0] - reach, lo[0] + wall), (hi[0] - wall, hi[0] + reach))):
        for j, (z0, z1) in enumerate(((lo[2], lo[2] + length), (hi[2] - length, hi[2]))):
            feet.append((f"foot_{2 * k + j + 1}", (x0, lo[1], z0), (x1, lo[1] + thickness, z1)))
    return feet
