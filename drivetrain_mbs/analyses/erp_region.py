"""Surface regions of a housing for ERP: exterior patches, near points, inside boxes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_real, check_vector
from ..errors import ModelError


@dataclass(frozen=True)
class Region:
    """A part of the housing surface, by patch centroid (housing frame).

    Parameters
    ----------
    center : (float, float, float) or sequence of them, or None, optional
        Keep patches within ``radius`` of this point, or of any of these points (m).
    radius : float or None, optional
        Radius around ``center`` (m).
    lower : (float, float, float) or None, optional
        Lower corner of a box the centroids must lie in (m).
    upper : (float, float, float) or None, optional
        Upper corner of that box (m).
    exterior_only : bool, optional
        Only patches facing the outside air (`SurfacePatches.exterior`).

    Examples
    --------
    >>> Region(center=(0.0, 0.0, 0.44), radius=0.1).radius
    0.1
    """

    center: tuple | None = None
    radius: float | None = None
    lower: tuple | None = None
    upper: tuple | None = None
    exterior_only: bool = True

    def __post_init__(self) -> None:
        if (self.center is None) != (self.radius is None):
            raise ModelError("give both center and radius, or neither", "region.radius")
        if self.center is not None:
            points = np.asarray(self.center, dtype=float)
            rows = points.reshape(-1, points.shape[-1]) if points.ndim > 1 else [self.center]
            centers = tuple(tuple(check_vector(p, "region.center", unit="m")) for p in rows)
            object.__setattr__(self, "center", centers[0] if points.ndim == 1 else centers)
            object.__setattr__(self, "radius", check_real(self.radius, "region.radius", unit="m",
                                                          minimum=0.0, strict_minimum=True))
        for key in ("lower", "upper"):
            if getattr(self, key) is not None:
                object.__setattr__(self, key, tuple(check_vector(getattr(self, key),
                                                                 f"region.{key}", unit="m")))
        if not isinstance(self.exterior_only, bool):
            raise ModelError("must be true or false", "region.exterior_only")

    @classmethod
    def near_bearings(cls, box, bearings, radius: float) -> "Region":
        """Patches within ``radius`` of any of some bearings' centres.

        Parameters
        ----------
        box : Gearbox
            The gearbox.
        bearings : sequence of str
            Bearing names (e.g. those of the output shaft).
        radius : float
            Radius (m).

        Returns
        -------
        Region
            The region.
        """
        points = [box.shafts[box.bearings[b].shaft].point(box.bearings[b].position)
                  for b in bearings]
        if not points:
            raise ModelError("name at least one bearing", "bearings")
        return cls(center=tuple(tuple(float(v) for v in p) for p in points), radius=radius)


def patch_mask(housing, region: Region | None) -> np.ndarray:
    """Which patches of a housing a region takes.

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    region : Region or None
        The region; None takes every exterior patch.

    Returns
    -------
    numpy.ndarray of bool, shape (p,)
        Mask over ``housing.patches``.
    """
    region = Region() if region is None else region
    if not isinstance(region, Region):
        raise ModelError("must be a Region", "region")
    patches = housing.patches
    c = np.asarray(patches.centroids, dtype=float)
    mask = np.asarray(patches.exterior, dtype=bool).copy() if region.exterior_only else \
        np.ones(len(c), dtype=bool)
    if region.center is not None:
        centers = np.atleast_2d(np.asarray(region.center, dtype=float))
        distance = np.linalg.norm(c[:, None, :] - centers[None, :, :], axis=2).min(axis=1)
        mask &= distance <= region.radius
    if region.lower is not None:
        mask &= np.all(c >= np.asarray(region.lower), axis=1)
    if region.upper is not None:
        mask &= np.all(c <= np.asarray(region.upper), axis=1)
    if not mask.any():
        raise ModelError("the region holds no surface patch", "region")
    return mask
