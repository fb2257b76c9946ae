"""Shafts made of cylindrical segments, and rigid disks mounted on them."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

from drivetrain_base.validation import (
    check_instance,
    check_name,
    check_real,
    check_sequence,
    check_vector,
)
from ..errors import ModelError
from drivetrain_base.material import Material


@dataclass(frozen=True)
class ShaftSegment:
    """A cylindrical (possibly hollow) length of shaft.

    Parameters
    ----------
    length : float
        Axial length (m).
    outer_diameter : float
        Outer diameter (m).
    inner_diameter : float, optional
        Bore diameter of a hollow shaft (m); 0 for a solid one.
    """

    length: float
    outer_diameter: float
    inner_diameter: float = 0.0

    def __post_init__(self) -> None:
        length = check_real(self.length, "length", unit="m", minimum=0.0,
                            strict_minimum=True, plausible=(1e-4, 50.0))
        d_o = check_real(self.outer_diameter, "outer_diameter", unit="m", minimum=0.0,
                         strict_minimum=True, plausible=(5e-4, 10.0))
        d_i = check_real(self.inner_diameter, "inner_diameter", unit="m", minimum=0.0,
                         plausible=(1e-4, 10.0))
        if d_i >= d_o:
            raise ModelError(f"inner diameter {d_i * 1e3:g} mm must be smaller than the outer "
                             f"diameter {d_o * 1e3:g} mm", "inner_diameter")
        object.__setattr__(self, "length", length)
        object.__setattr__(self, "outer_diameter", d_o)
        object.__setattr__(self, "inner_diameter", d_i)

    @property
    def area(self) -> float:
        """Cross-section area A (m^2)."""
        return math.pi / 4.0 * (self.outer_diameter ** 2 - self.inner_diameter ** 2)

    @property
    def second_moment(self) -> float:
        """Area moment of inertia about a diameter, I = pi (d_o^4 - d_i^4) / 64 (m^4)."""
        return math.pi / 64.0 * (self.outer_diameter ** 4 - self.inner_diameter ** 4)

    @property
    def polar_moment(self) -> float:
        """Polar moment of area (torsion constant of a tube), J = 2 I (m^4)."""
        return 2.0 * self.second_moment

    def shear_coefficient(self, poissons_ratio: float) -> float:
        """Timoshenko shear coefficient kappa of the hollow circular section (-).

        Cowper (1966), J. Appl. Mech. 33, 335-340, Table 1, with m = d_i / d_o:
        kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu)(1 + m^2)^2 + (20 + 12 nu) m^2).

        Parameters
        ----------
        poissons_ratio : float
            Poisson's ratio nu (-).

        Returns
        -------
        float
            kappa (-); 6 (1 + nu) / (7 + 6 nu) for a solid section.
        """
        nu = poissons_ratio
        m2 = (self.inner_diameter / self.outer_diameter) ** 2
        return 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)


@dataclass(frozen=True)
class Shaft:
    """A straight shaft: segments laid end to end from its origin along its axis.

    Parameters
    ----------
    name : str
        Unique name.
    segments : sequence of ShaftSegment
        Segments from the origin outwards.
    origin : (float, float, float), optional
        Position of the shaft's start in the housing frame (m).
    axis : (float, float, float), optional
        Direction of the shaft axis in the housing frame (-); normalised.
    material : Material, optional
        Shaft material (default `Material.steel`).

    Examples
    --------
    >>> from drivetrain_mbs import Shaft, ShaftSegment
    >>> s = Shaft("input", [ShaftSegment(0.1, 0.05), ShaftSegment(0.2, 0.06)])
    >>> s.length, s.outer_diameter_at(0.15)
    (0.30000000000000004, 0.06)
    """

    name: str
    segments: tuple[ShaftSegment, ...]
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    material: Material = field(default_factory=Material.steel)

    def __post_init__(self) -> None:
        name = check_name(self.name, "shafts")
        base = f"shafts.{name}"
        segments = check_sequence(self.segments, f"{base}.segments")
        if not segments:
            raise ModelError("a shaft needs at least one segment", f"{base}.segments")
        for i, seg in enumerate(segments):
            check_instance(seg, f"{base}.segments[{i}]", ShaftSegment, "a ShaftSegment")
        origin = check_vector(self.origin, f"{base}.origin", unit="m")
        axis = check_vector(self.axis, f"{base}.axis", unit="-", nonzero=True)
        norm = math.sqrt(sum(c * c for c in axis))
        check_instance(self.material, f"{base}.material", Material, "a Material")
        object.__setattr__(self, "segments", segments)
        object.__setattr__(self, "origin", origin)
        object.__setattr__(self, "axis", tuple(c / norm for c in axis))

    @cached_property
    def boundaries(self) -> tuple[float, ...]:
        """Axial coordinates of the segment ends, starting with 0 (m)."""
        out, z = [0.0], 0.0
        for seg in self.segments:
            z += seg.length
            out.append(z)
        return tuple(out)

    @property
    def length(self) -> float:
        """Total length (m)."""
        return self.boundaries[-1]

    @property
    def mass(self) -> float:
        """Mass of the shaft body (kg)."""
        return self.material.density * sum(s.area * s.length for s in self.segments)

    def segments_between(self, start: float, end: float) -> tuple[ShaftSegment, ...]:
        """Segments under an axial interval; at a single point, those touching it.

        Parameters
        ----------
        start, end : float
            Axial coordinates from the origin (m), start <= end. For
            start == end the segments touching that point are returned (two at
            a shoulder), otherwise those overlapping the interval.

        Returns
        -------
        tuple of ShaftSegment
            The segments, in order; empty outside the shaft.
        """
        tol = 1e-9
        spans = zip(self.segments, self.boundaries[:-1], self.boundaries[1:])
        if end - start <= tol:
            return tuple(seg for seg, z0, z1 in spans if z0 - tol <= start <= z1 + tol)
        return tuple(seg for seg, z0, z1 in spans if z0 < end - tol and z1 > start + tol)

    def outer_diameter_at(self, start: float, end: float | None = None) -> float:
        """Largest outer diameter at an axial position or over an interval (m).

        Parameters
        ----------
        start : float
            Axial coordinate from the origin (m).
        end : float, optional
            End of the interval (m); default ``start``. At a shoulder the larger
            diameter counts.

        Returns
        -------
        float
            Outer diameter (m).
        """
        segs = self.segments_between(start, start if end is None else end)
        if not segs:
            raise ModelError(f"position {start:g} m is outside shaft {self.name!r} "
                             f"(0 to {self.length:g} m)", f"shafts.{self.name}")
        return max(s.outer_diameter for s in segs)

    def point(self, position: float) -> tuple[float, float, float]:
        """Housing-frame coordinates of the axis point at an axial position (m).

        Parameters
        ----------
        position : float
            Axial coordinate from the origin (m).

        Returns
        -------
        tuple of float
            origin + position * axis (m).
        """
        return tuple(o + position * a for o, a in zip(self.origin, self.axis))


@dataclass(frozen=True)
class Disk:
    """A rigid body on a shaft: coupling, rotor, flywheel or any lumped inertia.

    Parameters
    ----------
    name : str
        Unique name.
    shaft : str
        Name of the carrying shaft.
    position : float
        Axial coordinate of the centre of mass from the shaft origin (m).
    mass : float
        Mass (kg).
    polar_inertia : float
        Moment of inertia about the shaft axis (kg m^2), > 0.
    diametral_inertia : float
        Moment of inertia about a diameter through the centre of mass (kg m^2).
    """

    name: str
    shaft: str
    position: float
    mass: float
    polar_inertia: float
    diametral_inertia: float

    def __post_init__(self) -> None:
        name = check_name(self.name, "disks")
        base = f"disks.{name}"
        check_name(self.shaft, f"{base}.shaft")
        values = {
            "position": check_real(self.position, f"{base}.position", unit="m",
                                   plausible=(1e-5, 100.0)),
            "mass": check_real(self.mass, f"{base}.mass", unit="kg", minimum=0.0,
                               strict_minimum=True, plausible=(1e-4, 1e5)),
            # a body with mass has inertia; zero leaves its spin to the shaft alone
            "polar_inertia": check_real(self.polar_inertia, f"{base}.polar_inertia",
                                        unit="kg m^2", minimum=0.0, strict_minimum=True,
                                        plausible=(1e-9, 1e5)),
            "diametral_inertia": check_real(self.diametral_inertia, f"{base}.diametral_inertia",
                                            unit="kg m^2", minimum=0.0, plausible=(1e-9, 1e5)),
        }
        if values["polar_inertia"] > 2.0 * values["diametral_inertia"] * (1 + 1e-9):
            raise ModelError("polar inertia exceeds twice the diametral inertia, which no "
                             "rigid body has (principal moments: I_z <= I_x + I_y)",
                             f"{base}.polar_inertia")
        for key, value in values.items():
            object.__setattr__(self, key, value)
