"""Finite-element discretization of a shaft: consistent Timoshenko beam elements.

Each station (node) has six coordinates in the model frame whose x axis is the
shaft axis: (u_x, u_y, u_z, theta_x, theta_y, theta_z) (m, rad), small
displacements and rotations. The element is the two-node Timoshenko beam with
cubic (shear-corrected) shape functions, exact for static end loads: stiffness,
consistent translational and rotary mass, and the gyroscopic matrix of the
spinning shaft (Przemieniecki, "Theory of Matrix Structural Analysis", 1968,
Sec. 5.6 and 11.7; Nelson, J. Mech. Des. 102, 1980, 793-803). Axial and
torsional motion use linear shape functions.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ModelError
from drivetrain_base.material import Material
from .shaft import Shaft, ShaftSegment

DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
"""Coordinate names of a station, in order (model frame, x along the shaft)."""

_XY = [1, 5, 7, 11]  # (u_y, theta_z) at both nodes: bending in the x-y plane
_XZ = [2, 4, 8, 10]  # (u_z, theta_y): bending in the x-z plane
_SIGN_XZ = np.diag([1.0, -1.0, 1.0, -1.0])  # theta_y = -du_z/dx


def _bending(length: float, ei: float, phi: float) -> np.ndarray:
    """Plane bending stiffness in (u, theta, u, theta) with shear parameter phi."""
    L = length
    return ei / (L ** 3 * (1 + phi)) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + phi) * L ** 2, -6 * L, (2 - phi) * L ** 2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - phi) * L ** 2, -6 * L, (4 + phi) * L ** 2]])


def _translational_mass(length: float, mass_per_length: float, phi: float) -> np.ndarray:
    L, p = length, phi
    m1 = 13 / 35 + 7 / 10 * p + p * p / 3
    m2 = (11 / 210 + 11 / 120 * p + p * p / 24) * L
    m3 = 9 / 70 + 3 / 10 * p + p * p / 6
    m4 = (13 / 420 + 3 / 40 * p + p * p / 24) * L
    m5 = (1 / 105 + p / 60 + p * p / 120) * L * L
    m6 = (1 / 140 + p / 60 + p * p / 120) * L * L
    c = mass_per_length * L / (1 + p) ** 2
    return c * np.array([[m1, m2, m3, -m4], [m2, m5, m4, -m6], [m3, m4, m1, -m2],
                         [-m4, -m6, -m2, m5]])


def _rotary_mass(length: float, rho_i: float, phi: float) -> np.ndarray:
    """rho I * integral of N_theta^T N_theta for the cubic Timoshenko shape functions."""
    L, p = length, phi
    r1 = 6 / 5
    r2 = (1 / 10 - p / 2) * L
    r3 = (2 / 15 + p / 6 + p * p / 3) * L * L
    r4 = (-1 / 30 - p / 6 + p * p / 6) * L * L
    c = rho_i / (L * (1 + p) ** 2)
    return c * np.array([[r1, r2, -r1, r2], [r2, r3, -r2, r4], [-r1, -r2, r1, -r2],
                         [r2, r4, -r2, r3]])


def element_matrices(length: float, segment: ShaftSegment, material: Material
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stiffness, mass and gyroscopic matrices of one Timoshenko shaft element.

    Parameters
    ----------
    length : float
        Element length (m).
    segment : ShaftSegment
        Cross-section (outer and inner diameter).
    material : Material
        Elastic and inertial properties.

    Returns
    -------
    tuple of numpy.ndarray, each (12, 12)
        K (N/m, N, N m/rad), M (kg, kg m, kg m^2) and G, the gyroscopic
        matrix per unit spin speed (kg m^2), ordered as `DOFS` at node 1 then
        node 2. G is skew-symmetric; the equations of motion read
        M q'' + Omega G q' + K q = f for a spin Omega (rad/s) about +x.
    """
    e, g, rho = material.youngs_modulus, material.shear_modulus, material.density
    a, i, j = segment.area, segment.second_moment, segment.polar_moment
    kappa = segment.shear_coefficient(material.poissons_ratio)
    phi = 12 * e * i / (kappa * g * a * length ** 2)
    k, m, gyro = np.zeros((12, 12)), np.zeros((12, 12)), np.zeros((12, 12))
    bar = np.array([[1.0, -1.0], [-1.0, 1.0]])
    lumped = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    k[np.ix_([0, 6], [0, 6])] = e * a / length * bar
    k[np.ix_([3, 9], [3, 9])] = g * j / length * bar
    m[np.ix_([0, 6], [0, 6])] = rho * a * length * lumped
    m[np.ix_([3, 9], [3, 9])] = rho * j * length * lumped
    kb = _bending(length, e * i, phi)
    mb = _translational_mass(length, rho * a, phi) + _rotary_mass(length, rho * i, phi)
    k[np.ix_(_XY, _XY)] = kb
    m[np.ix_(_XY, _XY)] = mb
    k[np.ix_(_XZ, _XZ)] = _SIGN_XZ @ kb @ _SIGN_XZ
    m[np.ix_(_XZ, _XZ)] = _SIGN_XZ @ mb @ _SIGN_XZ
    # spin energy rho J Omega theta_y' theta_z with theta_z = N q_xy, theta_y = -N S q_xz
    rot = _rotary_mass(length, rho * j, phi)
    gyro[np.ix_(_XY, _XZ)] = rot @ _SIGN_XZ
    gyro[np.ix_(_XZ, _XY)] = -_SIGN_XZ @ rot
    return k, m, gyro


def station_positions(shaft: Shaft, positions: Iterable[float],
                      max_element_length: float) -> np.ndarray:
    """Axial node positions: shaft ends, segment changes and given positions, subdivided.

    Parameters
    ----------
    shaft : Shaft
        The shaft.
    positions : iterable of float
        Axial coordinates that must carry a node (components) (m).
    max_element_length : float
        Largest element length after subdivision (m), > 0.

    Returns
    -------
    numpy.ndarray
        Sorted, unique station positions from 0 to the shaft length (m);
        points closer than 1 um are merged.
    """
    if not max_element_length > 0:
        raise ModelError(f"must be > 0 m, got {max_element_length!r}", "max_element_length")
    merged: list[float] = []
    for p in sorted(set(shaft.boundaries) | {float(p) for p in positions}):
        if not merged or p - merged[-1] > 1e-6:
            merged.append(p)
    merged[-1] = shaft.length  # keep the end exactly, absorbing a point within 1 um of it
    out = [merged[0]]
    for a, b in zip(merged[:-1], merged[1:]):
        n = int(np.ceil((b - a) / max_element_length - 1e-9))
        out.extend(a + (b - a) * np.arange(1, n + 1) / n)
    return np.array(out)


@dataclass(frozen=True)
class ShaftModel:
    """Assembled finite-element matrices of one shaft.

    Attributes
    ----------
    shaft : Shaft
        The shaft.
    positions : numpy.ndarray
        Station positions along the shaft from its origin (m).
    stiffness : numpy.ndarray
        Assembled K, (6 n) x (6 n), coordinates `DOFS` per station (N/m, N m/rad).
    mass : numpy.ndarray
        Assembled consistent M (kg, kg m^2).
    gyroscopic : numpy.ndarray
        Assembled G per unit spin speed (N m s/rad per rad/s).
    """

    shaft: Shaft
    positions: np.ndarray
    stiffness: np.ndarray
    mass: np.ndarray
    gyroscopic: np.ndarray

    @classmethod
    def assemble(cls, shaft: Shaft, positions: ArrayLike) -> "ShaftModel":
        """Assemble the elements between consecutive stations.

        Parameters
        ----------
        shaft : Shaft
            The shaft (segments and material).
        positions : array_like
            Sorted station positions, including every segment boundary (m).

        Returns
        -------
        ShaftModel
            The assembled matrices.
        """
        pos = np.asarray(positions, dtype=float)
        n = 6 * len(pos)
        k, m, g = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
        for e, (a, b) in enumerate(zip(pos[:-1], pos[1:])):
            segment = shaft.segments[_segment_of(shaft, 0.5 * (a + b))]
            ke, me, ge = element_matrices(b - a, segment, shaft.material)
            s = slice(6 * e, 6 * e + 12)
            k[s, s] += ke
            m[s, s] += me
            g[s, s] += ge
        return cls(shaft, pos, k, m, g)

    def index(self, position: float) -> int:
        """Station index at an axial position (nearest station within 1 um).

        Parameters
        ----------
        position : float
            Axial coordinate from the shaft origin (m).

        Returns
        -------
        int
            Index into `positions`.
        """
        i = int(np.argmin(np.abs(self.positions - position)))
        if abs(self.positions[i] - position) > 1e-6:
            raise ModelError(f"no station at {position:g} m on shaft {self.shaft.name!r}",
                             f"shafts.{self.shaft.name}")
        return i


def _segment_of(shaft: Shaft, position: float) -> int:
    for i, (a, b) in enumerate(zip(shaft.boundaries[:-1], shaft.boundaries[1:])):
        if a <= position <= b:
            return i
    raise ModelError(f"position {position:g} m is outside shaft {shaft.name!r}", f"shafts.{shaft.name}")
