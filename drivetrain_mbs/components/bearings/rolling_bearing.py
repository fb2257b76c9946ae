"""Common part of the rolling-element bearing laws (balls and rollers).

A rolling bearing law maps the 5-DOF inner-ring displacement
u = (x, y, z, tilt about x, tilt about y) to the reaction on the inner ring by
summing rolling-element contact laws (`ball_kernel`, `roller_kernel`) over the
elements at azimuths psi_j = 2 pi j / Z (element 0 on the +x axis). Each
element sees its groove or raceway moved by the kinematic rows
b(psi) . u; the forces are sum b^T f and the tangent sum b^T k b, both
vectorised over the elements.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from ... import _jit
from drivetrain_base.validation import check_int, check_real
from ...errors import ModelError
from .bearing import BearingCatalog, catalog_values, check_ring_diameters
from .bearing_results import LoadDistribution, StiffnessCurve
from .bearing_solver import check_load, solve_displacement
from .compact_bearing import CompactStiffness
from .compact_fit import fit_compact
from .hertz import reduced_modulus
from .rolling_geometry import BallGeometry, RollerGeometry
from .stiffness_law import JointStiffnessLaw


CATALOG_PARAMETERS = """\
bore : float
    Bore d (m).
outer_diameter : float
    Outer diameter D (m).
width : float
    Width B (m); bounds the roller length.
dynamic_load_rating : float
    Basic dynamic load rating C (N); kept with the catalog data, the
    stiffness does not depend on it.
static_load_rating : float
    Basic static load rating C_0 (N); the internal geometry that is not given
    is estimated from it (`rolling_geometry`).
"""
MATERIAL_PARAMETERS = """\
youngs_modulus : float, optional
    Young's modulus of rings and rolling elements (Pa).
poissons_ratio : float, optional
    Poisson's ratio of rings and rolling elements (-).
density : float, optional
    Density of the rolling elements (kg/m^3).
designation : str, optional
    Catalog designation, e.g. ``"6210"``.
"""


def shared_parameters(cls: type) -> type:
    """Class decorator: put the shared entries in place of ``{catalog}`` and ``{material}``.

    Parameters
    ----------
    cls : type
        A rolling-bearing law whose docstring has the placeholders.

    Returns
    -------
    type
        The class, documented.
    """
    cls.__doc__ = (cls.__doc__.replace("    {catalog}\n", textwrap.indent(CATALOG_PARAMETERS, "    "))
                   .replace("    {material}\n", textwrap.indent(MATERIAL_PARAMETERS, "    ")))
    return cls


def _check_displacement(displacement) -> np.ndarray:
    try:
        u = np.asarray(displacement, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ModelError("must be 5 numbers (x, y, z, rot x, rot y)", "displacement") from None
    if u.shape != (5,) or not np.all(np.isfinite(u)):
        raise ModelError("must be 5 finite numbers (x, y, z, rot x, rot y)", "displacement")
    return u


def _check_speed(speed) -> float:
    return abs(check_real(speed, "speed", unit="rad/s"))


@shared_parameters
@dataclass(frozen=True)
class RollingBearing(JointStiffnessLaw):
    """Base of the rolling-element laws; use one of its subclasses.

    Parameters
    ----------
    {catalog}
    radial_clearance : float, optional
        Diametral internal clearance (m); negative for an interference
        (preload) up to the element load at C_0.
    """

    kind: ClassVar[str] = ""
    bore: float
    outer_diameter: float
    width: float
    dynamic_load_rating: float
    static_load_rating: float
    radial_clearance: float = 0.0

    def __post_init__(self) -> None:
        clearance = {"radial_clearance": dict(unit="m", plausible=(1e-8, 2e-3))}
        for key, value in catalog_values(self, clearance).items():
            object.__setattr__(self, key, value)
        check_ring_diameters(self.bore, self.outer_diameter)
        self._check_material()
        object.__setattr__(self, "_model", self._build())

    def _check_material(self) -> None:
        for key, kw in (("youngs_modulus", dict(unit="Pa", minimum=0.0, strict_minimum=True,
                                                plausible=(1e10, 1e12))),
                        ("poissons_ratio", dict(unit="1", minimum=0.0, maximum=0.5,
                                                strict_maximum=True)),
                        ("density", dict(unit="kg/m^3", minimum=0.0, strict_minimum=True,
                                         plausible=(1e3, 2e4)))):
            object.__setattr__(self, key, check_real(getattr(self, key), key, **kw))

    def _check_elements(self, count_key: str, count_maximum: int,
                        lengths: tuple[str, ...]) -> None:
        """Check a subclass's optional element count (3 to a maximum) and sizes (m)."""
        count = getattr(self, count_key)
        if count is not None:
            object.__setattr__(self, count_key, check_int(count, count_key, minimum=3,
                                                          maximum=count_maximum))
        for key in lengths:
            value = getattr(self, key)
            if value is not None:
                object.__setattr__(self, key, check_real(value, key, unit="m", minimum=0.0,
                                                         strict_minimum=True,
                                                         plausible=(2e-4, 5.0)))

    def _build(self):  # pragma: no cover - every subclass builds its kernel
        raise NotImplementedError

    @property
    def modulus(self) -> float:
        """Effective contact modulus E' = E / (1 - nu^2) of rings and elements (Pa)."""
        return reduced_modulus(self.youngs_modulus, self.poissons_ratio)

    @property
    def geometry(self) -> BallGeometry | RollerGeometry:
        """Internal geometry used (given or estimated), with the estimated names."""
        return self._model.geometry

    @property
    def element_count(self) -> int:
        """Number of rolling elements Z."""
        return self._model.geometry.count

    @property
    def azimuths(self) -> np.ndarray:
        """Azimuths psi_j = 2 pi j / Z of the elements (rad), element 0 on +x."""
        return self._model.azimuths.copy()

    @property
    def contact_lever(self) -> float:
        """Radius of the inner-ring contacts about the axis, the moment lever (m)."""
        return float(self._model.lever)

    # ------------------------------------------------------------------ protocol
    def forces_and_stiffness(self, displacement: ArrayLike, speed: float = 0.0
                             ) -> tuple[np.ndarray, np.ndarray]:
        """Reaction and tangent stiffness in one evaluation.

        Parameters
        ----------
        displacement : array_like, shape (5,)
            Inner-ring displacement (x, y, z, rot x, rot y) (m, rad).
        speed : float, optional
            Inner-ring speed relative to the outer ring (rad/s).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Forces (F_x, F_y, F_z, M_x, M_y) on the inner ring (N, N m) and
            -d(forces)/du (5, 5).
        """
        forces, stiff, _ = self._model.evaluate(_check_displacement(displacement),
                                                _check_speed(speed))
        return forces, stiff

    def compiled_law(self, speed: float = 0.0) -> tuple | None:
        """The compiled element kernel of the law for callers that iterate on it in numba.

        Parameters
        ----------
        speed : float, optional
            Inner-ring speed relative to the outer ring (rad/s).

        Returns
        -------
        tuple or None
            ``(kernel, arguments, cold)``: ``kernel(u, *arguments, *cold)`` returns
            forces (5,), tangent (5, 5), element results, element loads, the
            warm-start key and a status (0, or 1 + the index of an element that did
            not converge); the element results and key of a call, passed in place of
            ``cold``, warm-start the next call. None when the compiled kernels are
            off (`drivetrain_mbs._jit`).
        """
        if not _jit.enabled():
            return None
        return self._model.compiled_law(_check_speed(speed))

    def displacement_for_load(self, load: ArrayLike, speed: float = 0.0) -> np.ndarray:
        """Inner-ring displacement that carries a load (damped Newton).

        Parameters
        ----------
        load : array_like, shape (5,)
            External load on the inner ring (F_x, F_y, F_z, M_x, M_y) (N, N m).
        speed : float, optional
            Inner-ring speed (rad/s).

        Returns
        -------
        numpy.ndarray, shape (5,)
            Displacement u with forces(u) + load = 0 (m, rad).
        """
        load, speed = check_load(load), _check_speed(speed)
        self._check_thrust(load)
        model = self._model
        return solve_displacement(lambda u: model.evaluate(u, speed)[:2], load, model.active,
                                  model.scale, model.lever)

    def _check_thrust(self, load: np.ndarray) -> None:
        """Single-direction bearings refuse axial load the wrong way."""
        direction = getattr(self, "orientation", 0)
        # round-off of a static solution (1e-9 of the load) is not a reversed thrust
        if direction and load[2] * direction < -1e-9 * (np.abs(load[:3]).sum() + 1.0):
            raise ModelError(f"this {type(self).__name__} (orientation {direction:+d}) carries "
                             "axial load on the inner ring only in the direction of its "
                             "orientation", "load")

    @property
    def carries_axial_load(self) -> bool:
        """Whether the elements take axial load."""
        return 2 in self._model.active

    @property
    def carries_moment(self) -> bool:
        """Whether the bearing has a tilting stiffness under load (line contacts)."""
        return self._model.carries_moment

    # ------------------------------------------------------------------ results
    def load_distribution(self, load: ArrayLike | None = None, speed: float = 0.0,
                          displacement: ArrayLike | None = None) -> LoadDistribution:
        """Element loads and contact angles around the bearing.

        Parameters
        ----------
        load : array_like, shape (5,), optional
            External load (N, N m); solved for the displacement.
        speed : float, optional
            Inner-ring speed (rad/s).
        displacement : array_like, shape (5,), optional
            Inner-ring displacement instead of a load (m, rad).

        Returns
        -------
        LoadDistribution
            Azimuths, inner and outer contact loads and angles; ``.plot()``.
        """
        if (load is None) == (displacement is None):
            raise ModelError("give either a load or a displacement", "load")
        u = (self.displacement_for_load(load, speed) if displacement is None
             else _check_displacement(displacement))
        forces, _, elements = self._model.evaluate(u, _check_speed(speed))
        return LoadDistribution.from_elements(self, u, forces, elements, _check_speed(speed))

    def stiffness_curve(self, loads: ArrayLike, speeds: ArrayLike = (0.0,),
                        direction: str = "radial") -> StiffnessCurve:
        """Tangent stiffness versus load at several speeds.

        Parameters
        ----------
        loads : array_like
            Load magnitudes along ``direction`` (N, or N m for tilting).
        speeds : array_like, optional
            Inner-ring speeds (rad/s).
        direction : {"radial", "axial", "tilting"}, optional
            Load direction: F_x, F_z (toward the thrust side) or M_y.

        Returns
        -------
        StiffnessCurve
            k_xx, k_zz or k_ryry per speed and load; ``.plot()``.
        """
        return StiffnessCurve.of(self, loads, speeds, direction)

    def compact(self, speed: float = 0.0, load: ArrayLike | None = None,
                max_load: float | None = None,
                displacement: ArrayLike | None = None) -> CompactStiffness:
        """Closed-form power-law law fitted to this bearing for time integration.

        Single-direction bearings (angular-contact, tapered) couple their
        directions strongly: fit them at the operating point (``load`` or,
        better, the ``displacement`` of a static solution of the gearbox).

        Parameters
        ----------
        speed : float, optional
            Operating speed the fit is made at (rad/s).
        load : array_like, shape (5,), optional
            Operating load (N, N m); the compact law is exact at its equilibrium.
        max_load : float, optional
            Largest force of the fitted range (N); default C_0 / 2.
        displacement : array_like, shape (5,), optional
            Operating displacement instead of a load (m, rad).

        Returns
        -------
        CompactStiffness
            Radial, axial and tilting force-deflection power laws with gaps.
        """
        if displacement is not None:
            displacement = _check_displacement(displacement)
        return fit_compact(self, _check_speed(speed), None if load is None else check_load(load),
                           0.5 * self.static_load_rating if max_load is None else max_load,
                           displacement)

    @classmethod
    def from_catalog(cls, catalog: BearingCatalog, **geometry: Any) -> RollingBearing:
        """The law for a `BearingCatalog` entry.

        Parameters
        ----------
        catalog : BearingCatalog
            Dimensions, load ratings and clearances.
        **geometry : any
            Further fields of the law (internal geometry, contact angle, ...).

        Returns
        -------
        RollingBearing
            The law; the catalog's axial clearance is passed where the law has one.
        """
        kwargs = dict(bore=catalog.bore, outer_diameter=catalog.outer_diameter,
                      width=catalog.width, dynamic_load_rating=catalog.dynamic_load_rating,
                      static_load_rating=catalog.static_load_rating,
                      radial_clearance=catalog.radial_clearance)
        if "axial_clearance" in cls.__dataclass_fields__ and catalog.axial_clearance:
            kwargs["axial_clearance"] = catalog.axial_clearance
        if catalog.designation and "designation" in cls.__dataclass_fields__:
            kwargs["designation"] = catalog.designation
        kwargs.update(geometry)
        return cls(**kwargs)


def element_azimuths(count: int) -> np.ndarray:
    """Azimuths 2 pi j / Z of the elements (rad), element 0 on the +x axis.

    Parameters
    ----------
    count : int
        Number of elements Z.

    Returns
    -------
    numpy.ndarray, shape (Z,)
        psi_j (rad).
    """
    return 2.0 * math.pi * np.arange(count) / count


def check_angular_contact(bearing: RollingBearing, default: float,
                          maximum: float) -> tuple[float, float]:
    """Check and store the single-direction fields of an angular-contact bearing.

    Validates ``contact_angle`` (None: `default`), ``axial_clearance`` and
    ``orientation`` of a frozen ball or roller bearing and writes the checked values
    back, as the bearings' ``_build`` needs them.

    Parameters
    ----------
    bearing : RollingBearing
        The bearing being built (a frozen dataclass with those three fields).
    default : float
        Nominal contact angle used when the bearing gives none (rad).
    maximum : float
        Largest contact angle the law accepts (rad).

    Returns
    -------
    tuple of float
        (contact angle (rad), axial clearance (m)).
    """
    angle = default if bearing.contact_angle is None else check_real(
        bearing.contact_angle, "contact_angle", unit="rad", minimum=math.radians(5),
        maximum=maximum)
    if bearing.contact_angle is not None:
        object.__setattr__(bearing, "contact_angle", angle)
    play = check_real(bearing.axial_clearance, "axial_clearance", unit="m",
                      plausible=(1e-8, 5e-3))
    object.__setattr__(bearing, "axial_clearance", play)
    object.__setattr__(bearing, "orientation", check_orientation(bearing.orientation))
    return angle, play


def check_orientation(value: int) -> int:
    """+1 or -1 (the thrust direction of a single-direction bearing).

    Parameters
    ----------
    value : int
        Candidate.

    Returns
    -------
    int
        The orientation.
    """
    out = check_int(value, "orientation", minimum=-1, maximum=1)
    if out == 0:
        raise ModelError("must be +1 (carries the inner ring's axial load toward +z) or -1",
                         "orientation")
    return out
