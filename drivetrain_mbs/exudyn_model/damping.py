"""Damping of a time integration: a `DampingSpec` applied to the built model.

The frequency-domain analyses add a `DampingSpec` to the linearized matrices
(`DampingSpec.matrix`); a time integration needs the same damping on the Exudyn
items, so that both domains describe one model:

- shaft Kelvin-Voigt damping k_w K_s joins the gyroscopic matrix in the damping
  matrix of each shaft's constant-matrix element (same nodes);
- bearing damping replaces the spring-dampers' damping matrices;
- mesh damping replaces the mesh laws' coefficient (mean value, proportional to
  the stiffness for the ``time_varying`` model);
- a flexible housing, and the static housing of the coupled series coupling
  (`housing.static_damping`), keep their own damping unless
  ``DampingSpec.housing`` is False; the per-bore series coupling puts each
  bearing's damping in series with its bore's (`series_damping`).

Outside time integration the builder's values (the components' own damping)
are restored.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..components.gearing.mesh_damping import mesh_damping
from .mesh_law import MeshLaw
from .phase import Phase
from .registry import ShaftEntry


def shaft_damping_block(model: BuiltModel, entry: ShaftEntry,
                        spec: DampingSpec | None) -> np.ndarray | None:
    """Kelvin-Voigt damping of one shaft's stations (N s/m, N m s/rad), or None.

    Parameters
    ----------
    model : BuiltModel
        The model.
    entry : ShaftEntry
        The shaft's registry entry.
    spec : DampingSpec or None
        The damping; None for none.

    Returns
    -------
    numpy.ndarray or None
        Block over the shaft's station coordinates.
    """
    if spec is None or not any(spec.shaft):
        return None
    idx = model.station_indices(entry.stations)
    block = np.zeros((len(idx), len(idx)))
    for k_w, group in zip(spec.shaft, ("bending", "torsion", "axial")):
        if k_w:
            block += k_w * model.shaft_stiffness(group)[np.ix_(idx, idx)]
    return block


def set_bearing_damping(model: BuiltModel, phase: Phase, spec: DampingSpec | None) -> None:
    """Bearing spring-damper damping for a phase: the spec's in time integration.

    Parameters
    ----------
    model : BuiltModel
        The model.
    phase : {"static", "dynamic", "transient"}
        Analysis phase.
    spec : DampingSpec or None
        The damping of time integration.
    """
    for name, part in model.registry.bearings.items():
        own = model.box.bearings[name].damping
        chosen, housing = own, True
        if phase == "transient" and spec is not None:
            chosen = own if spec.bearing is None else spec.bearing
            housing = spec.housing
        d = model.bearing_damping(name, chosen, housing=housing)[1]
        model.mbs.SetObjectParameter(part.item, "damping", d.tolist())


def damped_law(model: BuiltModel, name: str, law: MeshLaw,
               spec: DampingSpec | None) -> MeshLaw:
    """A mesh law with the spec's mesh damping (the law itself when the spec leaves it).

    Parameters
    ----------
    model : BuiltModel
        The model.
    name : str
        Mesh name.
    law : MeshLaw
        The mesh's law.
    spec : DampingSpec or None
        The damping.

    Returns
    -------
    MeshLaw
        The law with coefficient and proportionality of the spec.
    """
    if spec is None or spec.mesh is None:
        return law
    if isinstance(spec.mesh, float):
        return dataclasses.replace(law, damping=spec.mesh, proportional_damping=False)
    pair = model.box.meshes[name]
    torque = abs(model.state.meshes[name].torque_a)
    curve = mesh_damping(pair, spec.mesh, torque=torque or None, points=90)
    return dataclasses.replace(law, damping=float(curve.mean),
                               proportional_damping=spec.mesh.model == "time_varying")


def set_housing_damping(model: BuiltModel, phase: Phase, spec: DampingSpec | None) -> None:
    """A housing's own damping (flexible, or the coupled series coupling's static housing):
    off in time integration when the spec says so.

    Parameters
    ----------
    model : BuiltModel
        The model.
    phase : {"static", "dynamic", "transient"}
        Analysis phase.
    spec : DampingSpec or None
        The damping of time integration (``housing=False`` removes the housing's).
    """
    entry = model.registry.housing
    if entry is None:
        return
    off = phase == "transient" and spec is not None and not spec.housing
    if off == entry.damping_off:  # set only on a change: the item keeps its matrices
        return
    d = entry.damping_matrix()
    d = np.zeros_like(d) if off else d
    entry.set_damping(model.mbs, d)
    entry.damping_off = off
