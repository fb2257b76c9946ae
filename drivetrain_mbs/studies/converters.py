"""Converters from analysis results to labelled `Arrays` (what a study stores).

One function per analysis, kept here rather than as methods of the result
classes so that the analyses stay free of the study's storage format; an
analysis registered later (``simulate``) may bring its own converter or give
its result a ``to_arrays()`` method (see `registry.register_analysis`).

Everything is SI (speeds rad/s, with ``speed_rpm`` alongside for reading);
nothing is indexed by degree of freedom: mode shapes and matrices are left
out, named quantities (meshes, bearings, gears, modes, sources) are kept.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..analyses.erp_spectrum import erp_spectrum
from .arrays import Arrays

if TYPE_CHECKING:
    from ..analyses.campbell import CampbellResult
    from ..analyses.damping_study import DampingStudy
    from ..analyses.forced_response import ForcedResponse
    from ..analyses.modal import ModalResult
    from ..analyses.static import StaticResult

_AXES = np.array(["x", "y", "z"])
_DOFS = np.array(["ux", "uy", "uz", "rx", "ry", "rz"])
_RPM = math.pi / 30.0


def _names(mapping) -> np.ndarray:
    return np.array(list(mapping), dtype=str)


def _speed_coords(speeds) -> dict:
    speeds = np.asarray(speeds, dtype=float)
    return {"speed": ("speed", speeds, "rad/s"), "speed_rpm": ("speed", speeds / _RPM, "rpm")}


def static_arrays(result: StaticResult) -> Arrays:
    """Bearing loads, mesh loads, gear displacements and shaft deflection lines.

    Parameters
    ----------
    result : StaticResult
        A static result.

    Returns
    -------
    Arrays
        Variables over ``bearing``, ``mesh``, ``gear``, ``axis`` and, per
        shaft, ``<shaft>_station`` x ``dof``.
    """
    b, m, g = result.bearings, result.meshes, result.gears
    data = {
        "bearing_force": (("bearing", "axis"), np.array([x.force for x in b.values()]), "N"),
        "bearing_moment": (("bearing", "axis"), np.array([x.moment for x in b.values()]), "N m"),
        "bearing_radial": (("bearing",), np.array([x.radial for x in b.values()]), "N"),
        "bearing_axial": (("bearing",), np.array([x.axial for x in b.values()]), "N"),
        "bearing_tilting": (("bearing",), np.array([x.tilting for x in b.values()]), "N m"),
        "mesh_force": (("mesh",), np.array([x.force for x in m.values()]), "N"),
        "mesh_nominal_force": (("mesh",), np.array([x.nominal_force for x in m.values()]), "N"),
        "mesh_stiffness": (("mesh",), np.array([x.stiffness for x in m.values()]), "N/m"),
        "mesh_deflection": (("mesh",), np.array([x.deflection for x in m.values()]), "m"),
        "mesh_misalignment": (("mesh",), np.array([x.misalignment for x in m.values()]), "m"),
        "gear_displacement": (("gear", "axis"), np.array([x.displacement for x in g.values()]), "m"),
        "gear_tilt": (("gear", "axis"), np.array([x.tilt for x in g.values()]), "rad"),
    }
    coords = {"bearing": ("bearing", _names(b), "-"), "mesh": ("mesh", _names(m), "-"),
              "gear": ("gear", _names(g), "-"), "axis": ("axis", _AXES, "-"),
              "dof": ("dof", _DOFS, "m or rad")}
    for shaft, line in result.deflections.items():
        dim = f"{shaft}_station"
        data[f"deflection_{shaft}"] = ((dim, "dof"), line[:, 1:], "m or rad")
        coords[f"{shaft}_position"] = (dim, line[:, 0], "m")
    table = tuple(k for k in data if not k.startswith("deflection_"))
    return Arrays(data, coords, table)


def modal_arrays(result: ModalResult) -> Arrays:
    """Eigenfrequencies, mode descriptions, mesh energy shares and critical speeds.

    Parameters
    ----------
    result : ModalResult
        A modal result.

    Returns
    -------
    Arrays
        Variables over ``mode`` (numbered from 1) and ``mesh``.
    """
    n = len(result.frequencies)
    box = result.linearization.model.box
    meshes = list(box.meshes)
    energy = np.array([[me.get(name, 0.0) for name in meshes] for me in result.mesh_energy])
    critical = (np.column_stack([result.critical_speeds(name, 1) for name in meshes])
                if meshes else np.zeros((n, 0)))
    data = {
        "frequency": (("mode",), np.asarray(result.frequencies, dtype=float), "Hz"),
        "label": (("mode",), np.array(result.labels, dtype=str), "-"),
        "kind": (("mode",), np.array(result.kinds, dtype=str), "-"),
        "shaft": (("mode",), np.array(result.shafts, dtype=str), "-"),
        "whirl": (("mode",), np.array(result.whirl, dtype=str), "-"),
        "mesh_energy": (("mode", "mesh"), energy.reshape(n, len(meshes)), "-"),
        "critical_speed": (("mode", "mesh"), critical.reshape(n, len(meshes)), "rad/s"),
    }
    coords = {"mode": ("mode", np.arange(1, n + 1), "-"), "mesh": ("mesh", _names(meshes), "-")}
    return Arrays(data, coords, tuple(data))


def forced_response_arrays(result: ForcedResponse) -> Arrays:
    """Dynamic factors, complex mesh and bearing forces, peak-to-peak bearing forces.

    Parameters
    ----------
    result : ForcedResponse
        A forced response.

    Returns
    -------
    Arrays
        Variables over ``mesh``, ``bearing``, ``speed``, ``source``, ``axis``
        and (with response points) ``point`` x ``dof``; the maxima are resolved
        between the grid speeds (inf undamped), ``*_grid`` the grid's own; with a flexible housing
        (``options.housing = "flexible"``) also its ERP per speed and source
        (`erp_spectrum` defaults: air, radiation loss factor 1), summed, and in dB.
    """
    meshes, bearings = list(result.mesh_force), list(result.bearing_force)
    ns, nq = len(result.speeds), len(result.sources)
    df = np.array([result.dynamic_factor[m] for m in meshes]).reshape(len(meshes), ns)
    p2p = np.array([result.bearing_force_p2p[b] for b in bearings]).reshape(len(bearings), ns)
    data = {
        "dynamic_factor": (("mesh", "speed"), df, "-"),
        "max_dynamic_factor": (("mesh",), _resolved_or_grid(result, "maximum", df), "-"),
        "max_dynamic_factor_grid": (("mesh",), df.max(axis=1), "-"),
        "static_force": (("mesh",), np.array([result.static_force[m] for m in meshes]), "N"),
        "mesh_force": (("mesh", "speed", "source"),
                       np.array([result.mesh_force[m] for m in meshes]).reshape(-1, ns, nq), "N"),
        "bearing_force_p2p": (("bearing", "speed"), p2p, "N"),
        "max_bearing_force_p2p": (("bearing",), _resolved_or_grid(result, "bearing_maximum", p2p),
                                  "N"),
        "max_bearing_force_p2p_grid": (("bearing",), p2p.max(axis=1), "N"),
        "bearing_force": (("bearing", "speed", "source", "axis"),
                          np.array([result.bearing_force[b] for b in bearings]).reshape(
                              -1, ns, nq, 3), "N"),
        "source_frequency": (("speed", "source"), result.excitation_frequencies(), "Hz"),
    }
    coords = dict(_speed_coords(result.speeds), mesh=("mesh", _names(meshes), "-"),
                  bearing=("bearing", _names(bearings), "-"), axis=("axis", _AXES, "-"),
                  source=("source", np.array([s.name for s in result.sources], dtype=str), "-"))
    if result.point_response:
        keys = list(result.point_response)
        data["point_response"] = (("point", "speed", "source", "dof"),
                                  np.array([result.point_response[k] for k in keys]), "m or rad")
        coords["point"] = ("point", np.array([f"{s}@{p:g}" for s, p in keys]), "-")
        coords["dof"] = ("dof", _DOFS, "m or rad")
    table = ("dynamic_factor", "max_dynamic_factor", "max_dynamic_factor_grid", "static_force",
             "bearing_force_p2p", "max_bearing_force_p2p", "max_bearing_force_p2p_grid")
    if getattr(result, "housing_response", None) is not None:
        data.update(_erp_variables(result))
        table = table + ("erp_summed", "erp_db")
    return Arrays(data, coords, table)


def _resolved_or_grid(result, name: str, grid: np.ndarray) -> np.ndarray:
    """Resolved maxima (inf undamped); the grid's when computed with ``resolve=False``."""
    if not result.bounded or result.refinement is not None:
        return np.array(list(getattr(result, name).values()), dtype=float).reshape(len(grid))
    return grid.max(axis=1)


def _erp_variables(result) -> dict:
    """ERP of a forced response with the flexible housing: per source, summed, in dB."""
    spectrum = erp_spectrum(result, resolve=False)  # the curves only
    return {"erp": (("speed", "source"), spectrum.total, "W"),
            "erp_summed": (("speed",), spectrum.summed, "W"),
            "erp_db": (("speed",), spectrum.db(), "dB re 1e-12 W")}


def damping_study_arrays(result: DampingStudy) -> Arrays:
    """Dynamic factors of every damping case, their resolved maxima and damping measures.

    Parameters
    ----------
    result : DampingStudy
        A damping study.

    Returns
    -------
    Arrays
        Variables over ``torque``, ``damping`` (the case names, undamped
        first), ``mesh`` and ``speed``: ``max_dynamic_factor`` is the maximum
        resolved between the grid speeds (inf undamped), ``max_dynamic_factor_grid``
        the grid's own, ``undamped_baseline`` the undamped maximum on the
        article's grid, ``damping_measure`` baseline - resolved maximum.
    """
    measure = np.stack([result.measure(case) for case in result.cases], axis=1)
    n = len(result.torques)
    dims = ("torque", "damping", "mesh")
    data = {
        "dynamic_factor": (dims + ("speed",), result.dynamic_factor, "-"),
        "max_dynamic_factor": (dims, result.maximum, "-"),
        "max_dynamic_factor_grid": (dims, result.maximum_grid, "-"),
        "peak_speed": (dims, result.peak_speed, "rad/s"),
        "peak_converged": (dims, result.converged.astype(float), "-"),
        "undamped_baseline": (("torque", "mesh"), result.baseline, "-"),
        "damping_measure": (dims, measure, "-"),
        "refinement_evaluations": (("torque", "damping"), result.evaluations.astype(float), "-"),
        "n_modes": (("torque",), result.n_modes.astype(float), "-"),
        "input_boundary": (("torque",), np.array([result.input_boundary] * n), "-"),
        "zero_sources": (("torque",), np.array(["; ".join(result.zero_sources)] * n), "-"),
        "tolerance": (("torque",), np.full(n, result.tolerance), "-"),
    }
    coords = dict(_speed_coords(result.speeds), torque=("torque", result.torques, "N m"),
                  damping=("damping", np.array(result.cases, dtype=str), "-"),
                  mesh=("mesh", np.array(result.meshes, dtype=str), "-"))
    table = ("max_dynamic_factor", "max_dynamic_factor_grid", "peak_speed",
             "undamped_baseline", "damping_measure")
    return Arrays(data, coords, table)


def campbell_arrays(result: CampbellResult) -> Arrays:
    """Tracked eigenfrequencies against speed, order lines and their crossings.

    Parameters
    ----------
    result : CampbellResult
        A Campbell diagram.

    Returns
    -------
    Arrays
        Variables over ``speed``, ``branch`` (numbered from 1), ``order`` and
        ``crossing``.
    """
    freqs = np.asarray(result.frequencies, dtype=float)
    crossings = result.crossings
    data = {
        "frequency": (("speed", "branch"), freqs, "Hz"),
        "label": (("branch",), np.array(result.labels, dtype=str), "-"),
        "whirl": (("speed", "branch"), np.array(result.whirl, dtype=str).reshape(freqs.shape), "-"),
        "order_slope": (("order",), np.array(list(result.orders.values()), dtype=float),
                        "Hz/(rad/s)"),
        "crossing_order": (("crossing",), np.array([c.order for c in crossings], dtype=str), "-"),
        "crossing_branch": (("crossing",), np.array([c.mode + 1 for c in crossings], dtype=int),
                            "-"),
        "crossing_speed": (("crossing",), np.array([c.speed for c in crossings], dtype=float),
                           "rad/s"),
        "crossing_frequency": (("crossing",), np.array([c.frequency for c in crossings],
                                                       dtype=float), "Hz"),
        "mac_min": ((), np.array(result.mac_min), "-"),
    }
    coords = dict(_speed_coords(result.speeds),
                  branch=("branch", np.arange(1, freqs.shape[1] + 1), "-"),
                  order=("order", _names(result.orders), "-"),
                  crossing=("crossing", np.arange(len(crossings)), "-"))
    table = ("frequency", "label", "crossing_order", "crossing_branch", "crossing_speed",
             "crossing_frequency", "mac_min")
    return Arrays(data, coords, table)
