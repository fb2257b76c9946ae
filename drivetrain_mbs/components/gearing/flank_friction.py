"""Coulomb friction on the flanks of a gear pair over one mesh period.

Geometry (transverse plane; ISO 21771 notation): the line of action runs from
gear A's base-circle tangent point T_A to gear B's T_B, length
L = a_w sin(alpha_wt); a contact at roll length s from T_A lies s from T_A and
L - s from T_B. The pitch point C is at s_C = r_bA tan(alpha_wt). Both axes are
parallel, so the relative velocity of the flanks at a contact point P is

    v_A - v_B = (omega_A - omega_B) e_z x (P - C),

in the transverse plane and perpendicular to the line of action, of magnitude
|omega_A| (1 + r_bA / r_bB) |s - s_C|: pure rolling at the pitch point, sliding
that reverses there (e.g. Niemann & Winter, Maschinenelemente II, 2nd ed. 1989,
sec. 21.8; ISO/TR 14179-2:2001 sec. 5). A cell i of the contact solution with
normal load N_i (`TransmissionError.loads`) therefore carries the Coulomb force
mu N_i perpendicular to the line of action in the transverse plane, against its
sliding. With gear A driving (the contact moving from gear B's tip to gear A's
tip, the convention of `transmission_error`):

- force on gear B across the line of action, positive along the direction in
  which both flank surfaces move there:  F_f = mu sum_i sign(s_i - s_C) N_i
  (gear A takes -F_f); in a single-tooth zone F_f = +-mu F_bn, changing sign at
  the pitch point; in a double-tooth zone the signed sum of both pairs;
- friction torques in each gear's own sense of rotation (moment arms: the roll
  lengths from the base-circle tangent points, the friction force being
  perpendicular to the line of action):
  T_A = -mu sum_i sign(s_i - s_C) N_i s_i,  T_B = mu sum_i sign(s_i - s_C) N_i (L - s_i);
- moment of the friction forces on gear B about the pitch line (the axis through
  C parallel to the gear axes): M_C = mu sum_i N_i |s_i - s_C| (never negative),
  and about the line of action from the axial positions z_i of the slices:
  M_t = mu sum_i sign(s_i - s_C) N_i z_i (zero for a spur pair with a symmetric
  load across the face).

The power lost is |omega_A| (1 + r_bA / r_bB) M_C = -(T_A |omega_A| + T_B |omega_B|);
over the mesh period, as a fraction of the power r_bA cos(beta_b) F_bn |omega_A|
through the mesh, it is mu H_V with the tooth loss factor

    H_V = (1 + r_bA / r_bB) mean(M_C) / (mu F_bn r_bA cos(beta_b)),

which for an equal load share of the tooth pairs in contact is Ohlendorf's
H_V = pi (u + 1) / (z_A u cos(beta_b)) (1 - eps_alpha + eps_1^2 + eps_2^2)
(ISO/TR 14179-2:2001 eq. (5); eps_1, eps_2 the addendum contact ratios, spur and
helical with eps_alpha < 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_instance, check_real
from ...errors import ModelError
from ...plotting.friction_plots import plot_flank_friction
from ...results import Arrays
from .gear_pair import GearPair
from .mesh_contact import contact_cells, contact_path
from .mesh_models import MeshFriction
from .misalignment import Misalignment
from .periodic import PeriodicCurve, fourier_amplitudes
from .transmission_error import TransmissionError, transmission_error

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from collections.abc import Sequence

    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

FRICTION_QUANTITIES = ("force", "pitch_moment", "tilt_moment")
"""The friction loads of a mesh per unit normal force that drive the model's excitation
(`FlankFriction.ratios`): force across the line of action, moment about the pitch line,
moment about the line of action."""


@dataclass(frozen=True, eq=False)
class FlankFriction(PeriodicCurve):
    """Flank friction of a gear pair over one mesh period, from its loaded contact.

    Attributes
    ----------
    angle : numpy.ndarray
        Rotation angle of gear A over one mesh period (rad).
    force : numpy.ndarray
        Friction force on gear B perpendicular to the line of action in the
        transverse plane, positive along the flanks' motion there (N); gear A
        takes the opposite force.
    torque_a : numpy.ndarray
        Friction torque on gear A in its sense of rotation (N m).
    torque_b : numpy.ndarray
        Friction torque on gear B in its sense of rotation (N m).
    pitch_moment : numpy.ndarray
        Moment of the friction forces on gear B about the pitch line (N m), >= 0.
    tilt_moment : numpy.ndarray
        Moment of the friction forces on gear B about the line of action from the
        slices' axial positions (N m).
    teeth : int
        Number of teeth z_A of gear A (-).
    coefficient : float
        Friction coefficient mu (-).
    normal_force : float
        Normal mesh force F_bn of the contact solution (N).
    loss_factor : float
        Tooth loss factor H_V (-): mean friction power over mu times the power
        through the mesh.
    label : str
        Legend text.
    """

    angle: np.ndarray
    force: np.ndarray
    torque_a: np.ndarray
    torque_b: np.ndarray
    pitch_moment: np.ndarray
    tilt_moment: np.ndarray
    teeth: int
    coefficient: float
    normal_force: float
    loss_factor: float
    label: str = ""
    _quantity = "force"
    _unit = "N"

    @property
    def efficiency(self) -> float:
        """Mesh efficiency 1 - mu H_V from the friction loss alone (-)."""
        return 1.0 - self.coefficient * self.loss_factor

    def ratios(self, harmonics: int) -> dict[str, np.ndarray]:
        """Fourier amplitudes of the friction loads per unit normal force.

        Parameters
        ----------
        harmonics : int
            Highest mesh harmonic n (-).

        Returns
        -------
        dict of numpy.ndarray of complex, shape (n + 1,)
            For ``force`` (-), ``pitch_moment`` and ``tilt_moment`` (m): c_h with
            q / F_bn = Re(sum_h c_h exp(i h z_A phi)) (`fourier_amplitudes`).

        Raises
        ------
        ModelError
            ``torque``: an unloaded contact has no friction per unit force.
        """
        if self.normal_force <= 0.0:
            raise ModelError("the contact carries no load: no friction ratios", "torque")
        return {key: fourier_amplitudes(getattr(self, key) / self.normal_force, harmonics)
                for key in FRICTION_QUANTITIES}

    def plot(self, axes: Sequence[Axes] | None = None) -> Figure:
        """Friction force and torques over one mesh period (`plot_flank_friction`).

        Parameters
        ----------
        axes : sequence of two matplotlib Axes, optional
            Where to draw (force, torques); a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            Two panels: the force across the line of action, the torques.
        """
        return plot_flank_friction(self, axes)

    def to_arrays(self) -> Arrays:
        """The friction loads over one mesh period with the loss factor.

        Returns
        -------
        Arrays
            ``force`` (N), ``torque_a``, ``torque_b``, ``pitch_moment``,
            ``tilt_moment`` (N m) over ``angle`` (rad); scalars
            ``coefficient``, ``normal_force`` (N), ``loss_factor``, ``efficiency``.
        """
        units = {"force": "N", "torque_a": "N m", "torque_b": "N m", "pitch_moment": "N m",
                 "tilt_moment": "N m"}
        data = {key: (("angle",), np.asarray(getattr(self, key), dtype=float), unit)
                for key, unit in units.items()}
        data.update({"coefficient": ((), np.array(self.coefficient), "-"),
                     "normal_force": ((), np.array(self.normal_force), "N"),
                     "loss_factor": ((), np.array(self.loss_factor), "-"),
                     "efficiency": ((), np.array(self.efficiency), "-")})
        coords = {"angle": ("angle", np.asarray(self.angle, dtype=float), "rad")}
        return Arrays(data, coords, ("coefficient", "normal_force", "loss_factor", "efficiency"))


def flank_friction(pair: GearPair, torque: float, *, friction: MeshFriction | float | None = None,
                   points: int = 360, misalignment: Misalignment | None = None,
                   contact: TransmissionError | None = None) -> FlankFriction:
    """Friction forces and torques of a gear pair over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m) of the contact solution; not used with ``contact``.
    friction : MeshFriction or float, optional
        Friction (or its coefficient mu); default the pair's own `GearPair.friction`.
    points : int, optional
        Samples over the mesh period (-); not used with ``contact``.
    misalignment : Misalignment, optional
        Mesh misalignment of the contact solution (`transmission_error`); not used
        with ``contact``.
    contact : TransmissionError, optional
        The loaded contact of this pair already solved (`transmission_error`), whose
        cell loads are used instead of solving it again.

    Returns
    -------
    FlankFriction
        The friction loads (see the module docstring for the conventions).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    >>> fr = dm.flank_friction(pair, 320.0, friction=0.05, points=60)
    >>> 0.98 < fr.efficiency < 1.0
    True
    """
    check_instance(pair, "pair", GearPair, "a GearPair")
    mu = _coefficient(pair, friction)
    if contact is None:
        contact = transmission_error(pair, torque, points=points, misalignment=misalignment)
    check_instance(contact, "contact", TransmissionError, "a TransmissionError")
    cells = contact_cells(pair, len(contact.axial), len(contact.angle))
    if cells["roll_a"].shape != contact.loads.shape or contact.teeth != pair.gear_a.teeth:
        raise ModelError("the contact solution is not one of this pair", "contact")
    loads, roll = np.asarray(contact.loads, dtype=float), cells["roll_a"]
    path, (r_a, r_b) = contact_path(pair), _base_radii(pair)
    pitch = r_a * math.tan(pair.working_pressure_angle)
    side = np.sign(roll - pitch)
    signed = side * loads
    total = float(contact.force)
    moment = mu * np.sum(loads * np.abs(roll - pitch), axis=(1, 2))
    loss = ((1.0 + r_a / r_b) * float(np.mean(moment))
            / (mu * total * r_a * math.cos(pair.base_helix_angle)) if total > 0.0 else 0.0)
    return FlankFriction(
        np.asarray(contact.angle), mu * signed.sum(axis=(1, 2)),
        -mu * np.sum(signed * roll, axis=(1, 2)),
        mu * np.sum(signed * (path["length"] - roll), axis=(1, 2)), moment,
        mu * np.sum(signed * np.asarray(contact.axial)[None, None, :], axis=(1, 2)),
        pair.gear_a.teeth, mu, total, loss, f"mu = {mu:g} at {contact.torque:g} N m")


def ohlendorf_loss_factor(pair: GearPair) -> float:
    """Ohlendorf's tooth loss factor H_V for an equal load share (ISO/TR 14179-2 eq. (5)).

    Parameters
    ----------
    pair : GearPair
        The pair, transverse contact ratio eps_alpha < 2.

    Returns
    -------
    float
        H_V = pi (u + 1) / (z_A u cos(beta_b)) (1 - eps_alpha + eps_1^2 + eps_2^2) (-).
    """
    eps = pair.transverse_contact_ratio
    if eps >= 2.0:
        raise ModelError(f"Ohlendorf's H_V needs eps_alpha < 2, got {eps:.3f}", "pair")
    e_1, e_2 = (g / pair.base_pitch for g in pair.recess_and_approach)
    u, z_a = pair.ratio, pair.gear_a.teeth
    return (math.pi * (u + 1.0) / (z_a * u * math.cos(pair.base_helix_angle))
            * (1.0 - eps + e_1 ** 2 + e_2 ** 2))


def _coefficient(pair: GearPair, friction: MeshFriction | float | None) -> float:
    """The friction coefficient: given, or the pair's own."""
    if friction is None:
        if pair.friction is None:
            raise ModelError(f"mesh {pair.name} has no friction: give one", "friction")
        friction = pair.friction
    if isinstance(friction, MeshFriction):
        return friction.coefficient
    return MeshFriction(check_real(friction, "friction", unit="-")).coefficient


def _base_radii(pair: GearPair) -> tuple[float, float]:
    return pair.gear_a.base_diameter / 2.0, pair.gear_b.base_diameter / 2.0

