"""Transmission error of a pair's manufacturing deviations, periodic in the gear angles.

All parts are first order in the deviations (micrometres against centimetres) and
add to the pair's loaded transmission error; each is periodic in one gear's
rotation angle theta (in its driving sense, 0 at mesh angle 0), so it is a
series of that gear's rotation orders n:

    e_G(theta) = Re sum_n c_n exp(i n theta).

Sign: e is the displacement excitation of the mesh law, F = k (delta - e)
(`drivetrain_mbs.exudyn_model.mesh_law`): a flank of gear A standing forward
along the line of action by p gives e = -p, one of gear B gives e = +p.

**Pitch deviations.** A flank displaced by F_p,k along the reference circle lies
p_k = F_p,k cos(alpha_t) cos(beta_b) forward along the normal line of action.
Linearized about the loaded contact solution (`transmission_error`), tooth
pairs in contact act as parallel springs k_j, so a gap change d_j of pair j
moves the approach by s_j d_j with the tangent load share
s_j = k_j / sum k = dF_j / dF (from two contact solutions at F (1 +- 5e-4)):

    e(theta) = -+ sum_j s_j(phi) p_(tooth in pair j at theta)

(a flank alone in the single-tooth zone gives -p exactly). This holds while
the deviations do not open a loaded contact (deviation below the deflection).

**Eccentricity.** The toothing's centre is offset by e from the axis of
rotation and turns with the gear, at angle x = theta + phase from the direction
towards the mate. In the frame of the centre line (e_c from A to B, e_t the
direction of A's pitch-point motion) the offset of A is
d_A = e (cos x e_c + sin x e_t), of B d_B = e (-cos x e_c + sin x e_t). It
acts three ways, each first order in e / a:

1. the flank moves along the normal line of action
   n = cos(beta_b) (cos(alpha_w) e_t + sin(alpha_w) e_c): e = -n.d_A + n.d_B,
   the once-per-revolution part, c_1 = i e cos(beta_b) exp(i (phase + alpha_w))
   for A and -i e cos(beta_b) exp(i (phase - alpha_w)) for B;
2. the centre line turns by psi = (d_B - d_A).e_t / a, which shifts gear A's
   teeth against the contact zone (fixed to the centre line) by -psi;
3. the centre distance changes by Delta a = (d_B - d_A).e_c: the working
   pressure angle and the start of the path of contact move, so the mesh
   harmonics E_h of the transmission error change by dE_h/da Delta a (two
   contact solutions at a +- `CENTER_STEP`) and the contact zone moves against
   gear A's teeth by phi_0' Delta a, phi_0' = 1 / (r_bA sin(alpha_w))
   - cot(alpha_w) / a (from s_A = a sin(alpha_w) - sqrt(r_aB^2 - r_bB^2) and the
   tangent point T_A at -alpha_w from the centre line).

With the harmonics e(phi) = Re sum_h E_h exp(i h z_A phi) of the mesh angle the
modulated excitation is Re sum_h [E_h + Delta E_h(theta)] exp(i h z_A phi),

    Delta E_h = A_h Delta a - i h z_A E_h psi,  A_h = dE_h/da - i h z_A phi_0' E_h,

an amplitude and phase modulation once per revolution. Writing cos x and sin x
as exponentials (the first-order terms of the Jacobi-Anger expansion of a
modulated carrier: R. B. Randall, "A new method of modeling gear faults",
J. Mech. Des. 104 (1982) 259-267; R. B. Randall, Vibration-based Condition
Monitoring, Wiley 2011, on the modulation sidebands of gear signals) gives
sidebands at the orders h z +- 1 of the eccentric gear (z its teeth):

    A: c_(h z_A +- 1) = -(e / 2) exp(+-i phase) (A_h -+ h z_A E_h / a)
    B: c_(h z_B +- 1) = -(e / 2) exp(+-i phase) (A_h +- h z_A E_h / a)

The higher terms are of order (h z_A e / a)^2 and (h z_A phi_0' e)^2 relative
(2.5e-4 at h = 1 and 1e-3 at h = 2 for the EV's G1 at 10 um). Not included: the
modulation of the mesh stiffness k(phi) by the same shifts (a parametric effect
of the time-domain law) and the coupling of several meshes of one gear (each mesh
uses its own centre line for the phase).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from drivetrain_base.validation import check_choice, check_instance, check_int, check_real
from ...errors import ModelError
from ...plotting.error_plots import plot_error_orders
from ...results import Arrays, Tabulated
from .gear_errors import GearErrors
from .gear_pair import CENTER_DISTANCE_TOLERANCE, GearPair
from .mesh_contact import contact_cells, contact_path
from .mesh_models import PotentialEnergyStiffness
from .periodic import fourier_amplitudes
from .transmission_error import TransmissionError, transmission_error

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes

ErrorCarrier = Literal["ste", "excitation", "none"]
"""Mesh harmonics the eccentricity modulates: the STE's (frequency domain), those of
e = STE - F / k_t (the time-domain law with k(phi)), or none (a law without STE)."""

CENTER_STEP = 4e-6
"""Step of the centre distance for dE_h/da (m), inside `CENTER_DISTANCE_TOLERANCE`."""

LOAD_STEP = 5e-4
"""Relative step of the mesh force for the tangent load shares (-)."""


@dataclass(frozen=True, eq=False)
class ErrorExcitation(Tabulated):
    """Transmission error of both gears' deviations as rotation-order series.

    Attributes
    ----------
    names : tuple of str
        (gear A, gear B) names.
    teeth : tuple of int
        (z_A, z_B) (-).
    orders : tuple of numpy.ndarray
        Complex c_n of gear A's and of gear B's rotation orders n = 0, 1, ...
        (index = order) (m); zeros for a gear without deviations.
    carriers : numpy.ndarray
        Mesh harmonics E_1..E_H the eccentricity modulates (m).
    carrier_slopes : numpy.ndarray
        dE_h / da (m/m).
    entry_slope : float
        phi_0' = d(contact-zone position against gear A's teeth)/da (rad/m).
    center_distance : float
        Working centre distance a (m).
    """

    names: tuple
    teeth: tuple
    orders: tuple
    carriers: np.ndarray
    carrier_slopes: np.ndarray
    entry_slope: float
    center_distance: float

    def coefficient(self, gear: Literal["a", "b"], order: int) -> complex:
        """c_n of one gear's order (0 beyond the stored orders) (m).

        Parameters
        ----------
        gear : {"a", "b"}
            Which gear of the pair.
        order : int
            Rotation order n >= 0 (-).

        Returns
        -------
        complex
            The coefficient (m).
        """
        c = self.orders[0 if check_choice(gear, "gear", ("a", "b")) == "a" else 1]
        return complex(c[order]) if 0 <= order < len(c) else 0j

    def selected_orders(self, gear: Literal["a", "b"], harmonics: int, *, low: int = 3,
                        sidebands: int = 3) -> list[int]:
        """Orders kept as excitation: 1..low and h z +- 1..sidebands for h <= harmonics.

        Parameters
        ----------
        gear : {"a", "b"}
            Which gear.
        harmonics : int
            Mesh harmonics H (-).
        low : int, optional
            Lowest orders kept (-).
        sidebands : int, optional
            Sidebands kept on each side of every mesh harmonic (-).

        Returns
        -------
        list of int
            Ascending orders of that gear with a nonzero coefficient.
        """
        z = self.teeth[0 if gear == "a" else 1]
        wanted = set(range(1, low + 1)) | {h * z + s for h in range(1, harmonics + 1)
                                           for s in range(-sidebands, sidebands + 1) if s}
        return sorted(n for n in wanted if n > 0 and self.coefficient(gear, n) != 0j)

    def terms(self, harmonics: int, *, low: int = 3, sidebands: int = 3) -> tuple:
        """(teeth, order, coefficient) of the selected orders of both gears.

        Parameters
        ----------
        harmonics : int
            Mesh harmonics H (-).
        low : int, optional
            Lowest orders kept (-).
        sidebands : int, optional
            Sidebands per side of each mesh harmonic (-).

        Returns
        -------
        tuple of (int, int, complex)
            The term Re(c exp(i n phi / z)) of the mesh angle phi, z the gear's
            teeth (`MeshLaw.error_terms`).
        """
        return tuple((self.teeth[i], n, self.coefficient(g, n)) for i, g in enumerate("ab")
                     for n in self.selected_orders(g, harmonics, low=low, sidebands=sidebands))

    def plot(self, ax: Axes | None = None) -> Axes:
        """Amplitudes over each gear's rotation orders (`plot_error_orders`).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.axes.Axes
            The axes.
        """
        return plot_error_orders(dict(zip(self.names, self.orders)), ax)

    def to_arrays(self) -> Arrays:
        """Coefficients by gear and order, the excitation over one revolution of gear A.

        Returns
        -------
        Arrays
            ``amplitude`` and ``phase`` of c_n over ``gear`` x ``order`` (m, rad; the
            orders up to the longer series, zeros beyond a gear's own), the excitation
            over ``angle`` (1024 samples of gear A's revolution, gear B turning with it)
            (m); table: ``once_per_revolution`` |c_1| per gear (m) and the
            ``peak_to_peak`` of that excitation (m).
        """
        size = max(len(c) for c in self.orders)
        c = np.array([np.pad(o, (0, size - len(o))) for o in self.orders])
        angle = 2.0 * math.pi * np.arange(1024) / 1024
        value = self.at(angle)
        data = {"amplitude": (("gear", "order"), np.abs(c), "m"),
                "phase": (("gear", "order"), np.angle(c), "rad"),
                "excitation": (("angle",), value, "m"),
                "once_per_revolution": (("gear",), np.abs(c[:, 1]), "m"),
                "peak_to_peak": ((), np.array(np.ptp(value)), "m")}
        coords = {"gear": ("gear", np.array(self.names, dtype=str), "-"),
                  "order": ("order", np.arange(size), "-"),
                  "angle": ("angle", angle, "rad")}
        return Arrays(data, coords, ("once_per_revolution", "peak_to_peak"))

    def at(self, angle_a: np.ndarray) -> np.ndarray:
        """The excitation of all stored orders at rotation angles of gear A (m).

        Parameters
        ----------
        angle_a : array_like
            Gear A's rotation (rad); gear B turns by z_A / z_B of it.

        Returns
        -------
        numpy.ndarray
            e_A(theta_A) + e_B(theta_B) (m).
        """
        theta = np.asarray(angle_a, dtype=float)
        out = np.zeros_like(theta)
        for c, scale in zip(self.orders, (1.0, self.teeth[0] / self.teeth[1])):
            n = np.arange(len(c))
            out = out + np.real(np.exp(1j * np.multiply.outer(theta * scale, n)) @ c)
        return out


def error_excitation(pair: GearPair, torque: float, *, harmonics: int = 2,
                     carrier: ErrorCarrier = "ste", points: int = 180,
                     model: PotentialEnergyStiffness | None = None) -> ErrorExcitation:
    """Transmission error of the deviations of a pair's gears (`GearErrors`).

    Parameters
    ----------
    pair : GearPair
        The pair; its gears' ``errors``.
    torque : float
        Torque on gear A (N m), nonzero: the contact solution the deviations
        are linearized about.
    harmonics : int, optional
        Mesh harmonics H whose eccentricity sidebands are computed (-).
    carrier : {"ste", "excitation", "none"}, optional
        The mesh harmonics modulated (`ErrorCarrier`).
    points : int, optional
        Samples per mesh period (-).
    model : PotentialEnergyStiffness, optional
        Tooth compliance model; default the pair's, else the default model.

    Returns
    -------
    ErrorExcitation
        The orders of both gears, up to (H + 1) z of each (all orders of the
        sampled revolution with pitch deviations).
    """
    check_instance(pair, "pair", GearPair, "a GearPair")
    torque = check_real(torque, "torque", unit="N m")
    if torque == 0.0:
        raise ModelError("the deviations are linearized about a loaded contact: give a "
                         "nonzero torque", "torque")
    harmonics = check_int(harmonics, "harmonics", minimum=1, maximum=20)
    carrier = check_choice(carrier, "carrier", ("ste", "excitation", "none"))
    points = check_int(points, "points", minimum=8, maximum=100_000)
    if model is None:
        model = (pair.stiffness if isinstance(pair.stiffness, PotentialEnergyStiffness)
                 else PotentialEnergyStiffness())
    errors = [g.errors or GearErrors() for g in (pair.gear_a, pair.gear_b)]
    shares = (_tangent_shares(pair, abs(torque), points, model)
              if any(e.has_pitch for e in errors) else None)
    carriers, slopes = _carriers(pair, abs(torque), harmonics, carrier, points, model,
                                 any(e.eccentricity for e in errors))
    entry = _entry_slope(pair)
    orders = tuple(_gear_orders(pair, side, errors[side], shares, carriers, slopes, entry)
                   for side in (0, 1))
    return ErrorExcitation((pair.gear_a.name, pair.gear_b.name),
                           (pair.gear_a.teeth, pair.gear_b.teeth), orders, carriers, slopes,
                           entry, pair.working_center_distance)


def _tangent_shares(pair, torque, points, model) -> tuple[np.ndarray, np.ndarray]:
    """dF_j/dF of every tooth pair column over one mesh period (P, K) and the columns'
    pair indices k (tooth pair k touches at s_A + r_bA phi + k p_bt, `mesh_contact`)."""
    low, high = (transmission_error(pair, torque * (1.0 + s * LOAD_STEP), points=points,
                                    model=model) for s in (-1.0, 1.0))
    shares = (high.loads - low.loads).sum(axis=2) / (high.force - low.force)
    return shares, _pair_indices(pair, model, points)


def _pair_indices(pair: GearPair, model: PotentialEnergyStiffness, points: int) -> np.ndarray:
    """Pair index k of every column of the contact cells, from their roll lengths at phi = 0
    in the middle slice: an inactive cell keeps s_A + k p_bt + stagger, an active one lies
    within half the slice's contact-line spread of it (less than half a pitch)."""
    cells = contact_cells(pair, model.slices, points)
    j = len(cells["axial"]) // 2
    stagger = pair.gear_a.helix_sign * math.tan(pair.base_helix_angle) * cells["axial"][j]
    roll = cells["roll_a"][0, :, j] - contact_path(pair)["start"] - stagger
    return np.rint(roll / pair.base_pitch).astype(int)


def _carriers(pair, torque, harmonics, carrier, points, model, needed):
    """E_h and dE_h/da of the modulated mesh harmonics (zeros when not needed)."""
    zero = np.zeros(harmonics, dtype=complex)
    if not needed or carrier == "none":
        return zero, zero.copy()
    a0 = pair.working_center_distance
    steps = _center_steps(pair)
    values = [_harmonics(dataclasses.replace(pair, center_distance=a0 + s), torque,
                         harmonics, carrier, points, model) for s in steps]
    centre = _harmonics(pair, torque, harmonics, carrier, points, model)
    return centre, (values[1] - values[0]) / (steps[1] - steps[0])


def _center_steps(pair: GearPair) -> tuple[float, float]:
    """(-h, +h) about the working centre distance, moved one-sided where a given centre
    distance already sits near the tolerance of `GearPair`."""
    given = pair.working_center_distance - pair.center_distance_from_shifts
    room = CENTER_DISTANCE_TOLERANCE - CENTER_STEP
    low = -CENTER_STEP if given > -room else 0.0
    high = CENTER_STEP if given < room else 0.0
    return low, high


def _harmonics(pair, torque, harmonics, carrier, points, model) -> np.ndarray:
    curve = transmission_error(pair, torque, points=points, model=model)
    samples = curve.value if carrier == "ste" else curve.excitation
    return fourier_amplitudes(samples, harmonics)[1:]


def _entry_slope(pair: GearPair) -> float:
    """phi_0' = 1 / (r_bA sin(alpha_w)) - cot(alpha_w) / a (rad of gear A per m)."""
    alpha, a = pair.working_pressure_angle, pair.working_center_distance
    return 1.0 / (pair.gear_a.base_diameter / 2.0 * math.sin(alpha)) - 1.0 / (math.tan(alpha) * a)


def _gear_orders(pair, side, errors, shares, carriers, slopes, entry) -> np.ndarray:
    """c_n of one gear, n = 0 .. (H + 1) z, or all orders of its sampled revolution with
    pitch deviations (their series then reproduces the samples exactly) (m)."""
    z = (pair.gear_a, pair.gear_b)[side].teeth
    out = np.zeros((len(carriers) + 1) * z + 1, dtype=complex)
    if errors.has_pitch:
        pitch = _pitch_orders(pair, side, errors, shares)
        out = np.concatenate([out, np.zeros(max(len(pitch) - len(out), 0), dtype=complex)])
        out[:len(pitch)] += pitch
    if errors.eccentricity:
        _add_eccentricity(out, pair, side, errors, carriers, slopes, entry)
    return out


def _pitch_orders(pair, side, errors, shares) -> np.ndarray:
    """Orders of -+ sum_j s_j p_(tooth of pair j) sampled over one revolution of the gear."""
    gear = (pair.gear_a, pair.gear_b)[side]
    z = gear.teeth
    p = errors.cumulative(z) * math.cos(gear.transverse_pressure_angle) * math.cos(
        pair.base_helix_angle)
    share, k = shares
    steps = np.arange(z)
    tooth = np.mod(steps[:, None] - k[None, :], z)             # (mesh period m, column)
    e = (-1.0 if side == 0 else 1.0) * np.einsum("pk,mk->mp", share, p[tooth])
    return fourier_amplitudes(e.ravel(), e.size // 2)


def _add_eccentricity(out, pair, side, errors, carriers, slopes, entry) -> None:
    """The closed-form first-order terms of the module text, added to ``out``."""
    e, phase = errors.eccentricity, errors.eccentricity_phase
    alpha, beta_b = pair.working_pressure_angle, pair.base_helix_angle
    z_a, z = pair.gear_a.teeth, (pair.gear_a, pair.gear_b)[side].teeth
    a = pair.working_center_distance
    sign = 1.0 if side == 0 else -1.0
    out[1] += sign * 1j * e * math.cos(beta_b) * np.exp(1j * (phase + sign * alpha))
    for h, (c, slope) in enumerate(zip(carriers, slopes), start=1):
        am = slope - 1j * h * z_a * entry * c
        pm = h * z_a * c / a
        out[h * z + 1] += -0.5 * e * np.exp(1j * phase) * (am - sign * pm)
        out[h * z - 1] += -0.5 * e * np.exp(-1j * phase) * (am + sign * pm)
