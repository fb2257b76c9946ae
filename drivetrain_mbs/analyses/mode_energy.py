"""Mode labels from energy fractions: kind of motion, dominant shaft, whirl, mesh share."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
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


def _whirl(model, shape: np.ndarray, spinning: bool) -> str:
    """Forward if the lateral orbits turn with the spin (about model +x)."""
    if not spinning or np.isrealobj(shape):
        return ""
    total = 0.0
    for name, entry in model.registry.shafts.items():
        spin = np.sign(model.state.shaft_speed[name] * entry.direction)
        for st in entry.stations:
            u = model.station_coordinates(st, shape)
            total += spin * float(np.imag(np.conj(u[1]) * u[2]))
    if abs(total) < 1e-12 * float(np.vdot(shape, shape).real):
        return ""
    return "forward" if total < 0 else "backward"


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
        whirl.append(_whirl(model, phi, spinning) if kind.startswith("bending") else "")
    return kinds, shafts, energy, mesh_energy, whirl
