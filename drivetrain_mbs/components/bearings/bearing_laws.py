"""Bearing laws from data instead of geometry: diagonal, power law, tables.

- `DiagonalStiffness`: constant stiffness with its own value in each
  direction (x, y, z, tilt about x, tilt about y).
- `PowerLawStiffness`: tangent stiffness k = a F^n versus load (Hertz point
  contact has n = 1/3, line contact n = 1/10), integrated to the
  force-deflection law F = ((1 - n) a delta)^(1 / (1 - n)).
- `StiffnessTable`: radial, axial and tilting stiffness tabulated versus
  speed (and radial and axial stiffness optionally versus load), as
  catalogs or the housing-coupling paper's Table 3 give them; linear in
  speed between the rows (clamped at the ends) and piecewise linear in load,
  integrated exactly: on a segment with slope s = dk/dF,
  delta(F) = delta_j + ln(k(F) / k_j) / s and F(delta) = F_j + k_j (exp(s (delta -
  delta_j)) - 1) / s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_real, check_sequence
from ...errors import ModelError
from .compact_bearing import ChannelLaw, CompactStiffness, PowerLaw, diagonal
from .compact_fit import fit_compact


def _linear(k: float):
    return (lambda s: k * s), (lambda s: k + 0.0 * s)


_NONE = _linear(0.0)


@dataclass(frozen=True)
class DiagonalStiffness(ChannelLaw):
    """Constant stiffness with separate components.

    Parameters
    ----------
    x, y : float
        Radial stiffness along the bearing x and y axes (N/m).
    z : float, optional
        Axial stiffness (N/m); 0 for a floating bearing.
    tilt_x, tilt_y : float, optional
        Tilting stiffness about x and y (N m/rad).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> dm.DiagonalStiffness(2e8, 1e8, 3e7).forces([1e-6, 1e-6, 0, 0, 0])[:2]
    array([-200., -100.])
    """

    kind: ClassVar[str] = "diagonal"
    x: float
    y: float
    z: float = 0.0
    tilt_x: float = 0.0
    tilt_y: float = 0.0

    def __post_init__(self) -> None:
        for key, unit, strict in (("x", "N/m", True), ("y", "N/m", True), ("z", "N/m", False),
                                  ("tilt_x", "N m/rad", False), ("tilt_y", "N m/rad", False)):
            plausible = (1e3, 1e12) if unit == "N/m" else (1.0, 1e10)
            object.__setattr__(self, key, check_real(getattr(self, key), key, unit=unit,
                                                     minimum=0.0, strict_minimum=strict,
                                                     plausible=plausible))

    def _values(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z, self.tilt_x, self.tilt_y])

    def _curves(self, speed: float):
        return _NONE, _NONE, _NONE, (np.diag(self._values()), np.zeros(5), np.zeros(5))

    @property
    def carries_axial_load(self) -> bool:
        """Whether the axial stiffness is positive."""
        return self.z > 0.0

    @property
    def carries_moment(self) -> bool:
        """Whether a tilting stiffness is positive."""
        return self.tilt_x > 0.0 or self.tilt_y > 0.0

    def compact(self, speed: float = 0.0, **kwargs: Any) -> CompactStiffness:
        """The same law as a `CompactStiffness` (exact: linear terms only).

        Parameters
        ----------
        speed : float, optional
            Ignored (rad/s).
        **kwargs : any
            Ignored.

        Returns
        -------
        CompactStiffness
            ``matrix = diag(x, y, z, tilt_x, tilt_y)``.
        """
        return CompactStiffness(matrix=diagonal(self._values()), speed=float(speed))


def _power(coefficient: float, exponent: float) -> PowerLaw:
    """Force-deflection power law of k = a F^n."""
    if coefficient == 0.0:
        return PowerLaw()
    m = 1.0 / (1.0 - exponent)
    return PowerLaw(((1.0 - exponent) * coefficient) ** m, m, 0.0)


@dataclass(frozen=True)
class PowerLawStiffness(ChannelLaw):
    """Load-dependent stiffness k = a F^n in the radial and axial directions.

    Parameters
    ----------
    radial_coefficient : float
        a_r in k_r = a_r F_r^n_r (N^(1 - n)/m).
    radial_exponent : float
        n_r (-), from 0 (constant) to below 1; 1/3 for balls, 0.1 for rollers.
    axial_coefficient : float, optional
        a_a (N^(1 - n)/m); 0 for a floating bearing.
    axial_exponent : float, optional
        n_a (-).
    tilting : float, optional
        Constant tilting stiffness (N m/rad).

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> law = dm.PowerLawStiffness(radial_coefficient=2e7, radial_exponent=1 / 3)
    >>> round(float(law.stiffness_at([1000.0, 0, 0, 0, 0])[0, 0]) / 1e8, 3)
    2.0
    """

    kind: ClassVar[str] = "power_law"
    radial_coefficient: float
    radial_exponent: float
    axial_coefficient: float = 0.0
    axial_exponent: float = 0.0
    tilting: float = 0.0

    def __post_init__(self) -> None:
        for key in ("radial_coefficient", "axial_coefficient"):
            object.__setattr__(self, key, check_real(
                getattr(self, key), key, unit="N^(1-n)/m", minimum=0.0,
                strict_minimum=key.startswith("radial")))
        for key in ("radial_exponent", "axial_exponent"):
            object.__setattr__(self, key, check_real(getattr(self, key), key, unit="1",
                                                     minimum=0.0, maximum=0.9))
        object.__setattr__(self, "tilting", check_real(self.tilting, "tilting", unit="N m/rad",
                                                       minimum=0.0, plausible=(1.0, 1e10)))

    def compact(self, speed: float = 0.0, **kwargs: Any) -> CompactStiffness:
        """The same law as a `CompactStiffness` (exact).

        Parameters
        ----------
        speed : float, optional
            Ignored (rad/s).
        **kwargs : any
            Ignored.

        Returns
        -------
        CompactStiffness
            Power laws c delta^m with m = 1 / (1 - n), c = ((1 - n) a)^m.
        """
        axial = _power(self.axial_coefficient, self.axial_exponent)
        return CompactStiffness(radial=_power(self.radial_coefficient, self.radial_exponent),
                                axial_positive=axial, axial_negative=axial,
                                matrix=diagonal((0.0, 0.0, 0.0, self.tilting, self.tilting)),
                                speed=float(speed))

    def _curves(self, speed: float):
        return self.compact()._curves(speed)

    @property
    def carries_axial_load(self) -> bool:
        """Whether the axial coefficient is positive."""
        return self.axial_coefficient > 0.0

    @property
    def carries_moment(self) -> bool:
        """Whether the tilting stiffness is positive."""
        return self.tilting > 0.0


def _table(value, path: str, shape: tuple[int, ...], unit: str) -> tuple:
    """A table of non-negative numbers of a given shape, as nested tuples."""
    rows = check_sequence(value, path)
    if len(shape) == 2:
        if len(rows) != shape[0]:
            raise ModelError(f"needs one row per speed ({shape[0]}), got {len(rows)}", path)
        return tuple(_table(r, f"{path}[{i}]", shape[1:], unit) for i, r in enumerate(rows))
    if len(rows) != shape[0]:
        raise ModelError(f"needs {shape[0]} values, got {len(rows)}", path)
    out = tuple(check_real(v, f"{path}[{i}]", unit=unit, minimum=0.0) for i, v in enumerate(rows))
    return out


def _increasing(value, path: str, unit: str, minimum: int) -> tuple[float, ...]:
    seq = check_sequence(value, path)
    if len(seq) < minimum:
        raise ModelError(f"needs at least {minimum} values", path)
    out = tuple(check_real(v, f"{path}[{i}]", unit=unit, minimum=0.0) for i, v in enumerate(seq))
    if any(b <= a for a, b in zip(out[:-1], out[1:])):
        raise ModelError("must increase strictly", path)
    return out


def _curve(loads: np.ndarray, stiffness: np.ndarray):
    """Force-deflection curve of a piecewise-linear k(F), odd in the deflection."""
    if loads.size == 0:
        return _linear(float(stiffness[0]))
    nodes = np.concatenate([[0.0], loads]) if loads[0] > 0.0 else loads
    k = np.interp(nodes, loads, stiffness)
    slope = np.diff(k) / np.diff(nodes)
    with np.errstate(divide="ignore", invalid="ignore"):
        steps = np.where(np.abs(slope) > 1e-30, np.log(k[1:] / k[:-1]) / slope,
                         np.diff(nodes) / k[:-1])
    deflections = np.concatenate([[0.0], np.cumsum(steps)])

    def piece(s):
        a = abs(s)
        j = min(int(np.searchsorted(deflections, a, side="right")) - 1, slope.size)
        if j >= slope.size:  # beyond the table: constant last stiffness
            return nodes[-1] + k[-1] * (a - deflections[-1]), k[-1]
        d, sl = a - deflections[j], slope[j]
        if abs(sl) > 1e-30:
            grow = np.exp(sl * d)
            return nodes[j] + k[j] * (grow - 1.0) / sl, k[j] * grow
        return nodes[j] + k[j] * d, k[j]

    return (lambda s: np.sign(s) * piece(s)[0]), (lambda s: piece(s)[1])


@dataclass(frozen=True)
class StiffnessTable(ChannelLaw):
    """Bearing stiffness tabulated versus speed and, optionally, load.

    Parameters
    ----------
    speeds : sequence of float
        Strictly increasing speeds of the table rows (rad/s); outside the range
        the first or last row applies.
    radial : sequence of float, or sequence of sequences
        Radial stiffness per speed (N/m), or per speed and load when ``loads``
        is given (rows: speeds, columns: loads).
    axial : same shape as ``radial``, optional
        Axial stiffness (N/m); none for a floating bearing.
    tilting : sequence of float, optional
        Tilting stiffness per speed (N m/rad).
    loads : sequence of float, optional
        Strictly increasing load magnitudes of the columns (N); the radial
        columns apply to the radial load and the axial ones to the axial load.

    Examples
    --------
    >>> import drivetrain_mbs as dm
    >>> from drivetrain_mbs.units import rpm
    >>> law = dm.StiffnessTable(speeds=(0.0, 2000 * rpm), radial=(1.0e8, 1.2e8))
    >>> round(float(law.stiffness_matrix([0, 0, 0, 0, 0], speed=1000 * rpm)[0, 0]) / 1e8, 2)
    1.1
    """

    kind: ClassVar[str] = "table"
    speeds: tuple[float, ...]
    radial: tuple
    axial: tuple | None = None
    tilting: tuple[float, ...] | None = None
    loads: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        speeds = _increasing(self.speeds, "speeds", "rad/s", 1)
        object.__setattr__(self, "speeds", speeds)
        shape: tuple[int, ...] = (len(speeds),)
        if self.loads is not None:
            loads = _increasing(self.loads, "loads", "N", 2)
            object.__setattr__(self, "loads", loads)
            shape = (len(speeds), len(loads))
        object.__setattr__(self, "radial", _table(self.radial, "radial", shape, "N/m"))
        if min(np.ravel(self.radial)) <= 0.0:
            raise ModelError("radial stiffness must be > 0", "radial")
        if self.axial is not None:
            object.__setattr__(self, "axial", _table(self.axial, "axial", shape, "N/m"))
        if self.tilting is not None:
            object.__setattr__(self, "tilting", _table(self.tilting, "tilting", shape[:1],
                                                       "N m/rad"))
        object.__setattr__(self, "_cache", {})

    def _row(self, table, speed: float) -> np.ndarray:
        values = np.asarray(table, dtype=float)
        if values.ndim == 1:
            return np.array([np.interp(speed, self.speeds, values)])
        return np.array([np.interp(speed, self.speeds, column) for column in values.T])

    def _curves(self, speed: float):
        cached = self._cache.get(speed)  # type: ignore[attr-defined]
        if cached is not None:
            return cached
        loads = np.array(self.loads if self.loads is not None else ())
        radial = _curve(loads, self._row(self.radial, speed))
        axial = _NONE if self.axial is None else _curve(loads, self._row(self.axial, speed))
        tilt = 0.0 if self.tilting is None else float(self._row(self.tilting, speed)[0])
        out = (radial, axial, _NONE, (np.diag([0.0, 0.0, 0.0, tilt, tilt]), np.zeros(5),
                                      np.zeros(5)))
        if len(self._cache) > 32:  # type: ignore[attr-defined]
            self._cache.clear()  # type: ignore[attr-defined]
        self._cache[speed] = out  # type: ignore[attr-defined]
        return out

    @property
    def carries_axial_load(self) -> bool:
        """Whether an axial table with a positive entry is given."""
        return self.axial is not None and max(np.ravel(self.axial)) > 0.0

    @property
    def carries_moment(self) -> bool:
        """Whether a tilting table with a positive entry is given."""
        return self.tilting is not None and max(self.tilting) > 0.0

    def compact(self, speed: float = 0.0, load: ArrayLike | None = None,
                max_load: float | None = None) -> CompactStiffness:
        """Closed-form law at a speed: exact when the table has no load columns, else fitted.

        Parameters
        ----------
        speed : float, optional
            Speed (rad/s).
        load : array_like, shape (5,), optional
            Operating load the fit passes through (N, N m).
        max_load : float, optional
            Largest force of the fitted range (N); default the last load column.

        Returns
        -------
        CompactStiffness
            The law.
        """
        speed = abs(float(speed))
        if self.loads is None:
            (_, k_r), (_, k_a), _, (lin, _, _) = self._curves(speed)
            return CompactStiffness(matrix=diagonal((k_r(0.0), k_r(0.0), k_a(0.0), lin[3, 3],
                                                     lin[4, 4])), speed=speed)
        return fit_compact(self, speed, load, self.loads[-1] if max_load is None else max_load)
