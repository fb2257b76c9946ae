"""Curves periodic in the mesh angle: sampling, Fourier amplitudes, evaluation.

A mesh quantity q (stiffness, transmission error, damping) repeats with the
mesh period T = 2 pi / z_A of gear A's rotation angle phi. It is sampled at
phi_j = j T / N, j = 0..N-1 (the end point, equal to the first, is left
out). Its complex amplitudes c_h, h = 0..n, are defined so that

    q(phi) = Re( sum_h c_h exp(i h z_A phi) ),

c_0 the mean (real), |c_h| the amplitude of mesh harmonic h; from the
discrete Fourier transform Q_h of the samples, c_0 = Q_0 / N and
c_h = 2 Q_h / N (the Nyquist term of an even N once, Q_{N/2} / N). A series
of order n < N / 2 is the least-squares fit of that order; n = N // 2
reproduces the samples exactly.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_int
from ...errors import ModelError
from ...plotting import plot_periodic_curve
from ...results import Arrays, FieldsFile, Tabulated

if TYPE_CHECKING:  # annotations only: matplotlib loads when a figure is drawn
    from matplotlib.axes import Axes


class PeriodicCurve(Tabulated, FieldsFile):
    """Mixin of results sampled over one mesh period.

    Subclasses are dataclasses with ``angle`` (rad), ``teeth`` (z_A) and
    name their sampled quantity in ``_quantity``.
    """

    _quantity: str = ""
    _unit: str = ""

    @property
    def samples(self) -> np.ndarray:
        """The sampled quantity (its unit)."""
        return getattr(self, self._quantity)

    @property
    def period(self) -> float:
        """Mesh period of gear A's rotation, 2 pi / z_A (rad)."""
        return 2.0 * math.pi / self.teeth

    @property
    def mean(self) -> float:
        """Mean over one mesh period (the unit of the quantity)."""
        return float(np.mean(self.samples))

    @property
    def max(self) -> float:
        """Largest sample (the unit of the quantity)."""
        return float(np.max(self.samples))

    @property
    def min(self) -> float:
        """Smallest sample (the unit of the quantity)."""
        return float(np.min(self.samples))

    def harmonics(self, n: int) -> np.ndarray:
        """Complex amplitudes c_0..c_n of the mesh harmonics.

        Parameters
        ----------
        n : int
            Highest harmonic, 0 <= n <= N // 2 (N the number of samples) (-).

        Returns
        -------
        numpy.ndarray of complex, shape (n + 1,)
            c_h with q(phi) = Re(sum_h c_h exp(i h z_A phi)) (unit of the quantity);
            with n = N // 2 the series reproduces the samples exactly.
        """
        return fourier_amplitudes(self.samples, n)

    def at(self, angle: ArrayLike) -> float | np.ndarray:
        """The quantity at any rotation angle of gear A, by periodic linear interpolation.

        Parameters
        ----------
        angle : float or array_like
            Rotation angle of gear A (rad); any value, the period is applied.

        Returns
        -------
        float or numpy.ndarray
            The interpolated quantity (its unit), shaped like ``angle``.
        """
        phi = np.asarray(angle, dtype=float)
        if not np.all(np.isfinite(phi)):
            raise ModelError("angles must be finite", "angle")
        grid = np.append(self.angle, self.period)
        values = np.append(self.samples, self.samples[0])
        out = np.interp(np.mod(phi, self.period), grid, values)
        return float(out) if out.ndim == 0 else out

    def series(self, angle: ArrayLike, n: int) -> float | np.ndarray:
        """The Fourier series of order n evaluated at angles of gear A.

        Parameters
        ----------
        angle : float or array_like
            Rotation angle of gear A (rad).
        n : int
            Highest harmonic (-).

        Returns
        -------
        float or numpy.ndarray
            Re(sum_{h<=n} c_h exp(i h z_A phi)) (unit of the quantity).
        """
        phi = np.asarray(angle, dtype=float)
        c = self.harmonics(n)
        h = np.arange(n + 1)
        out = np.real(np.exp(1j * self.teeth * np.multiply.outer(phi, h)) @ c)
        return float(out) if out.ndim == 0 else out

    def plot(self, ax: Axes | None = None) -> Axes:
        """Plot the curve over one mesh period (see `drivetrain_mbs.plotting`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.axes.Axes
            The axes.
        """
        return plot_periodic_curve(self, ax)

    def to_arrays(self) -> Arrays:
        """The sampled quantity over one mesh period, with its mean and extremes.

        Returns
        -------
        Arrays
            The quantity (its unit) over ``angle`` (rad, rotation of gear A);
            scalars ``mean``, ``max``, ``min``.
        """
        unit = self._unit
        data = {self._quantity: (("angle",), np.asarray(self.samples, dtype=float), unit),
                "mean": ((), np.array(self.mean), unit), "max": ((), np.array(self.max), unit),
                "min": ((), np.array(self.min), unit)}
        coords = {"angle": ("angle", np.asarray(self.angle, dtype=float), "rad")}
        return Arrays(data, coords, ("mean", "max", "min"))


def fourier_amplitudes(samples: ArrayLike, n: int) -> np.ndarray:
    """Complex mesh-harmonic amplitudes c_0..c_n of samples over one period.

    Parameters
    ----------
    samples : array_like
        Values at phi_j = j T / N, j = 0..N-1 (any unit).
    n : int
        Highest harmonic, 0 <= n <= N // 2 (-).

    Returns
    -------
    numpy.ndarray of complex, shape (n + 1,)
        c_h with q = Re(sum_h c_h exp(i h 2 pi j / N)) (unit of the samples).
    """
    values = np.asarray(samples, dtype=float)
    count = len(values)
    n = check_int(n, "n", minimum=0, maximum=count // 2)
    spectrum = np.fft.rfft(values) / count
    out = spectrum[: n + 1].copy()
    out[1:] *= 2.0
    if count % 2 == 0 and n == count // 2:
        out[-1] /= 2.0  # the Nyquist term appears once in the discrete transform
    return out
