"""Mesh stiffness and damping models a `GearPair` carries.

A pair's ``stiffness`` slot selects how its mesh stiffness k(phi) is obtained:

- None or `ISO6336Stiffness`: the constant mean c_gamma_alpha b of ISO 6336-1
  method B (`iso6336_stiffness`);
- `PotentialEnergyStiffness`: the time-varying stiffness of the
  potential-energy method on a number of face slices (`mesh_stiffness`);
- `TableStiffness`: user data over one mesh period.

Its ``damping`` slot takes a `MeshDamping` (the damping article's three models;
the coefficients themselves: `mesh_damping`).

Each model is a frozen dataclass with a unique ``kind``, the ``type`` key of
its table in model files.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from drivetrain_base.validation import check_choice, check_int, check_real, check_sequence
from ...choices import MeshDampingModel, values
from ...errors import ModelError


class MeshStiffnessModel:
    """Base class of mesh stiffness models; ``kind`` names the model in files."""

    kind: ClassVar[str] = ""


@dataclass(frozen=True)
class ISO6336Stiffness(MeshStiffnessModel):
    """Constant mesh stiffness c_gamma_alpha b after ISO 6336-1 method B.

    Parameters
    ----------
    application_factor : float, optional
        Application factor K_A for the low-load correction (-).
    web_ratio : float or None, optional
        b_s / b of webbed gear blanks for C_R (-); None for solid disks.
    rim_ratio : float, optional
        s_R / m_n of webbed gear blanks for C_R (-).
    """

    kind: ClassVar[str] = "iso6336"
    application_factor: float = 1.0
    web_ratio: float | None = None
    rim_ratio: float = 5.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "application_factor", check_real(
            self.application_factor, "application_factor", unit="-", minimum=1.0, maximum=10.0))
        if self.web_ratio is not None:
            object.__setattr__(self, "web_ratio", check_real(
                self.web_ratio, "web_ratio", unit="-", minimum=0.0, strict_minimum=True,
                maximum=10.0))
        object.__setattr__(self, "rim_ratio", check_real(
            self.rim_ratio, "rim_ratio", unit="-", minimum=0.0, strict_minimum=True,
            maximum=100.0))


@dataclass(frozen=True)
class PotentialEnergyStiffness(MeshStiffnessModel):
    """Time-varying mesh stiffness by the potential-energy method on face slices.

    Parameters
    ----------
    slices : int, optional
        Number of transverse slices across the face width (-); helical gears
        need enough of them to resolve the inclined contact lines.
    plane_strain : bool, optional
        Use E / (1 - nu^2) for the teeth (very wide faces) instead of E.
    coupling_length : float, optional
        Decay length (m) of a shear coupling between neighbouring slices of
        a tooth pair; 0 (default) for independent slices.
    """

    kind: ClassVar[str] = "potential_energy"
    slices: int = 20
    plane_strain: bool = False
    coupling_length: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "slices", check_int(self.slices, "slices", minimum=1,
                                                     maximum=400))
        if not isinstance(self.plane_strain, bool):
            raise ModelError(f"must be true or false, got {self.plane_strain!r}", "plane_strain")
        object.__setattr__(self, "coupling_length", check_real(
            self.coupling_length, "coupling_length", unit="m", minimum=0.0,
            plausible=(1e-5, 1.0)))


@dataclass(frozen=True)
class TableStiffness(MeshStiffnessModel):
    """Mesh stiffness given as a table over one mesh period.

    Parameters
    ----------
    angle : sequence of float
        Rotation angles of gear A (rad), increasing, within one mesh period
        [0, 2 pi / z_A).
    stiffness : sequence of float
        Mesh stiffness along the line of action at those angles (N/m).
    """

    kind: ClassVar[str] = "table"
    angle: tuple[float, ...]
    stiffness: tuple[float, ...]

    def __post_init__(self) -> None:
        angle = tuple(check_real(v, f"angle[{i}]", unit="rad", minimum=0.0)
                      for i, v in enumerate(check_sequence(self.angle, "angle")))
        stiff = tuple(check_real(v, f"stiffness[{i}]", unit="N/m", minimum=0.0,
                                 strict_minimum=True, plausible=(1e4, 1e13))
                      for i, v in enumerate(check_sequence(self.stiffness, "stiffness")))
        if len(angle) < 2:
            raise ModelError("a stiffness table needs at least two points", "angle")
        if len(stiff) != len(angle):
            raise ModelError(f"{len(stiff)} stiffness values for {len(angle)} angles",
                             "stiffness")
        if any(b <= a for a, b in zip(angle[:-1], angle[1:])):
            raise ModelError("angles must increase", "angle")
        object.__setattr__(self, "angle", angle)
        object.__setattr__(self, "stiffness", stiff)

    def sample(self, period: float, points: int) -> tuple[np.ndarray, np.ndarray]:
        """The table on ``points`` equally spaced angles of one period (periodic linear).

        Parameters
        ----------
        period : float
            Mesh period 2 pi / z_A (rad).
        points : int
            Number of samples (-).

        Returns
        -------
        tuple of numpy.ndarray
            (angles (rad), stiffness (N/m)).
        """
        phi = np.arange(points) * period / points
        k = np.interp(phi, self.angle, self.stiffness, period=period)
        return phi, k


DAMPING_MODELS = values(MeshDampingModel)
"""Mesh damping models (the damping article's three)."""


@dataclass(frozen=True)
class MeshDamping:
    """Mesh damping of a gear pair, as stored in `GearPair.damping`.

    Parameters
    ----------
    model : {"constant", "proportional", "time_varying"}, optional
        Damping model.
    coefficient : float, optional
        Damping coefficient of the ``constant`` model (N s/m).
    damping_ratio : float, optional
        Damping ratio xi of the ratio-based models (-).
    inertia_a : float or None, optional
        Polar mass moment of inertia J_A of gear A (kg m^2); None takes the
        gear blank's (`Gear.blank_mass_properties`).
    inertia_b : float or None, optional
        Polar mass moment of inertia J_B of gear B (kg m^2); None as for A.

    Examples
    --------
    >>> from drivetrain_mbs import MeshDamping
    >>> MeshDamping("constant", coefficient=1000.0).coefficient
    1000.0
    """

    model: MeshDampingModel = "constant"
    coefficient: float = 0.0
    damping_ratio: float = 0.0
    inertia_a: float | None = None
    inertia_b: float | None = None

    def __post_init__(self) -> None:
        check_choice(self.model, "model", DAMPING_MODELS)
        object.__setattr__(self, "coefficient", check_real(
            self.coefficient, "coefficient", unit="N s/m", minimum=0.0, plausible=(1e-3, 1e8)))
        object.__setattr__(self, "damping_ratio", check_real(
            self.damping_ratio, "damping_ratio", unit="-", minimum=0.0, maximum=2.0))
        if self.model != "constant" and self.damping_ratio == 0.0:
            raise ModelError(f"the {self.model!r} model needs a damping ratio > 0",
                             "damping_ratio")
        for key in ("inertia_a", "inertia_b"):
            if getattr(self, key) is not None:
                object.__setattr__(self, key, check_real(
                    getattr(self, key), key, unit="kg m^2", minimum=0.0, strict_minimum=True,
                    plausible=(1e-9, 1e5)))


@dataclass(frozen=True)
class MeshFriction:
    """Coulomb friction on the loaded flanks of a gear pair, as stored in `GearPair.friction`.

    The friction force on a contact line is ``coefficient`` times its normal load,
    against the sliding; its effect over the mesh period is `flank_friction`.

    Parameters
    ----------
    coefficient : float
        Coulomb friction coefficient mu of the flanks (-), 0 < mu <= 0.5; lubricated
        steel gears run at about 0.02 to 0.1.

    Examples
    --------
    >>> from drivetrain_mbs import MeshFriction
    >>> MeshFriction(0.05).coefficient
    0.05
    """

    coefficient: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "coefficient", check_real(
            self.coefficient, "coefficient", unit="-", minimum=0.0, strict_minimum=True,
            maximum=0.5))
