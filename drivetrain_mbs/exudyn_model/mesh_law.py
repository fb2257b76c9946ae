"""The gear-mesh force law used in time integration.

F = k(phi) g + c(phi) g'  with  g = delta - e(phi), while the loaded flank is in
contact (g > 0; a contact only pushes: F >= 0), zero inside the backlash, and
k(phi) (g + b) + c g' <= 0 on the back flank (g < -b). delta is the mesh compression along the line of action (see
`mesh_coefficients`), phi = omega_m t + phi_0 the mesh angle (z_A times the
nominal rotation of gear A), k(phi) = k_0 + Re sum_h k_h exp(i h phi) the
mesh stiffness and e(phi) = Re sum_h e_h exp(i h phi) the static transmission
error, plus the gears' manufacturing deviations as terms periodic in the gear
angles, Re c exp(i n phi / z) for order n of a gear of z teeth (its rotation is
phi / z; `drivetrain_mbs.components.gearing.error_excitation`). With zero backlash
both flanks stay in contact and the law is linear in g.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_int, check_real, check_sequence
from ..components.gearing.error_excitation import error_excitation
from ..components.gearing.gear_pair import GearPair
from ..components.gearing.mesh_damping import mesh_damping
from ..components.gearing.mesh_models import PotentialEnergyStiffness
from ..components.gearing.mesh_stiffness import mesh_stiffness
from ..components.gearing.misalignment import Misalignment
from ..components.gearing.periodic import fourier_amplitudes
from ..components.gearing.transmission_error import transmission_error
from ..gearbox.operating_state import MeshState


@dataclass(frozen=True)
class MeshLaw:
    """Force law of one mesh for time integration.

    Parameters
    ----------
    stiffness : float
        Mean mesh stiffness k_0 along the line of action (N/m).
    mesh_frequency : float
        omega_m = z_A |Omega_A|, rate of the mesh angle (rad/s).
    stiffness_harmonics : sequence of complex, optional
        k_h for h = 1, 2, ... (N/m).
    ste_harmonics : sequence of complex, optional
        e_h for h = 1, 2, ... (m).
    damping : float, optional
        Mesh damping c_0 (N s/m).
    proportional_damping : bool, optional
        If True, c(phi) = c_0 k(phi) / k_0 (damping proportional to the
        time-varying stiffness), else c = c_0.
    backlash : float, optional
        Backlash along the line of action (m); 0 keeps both flanks in contact.
    phase : float, optional
        Mesh angle at t = 0 (rad).
    acceleration : float, optional
        Angular acceleration of the mesh angle (rad/s^2), z_A times that of
        gear A, for speed ramps: phi = phi_0 + omega_m t + acceleration t^2 / 2.
    error_terms : sequence of (int, int, complex), optional
        (z, n, c): the term Re(c exp(i n phi / z)) (m) of a gear with z teeth
        added to e(phi), from its deviations (`ErrorExcitation.terms`).
    """

    stiffness: float
    mesh_frequency: float
    stiffness_harmonics: tuple = ()
    ste_harmonics: tuple = ()
    damping: float = 0.0
    proportional_damping: bool = False
    backlash: float = 0.0
    phase: float = 0.0
    acceleration: float = 0.0
    error_terms: tuple = ()

    def __post_init__(self) -> None:
        check_real(self.stiffness, "stiffness", unit="N/m", minimum=0.0, strict_minimum=True)
        check_real(self.mesh_frequency, "mesh_frequency", unit="rad/s", minimum=0.0)
        check_real(self.damping, "damping", unit="N s/m", minimum=0.0)
        check_real(self.backlash, "backlash", unit="m", minimum=0.0, plausible=(1e-8, 1e-2))
        for key in ("stiffness_harmonics", "ste_harmonics"):
            values = tuple(complex(v) for v in check_sequence(getattr(self, key), key))
            object.__setattr__(self, key, values)
        object.__setattr__(self, "error_terms", _checked_terms(self.error_terms))

    def angle(self, time: ArrayLike) -> float | np.ndarray:
        """Mesh angle phi at a time (rad).

        Parameters
        ----------
        time : float or array_like
            Time (s).

        Returns
        -------
        float or numpy.ndarray
            phi_0 + omega_m t + acceleration t^2 / 2 (rad).
        """
        t = np.asarray(time)
        return self.phase + self.mesh_frequency * t + 0.5 * self.acceleration * t * t

    def stiffness_at(self, angle: ArrayLike) -> float | np.ndarray:
        """Mesh stiffness k(phi) (N/m).

        Parameters
        ----------
        angle : float or array_like
            Mesh angle (rad).

        Returns
        -------
        float or numpy.ndarray
            k_0 + Re sum k_h exp(i h phi) (N/m).
        """
        return self.stiffness + _series(self.stiffness_harmonics, angle)

    def ste_at(self, angle: ArrayLike) -> float | np.ndarray:
        """Static transmission error e(phi) along the line of action (m).

        Parameters
        ----------
        angle : float or array_like
            Mesh angle (rad).

        Returns
        -------
        float or numpy.ndarray
            Re sum e_h exp(i h phi) (m).
        """
        return _series(self.ste_harmonics, angle) + self.error_at(angle)

    def error_at(self, angle: ArrayLike) -> float | np.ndarray:
        """The gears' deviation terms of e(phi) (m).

        Parameters
        ----------
        angle : float or array_like
            Mesh angle (rad).

        Returns
        -------
        float or numpy.ndarray
            Re sum c exp(i n phi / z) over `error_terms` (m).
        """
        phi = np.asarray(angle, dtype=float)
        total = np.zeros_like(phi)
        for z, n, c in self.error_terms:
            total = total + np.real(c * np.exp(1j * n * phi / z))
        return float(total) if total.ndim == 0 else total

    def force(self, time: float, delta: float, delta_rate: float) -> float:
        """Mesh force in plain Python (the reference for the native form) (N).

        Parameters
        ----------
        time : float
            Time (s).
        delta : float
            Mesh compression (m).
        delta_rate : float
            Its rate (m/s).

        Returns
        -------
        float
            Compressive normal force (N).
        """
        phi = float(self.angle(time))
        k = float(self.stiffness_at(phi))
        c = self.damping * (k / self.stiffness if self.proportional_damping else 1.0)
        g = delta - float(self.ste_at(phi))
        if self.backlash == 0.0:
            return k * g + c * delta_rate
        if g > 0.0:
            return max(k * g + c * delta_rate, 0.0)
        if g < -self.backlash:
            return min(k * (g + self.backlash) + c * delta_rate, 0.0)
        return 0.0

    def python_function(self) -> Callable:
        """The law as a plain Python spring-force user function (the reference, slower).

        Returns
        -------
        callable
            ``f(mbs, t, item, deltaL, deltaL_t, stiffness, damping, offset)`` returning
            `force` (N).
        """
        def force(mbs, t, item, delta, delta_t, stiffness, damping, offset):
            return self.force(t, delta, delta_t)
        return force

    def symbolic(self) -> Callable:
        """The same law as an Exudyn symbolic spring-force function.

        Returns
        -------
        callable
            ``f(mbs, t, item, deltaL, deltaL_t, stiffness, damping, offset)`` built
            from ``exudyn.symbolic`` for `CreateSymbolicUserFunction`.
        """
        sym = exu.symbolic
        law = self

        def series(harmonics, phi):
            out = sym.Real(0.0)
            for h, c in enumerate(harmonics, start=1):
                out = out + c.real * sym.cos(h * phi) - c.imag * sym.sin(h * phi)
            return out

        def errors(phi):
            out = sym.Real(0.0)
            for z, n, c in law.error_terms:
                out = out + c.real * sym.cos(n / z * phi) - c.imag * sym.sin(n / z * phi)
            return out

        def force(mbs, t, item, delta, delta_t, stiffness, damping, offset):
            phi = law.phase + law.mesh_frequency * t + 0.5 * law.acceleration * t * t
            k = law.stiffness + series(law.stiffness_harmonics, phi)
            c = law.damping * k / law.stiffness if law.proportional_damping else sym.Real(law.damping)
            g = delta - series(law.ste_harmonics, phi) - errors(phi)
            contact = k * g + c * delta_t
            if law.backlash == 0.0:
                return contact
            back = k * (g + law.backlash) + c * delta_t
            zero = sym.Real(0.0)
            return sym.IfThenElse(g > 0, sym.max(contact, zero),
                                  sym.IfThenElse(g < -law.backlash, sym.min(back, zero), zero))

        return force


def _checked_terms(terms) -> tuple:
    """`MeshLaw.error_terms` as (int, int, complex) with z >= 1 and n >= 1."""
    out = []
    for i, term in enumerate(check_sequence(terms, "error_terms")):
        z, n, c = check_sequence(term, f"error_terms[{i}]")
        out.append((check_int(z, f"error_terms[{i}][0]", minimum=1),
                    check_int(n, f"error_terms[{i}][1]", minimum=1), complex(c)))
    return tuple(out)


def _series(harmonics, angle):
    phi = np.asarray(angle, dtype=float)
    total = np.zeros_like(phi)
    for h, c in enumerate(harmonics, start=1):
        total = total + np.real(c * np.exp(1j * h * phi))
    return float(total) if total.ndim == 0 else total


def mesh_law_for(pair: GearPair, mesh_state: MeshState, harmonics: int = 8, points: int = 180,
                 ste: list | None = None, *,
                 misalignment: Misalignment | None = None) -> MeshLaw:
    """The mesh law of a gear pair at its operating state, from its component models.

    The stiffness is the pair's model (`GearPair.stiffness`) at the static torque
    on gear A: the loaded tangent stiffness k_t(phi) of the potential-energy model
    (whose contact solution also gives the transmission-error excitation
    e = STE - F / k_t, `TransmissionError.excitation`, without its mean, which
    the static deflection carries), or the constant ISO 6336 / table values.
    The damping follows `GearPair.damping` (`mesh_damping`): constant or
    proportional to the mean stiffness -> constant c, proportional to the
    time-varying stiffness -> c_0 k(phi) / k_0. The backlash is the pair's
    `GearPair.backlash` (none: the drive flanks stay in contact). Gears with
    manufacturing deviations (`Gear.errors`) add their terms periodic in the gear
    angles (`gear_error_terms`).

    Parameters
    ----------
    pair : GearPair
        The pair.
    mesh_state : MeshState
        Its static state (torque on gear A, mesh frequency).
    harmonics : int, optional
        Number of mesh harmonics kept in k(phi) and e(phi) (-).
    points : int, optional
        Samples over the mesh period (-).
    ste : list, optional
        If given, the loaded `TransmissionError` computed on the way is appended
        (for reuse by the forced response).
    misalignment : Misalignment, optional
        Mesh misalignment of the loaded contact (potential-energy pairs; the
        ISO 6336 and table stiffness do not depend on it); default aligned.

    Returns
    -------
    MeshLaw
        The law; mesh angle 0 at t = 0 is the instant a tooth pair enters
        contact at gear B's tip (the convention of `mesh_stiffness`).
    """
    torque = abs(mesh_state.torque_a)
    excitation = ()
    if isinstance(pair.stiffness, PotentialEnergyStiffness) and torque > 0.0:
        curve = transmission_error(pair, torque, points=points, misalignment=misalignment)
        if ste is not None:
            ste.append(curve)
        stiffness = curve  # its loaded tangent stiffness: `stiffness` over `angle`
        excitation = tuple(fourier_amplitudes(curve.excitation, harmonics)[1:])
    else:
        stiffness = mesh_stiffness(pair, torque if torque > 0.0 else None, points=points)
    coefficients = fourier_amplitudes(stiffness.stiffness, harmonics)
    k0 = float(coefficients[0].real)
    damping, proportional = 0.0, False
    if pair.damping is not None:
        # the stiffness just computed is the one mesh_damping would compute (the same pair,
        # torque and points): passing it saves a second loaded contact solution
        curve = mesh_damping(pair, torque=torque if torque > 0.0 else None, points=points,
                             stiffness=stiffness)
        damping = curve.mean  # time_varying: c(phi) proportional to k(phi), mean c_0
        proportional = pair.damping.model == "time_varying"
    return MeshLaw(stiffness=k0, mesh_frequency=2 * math.pi * mesh_state.mesh_frequency,
                   stiffness_harmonics=tuple(coefficients[1:]), ste_harmonics=excitation,
                   damping=damping, proportional_damping=proportional,
                   backlash=pair.backlash or 0.0,
                   error_terms=gear_error_terms(pair, torque, harmonics, points, bool(excitation)))


def gear_error_terms(pair: GearPair, torque: float, harmonics: int, points: int = 180,
                     modulated: bool = True) -> tuple:
    """`MeshLaw.error_terms` of the deviations of a pair's gears (none for ideal gears).

    Parameters
    ----------
    pair : GearPair
        The pair.
    torque : float
        Torque on gear A (N m); an unloaded mesh gets no terms (the deviations
        are linearized about the loaded contact).
    harmonics : int
        Mesh harmonics of the law: sidebands around each (-).
    points : int, optional
        Samples per mesh period (-).
    modulated : bool, optional
        Whether the law has e(phi) = STE - F / k_t for the eccentricity to modulate.

    Returns
    -------
    tuple of (int, int, complex)
        `ErrorExcitation.terms`: orders 1 to 3 and 3 sidebands per side of each
        mesh harmonic of each gear with deviations.
    """
    if torque == 0.0 or all(g.errors is None or g.errors.is_zero
                            for g in (pair.gear_a, pair.gear_b)):
        return ()
    excitation = error_excitation(pair, torque, harmonics=harmonics, points=points,
                                  carrier="excitation" if modulated else "none")
    return excitation.terms(harmonics)
