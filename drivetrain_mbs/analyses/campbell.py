"""Campbell diagram: eigenfrequencies against input speed, modes tracked by MAC."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linear_sum_assignment

from .._threads import single_blas
from drivetrain_base.validation import check_int, check_real, check_sequence
from ..components.excitation import OperatingPoint
from ..plotting import plot_campbell
from ..results import Arrays, Tabulated, name_labels, speed_coords
from . import argument_checks as checks
from .argument_checks import check_box, check_optional_operating
from .linearization import Linearization, linearize
from .modal import RIGID_BODY_LIMIT, ModalResult
from .modal_basis import ReducedSweep, reduced_sweep
from .mode_energy import classify, lateral_rows, whirl_labels

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..exudyn_model import BuildOptions
    from ..gearbox import Gearbox


@dataclass(frozen=True)
class Crossing:
    """A mode branch crossing an excitation order line.

    Attributes
    ----------
    mode : int
        Branch index.
    order : str
        Order line name, e.g. ``"G1-G2 x1"``.
    speed : float
        Input speed of the crossing (rad/s).
    frequency : float
        Frequency there (Hz).
    """

    mode: int
    order: str
    speed: float
    frequency: float


@dataclass(frozen=True)
class CampbellResult(Tabulated):
    """Eigenfrequencies of tracked modes against input speed.

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    frequencies : numpy.ndarray
        (n_speeds, n_modes) frequencies of each tracked branch (Hz).
    labels : list of str
        Branch descriptions at the first speed.
    whirl : list of list of str
        Whirl direction per speed and branch.
    orders : dict
        Order line name -> frequency per unit input speed (Hz per rad/s).
    crossings : list of Crossing
        Branch/order intersections inside the speed range.
    mac_min : float
        Smallest MAC between consecutive speeds along the tracked branches (-).
    basis_size : int
        Number of vectors of the reduced basis the speeds were solved on (-); 0 when
        not recorded.
    reduction_error : float
        Largest relative frequency difference from the full problem (-): of the
        tracked frequencies, unreduced solve at ``checked_speeds``; NaN when not measured.
    checked_speeds : numpy.ndarray
        Input speeds at which the full problem was solved (rad/s).
    """

    speeds: np.ndarray
    frequencies: np.ndarray
    labels: list
    whirl: list
    orders: dict
    crossings: list
    mac_min: float
    basis_size: int = 0
    reduction_error: float = math.nan
    checked_speeds: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def plot(self, ax: Axes | None = None) -> Figure:
        """Campbell diagram with the order lines and crossings.

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_campbell(self, ax)

    def to_arrays(self) -> Arrays:
        """Tracked eigenfrequencies against speed, order lines and their crossings.

        Returns
        -------
        Arrays
            Variables over ``speed``, ``branch`` (numbered from 1), ``order``,
            ``crossing`` and ``checked`` (the speeds of the full solves).
        """
        freqs = np.asarray(self.frequencies, dtype=float)
        crossings = self.crossings
        data = {
            "frequency": (("speed", "branch"), freqs, "Hz"),
            "label": (("branch",), np.array(self.labels, dtype=str), "-"),
            "whirl": (("speed", "branch"), np.array(self.whirl, dtype=str).reshape(freqs.shape), "-"),
            "order_slope": (("order",), np.array(list(self.orders.values()), dtype=float),
                            "Hz/(rad/s)"),
            "crossing_order": (("crossing",), np.array([c.order for c in crossings], dtype=str), "-"),
            "crossing_branch": (("crossing",), np.array([c.mode + 1 for c in crossings], dtype=int),
                                "-"),
            "crossing_speed": (("crossing",), np.array([c.speed for c in crossings], dtype=float),
                               "rad/s"),
            "crossing_frequency": (("crossing",), np.array([c.frequency for c in crossings],
                                                           dtype=float), "Hz"),
            "mac_min": ((), np.array(self.mac_min), "-"),
            "basis_size": ((), np.array(self.basis_size), "-"),
            "reduction_error": ((), np.array(self.reduction_error), "-"),
            "checked_speed": (("checked",), np.asarray(self.checked_speeds, dtype=float), "rad/s"),
        }
        coords = dict(speed_coords(self.speeds),
                      branch=("branch", np.arange(1, freqs.shape[1] + 1), "-"),
                      order=("order", name_labels(self.orders), "-"),
                      crossing=("crossing", np.arange(len(crossings)), "-"),
                      checked=("checked", np.arange(len(self.checked_speeds)), "-"))
        table = ("frequency", "label", "crossing_order", "crossing_branch", "crossing_speed",
                 "crossing_frequency", "mac_min", "basis_size", "reduction_error")
        return Arrays(data, coords, table)




@single_blas
def campbell(box: Gearbox, operating: OperatingPoint | None = None, *,
             speeds: ArrayLike | None = None, torque: float | None = None,
             options: BuildOptions | None = None, n_modes: int = 20,
             harmonics: Sequence[int] = (1, 2), basis_size: int | None = None,
             tolerance: float = 1e-5) -> CampbellResult:
    """Campbell diagram with gyroscopic effects and speed-dependent bearings.

    The equations at every speed are projected on the undamped modes of the
    non-rotating system (plus static corrections at speed-dependent bearings) and
    solved together; the full problem is solved at the highest speed (and at the
    largest bearing change) and the basis enlarged until the frequencies there are
    within ``tolerance`` of it (`modal_basis.reduced_sweep`, docs/modal.md). Modes
    are tracked between speeds by their modal assurance criterion.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Operating point (its torque and engine orders; its speed is replaced by
        ``speeds``); default the gearbox's own.
    speeds : sequence of float
        Input speeds (rad/s), ascending (keyword only, as every argument after
        ``operating``).
    torque : float, optional
        Input torque of the static state (N m); default the operating point's.
    options : BuildOptions, optional
        Model options.
    n_modes : int, optional
        Number of branches tracked.
    harmonics : sequence of int, optional
        Mesh harmonics drawn as order lines.
    basis_size : int, optional
        Fixed number of rest modes in the basis (no enlargement; the error against
        the full problem is still measured and reported); default chosen by
        ``tolerance``.
    tolerance : float, optional
        Largest relative frequency error accepted (-): against the full problem at
        the checked speeds, when the basis size is chosen.

    Returns
    -------
    CampbellResult
        Tracked branches, order lines and crossings, the basis size and its error.
    """
    check_box(box)
    operating = check_optional_operating(operating, "campbell")
    speeds, torque, n_modes = _checked(speeds, torque, n_modes, harmonics, basis_size, tolerance)
    op0 = operating if operating is not None else box.operating
    t = (op0.input_torque if op0 else 0.0) if torque is None else float(torque)
    lin = linearize(box, OperatingPoint(speeds[0], t), options=options)
    red = reduced_sweep(lin, speeds, n_modes, n_rest=basis_size, tolerance=tolerance)
    whirl = _sweep_whirl(lin, red, speeds)
    order, mac_min = _track(red.shapes, red.basis.gram)
    freqs = np.take_along_axis(red.frequencies, order, axis=1)
    whirl = np.take_along_axis(whirl, order, axis=1).tolist()
    labels = _labels(lin, red)
    orders = _order_lines(box, harmonics, op0)
    return CampbellResult(speeds, freqs, labels, whirl, orders, _crossings(speeds, freqs, orders),
                          mac_min, red.basis.size, red.error, red.checked_speeds)


def _checked(speeds, torque, n_modes, harmonics, basis_size, tolerance):
    """The arguments of `campbell`, checked before any work (see `arguments`)."""
    speeds = checks.check_speeds(speeds, at_least=2, ascending=True)
    n_modes = check_int(n_modes, "n_modes", minimum=1)
    for i, h in enumerate(check_sequence(harmonics, "harmonics")):
        check_int(h, f"harmonics[{i}]", minimum=1, maximum=20)
    if basis_size is not None:
        check_int(basis_size, "basis_size", minimum=n_modes)
    check_real(tolerance, "tolerance", unit="-", minimum=0.0, strict_minimum=True)
    return speeds, checks.check_torque(torque), n_modes


def _sweep_whirl(lin: Linearization, red: ReducedSweep, speeds: np.ndarray) -> np.ndarray:
    """Whirl of every mode at every speed (n_speeds, n_modes), from the basis rows."""
    model = lin.model
    iy, iz, spin = lateral_rows(model, model.box.topology.speed_ratio)
    full = lin.expand(red.basis.vectors)
    uy, uz = full[iy] @ red.shapes, full[iz] @ red.shapes
    turning = np.einsum("t,stm->sm", spin, np.imag(np.conj(uy) * uz))
    labels = whirl_labels(turning, _norms(red.shapes, red.basis.gram))
    labels[speeds == 0.0] = ""
    return labels


def _norms(shapes: np.ndarray, gram: np.ndarray) -> np.ndarray:
    """Squared norms of the full shapes, (n_speeds, n_modes)."""
    return np.real(np.einsum("srm,srm->sm", np.conj(shapes), gram @ shapes))


def _track(shapes: np.ndarray, gram: np.ndarray) -> tuple[np.ndarray, float]:
    """Order of each speed's modes that follows the previous speed's shapes, and the MAC minimum.

    The MAC matrices of all consecutive speed pairs are formed at once; the
    assignment (largest total MAC) is then made speed by speed.
    """
    norms = _norms(shapes, gram)
    cross = np.conj(shapes[:-1]).transpose(0, 2, 1) @ (gram @ shapes[1:])
    mac = np.abs(cross) ** 2 / (norms[:-1, :, None] * norms[1:, None, :])
    order = np.empty(norms.shape, dtype=int)
    order[0] = np.arange(norms.shape[1])
    mac_min = 1.0
    for i, pair in enumerate(mac):
        tracked = pair[order[i]]
        rows, cols = linear_sum_assignment(-tracked)
        mac_min = min(mac_min, float(tracked[rows, cols].min()))
        order[i + 1] = cols
    return order, mac_min


def _labels(lin: Linearization, red: ReducedSweep) -> list[str]:
    """Descriptions of the branches from their shapes at the first speed."""
    shapes = lin.expand(red.basis.vectors @ red.shapes[0])
    freqs = red.frequencies[0]
    return ModalResult(freqs, shapes, *classify(lin, shapes, freqs, RIGID_BODY_LIMIT), lin).labels


def _order_lines(box, harmonics, op) -> dict[str, float]:
    lines = {}
    for name in box.topology.path_meshes:
        gear = box.meshes[name].gear_a
        ratio = abs(box.topology.speed_ratio[gear.shaft])
        for h in harmonics:
            check_int(h, "harmonics", minimum=1)
            lines[f"{name} x{h}"] = h * gear.teeth * ratio / (2 * math.pi)
    if op is not None and op.excitation is not None:
        for n in op.excitation.orders:
            lines[f"input order {n:g}"] = n / (2 * math.pi)
    return lines


def _crossings(speeds, freqs, orders) -> list[Crossing]:
    out = []
    for name, per_speed in orders.items():
        line = per_speed * speeds
        for j in range(freqs.shape[1]):
            g = freqs[:, j] - line
            for i in np.nonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)[0]:
                a = g[i] / (g[i] - g[i + 1])
                s = speeds[i] + a * (speeds[i + 1] - speeds[i])
                out.append(Crossing(j, name, float(s), float(per_speed * s)))
    return sorted(out, key=lambda c: c.speed)
