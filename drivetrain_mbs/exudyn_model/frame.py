"""The model frame: x along the (parallel) shaft axes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class ModelFrame:
    """Rotation between the housing frame and the model frame.

    All shafts of a gearbox are parallel (the gearbox checks it), so the model
    frame takes their common axis as x; nodes then carry small rotations
    about the axis (torsion) and about y, z (tilts) without a reference
    rotation, and Tait-Bryan node coordinates stay far from their singularity.

    Attributes
    ----------
    rotation : numpy.ndarray, shape (3, 3)
        Rows are the model axes in housing coordinates: v_model = rotation @ v_housing.
    """

    rotation: np.ndarray

    @classmethod
    def for_axis(cls, axis: ArrayLike) -> ModelFrame:
        """Frame whose x axis is ``axis`` (y along the housing axis least aligned with it).

        Parameters
        ----------
        axis : array_like, shape (3,)
            Common shaft axis in the housing frame (-).

        Returns
        -------
        ModelFrame
            The frame.
        """
        e_x = np.asarray(axis, dtype=float)
        e_x = e_x / np.linalg.norm(e_x)
        helper = np.eye(3)[int(np.argmin(np.abs(e_x)))]
        e_y = helper - helper.dot(e_x) * e_x
        e_y /= np.linalg.norm(e_y)
        return cls(np.vstack([e_x, e_y, np.cross(e_x, e_y)]))

    def to_model(self, vector: ArrayLike) -> np.ndarray:
        """Housing-frame vector or point (m or -) in model coordinates.

        Parameters
        ----------
        vector : array_like, shape (3,) or (n, 3)
            Housing-frame coordinates (m or -).

        Returns
        -------
        numpy.ndarray
            Model-frame coordinates.
        """
        return _real_or_complex(vector) @ self.rotation.T

    def to_housing(self, vector: ArrayLike) -> np.ndarray:
        """Model-frame vector or point (m or -) in housing coordinates.

        Parameters
        ----------
        vector : array_like, shape (3,) or (n, 3)
            Model-frame coordinates (m or -).

        Returns
        -------
        numpy.ndarray
            Housing-frame coordinates.
        """
        return _real_or_complex(vector) @ self.rotation


def _real_or_complex(vector: ArrayLike) -> np.ndarray:
    """Float array, or complex when the input is (harmonic amplitudes keep their phase)."""
    array = np.asarray(vector)
    return array.astype(complex if np.iscomplexobj(array) else float, copy=False)
