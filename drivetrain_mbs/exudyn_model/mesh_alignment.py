"""Mesh misalignment from the static solution of the whole gearbox, and its coupling
with the flank contact.

Deflection part f_sh (ISO 6336-1, 3.2 and annex E: the misalignment from the
deflection of shafts, bearings and housing). The gears are rigid stations of the
shaft model, so under load each face turns with its station: a point of gear A's
flank at z along gear A's shaft axis e_z (from the middle of the common face)
approaches gear B along the normal line of action n by

    delta(z) = delta_0 + z (theta_A - theta_B) . (e_z x n),

theta the station rotations (the spin about e_z drops out of the product). The
gap of the contact is g(z) = -(delta(z) - delta_0), so in the sign convention of
`Misalignment` (``gap = -F z' / b`` over the contact grid's axial coordinate z')

    f_sh = h b (theta_A - theta_B) . (e_z x n),

with h = `MeshState.flank` (+1 or -1): the grid's axial coordinate runs along
h e_z, since on the loaded flank the contact line advances by h h_A tan(beta_b)
along the transverse line of action per unit length along e_z (it is normal to n,
`GearPair.line_of_action`) and by h_A tan(beta_b) per unit z' in the grid
(`mesh_contact`). The same follows from the helicoid itself: a right-hand
(left-hand) tooth at z is turned by psi = h_A z tan(beta) / r about e_z, and on the
flank facing the positive (h = +1) or negative (h = -1) rotation the contact moves
along the line of action away from T_A by r_b per radian of rotation in that sense,
so s(z) = s(0) + h h_A z tan(beta_b). The value is the separation along the normal
line of action, the direction of the contact's compliances; in the transverse plane it is
f_sh / cos(beta_b). Across the plane of action, with p = e_z x n / |e_z x n| its
normal, f_beta_y = h b (theta_A - theta_B) . (e_z x p): how far gear A's face end
at z' = +b/2 moves along p relative to gear B's (reported; second order in the gap).

Coupling (`align_meshes`): the mesh element of the static model is one spring
along n, and the torque balance fixes its force F, so the shafts' deflection
depends on where the force acts, not on the spring's stiffness. The iteration
places it at the load centre z_c = sum_j w_j z_j / sum_j w_j of the line load
w over the face (the slice loads of `transmission_error` with the misalignment
f_sh + f_ma, averaged over the mesh period), that is the mesh force plus the
moment F z_c on both gears, with the loaded mean mesh stiffness of the misaligned
contact (potential-energy pairs), solves the statics again and repeats until the
deflection misalignment of every loaded mesh changes by less than a tolerance.
The fixed point is contracting while the shafts' tilt compliance times the mesh
tilt stiffness (k b^2 / 12 for a fully carrying face) is below 1; Aitken's
dynamic relaxation (Irons and Tuck 1969; Kuettler and Wall, Comput. Mech. 43,
2008, 61-72) makes it converge in a few steps either way.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import exudyn as exu
import numpy as np

from drivetrain_base.validation import check_int, check_real
from ..components.gearing.gear_pair import GearPair
from ..components.gearing.mesh_models import PotentialEnergyStiffness
from ..components.gearing.misalignment import Misalignment
from ..components.gearing.transmission_error import TransmissionError, transmission_error
from ..errors import ModelError, SolverError
from .kinematics import mesh_coefficients
from .model import BuiltModel, StaticSolution

ALIGNMENT_TOLERANCE = 1e-9
"""Default largest change of a mesh's deflection misalignment f_sh between the
assumed and the resulting value at convergence (m)."""
ALIGNMENT_ITERATIONS = 30
"""Default number of coupling iterations allowed (-)."""
ALIGNMENT_POINTS = 60
"""Default samples over the mesh period of the contact solution in the iteration (-)."""


@dataclass(frozen=True)
class MeshPlacement:
    """Alignment and load centre of one mesh.

    Attributes
    ----------
    deflection : Misalignment
        f_sh in and across the plane of action from the static deflection (m).
    misalignment : Misalignment
        What the contact sees: f_sh plus the pair's manufacturing f_ma (m).
    load_centre : float
        Centre of the line load (m), where the mesh force acts: along gear A's
        shaft axis from the middle of the common face; 0 for an unloaded mesh. In a
        converged `AlignmentSolution` it is the contact's with the last assumed
        f_sh, within the tolerance of the reported one.
    stiffness : float
        Mean mesh stiffness of the mesh element (N/m).
    line_load : numpy.ndarray
        Line load over the face averaged over the mesh period (N/m); empty for an
        unloaded mesh.
    axial : numpy.ndarray
        Positions of ``line_load`` along gear A's shaft axis from the face middle (m).
    """

    deflection: Misalignment
    misalignment: Misalignment
    load_centre: float
    stiffness: float
    line_load: np.ndarray
    axial: np.ndarray


@dataclass(frozen=True)
class AlignmentSolution:
    """Converged coupling of the static deflection and the flank contact.

    Attributes
    ----------
    placements : dict of str to MeshPlacement
        Per mesh name.
    iterations : int
        Static solutions after the first one, the force at the face middle (-).
    change : float
        Largest change of f_sh in the last iteration (m).
    history : numpy.ndarray, shape (iterations + 1, meshes)
        In-plane f_sh of each mesh after each static solution (m).
    changes : numpy.ndarray, shape (iterations + 1,)
        Largest change of f_sh against the value the contact assumed, per static
        solution (the first: against an aligned mesh) (m).
    tolerance : float
        The tolerance met (m).
    static : StaticSolution
        The last static solution, meshes at their load centres.
    """

    placements: dict
    iterations: int
    change: float
    history: np.ndarray
    changes: np.ndarray
    tolerance: float
    static: StaticSolution


def deflection_misalignment(model: BuiltModel, name: str, q: np.ndarray) -> Misalignment:
    """f_sh and f_beta_y of a mesh from the gear stations' rotations (see the module).

    Parameters
    ----------
    model : BuiltModel
        The model.
    name : str
        Mesh name.
    q : numpy.ndarray
        ODE2 coordinates of a static state (m, rad).

    Returns
    -------
    Misalignment
        ``in_plane`` f_sh along the normal line of action and ``across_plane``
        f_beta_y, signed as the contact grid's axial coordinate (m).
    """
    pair, mesh = model.box.meshes[name], model.registry.meshes[name]
    sa, sb = (model.registry.gears[g].station for g in mesh.gears)
    relative = model.station_coordinates(sa, q)[3:] - model.station_coordinates(sb, q)[3:]
    e_z, n = _axis(model, pair), np.asarray(mesh.line_of_action, dtype=float)
    normal = np.cross(e_z, n)
    p = normal / np.linalg.norm(normal)
    scale = model.state.meshes[name].flank * pair.face_width
    return Misalignment(in_plane=float(scale * relative @ normal),
                        across_plane=float(scale * relative @ np.cross(e_z, p)))


def _axis(model: BuiltModel, pair: GearPair) -> np.ndarray:
    """Gear A's shaft axis in the model frame."""
    return model.frame.to_model(np.asarray(model.box.shafts[pair.gear_a.shaft].axis, float))


def contact_placement(pair: GearPair, torque: float, flank: int, deflection: Misalignment,
                      points: int = ALIGNMENT_POINTS
                      ) -> tuple[MeshPlacement, TransmissionError | None]:
    """Load centre and mean stiffness of a pair under a deflection misalignment.

    Parameters
    ----------
    pair : GearPair
        The pair (its microgeometry and manufacturing misalignment apply).
    torque : float
        Torque on gear A (N m); 0 leaves the force at the face middle.
    flank : {1, -1}
        Loaded flank (`MeshState.flank`): the grid's axial direction along gear
        A's axis.
    deflection : Misalignment
        f_sh (m).
    points : int, optional
        Samples over the mesh period (-).

    Returns
    -------
    tuple
        (`MeshPlacement`, the `TransmissionError` or None for an unloaded mesh).
    """
    total = _with_manufacturing(pair, deflection)
    if torque == 0.0:
        return MeshPlacement(deflection, total, 0.0, 0.0, np.zeros(0), np.zeros(0)), None
    curve = transmission_error(pair, abs(torque), points=points, misalignment=total)
    line = curve.loads.sum(axis=1).mean(axis=0) / (pair.face_width / curve.axial.size)
    axial = flank * curve.axial
    centre = float(line @ axial / line.sum())
    stiffness = float(np.mean(curve.stiffness))
    return MeshPlacement(deflection, total, centre, stiffness, line, axial), curve


def _with_manufacturing(pair: GearPair, deflection: Misalignment) -> Misalignment:
    """f_sh + f_ma, component by component."""
    f_ma = pair.manufacturing_misalignment
    if f_ma is None:
        return deflection
    return Misalignment(in_plane=deflection.in_plane + f_ma.in_plane,
                        across_plane=deflection.across_plane + f_ma.across_plane)


def place_mesh(model: BuiltModel, name: str, load_centre: float, stiffness: float) -> None:
    """Move a linear mesh element's point of action along the face and set its stiffness.

    Parameters
    ----------
    model : BuiltModel
        A model with the linear mesh model (`BuildOptions.mesh_model`).
    name : str
        Mesh name.
    load_centre : float
        Point of action along gear A's shaft axis from the face middle (m).
    stiffness : float
        Mean mesh stiffness (N/m); 0 keeps the element's own.
    """
    mesh = model.registry.meshes[name]
    pair = model.box.meshes[name]
    middle = model.frame.to_model(model.state.meshes[name].pitch_point)
    mesh.contact = middle + load_centre * _axis(model, pair)
    if stiffness > 0.0:
        mesh.stiffness = stiffness
    sa, sb = (model.registry.gears[g].station for g in mesh.gears)
    c = mesh_coefficients(mesh.contact, mesh.line_of_action, sa.point, sb.point)
    model.mbs.SetObjectParameter(mesh.connector, "stiffnessMatrix",
                                 exu.MatrixContainer(mesh.stiffness * np.outer(c, c)))


def align_meshes(model: BuiltModel, *, tolerance: float = ALIGNMENT_TOLERANCE,
                 max_iterations: int = ALIGNMENT_ITERATIONS,
                 points: int = ALIGNMENT_POINTS) -> AlignmentSolution:
    """Iterate static deflection -> misalignment -> contact -> load centre to convergence.

    The model's mesh elements are moved to the converged load centres (`place_mesh`)
    and keep them.

    Parameters
    ----------
    model : BuiltModel
        A model with the linear mesh model.
    tolerance : float, optional
        Largest change of any mesh's f_sh at convergence (m).
    max_iterations : int, optional
        Static solutions allowed after the first (-).
    points : int, optional
        Samples over the mesh period of the contact solutions (-).

    Returns
    -------
    AlignmentSolution
        Per mesh placements, iteration count, history.

    Raises
    ------
    SolverError
        ``cause="alignment_iteration"``: the tolerance was not met in ``max_iterations``.
    """
    tolerance, max_iterations, points = _checked(model, tolerance, max_iterations, points)
    names = list(model.registry.meshes)
    solution = model.solve_static()
    current = _deflections(model, names, solution)
    x = np.array([m.in_plane for m in current.values()])
    history, changes = [x.copy()], [float(np.max(np.abs(x), initial=0.0))]
    omega, previous = 1.0, None
    for iteration in range(1, max_iterations + 1):
        assumed = {n: replace(current[n], in_plane=float(v)) for n, v in zip(names, x)}
        placements = _place_all(model, names, assumed, points)
        solution = model.solve_static()
        current = _deflections(model, names, solution)
        residual = np.array([m.in_plane for m in current.values()]) - x
        history.append(x + residual)
        changes.append(float(np.max(np.abs(residual), initial=0.0)))
        if changes[-1] < tolerance:
            final = {n: replace(placements[n], deflection=current[n],
                                misalignment=_with_manufacturing(model.box.meshes[n], current[n]))
                     for n in names}
            return AlignmentSolution(final, iteration, changes[-1], np.array(history),
                                     np.array(changes), tolerance, solution)
        omega, previous = _aitken(omega, previous, residual), residual
        x = x + omega * residual
    raise SolverError(f"mesh alignment did not converge in {max_iterations} iterations "
                      f"(last change of f_sh {changes[-1]:.3g} m, tolerance {tolerance:.3g} m)",
                      cause="alignment_iteration")


def _checked(model, tolerance, max_iterations, points) -> tuple[float, int, int]:
    """The iteration's options, checked, and the linear mesh model required."""
    if model.options.mesh_model != "linear":
        raise ModelError("the alignment iteration needs the linear mesh model",
                         "options.mesh_model")
    return (check_real(tolerance, "tolerance", unit="m", minimum=0.0, strict_minimum=True,
                       plausible=(1e-12, 1e-4)),
            check_int(max_iterations, "max_iterations", minimum=1, maximum=1000),
            check_int(points, "points", minimum=8, maximum=100_000))


def _deflections(model, names, solution) -> dict[str, Misalignment]:
    return {n: deflection_misalignment(model, n, solution.coordinates) for n in names}


def _place_all(model, names, assumed, points) -> dict[str, MeshPlacement]:
    """Contact with the assumed f_sh, then the mesh elements at their load centres."""
    out = {}
    for name in names:
        pair, state = model.box.meshes[name], model.state.meshes[name]
        placement, _ = contact_placement(pair, state.torque_a, state.flank, assumed[name], points)
        own = isinstance(pair.stiffness, PotentialEnergyStiffness)
        place_mesh(model, name, placement.load_centre, placement.stiffness if own else 0.0)
        out[name] = placement
    return out


def _aitken(omega: float, previous: np.ndarray | None, residual: np.ndarray) -> float:
    """Aitken's relaxation factor from two successive residuals (Irons-Tuck form)."""
    if previous is None:
        return 1.0
    step = residual - previous
    denominator = float(step @ step)
    if denominator == 0.0:
        return omega
    return float(np.clip(-omega * float(previous @ step) / denominator, 0.05, 2.0))
