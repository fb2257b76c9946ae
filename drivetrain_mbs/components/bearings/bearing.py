"""Rolling bearings: catalog data, stiffness laws and viscous damping.

A `Bearing` ties a shaft journal to the housing. Its `stiffness` slot takes a
stiffness law; this module has the constant law, and load- and
speed-dependent laws plug into the same slot (subclasses of
`BearingStiffness`): the rolling-element laws in `ball_bearing` and
`roller_bearing`, the data laws in `bearing_laws`, the native closed form in
`compact_bearing`. Bearing frame: x and y radial, z along the shaft axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_instance, check_name, check_real
from ...errors import ModelError
from .compact_bearing import CompactStiffness, diagonal
from .stiffness_law import BearingStiffness


@dataclass(frozen=True)
class ConstantStiffness(BearingStiffness):
    """Constant, isotropic bearing stiffness.

    Parameters
    ----------
    radial : float
        Radial stiffness k_r, the same in x and y (N/m).
    axial : float, optional
        Axial stiffness k_a (N/m); 0 for a floating bearing.
    tilting : float, optional
        Tilting stiffness k_t about both radial axes (N m/rad).
    """

    kind: ClassVar[str] = "constant"
    radial: float
    axial: float = 0.0
    tilting: float = 0.0

    def __post_init__(self) -> None:
        values = {
            "radial": check_real(self.radial, "radial", unit="N/m", minimum=0.0,
                                 strict_minimum=True, plausible=(1e4, 1e12)),
            "axial": check_real(self.axial, "axial", unit="N/m", minimum=0.0,
                                plausible=(1e3, 1e12)),
            "tilting": check_real(self.tilting, "tilting", unit="N m/rad", minimum=0.0,
                                  plausible=(1.0, 1e10)),
        }
        for key, value in values.items():
            object.__setattr__(self, key, value)

    @property
    def carries_axial_load(self) -> bool:
        """Whether the axial stiffness is positive."""
        return self.axial > 0.0

    @property
    def carries_moment(self) -> bool:
        """Whether the tilting stiffness is positive."""
        return self.tilting > 0.0

    def matrix(self) -> np.ndarray:
        """Stiffness matrix in the bearing frame (x, y, z, rot x, rot y, rot z).

        Returns
        -------
        numpy.ndarray, shape (6, 6)
            diag(k_r, k_r, k_a, k_t, k_t, 0) (N/m and N m/rad); the spin is free.
        """
        return np.diag([self.radial, self.radial, self.axial, self.tilting, self.tilting, 0.0])

    def stiffness_matrix(self, displacement: ArrayLike | None = None,
                         speed: float = 0.0) -> np.ndarray:
        """Constant 5-DOF stiffness diag(k_r, k_r, k_a, k_t, k_t).

        Parameters
        ----------
        displacement : array_like, optional
            Ignored: the law is linear (m, rad).
        speed : float, optional
            Ignored (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5, 5)
            Stiffness (N/m, N m/rad).
        """
        return self.matrix()[:5, :5]

    def forces(self, displacement: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Linear reaction -K u on the inner ring.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (m, rad).
        speed : float, optional
            Ignored (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            (F_x, F_y, F_z, M_x, M_y) (N, N m).
        """
        return -self.stiffness_matrix() @ np.asarray(displacement, dtype=float)

    def compact(self, speed: float = 0.0, **kwargs: Any) -> CompactStiffness:
        """The same law as a `CompactStiffness` (exact: linear terms only).

        Parameters
        ----------
        speed : float, optional
            Ignored (rad/s).
        **kwargs : any
            Ignored.

        Returns
        -------
        CompactStiffness
            ``matrix = diag(k_r, k_r, k_a, k_t, k_t)``.
        """
        return CompactStiffness(matrix=diagonal(np.diag(self.stiffness_matrix())),
                                speed=float(speed))

    def displacement_for_load(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """u = K^-1 load; directions without stiffness must carry no load.

        Parameters
        ----------
        load : array_like, shape (5,)
            External load (F_x, F_y, F_z, M_x, M_y) (N, N m).
        speed : float, optional
            Ignored (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            Displacement (m, rad).
        """
        load = np.asarray(load, dtype=float)
        k = np.diag(self.stiffness_matrix())
        free = k == 0.0
        if np.any(load[free] != 0.0):
            raise ModelError("the bearing has no stiffness in a loaded direction", "load")
        return np.where(free, 0.0, load / np.where(free, 1.0, k))


def is_constant(law: BearingStiffness) -> bool:
    """Whether a law is a plain `ConstantStiffness` (linear, speed independent).

    Parameters
    ----------
    law : BearingStiffness
        The law.

    Returns
    -------
    bool
        True for `ConstantStiffness` with its own stiffness matrix (not a subclass
        that overrides it).
    """
    return isinstance(law, ConstantStiffness) and \
        type(law).stiffness_matrix is ConstantStiffness.stiffness_matrix


_CATALOG_CHECKS = {
    "bore": dict(unit="m", minimum=0.0, strict_minimum=True, plausible=(5e-4, 5.0)),
    "outer_diameter": dict(unit="m", minimum=0.0, strict_minimum=True, plausible=(1e-3, 6.0)),
    "width": dict(unit="m", minimum=0.0, strict_minimum=True, plausible=(5e-4, 2.0)),
    "dynamic_load_rating": dict(unit="N", minimum=0.0, strict_minimum=True,
                                plausible=(100.0, 1e8)),
    "static_load_rating": dict(unit="N", minimum=0.0, strict_minimum=True,
                               plausible=(100.0, 1e8)),
}


def catalog_values(item: BearingCatalog | BearingStiffness,
                   clearances: dict[str, dict]) -> dict[str, float]:
    """Checked catalog sizes and load ratings of a bearing, and its clearances.

    Parameters
    ----------
    item : BearingCatalog or RollingBearing
        Carries ``bore``, ``outer_diameter``, ``width`` (m), the dynamic and
        static load ratings (N) and the clearance fields named in `clearances`.
    clearances : dict
        Clearance field name -> `check_real` options (the bounds differ by type).

    Returns
    -------
    dict
        Field name -> checked value, in the order checked.

    Raises
    ------
    ModelError
        Naming the first field out of range.
    """
    checks = {**_CATALOG_CHECKS, **clearances}
    return {key: check_real(getattr(item, key), key, **kw) for key, kw in checks.items()}


def check_ring_diameters(bore: float, outer_diameter: float) -> None:
    """Check that the outer diameter exceeds the bore.

    Parameters
    ----------
    bore : float
        Bore d (m).
    outer_diameter : float
        Outer diameter D (m).

    Raises
    ------
    ModelError
        At ``outer_diameter`` when D <= d.
    """
    if outer_diameter <= bore:
        raise ModelError(f"outer diameter {outer_diameter * 1e3:g} mm must exceed the "
                         f"bore {bore * 1e3:g} mm", "outer_diameter")


@dataclass(frozen=True)
class BearingCatalog:
    """Catalog data of a rolling bearing, as in the damping article's Table 3.

    Parameters
    ----------
    bore : float
        Bore (inner) diameter D_i (m).
    outer_diameter : float
        Outer diameter D_o (m).
    width : float
        Width B (m).
    dynamic_load_rating : float
        Basic dynamic load rating C (N).
    static_load_rating : float
        Basic static load rating C_0 (N).
    radial_clearance : float, optional
        Nominal radial (diametral) internal clearance (m).
    axial_clearance : float, optional
        Nominal axial internal clearance (m).
    designation : str, optional
        Catalog designation, e.g. ``"6210"``.
    """

    bore: float
    outer_diameter: float
    width: float
    dynamic_load_rating: float
    static_load_rating: float
    radial_clearance: float = 0.0
    axial_clearance: float = 0.0
    designation: str = ""

    def __post_init__(self) -> None:
        values = catalog_values(self, {
            "radial_clearance": dict(unit="m", minimum=0.0, plausible=(1e-7, 2e-3)),
            "axial_clearance": dict(unit="m", minimum=0.0, plausible=(1e-7, 5e-3)),
        })
        if not isinstance(self.designation, str):
            raise ModelError("must be text", "designation")
        check_ring_diameters(values["bore"], values["outer_diameter"])
        for key, value in values.items():
            object.__setattr__(self, key, value)


from .bearing_damping import BearingDamping  # noqa: E402  (re-exported here)


@dataclass(frozen=True)
class Bearing:
    """A rolling bearing between a shaft journal and the housing.

    Parameters
    ----------
    name : str
        Unique name, e.g. ``"B1"``.
    shaft : str
        Name of the supported shaft.
    position : float
        Axial coordinate of the bearing centre from the shaft origin (m).
    stiffness : BearingStiffness
        Stiffness law, e.g. ``ConstantStiffness(radial=2e8, axial=3e7)``.
    damping : BearingDamping or None, optional
        Viscous damping; None for none.
    catalog : BearingCatalog or None, optional
        Catalog data (dimensions, load ratings, clearances).
    bore : str or None, optional
        Name of the housing bore (interface) the outer ring sits in; None: the
        bearing's own name (see `bore_name`).
    outer_mass : float or None, optional
        Mass point on the housing side (kg): the outer ring and the bore region
        moving with it, lumped at the bearing centre on the bore node
        (translations only). Acts with the flexible and the coupled series
        couplings; None for none.
    """

    name: str
    shaft: str
    position: float
    stiffness: BearingStiffness
    damping: BearingDamping | None = None
    catalog: BearingCatalog | None = None
    bore: str | None = None
    outer_mass: float | None = None

    def __post_init__(self) -> None:
        name = check_name(self.name, "bearings")
        base = f"bearings.{name}"
        check_name(self.shaft, f"{base}.shaft")
        position = check_real(self.position, f"{base}.position", unit="m", plausible=(1e-5, 100.0))
        object.__setattr__(self, "position", position)
        check_instance(self.stiffness, f"{base}.stiffness", BearingStiffness,
                       "a bearing stiffness law (e.g. ConstantStiffness)")
        if self.damping is not None:
            check_instance(self.damping, f"{base}.damping", BearingDamping, "a BearingDamping")
        if self.catalog is not None:
            check_instance(self.catalog, f"{base}.catalog", BearingCatalog, "a BearingCatalog")
        if self.bore is not None:
            check_name(self.bore, f"{base}.bore")
        if self.outer_mass is not None:
            object.__setattr__(self, "outer_mass", check_real(
                self.outer_mass, f"{base}.outer_mass", unit="kg", minimum=0.0,
                plausible=(1e-3, 1e3)))

    @property
    def bore_name(self) -> str:
        """Housing bore of the outer ring: `bore`, or the bearing's name if None."""
        return self.name if self.bore is None else self.bore

    @property
    def width(self) -> float:
        """Axial width from the catalog data, 0 without it (m)."""
        return 0.0 if self.catalog is None else self.catalog.width
