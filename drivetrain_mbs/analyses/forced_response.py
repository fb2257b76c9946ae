"""Frequency-domain forced response: dynamic factor, mesh and bearing forces vs speed."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .._threads import single_blas
from drivetrain_base.validation import check_instance, check_int, check_sequence
from ..choices import ResponseMethod
from ..components.excitation import OperatingPoint
from ..errors import ModelError
from drivetrain_base.namemap import NameMap
from ..plotting import plot_bearing_p2p, plot_dynamic_factor
from ..results import AXES, DOFS, Arrays, Tabulated, name_labels, speed_coords
from . import argument_checks as checks
from .argument_checks import Stations
from .damping_spec import DampingSpec, _mesh_coefficient
from .friction_sources import friction_sources
from .gear_error_sources import gear_error_sources
from .harmonic_solver import (ModalSolver, Source, direct_solve, engine_sources, mesh_sources,
                              unbalance_sources, zero_sources)
from .linearization import Linearization, linearize
from .modal import modes_of
from .peaks import (TOLERANCE, Refinement, ResolvedPeak, grid_line, labelled_peak, local_maxima,
                    refine_maxima)

if TYPE_CHECKING:
    from collections.abc import Sequence
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..exudyn_model import BuildOptions
    from ..gearbox import Gearbox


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
class ForcedResponse(Tabulated):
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
    refinement : Refinement or None
        Resolved maxima between the grid speeds of the dynamic factor of every
        mesh, then the peak-to-peak force of every bearing (`peaks.refine_maxima`);
        None when computed with ``resolve=False`` or without damping.
    bounded : bool
        False without any damping: every excited resonance is unbounded and
        the resolved maxima are ``inf``.
    n_modes : int or None
        Basis size of the modal solution (modes and Ritz vectors; None: direct).
    zero_sources : tuple of str
        Excitations whose load is zero at this operating point (unloaded meshes,
        zero harmonics or orders): listed, not hidden.
    critical_speeds : numpy.ndarray
        Speeds in the grid's range where a source's frequency meets an undamped
        eigenfrequency (the refinement's seeds) (rad/s).
    solver : ModalSolver or None
        The modal solver used (None for direct solves without refinement), for
        responses of the same model at other speeds (`drivetrain_mbs.erp_spectrum`).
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
    refinement: Refinement | None = field(default=None, repr=False)
    bounded: bool = True
    n_modes: int | None = None
    zero_sources: tuple = ()
    critical_speeds: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    solver: ModalSolver | None = field(default=None, repr=False, compare=False)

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

    @property
    def maximum_grid(self) -> NameMap:
        """Largest dynamic factor of each mesh on the speed grid alone (-): depends on the grid."""
        return NameMap((name, float(np.max(df))) for name, df in self.dynamic_factor.items())

    @property
    def maximum(self) -> NameMap:
        """Resolved maximum dynamic factor of each mesh, the converged peak (-); ``inf`` undamped.

        Raises
        ------
        ModelError
            When the response was computed with ``resolve=False``.
        """
        return NameMap(zip(self.mesh_force, self._resolved(0, len(self.mesh_force))))

    @property
    def bearing_maximum_grid(self) -> NameMap:
        """Largest peak-to-peak force of each bearing on the speed grid alone (N)."""
        return NameMap((name, float(np.max(f))) for name, f in self.bearing_force_p2p.items())

    @property
    def bearing_maximum(self) -> NameMap:
        """Resolved maximum peak-to-peak force of each bearing (N); ``inf`` undamped.

        Raises
        ------
        ModelError
            When the response was computed with ``resolve=False``.
        """
        start = len(self.mesh_force)
        return NameMap(zip(self.bearing_force, self._resolved(start, start + len(
            self.bearing_force))))

    def _resolved(self, start: int, stop: int) -> list[float]:
        if not self.bounded:
            return [math.inf] * (stop - start)
        if self.refinement is None:
            raise ModelError("computed without peak refinement; use resolve=True", "resolve")
        return [float(v) for v in self.refinement.maximum[start:stop]]

    def resolved_peaks(self, mesh: str | None = None, count: int = 5,
                       bearing: str | None = None) -> list[ResolvedPeak]:
        """Peaks of a mesh's dynamic factor (or a bearing's force) resolved between grid speeds.

        Parameters
        ----------
        mesh : str, optional
            Mesh name; default the first.
        count : int, optional
            Number of peaks (-).
        bearing : str, optional
            A bearing instead: peaks of its peak-to-peak force.

        Returns
        -------
        list of ResolvedPeak
            Descending by value; without damping the resonances next to the
            largest grid maxima, at the critical speeds, with value ``inf``.
        """
        names = list(self.mesh_force) + list(self.bearing_force)
        q = names.index(bearing if bearing is not None else (mesh or names[0]))
        modes = modes_of(self.linearization)
        if not self.bounded:
            return self._unbounded_peaks(q, count, modes)
        if self.refinement is None:
            raise ModelError("computed without peak refinement; use resolve=True", "resolve")
        return [self._peak(p.speed, p.value, p.grid_value, p.converged, p.change, p.evaluations,
                           modes) for p in self.refinement.peaks[q][:count]]

    def _unbounded_peaks(self, q: int, count: int, modes) -> list[ResolvedPeak]:
        quantity = (list(self.dynamic_factor.values()) + list(self.bearing_force_p2p.values()))[q]
        critical = self.critical_speeds
        out = []
        for i in local_maxima(quantity, count):
            speed = float(critical[np.argmin(np.abs(critical - self.speeds[i]))]) \
                if len(critical) else float(self.speeds[i])
            out.append(self._peak(speed, math.inf, float(quantity[i]), False, math.inf, 0, modes))
        return out

    def _peak(self, speed, value, grid_value, converged, change, evaluations, modes):
        return labelled_peak(speed, value, grid_value, converged, change, evaluations,
                             factors=[s.factor for s in self.sources],
                             names=[s.name for s in self.sources], modes=modes,
                             bounded=self.bounded)

    def describe(self) -> str:
        """How the response was computed: grid, refinement, basis, boundary, zero sources.

        Returns
        -------
        str
            A few lines of text.
        """
        lines = [grid_line(self.speeds)
                 + ("" if len(self.speeds) == 1 else " (curves on the grid)")]
        if not self.bounded:
            lines.append("no damping: every excited resonance is unbounded, resolved maxima are "
                         "inf; a grid maximum only says where the grid points fell")
        elif len(self.speeds) == 1:
            lines.append("a single speed: its values are the maxima (nothing to resolve)")
        elif self.refinement is not None:
            r = self.refinement
            lines.append(f"maxima resolved between the grid speeds: {r.evaluations} extra speeds, "
                         f"last change {r.reached:.1e} (tolerance {r.tolerance:g}), "
                         f"{'converged' if r.converged else 'NOT converged'}")
        else:
            lines.append("maxima not resolved (resolve=False): grid maxima only")
        basis = f"modal, {self.n_modes} basis vectors" if self.n_modes else "direct solves"
        lines.append(f"solution: {basis}; input boundary: "
                     f"{self.linearization.model.options.input_boundary}")
        lines += [f"source {name}: zero at this point" for name in self.zero_sources]
        return "\n".join(lines)

    def plot(self, axes: Sequence[Axes] | None = None) -> Figure:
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
        return plot_dynamic_factor({"": self}, axes)

    def plot_bearings(self, ax: Axes | None = None) -> Figure:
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
        return plot_bearing_p2p(self, ax)

    def to_arrays(self) -> Arrays:
        """Dynamic factors, complex mesh and bearing forces, peak-to-peak bearing forces.

        Returns
        -------
        Arrays
            Variables over ``mesh``, ``bearing``, ``speed``, ``source``, ``axis``
            and (with response points) ``point`` x ``dof``; the maxima are resolved
            between the grid speeds (inf undamped), ``*_grid`` the grid's own; with a flexible housing
            (``options.housing = "flexible"``) also its ERP per speed and source
            (`erp_spectrum` defaults: air, radiation loss factor 1), summed, and in dB.
        """
        meshes, bearings = list(self.mesh_force), list(self.bearing_force)
        ns, nq = len(self.speeds), len(self.sources)
        df = np.array([self.dynamic_factor[m] for m in meshes]).reshape(len(meshes), ns)
        p2p = np.array([self.bearing_force_p2p[b] for b in bearings]).reshape(len(bearings), ns)
        data = {
            "dynamic_factor": (("mesh", "speed"), df, "-"),
            "max_dynamic_factor": (("mesh",), _resolved_or_grid(self, "maximum", df), "-"),
            "max_dynamic_factor_grid": (("mesh",), df.max(axis=1), "-"),
            "static_force": (("mesh",), np.array([self.static_force[m] for m in meshes]), "N"),
            "mesh_force": (("mesh", "speed", "source"),
                           np.array([self.mesh_force[m] for m in meshes]).reshape(-1, ns, nq), "N"),
            "bearing_force_p2p": (("bearing", "speed"), p2p, "N"),
            "max_bearing_force_p2p": (("bearing",),
                                      _resolved_or_grid(self, "bearing_maximum", p2p),
                                      "N"),
            "max_bearing_force_p2p_grid": (("bearing",), p2p.max(axis=1), "N"),
            "bearing_force": (("bearing", "speed", "source", "axis"),
                              np.array([self.bearing_force[b] for b in bearings]).reshape(
                                  -1, ns, nq, 3), "N"),
            "source_frequency": (("speed", "source"), self.excitation_frequencies(), "Hz"),
        }
        coords = dict(speed_coords(self.speeds), mesh=("mesh", name_labels(meshes), "-"),
                      bearing=("bearing", name_labels(bearings), "-"), axis=("axis", AXES, "-"),
                      source=("source", np.array([s.name for s in self.sources], dtype=str), "-"))
        if self.point_response:
            keys = list(self.point_response)
            data["point_response"] = (("point", "speed", "source", "dof"),
                                      np.array([self.point_response[k] for k in keys]), "m or rad")
            coords["point"] = ("point", np.array([f"{s}@{p:g}" for s, p in keys]), "-")
            coords["dof"] = ("dof", DOFS, "m or rad")
        table = ("dynamic_factor", "max_dynamic_factor", "max_dynamic_factor_grid", "static_force",
                 "bearing_force_p2p", "max_bearing_force_p2p", "max_bearing_force_p2p_grid")
        if getattr(self, "housing_response", None) is not None:
            data.update(_erp_variables(self))
            table = table + ("erp_summed", "erp_db")
        return Arrays(data, coords, table)


def _resolved_or_grid(result, name: str, grid: np.ndarray) -> np.ndarray:
    """Resolved maxima (inf undamped); the grid's when computed with ``resolve=False``."""
    if not result.bounded or result.refinement is not None:
        return np.array(list(getattr(result, name).values()), dtype=float).reshape(len(grid))
    return grid.max(axis=1)


def _erp_variables(result) -> dict:
    """ERP of a forced response with the flexible housing: per source, summed, in dB."""
    # local: erp_spectrum imports this module (its ERP builds on ForcedResponse)
    from .erp_spectrum import erp_spectrum
    spectrum = erp_spectrum(result, resolve=False)  # the curves only
    return {"erp": (("speed", "source"), spectrum.total, "W"),
            "erp_summed": (("speed",), spectrum.summed, "W"),
            "erp_db": (("speed",), spectrum.db(), "dB re 1e-12 W")}


@single_blas
def forced_response(box: Gearbox, operating: OperatingPoint | None = None, *,
                    speeds: ArrayLike | None = None, torque: float | None = None,
                    harmonics: int = 2, damping: DampingSpec | str | None = None,
                    options: BuildOptions | None = None, stations: Stations = (),
                    unbalance: Mapping[str, float] | None = None, n_modes: int | None = None,
                    method: ResponseMethod = "modal", linearization: Linearization | None = None,
                    resolve: bool = True, tolerance: float = TOLERANCE) -> ForcedResponse:
    """Forced response to the mesh excitations over a range of input speeds.

    Each loaded mesh is excited by k_m e_h along its line of action, e_h the
    harmonics of its loaded static transmission error (`dm.transmission_error`,
    with the pair's microgeometry) and k_m its mean mesh stiffness, at h times
    the mesh frequency of each speed; the operating point's engine orders and
    given unbalances add their own sources, a pair with `GearPair.friction` its flank
    friction (`friction_sources`), gears with manufacturing deviations (`Gear.errors`)
    theirs at rotation orders (`gear_error_sources`). Speed-dependent bearing stiffness and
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
    operating : OperatingPoint, optional
        Operating point (its torque and engine orders; its speed is replaced by
        ``speeds``); default the gearbox's own.
    speeds : sequence of float
        Input speeds (rad/s), >= 0 (keyword only, as every argument after
        ``operating``).
    torque : float, optional
        Input torque of the static state (N m); default the operating point's.
    harmonics : int, optional
        Mesh harmonics per mesh (-).
    damping : DampingSpec or {"default", "none"}, optional
        Damping; default `DampingSpec()` (the damping article's typical values),
        ``"none"`` for `DampingSpec.none()` (the words of study files).
    options : BuildOptions, optional
        Model options.
    stations : sequence of (str, float), optional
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
    resolve : bool, optional
        Resolve the maxima of the dynamic factors and bearing forces between the
        grid speeds (`ForcedResponse.maximum`); the curves keep the given speeds.
    tolerance : float, optional
        Relative change of a peak value at which its refinement stops (-).

    Returns
    -------
    ForcedResponse
        Mesh and bearing forces, dynamic factors, point responses, resolved maxima.
    """
    operating = checks.check_optional_operating(operating, "forced_response")
    speeds, damping, stations, unbalance = _checked(box, operating, torque, speeds, damping,
                                                    stations, unbalance, n_modes, method,
                                                    linearization)
    harmonics = check_int(harmonics, "harmonics", minimum=1, maximum=20)
    lin = linearization if linearization is not None else _linearize(box, operating, torque,
                                                                      speeds, options)
    sources = mesh_sources(lin, harmonics) + engine_sources(lin) + unbalance_sources(lin, unbalance)
    sources += friction_sources(lin, harmonics)
    sources += gear_error_sources(lin, harmonics)  # the gears' deviations (Gear.errors)
    if not sources:
        raise ModelError("nothing excites this gearbox (no loaded mesh, engine order or "
                         "unbalance)", "torque")
    return response_of(lin, speeds, sources, damping, stations, n_modes, method, resolve=resolve,
                       tolerance=tolerance, zero=tuple(zero_sources(sources, lin)))


def response_of(lin: Linearization, speeds: np.ndarray, sources: list[Source],
                damping: DampingSpec, stations: Stations = (), n_modes: int | None = None,
                method: ResponseMethod = "modal",
                solver: ModalSolver | None = None, bearings: bool = True, *,
                resolve: bool = False, tolerance: float = TOLERANCE,
                zero: tuple = (), damping_matrix: np.ndarray | None = None) -> ForcedResponse:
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
    stations : sequence of (str, float), optional
        (shaft, position) stations to report (-, m).
    n_modes : int, optional
        Modes of the modal solution.
    method : {"modal", "direct"}, optional
        Solution method.
    solver : ModalSolver, optional
        A modal solver to reuse (same linearization).
    bearings : bool, optional
        Compute the bearing forces (False leaves them out, for studies of the
        dynamic factor only).
    resolve : bool, optional
        Resolve the maxima between the grid speeds (`ForcedResponse.refinement`).
    tolerance : float, optional
        Relative change of a peak value at which its refinement stops (-).
    zero : tuple of str, optional
        Names of excitations that are zero at this point (reported, `ForcedResponse.describe`).
    damping_matrix : numpy.ndarray, optional
        ``damping.matrix(lin)`` when already computed (the refinement's repeated calls).

    Returns
    -------
    ForcedResponse
        The response.
    """
    model = lin.model
    d = damping.matrix(lin) if damping_matrix is None else damping_matrix
    if method == "modal" or resolve:
        solver = solver or _solver(lin, speeds, sources, n_modes)
    rows, layout = _rows_of(lin, stations, bearings, solver)
    if method == "modal":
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
    result = ForcedResponse(speeds, sources, NameMap(static.items()), NameMap(meshes.items()),
                            NameMap(bearings.items()), response, damping, lin, housing,
                            NameMap(moments.items()), n_modes=len(solver.omega2)
                            if method == "modal" else None, zero_sources=tuple(zero),
                            solver=solver)
    if not resolve:
        return result
    return _resolved(result, solver, method, bool(layout["bearings"]), tolerance, d)


def _solver(lin, speeds, sources, n_modes) -> ModalSolver:
    max_f = max(s.factor for s in sources) * np.max(np.abs(speeds)) / (2 * math.pi)
    return ModalSolver(lin, n_modes, max_f, speed=float(np.max(np.abs(speeds))))


def _resolved(result: ForcedResponse, solver: ModalSolver, method: str, bearings: bool,
              tolerance: float, d: np.ndarray) -> ForcedResponse:
    """The response with its maxima resolved between the grid speeds (or flagged unbounded)."""
    import dataclasses
    damping = result.damping
    seeds = critical_speeds(solver, result.sources, result.speeds)
    if not (np.any(d) or damping.modal_ratio > 0.0):
        return dataclasses.replace(result, bounded=False, critical_speeds=seeds)
    lin, sources = result.linearization, result.sources

    def evaluate(extra):
        more = response_of(lin, np.asarray(extra), sources, damping, method=method,
                           solver=solver, bearings=bearings, damping_matrix=d)
        return _quantities(more)

    values = _quantities(result)
    floors = np.r_[np.ones(len(result.mesh_force)), np.zeros(len(result.bearing_force))]
    kept = seeds if bearings else _relevant_seeds(result, solver, d, values)
    refinement = refine_maxima(evaluate, result.speeds, values, floors, kept,
                               tolerance=tolerance)
    return dataclasses.replace(result, refinement=refinement, critical_speeds=seeds)


SEED_SHARE = 0.1
"""A critical speed is refined when its estimated resonance peak of a mesh's dynamic part
reaches this share of the grid's largest one (-); see `_relevant_seeds`."""


def _quantities(result: ForcedResponse) -> np.ndarray:
    """Dynamic factor of every mesh then peak-to-peak force of every bearing, per speed."""
    rows = list(result.dynamic_factor.values()) + list(result.bearing_force_p2p.values())
    return np.array(rows).reshape(len(rows), len(result.speeds))


def critical_speeds(solver: ModalSolver, sources: list[Source],
                    speeds: Sequence[float]) -> np.ndarray:
    """Speeds in the range of ``speeds`` where a source meets an undamped eigenfrequency.

    Parameters
    ----------
    solver : ModalSolver
        The reduced model (its basis, gyroscopic terms and bearing stiffness).
    sources : list of Source
        Excitations (their frequency factors).
    speeds : sequence of float
        The speed range's samples (rad/s, signed speeds by magnitude).

    Returns
    -------
    numpy.ndarray
        Ascending, distinct (rad/s, positive).
    """
    found = [r[0] for r in _resonances(solver, sources, speeds).values()]
    return np.unique(np.concatenate(found)) if found else np.zeros(0)


def _resonances(solver: ModalSolver, sources: list[Source], speeds) -> dict:
    """factor -> (critical speeds, shapes) over the speed range, cached on the solver."""
    s = np.abs(np.asarray(speeds, dtype=float))
    low, high = float(s.min()), float(s.max())
    cache = solver.__dict__.setdefault("_resonances", {})
    out = {}
    for factor in sorted({src.factor for src in sources}):
        key = (factor, low, high)
        if key not in cache:
            cache[key] = solver.resonances(factor, low, high)
        out[factor] = cache[key]
    return out


def _relevant_seeds(result: ForcedResponse, solver: ModalSolver, d: np.ndarray,
                    values: np.ndarray) -> np.ndarray:
    """Critical speeds whose single-resonance estimate can matter for a mesh's maximum.

    At an undamped critical speed Omega_k with shape x (the pencil is Hermitian,
    so x is its left vector too), a light damping D_r bounds the response to
    x (x^H F) / (i f Omega_k x^H D_r x); its mesh deflection times the mesh's
    stiffness and damping, over the static force, estimates the resonance's rise
    of the dynamic factor. Kept when it reaches `SEED_SHARE` of the grid's
    largest rise (a resonance that low cannot make the maximum), or when nothing
    damps it.
    """
    lin, damping = result.linearization, result.damping
    phi = solver.basis
    d_r = solver.reduced_damping(d, damping.modal_ratio)
    names = list(result.mesh_force)
    rows = np.vstack([lin.mesh_row(name)[None] for name in names]) @ phi
    rise = np.max(values[:len(names)], axis=1) - 1.0
    resonances = _resonances(solver, result.sources, result.speeds)
    kept = []
    for src in result.sources:
        omegas, shapes = resonances[src.factor]
        if not len(omegas):
            continue
        force = np.abs(shapes.conj().T @ (phi.T @ src.load)) * (src.factor * omegas) ** \
            src.speed_power
        lossy = np.abs(np.einsum("ik,ij,jk->k", shapes.conj(), d_r, shapes)) * src.factor * omegas
        for m, name in enumerate(names):
            k_m = lin.model.registry.meshes[name].stiffness
            c_m = _mesh_coefficient(damping.mesh, lin.model.box.meshes[name], lin)
            gain = np.abs(rows[m] @ shapes) * np.hypot(k_m, src.factor * omegas * c_m)
            with np.errstate(divide="ignore", invalid="ignore"):
                estimate = gain * force / lossy / result.static_force[name]
            kept.append(omegas[~(estimate < SEED_SHARE * rise[m])])
    return np.unique(np.concatenate(kept)) if kept else np.zeros(0)


def _checked(box, operating, torque, speeds, damping, stations, unbalance, n_modes, method,
             linearization):
    """The arguments of `forced_response`, checked before any work (see `arguments`)."""
    checks.check_box(box)
    torque = checks.check_torque(torque)
    if linearization is not None:
        check_instance(linearization, "linearization", Linearization, "a Linearization")
        op, torque = linearization.model.operating, linearization.model.operating.input_torque
    else:
        op = operating if operating is not None else box.operating
    checks.check_engine_orders(op, torque)
    checks.check_modes(n_modes)
    checks.check_method(method)
    return (checks.check_speeds(speeds), checks.check_damping(damping),
            checks.check_stations(box, stations, "stations"),
            checks.check_unbalance(box, unbalance))


def _linearize(box, operating, torque, speeds, options):
    op0 = operating if operating is not None else box.operating
    t = (op0.input_torque if op0 else 0.0) if torque is None else float(torque)
    first = _speeds(speeds)[0]
    excitation = op0.excitation if op0 else None
    # engine orders: a speed-driven input holds the mean speed only (harmonic_solver.engine_sources)
    release = ("input",) if excitation is not None else ()
    return linearize(box, OperatingPoint(first, t, excitation), options=options, release=release)


def _speeds(speeds) -> np.ndarray:
    if speeds is None:
        raise ModelError("give the input speeds (rad/s)", "speeds")
    values = np.array([float(s) for s in check_sequence(speeds, "speeds")])
    if len(values) == 0 or not np.all(np.isfinite(values)):
        raise ModelError("needs finite input speeds (rad/s)", "speeds")
    return values


def _rows_of(lin, points, bearings: bool, solver):
    """`_output_rows`, kept on the solver of the same linearization (the refinement's calls)."""
    if solver is None or solver.lin is not lin:
        return _output_rows(lin, points, bearings)
    cache = solver.__dict__.setdefault("_rows", {})
    key = (tuple((str(s), float(x)) for s, x in points), bool(bearings))
    if key not in cache:
        cache[key] = _output_rows(lin, points, bearings)
    return cache[key]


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
    _, d_b = model.bearing_damping(name, spec, housing=damping.housing)
    ratio = model.box.topology.speed_ratio[bearing.shaft]
    out = np.zeros(u.shape[:2] + (6,), dtype=complex)
    for i, speed in enumerate(speeds):
        _, k_b = model.bearing_stiffness(name, lin.static.bearing_loads[name], speed * ratio)
        loads = u[i] @ k_b.T + 1j * w[i][:, None] * (u[i] @ d_b.T)
        out[i] = np.concatenate([model.frame.to_housing(loads[:, :3]),
                                 model.frame.to_housing(loads[:, 3:])], axis=-1)
    return out
