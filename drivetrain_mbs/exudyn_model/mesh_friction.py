"""Flank friction of a mesh in the Exudyn model: load vectors and the time-domain load.

The friction of a mesh with `GearPair.friction` acts on the two gear stations as

    Q(t) = F_mesh(t) sum_j r_j(phi) g_j,   j = force, pitch moment, tilt moment,

F_mesh the normal mesh force of the run (the `MeshLaw` force of the nonlinear mesh
coordinate, k_0 delta + c_0 delta' of the linear mesh element), r_j(phi) the friction
loads per unit normal force of the static contact solution at the static torque
(`FlankFriction.ratios`, a Fourier series of ``BuildOptions.mesh_harmonics``
harmonics in the mesh angle phi of the mesh law) and g_j the generalized forces of a
unit load on the 12 coordinates (u, theta) of station A, then B (`friction_vectors`):

- force: e_m on gear B at the pitch point, -e_m on gear A, e_m = sign(omega_A)
  e_z x n_t the direction in which both flanks move across the transverse line of
  action n_t (e_z gear A's axis);
- pitch moment: sign(omega_A) e_z on gear B, the opposite on gear A;
- tilt moment: -sign(omega_A) n_t on gear B, the opposite on gear A, with the
  slices' axial positions taken along flank * e_z (`friction_vectors`).

It is one `ObjectGenericODE2` per mesh on the two stations (and the mesh coordinate
of the nonlinear model) whose ``forceUserFunction`` is set in time integration only, a Python callback
(`friction_function` says why not a native symbolic one). Static, linearized and frequency-domain
analyses do not see it; the frequency domain takes the same loads as sources
(`drivetrain_mbs.analyses.friction_sources`). The mesh angle follows the
transmission-error convention of the mesh law (phi = 0 when a tooth pair enters at
gear B's tip, the contact solution traversed with gear A driving).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import exudyn as exu
import exudyn.itemInterface as ii
import numpy as np

from ..components.gearing.flank_friction import FlankFriction, flank_friction
from ..components.gearing.mesh_models import PotentialEnergyStiffness
from ..components.gearing.transmission_error import transmission_error
from ..gearbox.checks import mesh_frame
from .kinematics import mesh_coefficients
from .mesh_law import MeshLaw

if TYPE_CHECKING:  # annotations only (the registry and the model import this module)
    from ..gearbox import Gearbox
    from ..gearbox.operating_state import OperatingState
    from .frame import ModelFrame
    from .model import BuiltModel
    from .options import BuildOptions
    from .registry import Registry


@dataclass(frozen=True, eq=False)
class FrictionEntry:
    """The friction load of one mesh in the model.

    Attributes
    ----------
    element : int
        Exudyn `ObjectGenericODE2` carrying the load.
    vectors : numpy.ndarray, shape (3, 12)
        g_j: generalized forces of a unit force (N), pitch moment and tilt moment
        (N m) on station A then B (N, N m per unit).
    curve : FlankFriction
        Friction of the static contact solution.
    harmonics : numpy.ndarray of complex, shape (3, H + 1)
        Fourier amplitudes r_{j,h} of the loads per unit normal force (-, m, m).
    mesh_coordinate : bool
        The element's last coordinate is the nonlinear mesh coordinate delta.
    """

    element: int
    vectors: np.ndarray
    curve: FlankFriction
    harmonics: np.ndarray
    mesh_coordinate: bool

    def ratio_at(self, angle: float) -> np.ndarray:
        """r_j(phi) of the three loads per unit normal force (-, m, m).

        Parameters
        ----------
        angle : float
            Mesh angle phi (rad).

        Returns
        -------
        numpy.ndarray, shape (3,)
            Re sum_h r_{j,h} exp(i h phi).
        """
        h = np.arange(self.harmonics.shape[1])
        return np.real(self.harmonics @ np.exp(1j * h * float(angle)))


def friction_vectors(line_of_action: np.ndarray, axis: np.ndarray, contact: np.ndarray,
                     center_a: np.ndarray, center_b: np.ndarray, spin: float,
                     flank: int = 1) -> np.ndarray:
    """Generalized forces of unit friction loads on the two gear stations (model frame).

    Parameters
    ----------
    line_of_action : numpy.ndarray, shape (3,)
        Unit normal force direction of gear A on gear B (-).
    axis : numpy.ndarray, shape (3,)
        Unit axis e_z of gear A (-).
    contact : numpy.ndarray, shape (3,)
        Pitch point at the middle of the face (m).
    center_a, center_b : numpy.ndarray, shape (3,)
        Station points of gear A and B (m).
    spin : float
        Sign of gear A's rotation about ``axis`` (-).
    flank : {1, -1}, optional
        Loaded flank of gear A (`MeshState.flank`). The contact solution's slice
        positions z run along ``flank * axis``: on the loaded flank with normal
        n = cos(beta_b) n_t - flank h_A sin(beta_b) e_z the contact line advances
        by flank h_A tan(beta_b) per unit of axial length along e_z, the contact
        solution's stagger is h_A tan(beta_b) z.

    Returns
    -------
    numpy.ndarray, shape (3, 12)
        Rows force, pitch moment, tilt moment; columns (u, theta) of A then B.
    """
    n = np.asarray(line_of_action, dtype=float)
    e_z = np.asarray(axis, dtype=float)
    n_t = n - n.dot(e_z) * e_z
    n_t /= np.linalg.norm(n_t)
    e_m = spin * np.cross(e_z, n_t)
    zero = np.zeros(3)
    force = np.concatenate([-e_m, -np.cross(contact - center_a, e_m),
                            e_m, np.cross(contact - center_b, e_m)])
    pitch = spin * np.concatenate([zero, -e_z, zero, e_z])
    tilt = spin * flank * np.concatenate([zero, n_t, zero, -n_t])
    return np.vstack([force, pitch, tilt])


def add_mesh_friction(mbs: exu.MainSystem, box: Gearbox, state: OperatingState, reg: Registry,
                      frame: ModelFrame, options: BuildOptions,
                      name: str) -> FrictionEntry | None:
    """Add the friction element of a mesh with `GearPair.friction` (None without, or unloaded).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system being built.
    box : Gearbox
        The gearbox.
    state : OperatingState
        Its static state.
    reg : Registry
        The registry, with the mesh's entry already added.
    frame : ModelFrame
        Housing -> model frame.
    options : BuildOptions
        Build options (``mesh_harmonics``).
    name : str
        Mesh name.

    Returns
    -------
    FrictionEntry or None
        The entry (also stored as the mesh entry's ``friction``).
    """
    pair, mesh_state = box.meshes[name], state.meshes[name]
    torque = abs(mesh_state.torque_a)
    if pair.friction is None or torque == 0.0:
        return None
    entry = reg.meshes[name]
    curve = flank_friction(pair, torque, contact=_contact(pair, torque, entry))
    sa, sb = (reg.gears[g].station for g in entry.gears)
    speed = state.shaft_speed[pair.gear_a.shaft] or box.topology.speed_ratio[pair.gear_a.shaft]
    axis = frame.to_model(mesh_frame(box, pair)["axis"])
    vectors = friction_vectors(entry.line_of_action, axis, entry.contact, sa.point, sb.point,
                               math.copysign(1.0, speed), mesh_state.flank)
    nodes = [sa.node, sb.node] + ([entry.coordinate_node] if entry.coordinate_node is not None
                                  else [])
    size = 6 * 2 + len(nodes) - 2
    element = mbs.AddObject(ii.ObjectGenericODE2(
        nodeNumbers=nodes, massMatrix=exu.MatrixContainer(np.zeros((size, size))),
        stiffnessMatrix=exu.MatrixContainer(np.zeros((size, size))),
        dampingMatrix=exu.MatrixContainer(np.zeros((size, size)))))
    harmonics = np.vstack(list(curve.ratios(options.mesh_harmonics).values()))
    entry.friction = FrictionEntry(element, vectors, curve, harmonics, len(nodes) == 3)
    return entry.friction


def _contact(pair, torque, entry):
    """The mesh's loaded contact solution: the one the mesh law computed, else solved here."""
    if entry.transmission_error is not None:
        return entry.transmission_error
    model = (pair.stiffness if isinstance(pair.stiffness, PotentialEnergyStiffness)
             else PotentialEnergyStiffness())
    return transmission_error(pair, torque, points=180, model=model)


def friction_function(entry: FrictionEntry, law: MeshLaw, mesh_row: np.ndarray) -> Callable:
    """The friction element's ``forceUserFunction`` for a run (a Python callback).

    Exudyn 1.13.6 cannot record this load as a native symbolic function: its symbolic
    vectors abort the interpreter beyond six entries (``free(): invalid pointer`` on
    ``exudyn.symbolic.Vector("q", [0.0] * 8)``), and the element has 12 or 13
    coordinates. The callback's cost per step is measured in
    ``benchmarks/mesh_friction.py``.

    Parameters
    ----------
    entry : FrictionEntry
        The friction of the mesh.
    law : MeshLaw
        The mesh law of the run (its angle, force and damping).
    mesh_row : numpy.ndarray, shape (12,)
        Mesh compression per station coordinate (`mesh_coefficients`), for the
        linear mesh element.

    Returns
    -------
    callable
        ``f(mbs, t, itemNumber, q, q_t)`` -> generalized forces on the element's
        coordinates (N, N m; 0 on the mesh coordinate).
    """
    vectors, size = entry.vectors, 12 + int(entry.mesh_coordinate)
    series = _Series(law, entry.harmonics)

    def force(mbs, t, item, q, q_t):
        powers = series.powers(law.phase + t * (law.mesh_frequency + 0.5 * law.acceleration * t))
        if not entry.mesh_coordinate:
            normal = (law.stiffness * (mesh_row @ np.asarray(q[:12]))
                      + law.damping * (mesh_row @ np.asarray(q_t[:12])))
        elif law.backlash == 0.0:
            normal = series.contact_force(powers, q[12], q_t[12])
        else:
            normal = law.force(t, q[12], q_t[12])
        out = np.zeros(size)
        out[:12] = normal * (np.real(entry.harmonics @ powers[:series.orders]) @ vectors)
        return out

    return force


class _Series:
    """The Fourier sums of a mesh law and a friction entry from one table of powers.

    `MeshLaw.force` sums each series term by term (about 0.2 ms a call); here
    exp(i h phi) is computed once per call for every series.
    """

    def __init__(self, law: MeshLaw, harmonics: np.ndarray) -> None:
        self.law = law
        self.orders = harmonics.shape[1]
        self.k = np.array((law.stiffness,) + law.stiffness_harmonics, dtype=complex)
        self.e = np.array((0.0,) + law.ste_harmonics, dtype=complex)
        self.h = np.arange(max(self.orders, len(self.k), len(self.e)))

    def powers(self, angle: float) -> np.ndarray:
        """exp(i h phi) for h = 0, 1, ... (-)."""
        return np.exp(1j * angle * self.h)

    def contact_force(self, powers: np.ndarray, delta: float, rate: float) -> float:
        """k(phi) (delta - e(phi)) + c(phi) delta', the law without backlash (N)."""
        law = self.law
        k = float(np.real(self.k @ powers[:len(self.k)]))
        e = float(np.real(self.e @ powers[:len(self.e)]))
        c = law.damping * (k / law.stiffness if law.proportional_damping else 1.0)
        return k * (delta - e) + c * rate


def set_friction_load(model: BuiltModel, name: str, law: MeshLaw | None) -> None:
    """Set (a run's law) or remove (None) the friction force function of a mesh.

    Parameters
    ----------
    model : BuiltModel
        The model.
    name : str
        Mesh name; nothing happens for a mesh without friction.
    law : MeshLaw or None
        The mesh law of the transient run; None for the other phases (no load).
    """
    mesh = model.registry.meshes[name]
    entry = mesh.friction
    if entry is None:
        return
    if law is None:
        model.mbs.SetObjectParameter(entry.element, "forceUserFunction", 0)
        return
    sa, sb = (model.registry.gears[g].station for g in mesh.gears)
    row = mesh_coefficients(mesh.contact, mesh.line_of_action, sa.point, sb.point)
    key = ("friction", name, law.acceleration, law.damping, law.proportional_damping)
    function = model.cached_user_function(key, lambda: friction_function(entry, law, row))
    model.mbs.SetObjectParameter(entry.element, "forceUserFunction", function)
