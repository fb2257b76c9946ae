"""Campbell diagram: eigenfrequencies against input speed, modes tracked by MAC."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import eigh
from scipy.optimize import linear_sum_assignment

from .._threads import single_blas
from drivetrain_base.validation import check_int, check_sequence
from ..components.excitation import OperatingPoint
from ..errors import ModelError
from ..plotting import plot_campbell
from ..results import Arrays, Tabulated, name_labels, speed_coords
from . import argument_checks as checks
from .argument_checks import check_box, check_optional_operating
from .linearization import Linearization, linearize
from .modal import _complex_modes, modes_of
from .mode_energy import _whirl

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
    """

    speeds: np.ndarray
    frequencies: np.ndarray
    labels: list
    whirl: list
    orders: dict
    crossings: list
    mac_min: float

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
            Variables over ``speed``, ``branch`` (numbered from 1), ``order`` and
            ``crossing``.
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
        }
        coords = dict(speed_coords(self.speeds),
                      branch=("branch", np.arange(1, freqs.shape[1] + 1), "-"),
                      order=("order", name_labels(self.orders), "-"),
                      crossing=("crossing", np.arange(len(crossings)), "-"))
        table = ("frequency", "label", "crossing_order", "crossing_branch", "crossing_speed",
                 "crossing_frequency", "mac_min")
        return Arrays(data, coords, table)




@single_blas
def campbell(box: Gearbox, operating: OperatingPoint | None = None, *,
             speeds: ArrayLike | None = None, torque: float | None = None,
             options: BuildOptions | None = None, n_modes: int = 20,
             harmonics: Sequence[int] = (1, 2), basis_size: int | None = None) -> CampbellResult:
    """Campbell diagram with gyroscopic effects and speed-dependent bearings.

    The equations at every speed are projected on the undamped modes of the
    non-rotating system (``basis_size`` of them, default 3 n_modes, at least 60);
    modes are tracked between speeds by their modal assurance criterion.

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
        Number of projection modes.

    Returns
    -------
    CampbellResult
        Tracked branches, order lines and crossings.
    """
    check_box(box)
    operating = check_optional_operating(operating, "campbell")
    speeds, torque, n_modes = _checked(speeds, torque, n_modes, harmonics, basis_size)
    op0 = operating if operating is not None else box.operating
    t = (op0.input_torque if op0 else 0.0) if torque is None else float(torque)
    lin = linearize(box, OperatingPoint(speeds[0], t), options=options)
    basis = _basis(lin, basis_size or max(3 * n_modes, 60))
    freqs, shapes, whirl = _sweep(lin, basis, speeds, n_modes)
    freqs, shapes, whirl, mac_min = _track(freqs, shapes, whirl)
    labels = modes_of(lin).labels[:n_modes]
    orders = _order_lines(box, harmonics, op0)
    return CampbellResult(speeds, freqs, labels, whirl, orders,
                          _crossings(speeds, freqs, orders), mac_min)


def _checked(speeds, torque, n_modes, harmonics, basis_size):
    """The arguments of `campbell`, checked before any work (see `arguments`)."""
    speeds = checks.check_speeds(speeds, at_least=2, ascending=True)
    n_modes = check_int(n_modes, "n_modes", minimum=1)
    for i, h in enumerate(check_sequence(harmonics, "harmonics")):
        check_int(h, f"harmonics[{i}]", minimum=1, maximum=20)
    if basis_size is not None:
        check_int(basis_size, "basis_size", minimum=n_modes)
    return speeds, checks.check_torque(torque), n_modes


def _basis(lin: Linearization, size: int) -> np.ndarray:
    w2, vectors = eigh(lin.stiffness, lin.mass)
    return vectors[:, :min(size, len(w2))]


def _sweep(lin: Linearization, basis: np.ndarray, speeds: np.ndarray, n_modes: int):
    g_unit = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
    m_r = basis.T @ lin.mass @ basis
    g_r = basis.T @ g_unit @ basis
    freqs, shapes, whirl = [], [], []
    for s in speeds:
        k_r = basis.T @ lin.stiffness_at_speed(s) @ basis
        f, x = _complex_modes(m_r, s * g_r + basis.T @ lin.damping @ basis, k_r)
        if len(f) < n_modes:
            raise ModelError(f"only {len(f)} modes available, fewer than n_modes", "n_modes")
        full = lin.expand(basis @ x[:, :n_modes])
        freqs.append(f[:n_modes])
        shapes.append(full)
        whirl.append([_whirl(lin.model, full[:, j], s != 0.0) for j in range(n_modes)])
    return np.array(freqs), shapes, whirl


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    num = np.abs(a.conj().T @ b) ** 2
    return num / np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))


def _track(freqs, shapes, whirl):
    """Reorder each speed's modes to follow the previous speed's shapes."""
    out_f, out_w = [freqs[0]], [whirl[0]]
    previous = shapes[0]
    mac_min = 1.0
    for f, x, w in zip(freqs[1:], shapes[1:], whirl[1:]):
        mac = _mac(previous, x)
        rows, cols = linear_sum_assignment(-mac)
        mac_min = min(mac_min, float(mac[rows, cols].min()))
        out_f.append(f[cols])
        out_w.append([w[c] for c in cols])
        previous = x[:, cols]
    return np.array(out_f), previous, out_w, mac_min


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
