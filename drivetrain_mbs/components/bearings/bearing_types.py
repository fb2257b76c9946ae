"""The rolling-bearing types by name, for scripts and configuration files."""

from __future__ import annotations

from typing import Any

from ...errors import ModelError
from .ball_bearing import AngularContactBallBearing, DeepGrooveBallBearing
from .bearing import BearingCatalog
from .roller_bearing import CylindricalRollerBearing, TaperedRollerBearing
from .rolling_bearing import RollingBearing

ROLLING_TYPES: dict[str, type[RollingBearing]] = {
    cls.kind: cls for cls in (DeepGrooveBallBearing, AngularContactBallBearing,
                              CylindricalRollerBearing, TaperedRollerBearing)}
"""Rolling-bearing law classes by their ``kind``."""


def rolling_bearing(type: str, catalog: BearingCatalog | None = None,
                    **fields: Any) -> RollingBearing:
    """A rolling-bearing law by type name.

    Parameters
    ----------
    type : {"deep_groove_ball", "angular_contact_ball", "cylindrical_roller", "tapered_roller"}
        Bearing type.
    catalog : BearingCatalog, optional
        Catalog data to build from (`RollingBearing.from_catalog`).
    **fields : any
        Fields of the law (dimensions and ratings without a catalog, internal
        geometry, contact angle, ...).

    Returns
    -------
    RollingBearing
        The law.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> from drivetrain_mbs.units import mm
    >>> cat = dm.BearingCatalog(50 * mm, 90 * mm, 20 * mm, 37.1e3, 23.2e3, designation="6210")
    >>> dm.rolling_bearing("deep_groove_ball", cat).designation
    '6210'
    """
    if not isinstance(type, str) or type not in ROLLING_TYPES:
        raise ModelError(f"unknown bearing type {type!r}; known: {', '.join(ROLLING_TYPES)}",
                         "type")
    cls = ROLLING_TYPES[type]
    return cls(**fields) if catalog is None else cls.from_catalog(catalog, **fields)
