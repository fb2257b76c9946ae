"""The ground of a model: its body, node and rigid markers."""

from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ii
from numpy.typing import ArrayLike


class Ground:
    """Ground body, ground node and coordinate marker of a system.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system the ground items are added to.

    Attributes
    ----------
    body : int
        Exudyn `ObjectGround`.
    node : int
        Exudyn `NodePointGround`.
    coordinate : int
        Coordinate marker on the ground node (for coordinate constraints and springs).
    """

    def __init__(self, mbs: exu.MainSystem) -> None:
        self.body = mbs.AddObject(ii.ObjectGround())
        self.node = mbs.AddNode(ii.NodePointGround())
        self.coordinate = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=self.node, coordinate=0))
        self._mbs = mbs

    def marker_at(self, point: ArrayLike) -> int:
        """Rigid-body marker on the ground at a point.

        Parameters
        ----------
        point : array_like, shape (3,)
            Position in the model frame (m).

        Returns
        -------
        int
            The new `MarkerBodyRigid`.
        """
        return self._mbs.AddMarker(ii.MarkerBodyRigid(bodyNumber=self.body,
                                                      localPosition=[float(c) for c in point]))
