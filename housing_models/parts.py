"""Parts of a reduced housing: interface points, surface patches, measuring points, damping,
the drawing surface.

Every ``rows`` array maps the reduced coordinates q of a `ReducedHousing`
to a physical motion: ``rows @ q``. Interface points have six rows
(translation x, y, z (m) and rotation about x, y, z (rad) of the virtual
node, in the housing frame); surface patches and measuring points three
(displacement x, y, z (m)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_choice, check_name, check_real
from drivetrain_base.errors import ModelError


def _array(value, path: str, shape: tuple, dtype=float) -> np.ndarray:
    """A read-only array of the given shape (None = any length)."""
    try:
        arr = np.array(value, dtype=dtype)
    except (TypeError, ValueError):
        raise ModelError(f"must be a numeric array of shape {shape}", path) from None
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
        raise ModelError(f"must have shape {tuple('*' if s is None else s for s in shape)}, "
                         f"got {arr.shape}", path)
    if arr.dtype.kind == "f" and not np.isfinite(arr).all():
        raise ModelError("contains non-finite values", path)
    arr.flags.writeable = False
    return arr


@dataclass(frozen=True, eq=False)
class InterfacePoint:
    """A virtual node at a bore centre or a foot: the rigid motion of its mesh nodes.

    Parameters
    ----------
    name : str
        Interface name (bearings refer to bores by it).
    kind : {"bore", "foot"}
        Bearing seat or mounting foot.
    position : (float, float, float)
        Virtual node position: bore centre or foot-box centre (m).
    rows : array_like, shape (6, m)
        Least-squares rigid motion (t, theta) of the interface nodes about ``position``,
        per reduced coordinate (m, rad).
    axis : (float, float, float) or None, optional
        Bore axis (-).
    radius : float, optional
        Bore radius (m); 0 for feet.
    width : float, optional
        Axial seat width (m); 0 for feet.
    n_nodes : int, optional
        Mesh nodes tied to the virtual node.
    """

    name: str
    kind: str
    position: tuple[float, float, float]
    rows: np.ndarray
    axis: tuple[float, float, float] | None = None
    radius: float = 0.0
    width: float = 0.0
    n_nodes: int = 0

    def __post_init__(self) -> None:
        check_name(self.name, "interfaces")
        path = f"interfaces.{self.name}"
        check_choice(self.kind, f"{path}.kind", ("bore", "foot"))
        object.__setattr__(self, "position", tuple(_array(self.position, f"{path}.position",
                                                          (3,)).tolist()))
        object.__setattr__(self, "rows", _array(self.rows, f"{path}.rows", (6, None)))
        if self.axis is not None:
            object.__setattr__(self, "axis", tuple(_array(self.axis, f"{path}.axis",
                                                          (3,)).tolist()))
        for key in ("radius", "width"):
            object.__setattr__(self, key, check_real(getattr(self, key), f"{path}.{key}",
                                                     unit="m", minimum=0.0))


@dataclass(frozen=True, eq=False)
class SurfacePatches:
    """Surface patches of the housing, for radiated power and surface velocities.

    Parameters
    ----------
    centroids : array_like, shape (p, 3)
        Area-weighted patch centroids (m).
    areas : array_like, shape (p,)
        Patch areas (m^2).
    normals : array_like, shape (p, 3)
        Outward unit normals (-).
    rows : array_like, shape (p, 3, m)
        Displacement of each centroid per reduced coordinate (m); kept in single
        precision (ample for radiated power, half the file size).
    exterior : array_like of bool, shape (p,)
        Whether the patch faces the outside air (radiates) rather than the cavity.
    """

    centroids: np.ndarray
    areas: np.ndarray
    normals: np.ndarray
    rows: np.ndarray
    exterior: np.ndarray

    def __post_init__(self) -> None:
        c = _array(self.centroids, "patches.centroids", (None, 3))
        p = len(c)
        object.__setattr__(self, "centroids", c)
        object.__setattr__(self, "areas", _array(self.areas, "patches.areas", (p,)))
        object.__setattr__(self, "normals", _array(self.normals, "patches.normals", (p, 3)))
        object.__setattr__(self, "rows", _array(self.rows, "patches.rows", (p, 3, None),
                                                dtype=np.float32))
        object.__setattr__(self, "exterior", _array(self.exterior, "patches.exterior", (p,),
                                                    dtype=bool))
        if np.any(self.areas <= 0):
            raise ModelError("patch areas must be positive", "patches.areas")

    def __len__(self) -> int:
        return len(self.areas)

    def normal_rows(self) -> np.ndarray:
        """Normal displacement of each centroid per reduced coordinate, shape (p, m) (m).

        Returns
        -------
        numpy.ndarray
            n_i . rows_i.
        """
        return np.einsum("pk,pkm->pm", self.normals, self.rows.astype(float))


@dataclass(frozen=True, eq=False)
class MeasuringPoint:
    """A named point on the housing surface (accelerometer position).

    Parameters
    ----------
    name : str
        Point name.
    position : (float, float, float)
        Position of the surface node used (m).
    rows : array_like, shape (3, m)
        Node displacement per reduced coordinate (m).
    requested : (float, float, float), optional
        The position asked for (m); the nearest surface node was taken.
    """

    name: str
    position: tuple[float, float, float]
    rows: np.ndarray
    requested: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        check_name(self.name, "measuring_points")
        path = f"measuring_points.{self.name}"
        object.__setattr__(self, "position", tuple(_array(self.position, f"{path}.position",
                                                          (3,)).tolist()))
        object.__setattr__(self, "rows", _array(self.rows, f"{path}.rows", (3, None)))
        if self.requested is not None:
            object.__setattr__(self, "requested", tuple(
                _array(self.requested, f"{path}.requested", (3,)).tolist()))

    @property
    def offset(self) -> float:
        """Distance between the requested position and the node used (m)."""
        if self.requested is None:
            return 0.0
        return float(np.linalg.norm(np.subtract(self.position, self.requested)))


@dataclass(frozen=True)
class HousingDamping:
    """Damping of the reduced housing: modal ratio plus Rayleigh terms.

    D = alpha M + beta K + M Phi diag(2 zeta omega_i) Phi^T M, with (omega_i, Phi) the
    mass-normalised eigenpairs of the reduced model. The default 2 % modal ratio is
    a typical value for bolted cast-aluminium gearbox housings (assumed).

    Parameters
    ----------
    modal_ratio : float, optional
        Damping ratio zeta of every housing mode (-).
    alpha : float, optional
        Mass-proportional Rayleigh coefficient (1/s).
    beta : float, optional
        Stiffness-proportional Rayleigh coefficient (s).
    """

    modal_ratio: float = 0.02
    alpha: float = 0.0
    beta: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "modal_ratio", check_real(
            self.modal_ratio, "damping.modal_ratio", unit="-", minimum=0.0, maximum=1.0))
        object.__setattr__(self, "alpha", check_real(self.alpha, "damping.alpha", unit="1/s",
                                                     minimum=0.0))
        object.__setattr__(self, "beta", check_real(self.beta, "damping.beta", unit="s",
                                                    minimum=0.0))

    def matrix(self, mass: np.ndarray, stiffness: np.ndarray) -> np.ndarray:
        """Damping matrix of a reduced model.

        Parameters
        ----------
        mass : numpy.ndarray, shape (m, m)
            Reduced mass matrix (kg).
        stiffness : numpy.ndarray, shape (m, m)
            Reduced stiffness matrix (N/m).

        Returns
        -------
        numpy.ndarray, shape (m, m)
            Damping matrix (N s/m).
        """
        import scipy.linalg as la
        D = self.alpha * mass + self.beta * stiffness
        if self.modal_ratio > 0.0:
            w2, phi = la.eigh(stiffness, mass)
            omega = np.sqrt(np.clip(w2, 0.0, None))
            Mphi = mass @ phi
            D = D + (Mphi * (2.0 * self.modal_ratio * omega)) @ Mphi.T
        return D


@dataclass(frozen=True, eq=False)
class SurfaceShapes:
    """Mode shapes of the reduced housing on a coarse copy of its surface, for drawing.

    Parameters
    ----------
    points : array_like, shape (s, 3)
        Surface corner nodes (m).
    triangles : array_like, shape (t, 3)
        Outward triangles of node indices.
    frequencies : array_like, shape (k,)
        Eigenfrequencies of the stored shapes (Hz).
    shapes : array_like, shape (k, s, 3)
        Mode displacements at the points, scaled to a largest displacement of 1 per
        mode (-), kept in half precision (drawing only).
    """

    points: np.ndarray
    triangles: np.ndarray
    frequencies: np.ndarray
    shapes: np.ndarray

    def __post_init__(self) -> None:
        pts = _array(self.points, "surface.points", (None, 3))
        object.__setattr__(self, "points", pts)
        tri = _array(self.triangles, "surface.triangles", (None, 3), dtype=np.int32)
        if tri.size and (tri.min() < 0 or tri.max() >= len(pts)):
            raise ModelError("triangles refer to missing points", "surface.triangles")
        object.__setattr__(self, "triangles", tri)
        freq = _array(self.frequencies, "surface.frequencies", (None,))
        object.__setattr__(self, "frequencies", freq)
        object.__setattr__(self, "shapes", _array(self.shapes, "surface.shapes",
                                                  (len(freq), len(pts), 3), dtype=np.float16))

    def geometry_only(self) -> "SurfaceShapes":
        """The same drawing surface without mode shapes (for a housing whose modes differ:
        a truncated or a free one); ERP contours need only the geometry.

        Returns
        -------
        SurfaceShapes
            Points and triangles, no shapes.
        """
        return SurfaceShapes(self.points, self.triangles, self.frequencies[:0], self.shapes[:0])
