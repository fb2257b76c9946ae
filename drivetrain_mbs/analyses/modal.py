"""Modal analysis: eigenfrequencies, labelled mode shapes, critical input speeds."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eig, eigh

from drivetrain_base.text_table import table
from drivetrain_base.validation import check_real
from .._threads import single_blas
from ..errors import ModelError, SolverError
from ..plotting import plot_frequencies, plot_mode
from ..results import Arrays, name_labels
from .argument_checks import check_flag
from .linearization import Linearization, linearize
from .mode_energy import classify

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..components.excitation import OperatingPoint
    from ..exudyn_model import BuildOptions
    from ..gearbox import Gearbox

RIGID_BODY_LIMIT = 0.5
"""Modes below this frequency are reported as rigid-body modes (Hz)."""


@dataclass(frozen=True)
class ModalResult:
    """Eigenfrequencies and mode shapes of a gearbox at an operating point.

    Attributes
    ----------
    frequencies : numpy.ndarray
        Natural frequencies, ascending (Hz); damped frequencies when gyroscopic
        or damping terms are included.
    shapes : numpy.ndarray
        Mode shapes in full model coordinates, one column per mode (real
        without gyroscopics, complex with).
    kinds : list of str
        Dominant motion of each mode: ``"torsion"``, ``"axial"``,
        ``"bending XY"``, ``"bending YZ"`` or ``"rigid"``.
    shafts : list of str
        Shaft carrying most of each mode's kinetic energy.
    energy : list of dict
        Per mode, kinetic-energy fraction by (shaft, kind) (-).
    mesh_energy : list of dict
        Per mode, strain-energy fraction of each mesh (-).
    whirl : list of str
        ``"forward"``, ``"backward"`` or ``""`` (no lateral motion or no spin).
    linearization : Linearization
        The linear model the modes belong to.
    """

    frequencies: np.ndarray
    shapes: np.ndarray
    kinds: list
    shafts: list
    energy: list
    mesh_energy: list
    whirl: list
    linearization: Linearization

    @property
    def labels(self) -> list[str]:
        """Descriptions in the damping article's Table 4 style, e.g. ``"Axial: intermediate"``."""
        return [kind if kind == "rigid" else f"{kind[0].upper()}{kind[1:]}: {shaft}"
                + (f" ({w})" if w else "")
                for kind, shaft, w in zip(self.kinds, self.shafts, self.whirl)]

    def critical_speeds(self, mesh: str | None = None, harmonic: int = 1) -> np.ndarray:
        """Input speeds at which a mesh harmonic excites each mode (rad/s).

        Parameters
        ----------
        mesh : str, optional
            Mesh name; default the first mesh on the torque path.
        harmonic : int, optional
            Mesh harmonic h >= 1.

        Returns
        -------
        numpy.ndarray
            omega_in = 2 pi f / (h z_A |omega_A / omega_in|) for each mode (rad/s).
        """
        box = self.linearization.model.box
        if not box.meshes:
            raise ModelError("the gearbox has no mesh", "mesh")
        path = box.topology.path_meshes
        name = mesh if mesh is not None else (path[0] if path else next(iter(box.meshes)))
        if name not in box.meshes:
            raise ModelError(f"unknown mesh {name!r}", "mesh")
        if not (isinstance(harmonic, int) and harmonic >= 1):
            raise ModelError("must be a whole number >= 1", "harmonic")
        gear = box.meshes[name].gear_a
        ratio = abs(box.topology.speed_ratio[gear.shaft])
        return 2 * math.pi * self.frequencies / (harmonic * gear.teeth * ratio)

    def table(self, mesh: str | None = None, harmonic: int = 1) -> str:
        """Table of modes: frequency, critical input speed, description, mesh energy.

        Parameters
        ----------
        mesh : str, optional
            Mesh whose order maps frequencies to speeds; default the first.
        harmonic : int, optional
            Mesh harmonic.

        Returns
        -------
        str
            Plain-text table like the damping article's Table 4.
        """
        speeds = (self.critical_speeds(mesh, harmonic) * 30 / math.pi
                  if self.linearization.model.box.meshes else np.full(len(self.frequencies), np.nan))
        rows = []
        for i, (f, n, label, me) in enumerate(zip(self.frequencies, speeds, self.labels,
                                                  self.mesh_energy)):
            share = max(me.values()) if me else 0.0
            rows.append([i + 1, f"{f:.1f}", f"{n:.1f}", label, f"{100 * share:.1f}"])
        return table(["mode", "frequency Hz", "speed rpm", "description", "mesh energy %"], rows)

    def plot_mode(self, index: int, axes: Sequence[Axes] | None = None) -> Figure:
        """Draw one mode shape along the shafts.

        Parameters
        ----------
        index : int
            Mode index (0-based).
        axes : sequence of matplotlib Axes, optional
            One per shaft; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_mode(self, index, axes)

    def to_arrays(self) -> Arrays:
        """Eigenfrequencies, mode descriptions, mesh energy shares and critical speeds.

        Returns
        -------
        Arrays
            Variables over ``mode`` (numbered from 1) and ``mesh``.
        """
        n = len(self.frequencies)
        box = self.linearization.model.box
        meshes = list(box.meshes)
        energy = np.array([[me.get(name, 0.0) for name in meshes] for me in self.mesh_energy])
        critical = (np.column_stack([self.critical_speeds(name, 1) for name in meshes])
                    if meshes else np.zeros((n, 0)))
        data = {
            "frequency": (("mode",), np.asarray(self.frequencies, dtype=float), "Hz"),
            "label": (("mode",), np.array(self.labels, dtype=str), "-"),
            "kind": (("mode",), np.array(self.kinds, dtype=str), "-"),
            "shaft": (("mode",), np.array(self.shafts, dtype=str), "-"),
            "whirl": (("mode",), np.array(self.whirl, dtype=str), "-"),
            "mesh_energy": (("mode", "mesh"), energy.reshape(n, len(meshes)), "-"),
            "critical_speed": (("mode", "mesh"), critical.reshape(n, len(meshes)), "rad/s"),
        }
        coords = {"mode": ("mode", np.arange(1, n + 1), "-"), "mesh": ("mesh", name_labels(meshes), "-")}
        return Arrays(data, coords, tuple(data))

    def plot(self, index: int | None = None,
             axes: Sequence[Axes] | None = None) -> Figure:
        """Eigenfrequencies of the modes, or the shape of one mode.

        Parameters
        ----------
        index : int, optional
            Mode to draw (see `plot_mode`); default a chart of all eigenfrequencies.
        axes : matplotlib Axes or sequence of Axes, optional
            Where to draw; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_frequencies(self, axes) if index is None else self.plot_mode(index, axes)


@single_blas
def modal(box: Gearbox, operating: OperatingPoint | None = None, *,
          options: BuildOptions | None = None, max_frequency: float = 10_000.0,
          gyroscopic: bool = True) -> ModalResult:
    """Eigenfrequencies and labelled mode shapes at an operating point.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    operating : OperatingPoint, optional
        Speed (gyroscopic terms) and torque (static state); default the model's own.
    options : BuildOptions, optional
        Model options (discretization, boundaries).
    max_frequency : float, optional
        Highest frequency reported (Hz).
    gyroscopic : bool, optional
        Include the gyroscopic terms of the spinning shafts, gears and disks.

    Returns
    -------
    ModalResult
        Modes up to ``max_frequency``.
    """
    check_real(max_frequency, "max_frequency", unit="Hz", minimum=0.0, strict_minimum=True)
    check_flag(gyroscopic, "gyroscopic")
    return modes_of(linearize(box, operating, options=options), max_frequency, gyroscopic)


def modes_of(lin: Linearization, max_frequency: float = 10_000.0,
             gyroscopic: bool = True) -> ModalResult:
    """Modes of a linearization (see `modal`).

    Parameters
    ----------
    lin : Linearization
        The linear model.
    max_frequency : float, optional
        Highest frequency reported (Hz).
    gyroscopic : bool, optional
        Include the gyroscopic matrix.

    Returns
    -------
    ModalResult
        The modes.
    """
    spinning = gyroscopic and np.any(lin.gyroscopic != 0.0)
    if spinning or np.any(lin.damping != 0.0):
        freqs, reduced = _complex_modes(lin.mass, lin.damping + (lin.gyroscopic if spinning else 0.0),
                                        lin.stiffness)
    else:
        freqs, reduced = _real_modes(lin.mass, lin.stiffness)
    keep = freqs <= max_frequency
    freqs, reduced = freqs[keep], reduced[:, keep]
    shapes = lin.expand(reduced)
    kinds, shafts, energy, mesh_energy, whirl = classify(lin, shapes, freqs, RIGID_BODY_LIMIT)
    return ModalResult(freqs, shapes, kinds, shafts, energy, mesh_energy, whirl, lin)


def _real_modes(m: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    try:
        w2, vectors = eigh(k, m)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"eigenvalue problem failed: {exc}", cause="eigen") from None
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi), vectors


def _complex_modes(m: np.ndarray, c: np.ndarray, k: np.ndarray, *,
                   scale: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Quadratic eigenproblem (s^2 M + s C + K) x = 0 in first-order form.

    ``scale`` (rad/s) sets the rigid-body threshold of `_select_modes`; default the
    largest eigenvalue modulus of this problem.
    """
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)],
                  [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    try:
        s, vectors = eig(a)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"eigenvalue problem failed: {exc}", cause="eigen") from None
    return _select_modes(s, vectors[:n], np.abs(s).max() if scale is None else scale)


def _select_modes(s: np.ndarray, vectors: np.ndarray,
                  scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (Hz) and unit shapes of first-order eigenpairs, ascending.

    One eigenvalue of each conjugate pair is kept; eigenvalues below 1e-7 ``scale``
    are rigid-body modes (0 Hz, their shapes an orthonormal basis of the span, as
    they appear twice); overdamped (real) ones are dropped. ``vectors`` are the
    displacement parts of the eigenvectors.
    """
    zero = np.abs(s) < 1e-7 * scale
    keep = (s.imag > 1e-9 * scale) & ~zero  # one of each conjugate pair
    rigid = _independent(vectors[:, zero])
    vectors = np.hstack([rigid, vectors[:, keep]])
    freqs = np.concatenate([np.zeros(rigid.shape[1]), np.abs(s[keep].imag) / (2 * math.pi)])
    order = np.argsort(freqs)
    freqs, vectors = freqs[order], vectors[:, order]
    vectors = vectors / np.linalg.norm(vectors, axis=0)
    return freqs, vectors


def _independent(vectors: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the span of some vectors (rigid-body modes appear twice)."""
    if vectors.shape[1] == 0:
        return vectors.astype(complex)
    u, sv, _ = np.linalg.svd(vectors, full_matrices=False)
    return u[:, sv > 1e-8 * sv.max()].astype(complex)
