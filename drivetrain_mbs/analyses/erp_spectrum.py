"""Equivalent radiated power (ERP) of the housing surface, frequency domain: `erp_spectrum`
over a speed sweep, with the ERP formula of `drivetrain_mbs.analyses.erp_power` (the damping
article's eq. 3; powers of different frequencies add).

The housing's normal velocities come from its coordinates q (bore-centre
motions and modal coordinates of the `ReducedHousing`) through the patch rows:
v_n = i omega N q with N = `SurfacePatches.normal_rows()`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .._threads import single_blas
from drivetrain_base.validation import check_int, check_real
from ..errors import ModelError
from ..plotting.erp_plots import plot_erp_spectrum
from ..results import Arrays, Tabulated, name_labels, speed_coords
from .argument_checks import check_speeds
from .erp_field import ErpField
from .erp_power import C_AIR, ERP_REFERENCE, RHO_AIR, erp_db, erp_factor
from .erp_region import Region, patch_mask
from .forced_response import ForcedResponse, critical_speeds, response_of
from .modal import modes_of
from .peaks import (TOLERANCE, Refinement, ResolvedPeak, grid_line, labelled_peak, local_maxima,
                    refine_maxima)

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from .housing_response import HousingResponse


@dataclass(frozen=True)
class ErpSpectrum(Tabulated):
    """ERP of the housing surface per input speed and excitation (frequency domain).

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    labels : list of str
        Excitation labels (mesh harmonics, engine orders).
    frequencies : numpy.ndarray
        Excitation frequency per speed and source, (n_speeds, n_sources) (Hz).
    per_patch : numpy.ndarray
        ERP of every selected patch, (n_speeds, n_sources, p_selected) (W).
    housing : ReducedHousing
        The housing.
    patches : numpy.ndarray
        Indices of the selected patches in ``housing.patches`` (-).
    label : str
        Name of the case (e.g. "damped").
    refinement : Refinement or None
        Resolved maximum of the summed ERP between the grid speeds, refined on its
        square root (an amplitude, whose inverse square is quadratic in speed near a
        resonance, as `peaks.refine_maxima` assumes); None with ``resolve=False``,
        without damping, or for a `HousingResponse`.
    bounded : bool
        False without any damping: every excited resonance is unbounded and the
        resolved maximum is ``inf``.
    critical_speeds : numpy.ndarray
        Speeds in the grid's range where a source meets an undamped eigenfrequency
        (the refinement's seeds) (rad/s).
    factors : numpy.ndarray
        Frequency factor of every source (excitation frequency per input speed
        frequency) (-).
    linearization : Linearization or None
        The linear model (nearest modes of the resolved peaks).
    """

    speeds: np.ndarray
    labels: list
    frequencies: np.ndarray
    per_patch: np.ndarray
    housing: object = field(repr=False)
    patches: np.ndarray = field(repr=False)
    label: str = ""
    refinement: Refinement | None = field(default=None, repr=False)
    bounded: bool = True
    critical_speeds: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    factors: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    linearization: object = field(default=None, repr=False)
    _modes: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def total(self) -> np.ndarray:
        """ERP of the selected surface per speed and source, (n_speeds, n_sources) (W)."""
        return self.per_patch.sum(axis=2)

    @property
    def summed(self) -> np.ndarray:
        """ERP summed over the sources per speed, (n_speeds,) (W)."""
        return self.total.sum(axis=1)

    def db(self, reference: float = ERP_REFERENCE) -> np.ndarray:
        """Summed ERP level per speed (dB re ``reference``).

        Parameters
        ----------
        reference : float, optional
            Reference power (W).

        Returns
        -------
        numpy.ndarray
            Levels (dB).
        """
        return erp_db(self.summed, reference)

    @property
    def maximum_grid(self) -> float:
        """Largest summed ERP on the speed grid alone (W): depends on where the grid fell."""
        return float(np.max(self.summed))

    @property
    def maximum(self) -> float:
        """Resolved maximum of the summed ERP, the converged peak (W); ``inf`` undamped.

        Raises
        ------
        ModelError
            When computed with ``resolve=False`` or from a `HousingResponse`.
        """
        if not self.bounded:
            return math.inf
        return float(self._refined().maximum[0]) ** 2

    def _refined(self) -> Refinement:
        if self.refinement is None:
            raise ModelError("ERP computed without peak refinement: use erp_spectrum(forced "
                             "response, resolve=True), or the grid (maximum_grid)", "resolve")
        return self.refinement

    def peak_speed(self, resolved: bool = True) -> float:
        """Input speed of the largest summed ERP (rad/s).

        Parameters
        ----------
        resolved : bool, optional
            The resolved peak's speed (undamped: the critical speed next to the
            largest grid value); False: the grid speed of the largest grid value.

        Returns
        -------
        float
            The speed (rad/s).
        """
        grid = float(self.speeds[int(np.argmax(self.summed))])
        if not resolved:
            return grid
        return self._critical_near(grid) if not self.bounded else float(self._refined().speed[0])

    def resolved_peaks(self, count: int = 5) -> list[ResolvedPeak]:
        """Peaks of the summed ERP resolved between the grid speeds, with the nearest mode.

        Parameters
        ----------
        count : int, optional
            Number of peaks (-).

        Returns
        -------
        list of ResolvedPeak
            Descending by value (W); without damping the resonances next to the
            largest grid maxima, at the critical speeds, with value ``inf``.
        """
        count = check_int(count, "count", minimum=1)
        if not self.bounded:
            found = [(self._critical_near(self.speeds[i]), math.inf, float(self.summed[i]),
                      False, math.inf, 0) for i in local_maxima(self.summed, count)]
        else:
            found = [(p.speed, p.value ** 2, p.grid_value ** 2, p.converged,
                      (1.0 + p.change) ** 2 - 1.0, p.evaluations)
                     for p in self._refined().peaks[0][:count]]
        if "modes" not in self._modes:  # a complex eigen-solve of the model: once per spectrum
            self._modes["modes"] = modes_of(self.linearization)
        return [self._peak(self._modes["modes"], *args) for args in found]

    def _critical_near(self, speed: float) -> float:
        c = self.critical_speeds
        return float(c[np.argmin(np.abs(c - speed))]) if len(c) else float(speed)

    def _peak(self, modes, speed, value, grid_value, converged, change,
              evaluations) -> ResolvedPeak:
        return labelled_peak(speed, value, grid_value, converged, change, evaluations,
                             factors=self.factors, names=self.labels, modes=modes,
                             bounded=self.bounded)

    def describe(self) -> str:
        """The grid and the maximum of the summed ERP: on the grid and resolved.

        Returns
        -------
        str
            A few lines of text.
        """
        rpm = np.abs(self.speeds) * 30 / math.pi
        i = int(np.argmax(self.summed))
        lines = [f"{grid_line(self.speeds)}; "
                 f"grid maximum {self.maximum_grid:.4g} W ({erp_db(self.maximum_grid):.1f} dB) "
                 f"at {rpm[i]:,.0f} rpm (depends on the grid)"]
        if not self.bounded:
            lines.append("no damping: every excited resonance is unbounded, the resolved "
                         "maximum is inf")
        elif self.refinement is None:
            lines.append("maximum not resolved (resolve=False or a housing response): grid only")
        else:
            r, p = self.refinement, self.resolved_peaks(count=1)[0]
            lines.append(f"resolved maximum {p.value:.4g} W ({erp_db(p.value):.1f} dB) at "
                         f"{p.speed * 30 / math.pi:,.1f} rpm ({p.source} at {p.frequency:.1f} Hz, "
                         f"mode {p.mode} {p.mode_frequency:.1f} Hz): {r.evaluations} extra "
                         f"speeds, {'converged' if p.converged else 'NOT converged'} "
                         f"(last change {p.tolerance:.1e})")
        return "\n".join(lines)

    def field_at(self, speed: float) -> ErpField:
        """ERP per patch at the sweep speed nearest to ``speed``, summed over sources.

        Parameters
        ----------
        speed : float
            Input speed (rad/s).

        Returns
        -------
        ErpField
            The contour data.
        """
        i = int(np.argmin(np.abs(self.speeds - speed)))
        values = np.zeros(len(self.housing.patches.areas))
        values[self.patches] = self.per_patch[i].sum(axis=0)
        return ErpField(self.housing, values, self.patches,
                        f"{self.label} {self.speeds[i] * 30 / math.pi:.0f} rpm".strip())

    def plot(self, ax: Axes | None = None, db: bool = True,
             others: Sequence[ErpSpectrum] = ()) -> Figure:
        """ERP against input speed: summed and per source (and other cases overlaid).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; new figure when omitted.
        db : bool, optional
            Levels in dB (else W on a log axis).
        others : sequence of ErpSpectrum, optional
            Further cases (e.g. undamped) drawn summed.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_erp_spectrum([self, *others], ax, db)

    def to_arrays(self) -> Arrays:
        """ERP per speed and source, summed, in dB, and its maxima.

        Returns
        -------
        Arrays
            ``erp`` over ``speed`` x ``source`` (W), ``erp_summed`` (W) and
            ``erp_db`` (dB re 1e-12 W) over ``speed``, ``excitation_frequency``
            (Hz), the grid's maximum ``max_erp_grid`` (W) and the resolved one
            ``max_erp`` (W; inf undamped; the grid's with ``resolve=False``).
        """
        data = {"erp": (("speed", "source"), self.total, "W"),
                "erp_summed": (("speed",), self.summed, "W"),
                "erp_db": (("speed",), self.db(), "dB re 1e-12 W"),
                "excitation_frequency": (("speed", "source"), self.frequencies, "Hz"),
                "max_erp_grid": ((), np.array(self.maximum_grid), "W"),
                "max_erp": ((), np.array(self.maximum if self.refinement is not None
                                      or not self.bounded else self.maximum_grid), "W")}
        coords = dict(speed_coords(self.speeds), source=("source", name_labels(self.labels), "-"))
        return Arrays(data, coords, ("erp_db", "max_erp_grid", "max_erp"))


@single_blas
def erp_spectrum(response: ForcedResponse | HousingResponse, region: Region | None = None,
                 modes: int | None = None, rho: float = RHO_AIR, c: float = C_AIR,
                 loss_factor: float = 1.0, label: str = "", *, resolve: bool = True,
                 tolerance: float = TOLERANCE,
                 speeds: Sequence[float] | None = None) -> ErpSpectrum:
    """ERP per speed and source from a forced response with a flexible housing.

    Parameters
    ----------
    response : ForcedResponse or HousingResponse
        A `forced_response` with ``BuildOptions(housing="flexible")``, or the
        housing alone under bearing forces (`housing_response`).
    region : Region, optional
        Surface patches taken (default every exterior patch).
    modes : int, optional
        Only the first ``modes`` fixed-interface modes of the housing contribute
        (its static bore modes always do) (-).
    rho : float, optional
        Air density (kg/m^3).
    c : float, optional
        Speed of sound (m/s).
    loss_factor : float, optional
        Radiation loss factor (-).
    label : str, optional
        Name of the case.
    resolve : bool, optional
        Resolve the maximum of the summed ERP between the grid speeds
        (`ErpSpectrum.maximum`): refined around the grid's local maxima and the
        critical speeds with the true ERP at extra speeds (forced responses of the
        same linearization and solver); a forced response only.
    tolerance : float, optional
        Relative change of the resolved maximum at which its refinement stops (-).
    speeds : sequence of float, optional
        The ERP at these input speeds instead of the response's (rad/s): a forced
        response of the same linearization and solver there (a `ForcedResponse` only).

    Returns
    -------
    ErpSpectrum
        ERP per speed, source and patch, and its resolved maximum.
    """
    if label is not None and not isinstance(label, str):
        raise ModelError(f"must be text, got {label!r}", "label")
    tolerance = check_real(tolerance, "tolerance", unit="-", minimum=0.0, strict_minimum=True)
    housing, q = _housing_amplitudes(response)
    selected = patch_mask(housing, region)
    normal = housing.patches.normal_rows()[selected] @ _mode_mask(housing, modes)
    factor = erp_factor(rho, c, loss_factor)
    radiate = _Radiation(normal, housing.patches.areas[selected] * factor)
    forced = isinstance(response, ForcedResponse)
    if speeds is not None:
        response = _at_speeds(response, speeds, forced)
        q = response.housing_response
    spectrum = ErpSpectrum(np.asarray(response.speeds), [s.name for s in response.sources],
                           response.excitation_frequencies(),
                           radiate(q, response.excitation_frequencies()), housing,
                           np.flatnonzero(selected), label,
                           factors=np.array([getattr(s, "factor", math.nan)
                                             for s in response.sources]),
                           linearization=getattr(response, "linearization", None))
    if not (resolve and forced):
        return spectrum
    return _resolved(spectrum, response, radiate, tolerance)


@dataclass(frozen=True)
class _Radiation:
    """Patch normal rows and areas times rho c f_RLF / 2: housing amplitudes -> ERP."""

    normal: np.ndarray
    weights: np.ndarray

    def __call__(self, q: np.ndarray, frequencies: np.ndarray) -> np.ndarray:
        v = 1j * 2 * math.pi * frequencies[..., None] * (q @ self.normal.T)   # (n_s, n_src, p)
        return np.abs(v) ** 2 * self.weights


def _at_speeds(response, speeds, forced: bool):
    """The forced response of the same linearization, sources and solver at other speeds."""
    if not forced:
        raise ModelError("ERP at other speeds needs a ForcedResponse (the housing alone has "
                         "no model to solve again)", "speeds")
    speeds = np.asarray(check_speeds(speeds), dtype=float)
    return response_of(response.linearization, speeds, response.sources, response.damping,
                       method="modal" if response.n_modes else "direct",
                       solver=response.solver, bearings=False)


def _resolved(spectrum: ErpSpectrum, response, radiate: _Radiation,
              tolerance: float) -> ErpSpectrum:
    """The spectrum with its summed ERP's maximum resolved (or flagged unbounded).

    The square root of the summed ERP is refined (`peaks.refine_maxima`, floor 0):
    near a resonance it is proportional to |H|, whose inverse square is quadratic in
    speed; half the tolerance on it is the tolerance on the ERP ((1 + e)^2 ~ 1 + 2e).
    """
    import dataclasses
    lin, damping, solver = response.linearization, response.damping, response.solver
    d = damping.matrix(lin)
    seeds = critical_speeds(solver, response.sources, response.speeds) if solver is not None \
        else response.critical_speeds
    if not (np.any(d) or damping.modal_ratio > 0.0):
        return dataclasses.replace(spectrum, bounded=False, critical_speeds=seeds)
    method = "modal" if response.n_modes else "direct"

    def evaluate(extra):
        more = response_of(lin, np.asarray(extra, dtype=float), response.sources, damping,
                           method=method, solver=solver, bearings=False, damping_matrix=d)
        power = radiate(more.housing_response, more.excitation_frequencies())
        return np.sqrt(power.sum(axis=(1, 2)))[None]

    refinement = refine_maxima(evaluate, spectrum.speeds, np.sqrt(spectrum.summed)[None],
                               np.zeros(1), seeds, tolerance=0.5 * tolerance)
    return dataclasses.replace(spectrum, refinement=refinement, critical_speeds=seeds)


def _housing_amplitudes(response):
    q = getattr(response, "housing_response", None)
    if q is None:
        raise ModelError("the response has no flexible housing: run forced_response with "
                         "BuildOptions(housing='flexible') or use housing_response(...)",
                         "response")
    housing = getattr(response, "housing", None)
    if housing is None:
        housing = response.linearization.model.registry.housing.housing
    return housing, q


def _mode_mask(housing, modes: int | None) -> np.ndarray:
    """Diagonal selector keeping the bore (and a free housing's frame) coordinates and the
    first ``modes`` modes."""
    keep = np.ones(housing.n_coordinates)
    if modes is not None:
        n_bore = 6 * len(housing.bores) + (6 if housing.is_free else 0)
        check_int(modes, "modes")
        if not 0 <= modes <= housing.n_modes:
            raise ModelError(f"must be between 0 and the housing's {housing.n_modes} modes",
                             "modes")
        keep[n_bore + modes:] = 0.0
    return np.diag(keep)
