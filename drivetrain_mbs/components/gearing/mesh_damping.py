"""Viscous gear-mesh damping: constant, or from a damping ratio (the damping article's eq. 2).

The damping article defines three mesh damping models, "constant",
"proportional to average meshing stiffness" and "proportional to nonlinear
meshing stiffness", the ratio-based coefficient from its eq. 2,

    C = 2 xi sqrt(k m_e),   m_e = 1 / (r_bA^2 / J_A + r_bB^2 / J_B)
      = J_A J_B / (J_A r_bB^2 + J_B r_bA^2),

xi the damping ratio, k the mesh stiffness, J the mass moments of inertia
and r_b the base radii of the two gears. (The equation as printed in the
article, 2 xi k sqrt(J_p J_g / (1/(J_p r_p^2) + 1/(J_g r_g^2))), is not
dimensionally consistent; the form above is the one it describes and the one
the housing-coupling paper uses with its own ratio: critical damping of the
mesh spring on the equivalent mass of the two gears along the line of action.)

- ``constant``: c(phi) = C_0, a coefficient in N s/m.
- ``proportional``: c = 2 xi sqrt(k_m m_e), k_m the mean mesh stiffness.
- ``time_varying``: c(phi) = (2 xi sqrt(m_e / k_m)) k(phi), proportional to the
  time-varying stiffness with the factor that gives eq. 2 at the mean stiffness,
  so that its mean equals the ``proportional`` coefficient. The variation acts
  in time integration only: the frequency-domain analyses (linear,
  time-invariant) use the mean, the same coefficient as ``proportional``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from drivetrain_base.validation import check_instance, check_int
from ...errors import ModelError
from .gear_pair import GearPair
from .mesh_models import MeshDamping
from .mesh_stiffness import MeshStiffness, mesh_stiffness
from .periodic import PeriodicCurve
from .transmission_error import TransmissionError

def equivalent_mass(pair: GearPair, inertia_a: float | None = None,
                    inertia_b: float | None = None) -> float:
    """Equivalent mass of a gear pair along the line of action (kg).

    Parameters
    ----------
    pair : GearPair
        The pair.
    inertia_a : float, optional
        Polar inertia J_A of gear A (kg m^2); default its blank's.
    inertia_b : float, optional
        Polar inertia J_B of gear B (kg m^2); default its blank's.

    Returns
    -------
    float
        m_e = 1 / (r_bA^2 / J_A + r_bB^2 / J_B) (kg).
    """
    j_a = pair.gear_a.blank_mass_properties()[1] if inertia_a is None else inertia_a
    j_b = pair.gear_b.blank_mass_properties()[1] if inertia_b is None else inertia_b
    r_a, r_b = pair.gear_a.base_diameter / 2.0, pair.gear_b.base_diameter / 2.0
    return 1.0 / (r_a ** 2 / j_a + r_b ** 2 / j_b)


def ratio_damping(damping_ratio: float, stiffness: float, mass: float) -> float:
    """The damping article's eq. 2, C = 2 xi sqrt(k m_e) (N s/m).

    Parameters
    ----------
    damping_ratio : float
        Damping ratio xi (-).
    stiffness : float
        Mesh stiffness k (N/m).
    mass : float
        Equivalent mass m_e (kg).

    Returns
    -------
    float
        Damping coefficient (N s/m).

    Examples
    --------
    >>> round(ratio_damping(0.05, 5e8, 1.0 / 1.8), 1)
    1666.7
    """
    return 2.0 * damping_ratio * float(np.sqrt(stiffness * mass))


@dataclass(frozen=True, eq=False)
class MeshDampingCurve(PeriodicCurve):
    """Mesh damping over one mesh period.

    Attributes
    ----------
    angle : numpy.ndarray
        Rotation angle of gear A over one mesh period (rad).
    damping : numpy.ndarray
        Damping coefficient along the line of action (N s/m).
    teeth : int
        Number of teeth z_A of gear A (-).
    model : str
        The damping model.
    damping_ratio : float
        xi of the ratio-based models, 0 for ``constant`` (-).
    equivalent_mass : float
        m_e of eq. 2 (kg).
    mean_stiffness : float
        Mean mesh stiffness k_m used by the ratio-based models (N/m).
    label : str
        Legend text.
    """

    angle: np.ndarray
    damping: np.ndarray
    teeth: int
    model: str
    damping_ratio: float
    equivalent_mass: float
    mean_stiffness: float
    label: str = ""
    _quantity = "damping"
    _unit = "N s/m"


def mesh_damping(pair: GearPair, model: MeshDamping | str | None = None, *,
                 coefficient: float | None = None, damping_ratio: float | None = None,
                 inertia_a: float | None = None, inertia_b: float | None = None,
                 torque: float | None = None, points: int = 360,
                 stiffness: MeshStiffness | TransmissionError | None = None
                 ) -> MeshDampingCurve:
    """Mesh damping of a gear pair over one mesh period.

    Parameters
    ----------
    pair : GearPair
        The pair.
    model : str or MeshDamping or None, optional
        ``"constant"``, ``"proportional"`` or ``"time_varying"``, a
        `MeshDamping`, or None for the pair's own ``damping``.
    coefficient : float, optional
        Coefficient of the constant model (N s/m).
    damping_ratio : float, optional
        Damping ratio xi of the ratio-based models (-).
    inertia_a : float, optional
        Polar inertia of gear A (kg m^2); default its blank's.
    inertia_b : float, optional
        Polar inertia of gear B (kg m^2); default its blank's.
    torque : float, optional
        Torque on gear A for the mesh stiffness (N m), see `mesh_stiffness`;
        not used with ``stiffness``.
    points : int, optional
        Samples over the mesh period (-) of the constant model and of the
        computed stiffness; a given ``stiffness`` keeps its own samples.
    stiffness : MeshStiffness or TransmissionError, optional
        A curve whose ``stiffness`` (N/m) over ``angle`` (rad) is used instead
        of computing ``mesh_stiffness(pair, torque, points)``, e.g. the loaded
        tangent stiffness of a `transmission_error` already solved for the
        same torque (which saves solving the loaded contact again).

    Returns
    -------
    MeshDampingCurve
        c(phi) (N s/m).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> pair = dm.examples.ev_two_stage().meshes["G1-G2"]
    >>> dm.mesh_damping(pair, "constant", coefficient=1000.0).mean
    1000.0
    """
    spec = _spec(pair, model, coefficient, damping_ratio, inertia_a, inertia_b)
    points = check_int(points, "points", minimum=8, maximum=100_000)
    mass = equivalent_mass(pair, spec.inertia_a, spec.inertia_b)
    if spec.model == "constant":
        phi = np.arange(points) * (2.0 * np.pi / pair.gear_a.teeth) / points
        return MeshDampingCurve(phi, np.full(points, spec.coefficient), pair.gear_a.teeth,
                                "constant", 0.0, mass, float("nan"), "constant")
    if stiffness is None:
        stiffness = mesh_stiffness(pair, torque=torque, points=points)
    k = np.asarray(stiffness.stiffness, dtype=float)
    k_mean = float(k.mean())
    c_mean = ratio_damping(spec.damping_ratio, k_mean, mass)
    values = np.full(k.shape, c_mean) if spec.model == "proportional" else c_mean / k_mean * k
    return MeshDampingCurve(np.asarray(stiffness.angle), values, pair.gear_a.teeth,
                            spec.model, spec.damping_ratio, mass, k_mean, spec.model)


def _spec(pair, model, coefficient, damping_ratio, inertia_a, inertia_b) -> MeshDamping:
    check_instance(pair, "pair", GearPair, "a GearPair")
    if model is None:
        if pair.damping is None:
            raise ModelError(f"mesh {pair.name} has no damping model: give one", "model")
        model = pair.damping
    if isinstance(model, MeshDamping):
        return model
    return MeshDamping(model=model, coefficient=0.0 if coefficient is None else coefficient,
                       damping_ratio=0.0 if damping_ratio is None else damping_ratio,
                       inertia_a=inertia_a, inertia_b=inertia_b)
