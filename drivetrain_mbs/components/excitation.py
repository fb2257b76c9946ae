"""Operating points and external torque excitation."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_instance, check_real, check_sequence
from ..errors import ModelError


@dataclass(frozen=True)
class EngineExcitation:
    """Input torque harmonics at orders of the input shaft rotation.

    The input torque is T(phi) = T_mean + sum_k A_k cos(n_k phi + phase_k),
    phi the input shaft angle; an internal-combustion engine's firing orders
    or an electric motor's torque ripple. The torque acts at the model's input
    station on its torsion, against the inertia the gearbox model has there: an
    engine-side inertia (flywheel, clutch) rigidly on the input belongs in the
    model as a `Disk` on the input shaft. A speed-driven input then holds the
    mean speed only (`forced_response`; docs/exudyn_model.md).

    Parameters
    ----------
    orders : sequence of float
        Orders n_k (-) of the input shaft rotation, > 0.
    amplitudes : sequence of float
        Torque amplitudes A_k (N m), 0 to 1e8 (the bound of an input torque); the
        analyses also refuse amplitudes above 10 times their mean input torque.
    phases : sequence of float or None, optional
        Phase angles phase_k (rad); zeros when None.

    Examples
    --------
    >>> from drivetrain_mbs import EngineExcitation
    >>> e = EngineExcitation(orders=[6.0], amplitudes=[100.0])
    >>> e.torque(0.0, mean=888.0)
    988.0
    """

    orders: tuple[float, ...]
    amplitudes: tuple[float, ...]
    phases: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        orders = check_sequence(self.orders, "orders")
        amplitudes = check_sequence(self.amplitudes, "amplitudes")
        phases = (0.0,) * len(orders) if self.phases is None else check_sequence(self.phases, "phases")
        if not orders:
            raise ModelError("at least one order is needed", "orders")
        for key, seq in (("amplitudes", amplitudes), ("phases", phases)):
            if len(seq) != len(orders):
                raise ModelError(f"needs one value per order ({len(orders)}), got {len(seq)}", key)
        object.__setattr__(self, "orders", tuple(
            check_real(v, f"orders[{i}]", unit="-", minimum=0.0, strict_minimum=True, maximum=1e3)
            for i, v in enumerate(orders)))
        object.__setattr__(self, "amplitudes", tuple(
            check_real(v, f"amplitudes[{i}]", unit="N m", minimum=0.0, maximum=1e8)
            for i, v in enumerate(amplitudes)))
        object.__setattr__(self, "phases", tuple(
            check_real(v, f"phases[{i}]", unit="rad") for i, v in enumerate(phases)))

    def torque(self, angle: ArrayLike, mean: float) -> float | np.ndarray:
        """Input torque at an input shaft angle.

        Parameters
        ----------
        angle : float or array_like
            Input shaft rotation angle phi (rad).
        mean : float
            Mean torque T_mean (N m).

        Returns
        -------
        float or numpy.ndarray
            T(phi) (N m).
        """
        phi = np.asarray(angle, dtype=float)
        total = np.full_like(phi, float(mean))
        for n, a, p in zip(self.orders, self.amplitudes, self.phases):
            total = total + a * np.cos(n * phi + p)
        return float(total) if total.ndim == 0 else total

    def frequencies(self, input_speed: float) -> tuple[float, ...]:
        """Excitation frequencies of the orders at an input speed.

        Parameters
        ----------
        input_speed : float
            Input shaft speed (rad/s).

        Returns
        -------
        tuple of float
            n_k |omega| / (2 pi) (Hz).
        """
        return tuple(n * abs(input_speed) / (2.0 * math.pi) for n in self.orders)


@dataclass(frozen=True)
class OperatingPoint:
    """Speed and torque at the input shaft.

    Parameters
    ----------
    input_speed : float
        Input shaft speed about its axis (rad/s); use ``2742 * rpm``.
    input_torque : float
        Mean torque driving the input shaft about its axis (N m); positive
        with a positive speed is motoring (power flows to the output).
    excitation : EngineExcitation or None, optional
        Torque harmonics added to the input torque.

    Examples
    --------
    >>> from drivetrain_mbs import OperatingPoint
    >>> from drivetrain_mbs.units import rpm
    >>> op = OperatingPoint(input_speed=2742 * rpm, input_torque=320.0)
    >>> round(op.power / 1e3, 1)
    91.9
    """

    input_speed: float
    input_torque: float
    excitation: EngineExcitation | None = None

    def __post_init__(self) -> None:
        speed = check_real(self.input_speed, "operating.input_speed", unit="rad/s",
                           minimum=-1e5, maximum=1e5)
        torque = check_real(self.input_torque, "operating.input_torque", unit="N m",
                            minimum=-1e8, maximum=1e8)
        if self.excitation is not None:
            check_instance(self.excitation, "operating.excitation", EngineExcitation,
                           "an EngineExcitation")
        object.__setattr__(self, "input_speed", speed)
        object.__setattr__(self, "input_torque", torque)

    @property
    def power(self) -> float:
        """Mean input power P = T omega (W)."""
        return self.input_speed * self.input_torque
