"""Mesh stiffness k(phi) of a gear pair over one mesh period.

`mesh_stiffness` evaluates the pair's stiffness model (`GearPair.stiffness`,
see `drivetrain_mbs.components.gearing.mesh_models`): the ISO 6336 mean (the
default), the potential-energy method on face slices, or a user table.
ISO 6336-1 uses c_gamma_alpha with the transverse reduced mass of the pair
(its resonance speed), so c_gamma_alpha b is the stiffness against
transverse base-circle displacements; along the normal line of action the
ISO model gives c_gamma_alpha b / cos^2(beta_b).
The stiffness is along the normal line of action (the direction of
`GearPair.line_of_action`) for the whole face width, as a function of the
rotation angle phi of gear A over one mesh period 2 pi / z_A; phi = 0 is the
instant a tooth pair enters contact at gear B's tip circle in the middle
transverse section of the face (see `drivetrain_mbs.components.gearing.mesh_contact`).

With the potential-energy model and no torque, every tooth pair in the
geometric contact zone carries load (the unmodified involute); with a torque,
the stiffness is the tangent stiffness of the loaded contact with the pair's
microgeometry (cells that lift off under the modifications do not count).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_instance, check_int, check_real
from .contact_solver import solve_period, unloaded_stiffness
from .gear_pair import GearPair
from .iso6336 import iso6336_stiffness
from .mesh_contact import build_grid, cell_gaps, contact_cells
from .mesh_models import (ISO6336Stiffness, MeshStiffnessModel, PotentialEnergyStiffness,
                          TableStiffness)
from .misalignment import Misalignment
from .periodic import PeriodicCurve
from ...errors import ModelError


@dataclass(frozen=True, eq=False)
class MeshStiffness(PeriodicCurve):
    """Mesh stiffness over one mesh period.

    Attributes
    ----------
    angle : numpy.ndarray
        Rotation angle phi of gear A over one mesh period [0, 2 pi / z_A) (rad).
    stiffness : numpy.ndarray
        Mesh stiffness along the normal line of action, whole face width (N/m).
    teeth : int
        Number of teeth z_A of gear A (-).
    pairs_in_contact : numpy.ndarray
        Tooth pairs in the geometric contact zone, averaged over the face
        slices (-); its mean over the period is eps_alpha.
    model : str
        Kind of the stiffness model used.
    torque : float or None
        Torque on gear A the curve was computed for (N m).
    label : str
        Legend text.
    """

    angle: np.ndarray
    stiffness: np.ndarray
    teeth: int
    pairs_in_contact: np.ndarray
    model: str
    torque: float | None = None
    label: str = ""
    _quantity = "stiffness"
    _unit = "N/m"


def normal_force(pair: GearPair, torque: float) -> float:
    """Normal tooth force along the line of action for a torque on gear A (N).

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m); its sign is ignored.

    Returns
    -------
    float
        F_bn = |T_A| / (r_bA cos(beta_b)) (N).
    """
    return abs(torque) / (pair.gear_a.base_diameter / 2.0 * math.cos(pair.base_helix_angle))


def mesh_stiffness(pair: GearPair, torque: float | None = None, points: int = 360,
                   model: MeshStiffnessModel | None = None, *,
                   misalignment: Misalignment | None = None) -> MeshStiffness:
    """Mesh stiffness of a gear pair over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float, optional
        Torque on gear A (N m): the loaded stiffness with the pair's
        microgeometry (potential-energy model) or the low-load correction
        (ISO model); None for the unloaded stiffness.
    points : int, optional
        Samples over the mesh period (-).
    model : MeshStiffnessModel, optional
        Model to use instead of the pair's own (``pair.stiffness``; None
        there means `ISO6336Stiffness`).
    misalignment : Misalignment, optional
        Mesh misalignment F_beta_x across the face (loaded potential-energy
        stiffness only); default aligned.

    Returns
    -------
    MeshStiffness
        k(phi) (N/m).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    >>> ks = dm.mesh_stiffness(pair, points=90)
    >>> ks.model, round(ks.mean / 1e6)
    ('potential_energy', 621)
    """
    check_instance(pair, "pair", GearPair, "a GearPair")
    points = check_int(points, "points", minimum=8, maximum=100_000)
    if torque is not None:
        torque = check_real(torque, "torque", unit="N m")
    spec = pair.stiffness if model is None else model
    spec = ISO6336Stiffness() if spec is None else spec
    check_instance(spec, "model", MeshStiffnessModel, "a mesh stiffness model")
    if misalignment is not None:
        check_instance(misalignment, "misalignment", Misalignment, "a Misalignment")
        if torque is None or not isinstance(spec, PotentialEnergyStiffness):
            raise ModelError("a misalignment changes the stiffness through the loaded contact: it "
                             "needs a torque and the potential-energy model", "misalignment")
    if isinstance(spec, PotentialEnergyStiffness):
        return _potential_energy(pair, spec, torque, points, misalignment)
    cells = contact_cells(pair, 1 if pair.overlap_ratio == 0.0 else 40, points)
    contact = cells["fraction"].sum(axis=(1, 2)) / cells["axial"].size
    if isinstance(spec, TableStiffness):
        angle, k = spec.sample(2.0 * math.pi / pair.gear_a.teeth, points)
    else:
        iso = iso6336_stiffness(pair, torque, spec.application_factor, spec.web_ratio,
                                spec.rim_ratio)
        # c_gamma_alpha relates transverse base-circle displacements (ISO 6336-1 uses it with
        # the transverse reduced mass); along the normal line of action it is / cos^2(beta_b)
        k_normal = iso.mesh_stiffness / math.cos(pair.base_helix_angle) ** 2
        angle, k = cells["angle"], np.full(points, k_normal)
    return MeshStiffness(angle, k, pair.gear_a.teeth, contact, spec.kind, torque, spec.kind)


def _potential_energy(pair, spec: PotentialEnergyStiffness, torque, points,
                      misalignment=None) -> MeshStiffness:
    grid = build_grid(pair, spec.slices, points, spec.plane_strain, spec.coupling_length)
    contact = grid.fraction.sum(axis=(1, 2)) / spec.slices
    if torque is None:
        k = unloaded_stiffness(grid)
    else:
        gaps = cell_gaps(pair, grid, pair.modifications, misalignment)
        k = solve_period(grid, gaps, normal_force(pair, torque)).stiffness
    return MeshStiffness(grid.angle, k, pair.gear_a.teeth, contact, spec.kind, torque,
                         f"potential energy, {spec.slices} slices")
