"""Results of the rolling-bearing laws: load distribution and stiffness curves.

They hold labelled arrays and delegate ``plot()`` to `bearing_plots`
(matplotlib is imported there, lazily).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_choice
from ...errors import SolverError
from ...plotting.bearing_plots import plot_load_distribution, plot_stiffness_curve
from ...results import Arrays, FieldsFile, Tabulated, speed_coords
from .stiffness_law import BearingStiffness

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

_DIRECTIONS = {"radial": (0, 1.0), "axial": (2, 1.0), "tilting": (4, 1.0)}


@dataclass(frozen=True)
class LoadDistribution(Tabulated, FieldsFile):
    """Contact loads of the rolling elements around a bearing.

    Attributes
    ----------
    bearing : str
        Type and designation of the bearing.
    azimuth : numpy.ndarray, shape (Z,)
        Element positions psi_j, from the +x axis about +z (rad).
    inner_load : numpy.ndarray, shape (Z,)
        Normal load at the inner raceway (N).
    outer_load : numpy.ndarray, shape (Z,)
        Normal load at the outer raceway (N); larger by the centrifugal force.
    inner_angle : numpy.ndarray, shape (Z,)
        Contact angle at the inner raceway (rad).
    outer_angle : numpy.ndarray, shape (Z,)
        Contact angle at the outer raceway (rad).
    displacement : numpy.ndarray, shape (5,)
        Inner-ring displacement (m, rad).
    forces : numpy.ndarray, shape (5,)
        Reaction on the inner ring (N, N m).
    speed : float
        Inner-ring speed (rad/s).
    laminae : numpy.ndarray or None
        Lamina loads (Z, n) of roller bearings (N), None for balls.
    """

    bearing: str
    azimuth: np.ndarray
    inner_load: np.ndarray
    outer_load: np.ndarray
    inner_angle: np.ndarray
    outer_angle: np.ndarray
    displacement: np.ndarray
    forces: np.ndarray
    speed: float
    laminae: np.ndarray | None = None

    @classmethod
    def from_elements(cls, law: BearingStiffness, displacement: np.ndarray, forces: np.ndarray,
                      elements: dict[str, np.ndarray], speed: float) -> "LoadDistribution":
        """Collect the element results of one evaluation.

        Parameters
        ----------
        law : RollingBearing
            The bearing law.
        displacement : numpy.ndarray, shape (5,)
            Inner-ring displacement (m, rad).
        forces : numpy.ndarray, shape (5,)
            Reaction (N, N m).
        elements : dict
            Element results of the kernel.
        speed : float
            Speed (rad/s).

        Returns
        -------
        LoadDistribution
            The distribution.
        """
        name = type(law).__name__ + (f" {law.designation}" if law.designation else "")
        return cls(name, law.azimuths, np.asarray(elements["load"]),
                   np.asarray(elements["outer_load"]), np.asarray(elements["angle"]),
                   np.asarray(elements["outer_angle"]), np.asarray(displacement),
                   np.asarray(forces), float(speed), elements.get("laminae"))

    @property
    def max_load(self) -> float:
        """Largest inner-raceway element load (N)."""
        return float(self.inner_load.max())

    @property
    def loaded_elements(self) -> int:
        """Number of elements in contact at the inner raceway (above 1e-9 of the largest load)."""
        return int(np.count_nonzero(self.inner_load > 1e-9 * max(self.max_load, 1e-300)))

    def plot(self, ax: Axes | None = None) -> Figure:
        """Polar bar plot of the element loads (and their contact angles).

        Parameters
        ----------
        ax : matplotlib Axes (polar), optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_load_distribution(self, ax)

    def to_arrays(self) -> Arrays:
        """Element loads and contact angles, ring displacement and reaction.

        Returns
        -------
        Arrays
            ``inner_load``, ``outer_load`` (N), ``inner_angle``, ``outer_angle``
            (rad) over ``element`` (with its ``azimuth``, rad); ``displacement``
            (m, rad) and ``forces`` (N, N m) over ``component``; ``speed`` (rad/s).
        """
        data = {"inner_load": (("element",), self.inner_load, "N"),
                "outer_load": (("element",), self.outer_load, "N"),
                "inner_angle": (("element",), self.inner_angle, "rad"),
                "outer_angle": (("element",), self.outer_angle, "rad"),
                "displacement": (("component",), self.displacement, "m, rad"),
                "forces": (("component",), self.forces, "N, N m"),
                "speed": ((), np.array(self.speed), "rad/s")}
        coords = {"element": ("element", np.arange(1, len(self.azimuth) + 1), "-"),
                  "azimuth": ("element", np.asarray(self.azimuth, dtype=float), "rad"),
                  "component": ("component", np.array(["x", "y", "z", "rx", "ry"]), "-")}
        return Arrays(data, coords, ("inner_load", "outer_load", "inner_angle"))


@dataclass(frozen=True)
class StiffnessCurve(Tabulated, FieldsFile):
    """Tangent stiffness versus load at several speeds.

    Attributes
    ----------
    bearing : str
        Type and designation of the bearing.
    direction : str
        "radial" (k_xx under F_x), "axial" (k_zz under F_z) or "tilting"
        (k_ryry under M_y).
    loads : numpy.ndarray, shape (n,)
        Load magnitudes (N, or N m for tilting).
    speeds : numpy.ndarray, shape (m,)
        Speeds (rad/s).
    stiffness : numpy.ndarray, shape (m, n)
        Tangent stiffness at the equilibrium (N/m or N m/rad); NaN where the
        law has no equilibrium.
    """

    bearing: str
    direction: str
    loads: np.ndarray
    speeds: np.ndarray
    stiffness: np.ndarray

    @classmethod
    def of(cls, law: BearingStiffness, loads: ArrayLike, speeds: ArrayLike,
           direction: str) -> "StiffnessCurve":
        """Compute the curve of a law.

        Parameters
        ----------
        law : BearingStiffness
            The law.
        loads : array_like
            Load magnitudes (N, N m).
        speeds : array_like
            Speeds (rad/s).
        direction : {"radial", "axial", "tilting"}
            Load direction.

        Returns
        -------
        StiffnessCurve
            The curve.
        """
        check_choice(direction, "direction", tuple(_DIRECTIONS))
        index = _DIRECTIONS[direction][0]
        loads = np.atleast_1d(np.asarray(loads, dtype=float))
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
        sign = float(getattr(law, "orientation", 1) or 1) if index == 2 else 1.0
        out = np.full((speeds.size, loads.size), np.nan)
        for i, speed in enumerate(speeds):
            for j, value in enumerate(loads):
                load = np.zeros(5)
                load[index] = sign * value
                try:
                    out[i, j] = law.stiffness_at(load, speed)[index, index]
                except SolverError:
                    pass
        name = type(law).__name__ + (f" {getattr(law, 'designation', '')}".rstrip())
        return cls(name, direction, loads, speeds, out)

    def slope(self, speed_index: int = 0) -> float:
        """Log-log slope d(ln k)/d(ln F) fitted over the loads at one speed.

        Parameters
        ----------
        speed_index : int, optional
            Row of ``speeds``.

        Returns
        -------
        float
            The exponent n of k ~ F^n.
        """
        k = self.stiffness[speed_index]
        ok = np.isfinite(k) & (k > 0.0) & (self.loads > 0.0)
        return float(np.polyfit(np.log(self.loads[ok]), np.log(k[ok]), 1)[0])

    def plot(self, ax: Axes | None = None) -> Figure:
        """Stiffness versus load, one line per speed (log-log).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_stiffness_curve(self, ax)

    def to_arrays(self) -> Arrays:
        """Tangent stiffness over speed and load.

        Returns
        -------
        Arrays
            ``stiffness`` over ``speed`` x ``load`` (N/m, or N m/rad tilting).
        """
        tilting = self.direction == "tilting"
        coords = dict(speed_coords(self.speeds),
                      load=("load", np.asarray(self.loads, dtype=float), "N m" if tilting else "N"))
        return Arrays({"stiffness": (("speed", "load"), self.stiffness,
                                     "N m/rad" if tilting else "N/m")}, coords, ("stiffness",))
