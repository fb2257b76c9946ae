"""The reduced housing alone under the bearing forces of a forced response.

The damping article's route to housing noise: the bearing forces of the
gearbox's forced response (rigid housing) are applied to the housing at the
bearing seats; its response gives the surface velocities. With the housing
coordinates q (`ReducedHousing`), per excitation frequency omega:

    (K - omega^2 M + i omega D) q = sum_b R_b^T (F_b, M_b + r_b x F_b)

with F_b and M_b the complex force and moment on bearing b (housing frame; the
moment from a tilting stiffness), r_b the bearing centre
relative to its bore centre and R_b the bore rows. Unlike the flexible coupling
(`forced_response(..., options=BuildOptions(housing="flexible"))`) the housing
does not act back on the shafts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelError
from ..exudyn_model.housing import load_housing
from ..plotting.erp_plots import plot_housing_response
from ..results import Arrays, Tabulated, speed_coords
from .argument_checks import check_flag, check_housing, check_result

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from housing_models.reduced import ReducedHousing
    from .forced_response import ForcedResponse


@dataclass(frozen=True)
class HousingResponse(Tabulated):
    """Harmonic response of the housing alone, per input speed and source.

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    sources : list of Source
        Excitations of the forced response.
    factors : numpy.ndarray
        Excitation frequency per unit input speed of each source (-).
    housing : ReducedHousing
        The housing.
    housing_response : numpy.ndarray
        Complex amplitudes of the housing coordinates, (n_speeds, n_sources, m)
        (m, rad, -).
    """

    speeds: np.ndarray
    sources: list
    factors: np.ndarray
    housing: object = field(repr=False)
    housing_response: np.ndarray = field(repr=False)

    def excitation_frequencies(self) -> np.ndarray:
        """Frequency of every source at every speed, (n_speeds, n_sources) (Hz)."""
        return np.outer(np.abs(self.speeds), self.factors) / (2 * math.pi)

    def to_arrays(self) -> Arrays:
        """Complex housing coordinates per speed and source, their norm, the frequencies.

        Returns
        -------
        Arrays
            ``housing_response`` over ``speed`` x ``source`` x ``coordinate``
            (m, rad or -, complex), ``amplitude_norm`` over ``speed`` x ``source``
            (2-norm of the coordinates, mixed units), ``excitation_frequency`` (Hz).
        """
        response = np.asarray(self.housing_response)
        data = {"housing_response": (("speed", "source", "coordinate"), response, "m, rad or -"),
                "amplitude_norm": (("speed", "source"), np.linalg.norm(response, axis=2),
                                   "m, rad or -"),
                "excitation_frequency": (("speed", "source"), self.excitation_frequencies(), "Hz")}
        coords = dict(speed_coords(self.speeds),
                      source=("source", np.array([s.name for s in self.sources], dtype=str), "-"),
                      coordinate=("coordinate", np.arange(response.shape[2]), "-"))
        return Arrays(data, coords, ("amplitude_norm",))

    def plot(self, ax: Axes | None = None) -> Figure:
        """Norm of the housing coordinates against input speed, one line per source.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_housing_response(self, ax)


def housing_response(response: ForcedResponse, housing: ReducedHousing | None = None,
                     damping: bool = True) -> HousingResponse:
    """Apply a forced response's bearing forces to the reduced housing alone.

    Parameters
    ----------
    response : ForcedResponse
        Forced response with bearing forces (any housing coupling; the rigid one
        reproduces the damping article's procedure).
    housing : ReducedHousing, optional
        The housing; default the gearbox's ``housing_model``.
    damping : bool, optional
        Use the housing's own damping (`ReducedHousing.damping`).

    Returns
    -------
    HousingResponse
        Housing coordinates per speed and source.
    """
    check_result(response, "response", ("linearization", "bearing_force", "speeds", "sources",
                                        "excitation_frequencies"),
                 "a ForcedResponse", "dm.forced_response")
    housing = check_housing(housing)
    check_flag(damping, "damping")
    model = response.linearization.model
    box = model.box
    if housing is None:
        housing = load_housing(box, model.options)
    if not response.bearing_force:
        raise ModelError("the forced response has no bearing forces (bearings=False)", "response")
    load = _generalized_loads(response, box, housing)              # (n_s, n_src, m)
    omega = 2 * math.pi * response.excitation_frequencies()
    d = housing.damping_matrix() if damping else np.zeros_like(housing.mass)
    q = np.empty_like(load)
    for i in range(omega.shape[0]):
        for j in range(omega.shape[1]):
            w = omega[i, j]
            q[i, j] = np.linalg.solve(housing.stiffness - w * w * housing.mass + 1j * w * d,
                                      load[i, j])
    factors = np.array([s.factor for s in response.sources])
    return HousingResponse(np.asarray(response.speeds), list(response.sources), factors,
                           housing, q)


def _generalized_loads(response, box, housing) -> np.ndarray:
    """sum_b R_b^T (F_b, r_b x F_b) per speed and source."""
    n_s, n_src = response.excitation_frequencies().shape
    out = np.zeros((n_s, n_src, housing.n_coordinates), dtype=complex)
    for name, force in response.bearing_force.items():
        bearing = box.bearings[name]
        bore = housing.bores[bearing.bore_name] if bearing.bore_name in housing.bores else None
        if bore is None:
            raise ModelError(f"housing {housing.name!r} has no bore {bearing.bore_name!r}",
                             f"bearings.{name}.bore")
        r = np.subtract(box.shafts[bearing.shaft].point(bearing.position), bore.position)
        f = np.asarray(force, dtype=complex)
        moments = getattr(response, "bearing_moment", None)
        m = np.zeros_like(f) if moments is None else np.asarray(moments[name], dtype=complex)
        wrench = np.concatenate([f, m + np.cross(np.broadcast_to(r, f.shape), f)], axis=-1)
        out += wrench @ bore.rows
    return out
