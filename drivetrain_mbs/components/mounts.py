"""Elastic mounts of a housing: springs and dampers between its feet and the support.

A housing on mounts floats: its feet (the reference interface of the reduced
housing, rigid with the housing frame) are tied to ground by one mount each,
a linear spring-damper with translational and rotational stiffness and
damping along and about the housing-frame axes x, y, z, acting at the foot's
centre. `HousingMounts` names a `Mount` per foot or a default for all feet.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from drivetrain_base.errors import ModelError
from drivetrain_base.namemap import NameMap
from drivetrain_base.rigid_motion import rigid_transfer
from drivetrain_base.validation import check_instance, check_name, check_real, check_sequence

_FIELDS = (("stiffness", "N/m", (1.0, 1e14)), ("rotational_stiffness", "N m/rad", (1e-3, 1e13)),
           ("damping", "N s/m", (1e-6, 1e10)), ("rotational_damping", "N m s/rad", (1e-9, 1e8)))


def _triple(value, path: str, unit: str, plausible: tuple[float, float]) -> tuple:
    """A number (the same on x, y, z) or three numbers, each >= 0."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        x = check_real(value, path, unit=unit, minimum=0.0, plausible=plausible)
        return (x, x, x)
    items = check_sequence(value, path)
    if len(items) != 3:
        raise ModelError(f"must be one number or three (x, y, z), got {len(items)}", path)
    return tuple(check_real(v, f"{path}[{i}]", unit=unit, minimum=0.0, plausible=plausible)
                 for i, v in enumerate(items))


@dataclass(frozen=True)
class Mount:
    """A linear elastic mount of one foot (housing-frame axes, at the foot centre).

    Parameters
    ----------
    stiffness : float or (float, float, float)
        Translational stiffness along x, y, z; one value for all three (N/m).
    rotational_stiffness : float or (float, float, float), optional
        Rotational stiffness about x, y, z (N m/rad).
    damping : float or (float, float, float), optional
        Translational viscous damping (N s/m).
    rotational_damping : float or (float, float, float), optional
        Rotational viscous damping (N m s/rad).

    Examples
    --------
    >>> from drivetrain_mbs import Mount
    >>> Mount(2e6, damping=(400.0, 400.0, 800.0)).stiffness
    (2000000.0, 2000000.0, 2000000.0)
    """

    stiffness: tuple[float, float, float]
    rotational_stiffness: tuple[float, float, float] = (0.0, 0.0, 0.0)
    damping: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotational_damping: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for key, unit, plausible in _FIELDS:
            object.__setattr__(self, key, _triple(getattr(self, key), key, unit, plausible))

    def stiffness_matrix(self) -> np.ndarray:
        """Stiffness at the foot centre, housing frame (x, y, z, rot x, rot y, rot z).

        Returns
        -------
        numpy.ndarray, shape (6, 6)
            Diagonal (N/m, N m/rad).
        """
        return np.diag(self.stiffness + self.rotational_stiffness)

    def damping_matrix(self) -> np.ndarray:
        """Damping at the foot centre, housing frame.

        Returns
        -------
        numpy.ndarray, shape (6, 6)
            Diagonal (N s/m, N m s/rad).
        """
        return np.diag(self.damping + self.rotational_damping)


@dataclass(frozen=True)
class HousingMounts:
    """Elastic mounts of a housing's feet; feet without a mount are free.

    Parameters
    ----------
    default : Mount or None, optional
        Mount of every foot not listed in ``feet``.
    feet : mapping of str to Mount, optional
        Mounts by foot name (the foot interfaces of the housing model).

    Examples
    --------
    >>> from drivetrain_mbs import HousingMounts, Mount
    >>> mounts = HousingMounts(Mount(1e6), {"foot_1": Mount(3e6)})
    >>> mounts.mount_for("foot_1").stiffness[0], mounts.mount_for("foot_2").stiffness[0]
    (3000000.0, 1000000.0)
    """

    default: Mount | None = None
    feet: NameMap[Mount] = field(default_factory=NameMap)

    def __post_init__(self) -> None:
        if self.default is not None:
            check_instance(self.default, "default", Mount, "a Mount")
        if not isinstance(self.feet, Mapping):
            raise ModelError("must map foot names to Mount objects", "feet")
        out = {}
        for name, mount in self.feet.items():
            check_name(name, "feet")
            check_instance(mount, f"feet.{name}", Mount, "a Mount")
            out[name] = mount
        if self.default is None and not out:
            raise ModelError("give a default mount or a mount per foot", "default")
        object.__setattr__(self, "feet", NameMap(out.items()))

    def mount_for(self, foot: str) -> Mount | None:
        """The mount of a foot: its own, else the default (None: the foot is free).

        Parameters
        ----------
        foot : str
            Foot name.

        Returns
        -------
        Mount or None
            The mount.
        """
        return self.feet[foot] if foot in self.feet else self.default

    def check_feet(self, feet: Mapping) -> None:
        """Check the mounts against a housing's feet: known names, all rigid motions held.

        Parameters
        ----------
        feet : mapping of str to (float, float, float)
            Foot name -> foot centre in the housing frame (m).
        """
        for name in self.feet:
            if name not in feet:
                raise ModelError(f"the housing has no foot {name!r} (feet: "
                                 f"{', '.join(feet) or 'none'})", f"feet.{name}")
        k, _ = self.rigid_matrices(feet)
        w, v = np.linalg.eigh(k)
        if w[0] <= 1e-9 * max(w[-1], 1e-300):
            free = v[:, 0]
            kind = "translation" if np.linalg.norm(free[:3]) > np.linalg.norm(free[3:]) else \
                "rotation"
            axis = "xyz"[int(np.argmax(np.abs(free[:3] if kind == "translation" else free[3:])))]
            raise ModelError(f"the mounts leave the housing free to move (a rigid-body {kind} "
                             f"mainly along/about {axis} has no stiffness)", "default")

    def rigid_matrices(self, feet: Mapping) -> tuple[np.ndarray, np.ndarray]:
        """Stiffness and damping of all mounts on the frame motion about the origin.

        K = sum_f G_f^T K_f G_f, G_f the rigid transfer to foot f (`rigid_transfer`).

        Parameters
        ----------
        feet : mapping of str to (float, float, float)
            Foot name -> foot centre in the housing frame (m).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            K (N/m, N, N m/rad) and D (N s/m, N s, N m s/rad), each (6, 6), housing frame.
        """
        k, d = np.zeros((6, 6)), np.zeros((6, 6))
        for name, point in feet.items():
            mount = self.mount_for(name)
            if mount is None:
                continue
            g = rigid_transfer(point)
            k += g.T @ mount.stiffness_matrix() @ g
            d += g.T @ mount.damping_matrix() @ g
        return k, d
