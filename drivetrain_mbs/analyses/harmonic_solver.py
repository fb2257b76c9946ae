"""Harmonic response of a linearized gearbox: sources, modal superposition, outputs.

(K(Omega) - w^2 M + i w (D + Omega G)) X = F for each excitation source at its
frequency w = factor * Omega, Omega the input speed. Solved in the basis of the
undamped modes of (K, M) with the static contribution of the omitted modes
added back (mode-acceleration correction), or directly (``method="direct"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eig, eigh

from ..components.gearing.transmission_error import transmission_error
from ..errors import ModelError

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence
    from .forced_response import ForcedResponse
    from .linearization import Linearization


@dataclass(frozen=True)
class Source:
    """One harmonic excitation.

    Attributes
    ----------
    name : str
        E.g. ``"G1-G2 x1"``, ``"input order 6"``, ``"unbalance D1"``.
    kind : str
        ``"mesh"``, ``"engine"``, ``"unbalance"`` or ``"gear_error"`` (`gear_error_sources`).
    mesh : str or None
        Excited mesh (mesh sources).
    factor : float
        Excitation frequency per unit input speed (-).
    load : numpy.ndarray
        Complex load amplitude in reduced coordinates (N, N m); unbalance
        loads per (rad/s)^2 of the shaft speed.
    excitation : complex
        STE harmonic e_h of mesh sources, the deviations' order c_n of gear-error
        sources (m), else 0.
    speed_power : int
        The load scales with (shaft speed)^speed_power (2 for unbalance).
    zero : bool
        The excitation is zero at this operating point (an engine order of
        amplitude 0, a vanishing transmission-error harmonic, a zero unbalance):
        the source is kept so that results and reports can say so
        (`zero_sources`), and it contributes nothing.
    """

    name: str
    kind: str
    mesh: str | None
    factor: float
    load: np.ndarray
    excitation: complex = 0.0
    speed_power: int = 0
    zero: bool = False


ZERO_HARMONIC = 1e-9
"""A transmission-error harmonic at most this fraction of the STE's largest coefficient
(mean or harmonic) is zero (-)."""


def zero_sources(result: ForcedResponse | Sequence[Source],
                 lin: Linearization | None = None) -> list[str]:
    """Names of the excitations that are zero at the operating point, to report rather than hide.

    Parameters
    ----------
    result : ForcedResponse or sequence of Source
        A forced response (its ``sources``) or the sources themselves.
    lin : Linearization, optional
        The linear model of the sources; with it (or with a forced response) the
        unloaded meshes, which get no mesh source, are listed first.

    Returns
    -------
    list of str
        ``"<mesh> (unloaded mesh)"`` for each unloaded mesh, then `Source.name` of
        every source with ``zero`` set or a load that is zero on the scale of the
        largest source load, in order.
    """
    sources = list(getattr(result, "sources", result))
    lin = lin if lin is not None else getattr(result, "linearization", None)
    out = []
    if lin is not None:
        excited = {s.mesh for s in sources if s.kind == "mesh"}
        out = [f"{name} (unloaded mesh)" for name in lin.model.box.meshes if name not in excited]
    scale = max((float(np.abs(s.load).max()) for s in sources), default=0.0)
    return out + [s.name for s in sources if s.zero or np.abs(s.load).max() <= 1e-12 * scale]


def mesh_sources(lin: Linearization, harmonics: int, points: int = 180) -> list[Source]:
    """Mesh excitation k_m e_h c for the first harmonics of each loaded mesh.

    e_h are the harmonics of the loaded static transmission error at the
    static torque (`dm.transmission_error`, the pair's microgeometry), k_m the
    mean mesh stiffness of the model, c the mesh row (`Linearization.mesh_row`).

    Parameters
    ----------
    lin : Linearization
        The linear model.
    harmonics : int
        Number of mesh harmonics (-).
    points : int, optional
        Samples of the STE over one mesh period (-).

    Returns
    -------
    list of Source
        One per mesh and harmonic.
    """
    model, box = lin.model, lin.model.box
    out = []
    for name in box.meshes:
        torque = abs(model.state.meshes[name].torque_a)
        if torque == 0.0:
            continue
        pair = box.meshes[name]
        entry = model.registry.meshes[name]
        curve = entry.transmission_error
        if curve is None or len(curve.angle) < 2 * harmonics + 1:
            curve = transmission_error(pair, torque, points=points,
                                       misalignment=entry.misalignment)
        ste = curve.harmonics(harmonics)
        k_m = model.registry.meshes[name].stiffness
        row = lin.mesh_row(name)
        gear = pair.gear_a
        ratio = abs(box.topology.speed_ratio[gear.shaft])
        scale = np.max(np.abs(ste))  # the mean (static deflection) and the harmonics
        for h in range(1, harmonics + 1):
            out.append(Source(f"{name} x{h}", "mesh", name, h * gear.teeth * ratio,
                              k_m * ste[h] * row.astype(complex), complex(ste[h]),
                              zero=bool(abs(ste[h]) <= ZERO_HARMONIC * scale)))
    return out


def engine_sources(lin: Linearization) -> list[Source]:
    """Input torque harmonics of the operating point's `EngineExcitation`, at the input station.

    The torque A_k e^{i phase_k} acts on the input station's torsion, which the
    linear model must leave free: a torque-driven input, or a speed-driven one
    released to the mean-speed condition (``linearize(..., release=("input",))``,
    what `forced_response` does with an engine excitation). The inertia resisting
    it is the model's own at the input (shaft, gears, disks such as a clutch or a
    flywheel added as a `Disk`) and everything it drives.

    Parameters
    ----------
    lin : Linearization
        The linear model.

    Returns
    -------
    list of Source
        One per engine order (none without an excitation); ``zero`` marks an
        order of amplitude 0.

    Raises
    ------
    ModelError
        ``options.input_boundary``: the linearization holds the input torsion, on
        which every engine order would vanish.
    """
    model = lin.model
    excitation = model.operating.excitation
    if excitation is None:
        return []
    station = model.registry.drives["input"].station
    rows = lin.station_rows(station.shaft, station.position)
    if not np.any(rows[3]):
        raise ModelError("the engine orders act on the input torsion, which this linearization "
                         "holds (speed boundary): linearize with release=('input',) or use "
                         "BuildOptions(input_boundary='torque')", "options.input_boundary")
    direction = model.registry.shafts[station.shaft].direction
    out = []
    for n, a, p in zip(excitation.orders, excitation.amplitudes, excitation.phases):
        load = rows[3] * direction * a * np.exp(1j * p)
        out.append(Source(f"input order {n:g}", "engine", None, n, load.astype(complex),
                          zero=a == 0.0))
    return out


def unbalance_sources(lin: Linearization, unbalance: Mapping[str, float]) -> list[Source]:
    """Rotating forces U Omega_s^2 of unbalanced gears or disks at their shaft speed.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    unbalance : mapping of str to float
        Gear or disk name -> unbalance U = m e (kg m).

    Returns
    -------
    list of Source
        One per unbalanced body; loads per (rad/s)^2.
    """
    model = lin.model
    out = []
    for name, u in (unbalance or {}).items():
        part = model.registry.gears.get(name) or model.registry.disks.get(name)
        if part is None:
            raise ModelError(f"unknown gear or disk {name!r}", f"unbalance.{name}")
        station = part.station
        rows = lin.station_rows(station.shaft, station.position)
        ratio = model.box.topology.speed_ratio[station.shaft]
        spin = np.sign(ratio * model.registry.shafts[station.shaft].direction) or 1.0
        # F(t) = U w^2 (cos wt e_y + sin wt e_z) for a spin about +x: Re(U w^2 (e_y - i e_z) e^{iwt})
        load = float(u) * (rows[1] - 1j * spin * rows[2])
        out.append(Source(f"unbalance {name}", "unbalance", None, abs(ratio), load, 0.0, 2,
                          zero=float(u) == 0.0))
    return out


_STIFFNESS_CACHE = 1_500
"""Reduced stiffness matrices kept per solver, least recently used dropped first (-)."""

ENRICHMENT = 20
"""Ritz vectors added per speed coupling (gyroscopic, speed-dependent bearings) (-)."""


ROOT_MARGIN = 2.0
"""Critical speeds of the sampled stiffness beyond this factor outside the speed range are
dropped before their correction to K at themselves (-): on the EV study the correction moves
a root by at most 1.8 % (`ModalSolver.resonances`), and it evaluates the bearing laws at two
speeds per root (two thirds of the roots lie beyond the range)."""


class ModalSolver:
    """Harmonic solutions of a linearization in a (corrected) Ritz basis.

    The basis is the lowest modes enriched by the static response of the omitted
    modes to the couplings the modes do not diagonalize: the gyroscopic matrix and
    the change of the bearing stiffness with speed (each R X Phi, R the omitted
    modes' flexibility, compressed to `ENRICHMENT` vectors by SVD), then
    re-diagonalized (Ritz vectors). Without it, undamped peaks near a resonance
    that the gyroscopic terms move were off by up to 21 % with 60 modes on the EV
    study (`benchmarks/damping_study.py`); a static correction of the omitted
    modes (their flexibility outside the basis) keeps the quasi-static response
    exact.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    n_modes : int or None, optional
        Modes kept; None keeps those below 3 times the highest excitation
        frequency (at least 60, all if fewer).
    max_frequency : float, optional
        Highest excitation frequency of the study (Hz), for the default n_modes.
    speed : float or None, optional
        Largest input speed of the study (rad/s), where the bearing-stiffness
        change is sampled (speed-dependent bearings); None skips that coupling.
    enrichment : int, optional
        Ritz vectors per coupling (-); 0 gives the plain modal basis.
    """

    def __init__(self, lin: Linearization, n_modes: int | None = None, max_frequency: float = 1e4,
                 speed: float | None = None, enrichment: int = ENRICHMENT) -> None:
        self.lin = lin
        w2, phi = eigh(lin.stiffness, lin.mass)
        w2 = np.clip(w2, 0.0, None)
        if n_modes is None:
            limit = (2 * math.pi * 3 * max_frequency) ** 2
            n_modes = max(60, int(np.sum(w2 < limit)))
        n_modes = min(n_modes, len(w2))
        flexible = w2 > 1e-6 * max(w2.max(), 1.0)
        keep, rest, rest_flex = phi[:, :n_modes], phi[:, n_modes:], flexible[n_modes:]
        # static flexibility of the omitted modes: sum phi phi^T / w^2
        omitted = (rest[:, rest_flex] / w2[n_modes:][rest_flex]) @ rest[:, rest_flex].T
        extra = self._enrichment(keep, omitted, speed, enrichment)
        if extra is None:
            self.omega2, self.basis, self.residual = w2[:n_modes], keep, omitted
            return
        basis = np.hstack([keep, extra])
        lam, c = eigh(basis.T @ lin.stiffness @ basis, basis.T @ lin.mass @ basis)
        self.omega2, self.basis = np.clip(lam, 0.0, None), basis @ c
        kept_flex = flexible[:n_modes]
        total = omitted + (keep[:, kept_flex] / w2[:n_modes][kept_flex]) @ keep[:, kept_flex].T
        inside = self.omega2 > 1e-6 * max(w2.max(), 1.0)
        self.residual = total - (self.basis[:, inside] / self.omega2[inside]) @ \
            self.basis[:, inside].T

    def _enrichment(self, keep: np.ndarray, omitted: np.ndarray, speed, count: int):
        """SVD-compressed static responses of the omitted modes to the speed couplings."""
        if count <= 0 or omitted.size == 0:
            return None
        lin, blocks = self.lin, []
        g = self._gyroscopic_full()
        if np.any(g):
            blocks.append(omitted @ g @ keep)
        if self.speed_dependent and speed:
            blocks.append(omitted @ (lin.stiffness_at_speed(speed) - lin.stiffness) @ keep)
        vectors = [np.linalg.svd(b, full_matrices=False)[0][:, :count] for b in blocks
                   if np.any(b)]
        return np.hstack(vectors) if vectors else None

    def solve(self, damping: np.ndarray, modal_ratio: float, speeds: np.ndarray,
              sources: list[Source], outputs: np.ndarray) -> np.ndarray:
        """Output amplitudes for every speed and source.

        Parameters
        ----------
        damping : numpy.ndarray
            Reduced damping matrix D (N s/m, ...).
        modal_ratio : float
            Modal damping ratio added to every mode (-).
        speeds : numpy.ndarray
            Input speeds (rad/s).
        sources : list of Source
            Excitations.
        outputs : numpy.ndarray, shape (n_out, size)
            Output rows on the reduced coordinates.

        Returns
        -------
        numpy.ndarray, complex, shape (n_speeds, n_sources, n_out)
            Output amplitudes (units of the rows times m, rad).
        """
        phi = self.basis
        d_r = self.reduced_damping(damping, modal_ratio)
        loads = np.array([s.load for s in sources]).T  # size x n_sources
        loads_r = phi.T @ loads
        out_r, out_res = outputs @ phi, outputs @ self.residual @ loads
        factors = np.array([s.factor for s in sources])
        powers = np.array([s.speed_power for s in sources])
        w = np.outer(np.abs(speeds), factors)                       # n_speeds x n_sources
        scale = w ** powers[None, :]
        n, gyro = len(self.omega2), self.gyroscopic
        rhs = (loads_r.T[None] * scale[:, :, None])[..., None]      # speeds x sources x n x 1
        x = np.empty(rhs.shape[:3], dtype=complex)
        for part in _chunks(len(speeds), n * n * w.shape[1]):   # bounded temporaries
            ww = w[part]
            # z = K(speed) - w^2 I + i w (D + speed G), assembled in place
            lossy = d_r[None] + speeds[part][:, None, None] * gyro[None]
            z = lossy[:, None] * (1j * ww)[:, :, None, None]
            diagonal = z.reshape(z.shape[:2] + (n * n,))[..., ::n + 1]  # a view of z
            if self.speed_dependent:
                z += self.stiffness(speeds[part])[:, None]
                diagonal -= ww[..., None] ** 2
            else:
                diagonal += self.omega2 - ww[..., None] ** 2
            x[part] = np.linalg.solve(z, rhs[part])[..., 0]
        return x @ out_r.T + scale[:, :, None] * out_res.T[None]

    def reduced_damping(self, damping: np.ndarray, modal_ratio: float) -> np.ndarray:
        """phi^T D phi plus the modal ratio's diagonal, kept for the last damping matrix.

        The peak refinement solves the same damping at a few speeds per step; the
        projection (n_coordinates^2 n_basis) would cost more than those solves. The
        kept matrix is reused only when ``damping`` equals the kept copy entry by entry.

        Parameters
        ----------
        damping : numpy.ndarray
            Reduced damping matrix D (N s/m, ...).
        modal_ratio : float
            Modal damping ratio added to every mode (-).

        Returns
        -------
        numpy.ndarray, shape (n_basis, n_basis)
            The damping in the basis.
        """
        kept = self.__dict__.get("_reduced")
        if kept is not None and kept[1] == modal_ratio and kept[0].shape == damping.shape \
                and np.array_equal(kept[0], damping):
            return kept[2]
        phi = self.basis
        d_r = phi.T @ damping @ phi + np.diag(2 * modal_ratio * np.sqrt(self.omega2))
        self._reduced = (np.array(damping, copy=True), float(modal_ratio), d_r)
        return d_r

    def stiffness(self, speeds: np.ndarray) -> np.ndarray:
        """Reduced stiffness at every speed (speed-dependent bearings), cached per speed.

        The bearing laws are evaluated at each speed once per linearization, not
        once per damping case: the damping cases of a study and the extra speeds
        of the peak refinement share it.

        Parameters
        ----------
        speeds : numpy.ndarray
            Input speeds (rad/s).

        Returns
        -------
        numpy.ndarray, shape (n_speeds, n, n)
            phi^T K(speed) phi (N/m, ...).
        """
        n = len(self.omega2)
        if not self.speed_dependent:
            return np.broadcast_to(np.diag(self.omega2), (len(speeds), n, n))
        cache = self.__dict__.setdefault("_stiffness", {})
        out = np.empty((len(speeds), n, n))
        for i, s in enumerate(float(s) for s in speeds):
            k_r = cache.pop(s, None)  # re-inserted: least recently used first out
            if k_r is None:
                k_r = self._stiffness_at(s)
            out[i] = cache[s] = k_r
        while len(cache) > _STIFFNESS_CACHE:
            del cache[next(iter(cache))]
        return out

    def _stiffness_at(self, speed: float) -> np.ndarray:
        """phi^T K(speed) phi from the bearings' stiffness changes alone (as
        `Linearization.stiffness_at_speed`, without assembling the full matrix)."""
        base, parts = self._bearing_parts()
        model, k_r = self.lin.model, base.copy()
        for name, ratio, load, k_old, rows in parts:
            _, k_new = model.bearing_stiffness(name, load, speed * ratio)
            _, change = model.place_bearing_block(name, k_new - k_old)
            k_r += rows.T @ change @ rows
        return k_r

    def _bearing_parts(self):
        """phi^T K phi and per bearing (name, speed ratio, load, K at the linearization's
        speed, the basis rows of its coordinates), cached."""
        if "_parts" not in self.__dict__:
            lin, model = self.lin, self.lin.model
            full = np.zeros((model.n_coordinates, self.basis.shape[1]))
            full[lin.free] = self.basis
            parts = []
            for name, bearing in model.box.bearings.items():
                ratio = model.box.topology.speed_ratio[bearing.shaft]
                load = lin.static.bearing_loads[name]
                _, k_old = model.bearing_stiffness(name, load, model.operating.input_speed * ratio)
                idx, _ = model.place_bearing_block(name, k_old)
                parts.append((name, ratio, load, k_old, full[idx]))
            self._parts = (self.basis.T @ lin.stiffness @ self.basis, parts)
        return self._parts

    def resonances(self, factor: float, low: float, high: float) -> tuple[np.ndarray, np.ndarray]:
        """Input speeds where a harmonic of ``factor`` meets an undamped eigenfrequency.

        Omega solves det(K(Omega) - (f Omega)^2 M + i f Omega^2 G) = 0 in the basis:
        with speed-independent bearings a generalized eigenproblem in Omega^2
        (K x = Omega^2 (f^2 I - i f G) x, a Hermitian pencil), exact with the
        gyroscopic terms; with speed-dependent bearings K is taken at five speeds of
        the range (each root kept from the sample nearest to it) and every root
        within `ROOT_MARGIN` of the range moved to K at itself by two
        Rayleigh-quotient steps (the others cannot reach the range). Seeds of the
        peak refinement (`peaks.refine_maxima`).

        Parameters
        ----------
        factor : float
            Excitation frequency per unit input speed (-).
        low, high : float
            Speed range (rad/s).

        Returns
        -------
        speeds : numpy.ndarray
            Critical speeds in [low, high], ascending (rad/s).
        vectors : numpy.ndarray, complex, shape (n_basis, n_speeds)
            The undamped response shape at each, in the basis, unit norm.
        """
        if not self.speed_dependent:
            return _in_range(*self._roots(np.diag(self.omega2), factor), low, high)
        samples = np.linspace(low, high, 5)
        speeds, vectors = [], []
        for i, k_r in enumerate(self.stiffness(samples)):
            own, shapes = self._roots(k_r, factor)
            for r, x in zip(own, shapes.T):
                near = low / ROOT_MARGIN <= r <= high * ROOT_MARGIN
                if near and np.argmin(np.abs(samples - r)) == i:
                    speeds.append(self._corrected(r, x, factor))
                    vectors.append(x)
        return _in_range(np.array(speeds), np.array(vectors).T.reshape(len(self.omega2), -1),
                         low, high)

    def _corrected(self, speed: float, x: np.ndarray, factor: float, steps: int = 2) -> float:
        """A critical speed moved to K at itself: Omega^2 = x^H K(Omega) x / x^H (f^2 I - i f G) x
        (the Rayleigh quotient of the Hermitian pencil, second order in the change of K)."""
        b = factor ** 2 * np.vdot(x, x) - 1j * factor * np.vdot(x, self.gyroscopic @ x)
        for _ in range(steps):
            lam = (np.vdot(x, self.stiffness([speed])[0] @ x) / b).real
            if lam <= 0:
                break
            speed = float(np.sqrt(lam))
        return speed

    def _roots(self, k_r: np.ndarray, factor: float) -> tuple[np.ndarray, np.ndarray]:
        """Real positive Omega of K x = Omega^2 (f^2 I - i f G) x (rad/s) and their x."""
        n = len(self.omega2)
        lam, vec = eig(k_r, factor ** 2 * np.eye(n) - 1j * factor * self.gyroscopic)
        real = np.isfinite(lam) & (lam.real > 0) & (np.abs(lam.imag) <= 1e-8 * np.abs(lam))
        vec = vec[:, real] / np.linalg.norm(vec[:, real], axis=0)
        return np.sqrt(lam.real[real]), vec

    @property
    def speed_dependent(self) -> bool:
        """Whether a bearing law changes with speed (`Linearization.speed_dependent`, cached)."""
        if "_speed_dependent" not in self.__dict__:
            self._speed_dependent = bool(self.lin.speed_dependent)
        return self._speed_dependent

    @property
    def gyroscopic(self) -> np.ndarray:
        """Reduced gyroscopic matrix per unit input speed (cached) (N m s/rad per rad/s)."""
        if not hasattr(self, "_gyro"):
            self._gyro = self.basis.T @ self._gyroscopic_full() @ self.basis
        return self._gyro

    def _gyroscopic_full(self) -> np.ndarray:
        """Gyroscopic matrix per unit input speed on the free coordinates (cached)."""
        if not hasattr(self, "_g_full"):
            lin = self.lin
            self._g_full = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
        return self._g_full


def _in_range(values: np.ndarray, vectors: np.ndarray, low: float, high: float):
    """Values in [low, high] ascending, with their columns of ``vectors``."""
    values = np.asarray(values, dtype=float)
    keep = np.flatnonzero((values >= low) & (values <= high))
    keep = keep[np.argsort(values[keep])]
    return values[keep], vectors[:, keep]


def _chunks(count: int, entries: int, budget: int = 250_000):
    """Slices of ``count`` items whose complex work arrays stay below ``budget`` entries."""
    size = max(1, budget // max(entries, 1))
    return [slice(i, min(i + size, count)) for i in range(0, count, size)]


def direct_solve(lin: Linearization, damping: np.ndarray, speeds: np.ndarray,
                 sources: list[Source], outputs: np.ndarray) -> np.ndarray:
    """The same amplitudes by a full solve per speed and source (reference, slow).

    Parameters
    ----------
    lin : Linearization
        The linear model.
    damping : numpy.ndarray
        Reduced damping matrix (N s/m, ...).
    speeds : numpy.ndarray
        Input speeds (rad/s).
    sources : list of Source
        Excitations.
    outputs : numpy.ndarray
        Output rows (n_out, size).

    Returns
    -------
    numpy.ndarray, complex, shape (n_speeds, n_sources, n_out)
        Output amplitudes.
    """
    g_unit = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
    result = np.zeros((len(speeds), len(sources), outputs.shape[0]), dtype=complex)
    for i, speed in enumerate(speeds):
        k = lin.stiffness_at_speed(speed)
        for j, s in enumerate(sources):
            w = s.factor * abs(speed)
            z = k - w ** 2 * lin.mass + 1j * w * (damping + speed * g_unit)
            x = np.linalg.solve(z, s.load * abs(speed * s.factor) ** s.speed_power)
            result[i, j] = outputs @ x
    return result
