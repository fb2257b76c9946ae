"""Mode labels from energy fractions: kind of motion, dominant shaft, whirl, mesh share."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Mapping
    from ..exudyn_model.model import BuiltModel
    from .linearization import Linearization

# model coordinates of a station: ux, uy, uz, rx, ry, rz (x = shaft axis)
GROUPS = {"axial": (0,), "torsion": (3,), "bending XY": (1, 5), "bending YZ": (2, 4)}
"""Coordinate groups of the mode kinds. The names follow the damping article
(KISSsoft, shaft axis called Y): bending XY deflects along the model frame's
first transverse axis (u_y, theta_z), bending YZ along the second (u_z, theta_y)."""


def _group_masks(model) -> dict[tuple[str, str], np.ndarray]:
    masks = {}
    for name, entry in model.registry.shafts.items():
        idx = np.array([model.coordinate_index(st) for st in entry.stations])
        for kind, offsets in GROUPS.items():
            mask = np.zeros(model.n_coordinates, dtype=bool)
            for o in offsets:
                mask[idx + o] = True
            masks[(name, kind)] = mask
    return masks


def lateral_rows(model: BuiltModel,
                 shaft_speeds: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Coordinates u_y, u_z of every shaft station, and the sign of its spin about model +x.

    Parameters
    ----------
    model : BuiltModel
        The model.
    shaft_speeds : mapping of str to float
        Speed of each shaft (rad/s), or anything of the same sign.

    Returns
    -------
    tuple of numpy.ndarray
        (u_y indices, u_z indices, spin sign), one entry per station, full coordinates.
    """
    iy, spin = [], []
    for name, entry in model.registry.shafts.items():
        iy += [model.coordinate_index(st) + 1 for st in entry.stations]
        spin += [np.sign(shaft_speeds[name] * entry.direction)] * len(entry.stations)
    iy = np.array(iy, dtype=int)
    return iy, iy + 1, np.array(spin, dtype=float)


def whirl_labels(turning: np.ndarray, norms: np.ndarray) -> np.ndarray:
    """Forward if the lateral orbits turn with the spin, from their summed turning.

    Parameters
    ----------
    turning : numpy.ndarray
        Per mode, sum over stations of spin * Im(conj(u_y) u_z) (m^2); negative when
        the orbits turn with the spin.
    norms : numpy.ndarray
        Per mode, squared norm of the full shape (same unit): turning below 1e-12 of
        it is no whirl.

    Returns
    -------
    numpy.ndarray of str
        ``"forward"``, ``"backward"`` or ``""``, the shape of ``turning``.
    """
    out = np.where(turning < 0, "forward", "backward").astype("<U8")
    out[np.abs(turning) < 1e-12 * norms] = ""
    return out


def _whirl(model, shapes: np.ndarray, spinning: bool) -> list[str]:
    """Whirl of full-coordinate mode shapes (one per column) at the model's speeds."""
    if not spinning or np.isrealobj(shapes):
        return [""] * shapes.shape[1]
    iy, iz, spin = lateral_rows(model, model.state.shaft_speed)
    turning = spin @ np.imag(np.conj(shapes[iy]) * shapes[iz])
    return whirl_labels(turning, np.sum(np.abs(shapes) ** 2, axis=0)).tolist()


def classify(lin: Linearization, shapes: np.ndarray, frequencies: np.ndarray,
             rigid_limit: float) -> tuple[list, ...]:
    """Kind, dominant shaft, energy fractions, mesh energy share and whirl of each mode.

    Parameters
    ----------
    lin : Linearization
        The linear model (for the full mass and the mesh rows).
    shapes : numpy.ndarray
        Mode shapes in full coordinates, one column per mode.
    frequencies : numpy.ndarray
        Mode frequencies (Hz).
    rigid_limit : float
        Frequencies below this are rigid-body modes (Hz).

    Returns
    -------
    tuple of lists
        (kinds, shafts, energy, mesh_energy, whirl), one entry per mode.
    """
    model = lin.model
    m_full = np.zeros((model.n_coordinates, model.n_coordinates))
    m_full[np.ix_(lin.free, lin.free)] = lin.mass
    k_full = np.zeros_like(m_full)
    k_full[np.ix_(lin.free, lin.free)] = lin.stiffness
    masks = _group_masks(model)
    meshes = {name: (model.mesh_vector(name), entry.stiffness)
              for name, entry in model.registry.meshes.items()}
    spinning = bool(np.any(lin.gyroscopic != 0.0))
    whirls = _whirl(model, shapes, spinning)
    kinds, shafts, energy, mesh_energy, whirl = [], [], [], [], []
    for j, f in enumerate(frequencies):
        phi = shapes[:, j]
        parts = {key: float(np.real(np.vdot(phi * mask, m_full @ (phi * mask))))
                 for key, mask in masks.items()}
        total = sum(parts.values()) or 1.0
        fractions = {key: value / total for key, value in parts.items()}
        shaft, kind = max(fractions, key=fractions.get)
        strain = float(np.real(np.vdot(phi, k_full @ phi))) or 1.0
        mesh_energy.append({name: float(k * abs(c @ phi) ** 2 / strain) for name, (c, k) in meshes.items()})
        kinds.append("rigid" if f < rigid_limit else kind)
        shafts.append(shaft)
        energy.append(fractions)
        whirl.append(whirls[j] if kind.startswith("bending") else "")
    return kinds, shafts, energy, mesh_energy, whirl
