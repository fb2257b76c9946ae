"""Load distribution over the face width and Hertzian pressure over the flank of a gear pair.

From the loaded contact of `transmission_error` (the loads of the cells: angle p,
tooth pair k, face slice j, with the pair's microgeometry and a `Misalignment`):

- the line load along the face, w(phi, z_j) = sum_k P_pkj / db (N/m, normal force
  per unit face width, along the normal line of action), at every mesh angle; its
  mean over the mesh period and its envelope (maximum);
- the face load factor K_Hbeta = w_max / w_m of ISO 6336-1 (clause 7): the largest
  slice value of the period-mean distribution over its face mean w_m = F_n / b;
  per angle the same ratio of w(phi, z). The slice values are slice means, so
  the face-end value of a distribution rising to the end is under-estimated by
  its slope times db / 2 (for the linear distribution of a misaligned pair:
  (K_Hbeta - 1) / S, S slices); it converges linearly in db;
- the Hertzian contact pressure of every loaded cell, from the load per length
  of its contact line w' = P cos(beta_b) / (f db) (f the part of the slice in
  contact) and the reduced radius of curvature in the normal section,
  rho_red = rho_1 rho_2 / ((rho_1 + rho_2) cos(beta_b)) with the involute radii
  rho_1 = s (gear A's roll length) and rho_2 = T_A T_B - s (gear B's):

      p_0 = sqrt(w' E* / (pi rho_red)),  1 / E* = (1 - nu_1^2) / E_1 + (1 - nu_2^2) / E_2

  (Johnson, Contact Mechanics, 1985, eq. 4.45, the line contact of two
  cylinders; ISO 6336-2's Z_E sqrt(w / rho_red) is the same formula). Collected
  over the period (every tooth passes every flank point once per mesh cycle, and
  the teeth are identical), the cells give the pressure over gear A's flank:
  roll length (profile direction) x face position, the map of the damping
  article's Fig. 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_real
from ...errors import ModelError
from ...plotting.contact_plots import plot_face_load
from ...results import Arrays, FieldsFile, Tabulated
from .gear_pair import GearPair
from .mesh_contact import MeshGrid, contact_path
from .mesh_models import PotentialEnergyStiffness
from .microgeometry import PairModifications
from .misalignment import Misalignment
from .transmission_error import loaded_contact

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from collections.abc import Sequence


@dataclass(frozen=True, eq=False)
class FaceLoadDistribution(Tabulated, FieldsFile):
    """Load distribution along the face and contact pressure over the flank of a pair.

    Attributes
    ----------
    angle : numpy.ndarray, shape (P,)
        Rotation angle of gear A over one mesh period (rad).
    axial : numpy.ndarray, shape (S,)
        Slice centres from the middle of the face (m), `Misalignment`'s z.
    line_load : numpy.ndarray, shape (P, S)
        Normal load per unit face width of each slice at each angle (N/m).
    face_stiffness : numpy.ndarray, shape (P, S)
        Stiffness per unit face width of the loaded cells of each slice, along the
        normal line of action (N/m^2): the slices' own springs (a slice coupling,
        `PotentialEnergyStiffness.coupling_length`, is not in it).
    stiffness : numpy.ndarray, shape (P,)
        Tangent mesh stiffness of the loaded contact (N/m).
    roll : numpy.ndarray, shape (R,)
        Roll lengths on gear A's flank from its base tangent point, over the
        path of contact (m).
    flank_load : numpy.ndarray, shape (R, S)
        Load per unit length of the contact line at each flank point (N/m).
    pressure : numpy.ndarray, shape (R, S)
        Hertzian peak pressure p_0 at each flank point (Pa).
    teeth : int
        Number of teeth z_A of gear A (-).
    face_width : float
        Common face width b (m).
    torque : float
        Torque on gear A (N m).
    force : float
        Normal mesh force F_n along the line of action (N).
    misalignment : float
        F_beta_x the distribution was computed with (m).
    label : str
        Legend text.
    """

    angle: np.ndarray
    axial: np.ndarray
    line_load: np.ndarray
    face_stiffness: np.ndarray
    stiffness: np.ndarray
    roll: np.ndarray
    flank_load: np.ndarray
    pressure: np.ndarray
    teeth: int
    face_width: float
    torque: float
    force: float
    misalignment: float = 0.0
    label: str = ""

    @property
    def mean_line_load(self) -> np.ndarray:
        """Line load along the face averaged over the mesh period, shape (S,) (N/m)."""
        return self.line_load.mean(axis=0)

    @property
    def max_line_load(self) -> np.ndarray:
        """Largest line load of each slice over the mesh period, shape (S,) (N/m)."""
        return self.line_load.max(axis=0)

    @property
    def face_load_factor(self) -> float:
        """K_Hbeta = w_max / w_m of the period-mean distribution (-)."""
        mean = self.mean_line_load
        return float(mean.max() / mean.mean())

    @property
    def face_load_factor_per_angle(self) -> np.ndarray:
        """w_max / w_m of the distribution at each angle, shape (P,) (-)."""
        return self.line_load.max(axis=1) / self.line_load.mean(axis=1)

    @property
    def load_centre(self) -> np.ndarray:
        """Axial position of the resultant mesh force at each angle, shape (P,) (m)."""
        return self.line_load @ self.axial / self.line_load.sum(axis=1)

    @property
    def mean_load_centre(self) -> float:
        """Axial position of the resultant of the period-mean distribution (m)."""
        mean = self.mean_line_load
        return float(mean @ self.axial / mean.sum())

    @property
    def peak_pressure(self) -> float:
        """Largest Hertzian pressure on the flank over the mesh period (Pa)."""
        return float(self.pressure.max())

    def plot(self, axes: Sequence[Axes] | None = None) -> Figure:
        """Pressure map over the flank and line load along the face (`plot_face_load`).

        Parameters
        ----------
        axes : sequence of two matplotlib Axes, optional
            Where to draw (map, line load); a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_face_load(self, axes)

    def to_arrays(self) -> Arrays:
        """The distributions, maps and factors as labelled arrays.

        Returns
        -------
        Arrays
            ``line_load`` (N/m) and ``face_stiffness`` (N/m^2) over (``angle``,
            ``axial``); ``mean_line_load``, ``max_line_load`` (N/m) over ``axial``;
            ``pressure`` (Pa) and ``flank_load`` (N/m) over (``roll``, ``axial``);
            ``stiffness`` (N/m), ``face_load_factor_per_angle`` (-),
            ``load_centre`` (m) over ``angle``; scalars ``face_load_factor`` (-),
            ``peak_pressure`` (Pa), ``mean_load_centre`` (m).
        """
        data = {
            "line_load": (("angle", "axial"), self.line_load, "N/m"),
            "face_stiffness": (("angle", "axial"), self.face_stiffness, "N/m^2"),
            "mean_line_load": (("axial",), self.mean_line_load, "N/m"),
            "max_line_load": (("axial",), self.max_line_load, "N/m"),
            "pressure": (("roll", "axial"), self.pressure, "Pa"),
            "flank_load": (("roll", "axial"), self.flank_load, "N/m"),
            "stiffness": (("angle",), self.stiffness, "N/m"),
            "face_load_factor_per_angle": (("angle",), self.face_load_factor_per_angle, "-"),
            "load_centre": (("angle",), self.load_centre, "m"),
            "face_load_factor": ((), np.array(self.face_load_factor), "-"),
            "peak_pressure": ((), np.array(self.peak_pressure), "Pa"),
            "mean_load_centre": ((), np.array(self.mean_load_centre), "m"),
        }
        coords = {"angle": ("angle", self.angle, "rad"), "axial": ("axial", self.axial, "m"),
                  "roll": ("roll", self.roll, "m")}
        return Arrays(data, coords, ("face_load_factor", "peak_pressure", "mean_load_centre",
                                     "mean_line_load"))


def load_distribution(pair: GearPair, torque: float, *, misalignment: Misalignment | None = None,
                      modifications: PairModifications | None = None, points: int = 72,
                      model: PotentialEnergyStiffness | None = None) -> FaceLoadDistribution:
    """Line load along the face, K_Hbeta and Hertzian pressure over the flank of a pair.

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m), not zero; its sign is ignored.
    misalignment : Misalignment, optional
        Mesh misalignment F_beta_x across the face; default aligned.
    modifications : PairModifications, optional
        Microgeometry of both gears; default the pair's own (none if unset).
    points : int, optional
        Angles over one mesh period (-).
    model : PotentialEnergyStiffness, optional
        Tooth compliance model (slices, slice coupling); default the pair's
        potential-energy model, else `PotentialEnergyStiffness()`.

    Returns
    -------
    FaceLoadDistribution
        Line loads, face load factor and the flank pressure map.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    >>> tilted = dm.load_distribution(pair, 320.0, misalignment=dm.Misalignment(10e-6),
    ...                               modifications=dm.PairModifications(), points=24)
    >>> tilted.face_load_factor > 1.1 and tilted.mean_load_centre > 0.0
    True
    """
    if check_real(torque, "torque", unit="N m") == 0.0:
        raise ModelError("a load distribution needs a torque other than zero", "torque")
    contact = loaded_contact(pair, torque, modifications, points, model,
                             misalignment=misalignment)
    grid = contact.grid
    loads = contact.solution.loads
    stiff = np.where(loads > 0.0, 1.0 / (grid.tooth + grid.hertz), 0.0).sum(axis=1)
    roll, flank_load, pressure = _flank_maps(pair, grid, loads)
    return FaceLoadDistribution(
        grid.angle, grid.axial, loads.sum(axis=1) / grid.slice_width,
        stiff / grid.slice_width, contact.solution.stiffness, roll, flank_load, pressure,
        pair.gear_a.teeth, pair.face_width, contact.torque, contact.force,
        0.0 if misalignment is None else misalignment.in_plane,
        f"{contact.torque:.4g} N m" + _tilt_label(misalignment))


def _tilt_label(misalignment: Misalignment | None) -> str:
    if misalignment is None or misalignment.is_zero:
        return ""
    return f", F_beta_x {misalignment.in_plane * 1e6:g} um"


def reduced_modulus(pair: GearPair) -> float:
    """E* of the pair's two materials, 1 / E* = sum (1 - nu_i^2) / E_i (Pa).

    Parameters
    ----------
    pair : GearPair
        The pair.

    Returns
    -------
    float
        The contact modulus E* (Pa).
    """
    return 1.0 / sum((1.0 - g.material.poissons_ratio ** 2) / g.material.youngs_modulus
                     for g in (pair.gear_a, pair.gear_b))


def hertz_pressure(pair: GearPair, roll_a: np.ndarray, line_load: np.ndarray) -> np.ndarray:
    """Hertzian peak pressure of the flank contact at roll lengths on gear A (Pa).

    Parameters
    ----------
    pair : GearPair
        The pair.
    roll_a : numpy.ndarray
        Roll length of the contact on gear A from its base tangent point (m),
        inside the path of contact.
    line_load : numpy.ndarray
        Load per unit length of the contact line (N/m), >= 0.

    Returns
    -------
    numpy.ndarray
        p_0 = sqrt(w' E* / (pi rho_red)), rho_red the reduced radius of the two
        involutes in the normal section (Pa).
    """
    length = contact_path(pair)["length"]
    s = np.asarray(roll_a, dtype=float)
    rho_t = s * (length - s) / length
    rho = rho_t / math.cos(pair.base_helix_angle)
    return np.sqrt(np.asarray(line_load) * reduced_modulus(pair) / (math.pi * rho))


def _flank_maps(pair: GearPair, grid: MeshGrid, loads: np.ndarray):
    """Roll grid over the path of contact and the contact-line load and pressure on it.

    Every slice's cells of all angles and tooth pairs are positions of one tooth's
    flank in that slice; they are sorted by roll length and interpolated linearly
    onto a common grid with the spacing of the angles (r_bA times the angle step).
    """
    path = contact_path(pair)
    step = pair.gear_a.base_diameter / 2.0 * (grid.angle[1] - grid.angle[0])
    count = int(round((path["end"] - path["start"]) / step)) + 1
    roll = np.linspace(path["start"], path["end"], count)
    s = np.clip(grid.roll_a, path["start"], path["end"])
    length = np.where(grid.active, grid.fraction, 1.0) * grid.slice_width
    per_length = np.where(grid.active, loads * math.cos(pair.base_helix_angle) / length, 0.0)
    pressure = hertz_pressure(pair, s, per_length)
    slices = grid.axial.size
    flank, peak = np.zeros((count, slices)), np.zeros((count, slices))
    for j in range(slices):
        on = grid.active[:, :, j]
        order = np.argsort(s[:, :, j][on], kind="stable")
        x = s[:, :, j][on][order]
        flank[:, j] = np.interp(roll, x, per_length[:, :, j][on][order])
        peak[:, j] = np.interp(roll, x, pressure[:, :, j][on][order])
    return roll, flank, peak
