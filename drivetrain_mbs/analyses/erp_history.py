"""Equivalent radiated power over time, from a time-domain run with a flexible housing.

ERP(t) = f_RLF rho c sum_i A_i v_i(t)^2 with v_i(t) the instantaneous normal
velocity of patch i: the instantaneous plane-wave power, whose mean over a
period of harmonic motion equals eq. 3 of `nvh` evaluated with the amplitudes
(so time- and frequency-domain ERP compare directly). ``convention="eq3"``
applies eq. 3 literally to v(t) (half of it), as some FE solvers report ERP(t).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_choice
from ..choices import ErpConvention, values
from ..errors import ModelError
from ..plotting.erp_plots import plot_erp_history
from ..results import Arrays, Tabulated
from .argument_checks import check_housing, check_result
from .erp_field import ErpField
from .erp_power import C_AIR, RHO_AIR, erp_factor
from .erp_region import Region, patch_mask
from .erp_spectrum import _mode_mask
from housing_models import ReducedHousing
from housing_models.catalog import resolve

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from .time_response import TimeResponse


@dataclass(frozen=True)
class ErpHistory(Tabulated):
    """ERP of the housing surface over time.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times (s).
    normal_velocity : numpy.ndarray
        (n, p_selected) normal velocity of each selected patch (m/s).
    housing : ReducedHousing
        The housing.
    patches : numpy.ndarray
        Indices of the selected patches (-).
    factor : float
        f_RLF rho c (or half of it for ``convention="eq3"``) (kg/(m^2 s)).
    label : str
        Name of the case.
    """

    time: np.ndarray
    normal_velocity: np.ndarray = field(repr=False)
    housing: object = field(repr=False)
    patches: np.ndarray = field(repr=False)
    factor: float = 0.0
    label: str = ""

    @property
    def total(self) -> np.ndarray:
        """ERP(t) of the selected surface (W)."""
        areas = self.housing.patches.areas[self.patches]
        return self.factor * (self.normal_velocity ** 2 @ areas)

    @property
    def mean(self) -> float:
        """Mean ERP over the run (W)."""
        return float(np.mean(self.total))

    def max_instant(self) -> tuple[float, float]:
        """Instant T_max of the largest ERP and that ERP.

        Returns
        -------
        tuple of float
            (T_max (s), ERP (W)).
        """
        total = self.total
        i = int(np.argmax(total))
        return float(self.time[i]), float(total[i])

    def field_at(self, time: float | None = None) -> ErpField:
        """ERP per patch at an instant (default T_max).

        Parameters
        ----------
        time : float, optional
            Instant (s); the nearest sample is taken.

        Returns
        -------
        ErpField
            The contour data.
        """
        t = self.max_instant()[0] if time is None else float(time)
        i = int(np.argmin(np.abs(self.time - t)))
        areas = self.housing.patches.areas[self.patches]
        values = np.zeros(len(self.housing.patches.areas))
        values[self.patches] = self.factor * self.normal_velocity[i] ** 2 * areas
        return ErpField(self.housing, values, self.patches,
                        f"{self.label} t = {self.time[i]:.4f} s".strip())

    def plot(self, ax: Axes | None = None, others: Sequence[ErpHistory] = (),
             log: bool | None = None) -> Figure:
        """ERP(t), with T_max marked (and other cases overlaid).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; new figure when omitted.
        others : sequence of ErpHistory, optional
            Further cases.
        log : bool, optional
            Logarithmic ERP axis; default when the cases differ by over 30 times.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_erp_history([self, *others], ax, log)

    def to_arrays(self) -> Arrays:
        """ERP over time and its mean.

        Returns
        -------
        Arrays
            ``erp`` over ``time`` (W) and the scalar ``mean_erp`` (W).
        """
        data = {"erp": (("time",), self.total, "W"), "mean_erp": ((), np.array(self.mean), "W")}
        coords = {"time": ("time", np.asarray(self.time, dtype=float), "s")}
        return Arrays(data, coords, ("mean_erp",))


def erp_history(run: TimeResponse, housing: ReducedHousing | None = None,
                region: Region | None = None, modes: int | None = None, rho: float = RHO_AIR,
                c: float = C_AIR, loss_factor: float = 1.0, convention: ErpConvention = "power",
                label: str = "") -> ErpHistory:
    """ERP(t) from a `TimeResponse` with a flexible housing.

    Parameters
    ----------
    run : TimeResponse
        A run of `simulate` with ``housing="flexible"`` (or the series coupling).
    housing : ReducedHousing, optional
        The housing of the run; default loaded from ``run.info`` (catalog name or
        file, truncated to the run's modes).
    region : Region, optional
        Surface patches taken (default every exterior patch).
    modes : int, optional
        Only the first ``modes`` housing modes contribute (-).
    rho : float, optional
        Air density (kg/m^3).
    c : float, optional
        Speed of sound (m/s).
    loss_factor : float, optional
        Radiation loss factor (-).
    convention : {"power", "eq3"}, optional
        Instantaneous power (default) or eq. 3 applied to v(t) (half).
    label : str, optional
        Name of the case.

    Returns
    -------
    ErpHistory
        Patch normal velocities and ERP over time.
    """
    check_result(run, "run", ("time", "housing_velocity", "info"), "a TimeResponse",
                 "dm.simulate")
    check_housing(housing)
    if label is not None and not isinstance(label, str):
        raise ModelError(f"must be text, got {label!r}", "label")
    if run.housing_velocity is None:
        raise ModelError("the run has no flexible housing: simulate with housing='flexible'",
                         "run")
    check_choice(convention, "convention", values(ErpConvention))
    housing = _run_housing(run) if housing is None else housing
    if housing.n_coordinates != run.housing_velocity.shape[1]:
        raise ModelError(f"the housing has {housing.n_coordinates} coordinates, the run "
                         f"{run.housing_velocity.shape[1]}", "housing")
    selected = patch_mask(housing, region)
    normal = housing.patches.normal_rows()[selected] @ _mode_mask(housing, modes)
    factor = erp_factor(rho, c, loss_factor) * (2.0 if convention == "power" else 1.0)
    return ErpHistory(run.time, run.housing_velocity @ normal.T, housing,
                      np.flatnonzero(selected), factor, label)


def _run_housing(run):
    reference = run.info.get("housing_model")
    if reference is None:
        raise ModelError("the run names no housing model: pass housing=...", "housing")
    housing = ReducedHousing.load(resolve(reference))
    modes = run.info.get("housing_modes", housing.n_modes)
    housing = housing if modes == housing.n_modes else housing.truncated(modes)
    return housing.floating_housing() if run.info.get("housing_mounts") else housing
