"""The axes a plot draws on: the caller's, or those of a new figure (matplotlib imported lazily)."""

from __future__ import annotations


def given_or_new(ax, figsize: tuple[float, float], **subplot_kw):
    """The given Axes, or the Axes of a new figure.

    Parameters
    ----------
    ax : matplotlib Axes or None
        Where the caller wants the plot; None for a new figure.
    figsize : tuple of float
        Size of the new figure (inch).
    **subplot_kw : dict, optional
        Passed to the new Axes (e.g. ``projection="polar"``).

    Returns
    -------
    matplotlib.axes.Axes
        The Axes to draw on.
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt
    return plt.subplots(figsize=figsize, subplot_kw=subplot_kw or None)[1]


def given_or_grid(axes, rows: int, columns: int, figsize: tuple[float, float]):
    """The given Axes, or the ``rows x columns`` Axes of a new figure, flat in row order.

    Parameters
    ----------
    axes : sequence of matplotlib Axes or None
        Where the caller wants the plots; None for a new figure.
    rows, columns : int
        Grid of the new figure (one of them is 1 for a row or a column of plots).
    figsize : tuple of float
        Size of the new figure (inch).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        The Axes to draw on.
    """
    if axes is not None:
        return axes
    import matplotlib.pyplot as plt
    return plt.subplots(rows, columns, figsize=figsize, squeeze=False)[1].ravel()
