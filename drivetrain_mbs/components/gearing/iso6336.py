"""Tooth stiffness after ISO 6336-1:2006, method B (clause 9.3).

Clause 9.3.1 gives the single stiffness c' of one tooth pair,

    c' = c'_th C_M C_R C_B cos(beta) (E / E_st),

with the theoretical single stiffness c'_th = 1 / q' of a polynomial in the
virtual numbers of teeth and the profile shifts (Table 8 coefficients), the
theoretical correction factor C_M = 0.8, the gear blank factor C_R and the
basic rack factor C_B; for a line load F_t K_A / b below 100 N/mm it is
multiplied by (F_t K_A / b / 100 N/mm)^0.25. Clause 9.3.2 gives the mean
mesh stiffness c_gamma_alpha = c' (0.75 eps_alpha + 0.25) and
c_gamma_beta = 0.85 c_gamma_alpha.

ISO works in N/(mm um); everything here is SI, N/m per m of face width
(N/m^2): 1 N/(mm um) = 1e9 N/m^2. Subscript 1 is the pinion, the gear with
fewer teeth (gear A if both have the same number).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_instance, check_real
from ...plotting import plot_iso6336
from ...results import Arrays, FieldsFile, Tabulated
from .gear_pair import GearPair

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

N_PER_MM_UM = 1e9
"""1 N/(mm um) in SI units (N/m per m of face width)."""
E_STEEL = 206e9
"""Young's modulus E_st of steel on which ISO 6336-1 bases c' (Pa)."""
C_M = 0.8
"""Theoretical correction factor C_M of ISO 6336-1, clause 9.3.1 (-)."""
Q_COEFFICIENTS = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188,
                  0.00529, 0.00182)
"""C1..C9 of ISO 6336-1:2006 Table 8 for q' in mm um / N."""


def flexibility_q(zn1: float, zn2: float, x1: float, x2: float) -> float:
    """Minimum flexibility q' of a tooth pair, ISO 6336-1 clause 9.3.1 (mm um/N).

    q' = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2
    + C8 x1^2 + C9 x2^2 with the Table 8 coefficients `Q_COEFFICIENTS`.

    Parameters
    ----------
    zn1 : float
        Virtual number of teeth of the pinion (-).
    zn2 : float
        Virtual number of teeth of the wheel (-); ``math.inf`` for a rack.
    x1 : float
        Profile shift coefficient of the pinion (-).
    x2 : float
        Profile shift coefficient of the wheel (-).

    Returns
    -------
    float
        q' (mm um/N); c'_th = 1 / q' in N/(mm um).

    Examples
    --------
    >>> round(1.0 / flexibility_q(math.inf, math.inf, 0.0, 0.0), 3)  # rack with rack
    21.173
    """
    c1, c2, c3, c4, c5, c6, c7, c8, c9 = Q_COEFFICIENTS
    return (c1 + c2 / zn1 + c3 / zn2 + c4 * x1 + c5 * x1 / zn1 + c6 * x2 + c7 * x2 / zn2
            + c8 * x1 ** 2 + c9 * x2 ** 2)


def gear_blank_factor(web_ratio: float | None = None, rim_ratio: float = 5.0) -> float:
    """Gear blank factor C_R of ISO 6336-1 clause 9.3.1 (-).

    Solid disk gears have C_R = 1. For a webbed blank,
    C_R = 1 + ln(b_s / b) / (5 exp(s_R / (5 m_n))), with b_s / b taken within
    0.2..1.2 and s_R / m_n at least 1, as the standard prescribes.

    Parameters
    ----------
    web_ratio : float or None, optional
        Web thickness over face width b_s / b (-); None for a solid disk.
    rim_ratio : float, optional
        Rim thickness over normal module s_R / m_n (-).

    Returns
    -------
    float
        C_R (-).

    Examples
    --------
    >>> round(gear_blank_factor(0.25, 5.0), 4)
    0.898
    """
    if web_ratio is None:
        return 1.0
    ratio = min(max(web_ratio, 0.2), 1.2)
    rim = max(rim_ratio, 1.0)
    return 1.0 + math.log(ratio) / (5.0 * math.exp(rim / 5.0))


def basic_rack_factor(dedendum_coefficient: float, pressure_angle: float) -> float:
    """Basic rack factor C_B of one gear, ISO 6336-1 clause 9.3.1 (-).

    C_B = [1 + 0.5 (1.2 - h_fP / m_n)] [1 - 0.02 (20 deg - alpha_n)], alpha_n
    in degrees; a pair uses the mean of its two gears' factors.

    Parameters
    ----------
    dedendum_coefficient : float
        Basic rack dedendum h_fP / m_n (-).
    pressure_angle : float
        Normal pressure angle alpha_n (rad).

    Returns
    -------
    float
        C_B (-).

    Examples
    --------
    >>> round(basic_rack_factor(1.25, math.radians(20.0)), 4)
    0.975
    """
    return ((1.0 + 0.5 * (1.2 - dedendum_coefficient))
            * (1.0 - 0.02 * (20.0 - math.degrees(pressure_angle))))


@dataclass(frozen=True)
class ISO6336Result(Tabulated, FieldsFile):
    """Tooth stiffness values of a gear pair after ISO 6336-1 method B.

    All stiffnesses are per unit face width, SI (N/m per m; 1 N/(mm um) = 1e9).

    Attributes
    ----------
    single : float
        Single stiffness c' of one tooth pair (N/m^2).
    mesh : float
        Mean mesh stiffness c_gamma_alpha (N/m^2).
    c_gamma_beta : float
        Mesh stiffness for the face load factor, c_gamma_beta = 0.85 c_gamma_alpha (N/m^2).
    theoretical_single : float
        Theoretical single stiffness c'_th = 1 / q' (N/m^2).
    c_m : float
        Theoretical correction factor C_M (-).
    c_r : float
        Gear blank factor C_R (-).
    c_b : float
        Basic rack factor C_B, mean of both gears (-).
    cos_beta : float
        cos of the reference helix angle (-).
    material_factor : float
        E / E_st with E = 2 E_1 E_2 / (E_1 + E_2) (-).
    load_correction : float
        (F_t K_A / b / 100 N/mm)^0.25 below 100 N/mm, else 1 (-).
    line_load : float or None
        F_t K_A / b (N/m), None when no torque was given.
    transverse_contact_ratio : float
        eps_alpha used for c_gamma_alpha (-).
    face_width : float
        Common face width b (m).
    virtual_teeth : tuple of float
        (z_n1, z_n2) of the pinion and the wheel (-).
    profile_shifts : tuple of float
        (x1, x2) of the pinion and the wheel (-).
    pinion : str
        Name of the gear taken as the pinion (index 1).
    notes : tuple of str
        Conditions of the standard that the pair does not meet.
    """

    single: float
    mesh: float
    c_gamma_beta: float
    theoretical_single: float
    c_m: float
    c_r: float
    c_b: float
    cos_beta: float
    material_factor: float
    load_correction: float
    line_load: float | None
    transverse_contact_ratio: float
    face_width: float
    virtual_teeth: tuple[float, float]
    profile_shifts: tuple[float, float]
    pinion: str
    notes: tuple[str, ...] = ()

    @property
    def mesh_stiffness(self) -> float:
        """Mean mesh stiffness of the whole face, c_gamma_alpha b (N/m)."""
        return self.mesh * self.face_width

    @property
    def single_stiffness(self) -> float:
        """Single stiffness of the whole face, c' b (N/m)."""
        return self.single * self.face_width

    def to_arrays(self) -> Arrays:
        """The stiffness values and factors of the method.

        Returns
        -------
        Arrays
            Scalars: ``single``, ``mesh``, ``c_gamma_beta``, ``theoretical_single``
            (N/m^2), ``single_stiffness``, ``mesh_stiffness`` (N/m), the factors
            ``c_m``, ``c_r``, ``c_b``, ``cos_beta``, ``material_factor``,
            ``load_correction`` and ``transverse_contact_ratio`` (-), ``face_width`` (m).
        """
        per_width = ("single", "mesh", "c_gamma_beta", "theoretical_single")
        factors = ("c_m", "c_r", "c_b", "cos_beta", "material_factor", "load_correction",
                   "transverse_contact_ratio")
        data = {n: ((), np.array(getattr(self, n)), "N/m^2") for n in per_width}
        data.update({n: ((), np.array(getattr(self, n)), "N/m")
                     for n in ("single_stiffness", "mesh_stiffness")})
        data.update({n: ((), np.array(getattr(self, n)), "-") for n in factors})
        data["face_width"] = ((), np.array(self.face_width), "m")
        return Arrays(data, {}, tuple(data))

    def plot(self, ax: Axes | None = None) -> Figure:
        """Bar chart of the single and mesh stiffness per face width (ISO 6336-1 c', c_gamma).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_iso6336(self, ax)


def iso6336_stiffness(pair: GearPair, torque: float | None = None,
                      application_factor: float = 1.0, web_ratio: float | None = None,
                      rim_ratio: float = 5.0) -> ISO6336Result:
    """Single and mesh stiffness of a gear pair by ISO 6336-1:2006 method B.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    torque : float, optional
        Torque on gear A (N m), for the line load F_t K_A / b and the
        low-load correction; None assumes at least 100 N/mm (no correction).
    application_factor : float, optional
        Application factor K_A (-).
    web_ratio : float or None, optional
        Web thickness over face width b_s / b of the gear blanks for C_R (-);
        None (default) for solid disk gears (C_R = 1).
    rim_ratio : float, optional
        s_R / m_n of the gear blank for C_R (-).

    Returns
    -------
    ISO6336Result
        c', c_gamma_alpha, c_gamma_beta and every factor.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> iso = dm.iso6336_stiffness(dm.examples.ev_two_stage().meshes["G3-G4"])
    >>> round(iso.single / 1e9, 3), round(iso.mesh / 1e9, 3)  # N/(mm um)
    (11.086, 20.266)
    """
    check_instance(pair, "pair", GearPair, "a GearPair")
    k_a = check_real(application_factor, "application_factor", unit="-", minimum=1.0,
                     maximum=10.0)
    web = (None if web_ratio is None else
           check_real(web_ratio, "web_ratio", unit="-", minimum=0.0, strict_minimum=True))
    rim = check_real(rim_ratio, "rim_ratio", unit="-", minimum=0.0, strict_minimum=True)
    p1, p2 = ((pair.gear_a, pair.gear_b) if pair.gear_a.teeth <= pair.gear_b.teeth
              else (pair.gear_b, pair.gear_a))
    zn = (p1.virtual_teeth, p2.virtual_teeth)
    x = (p1.profile_shift, p2.profile_shift)
    c_th = N_PER_MM_UM / flexibility_q(zn[0], zn[1], x[0], x[1])
    c_r = gear_blank_factor(web, rim)
    c_b = 0.5 * (basic_rack_factor(p1.dedendum_coefficient, p1.pressure_angle)
                 + basic_rack_factor(p2.dedendum_coefficient, p2.pressure_angle))
    e1, e2 = p1.material.youngs_modulus, p2.material.youngs_modulus
    material = 2.0 * e1 * e2 / (e1 + e2) / E_STEEL
    cos_beta = math.cos(p1.helix_angle)
    line_load, correction = _load_correction(pair, torque, k_a)
    single = c_th * C_M * c_r * c_b * cos_beta * material * correction
    eps = pair.transverse_contact_ratio
    mesh = single * (0.75 * eps + 0.25)
    return ISO6336Result(single=single, mesh=mesh, c_gamma_beta=0.85 * mesh,
                         theoretical_single=c_th, c_m=C_M, c_r=c_r, c_b=c_b,
                         cos_beta=cos_beta, material_factor=material,
                         load_correction=correction, line_load=line_load,
                         transverse_contact_ratio=eps, face_width=pair.face_width,
                         virtual_teeth=zn, profile_shifts=x, pinion=p1.name,
                         notes=_notes(x, eps, p1.helix_angle))


def _load_correction(pair, torque, k_a) -> tuple[float | None, float]:
    """Line load F_t K_A / b (N/m) and the factor (w / 100 N/mm)^0.25 below 100 N/mm."""
    if torque is None:
        return None, 1.0
    t = check_real(torque, "torque", unit="N m")
    line_load = abs(t) / (pair.gear_a.reference_diameter / 2.0) * k_a / pair.face_width
    limit = 100.0e3  # 100 N/mm in N/m
    return line_load, (line_load / limit) ** 0.25 if line_load < limit else 1.0


def _notes(x: tuple[float, float], eps: float, beta: float) -> tuple[str, ...]:
    notes = []
    if not -0.5 <= x[0] + x[1] <= 2.0:
        notes.append(f"x1 + x2 = {x[0] + x[1]:.3f} is outside the range -0.5..2.0 of the "
                     "q' polynomial")
    if x[0] < x[1]:
        notes.append("x1 < x2: the q' polynomial was fitted for x1 >= x2")
    if eps < 1.2:
        notes.append(f"eps_alpha = {eps:.3f} < 1.2: c_gamma_alpha may be too high")
    if beta > math.radians(45.0):
        notes.append("helix angle above 45 deg")
    return tuple(notes)
