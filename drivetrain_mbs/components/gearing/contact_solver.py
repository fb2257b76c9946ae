"""Load sharing of contact cells under microgeometry gaps, angle by angle.

Loads p >= 0 on the cells, a common approach delta of gear B towards gear A
along the line of action, gaps g >= 0 from the microgeometry: compatibility
C p + g - delta >= 0 with equality where p > 0, and equilibrium sum p = F.
It is the convex quadratic programme min 1/2 p'Cp + g'p subject to p >= 0,
sum p = F, solved exactly by a primal active-set method (Lawson-Hanson style:
feasible iterates, one constraint added or released per step); delta is the
multiplier of the equilibrium constraint.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from ...errors import SolverError
from .mesh_contact import MeshGrid, cell_compliance


@dataclass(frozen=True)
class ContactSolution:
    """Load sharing at one angle.

    Attributes
    ----------
    approach : float
        Approach delta of gear B towards gear A along the line of action (m).
    loads : numpy.ndarray
        Load on each geometric contact cell (N).
    index : numpy.ndarray
        Flat (K, S) indices of those cells.
    stiffness : float
        Tangent mesh stiffness dF/d(delta) with the contact set fixed (N/m).
    iterations : int
        Active-set iterations (-).
    """

    approach: float
    loads: np.ndarray
    index: np.ndarray
    stiffness: float
    iterations: int


def solve_contact(c: np.ndarray, gap: np.ndarray, force: float,
                  start: np.ndarray | None = None) -> ContactSolution:
    """Load sharing of contact cells: min 1/2 p'Cp + g'p, p >= 0, sum p = F.

    Parameters
    ----------
    c : numpy.ndarray, shape (n, n)
        Symmetric positive definite compliance matrix (m/N).
    gap : numpy.ndarray, shape (n,)
        Initial separation of each cell (m).
    force : float
        Total normal force F >= 0 (N).
    start : numpy.ndarray of bool, optional
        Guess of the cells in contact (a warm start).

    Returns
    -------
    ContactSolution
        Approach, loads and tangent stiffness (``index`` left empty).
    """
    n = gap.size
    if force == 0.0:
        touching = gap <= gap.min() + 1e-15
        return ContactSolution(float(gap.min()), np.zeros(n), np.array([], int),
                               _stiffness(c, touching), 0)
    p, active = _feasible_start(c, gap, force, start)
    for iteration in range(1, 4 * n + 10):
        z, delta = _equality_solution(c, gap, force, active)
        if np.all(z[active] >= -1e-14 * force):
            p = np.where(active, np.maximum(z, 0.0), 0.0)
            separation = c @ p + gap - delta
            free = ~active & (separation < -1e-15 * max(abs(delta), 1e-12))
            if not free.any():
                return ContactSolution(delta, p, np.array([], int), _stiffness(c, active),
                                       iteration)
            active[np.argmin(np.where(free, separation, np.inf))] = True
        else:  # step towards z until a load reaches zero, and release that cell
            blocking = active & (z < 0.0)
            ratio = np.where(blocking, p / np.where(blocking, p - z, 1.0), np.inf)
            step = ratio.min()
            p = p + step * (z - p)
            active &= ~(blocking & (ratio <= step + 1e-15))
            p = np.where(active, p, 0.0)
    raise SolverError("contact load sharing did not converge", cause="contact_active_set")


def _feasible_start(c, gap, force, start):
    """A feasible load vector: the warm-start set if its solution is non-negative, else
    the whole force on the cell with the smallest gap."""
    if start is not None and start.any():
        active = start.copy()
        z, _ = _equality_solution(c, gap, force, active)
        if np.all(z[active] >= 0.0):
            return np.where(active, z, 0.0), active
    active = np.zeros(gap.size, bool)
    active[np.argmin(gap)] = True
    return np.where(active, force, 0.0), active


def _equality_solution(c, gap, force, active):
    """Loads z (zero off the set) and approach delta with C_AA z + g_A = delta, sum z = F."""
    idx = np.flatnonzero(active)
    factor = cho_factor(c[np.ix_(idx, idx)])
    u = cho_solve(factor, np.ones(idx.size))
    v = cho_solve(factor, gap[idx])
    delta = (force + v.sum()) / u.sum()
    z = np.zeros(gap.size)
    z[idx] = delta * u - v
    return z, float(delta)


def _stiffness(c, active) -> float:
    """1' C_AA^-1 1: stiffness of the cells in contact acting in parallel (N/m)."""
    idx = np.flatnonzero(active)
    if idx.size == 0:
        return 0.0
    return float(cho_solve(cho_factor(c[np.ix_(idx, idx)]), np.ones(idx.size)).sum())


@dataclass(frozen=True)
class PeriodSolution:
    """Load sharing at every angle of a mesh period.

    Attributes
    ----------
    approach : numpy.ndarray, shape (P,)
        Approach delta along the line of action: the loaded transmission error (m).
    no_load : numpy.ndarray, shape (P,)
        Smallest gap of the cells in the contact zone: the unloaded (rigid-tooth)
        transmission error (m).
    stiffness : numpy.ndarray, shape (P,)
        Tangent mesh stiffness with the contact set fixed (N/m).
    loads : numpy.ndarray, shape (P, K, S)
        Load on each cell (N).
    """

    approach: np.ndarray
    no_load: np.ndarray
    stiffness: np.ndarray
    loads: np.ndarray


def solve_period(grid: MeshGrid, gaps: np.ndarray, force: float) -> PeriodSolution:
    """Solve the load sharing at every angle of the grid.

    Parameters
    ----------
    grid : MeshGrid
        The cells.
    gaps : numpy.ndarray, shape (P, K, S)
        Microgeometry gaps (m).
    force : float
        Normal mesh force F >= 0 along the line of action (N).

    Returns
    -------
    PeriodSolution
        Approach, no-load gap, tangent stiffness and loads.
    """
    count = grid.angle.size
    approach, no_load, stiffness = np.zeros(count), np.zeros(count), np.zeros(count)
    loads = np.zeros(gaps.shape)
    previous: tuple[np.ndarray, np.ndarray] | None = None
    for p in range(count):
        c, index = cell_compliance(grid, p)
        gap = gaps[p].ravel()[index]
        start = None
        if previous is not None:
            start = np.isin(index, previous[0][previous[1]])
        sol = solve_contact(c, gap, force, start)
        approach[p], no_load[p], stiffness[p] = sol.approach, gap.min(), sol.stiffness
        flat = loads[p].reshape(-1)
        flat[index] = sol.loads
        previous = (index, sol.loads > 0.0)
    return PeriodSolution(approach, no_load, stiffness, loads)


def unloaded_stiffness(grid: MeshGrid) -> np.ndarray:
    """Mesh stiffness with every cell of the contact zone carrying load (N/m).

    Parameters
    ----------
    grid : MeshGrid
        The cells.

    Returns
    -------
    numpy.ndarray, shape (P,)
        1' C^-1 1 at each angle; the plain sum of the cell stiffnesses for
        independent slices.
    """
    if grid.coupling_length == 0.0:
        return np.sum(np.where(grid.active, 1.0 / (grid.tooth + grid.hertz), 0.0), axis=(1, 2))
    out = np.zeros(grid.angle.size)
    for p in range(grid.angle.size):
        c, _ = cell_compliance(grid, p)
        out[p] = _stiffness(c, np.ones(c.shape[0], bool))
    return out
