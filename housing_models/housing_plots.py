"""Drawing and ParaView export of housing mode shapes (matplotlib imported lazily)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.validation import check_int
from drivetrain_base.errors import ModelError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from .reduced import ReducedHousing


def _shapes(housing):
    if housing.surface is None or len(housing.surface.frequencies) == 0:
        raise ModelError("the housing stores no surface mode shapes", "surface")
    return housing.surface


def plot_mode(housing: ReducedHousing, index: int, ax: Axes | None = None,
              scale: float | None = None) -> Figure:
    """Draw one stored mode shape on the deformed surface, coloured by displacement.

    Drawn with the housing's y axis up (the feet of generated housings point to -y) and
    its z axis (the shafts) running into the picture, seen from the front (z = min).

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    index : int
        Mode number, 0-based.
    ax : matplotlib 3-D Axes, optional
        Target axes; a new figure when omitted.
    scale : float, optional
        Largest drawn displacement as a length; default 5 % of the housing size (m).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors

    s = _shapes(housing)
    k = check_int(index, "index", minimum=0, maximum=len(s.frequencies) - 1)
    u = s.shapes[k].astype(float)
    mag = np.linalg.norm(u, axis=1)
    size = float(np.ptp(s.points, axis=0).max())
    length = 0.05 * size if scale is None else float(scale)
    x = s.points + u * (length / max(mag.max(), 1e-300))
    if ax is None:
        fig = plt.figure(figsize=(7, 6))
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    face = mag[s.triangles].mean(axis=1)
    poly = ax.plot_trisurf(x[:, 0], x[:, 2], x[:, 1], triangles=s.triangles, linewidth=0,
                           antialiased=False, shade=False)
    norm = colors.Normalize(0.0, float(face.max()) or 1.0)
    poly.set_facecolor(cm.viridis(norm(face)))
    ax.set_box_aspect(np.ptp(x[:, [0, 2, 1]], axis=0))
    ax.view_init(elev=25, azim=-60)
    ax.set_xlabel("housing x (m)")
    ax.set_ylabel("housing z (m)")
    ax.set_zlabel("housing y (m)")
    ax.set_title(f"{housing.name}: mode {k + 1}, {s.frequencies[k]:.1f} Hz")
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax, shrink=0.6,
                 label="displacement magnitude (normalised, largest = 1)")
    return fig


def export_vtu(housing: ReducedHousing, path: str | Path, count: int | None = None) -> Path:
    """Write the surface and its mode shapes (point data ``mode_<i>_<f>Hz``) as VTU.

    Parameters
    ----------
    housing : ReducedHousing
        The housing.
    path : str or Path
        Target file (``.vtu``).
    count : int, optional
        Number of modes; all stored shapes by default.

    Returns
    -------
    Path
        The written file.
    """
    import meshio

    s = _shapes(housing)
    n = len(s.frequencies) if count is None else check_int(count, "count", minimum=1,
                                                           maximum=len(s.frequencies))
    data = {f"mode_{i + 1:02d}_{s.frequencies[i]:.1f}Hz": s.shapes[i].astype(np.float64)
            for i in range(n)}
    file = Path(path)
    meshio.Mesh(s.points, [("triangle", s.triangles)], point_data=data).write(str(file))
    return file
