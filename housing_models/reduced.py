"""`ReducedHousing`: a Craig-Bampton housing model ready for coupling.

Reduced coordinates q (length m): six per bore, the rigid motion of the
bore's virtual centre node (translations x, y, z (m), then rotations about
x, y, z (rad), in the housing frame, bores in interface order), then the
fixed-interface modal coordinates. The feet are the reference interface:
held fixed (a grounded housing), their rows are zero. Equations of motion
of the grounded housing: M q'' + D q' + K q = sum_b rows_b^T f_b, with f_b
the force and moment (N, N m) on bore b's centre.

A housing on elastic mounts floats: its optional `FloatingTerms` (rigid-body
inertia about the housing-frame origin and its coupling to q) give the
floating model on the coordinates z = (r, q), r the rigid motion of the feet
frame (`floating_matrices`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import scipy.linalg as la

from drivetrain_base.validation import check_instance, check_int, check_name, check_real
from drivetrain_base.errors import ModelError
from drivetrain_base.namemap import NameMap

from .floating import FloatingTerms, floating_housing
from .housing_plots import export_vtu, plot_mode
from .parts import (HousingDamping, InterfacePoint, MeasuringPoint, SurfacePatches, SurfaceShapes,
                    _array)
from .storage import housing_arrays, load_housing, save_housing


def _frequencies(K: np.ndarray, M: np.ndarray, count: int | None) -> np.ndarray:
    """Lowest undamped eigenfrequencies of (K, M), ascending (Hz)."""
    w2 = la.eigh(K, M, eigvals_only=True, subset_by_index=None if count is None else
                 [0, min(count, len(M)) - 1])
    scale = np.max(np.abs(np.diag(K)) / np.abs(np.diag(M)))  # the stiffest coordinate's w^2
    if w2.size and w2[0] < -1e-8 * scale:  # a round-off zero of a rigid-body mode is clipped
        raise ModelError(f"negative eigenvalue w^2 = {w2[0]:.4g} rad^2/s^2 (largest "
                         f"diagonal ratio {scale:.4g}): the stiffness matrix is not positive "
                         "semi-definite", "stiffness")
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


@dataclass(frozen=True, eq=False)
class ReducedHousing:
    """A grounded, Craig-Bampton reduced gearbox housing.

    Parameters
    ----------
    name : str
        Housing name.
    mass : array_like, shape (m, m)
        Reduced mass matrix (kg, kg m, kg m^2 by coordinate).
    stiffness : array_like, shape (m, m)
        Reduced stiffness matrix (N/m, N, N m/rad by coordinate).
    interfaces : sequence of InterfacePoint
        Bores (whose coordinates come first, in this order) and feet.
    patches : SurfacePatches
        Surface patches for radiated power and surface velocities.
    measuring_points : sequence of MeasuringPoint, optional
        Named surface points.
    surface : SurfaceShapes or None, optional
        Mode shapes on the surface for `plot_mode` and `export_vtu`.
    damping : HousingDamping, optional
        Damping model.
    metadata : dict, optional
        Provenance: mesh hash, element types, material, mode count, units, method.
    floating : FloatingTerms or None, optional
        Rigid-body inertia and its coupling to the coordinates, for a housing on
        elastic mounts; None for files reduced before it was stored (schema 1).

    Examples
    --------
    >>> import housing_models
    >>> housing = housing_models.catalog.load("ev_two_stage")
    >>> list(housing.bores)[:3], housing.bore_compliance("B1").shape
    (['B1', 'B2', 'B3'], (6, 6))
    """

    name: str
    mass: np.ndarray
    stiffness: np.ndarray
    interfaces: NameMap[InterfacePoint]
    patches: SurfacePatches
    measuring_points: NameMap[MeasuringPoint] = ()
    surface: SurfaceShapes | None = None
    damping: HousingDamping = field(default_factory=HousingDamping)
    metadata: dict[str, Any] = field(default_factory=dict)
    floating: FloatingTerms | None = None

    def __post_init__(self) -> None:
        check_name(self.name, "name")
        M = _array(self.mass, "mass", (None, None))
        m = len(M)
        K = _array(self.stiffness, "stiffness", (m, m))
        for key, A in (("mass", M), ("stiffness", K)):
            if abs(A - A.T).max() > 1e-9 * abs(A).max():
                raise ModelError("must be symmetric", key)
        object.__setattr__(self, "mass", M)
        object.__setattr__(self, "stiffness", K)
        object.__setattr__(self, "interfaces", self._names(self.interfaces, "interfaces",
                                                           InterfacePoint, 6))
        object.__setattr__(self, "measuring_points", self._names(
            self.measuring_points, "measuring_points", MeasuringPoint, 3))
        check_instance(self.patches, "patches", SurfacePatches, "SurfacePatches")
        if self.patches.rows.shape[2] != m:
            raise ModelError(f"rows must have {m} columns", "patches.rows")
        if self.surface is not None:
            check_instance(self.surface, "surface", SurfaceShapes, "SurfaceShapes")
        check_instance(self.damping, "damping", HousingDamping, "a HousingDamping")
        if not isinstance(self.metadata, dict):
            raise ModelError("must be a dict", "metadata")
        if self.floating is not None:
            check_instance(self.floating, "floating", FloatingTerms, "a FloatingTerms")
            if self.floating.n_coordinates != m:
                raise ModelError(f"the floating terms have {self.floating.n_coordinates} "
                                 f"coordinates, the matrices {m}", "floating.coupling")
        if 6 * len(self.bores) > m:
            raise ModelError(f"{len(self.bores)} bores need at least {6 * len(self.bores)} "
                             f"coordinates, the matrices have {m}", "interfaces")

    def _names(self, items, section: str, cls: type, n_rows: int) -> NameMap:
        values = items.values() if hasattr(items, "values") else items
        out: dict[str, Any] = {}
        for item in values:
            check_instance(item, section, cls, f"a {cls.__name__}")
            if item.name in out:
                raise ModelError("the name is used twice", f"{section}.{item.name}")
            if item.rows.shape != (n_rows, len(self.mass)):
                raise ModelError(f"rows must have shape ({n_rows}, {len(self.mass)})",
                                 f"{section}.{item.name}.rows")
            out[item.name] = item
        return NameMap(out.items())

    # ------------------------------------------------------------------ access
    @property
    def n_coordinates(self) -> int:
        """Number of reduced coordinates m."""
        return len(self.mass)

    @property
    def bores(self) -> NameMap[InterfacePoint]:
        """The bore interfaces, in coordinate order."""
        return NameMap((n, i) for n, i in self.interfaces.items() if i.kind == "bore")

    @property
    def feet(self) -> NameMap[InterfacePoint]:
        """The foot interfaces (the fixed reference)."""
        return NameMap((n, i) for n, i in self.interfaces.items() if i.kind == "foot")

    @property
    def n_modes(self) -> int:
        """Number of fixed-interface modal coordinates (a free housing's six frame
        coordinates, `floating_housing`, are not modes)."""
        return self.n_coordinates - 6 * len(self.bores) - (6 if self.is_free else 0)

    @property
    def is_free(self) -> bool:
        """Whether this is the free housing of `floating_housing` (frame coordinates after
        the bores)."""
        return "floating_frame" in self.metadata

    def coordinate_names(self) -> list[str]:
        """Labels of the reduced coordinates: ``"B1.ux"`` ... ``"B1.rz"``, ``"mode_1"``, ...

        Returns
        -------
        list of str
            One label per coordinate.
        """
        dofs = ("ux", "uy", "uz", "rx", "ry", "rz")
        names = [f"{b}.{d}" for b in self.bores for d in dofs]
        if self.is_free:   # a free housing (`floating_housing`)
            names += [f"frame.{d}" for d in dofs]
        return names + [f"mode_{i + 1}" for i in range(self.n_coordinates - len(names))]

    def bore_slice(self, name: str) -> slice:
        """Coordinates of a bore's virtual node in q.

        Parameters
        ----------
        name : str
            Bore name.

        Returns
        -------
        slice
            Six consecutive coordinates.
        """
        names = list(self.bores)
        if name not in names:
            raise ModelError(f"unknown bore {name!r} (known: {', '.join(names)})", "bore")
        k = names.index(name)
        return slice(6 * k, 6 * k + 6)

    def truncated(self, n_modes: int) -> "ReducedHousing":
        """The same housing with only the lowest ``n_modes`` fixed-interface modes.

        Craig-Bampton bases are nested, so this equals a reduction with fewer modes
        (cheaper to integrate, less accurate). The stored surface mode shapes belong
        to the full model and are dropped; the drawing surface stays (ERP contours).

        Parameters
        ----------
        n_modes : int
            Modal coordinates to keep, at most `n_modes`.

        Returns
        -------
        ReducedHousing
            The truncated housing.
        """

        if self.is_free:
            raise ModelError("truncate the grounded housing, then take its floating_housing()",
                             "n_modes")
        k = 6 * len(self.bores) + check_int(n_modes, "n_modes", minimum=0, maximum=self.n_modes)
        ifs = [replace(i, rows=i.rows[:, :k]) for i in self.interfaces.values()]
        pts = [replace(p, rows=p.rows[:, :k]) for p in self.measuring_points.values()]
        patches = replace(self.patches, rows=self.patches.rows[:, :, :k])
        meta = dict(self.metadata, n_modes=int(n_modes), n_coordinates=k,
                    truncated_from=self.n_modes)
        floating = None if self.floating is None else self.floating.truncated(k)
        return replace(self, mass=self.mass[:k, :k], stiffness=self.stiffness[:k, :k],
                       interfaces=ifs, patches=patches, measuring_points=pts,
                       surface=None if self.surface is None else self.surface.geometry_only(),
                       metadata=meta, floating=floating)

    # ------------------------------------------------------------------ dynamics
    def damping_matrix(self) -> np.ndarray:
        """Reduced damping matrix of the `damping` model (N s/m).

        Returns
        -------
        numpy.ndarray, shape (m, m)
            D.
        """
        return self.damping.matrix(self.mass, self.stiffness)

    def eigenfrequencies(self, count: int | None = None) -> np.ndarray:
        """Undamped eigenfrequencies of the grounded housing (feet fixed) (Hz).

        Parameters
        ----------
        count : int, optional
            Number of lowest frequencies; all by default.

        Returns
        -------
        numpy.ndarray
            Ascending frequencies (Hz).
        """
        return _frequencies(self.stiffness, self.mass, count)

    def floating_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mass, stiffness and damping of the free housing on z = (r, q).

        r (6): rigid motion of the feet frame about the housing-frame origin (m, rad,
        housing frame); q: the Craig-Bampton coordinates relative to the frame. The
        small-motion FFRF equations: M = [[M_rr, M_rq], [M_qr, M_qq]], stiffness on q
        only (rigid motion does not strain the housing); damping: the `damping` model
        on (M, K), so modal damping acts on the free-free modes and not on the
        rigid-body motion (a mass-proportional part would damp it).

        Returns
        -------
        tuple of numpy.ndarray, each shape (6 + m, 6 + m)
            (M, K, D) (kg, N/m, N s/m by coordinate).
        """
        if self.floating is None:
            raise ModelError("the housing has no floating (rigid-body) inertia terms: "
                             "re-reduce it with this version (reduce_housing) for a "
                             "housing on mounts", "floating")
        m = self.n_coordinates
        M = np.zeros((6 + m, 6 + m))
        M[:6, :6], M[:6, 6:], M[6:, :6] = (self.floating.rigid_mass, self.floating.coupling,
                                           self.floating.coupling.T)
        M[6:, 6:] = self.mass
        K = np.zeros_like(M)
        K[6:, 6:] = self.stiffness
        return M, K, self.damping.matrix(M, K)

    def floating_housing(self) -> "ReducedHousing":
        """The housing as a free body on coordinates (absolute bore motions, frame motion
        r, modes), every rows array giving absolute motion (`floating.floating_housing`).

        Returns
        -------
        ReducedHousing
            The free housing (stiffness singular: six rigid-body modes).
        """
        if self.floating is None:
            self.floating_matrices()             # raises the explanation
        return floating_housing(self)

    def free_frequencies(self, count: int | None = None) -> np.ndarray:
        """Undamped eigenfrequencies of the free housing (no mounts): six zeros first (Hz).

        Parameters
        ----------
        count : int, optional
            Number of lowest frequencies; all by default.

        Returns
        -------
        numpy.ndarray
            Ascending frequencies (Hz); the six rigid-body modes come out at zero to
            rounding (K has no rows for r).
        """
        M, K, _ = self.floating_matrices()
        return _frequencies(K, M, count)

    def bore_compliance(self, name: str, frequency: float = 0.0) -> np.ndarray:
        """Compliance of a bore's centre: motion per unit force/moment there, others free.

        C(f) = rows_b (K + i 2 pi f D - (2 pi f)^2 M)^-1 rows_b^T, in the housing frame
        (x, y, z, rot x, rot y, rot z); real at f = 0. Invert it for the housing
        stiffness k_h at the bore (series coupling of the housing-coupling paper).

        Parameters
        ----------
        name : str
            Bore name.
        frequency : float, optional
            Excitation frequency (Hz).

        Returns
        -------
        numpy.ndarray, shape (6, 6)
            Compliance (m/N, m/(N m), rad/N, rad/(N m)); complex for f > 0.
        """
        f = check_real(frequency, "frequency", unit="Hz", minimum=0.0)
        R = self.bores[name].rows if name in self.bores else None
        if R is None:
            raise ModelError(f"unknown bore {name!r} (known: {', '.join(self.bores)})", "bore")
        w = 2 * np.pi * f
        if w == 0.0:
            A = self.stiffness
            return R @ la.solve(A, R.T, assume_a="pos")
        A = self.stiffness - w ** 2 * self.mass + 1j * w * self.damping_matrix()
        return R @ np.linalg.solve(A, R.T.astype(complex))

    # ------------------------------------------------------------------ output
    def plot_mode(self, index: int, ax=None, scale: float | None = None):
        """Draw eigenmode ``index`` (0 = lowest) on the housing surface.

        Parameters
        ----------
        index : int
            Mode number, 0-based, below ``len(surface.frequencies)``.
        ax : matplotlib 3-D Axes, optional
            Where to draw; a new figure when omitted.
        scale : float, optional
            Displacement magnification; default 5 % of the housing size (-).

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_mode(self, index, ax=ax, scale=scale)

    def export_vtu(self, path: str | Path, count: int | None = None) -> Path:
        """Write the surface with mode shapes as point data, for ParaView.

        Parameters
        ----------
        path : str or Path
            Target ``.vtu`` file.
        count : int, optional
            Number of modes; all stored shapes by default.

        Returns
        -------
        Path
            The written file.
        """
        return export_vtu(self, path, count)

    def save(self, path: str | Path) -> Path:
        """Write the housing to one ``.npz`` file (arrays + JSON metadata, no pickle).

        Parameters
        ----------
        path : str or Path
            Target file; ``.npz`` is appended if missing.

        Returns
        -------
        Path
            The written file.
        """
        return save_housing(self, path)

    @classmethod
    def load(cls, path: str | Path) -> "ReducedHousing":
        """Read a housing written by `save`.

        Parameters
        ----------
        path : str or Path
            The ``.npz`` file.

        Returns
        -------
        ReducedHousing
            The housing; `ModelError` for a newer schema or a modified file.
        """
        return load_housing(path, cls)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ReducedHousing):
            return NotImplemented
        a, b = housing_arrays(self), housing_arrays(other)
        return a[1] == b[1] and a[0].keys() == b[0].keys() and all(
            a[0][k].dtype == b[0][k].dtype and np.array_equal(a[0][k], b[0][k]) for k in a[0])

    __hash__ = None
