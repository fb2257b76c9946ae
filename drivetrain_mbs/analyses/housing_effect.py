"""Sensitivity of the housing effect: flexible (or series) against rigid housing.

The housing-coupling paper reports how an elastic housing changes three signal
groups of the shafting: gear bending accelerations, speed fluctuations and
bearing forces (maximum and RMS). `housing_effect` computes those changes from
the steady-state forced response of the same gearbox with each housing coupling
(the frequency domain: every source is a harmonic of the speed, the response is
linear about the static state), for scaled mesh and engine excitations, and the
share of the housing's strain energy that each of its fixed-interface modes
carries per excitation (the mechanism: which housing mode meets which source).

The signals are built as `simulate` builds them (`run_signals`): the bending
acceleration of a gear along its first mesh's line of action, its speed
fluctuation about the shaft axis, the radial force of a bearing (static load
included, so its maximum is that of the total force); their RMS about the mean
and their largest absolute value over ``window`` seconds of the synthesized
steady state. The boundaries are those of `simulate` with an engine excitation
(torque-driven input, speed-held output). docs/housing_coupling.md,
"Sensitivity of the housing effect", states the agreement with time-domain runs.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike

from drivetrain_base.validation import check_choice, check_int, check_real, check_sequence
from housing_models.catalog import resolve
from housing_models.reduced import ReducedHousing
from ..components.bearings.bearing import ConstantStiffness
from ..errors import ModelError
from ..exudyn_model import BuildOptions
from ..plotting.housing_effect_plots import plot_housing_effect
from ..results import Arrays, Tabulated, name_labels, speed_coords
from . import argument_checks as checks
from .damping_spec import DampingSpec
from .forced_response import ForcedResponse, forced_response

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from ..components.excitation import OperatingPoint
    from ..gearbox import Gearbox

Coupling = Literal["series", "flexible"]
"""A housing coupling compared with the rigid housing."""

COUPLINGS = ("series", "flexible")
GROUPS = ("bending_acceleration", "speed_fluctuation", "bearing_force")
"""The paper's three signal groups (its Tables 5, 6 and 7)."""
STATISTICS = ("rms", "max")
SAMPLES_PER_PERIOD = 16
"""Samples per period of the highest source frequency in the synthesized signals (-)."""


@dataclass(frozen=True)
class HousingEffect(Tabulated):
    """Statistics of the paper's signals per housing coupling, speed and excitation scale.

    Attributes
    ----------
    speeds : numpy.ndarray
        Input speeds (rad/s).
    couplings : tuple of str
        ``"rigid"`` first, then the compared couplings.
    signals : tuple of str
        Signal names (`drivetrain_mbs.signal_names` grammar).
    groups : tuple of str
        Group of each signal (one of `GROUPS`).
    units : tuple of str
        Unit of each signal.
    mesh_scales : numpy.ndarray
        Factors on every mesh source (transmission-error amplitude) (-).
    engine_scales : numpy.ndarray
        Factors on every engine order's amplitude (-).
    rms : numpy.ndarray
        RMS about the mean, (coupling, signal, speed, mesh scale, engine scale)
        (the signal's unit).
    max : numpy.ndarray
        Largest absolute value, same shape.
    sources : tuple of str
        Source names of the forced responses.
    source_factors : numpy.ndarray
        Each source's frequency per unit input speed (-).
    housing_frequencies : numpy.ndarray
        Fixed-interface eigenfrequency of each housing mode (Hz).
    modal_energy : numpy.ndarray
        Strain energy (amplitude) of each housing mode with the flexible coupling,
        (speed, source, housing mode), at unit scales (J).
    static_energy : numpy.ndarray
        Strain energy of the bores' static deformation, (speed, source) (J).
    housing_scale : float
        Factor on the housing stiffness matrix (-).
    bearing_scale : float
        Factor on every bearing's stiffness (-).
    window : float
        Length of the synthesized steady state for the maxima (s).
    """

    speeds: np.ndarray
    couplings: tuple
    signals: tuple
    groups: tuple
    units: tuple
    mesh_scales: np.ndarray
    engine_scales: np.ndarray
    rms: np.ndarray = field(repr=False)
    max: np.ndarray = field(repr=False)
    sources: tuple = ()
    source_factors: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    housing_frequencies: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    modal_energy: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 0)), repr=False)
    static_energy: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)), repr=False)
    housing_scale: float = 1.0
    bearing_scale: float = 1.0
    window: float = 0.15

    def change(self, coupling: Coupling = "flexible", statistic: str = "rms") -> np.ndarray:
        """Percent change of each signal from the rigid housing.

        Parameters
        ----------
        coupling : {"series", "flexible"}, optional
            The compared coupling.
        statistic : {"rms", "max"}, optional
            Which statistic.

        Returns
        -------
        numpy.ndarray
            (signal, speed, mesh scale, engine scale) (%).
        """
        check_choice(statistic, "statistic", STATISTICS)
        k = _coupling_index(self.couplings, coupling)
        values = getattr(self, statistic)
        with np.errstate(divide="ignore", invalid="ignore"):  # no excitation at all: NaN
            return 100.0 * (values[k] / values[0] - 1.0)

    def group_change(self, coupling: Coupling = "flexible", statistic: str = "rms",
                     reduce: Literal["mean", "largest"] = "mean") -> np.ndarray:
        """Change of each signal group: mean or largest of its signals' changes.

        Parameters
        ----------
        coupling : {"series", "flexible"}, optional
            The compared coupling.
        statistic : {"rms", "max"}, optional
            Which statistic.
        reduce : {"mean", "largest"}, optional
            Mean of the group's changes, or the largest (most positive) one.

        Returns
        -------
        numpy.ndarray
            (group, speed, mesh scale, engine scale) (%), groups as `GROUPS`.
        """
        check_choice(reduce, "reduce", ("mean", "largest"))
        change = self.change(coupling, statistic)
        groups = np.array(self.groups)
        pick = np.mean if reduce == "mean" else np.max
        return np.array([pick(change[groups == g], axis=0) for g in GROUPS])

    def energy_share(self) -> np.ndarray:
        """Share of each housing mode in the housing's strain energy, per speed and source.

        Returns
        -------
        numpy.ndarray
            (speed, source, housing mode) (-): modal energy over modal plus static energy.
        """
        total = self.modal_energy.sum(axis=2) + self.static_energy
        return self.modal_energy / np.where(total > 0.0, total, 1.0)[..., None]

    def mechanism(self, speed_index: int = 0) -> list[tuple[str, float, float, int, float]]:
        """The housing mode that carries most strain energy for each source at one speed.

        Parameters
        ----------
        speed_index : int, optional
            Index into `speeds` (-).

        Returns
        -------
        list of tuple
            (source, source frequency (Hz), share of all modes in the housing's
            strain energy (-), mode index, its fixed-interface frequency (Hz)).

        Raises
        ------
        ModelError
            Computed without the flexible coupling.
        """
        if not len(self.housing_frequencies):
            raise ModelError("computed without the flexible coupling: no housing modes",
                             "couplings")
        share = self.energy_share()[speed_index]
        f = self.source_factors * abs(self.speeds[speed_index]) / (2 * math.pi)
        out = []
        for s, name in enumerate(self.sources):
            j = int(np.argmax(share[s]))
            out.append((name, float(f[s]), float(share[s].sum()), j,
                        float(self.housing_frequencies[j])))
        return out

    def to_arrays(self) -> Arrays:
        """Statistics, changes from the rigid housing, group changes and housing modal energy.

        Returns
        -------
        Arrays
            ``rms``, ``max`` over coupling x signal x speed x mesh_scale x
            engine_scale; ``rms_change``, ``max_change`` (compared couplings);
            ``group_rms_change``, ``group_max_change`` (mean over the group) and
            ``group_largest_rms_change``, ``group_largest_max_change`` (%);
            ``modal_energy`` (speed, source, housing_mode), ``static_energy``,
            ``housing_frequency``, ``source_frequency``.
        """
        dims = ("coupling", "signal", "speed", "mesh_scale", "engine_scale")
        cdims = ("compared",) + dims[1:]
        gdims = ("compared", "group") + dims[2:]
        compared = self.couplings[1:]
        data = {"rms": (dims, self.rms, "signal unit"), "max": (dims, self.max, "signal unit")}
        for stat in STATISTICS:
            data[f"{stat}_change"] = (cdims, np.array([self.change(c, stat) for c in compared]),
                                      "%")
            data[f"group_{stat}_change"] = (gdims, np.array(
                [self.group_change(c, stat) for c in compared]), "%")
            data[f"group_largest_{stat}_change"] = (gdims, np.array(
                [self.group_change(c, stat, "largest") for c in compared]), "%")
        data["modal_energy"] = (("speed", "source", "housing_mode"), self.modal_energy, "J")
        data["static_energy"] = (("speed", "source"), self.static_energy, "J")
        data["housing_frequency"] = (("housing_mode",), self.housing_frequencies, "Hz")
        data["source_frequency"] = (("speed", "source"), np.outer(
            np.abs(self.speeds), self.source_factors) / (2 * math.pi), "Hz")
        coords = dict(speed_coords(self.speeds),
                      coupling=("coupling", name_labels(self.couplings), "-"),
                      compared=("compared", name_labels(compared), "-"),
                      signal=("signal", name_labels(self.signals), "-"),
                      unit=("signal", name_labels(self.units), "-"),
                      group=("group", name_labels(GROUPS), "-"),
                      mesh_scale=("mesh_scale", self.mesh_scales, "-"),
                      engine_scale=("engine_scale", self.engine_scales, "-"),
                      source=("source", name_labels(self.sources), "-"),
                      housing_mode=("housing_mode", np.arange(len(self.housing_frequencies)),
                                    "-"))
        return Arrays(data, coords, ("group_rms_change", "group_max_change",
                                     "group_largest_rms_change", "group_largest_max_change"))

    def plot(self, coupling: Coupling = "flexible", statistic: str = "rms",
             axes: list[Axes] | None = None) -> Figure:
        """Group changes over mesh and engine scale at each speed (one panel per group).

        Parameters
        ----------
        coupling : {"series", "flexible"}, optional
            The compared coupling.
        statistic : {"rms", "max"}, optional
            Which statistic.
        axes : list of matplotlib Axes, optional
            One per group; new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        return plot_housing_effect(self.group_change(coupling, statistic), GROUPS,
                                   self.speeds, self.mesh_scales, self.engine_scales,
                                   f"{coupling} vs rigid, {statistic.upper()}", axes)


def housing_effect(box: Gearbox, operating: OperatingPoint | None = None, *,
                   speeds: ArrayLike | None = None, harmonics: int = 8,
                   couplings: tuple = COUPLINGS, housing_series: str = "per_bore",
                   mesh_scales: ArrayLike = (1.0,), engine_scales: ArrayLike = (1.0,),
                   housing_scale: float = 1.0, bearing_scale: float = 1.0,
                   damping: DampingSpec | str | None = None, window: float = 0.15,
                   housing_modes: int | None = None) -> HousingEffect:
    """Change of the paper's signal groups from the rigid housing to other couplings.

    Parameters
    ----------
    box : Gearbox
        The gearbox, with a ``housing_model``.
    operating : OperatingPoint, optional
        Torque and engine orders (its speed is replaced by ``speeds``); default the
        gearbox's own.
    speeds : sequence of float
        Input speeds (rad/s); default the operating point's (keyword only, as
        every argument after ``operating``).
    harmonics : int, optional
        Mesh harmonics per mesh (-); the default 8 is what `simulate` resolves
        (`BuildOptions.mesh_harmonics`), needed for the bending accelerations.
    couplings : sequence of {"series", "flexible"}, optional
        Couplings compared with the rigid housing.
    housing_series : {"coupled", "per_bore"}, optional
        Form of the series coupling; the linear analyses take ``"per_bore"`` only.
    mesh_scales : sequence of float, optional
        Factors on the mesh sources (transmission-error amplitude), >= 0 (-).
    engine_scales : sequence of float, optional
        Factors on the engine orders' amplitudes, >= 0 (-).
    housing_scale : float, optional
        Factor on the housing's stiffness matrix (-), > 0: a Young's modulus
        factor, the housing's frequencies move by its square root.
    bearing_scale : float, optional
        Factor on every bearing's radial, axial and tilting stiffness, > 0 (-).
    damping : DampingSpec or {"default", "none"}, optional
        Damping; default `DampingSpec()`.
    window : float, optional
        Length of the synthesized steady state over which maxima are taken (s).
    housing_modes : int, optional
        Housing modes kept; default all of the housing file.

    Returns
    -------
    HousingEffect
        Statistics per coupling, signal, speed and scale, and the housing modal energy.
    """
    operating = checks.check_optional_operating(operating, "housing_effect")
    op = operating or box.operating
    speeds = np.atleast_1d(np.asarray(op.input_speed if speeds is None else speeds, dtype=float))
    args = _checked(couplings, housing_series, mesh_scales, engine_scales, housing_scale,
                    bearing_scale, window, harmonics)
    couplings, mesh_scales, engine_scales = args
    variant = scaled_gearbox(box, housing_scale, bearing_scale)
    responses = [_response(variant, op, speeds, harmonics, damping, c, housing_series,
                           housing_modes) for c in ("rigid",) + couplings]
    stats = [_statistics(r, mesh_scales, engine_scales, window) for r in responses]
    names, groups, units = stats[0][0], stats[0][1], stats[0][2]
    first = responses[0]
    energy = _housing_energy(_flexible_of(responses, ("rigid",) + couplings),
                             (len(speeds), len(first.sources)))
    return HousingEffect(speeds, ("rigid",) + couplings, names, groups, units, mesh_scales,
                         engine_scales, np.array([s[3] for s in stats]),
                         np.array([s[4] for s in stats]),
                         tuple(s.name for s in first.sources),
                         np.array([s.factor for s in first.sources]), *energy,
                         housing_scale=float(housing_scale), bearing_scale=float(bearing_scale),
                         window=float(window))


def _checked(couplings, housing_series, mesh_scales, engine_scales, housing_scale,
             bearing_scale, window, harmonics):
    couplings = check_sequence(couplings, "couplings")
    for i, c in enumerate(couplings):
        check_choice(c, f"couplings[{i}]", COUPLINGS)
    if not couplings or len(set(couplings)) != len(couplings):
        raise ModelError("give each of 'series', 'flexible' at most once, at least one",
                         "couplings")
    check_choice(housing_series, "housing_series", ("per_bore",))
    check_real(housing_scale, "housing_scale", unit="-", minimum=0.0, strict_minimum=True)
    check_real(bearing_scale, "bearing_scale", unit="-", minimum=0.0, strict_minimum=True)
    check_real(window, "window", unit="s", minimum=0.0, strict_minimum=True)
    check_int(harmonics, "harmonics", minimum=1, maximum=20)
    scales = [np.array([check_real(v, f"{key}[{i}]", unit="-", minimum=0.0)
                        for i, v in enumerate(check_sequence(values, key))])
              for key, values in (("mesh_scales", mesh_scales), ("engine_scales", engine_scales))]
    for key, s in zip(("mesh_scales", "engine_scales"), scales):
        if not len(s):
            raise ModelError("give at least one scale", key)
    return tuple(couplings), scales[0], scales[1]


def scaled_gearbox(box: Gearbox, housing_scale: float = 1.0,
                   bearing_scale: float = 1.0) -> Gearbox:
    """The gearbox with its housing stiffness and bearing stiffnesses scaled.

    Parameters
    ----------
    box : Gearbox
        The gearbox.
    housing_scale : float, optional
        Factor on the housing's stiffness matrix (-); the scaled housing is written
        once to a content-addressed file in the temporary folder.
    bearing_scale : float, optional
        Factor on every bearing's constant stiffness (-).

    Returns
    -------
    Gearbox
        The variant (the same object when both factors are 1).

    Raises
    ------
    ModelError
        A bearing without a constant stiffness (a rolling-bearing law) when
        ``bearing_scale`` is not 1; a housing scale without a ``housing_model``.
    """
    if bearing_scale != 1.0:
        box = dataclasses.replace(box, bearings=[_scaled_bearing(b, bearing_scale)
                                                 for b in box.bearings.values()])
    if housing_scale != 1.0:
        if box.housing_model is None:
            raise ModelError("a housing scale needs a housing_model", "housing_scale")
        box = dataclasses.replace(box, housing_model=str(_scaled_housing(box.housing_model,
                                                                         housing_scale)))
    return box


def _scaled_bearing(bearing, scale: float):
    k = bearing.stiffness
    if not isinstance(k, ConstantStiffness):
        raise ModelError(f"bearing {bearing.name} has a {type(k).__name__} law; the bearing "
                         "scale applies to constant stiffnesses only", "bearing_scale")
    return dataclasses.replace(bearing, stiffness=dataclasses.replace(
        k, radial=k.radial * scale, axial=k.axial * scale, tilting=k.tilting * scale))


def _scaled_housing(reference: str, scale: float) -> Path:
    """Write (once) the housing with its stiffness times ``scale``; its path."""
    source = Path(resolve(reference))
    digest = hashlib.sha256(source.read_bytes()).hexdigest()[:16]
    target = Path(tempfile.gettempdir()) / "drivetrain_mbs_scaled_housings" / \
        f"{source.stem}-{digest}-k{scale:.6g}.npz"
    if not target.exists():
        housing = ReducedHousing.load(source)
        target.parent.mkdir(parents=True, exist_ok=True)
        dataclasses.replace(housing, stiffness=housing.stiffness * scale).save(target)
    return target


def _response(box, op, speeds, harmonics, damping, coupling, series, modes) -> ForcedResponse:
    """Forced response with the boundaries of a time run with engine orders."""
    stations = [(g.shaft, g.position) for g in box.gears.values()]
    options = BuildOptions(housing=coupling, housing_series=series, input_boundary="torque",
                           output_boundary="speed", housing_modes=modes)
    return forced_response(box, op, speeds=speeds, harmonics=harmonics, damping=damping,
                           options=options, stations=stations, resolve=False)


def _flexible_of(responses, couplings):
    return responses[couplings.index("flexible")] if "flexible" in couplings else None


def _signals(fr: ForcedResponse):
    """(name, group, unit, static vector, complex amplitudes (speed, source, 3), radial axis)."""
    model = fr.linearization.model
    box = model.box
    w = np.outer(np.abs(fr.speeds), [s.factor for s in fr.sources])[..., None]
    out = []
    for gear in box.gears.values():
        u = fr.point_response[(gear.shaft, gear.position)]
        axis = np.array(box.shafts[gear.shaft].axis, dtype=float)
        mesh = next((m for m, p in box.meshes.items() if gear.name in (p.gear_a.name,
                                                                       p.gear_b.name)), None)
        if mesh is not None:
            n = model.state.meshes[mesh].line_of_action
            n_t = n - n.dot(axis) * axis
            acc = -(w ** 2) * u[..., :3] @ (n_t / np.linalg.norm(n_t))
            out.append((f"{gear.name}.bending_acceleration", "bending_acceleration", "m/s^2",
                        np.zeros(1), acc[..., None], None))
        spin = 1j * w[..., 0] * (u[..., 3:] @ axis)
        out.append((f"{gear.name}.speed_fluctuation", "speed_fluctuation", "rad/s",
                    np.zeros(1), spin[..., None], None))
    for name, force in fr.bearing_force.items():
        static = model.frame.to_housing(np.asarray(fr.linearization.static.bearing_loads[name][:3]))
        axis = np.array(box.shafts[box.bearings[name].shaft].axis, dtype=float)
        out.append((f"{name}.force.radial", "bearing_force", "N", np.asarray(static, float),
                    force, axis))
    return out


def _statistics(fr: ForcedResponse, mesh_scales, engine_scales, window: float):
    """Names, groups, units, RMS and max per signal, speed, mesh and engine scale."""
    kinds = np.array([s.kind for s in fr.sources])
    mesh, engine = kinds == "mesh", kinds == "engine"
    signals = _signals(fr)
    shape = (len(signals), len(fr.speeds), len(mesh_scales), len(engine_scales))
    rms, peak = np.zeros(shape), np.zeros(shape)
    for i, speed in enumerate(np.abs(fr.speeds)):
        f = np.array([s.factor for s in fr.sources]) * speed / (2 * math.pi)
        t = _times(f, window)
        phase = np.exp(1j * 2 * math.pi * np.outer(f, t))  # (source, time)
        for k, (_, _, _, static, amp, axis) in enumerate(signals):
            parts = [np.real(np.einsum("sc,st->ct", amp[i][sel], phase[sel]))
                     for sel in (mesh, engine, ~(mesh | engine))]
            x = (static[:, None] + parts[2])[None, None] + \
                mesh_scales[:, None, None, None] * parts[0][None, None] + \
                engine_scales[None, :, None, None] * parts[1][None, None]
            if axis is not None:   # the radial part of a force vector
                x = np.linalg.norm(x - np.einsum("mecx,c->mex", x, axis)[:, :, None]
                                   * axis[None, None, :, None], axis=2)
            else:
                x = x[:, :, 0]
            r = np.sqrt(np.mean((x - x.mean(axis=-1, keepdims=True)) ** 2, axis=-1))
            peak[k, i] = np.max(np.abs(x), axis=-1)
            # no excitation: the round-off of a constant is no dynamic part
            rms[k, i] = np.where(r > 1e-12 * peak[k, i], r, 0.0)
    return (tuple(s[0] for s in signals), tuple(s[1] for s in signals),
            tuple(s[2] for s in signals), rms, peak)


def _times(frequencies: np.ndarray, window: float) -> np.ndarray:
    """Sample times over the window, SAMPLES_PER_PERIOD per period of the highest frequency."""
    top = max(float(np.max(frequencies)), 1.0 / window)
    return np.linspace(0.0, window, int(math.ceil(window * top * SAMPLES_PER_PERIOD)) + 1)


def _housing_energy(fr: ForcedResponse | None, shape: tuple[int, int]):
    """Fixed-interface frequencies, modal and static strain energy of the flexible housing.

    Without a flexible coupling: no modes, (speed, source, 0) and zero static energy.
    """
    if fr is None or fr.housing_response is None:
        return np.zeros(0), np.zeros(shape + (0,)), np.zeros(shape)
    housing = fr.linearization.model.registry.housing.housing
    K, M = housing.stiffness, housing.mass
    nb = 6 * len(housing.bores)
    x = fr.housing_response   # (speed, source, coordinate)
    k_q = np.diag(K)[nb:]
    modal = 0.5 * k_q * np.abs(x[..., nb:]) ** 2
    xb = x[..., :nb]
    static = 0.5 * np.real(np.einsum("...i,ij,...j->...", xb.conj(), K[:nb, :nb], xb))
    freq = np.sqrt(k_q / np.diag(M)[nb:]) / (2 * math.pi)
    return freq, modal, static


def _coupling_index(couplings: tuple, coupling: str) -> int:
    if coupling == "rigid" or coupling not in couplings:
        raise ModelError(f"not a compared coupling: {coupling!r}; these are "
                         f"{list(couplings[1:])}", "coupling")
    return couplings.index(coupling)
