"""Frequency-domain forced response: dynamic factor, mesh and bearing forces vs speed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._threads import single_blas
from .._validation import check_instance, check_int, check_sequence
from ..errors import ModelError
from ..namemap import NameMap
from .damping_spec import DampingSpec, _mesh_coefficient
from .harmonic_solver import (ModalSolver, Source, direct_solve, engine_sources, mesh_sources,
                              unbalance_sources)


@dataclass(frozen=True)
class Peak:
    """A peak of a speed sweep.

    Attributes
    ----------
    speed : float
        Input speed (rad/s).
    value : float
        Peak value (the quantity's unit).
    source : str
        Excitation that dominates there.
    frequency : float
        That source's frequency at the peak (Hz).
    mode : int
        Index of the nearest eigenfrequency (-).
    mode_frequency : float
        That eigenfrequency (Hz).
    label : str
        Its description.
    """

    speed: float
    value: float
    source: str
    frequency: float
    mode: int
    mode_frequency: float
    label: str


@dataclass(frozen=True)
class ForcedResponse:
    """Harmonic response of a gearbox over a speed sweep.

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    sources : list of Source
        Excitations (mesh harmonics, engine orders, unbalances).
    static_force : NameMap of float
        Static normal force of each mesh (N).
    mesh_force : NameMap of numpy.ndarray
        Complex dynamic normal force per speed and source, (n_speeds, n_sources) (N).
    bearing_force : NameMap of numpy.ndarray
        Complex force on each bearing, (n_speeds, n_sources, 3), housing frame (N).
    point_response : dict
        (shaft, position) -> complex (n_speeds, n_sources, 6) translation (m)
        and rotation (rad), housing frame.
    damping : DampingSpec
        The damping used.
    linearization : Linearization
        The linear model.
    housing_response : numpy.ndarray or None
        With a flexible housing: complex amplitudes of its coordinates (bore-centre
        motions in the housing frame, modal), (n_speeds, n_sources, m) (m, rad, -);
        the input of `drivetrain_mbs.erp_spectrum`.
    bearing_moment : NameMap of numpy.ndarray or None
        Complex moment on each bearing about its centre (tilting stiffness),
        (n_speeds, n_sources, 3), housing frame (N m).
    """

    speeds: np.ndarray
    sources: list
    static_force: NameMap
    mesh_force: NameMap
    bearing_force: NameMap
    point_response: dict
    damping: DampingSpec
    linearization: object = field(repr=False)
    housing_response: np.ndarray | None = field(default=None, repr=False)
    bearing_moment: NameMap | None = field(default=None, repr=False)

    @property
    def dynamic_factor(self) -> NameMap:
        """(F_static + sum of the dynamic force amplitudes) / F_static per mesh and speed (-)."""
        return NameMap((name, (self.static_force[name] + np.abs(f).sum(axis=1))
                        / self.static_force[name]) for name, f in self.mesh_force.items())

    @property
    def bearing_force_p2p(self) -> NameMap:
        """Peak-to-peak bearing force 2 sum ||F_s|| over the sources, per speed (N)."""
        return NameMap((name, 2.0 * np.linalg.norm(f, axis=2).sum(axis=1))
                       for name, f in self.bearing_force.items())

    def excitation_frequencies(self) -> np.ndarray:
        """Frequency of every source at every speed, (n_speeds, n_sources) (Hz)."""
        factors = np.array([s.factor for s in self.sources])
        return np.outer(np.abs(self.speeds), factors) / (2 * math.pi)

    def peaks(self, mesh: str | None = None, count: int = 5) -> list[Peak]:
        """Largest local maxima of a mesh's dynamic factor, with the nearest mode.

        Parameters
        ----------
        mesh : str, optional
            Mesh name; default the first.
        count : int, optional
            Number of peaks (-).

        Returns
        -------
        list of Peak
            Descending by value.
        """
        from .modal import modes_of
        name = mesh or next(iter(self.mesh_force))
        df = self.dynamic_factor[name]
        inner = [i for i in range(len(df)) if (i == 0 or df[i] >= df[i - 1])
                 and (i == len(df) - 1 or df[i] >= df[i + 1])]
        inner = sorted(inner, key=lambda i: -df[i])[:count]
        modes = modes_of(self.linearization)
        freqs = self.excitation_frequencies()
        out = []
        for i in inner:
            s = int(np.argmax(np.abs(self.mesh_force[name][i])))
            f = freqs[i, s]
            j = int(np.argmin(np.abs(modes.frequencies - f)))
            out.append(Peak(float(self.speeds[i]), float(df[i]), self.sources[s].name, float(f), j,
                            float(modes.frequencies[j]), modes.labels[j]))
        return out

    def plot(self, axes=None):
        """Dynamic factor of every mesh against input speed (the damping article's Figure 4).

        Parameters
        ----------
        axes : sequence of matplotlib Axes, optional
            One per mesh; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from ..plotting import plot_dynamic_factor
        return plot_dynamic_factor({"": self}, axes)

    def plot_bearings(self, ax=None):
        """Peak-to-peak bearing forces against input speed (the article's Figures 12-13).

        Parameters
        ----------
        ax : matplotlib Axes, optional
            Where to draw; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        from ..plotting import plot_bearing_p2p
        return plot_bearing_p2p(self, ax)


@single_blas
def forced_response(box, torque: float | None = None, speeds=None, harmonics: int = 2,
                    damping: DampingSpec | None = None, options=None, points=(),
                    unbalance=None, n_modes: int | None = None, method: str = "modal",
                    linearization=None) -> ForcedResponse:
    """Forced response to the mesh excitations over a range of input speeds.

    Each loaded mesh is excited by k_m e_h along its line of action, e_h the
    harmonics of its loaded static transmission error (`dm.transmission_error`,
    with the pair's microgeometry) and k_m its mean mesh stiffness, at h times
    the mesh frequency of each speed; the operating point's engine orders and
    given unbalances add their own sources. Speed-dependent bearing stiffness and
    the gyroscopic terms follow the speed. With engine orders a speed-driven
    input (the default ``BuildOptions(input_boundary="speed")``) sets the mean
    speed only: its torsion is free in the linear model, so the orders' torque
    acts against the input side's inertia, as with a torque-driven input
    (``Linearization.released``; docs/exudyn_model.md, "Engine orders in the
    forced response").

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    torque : float, optional
        Input torque of the static state (N m); default the model's operating one.
    speeds : sequence of float
        Input speeds (rad/s), >= 0.
    harmonics : int, optional
        Mesh harmonics per mesh (-).
    damping : DampingSpec or {"default", "none"}, optional
        Damping; default `DampingSpec()` (the damping article's typical values),
        ``"none"`` for `DampingSpec.none()` (the words of study files).
    options : BuildOptions, optional
        Model options.
    points : sequence of (str, float), optional
        (shaft, position) stations whose response is reported (-, m).
    unbalance : mapping of str to float, optional
        Gear or disk name -> unbalance (kg m).
    n_modes : int, optional
        Modes of the modal solution; default those below 3x the highest
        excitation frequency (at least 60).
    method : {"modal", "direct"}, optional
        Modal superposition with static correction, or full solves (reference).
    linearization : Linearization, optional
        A linearization to reuse (its torque wins over ``torque``).

    Returns
    -------
    ForcedResponse
        Mesh and bearing forces, dynamic factors, point responses.
    """
    speeds, damping, points, unbalance = _checked(box, torque, speeds, damping, points, unbalance,
                                                  n_modes, method, linearization)
    harmonics = check_int(harmonics, "harmonics", minimum=1, maximum=20)
    lin = linearization if linearization is not None else _linearize(box, torque, speeds, options)
    sources = mesh_sources(lin, harmonics) + engine_sources(lin) + unbalance_sources(lin, unbalance)
    if not sources:
        raise ModelError("nothing excites this gearbox (no loaded mesh, engine order or "
                         "unbalance)", "torque")
    return response_of(lin, speeds, sources, damping, points, n_modes, method)


def response_of(lin, speeds: np.ndarray, sources: list[Source], damping: DampingSpec,
                points=(), n_modes: int | None = None, method: str = "modal",
                solver: ModalSolver | None = None, bearings: bool = True) -> ForcedResponse:
    """Forced response of a linearization to given sources (see `forced_response`).

    Parameters
    ----------
    lin : Linearization
        The linear model.
    speeds : numpy.ndarray
        Input speeds (rad/s).
    sources : list of Source
        Excitations.
    damping : DampingSpec
        Damping.
    points : sequence of (str, float), optional
        Stations to report (-, m).
    n_modes : int, optional
        Modes of the modal solution.
    method : {"modal", "direct"}, optional
        Solution method.
    solver : ModalSolver, optional
        A modal solver to reuse (same linearization).
    bearings : bool, optional
        Compute the bearing forces (False leaves them out, for studies of the
        dynamic factor only).

    Returns
    -------
    ForcedResponse
        The response.
    """
    model = lin.model
    rows, layout = _output_rows(lin, points, bearings)
    d = damping.matrix(lin)
    if method == "modal":
        max_f = max(s.factor for s in sources) * np.max(np.abs(speeds)) / (2 * math.pi)
        solver = solver or ModalSolver(lin, n_modes, max_f, speed=float(np.max(np.abs(speeds))))
        amp = solver.solve(d, damping.modal_ratio, speeds, sources, rows)
    elif method == "direct":
        if damping.modal_ratio:
            raise ModelError("the direct method takes no modal damping ratio", "damping.modal_ratio")
        amp = direct_solve(lin, d, speeds, sources, rows)
    else:
        raise ModelError(f"unknown method {method!r}; use 'modal' or 'direct'", "method")
    w = np.outer(np.abs(speeds), [s.factor for s in sources])
    meshes, static = {}, {}
    for name, sl in layout["meshes"].items():
        c_m = _mesh_coefficient(damping.mesh, model.box.meshes[name], lin)
        k_m = model.registry.meshes[name].stiffness
        own = np.array([s.excitation if s.mesh == name else 0.0 for s in sources])
        delta = amp[:, :, sl]
        meshes[name] = k_m * (delta - own[None, :]) + 1j * w * c_m * delta
        static[name] = lin.static.mesh_forces[name]
    loads = {name: _bearing_force(lin, name, amp[:, :, sl], speeds, w, damping)
             for name, sl in layout["bearings"].items()}
    bearings = {name: load[..., :3] for name, load in loads.items()}
    moments = {name: load[..., 3:] for name, load in loads.items()}
    frame = model.frame
    response = {key: np.concatenate([frame.to_housing(amp[:, :, sl][..., :3]),
                                     frame.to_housing(amp[:, :, sl][..., 3:])], axis=-1)
                for key, sl in layout["points"].items()}
    housing = amp[:, :, layout["housing"]["q"]] if layout["housing"] else None
    return ForcedResponse(speeds, sources, NameMap(static.items()), NameMap(meshes.items()),
                          NameMap(bearings.items()), response, damping, lin, housing,
                          NameMap(moments.items()))


def _checked(box, torque, speeds, damping, points, unbalance, n_modes, method, linearization):
    """The arguments of `forced_response`, checked before any work (see `arguments`)."""
    from . import arguments as a
    a.check_box(box)
    torque = a.check_torque(torque)
    if linearization is not None:
        from .linearization import Linearization
        check_instance(linearization, "linearization", Linearization, "a Linearization")
        op, torque = linearization.model.operating, linearization.model.operating.input_torque
    else:
        op = box.operating
    a.check_engine_orders(op, torque)
    a.check_modes(n_modes)
    a.check_method(method)
    return (a.check_speeds(speeds), a.check_damping(damping), a.check_stations(box, points),
            a.check_unbalance(box, unbalance))


def _linearize(box, torque, speeds, options):
    from ..components.excitation import OperatingPoint
    from .linearization import linearize
    op0 = box.operating
    t = (op0.input_torque if op0 else 0.0) if torque is None else float(torque)
    first = _speeds(speeds)[0]
    excitation = op0.excitation if op0 else None
    # engine orders: a speed-driven input holds the mean speed only (harmonic_solver.engine_sources)
    release = ("input",) if excitation is not None else ()
    return linearize(box, OperatingPoint(first, t, excitation), options, release=release)


def _speeds(speeds) -> np.ndarray:
    if speeds is None:
        raise ModelError("give the input speeds (rad/s)", "speeds")
    values = np.array([float(s) for s in check_sequence(speeds, "speeds")])
    if len(values) == 0 or not np.all(np.isfinite(values)):
        raise ModelError("needs finite input speeds (rad/s)", "speeds")
    return values


def _output_rows(lin, points, bearings: bool = True):
    rows, layout = [], {"meshes": {}, "bearings": {}, "points": {}, "housing": {}}
    model = lin.model

    def add(group, key, block):
        start = sum(len(r) for r in rows)
        rows.append(block)
        layout[group][key] = slice(start, start + len(block)) if len(block) > 1 else start

    for name in model.box.meshes:
        add("meshes", name, lin.mesh_row(name)[None])
    for name, part in (model.registry.bearings.items() if bearings else ()):
        add("bearings", name, lin.bearing_rows(name))
    for shaft, position in points:
        add("points", (shaft, position), lin.station_rows(shaft, position))
    if model.registry.housing is not None:
        add("housing", "q", lin.housing_rows())
    return np.vstack(rows), layout


def _bearing_force(lin, name, u, speeds, w, damping) -> np.ndarray:
    """Load on a bearing (K_b(speed) + i w D_b) u: force and moment, housing frame,
    (n_speeds, n_sources, 6)."""
    model = lin.model
    bearing = model.box.bearings[name]
    spec = damping.bearing if damping.bearing is not None else bearing.damping
    _, d_b = model.bearing_damping(name, spec) if spec is not None else (None, np.zeros((6, 6)))
    ratio = model.box.topology.speed_ratio[bearing.shaft]
    out = np.zeros(u.shape[:2] + (6,), dtype=complex)
    for i, speed in enumerate(speeds):
        _, k_b = model.bearing_stiffness(name, lin.static.bearing_loads[name], speed * ratio)
        loads = u[i] @ k_b.T + 1j * w[i][:, None] * (u[i] @ d_b.T)
        out[i] = np.concatenate([model.frame.to_housing(loads[:, :3]),
                                 model.frame.to_housing(loads[:, 3:])], axis=-1)
    return out


