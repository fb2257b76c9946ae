"""Speed sweeps of a linear model on a reduced basis, with the error against the full problem.

The basis is the undamped modes of the non-rotating system (the linearization's
stiffness without gyroscopic terms), mass-normalized, so the reduced mass is the
identity and the reduced stiffness diagonal. At every speed the gyroscopic matrix
(linear in the speed), the damping and the change of the bearing stiffnesses with
speed are projected on it; the reduced quadratic eigenproblems of all speeds are
solved in one batched call. Speed-dependent bearings add static corrections to the
basis: the static deflections under unit loads on their coordinates, which the modes
at rest alone represent poorly when a bearing stiffens.

`fit_basis` measures the error against the full (unreduced) problem, solved by
shift-invert Arnoldi iteration on the same matrices, and enlarges the basis until
the error is within the tolerance; docs/modal.md gives the convergence measured on
the Friswell rotor and the EV axle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eigh, lu_factor, lu_solve
from scipy.sparse import csr_array
from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigs

from ..errors import ModelError, SolverError
from .modal import RIGID_BODY_LIMIT, _complex_modes, _select_modes

if TYPE_CHECKING:
    from .linearization import Linearization

FIRST_BASIS = 3.0
"""First basis: the rest modes up to this multiple of the highest tracked rest frequency."""

GROWTH = 1.25
"""Factor on the number of rest modes between two bases tried."""


@dataclass(frozen=True)
class SpeedBasis:
    """A reduced basis of a linearization for a speed sweep.

    Attributes
    ----------
    vectors : numpy.ndarray, shape (size, r)
        Basis vectors in the linearization's reduced coordinates, mass-normalized
        (V^T M V = I) and stiffness-diagonal.
    stiffness : numpy.ndarray, shape (r,)
        Diagonal of V^T K V at the linearization's speed ((rad/s)^2).
    gyroscopic : numpy.ndarray, shape (r, r)
        V^T G V per unit input speed (1/rad).
    damping : numpy.ndarray, shape (r, r)
        V^T D V (1/s).
    gram : numpy.ndarray, shape (r, r)
        V^T V: inner products of full-coordinate shapes from reduced ones.
    scale : float
        Largest angular frequency of the full problem at rest (rad/s); eigenvalues
        below 1e-7 of it are rigid-body modes in the reduced and the full solves alike.
    static_corrections : int
        Number of static-correction vectors in the basis (-).
    """

    vectors: np.ndarray
    stiffness: np.ndarray
    gyroscopic: np.ndarray
    damping: np.ndarray
    gram: np.ndarray
    scale: float
    static_corrections: int = 0

    @property
    def size(self) -> int:
        """Number of basis vectors (-)."""
        return self.vectors.shape[1]


@dataclass(frozen=True)
class BearingChanges:
    """Change of the bearing stiffnesses from the linearization's speed, per sweep speed.

    Attributes
    ----------
    positions : list of numpy.ndarray
        Per changing bearing, its coordinates' positions in the reduced coordinates.
    blocks : list of numpy.ndarray
        Per changing bearing, (n_speeds, k, k) stiffness changes on those positions
        (N/m, N m/rad).
    """

    positions: list
    blocks: list

    @property
    def any(self) -> bool:
        """Whether any bearing stiffness changes over the sweep."""
        return bool(self.positions)

    def magnitude(self) -> np.ndarray:
        """Frobenius norm of all the changes at each speed (N/m).

        Returns
        -------
        numpy.ndarray, shape (n_speeds,)
            Zero everywhere without speed-dependent bearings.
        """
        if not self.any:
            return np.zeros(0)
        return np.sqrt(sum(np.sum(b ** 2, axis=(1, 2)) for b in self.blocks))


def bearing_changes(lin: Linearization, speeds: np.ndarray) -> BearingChanges:
    """The bearings' tangent stiffness at each input speed minus that of the linearization.

    A bearing whose stiffness equals the linearization's at five speeds spread over
    the sweep (both ends included) is taken as speed-independent, as
    `Linearization.speed_dependent` probes two; the others are evaluated at every speed.

    Parameters
    ----------
    lin : Linearization
        The linear model (its operating speed is the reference).
    speeds : numpy.ndarray
        Input speeds (rad/s).

    Returns
    -------
    BearingChanges
        Only the bearings whose stiffness changes over the sweep.
    """
    probes = speeds[np.unique(np.linspace(0, len(speeds) - 1, 5).round().astype(int))]
    positions, blocks = [], []
    for name in lin.model.box.bearings:
        if all(np.all(c == 0.0) for _, c in _placed_changes(lin, name, probes)):
            continue
        changes = _placed_changes(lin, name, speeds)
        block = np.array([c for _, c in changes])
        nonzero = np.any(block != 0.0, axis=(0, 2)) | np.any(block != 0.0, axis=(0, 1))
        active = np.isin(changes[0][0], lin.free) & nonzero
        positions.append(np.searchsorted(lin.free, changes[0][0][active]))
        blocks.append(block[:, active][:, :, active])
    return BearingChanges(positions, blocks)


def _placed_changes(lin, name, speeds) -> list[tuple[np.ndarray, np.ndarray]]:
    """(full indices, change of the placed tangent stiffness) of one bearing at each speed."""
    model = lin.model
    ratio = model.box.topology.speed_ratio[model.box.bearings[name].shaft]
    load = lin.static.bearing_loads[name]
    _, k_ref = model.bearing_stiffness(name, load, model.operating.input_speed * ratio)
    return [model.place_bearing_block(name, model.bearing_stiffness(name, load, s * ratio)[1] - k_ref)
            for s in speeds]


def rest_modes(lin: Linearization) -> tuple[np.ndarray, np.ndarray]:
    """Undamped modes of the non-rotating linearization, ascending.

    Parameters
    ----------
    lin : Linearization
        The linear model.

    Returns
    -------
    tuple of numpy.ndarray
        (squared angular frequencies (rad/s)^2, mass-normalized mode shapes, one column each).
    """
    try:
        return eigh(lin.stiffness, lin.mass)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"eigenvalue problem at rest failed: {exc}", cause="eigen") from None


def make_basis(lin: Linearization, rest: tuple[np.ndarray, np.ndarray], n_rest: int,
               changes: BearingChanges, gyroscopic: np.ndarray) -> SpeedBasis:
    """The lowest ``n_rest`` rest modes, with static corrections for changing bearings.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    rest : tuple of numpy.ndarray
        `rest_modes` of ``lin``.
    n_rest : int
        Number of rest modes taken (-).
    changes : BearingChanges
        The bearings that change with speed; each adds its coordinates' static
        corrections unless all rest modes are taken.
    gyroscopic : numpy.ndarray
        G per unit input speed in the linearization's coordinates (N m s/rad per rad/s).

    Returns
    -------
    SpeedBasis
        The projected matrices.
    """
    w2, shapes = rest
    n_rest = min(n_rest, len(w2))
    vectors, n_static = shapes[:, :n_rest], 0
    if changes.any and n_rest < len(w2):
        vectors, n_static = _with_static_corrections(lin, vectors, np.concatenate(changes.positions))
    return _projected(lin, vectors, gyroscopic, math.sqrt(max(float(w2[-1]), 0.0)), n_static)


def _with_static_corrections(lin, modes, positions) -> tuple[np.ndarray, int]:
    """Rest modes plus the static deflections under unit loads at ``positions``, as Ritz vectors."""
    shift = (2 * math.pi * RIGID_BODY_LIMIT) ** 2  # the rigid-body modes make K singular
    loads = np.zeros((lin.size, len(positions)))
    loads[positions, np.arange(len(positions))] = 1.0
    static = np.linalg.solve(lin.stiffness + shift * lin.mass, loads)
    static -= modes @ (modes.T @ (lin.mass @ static))  # M-orthogonal to the modes
    gram = static.T @ lin.mass @ static
    g, u = eigh(gram)
    keep = g > 1e-10 * g.max()
    extra = static @ (u[:, keep] / np.sqrt(g[keep]))
    return np.hstack([modes, extra]), int(keep.sum())


def _projected(lin, vectors, g_unit, scale, n_static) -> SpeedBasis:
    """Basis rotated to diagonalize the projected stiffness, and the projected matrices."""
    k_r = vectors.T @ lin.stiffness @ vectors
    m_r = vectors.T @ lin.mass @ vectors
    lam, rot = eigh(0.5 * (k_r + k_r.T), 0.5 * (m_r + m_r.T))
    v = vectors @ rot
    return SpeedBasis(v, lam, v.T @ g_unit @ v, v.T @ lin.damping @ v, v.T @ v, scale, n_static)


def reduced_stiffness(basis: SpeedBasis, changes: BearingChanges, n_speeds: int) -> np.ndarray:
    """V^T K(speed) V at every speed of the sweep.

    Parameters
    ----------
    basis : SpeedBasis
        The basis.
    changes : BearingChanges
        Bearing stiffness changes over the sweep.
    n_speeds : int
        Number of speeds (-).

    Returns
    -------
    numpy.ndarray, shape (n_speeds, r, r)
        Reduced stiffness per speed ((rad/s)^2).
    """
    k = np.broadcast_to(np.diag(basis.stiffness), (n_speeds, basis.size, basis.size)).copy()
    for pos, block in zip(changes.positions, changes.blocks):
        rows = basis.vectors[pos]
        k += np.einsum("ai,sab,bj->sij", rows, block, rows, optimize=True)
    return 0.5 * (k + k.transpose(0, 2, 1))  # as `linearize` symmetrizes K


def sweep(basis: SpeedBasis, speeds: np.ndarray, stiffness: np.ndarray,
          n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    """The lowest modes of the reduced problem at every speed (one batched eigen-solve).

    Undamped, with a positive semi-definite stiffness, the gyroscopic problem
    (s^2 I + s Omega G + K) x = 0 is Hermitian in the state z = [K^(1/2) x; s x]:
    s z = H z with H = [[0, K^(1/2)], [-K^(1/2), -Omega G]] real skew-symmetric,
    solved as the Hermitian i H (`numpy.linalg.eigh`, real frequencies by
    construction, about three times faster than the general solver); otherwise
    the first-order form goes to `numpy.linalg.eig`.

    Parameters
    ----------
    basis : SpeedBasis
        The basis.
    speeds : numpy.ndarray
        Input speeds (rad/s).
    stiffness : numpy.ndarray, shape (n_speeds, r, r)
        `reduced_stiffness` at those speeds.
    n_modes : int
        Number of modes kept per speed (-).

    Returns
    -------
    tuple of numpy.ndarray
        Frequencies (n_speeds, n_modes) (Hz), ascending per speed, and their shapes in
        basis coordinates (n_speeds, r, n_modes), unit norm.
    """
    r = basis.size
    root = None if np.any(basis.damping != 0.0) else _stiffness_root(stiffness)
    try:
        s, vectors = _gyroscopic(basis, speeds, root) if root is not None else \
            _first_order(basis, speeds, stiffness)
    except np.linalg.LinAlgError as exc:
        raise SolverError(f"reduced eigenvalue problem failed: {exc}", cause="eigen") from None
    freqs = np.empty((len(speeds), n_modes))
    shapes = np.empty((len(speeds), r, n_modes), dtype=complex)
    for i in range(len(speeds)):
        f, x = _select_modes(s[i], vectors[i], basis.scale)
        if len(f) < n_modes:
            raise ModelError(f"only {len(f)} modes available, fewer than n_modes", "n_modes")
        freqs[i], shapes[i] = f[:n_modes], x[:, :n_modes]
    return freqs, shapes


def _first_order(basis, speeds, stiffness) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and displacement parts of [[0, I], [-K, -(D + Omega G)]], per speed."""
    r = basis.size
    a = np.zeros((len(speeds), 2 * r, 2 * r))
    a[:, :r, r:] = np.eye(r)
    a[:, r:, :r] = -stiffness
    a[:, r:, r:] = -(basis.damping + speeds[:, None, None] * basis.gyroscopic)
    s, vectors = np.linalg.eig(a)
    return s, vectors[:, :r]


def _stiffness_root(stiffness: np.ndarray) -> np.ndarray | None:
    """Symmetric K^(1/2) per speed; None when a K is not positive semi-definite."""
    if stiffness.shape[0] and np.all(stiffness == np.diag(stiffness[0])[None]):
        d = np.diagonal(stiffness[0])
        if d.min() < -1e-10 * abs(d).max():
            return None
        return np.broadcast_to(np.diag(np.sqrt(np.clip(d, 0.0, None))), stiffness.shape)
    d, q = np.linalg.eigh(stiffness)
    if np.any(d.min(axis=1) < -1e-10 * np.abs(d).max(axis=1)):
        return None
    return (q * np.sqrt(np.clip(d, 0.0, None))[:, None, :]) @ q.transpose(0, 2, 1)


def _gyroscopic(basis, speeds, root) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues s = -i mu of H from the Hermitian i H, and the displacement parts.

    A mode's displacement is the lower half s x of its state vector (up to the
    factor); rigid-body modes (s = 0) have a zero lower half or not, so both halves
    of their vectors are handed on, whose span `_select_modes` keeps.
    """
    r = basis.size
    h = np.zeros((len(speeds), 2 * r, 2 * r), dtype=complex)
    h[:, :r, r:] = 1j * root
    h[:, r:, :r] = -1j * root
    h[:, r:, r:] = -1j * speeds[:, None, None] * basis.gyroscopic
    mu, z = np.linalg.eigh(h)
    s = -1j * mu
    zero = np.abs(mu) < 1e-7 * basis.scale
    if not np.any(zero):
        return s, z[:, r:]
    n0 = int(zero.sum(axis=1).max())  # the same count of extra columns at every speed
    extra = np.argsort(~zero, axis=1, kind="stable")[:, :n0]
    top = np.take_along_axis(z[:, :r], extra[:, None, :], axis=2)
    # where a speed has fewer rigid-body modes, the padding gets a real eigenvalue far
    # from zero, which `_select_modes` drops as overdamped
    s_extra = np.where(np.take_along_axis(zero, extra, axis=1),
                       np.take_along_axis(s, extra, axis=1), -basis.scale)
    return np.concatenate([s, s_extra], axis=1), np.concatenate([z[:, r:], top], axis=2)


def full_frequencies(lin: Linearization, speed: float, n_modes: int, scale: float) -> np.ndarray:
    """The lowest frequencies of the full (unreduced) problem at one input speed.

    Shift-invert Arnoldi iteration (ARPACK) on the first-order form of the
    linearization's M, D + speed G and K(speed), shifted just below zero so the
    rigid-body modes do not make it singular; the dense eigen-solve
    (`modal._complex_modes`) when the iteration fails or does not reach all
    ``n_modes`` lowest modes.

    Parameters
    ----------
    lin : Linearization
        The linear model.
    speed : float
        Input speed (rad/s).
    n_modes : int
        Number of modes (-).
    scale : float
        Rigid-body threshold scale, as `SpeedBasis.scale` (rad/s).

    Returns
    -------
    numpy.ndarray, shape (n_modes,)
        Frequencies, ascending (Hz).
    """
    m, c, k = lin.mass, lin.damping + speed * lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)], \
        lin.stiffness_at_speed(speed)
    count = 2 * n_modes + 8
    while count < 2 * lin.size - 2:
        found = _arnoldi(m, c, k, count, scale, n_modes)
        if found is not None:
            return found
        count *= 2
    f, _ = _complex_modes(m, c, k, scale=scale)
    if len(f) < n_modes:
        raise ModelError(f"only {len(f)} modes available, fewer than n_modes", "n_modes")
    return f[:n_modes]


def _arnoldi(m, c, k, count, scale, n_modes) -> np.ndarray | None:
    """``n_modes`` lowest frequencies from ``count`` eigenvalues nearest the shift, or None."""
    n = m.shape[0]
    sigma = -2 * math.pi * RIGID_BODY_LIMIT
    lu = lu_factor(k + sigma * c + sigma ** 2 * m, check_finite=False)
    m_s, c_s = csr_array(m), csr_array(c)

    def inverse(z):  # (A - sigma I)^-1 z for A = [[0, I], [-M^-1 K, -M^-1 C]]
        a, b = z[:n], z[n:]
        u = lu_solve(lu, -(m_s @ (b + sigma * a)) - c_s @ a, check_finite=False)
        return np.concatenate([u, a + sigma * u])

    op = LinearOperator((2 * n, 2 * n), matvec=inverse, dtype=float)
    try:
        mu, vectors = eigs(op, k=count, which="LM", tol=0.0, v0=np.ones(2 * n))  # reproducible
    except (ArpackNoConvergence, ArpackError):
        return None
    s = sigma + 1.0 / mu
    f, _ = _select_modes(s, vectors[:n], scale)
    reach = np.abs(s - sigma).max()
    if len(f) < n_modes or 2 * math.pi * f[n_modes - 1] + abs(sigma) >= reach:
        return None  # a mode below the highest one kept may lie outside the found disk
    return f[:n_modes]


def frequency_error(reduced: np.ndarray, full: np.ndarray) -> float:
    """Largest relative difference of two ascending frequency lists (-).

    Rigid-body modes (below `modal.RIGID_BODY_LIMIT`) are compared to that limit,
    not to their own (numerically zero) frequency.

    Parameters
    ----------
    reduced, full : numpy.ndarray
        Frequencies (Hz), same length, ascending.

    Returns
    -------
    float
        max |f_reduced - f_full| / max(f_full, RIGID_BODY_LIMIT).
    """
    return float(np.max(np.abs(reduced - full) / np.maximum(full, RIGID_BODY_LIMIT)))


@dataclass(frozen=True)
class ReducedSweep:
    """The lowest modes at every speed from a reduced basis, and its measured error.

    Attributes
    ----------
    basis : SpeedBasis
        The basis used.
    frequencies : numpy.ndarray, shape (n_speeds, n_modes)
        Frequencies per speed, ascending (Hz).
    shapes : numpy.ndarray, shape (n_speeds, r, n_modes)
        Mode shapes in basis coordinates (full shapes: ``basis.vectors @ shapes[i]``
        expanded by `Linearization.expand`).
    error : float
        Largest relative frequency difference from the full problem (-), at
        ``checked_speeds``, see `frequency_error`.
    checked_speeds : numpy.ndarray
        Input speeds of the full solves (rad/s).
    history : tuple of (int, float)
        (basis size, error) of every basis tried, the last one used.
    """

    basis: SpeedBasis
    frequencies: np.ndarray
    shapes: np.ndarray
    error: float
    checked_speeds: np.ndarray
    history: tuple


def reduced_sweep(lin: Linearization, speeds: np.ndarray, n_modes: int, *,
                  n_rest: int | None = None, tolerance: float = 1e-5) -> ReducedSweep:
    """Lowest ``n_modes`` modes at every speed on a basis enlarged until it is accurate.

    The full problem is solved at the highest speed (largest gyroscopic coupling)
    and, with speed-dependent bearings, at the speed of their largest stiffness
    change. Without ``n_rest`` the basis starts with the rest modes up to
    `FIRST_BASIS` times the ``n_modes``-th rest frequency and grows by `GROWTH`
    until the error there is within ``tolerance`` (at most all modes: the full problem).

    Parameters
    ----------
    lin : Linearization
        The linear model.
    speeds : numpy.ndarray
        Input speeds (rad/s).
    n_modes : int
        Modes per speed (-).
    n_rest : int, optional
        Fixed number of rest modes (no enlargement); the error is still measured.
    tolerance : float, optional
        Largest relative frequency error accepted at the checked speeds (-).

    Returns
    -------
    ReducedSweep
        Frequencies, shapes, the basis and its error.
    """
    rest, changes = rest_modes(lin), bearing_changes(lin, speeds)
    checked = _check_indices(speeds, changes)
    scale = math.sqrt(max(float(rest[0][-1]), 0.0))
    full = [full_frequencies(lin, speeds[i], n_modes, scale) for i in checked]
    size = n_rest if n_rest is not None else _first_size(rest[0], n_modes)
    g_unit = lin.model.gyroscopic(1.0)[np.ix_(lin.free, lin.free)]
    history = []
    while True:
        basis = make_basis(lin, rest, size, changes, g_unit)
        stiffness = reduced_stiffness(basis, changes, len(speeds))
        at_checked, _ = sweep(basis, speeds[checked], stiffness[checked], n_modes)
        error = max(frequency_error(f, g) for f, g in zip(at_checked, full))
        history.append((basis.size, error))
        if n_rest is not None or error <= tolerance or size >= len(rest[0]):
            break
        size = min(math.ceil(GROWTH * size), len(rest[0]))
    freqs, shapes = sweep(basis, speeds, stiffness, n_modes)
    return ReducedSweep(basis, freqs, shapes, error, speeds[checked], tuple(history))


def _check_indices(speeds: np.ndarray, changes: BearingChanges) -> np.ndarray:
    """The highest speed and, with changing bearings, the speed of their largest change."""
    picks = {len(speeds) - 1}
    if changes.any:
        picks.add(int(np.argmax(changes.magnitude())))
    return np.array(sorted(picks))


def _first_size(w2: np.ndarray, n_modes: int) -> int:
    """Rest modes up to FIRST_BASIS times the n_modes-th rest frequency, at least n_modes + 4."""
    if n_modes > len(w2):
        raise ModelError(f"only {len(w2)} modes available, fewer than n_modes", "n_modes")
    top = math.sqrt(max(float(w2[n_modes - 1]), 0.0))
    below = int(np.searchsorted(np.sqrt(np.clip(w2, 0.0, None)), FIRST_BASIS * top, side="right"))
    return min(len(w2), max(below, n_modes + 4))
