"""Bearing laws in the analysis phases of a built model, and the nonlinear statics.

Constant laws stay native Exudyn spring-dampers. Any other law (Hertzian rolling
bearings, data laws) enters the static equilibrium exactly, through a Newton
iteration with line search on the station coordinates: the linear part of the
model (shafts, gears, meshes) from Exudyn's linearization, the bearing reactions
and tangents from the laws. Hertzian laws have no stiffness at zero load and
within their clearance, where Exudyn's own static solver fails; a regularizing
stiffness of `REGULARIZATION` keeps the Newton matrix invertible without
changing the solution measurably. For linearization and time integration each
connector then carries the law's tangent at its static displacement.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import exudyn as exu
import numpy as np

from ..components.bearings.bearing import BearingStiffness, is_constant
from ..components.bearings.series_stiffness import SeriesStiffness
from ..errors import SolverError
from .bearing_transient import stepwise_update, transient_functions
from .laws import BEARING_TO_MODEL
from .phase import Phase
from .settings import solver_settings

REGULARIZATION = (1e3, 1.0)
"""Regularizing stiffness of non-constant bearing laws in the static Newton matrix:
translational (N/m) and rotational (N m/rad); in the matrix only, so the equilibrium is
the laws' own (with it in the residual too, the axial imbalance of a preloaded tapered
pair was 0.16 N, enough to start a transient)."""
PROVISIONAL = (2e8, 1e4)
"""Bearing stiffness of the linear first guess: translational (N/m), tilting (N m/rad)."""
MAX_STEP = (2e-5, 2e-4)
"""Largest Newton step of a bearing's translation (m) and tilt (rad)."""
_IDX = list(BEARING_TO_MODEL)


def is_native(law: BearingStiffness) -> bool:
    """Whether a law stays a native constant connector (linear, speed independent).

    Parameters
    ----------
    law : BearingStiffness
        The law.

    Returns
    -------
    bool
        True for `ConstantStiffness` with its own stiffness matrix, and for such a
        law in series with a bore compliance (`SeriesStiffness`, the per-bore
        series coupling: two linear springs in series are one, K (I + C K)^-1, set
        as the connector's full 6x6 matrix).
    """
    return is_constant(law.law if isinstance(law, SeriesStiffness) else law)


def bearing_displacement(model: BuiltModel, name: str, q: np.ndarray) -> np.ndarray:
    """Inner-ring displacement of a bearing in its law frame (5 values) (m, rad).

    Parameters
    ----------
    model : BuiltModel
        The model.
    name : str
        Bearing name.
    q : numpy.ndarray
        ODE2 coordinates (m, rad).

    Returns
    -------
    numpy.ndarray, shape (5,)
        (x, y radial, z axial, tilt x, tilt y) of the journal relative to the housing.
    """
    q = np.asarray(q)
    return (model.bearing_selector(name) @ q[:model.n_coordinates])[_IDX]


def tangent_6x6(law: BearingStiffness, u5: np.ndarray, speed: float) -> np.ndarray:
    """A law's tangent at a displacement, in model coordinates with the spin free.

    Parameters
    ----------
    law : BearingStiffness
        The law.
    u5 : numpy.ndarray
        Displacement in the law frame (m, rad).
    speed : float
        Shaft speed (rad/s).

    Returns
    -------
    numpy.ndarray, shape (6, 6)
        Stiffness (N/m, N m/rad).
    """
    out = np.zeros((6, 6))
    out[np.ix_(_IDX, _IDX)] = law.stiffness_matrix(u5, speed)
    return out


def set_bearing_laws(model: BuiltModel, phase: Phase) -> None:
    """Connector stiffness of non-native laws for a phase: zero in statics (the Newton
    iteration of `solve_nonlinear_static` carries them), the tangent otherwise, and in
    time integration the law itself per `BuildOptions.bearing_laws` (`bearing_transient`).

    Parameters
    ----------
    model : BuiltModel
        The model.
    phase : {"static", "dynamic", "transient"}
        Analysis phase.
    """
    stepwise = {}  # bearing -> static displacement, for bearing_laws="stepwise"
    for name, part in model.registry.bearings.items():
        law = model.box.bearings[name].stiffness
        if is_native(law):
            continue
        function = 0
        static = model.static_solution
        if phase == "static" or static is None:
            k = np.zeros((6, 6))
        else:
            u5 = bearing_displacement(model, name, static.coordinates)
            k = tangent_6x6(law, u5, part.extra["speed"])
            if phase == "transient":
                function = transient_functions(model, name, part, law, u5)
        model.mbs.SetObjectParameter(part.item, "stiffness", k)
        model.mbs.SetObjectParameter(part.item, "offset", np.zeros(6))  # "stepwise" sets it
        model.mbs.SetObjectParameter(part.item, "springForceTorqueUserFunction", function)
        if function == 0 and phase == "transient" and static is not None \
                and model.options.bearing_laws == "stepwise":
            stepwise[name] = u5
    model.set_step_function("bearing_laws", stepwise_update(model, stepwise) if stepwise else None)


def solve_nonlinear_static(model: BuiltModel, held: list[int], loads: np.ndarray,
                           tol: float = 1e-9, max_iterations: int = 100,
                           torques: Sequence[tuple[int, float]] = ()) -> np.ndarray:
    """Static equilibrium with exact bearing laws by Newton's method with line search.

    Moments (bearing moments, drive torques) load the Tait-Bryan rotation
    coordinates of a node through G(theta)^T, as in Exudyn (the nodes' torsional
    windup couples them at second order), so the equilibrium is Exudyn's own and a
    time integration starts at rest.

    Parameters
    ----------
    model : BuiltModel
        The model, in its static phase (non-native bearing connectors at zero stiffness).
    held : list of int
        Held coordinates (drive constraints).
    loads : numpy.ndarray
        Applied generalized forces on the station coordinates (N, N m).
    tol : float, optional
        Residual norm tolerance relative to the load norm (-).
    max_iterations : int, optional
        Newton iterations allowed (-).
    torques : sequence of (int, float), optional
        (first coordinate of a station, torque about the model x axis) of torque
        vectors on stations (the drives) (-, N m).

    Returns
    -------
    numpy.ndarray
        Station coordinates of the equilibrium (m, rad).
    """
    k_lin = _linear_stiffness(model)
    n = model.n_coordinates
    free = np.setdiff1d(np.arange(n), held)
    laws = _law_entries(model)
    reg = np.array([REGULARIZATION[0]] * 3 + [REGULARIZATION[1]] * 2)

    def residual_and_jacobian(q):
        r = k_lin @ q - loads
        j = k_lin.copy()
        for i, torque in torques:
            r[i + 3:i + 6] -= tait_bryan_g(q[i + 3:i + 6]).T @ np.array([torque, 0.0, 0.0])
        for _, law, speed, idx, bore in laws:
            u5 = _relative(q, idx, bore)[_IDX]
            f6 = np.zeros(6)
            f6[_IDX] = law.forces(u5, speed)
            k5 = law.stiffness_matrix(u5, speed)
            # the reaction on the journal, its opposite on the bore node (flexible housing);
            # the regularization enters the Newton matrix only: exact solution
            for nodes, sign in ((idx, 1.0), (bore, -1.0)) if bore is not None else ((idx, 1.0),):
                force = f6.copy()
                force[3:] = tait_bryan_g(q[nodes[3:]]).T @ f6[3:]
                r[nodes] -= sign * force
            _add_block(j, k5, reg, idx, bore)
        return r[free], j[np.ix_(free, free)]

    nominal = np.array(loads, dtype=float)  # the torques on the torsion coordinates
    for i, torque in torques:
        nominal[i + 3] += torque
    scale = max(np.linalg.norm(nominal), 1.0)
    q = _first_guess(k_lin, nominal, free, laws)
    r, j = residual_and_jacobian(q)
    for _ in range(max_iterations):
        if np.linalg.norm(r) <= tol * scale:
            return q
        step = _limited(np.linalg.solve(j, -r), free, laws)
        q, r, j = _line_search(q, step, free, r, residual_and_jacobian)
    raise SolverError(f"static equilibrium with the bearing laws did not converge (residual "
                      f"{np.linalg.norm(r):.3g} N)", cause="static_newton")


def _law_entries(model) -> list:
    """(name, law, speed, journal coordinates, bore-node coordinates or None) of the
    non-native bearings; the bore node is the seat on a flexible or series housing."""
    out = []
    for name, part in model.registry.bearings.items():
        law = model.box.bearings[name].stiffness
        if is_native(law):
            continue
        node = model.bore_node(name)
        bore = None if node is None else np.arange(6) + int(model.mbs.GetNodeODE2Index(node))
        out.append((name, law, part.extra["speed"],
                    np.arange(6) + model.coordinate_index(part.station), bore))
    return out


def _relative(q: np.ndarray, idx: np.ndarray, bore) -> np.ndarray:
    """Journal motion relative to its seat (6 model coordinates)."""
    return q[idx] if bore is None else q[idx] - q[bore]


def _add_block(j: np.ndarray, k5: np.ndarray, reg: np.ndarray, idx: np.ndarray, bore) -> None:
    """Add a bearing's 5x5 law-frame block (+ regularization) on its coordinates: on the
    journal alone, or [[K, -K], [-K, K]] between journal and bore node."""
    sub = idx[_IDX]
    j[np.ix_(sub, sub)] += k5 + np.diag(reg)
    if bore is not None:
        seat = bore[_IDX]
        j[np.ix_(seat, seat)] += k5 + np.diag(reg)
        j[np.ix_(sub, seat)] -= k5
        j[np.ix_(seat, sub)] -= k5


def tait_bryan_g(theta: np.ndarray) -> np.ndarray:
    """G of Exudyn's Tait-Bryan (Rxyz) rotation coordinates: omega = G theta'.

    Parameters
    ----------
    theta : array_like, shape (3,)
        Rotation coordinates (rad).

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        G (-); a torque tau loads the coordinates with G^T tau.
    """
    cx, sx = np.cos(theta[0]), np.sin(theta[0])
    cy, sy = np.cos(theta[1]), np.sin(theta[1])
    return np.array([[1.0, 0.0, sy], [0.0, cx, -sx * cy], [0.0, sx, cx * cy]])


def _first_guess(k_lin, loads, free, laws) -> np.ndarray:
    """Linear solution with a provisional stiffness in every non-native bearing."""
    k = k_lin.copy()
    diag = np.array([PROVISIONAL[0]] * 3 + [PROVISIONAL[1]] * 2)
    for _, _, _, idx, bore in laws:
        _add_block(k, np.diag(diag), np.zeros(5), idx, bore)
    q = np.zeros(len(loads))
    q[free] = np.linalg.solve(k[np.ix_(free, free)], loads[free])
    return q


def _limited(step, free, laws) -> np.ndarray:
    """Scale a Newton step so no bearing moves more than `MAX_STEP` at once."""
    top = max((max(idx.max(), -1 if bore is None else bore.max()) for *_, idx, bore in laws),
              default=0)
    full = np.zeros(max(free.max(), top) + 1)
    full[free] = step
    ratio = 1.0
    for _, _, _, idx, bore in laws:
        du = _relative(full, idx, bore)
        ratio = max(ratio, np.abs(du[:3]).max() / MAX_STEP[0], np.abs(du[4:]).max() / MAX_STEP[1])
    return step / ratio


def _line_search(q, step, free, r, evaluate):
    """Backtracking on the residual norm: accept the first step that reduces it."""
    norm0 = np.linalg.norm(r)
    alpha = 1.0
    for _ in range(40):
        trial = q.copy()
        trial[free] += alpha * step
        try:
            r_new, j_new = evaluate(trial)
        except SolverError:  # a law cannot find its element equilibrium that far out
            alpha *= 0.5
            continue
        if np.linalg.norm(r_new) < norm0 or alpha < 1e-6:
            return trial, r_new, j_new
        alpha *= 0.5
    raise SolverError("static equilibrium with the bearing laws: no descent step found",
                      cause="static_newton")


def _linear_stiffness(model) -> np.ndarray:
    """K of everything but the non-native bearings on the station coordinates."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        k = np.asarray(exu.ComputeLinearizedSystem(
            model.mbs, solver_settings(model.n_coordinates),
            projectIntoConstraintNullspace=False)[1])
    n = model.n_coordinates
    k = 0.5 * (k[:n, :n] + k[:n, :n].T)
    if model.options.mesh_model != "linear":  # the mesh springs sit on auxiliary coordinates
        for name, mesh in model.registry.meshes.items():
            c = model.mesh_vector(name)
            k += mesh.stiffness * np.outer(c, c)
    return k
