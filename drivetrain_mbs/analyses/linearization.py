"""Linearization of the gearbox model at its static operating state.

M q'' + (D + G) q' + K q = f in the coordinates left free by the drive
boundaries (the null space of the speed constraints), with row vectors that
map them back to named outputs (mesh compression, station motion).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from drivetrain_base.validation import check_choice, check_sequence
from ..exudyn_model import build
from .argument_checks import check_box

DriveRole = Literal["input", "output"]
"""A drive station of the model: ``"input"`` or ``"output"``."""


@dataclass(frozen=True)
class Linearization:
    """Linear model of a gearbox at a static operating state.

    Attributes
    ----------
    model : BuiltModel
        The Exudyn model it comes from.
    static : StaticSolution
        The static state it is linearized at.
    free : numpy.ndarray
        Indices of the full ODE2 coordinates kept (speed boundaries removed).
    mass, stiffness, damping, gyroscopic : numpy.ndarray
        Reduced M, K, D and G at the operating speed (kg, N/m, N s/m, N m s/rad
        in the mixed translational/rotational coordinates).
    released : tuple of str
        Drives (``"input"``, ``"output"``) whose speed boundary was released: it
        set the mean speed (the operating point) only, and their torsion is free
        in this linear model (see `linearize`); empty by default.
    """

    model: object
    static: object
    free: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    gyroscopic: np.ndarray
    released: tuple[str, ...] = ()

    @property
    def size(self) -> int:
        """Number of reduced coordinates (-)."""
        return len(self.free)

    def expand(self, vectors: np.ndarray) -> np.ndarray:
        """Reduced coordinate vectors (rows or columns of length `size`) to full ones.

        Parameters
        ----------
        vectors : numpy.ndarray, shape (size,) or (size, k)
            Reduced vectors (m, rad).

        Returns
        -------
        numpy.ndarray, shape (n_full,) or (n_full, k)
            Full ODE2 vectors with zeros on the held coordinates.
        """
        out = np.zeros((self.model.n_coordinates,) + vectors.shape[1:], dtype=vectors.dtype)
        out[self.free] = vectors
        return out

    def mesh_row(self, name: str) -> np.ndarray:
        """Reduced row c with mesh compression delta = c . q (see `BuiltModel.mesh_vector`).

        Parameters
        ----------
        name : str
            Mesh name.

        Returns
        -------
        numpy.ndarray, shape (size,)
            The row (-, m/rad).
        """
        return self.model.mesh_vector(name)[self.free]

    def station_rows(self, shaft: str, position: float) -> np.ndarray:
        """Reduced rows giving a station's six model-frame coordinates.

        Parameters
        ----------
        shaft : str
            Shaft name.
        position : float
            Axial position of a station (m).

        Returns
        -------
        numpy.ndarray, shape (6, size)
            Selection rows for (u_x, u_y, u_z, theta_x, theta_y, theta_z).
        """
        station = self.model.registry.shafts[shaft].station(position)
        i = self.model.coordinate_index(station)
        full = np.zeros((6, self.model.n_coordinates))
        full[:, i:i + 6] = np.eye(6)
        return full[:, self.free]

    def bearing_rows(self, name: str) -> np.ndarray:
        """Reduced rows giving a bearing's journal motion relative to its seat.

        Parameters
        ----------
        name : str
            Bearing name.

        Returns
        -------
        numpy.ndarray, shape (6, size)
            Rows of (u_x, u_y, u_z, theta_x, theta_y, theta_z), model frame; the
            station's own rows on a rigid housing.
        """
        return self.model.bearing_selector(name)[:, self.free]

    def housing_rows(self) -> np.ndarray:
        """Reduced rows giving the flexible housing's coordinates.

        Returns
        -------
        numpy.ndarray, shape (housing.n_coordinates, size)
            Bore-centre motions (housing frame) and modal coordinates (m, rad, -).
        """
        return self.model.housing_selector()[:, self.free]

    def stiffness_at_speed(self, input_speed: float) -> np.ndarray:
        """Reduced K with every bearing's tangent stiffness at its shaft's speed.

        Parameters
        ----------
        input_speed : float
            Input speed (rad/s).

        Returns
        -------
        numpy.ndarray
            K(speed) (N/m, N m/rad); equals `stiffness` for speed-independent laws.
        """
        model = self.model
        k = np.zeros((model.n_coordinates, model.n_coordinates))
        k[np.ix_(self.free, self.free)] = self.stiffness
        for name, bearing in model.box.bearings.items():
            ratio = model.box.topology.speed_ratio[bearing.shaft]
            load = self.static.bearing_loads[name]
            _, k_new = model.bearing_stiffness(name, load, input_speed * ratio)
            _, k_old = model.bearing_stiffness(name, load, model.operating.input_speed * ratio)
            idx, change = model.place_bearing_block(name, k_new - k_old)
            k[np.ix_(idx, idx)] += change
        return k[np.ix_(self.free, self.free)]

    @property
    def speed_dependent(self) -> bool:
        """Whether any bearing law changes with speed (checked at 0 and 1,000 rad/s)."""
        return not np.allclose(self.stiffness_at_speed(0.0), self.stiffness_at_speed(1000.0))

    def with_speed_scale(self, scale: float) -> np.ndarray:
        """Gyroscopic matrix for all speeds multiplied by ``scale`` (N m s/rad).

        Parameters
        ----------
        scale : float
            Ratio of the new input speed to the linearization's one (-).

        Returns
        -------
        numpy.ndarray
            scale * G (G is linear in the speeds).
        """
        return scale * self.gyroscopic


def linearize(box, operating=None, options=None, *,
              release: tuple[DriveRole, ...] = ()) -> Linearization:
    """Build the model, solve the static state and linearize there.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Speed (gyroscopic terms, speed-dependent laws) and torque (static
        state); default the model's own.
    options : BuildOptions, optional
        Model options.
    release : tuple of {"input", "output"}, optional
        Drives whose speed boundary only sets the mean speed: the statics hold
        them as usual, the linear model leaves their torsion free (a torque
        boundary for the vibration). `forced_response` releases the input when
        the operating point has an `EngineExcitation` (its torque fluctuation
        acts on that torsion; docs/exudyn_model.md, "Engine orders in the
        forced response"). Drives with a torque boundary are free anyway.

    Returns
    -------
    Linearization
        The linear model.
    """
    model = build(check_box(box), operating, options)
    return linearize_model(model, release=release)


def linearize_model(model, *, release: tuple[DriveRole, ...] = ()) -> Linearization:
    """Static solve and linearization of an already built model.

    Parameters
    ----------
    model : BuiltModel
        The model.
    release : tuple of {"input", "output"}, optional
        Drives whose speed boundary is released in the linear model (see `linearize`).

    Returns
    -------
    Linearization
        The linear model at the static state.
    """
    roles = tuple(check_choice(r, f"release[{i}]", ("input", "output"))
                  for i, r in enumerate(check_sequence(release, "release")))
    static = model.solve_static()
    m, k, d = model.linearize()
    g = model.gyroscopic()
    free, released = _free_coordinates(model, roles)
    sub = np.ix_(free, free)
    k_sym = 0.5 * (k + k.T)
    return Linearization(model, static, free, m[sub], k_sym[sub], d[sub], g[sub], released)


def _free_coordinates(model, roles: tuple[str, ...]) -> tuple[np.ndarray, tuple[str, ...]]:
    """Coordinates of the linear model, and the speed-driven drives of ``roles`` released."""
    drives = model.registry.drives
    released = tuple(r for r in ("input", "output")
                     if r in roles and drives[r].boundary == "speed")
    held = set(model.held_coordinates("dynamic")) - {
        model.coordinate_index(drives[r].station) + 3 for r in released}
    if model.options.dofs == "torsion":
        held |= {model.coordinate_index(st) + k for st in model.registry.stations()
                 for k in (0, 1, 2, 4, 5)}
    return np.setdiff1d(np.arange(model.n_coordinates), sorted(held)), released
