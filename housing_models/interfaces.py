"""Named housing interfaces found by geometry: bearing bores and mounting feet.

A `Bore` is the cylindrical seat of a bearing's outer ring: the surface
nodes on the cylinder of its radius about its axis, within its axial
extent. A `Foot` is a mounting face: the surface nodes inside an
axis-aligned box (a thin box around the contact face). Only nodes on the
mesh boundary are candidates, so a cylinder through the interior never
matches. Each interface is named; the names are what the gearbox bearings
refer to (``Bearing.bore``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_name, check_real, check_vector
from drivetrain_base.errors import ModelError

from .surface import surface_triangles

MIN_NODES = 6
"""Fewest nodes an interface may have (a rigid fit needs three non-collinear points)."""
MAX_ANGULAR_GAP = np.pi / 2
"""Largest gap in the circumferential coverage of a bore's nodes (rad)."""


@dataclass(frozen=True)
class Bore:
    """A bearing seat: nodes on a cylinder.

    Parameters
    ----------
    name : str
        Interface name, e.g. the bearing's name ``"B1"``.
    center : (float, float, float)
        Seat centre on the axis, midway along the seat (m).
    axis : (float, float, float)
        Direction of the bore axis (normalised here) (-).
    radius : float
        Seat radius: the bearing's outer radius (m).
    width : float
        Axial extent of the seat, centred on ``center`` (m).
    tolerance : float or None, optional
        Radial and axial tolerance of the node search (m); default 1 % of the
        radius, clipped to 0.01-1 mm.
    """

    name: str
    center: tuple[float, float, float]
    axis: tuple[float, float, float]
    radius: float
    width: float
    tolerance: float | None = None

    def __post_init__(self) -> None:
        name = check_name(self.name, "bores")
        base = f"bores.{name}"
        object.__setattr__(self, "center", check_vector(self.center, f"{base}.center", unit="m"))
        axis = np.array(check_vector(self.axis, f"{base}.axis", unit="-", nonzero=True))
        object.__setattr__(self, "axis", tuple(float(a) for a in axis / np.linalg.norm(axis)))
        object.__setattr__(self, "radius", check_real(self.radius, f"{base}.radius", unit="m",
                                                      minimum=0.0, strict_minimum=True,
                                                      plausible=(5e-4, 5.0)))
        object.__setattr__(self, "width", check_real(self.width, f"{base}.width", unit="m",
                                                     minimum=0.0, strict_minimum=True,
                                                     plausible=(1e-4, 5.0)))
        if self.tolerance is not None:
            object.__setattr__(self, "tolerance", check_real(
                self.tolerance, f"{base}.tolerance", unit="m", minimum=0.0, strict_minimum=True,
                plausible=(1e-7, 0.1)))

    @property
    def search_tolerance(self) -> float:
        """Tolerance of the node search (m)."""
        if self.tolerance is not None:
            return self.tolerance
        return float(np.clip(0.01 * self.radius, 1e-5, 1e-3))

    def select(self, nodes: np.ndarray, candidates=None) -> np.ndarray:
        """Indices of the nodes on the seat cylinder.

        Parameters
        ----------
        nodes : numpy.ndarray, shape (n, 3)
            Node coordinates (m).
        candidates : array_like of int, optional
            Nodes to consider (the surface nodes); all by default.

        Returns
        -------
        numpy.ndarray
            Sorted node indices; `ModelError` naming the bore if none (or too few,
            or not around the circumference) are found.
        """
        tol = self.search_tolerance
        pool = np.arange(len(nodes)) if candidates is None else np.asarray(candidates)
        rel = nodes[pool] - np.array(self.center)
        axial = rel @ np.array(self.axis)
        radial = rel - axial[:, None] * np.array(self.axis)
        dist = np.linalg.norm(radial, axis=1)
        on = np.flatnonzero((np.abs(dist - self.radius) <= tol)
                            & (np.abs(axial) <= self.width / 2 + tol))
        hit = pool[on]
        path = f"bores.{self.name}"
        if hit.size == 0:
            near = np.abs(axial) <= self.width / 2 + tol
            seen = (f"; nodes within the seat's axial extent lie {dist[near].min() * 1e3:.3f} to "
                    f"{dist[near].max() * 1e3:.3f} mm from the axis") if near.any() else ""
            raise ModelError(f"no mesh node lies on the bore cylinder (radius "
                             f"{self.radius * 1e3:.3f} mm, width {self.width * 1e3:.3f} mm, "
                             f"tolerance {tol * 1e3:.3f} mm){seen}", path)
        if hit.size < MIN_NODES:
            raise ModelError(f"only {hit.size} nodes lie on the bore cylinder; at least "
                             f"{MIN_NODES} are needed for a rigid ring", path)
        gap = _angular_gap(radial[on], np.array(self.axis))
        if gap > MAX_ANGULAR_GAP:
            raise ModelError(f"the nodes on the bore cylinder leave a gap of {np.degrees(gap):.0f} "
                             "deg around the circumference: the bore is not fully meshed at this "
                             "radius (wrong centre, axis or radius?)", path)
        return np.sort(hit)


def _angular_gap(radial: np.ndarray, axis: np.ndarray) -> float:
    """Largest angle between neighbouring node directions around the axis (rad)."""
    e1 = np.cross(axis, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 0.1:
        e1 = np.cross(axis, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    ang = np.sort(np.arctan2(radial @ e2, radial @ e1))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    return float(gaps.max())


@dataclass(frozen=True)
class Foot:
    """A mounting foot: the nodes inside an axis-aligned box.

    Parameters
    ----------
    name : str
        Interface name, e.g. ``"foot_1"``.
    lower, upper : (float, float, float)
        Opposite corners of the box (m); a thin box around a face selects the face.
    """

    name: str
    lower: tuple[float, float, float]
    upper: tuple[float, float, float]

    def __post_init__(self) -> None:
        name = check_name(self.name, "feet")
        lo = check_vector(self.lower, f"feet.{name}.lower", unit="m")
        hi = check_vector(self.upper, f"feet.{name}.upper", unit="m")
        if any(a > b for a, b in zip(lo, hi)):
            raise ModelError("every component of lower must be <= that of upper",
                             f"feet.{name}.upper")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    @classmethod
    def face(cls, name: str, center, normal_axis: int, size, tolerance: float = 1e-5) -> "Foot":
        """A foot on a face normal to a coordinate axis.

        Parameters
        ----------
        name : str
            Interface name.
        center : (float, float, float)
            Centre of the face (m).
        normal_axis : {0, 1, 2}
            Coordinate axis normal to the face.
        size : (float, float)
            Extents of the face along the two other axes, in axis order (m).
        tolerance : float, optional
            Half thickness of the selection box normal to the face (m).

        Returns
        -------
        Foot
            The foot.
        """
        c = np.array(check_vector(center, f"feet.{name}.center", unit="m"))
        half = np.full(3, float(tolerance))
        others = [k for k in range(3) if k != normal_axis]
        half[others] = np.asarray(size, dtype=float) / 2 + tolerance
        return cls(name, tuple(c - half), tuple(c + half))

    @property
    def center(self) -> tuple[float, float, float]:
        """Centre of the selection box (m)."""
        return tuple((np.array(self.lower) + np.array(self.upper)) / 2)

    def select(self, nodes: np.ndarray, candidates=None) -> np.ndarray:
        """Indices of the nodes inside the box.

        Parameters
        ----------
        nodes : numpy.ndarray, shape (n, 3)
            Node coordinates (m).
        candidates : array_like of int, optional
            Nodes to consider (the surface nodes); all by default.

        Returns
        -------
        numpy.ndarray
            Sorted node indices; `ModelError` naming the foot if fewer than
            `MIN_NODES` are found.
        """
        pool = np.arange(len(nodes)) if candidates is None else np.asarray(candidates)
        p = nodes[pool]
        hit = np.sort(pool[np.all((p >= np.array(self.lower)) & (p <= np.array(self.upper)),
                                  axis=1)])
        if hit.size < MIN_NODES:
            raise ModelError(f"{hit.size} mesh nodes lie in the foot's box; at least {MIN_NODES} "
                             "are needed", f"feet.{self.name}")
        return hit


def select_interfaces(mesh, bores, feet) -> dict[str, np.ndarray]:
    """Surface-node sets of all interfaces, checked for unique names and disjoint sets.

    Parameters
    ----------
    mesh : HousingMesh
        The mesh.
    bores : sequence of Bore
        Bearing seats.
    feet : sequence of Foot
        Mounting feet.

    Returns
    -------
    dict
        Interface name -> sorted node indices, bores first, in the given order.
    """
    nodes = mesh.nodes
    surface = np.unique(surface_triangles(mesh))
    out: dict[str, np.ndarray] = {}
    owner = np.full(len(nodes), -1)
    for k, item in enumerate(list(bores) + list(feet)):
        section = "bores" if isinstance(item, Bore) else "feet"
        if item.name in out:
            raise ModelError("the interface name is used twice", f"{section}.{item.name}")
        ids = item.select(nodes, surface)
        clash = owner[ids][owner[ids] >= 0]
        if clash.size:
            other = list(out)[int(clash[0])]
            raise ModelError(f"shares {clash.size} nodes with interface {other!r}: interfaces "
                             "must not overlap", f"{section}.{item.name}")
        owner[ids] = k
        out[item.name] = ids
    return out
