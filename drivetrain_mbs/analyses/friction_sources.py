"""Flank friction as harmonic excitation of the linear model.

A mesh with `GearPair.friction` loads its two gears with Q(t) = F(t) sum_j r_j(phi) g_j
(`drivetrain_mbs.exudyn_model.mesh_friction`: the friction force across the line of
action, its moments about the pitch line and about the line of action, per unit normal
force F). About the static state, F = F_0 + f(t), the first-order excitation is the
static force times the harmonics of the ratios,

    Q_h = F_0 sum_j r_{j,h} g_j   at h times the mesh frequency,

one `Source` of kind ``"friction"`` per mesh harmonic h >= 1. Left out (stated, not
hidden): the mean ratios times the dynamic mesh force, r_{j,0} f(t), a small change of
the system matrix (mu times the ratio of the mean friction arm to the base radius,
below 1 % for mu <= 0.1), and the products f(t) r_{j,h}, of second order in the
vibration. The time-domain load (`BuildOptions(mesh_model="nonlinear")` and a
transient run) carries both; `tests/test_flank_friction.py` compares the two.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .harmonic_solver import ZERO_HARMONIC, Source

if TYPE_CHECKING:
    from ..exudyn_model.model import BuiltModel
    from .linearization import Linearization


def friction_sources(lin: Linearization, harmonics: int) -> list[Source]:
    """Harmonic friction loads of every loaded mesh with flank friction.

    Parameters
    ----------
    lin : Linearization
        The linear model; its model carries the friction of each mesh
        (`FrictionEntry`, built for pairs with `GearPair.friction`).
    harmonics : int
        Number of mesh harmonics (-).

    Returns
    -------
    list of Source
        ``"<mesh> friction x<h>"`` for h = 1..harmonics of each such mesh, kind
        ``"friction"``, load F_0 sum_j r_{j,h} g_j in reduced coordinates (N, N m).
    """
    model, box = lin.model, lin.model.box
    out = []
    for name, pair in box.meshes.items():
        entry = model.registry.meshes[name].friction
        if entry is None:
            continue
        # the contact solution has 180 samples: up to 89 harmonics, forced_response asks <= 20
        ratios = np.vstack(list(entry.curve.ratios(harmonics).values()))
        full = friction_loads(model, name)
        force = abs(float(lin.static.mesh_forces[name]))
        gear = pair.gear_a
        ratio = abs(box.topology.speed_ratio[gear.shaft])
        scale = float(np.max(np.abs(ratios)))
        for h in range(1, harmonics + 1):
            load = force * (ratios[:, h] @ full)[lin.free]
            out.append(Source(f"{name} friction x{h}", "friction", name,
                              h * gear.teeth * ratio, load.astype(complex),
                              zero=bool(np.max(np.abs(ratios[:, h])) <= ZERO_HARMONIC * scale)))
    return out


def friction_loads(model: BuiltModel, name: str) -> np.ndarray:
    """The friction load vectors g_j of a mesh in the model's full coordinates.

    Parameters
    ----------
    model : BuiltModel
        The model.
    name : str
        Mesh name (with flank friction).

    Returns
    -------
    numpy.ndarray, shape (3, n_coordinates)
        Force, pitch-moment and tilt-moment rows (N, N m per unit).
    """
    mesh = model.registry.meshes[name]
    out = np.zeros((3, model.n_coordinates))
    for k, gear in enumerate(mesh.gears):
        i = model.coordinate_index(model.registry.gears[gear].station)
        out[:, i:i + 6] += mesh.friction.vectors[:, 6 * k:6 * k + 6]
    return out
