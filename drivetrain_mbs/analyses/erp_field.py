"""ERP over the housing surface at one speed or instant: contour pictures and VTU files.

The ERP is computed per surface patch; for pictures each triangle of the
housing's drawing surface (`ReducedHousing.surface`) takes the ERP density
(W/m^2) of the patch it belongs to: the nearest patch centroid among the
patches facing the same way (normals within 45 degrees).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelError
from ..plotting.erp_plots import plot_erp_fields
from ..results import Arrays, Tabulated
from .erp_power import erp_db

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike
    from housing_models.reduced import ReducedHousing


@dataclass(frozen=True)
class ErpField(Tabulated):
    """ERP of every surface patch at one operating state.

    Attributes
    ----------
    housing : ReducedHousing
        The housing.
    values : numpy.ndarray
        ERP per patch of ``housing.patches``, zero outside the selection (W).
    patches : numpy.ndarray
        Indices of the selected patches (-).
    title : str
        What the field shows (case, speed or instant).
    """

    housing: object = field(repr=False)
    values: np.ndarray = field(repr=False)
    patches: np.ndarray = field(repr=False)
    title: str = ""

    @property
    def total(self) -> float:
        """ERP of the selected patches (W)."""
        return float(self.values.sum())

    @property
    def density(self) -> np.ndarray:
        """ERP per unit area of every patch (W/m^2)."""
        return self.values / self.housing.patches.areas

    def triangle_density(self) -> np.ndarray:
        """ERP density on each triangle of the drawing surface (W/m^2).

        Returns
        -------
        numpy.ndarray, shape (n_triangles,)
            Density of the triangle's patch among the selected ones; NaN where no
            selected patch faces the triangle within two patch sizes.
        """
        owner, distance = triangle_patches(self.housing, self.patches)
        size = 2.0 * np.sqrt(np.median(self.housing.patches.areas[self.patches]))
        out = self.density[self.patches][owner]
        out[distance > size] = np.nan
        return out

    def to_vtu(self, path: str | Path) -> Path:
        """Write the drawing surface with the ERP density as cell data (ParaView).

        Parameters
        ----------
        path : str or Path
            Target file (``.vtu``).

        Returns
        -------
        Path
            The written file; cell data ``erp_density_W_m2`` and ``erp_dB_m2``
            (level of the density re 1e-12 W per m^2).
        """
        import meshio

        s = _surface(self.housing)
        dens = self.triangle_density()
        with np.errstate(invalid="ignore"):
            level = np.where(dens > 0, erp_db(np.maximum(np.nan_to_num(dens), 1e-300)), np.nan)
        file = Path(path)
        meshio.Mesh(np.asarray(s.points, dtype=float), [("triangle", s.triangles)],
                    cell_data={"erp_density_W_m2": [dens], "erp_dB_m2": [level]}).write(str(file))
        return file

    def plot(self, ax: Axes | None = None, vmax: float | None = None, db: bool = True) -> Figure:
        """Contour of the ERP density on the housing surface (Figure 14 style).

        Parameters
        ----------
        ax : matplotlib 3-D Axes, optional
            Where to draw; new figure when omitted.
        vmax : float, optional
            Top of the colour scale (W/m^2); default the largest density.
        db : bool, optional
            Colour by level (dB re 1 pW/m^2, 40 dB range) rather than linearly.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_erp_fields([self], axes=None if ax is None else [ax], vmax=vmax, db=db)

    def to_arrays(self) -> Arrays:
        """ERP and ERP density of every patch, and the selection's total.

        Returns
        -------
        Arrays
            ``erp`` (W) and ``erp_density`` (W/m^2) over ``patch``, ``selected``
            (1 for the selected patches, -), the scalar ``total_erp`` (W).
        """
        n = len(self.values)
        selected = np.zeros(n)
        selected[np.asarray(self.patches, dtype=int)] = 1.0
        data = {"erp": (("patch",), np.asarray(self.values, dtype=float), "W"),
                "erp_density": (("patch",), self.density, "W/m^2"),
                "selected": (("patch",), selected, "-"),
                "total_erp": ((), np.array(self.total), "W")}
        return Arrays(data, {"patch": ("patch", np.arange(n), "-")}, ("total_erp",))


def _surface(housing):
    if housing.surface is None:
        raise ModelError("the housing stores no drawing surface", "surface")
    return housing.surface


def triangle_patches(housing: ReducedHousing,
                     candidates: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The patch each drawing-surface triangle belongs to.

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    candidates : array_like of int, optional
        Patches to choose from (default all).

    Returns
    -------
    tuple of numpy.ndarray, shape (n_triangles,)
        Index into ``candidates`` of each triangle's patch, and the distance of
        its centroid from the triangle's (m).
    """
    from scipy.spatial import cKDTree
    s = _surface(housing)
    p = np.asarray(s.points, dtype=float)[s.triangles]
    centroid = p.mean(axis=1)
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1), 1e-300)[:, None]
    patches = housing.patches
    idx = np.arange(len(patches.areas)) if candidates is None else np.asarray(candidates)
    k = min(12, len(idx))
    dist, near = cKDTree(np.asarray(patches.centroids, dtype=float)[idx]).query(centroid, k=k)
    dist, near = dist.reshape(len(centroid), k), near.reshape(len(centroid), k)
    align = np.einsum("tk,tjk->tj", normal, np.asarray(patches.normals, dtype=float)[idx][near])
    # drawing-surface triangles may be wound either way: compare |n . n_patch|
    facing = np.abs(align) > np.cos(np.pi / 4)
    first = np.argmax(facing, axis=1)
    rows = np.arange(len(near))
    return near[rows, first], np.where(facing.any(axis=1), dist[rows, first], np.inf)
