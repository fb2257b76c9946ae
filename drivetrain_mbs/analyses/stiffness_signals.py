"""Time-varying bearing and comprehensive stiffness and bore deformation of a run.

The housing-coupling paper's Fig. 12 shows the "comprehensive stiffness" of a bearing
(the bearing in series with the housing at its bore) varying in time. A run records,
per bearing, what its connector saw (`TransientSolution.bearing_motion`); this module
evaluates the bearing's own law there, at the instantaneous shaft speed
(`bearing_transient.bearing_speeds`, a run-up included):

- ``<B>.stiffness.<axis>``: the tangent K of the bearing law at its current
  deformation d (load- or speed-dependent laws only: a constant law's K, and its
  K (I + C K)^-1, do not vary);
- ``<B>.comprehensive_stiffness.<axis>``: K (I + C K)^-1 with C the static compliance
  of the bearing's own bore (`housing.bearing_compliance`; the paper's definition,
  other bores unloaded), in every housing coupling but the rigid one and a housing
  on mounts (no static compliance: the housing floats);
- ``<B>.bore_deformation.<axis>``: the bore centre's motion at the bearing, housing
  frame: u - d of the per-bore series law (`SeriesStiffness.deformation`), the
  journal's motion less the connector's otherwise (coupled and flexible housings).

Axes of a stiffness: ``radial`` (n^T K_rr n along the current radial load
direction n; the mean of both radial diagonals without radial load), ``axial``,
``tilt`` (along the current moment, likewise), ``x``, ``y``, ``z`` (the translational
diagonal in the housing frame). The laws are evaluated exactly whatever
`BuildOptions.bearing_laws` the connectors used: with a native form the signals are
the law at the motion that form produced.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..components.bearings.bearing import is_constant
from ..components.bearings.series_stiffness import SeriesStiffness, series_tangent
from ..exudyn_model.bearing_state import is_native
from ..exudyn_model.bearing_transient import bearing_speeds
from ..exudyn_model.housing import bearing_compliance
from ..exudyn_model.laws import BEARING_TO_MODEL
from ..signal_names import SignalName

if TYPE_CHECKING:
    from collections.abc import Callable

    from ..exudyn_model.model import BuiltModel
    from ..exudyn_model.time_integration import TransientSolution

_IDX = list(BEARING_TO_MODEL)
_UNITS = {"radial": "N/m", "axial": "N/m", "tilt": "N m/rad", "x": "N/m", "y": "N/m",
          "z": "N/m"}
"""Unit of each stiffness axis."""


def stiffness_signals(model: BuiltModel, raw: TransientSolution,
                      put: Callable[[SignalName, np.ndarray, str], None]) -> None:
    """Put every bearing's stiffness, comprehensive stiffness and bore deformation signals.

    Parameters
    ----------
    model : BuiltModel
        The model that ran.
    raw : TransientSolution
        Its raw histories (``bearing_motion``, ``bearing_loads``).
    put : callable
        ``put(name, samples, unit)`` storing one signal.
    """
    for name, motion in raw.bearing_motion.items():
        speeds = bearing_speeds(model, name, raw.time)
        k_b, k_s, bore = bearing_history(model, name, motion, speeds)
        loads = raw.bearing_loads[name]
        varying = not is_native(model.box.bearings[name].stiffness)
        for quantity, k in (("stiffness", k_b), ("comprehensive_stiffness", k_s)):
            if k is None or not varying:   # a constant law: its constant K, no signal
                continue
            for axis, values in directional(model, k, loads).items():
                put(SignalName("bearing", name, quantity, axis), values, _UNITS[axis])
        if bore is not None:
            _put_bore(model, name, bore, put)


def bearing_history(model: BuiltModel, name: str, motion: np.ndarray,
                    speeds: np.ndarray) -> tuple:
    """Bearing-law tangent, comprehensive tangent and bore motion at every sample.

    Parameters
    ----------
    model : BuiltModel
        The model that ran.
    name : str
        Bearing name.
    motion : numpy.ndarray, shape (n, 15)
        Connector displacement and rotation (its local frame), its displacement and the
        journal's coordinates in the model frame (`TransientSolution.bearing_motion`;
        m, rad).
    speeds : numpy.ndarray, shape (n,)
        Shaft speed at each sample (rad/s).

    Returns
    -------
    tuple
        (K_b, K_s, bore): (n, 5, 5) law-frame tangents of the bearing law and of the
        comprehensive stiffness (None without a housing compliance), and the (n, 3)
        bore-centre displacement in the model frame (None for a rigid housing) (N/m,
        N m/rad, m).
    """
    law = model.box.bearings[name].stiffness
    u5 = motion[:, :6][:, _IDX]
    if isinstance(law, SeriesStiffness):   # per-bore series: the connector is journal motion
        d, k_b = _deformations(law, u5, speeds)
        k_s = np.array([series_tangent(k, law.compliance) for k in k_b])
        return k_b, k_s, _to_model(u5 - d)
    k_b = _tangents(law, u5, speeds)
    compliance = _compliance(model, name)
    bore = None if model.registry.housing is None else motion[:, 9:12] - motion[:, 6:9]
    if compliance is None:
        return k_b, None, bore
    return k_b, np.array([series_tangent(k, compliance) for k in k_b]), bore


def _compliance(model, name: str) -> np.ndarray | None:
    """The bearing's own bore compliance (law frame), None for rigid or mounted housings."""
    entry = model.registry.housing
    if entry is None or getattr(entry, "mounts", None):
        return None
    return bearing_compliance(model.box, entry.housing, model.frame, name)


def _tangents(law, u5: np.ndarray, speeds: np.ndarray) -> np.ndarray:
    """(n, 5, 5) tangents of a law at each sample; a constant law evaluated once."""
    if is_constant(law):
        return np.broadcast_to(law.stiffness_matrix(u5[0], speeds[0]), (len(u5), 5, 5))
    return np.array([law.stiffness_matrix(u, w) for u, w in zip(u5, speeds)])


def _deformations(law: SeriesStiffness, u5: np.ndarray, speeds: np.ndarray) -> tuple:
    """(n, 5) bearing deformations d of a series law (d - C F(d) = u) and (n, 5, 5) law
    tangents there, each sample's Newton iteration started from the previous sample's d."""
    if is_constant(law.law):
        k = law.law.stiffness_matrix(u5[0], speeds[0])
        d = np.linalg.solve(np.eye(5) + law.compliance @ k, u5.T).T
        return d, np.broadcast_to(k, (len(u5), 5, 5))
    both = getattr(law.law, "forces_and_stiffness", None) or (
        lambda u, w: (law.law.forces(u, w), law.law.stiffness_matrix(u, w)))
    d = np.empty_like(u5)
    k = np.empty((len(u5), 5, 5))
    guess = law.deformation(u5[0], speeds[0])
    for i, (u, w) in enumerate(zip(u5, speeds)):
        d[i], k[i] = _series_point(law, both, u, w, guess)
        guess = d[i]
    return d, k


def _series_point(law: SeriesStiffness, both, u: np.ndarray, speed: float,
                  guess: np.ndarray) -> tuple:
    """d and K(d) of one sample by Newton's method from a guess; the law's own solve
    (`SeriesStiffness.deformation`, which raises `SolverError`) when that fails."""
    tol = 1e-12 * max(np.abs(u).max(), 1e-12)   # as SeriesStiffness.deformation
    d = guess
    for _ in range(20):
        f, k = both(d, speed)
        r = d - law.compliance @ f - u
        if np.abs(r).max() <= tol:
            return d, k
        d = d - np.linalg.solve(np.eye(5) + law.compliance @ k, r)
    d = law.deformation(u, speed)
    return d, law.law.stiffness_matrix(d, speed)


def _to_model(v5: np.ndarray) -> np.ndarray:
    """Translations of law-frame 5-vectors in model coordinates, (n, 3)."""
    out = np.zeros((len(v5), 6))
    out[:, _IDX] = v5
    return out[:, :3]


def directional(model: BuiltModel, k5: np.ndarray, loads: np.ndarray) -> dict:
    """Scalar stiffnesses of (n, 5, 5) law-frame tangents (see the module's axes).

    Parameters
    ----------
    model : BuiltModel
        The model (its frame).
    k5 : numpy.ndarray, shape (n, 5, 5)
        Tangents in the law frame (N/m, N m/rad).
    loads : numpy.ndarray, shape (n, 6)
        Bearing loads, model coordinates (N, N m): the radial and moment directions.

    Returns
    -------
    dict
        Axis -> (n,) stiffness.
    """
    law_loads = loads[:, _IDX]
    out = {"radial": _along(k5[:, :2, :2], law_loads[:, :2]), "axial": k5[:, 2, 2].copy(),
           "tilt": _along(k5[:, 3:, 3:], law_loads[:, 3:])}
    k_model = np.zeros((len(k5), 3, 3))     # law (x, y, z) -> model (u_y, u_z, u_x)
    move = list(BEARING_TO_MODEL[:3])
    k_model[:, np.array(move)[:, None], np.array(move)[None, :]] = k5[:, :3, :3]
    r = model.frame.rotation                # v_housing = R^T v_model
    k_h = np.einsum("ia,nij,jb->nab", r, k_model, r)
    for i, axis in enumerate("xyz"):
        out[axis] = k_h[:, i, i].copy()
    return out


def _along(k2: np.ndarray, load2: np.ndarray) -> np.ndarray:
    """n^T K n along each load's direction; the mean diagonal where there is no load.

    Written as the mean diagonal plus the anisotropic part, so an isotropic K gives its
    value exactly (no round-off in n)."""
    norm = np.linalg.norm(load2, axis=1)
    scale = max(float(norm.max(initial=0.0)), 1e-300)
    loaded = norm > 1e-9 * scale
    n = np.zeros_like(load2)
    n[loaded] = load2[loaded] / norm[loaded, None]
    mean = 0.5 * (k2[:, 0, 0] + k2[:, 1, 1])
    half = 0.5 * (k2[:, 0, 0] - k2[:, 1, 1])
    coupling = 0.5 * (k2[:, 0, 1] + k2[:, 1, 0])
    return mean + half * (n[:, 0] ** 2 - n[:, 1] ** 2) + 2.0 * coupling * n[:, 0] * n[:, 1]


def _put_bore(model, name: str, bore_model: np.ndarray, put) -> None:
    """Bore-centre displacement at the bearing: housing-frame x, y, z and its radial part."""
    u = model.frame.to_housing(bore_model)
    axis = np.array(model.box.shafts[model.box.bearings[name].shaft].axis, dtype=float)
    for k, a in enumerate("xyz"):
        put(SignalName("bearing", name, "bore_deformation", a), u[:, k], "m")
    radial = u - np.outer(u @ axis, axis)
    put(SignalName("bearing", name, "bore_deformation", "radial"),
        np.linalg.norm(radial, axis=1), "m")
