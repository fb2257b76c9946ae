"""Loaded static transmission error (STE) of a gear pair with microgeometry.

At each rotation angle of gear A the normal force F = |T_A| / (r_bA cos(beta_b))
is shared by the contact cells (face slices x tooth pairs) in the geometric
contact zone: each cell's gap from the flank modifications must be closed by
the elastic approach before it carries load (see
`drivetrain_mbs.components.gearing.mesh_contact.solve_contact`). The STE is the
approach delta of gear B towards gear A along the line of action that this
needs, delta = r_bA theta_A + r_bB theta_B for the rotations in their driving
sense: the elastic deflection plus the gap closed. Without load (or with rigid
teeth) it is the smallest gap, the kinematic transmission error of the
modified flanks; unmodified rigid teeth give zero.

For a time-domain mesh law F = k(phi) (Delta - e(phi)) that reproduces this
static solution, e(phi) = STE(phi) - F / k_t(phi) with k_t the loaded tangent
stiffness returned here as ``stiffness``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_instance, check_int, check_real
from .contact_solver import PeriodSolution, solve_period
from .gear_pair import GearPair
from .mesh_contact import MeshGrid, build_grid, cell_gaps
from .mesh_models import PotentialEnergyStiffness
from .mesh_stiffness import normal_force
from .microgeometry import PairModifications
from .misalignment import Misalignment
from .periodic import PeriodicCurve


@dataclass(frozen=True, eq=False)
class TransmissionError(PeriodicCurve):
    """Loaded static transmission error over one mesh period.

    Attributes
    ----------
    angle : numpy.ndarray
        Rotation angle of gear A over one mesh period (rad).
    value : numpy.ndarray
        STE: approach of gear B towards gear A along the line of action (m).
    teeth : int
        Number of teeth z_A of gear A (-).
    no_load : numpy.ndarray
        Kinematic (rigid-tooth, unloaded) transmission error of the modified
        flanks, the smallest gap in the contact zone (m).
    stiffness : numpy.ndarray
        Tangent mesh stiffness of the loaded contact (N/m).
    loads : numpy.ndarray, shape (P, K, S)
        Load on each cell: angle, tooth pair, face slice (N).
    axial : numpy.ndarray
        Axial centres of the face slices from the middle of the face (m).
    torque : float
        Torque on gear A (N m).
    force : float
        Normal mesh force along the line of action (N).
    label : str
        Legend text.
    """

    angle: np.ndarray
    value: np.ndarray
    teeth: int
    no_load: np.ndarray
    stiffness: np.ndarray
    loads: np.ndarray
    axial: np.ndarray
    torque: float
    force: float
    label: str = ""
    _quantity = "value"
    _unit = "m"

    @property
    def peak_to_peak(self) -> float:
        """Peak-to-peak STE over the mesh period (m)."""
        return float(np.ptp(self.value))

    @property
    def excitation(self) -> np.ndarray:
        """e(phi) = STE - F / k_t: the displacement excitation of a linear mesh law (m)."""
        return self.value - self.force / self.stiffness


def transmission_error(pair: GearPair, torque: float,
                       modifications: PairModifications | None = None, points: int = 360,
                       model: PotentialEnergyStiffness | None = None, *,
                       misalignment: Misalignment | None = None) -> TransmissionError:
    """Loaded static transmission error of a gear pair over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m), >= 0 in magnitude; 0 gives the no-load
        (rigid-tooth) transmission error.
    modifications : PairModifications, optional
        Microgeometry of both gears; default the pair's own (none if unset).
    points : int, optional
        Samples over the mesh period (-).
    model : PotentialEnergyStiffness, optional
        Tooth compliance model; default the pair's potential-energy model,
        else `PotentialEnergyStiffness()`.
    misalignment : Misalignment, optional
        Mesh misalignment F_beta_x across the face (`Misalignment`); default aligned.

    Returns
    -------
    TransmissionError
        STE(phi) (m) with the loads and the loaded stiffness.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G3-G4"]
    >>> ste = dm.transmission_error(pair, torque=320.0 * 53 / 23, points=60)
    >>> 0.0 < ste.peak_to_peak < 2e-6
    True
    """
    contact = loaded_contact(pair, torque, modifications, points, model,
                             misalignment=misalignment)
    sol = contact.solution
    return TransmissionError(contact.grid.angle, sol.approach, pair.gear_a.teeth, sol.no_load,
                             sol.stiffness, sol.loads, contact.grid.axial, contact.torque,
                             contact.force, f"STE at {contact.torque:g} N m")


@dataclass(frozen=True)
class LoadedContact:
    """The loaded contact of a pair over one mesh period: cells and their solution.

    Attributes
    ----------
    grid : MeshGrid
        The contact cells (angle, tooth pair, slice).
    gaps : numpy.ndarray, shape (P, K, S)
        Gap of every cell from the microgeometry and the misalignment (m).
    solution : PeriodSolution
        Approach, loads and tangent stiffness at every angle.
    torque : float
        Torque on gear A, magnitude (N m).
    force : float
        Normal mesh force along the line of action (N).
    """

    grid: MeshGrid
    gaps: np.ndarray
    solution: PeriodSolution
    torque: float
    force: float


def loaded_contact(pair: GearPair, torque: float,
                   modifications: PairModifications | None = None, points: int = 360,
                   model: PotentialEnergyStiffness | None = None, *,
                   misalignment: Misalignment | None = None) -> LoadedContact:
    """Validate the inputs and solve the loaded contact of a pair over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m); its sign is ignored.
    modifications : PairModifications, optional
        Microgeometry of both gears; default the pair's own (none if unset).
    points : int, optional
        Samples over the mesh period (-).
    model : PotentialEnergyStiffness, optional
        Tooth compliance model; default the pair's potential-energy model,
        else `PotentialEnergyStiffness()`.
    misalignment : Misalignment, optional
        Mesh misalignment F_beta_x across the face; default aligned.

    Returns
    -------
    LoadedContact
        The cells, their gaps and the load sharing at every angle.
    """
    check_instance(pair, "pair", GearPair, "a GearPair")
    torque = check_real(torque, "torque", unit="N m")
    points = check_int(points, "points", minimum=8, maximum=100_000)
    mods = pair.modifications if modifications is None else modifications
    if mods is not None:
        check_instance(mods, "modifications", PairModifications, "a PairModifications")
    if model is None:
        model = (pair.stiffness if isinstance(pair.stiffness, PotentialEnergyStiffness)
                 else PotentialEnergyStiffness())
    check_instance(model, "model", PotentialEnergyStiffness, "a PotentialEnergyStiffness")
    if misalignment is not None:
        check_instance(misalignment, "misalignment", Misalignment, "a Misalignment")
    grid = build_grid(pair, model.slices, points, model.plane_strain, model.coupling_length)
    force = normal_force(pair, torque)
    gaps = cell_gaps(pair, grid, mods, misalignment)
    return LoadedContact(grid, gaps, solve_period(grid, gaps, force), abs(torque), force)
