"""Resonance-resolved maxima of speed sweeps.

The resonances of a lightly damped gearbox are a few rpm wide (damping ratios
of 0.01-0.3 %), far narrower than the steps of a usual speed grid, so the
largest value on a grid says mostly where the grid points fell. `refine_maxima`
finds the peaks between grid points from the true response at extra speeds:
candidates are the grid's local maxima and the critical speeds of every
harmonic (where its frequency meets an undamped eigenfrequency, seeds given by
the caller); each is bracketed by its neighbours and refined by parabolic
steps on y^-2 (y the quantity above its floor, which is quadratic in speed
near a resonance: |H|^-2 = (k - m w^2)^2 + (c w)^2), safeguarded by golden
sections, until the peak value changes by less than the tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence
    from typing import Any
    from .modal import ModalResult

TOLERANCE = 1e-3
"""Relative change of a peak value at which its refinement stops (-), relative to the value
above its floor (the dynamic part of a dynamic factor: stricter than relative to the value)."""

MAX_STEPS = 40
"""Refinement steps per peak before it is reported as not converged (-)."""

_GOLDEN = 0.3819660112501051


@dataclass(frozen=True)
class ResolvedPeak:
    """A peak of a speed sweep, resolved between the grid points.

    Attributes
    ----------
    speed : float
        Input speed of the peak (rad/s).
    value : float
        Peak value (the quantity's unit); ``inf`` when unbounded (no damping).
    grid_value : float
        Largest value of the user's grid next to the peak (the quantity's unit).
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
    converged : bool
        Whether the last step changed the value by less than ``tolerance``.
    tolerance : float
        Relative change of the value in the last step (-).
    evaluations : int
        Extra speeds evaluated for this peak (-).
    bounded : bool
        False without damping: the response at a resonance is unbounded.
    """

    speed: float
    value: float
    grid_value: float
    source: str
    frequency: float
    mode: int
    mode_frequency: float
    label: str
    converged: bool
    tolerance: float
    evaluations: int
    bounded: bool = True


@dataclass(frozen=True)
class Refined:
    """One refined local maximum of one quantity (`refine_maxima`).

    Attributes
    ----------
    quantity : int
        Row of the quantity (-).
    speed : float
        Speed of the largest evaluated value (rad/s).
    value : float
        That value (the quantity's unit).
    grid_value : float
        Largest grid value next to it (the quantity's unit).
    converged : bool
        Whether the last step changed the value by less than the tolerance.
    change : float
        Relative change in the last step (-).
    evaluations : int
        Speeds evaluated for it (-).
    """

    quantity: int
    speed: float
    value: float
    grid_value: float
    converged: bool
    change: float
    evaluations: int


@dataclass(frozen=True)
class Refinement:
    """Resolved maxima of every quantity of a sweep (`refine_maxima`).

    Attributes
    ----------
    maximum : numpy.ndarray
        Resolved maximum per quantity (the quantities' units).
    speed : numpy.ndarray
        Its speed per quantity (rad/s).
    peaks : list of list of Refined
        Refined local maxima per quantity, descending by value.
    evaluations : int
        Extra speeds evaluated in all (the seeds and every step) (-).
    tolerance : float
        Tolerance asked for (-).
    """

    maximum: np.ndarray
    speed: np.ndarray
    peaks: list
    evaluations: int
    tolerance: float

    @property
    def converged(self) -> bool:
        """Whether the refinement of every quantity's maximum converged."""
        return all(p[0].converged for p in self.peaks if p)

    @property
    def reached(self) -> float:
        """Largest relative change in the last step over the quantities' maxima (-)."""
        return max((p[0].change for p in self.peaks if p), default=0.0)


def refine_maxima(evaluate: Callable[..., Any], speeds: np.ndarray, values: np.ndarray,
                  floors: np.ndarray, seeds: Sequence[float] = (), *,
                  tolerance: float = TOLERANCE, count: int = 6,
                  max_steps: int = MAX_STEPS) -> Refinement:
    """Resolved maxima of quantities sampled on a speed grid.

    Parameters
    ----------
    evaluate : callable
        evaluate(speeds) -> values, shape (n_quantities, len(speeds)): the true
        response at other speeds.
    speeds : numpy.ndarray
        The grid (rad/s), any order.
    values : numpy.ndarray, shape (n_quantities, n_speeds)
        The quantities on the grid.
    floors : numpy.ndarray
        Value of each quantity without excitation (1 for a dynamic factor, 0 for
        a force), subtracted before the parabolic steps.
    seeds : sequence of float, optional
        Further candidate speeds (critical speeds, rad/s); those outside the
        grid's range are ignored.
    tolerance : float, optional
        Relative change of a peak value at which its refinement stops (-).
    count : int, optional
        Local maxima refined per quantity, the largest after the seeds are
        evaluated (-).
    max_steps : int, optional
        Steps per peak before it counts as not converged (-).

    Returns
    -------
    Refinement
        Resolved maximum and peaks of every quantity.
    """
    order = np.argsort(speeds)
    s, v = np.asarray(speeds, dtype=float)[order], np.asarray(values, dtype=float)[:, order]
    grid_s, grid_v = s, v
    seeds = np.unique([x for x in seeds if s[0] < x < s[-1]])
    seeds = seeds[~np.isin(seeds, s)]  # a seed on a grid speed adds nothing
    if len(seeds):
        s, v = _merge(s, v, seeds, evaluate(seeds))
    brackets = [_bracket(q, i, s, v, grid_s, grid_v) for q in range(len(v))
                if np.all(np.isfinite(v[q])) for i in local_maxima(v[q], count)]
    done, steps = _iterate(evaluate, brackets, np.asarray(floors, dtype=float), tolerance,
                           max_steps)
    return _collect(done, s, v, len(seeds) + steps, tolerance)


def _merge(s, v, extra, extra_v):
    s2 = np.concatenate([s, extra])
    order = np.argsort(s2, kind="stable")
    return s2[order], np.concatenate([v, extra_v], axis=1)[:, order]


def local_maxima(y: np.ndarray, count: int) -> list[int]:
    """Indices of the largest local maxima of a sampled curve, endpoints included.

    Parameters
    ----------
    y : numpy.ndarray
        Samples, in order of their abscissa.
    count : int
        At most this many (-).

    Returns
    -------
    list of int
        Descending by value.
    """
    n = len(y)
    idx = [i for i in range(n) if (i == 0 or y[i] >= y[i - 1]) and (i == n - 1 or y[i] >= y[i + 1])]
    return sorted(idx, key=lambda i: -y[i])[:count]


def _bracket(q, i, s, v, grid_s, grid_v) -> dict:
    """A candidate: speeds a < b < c around sample i and its values, for quantity q."""
    lo, hi = max(i - 1, 0), min(i + 1, len(s) - 1)
    near = (grid_s >= s[lo]) & (grid_s <= s[hi])
    if not np.any(near):  # a seed between two grid speeds: the grid's two neighbours
        j = int(np.searchsorted(grid_s, s[i]))
        near = np.zeros(len(grid_s), dtype=bool)
        near[max(j - 1, 0):min(j + 1, len(grid_s))] = True
    grid_value = float(grid_v[q][near].max())
    return dict(q=q, x=[s[lo], s[i], s[hi]], y=[v[q, lo], v[q, i], v[q, hi]], grid=grid_value,
                change=math.inf, evaluations=0, converged=lo == i or hi == i)


def _iterate(evaluate, brackets: list, floors, tolerance, max_steps) -> tuple[list, int]:
    """Parabolic/golden steps on every open bracket at once; returns them and the speeds used."""
    total = 0
    for _ in range(max_steps):
        active = [b for b in brackets if not b["converged"]]
        if not active:
            break
        trials = [_trial(b, floors[b["q"]]) for b in active]
        xs = np.array([t[0] for t in trials])
        ys = evaluate(xs)
        total += len(xs)
        for k, (b, (x, predicted)) in enumerate(zip(active, trials)):
            _update(b, x, float(ys[b["q"], k]), predicted, floors[b["q"]], tolerance)
    for b in brackets:
        if not b["converged"] and b["change"] == math.inf:
            b["change"] = 0.0 if b["evaluations"] == 0 else b["change"]
    return brackets, total


def _trial(b: dict, floor: float) -> tuple[float, float]:
    """Next speed of a bracket: the vertex of a parabola through y^-2, else a golden section;
    with the value the parabola predicts there (nan for a golden step)."""
    (a, m, c), ys = b["x"], np.array(b["y"]) - floor
    if np.all(ys > 0.0):
        g = ys ** -2.0
        den = (m - a) * (g[1] - g[2]) - (m - c) * (g[1] - g[0])
        num = (m - a) ** 2 * (g[1] - g[2]) - (m - c) ** 2 * (g[1] - g[0])
        x = m - 0.5 * num / den if den != 0.0 and np.all(np.isfinite(g)) else math.nan
        span = c - a
        if a + 1e-3 * span < x < c - 1e-3 * span and abs(x - m) > 1e-9 * span:
            gx = g[0] * (x - m) * (x - c) / ((a - m) * (a - c)) \
                + g[1] * (x - a) * (x - c) / ((m - a) * (m - c)) \
                + g[2] * (x - a) * (x - m) / ((c - a) * (c - m))
            return x, (floor + gx ** -0.5) if gx > 0 else math.inf
    right = (c - m) > (m - a)
    return (m + _GOLDEN * (c - m)) if right else (m - _GOLDEN * (m - a)), math.nan


def _update(b: dict, x: float, y: float, predicted: float, floor: float,
            tolerance: float) -> None:
    """Shrink a bracket with the value y at x; converged when the best value changed and the
    parabola's prediction missed by less than the tolerance (relative to the value above
    its floor)."""
    (a, m, c), (ya, ym, yc) = b["x"], b["y"]
    best_before = ym
    if y > ym:
        b["x"], b["y"] = ([m, x, c], [ym, y, yc]) if x > m else ([a, x, m], [ya, y, ym])
    elif x > m:
        b["x"], b["y"] = [a, m, x], [ya, ym, y]
    else:
        b["x"], b["y"] = [x, m, c], [y, ym, yc]
    best, scale = b["y"][1], abs(b["y"][1] - floor) or 1.0
    change = abs(best - best_before) / scale
    if math.isfinite(predicted):
        change = max(change, abs(predicted - y) / scale)
    b["change"], b["evaluations"] = change, b["evaluations"] + 1
    b["converged"] = math.isfinite(predicted) and change <= tolerance
    if max(b["y"]) - min(b["y"]) <= tolerance * scale:  # flat: no peak to resolve
        b["converged"] = True
    if b["x"][2] - b["x"][0] <= 1e-12 * abs(b["x"][1]):  # nothing left to split
        b["converged"] = True


def _collect(brackets: list, s, v, evaluations: int, tolerance: float) -> Refinement:
    """Per quantity: the refined peaks (distinct speeds, descending) and the resolved maximum."""
    n_q = len(v)
    peaks = [[] for _ in range(n_q)]
    for b in brackets:
        peaks[b["q"]].append(Refined(b["q"], float(b["x"][1]), float(b["y"][1]), b["grid"],
                                     bool(b["converged"]), float(b["change"]), b["evaluations"]))
    maximum, speed = np.zeros(n_q), np.zeros(n_q)
    for q in range(n_q):
        found = sorted(peaks[q], key=lambda p: -p.value)
        distinct = []
        for p in found:
            if all(abs(p.speed - d.speed) > 1e-6 * abs(d.speed) for d in distinct):
                distinct.append(p)
        peaks[q] = distinct
        i = int(np.argmax(v[q]))
        best = distinct[0] if distinct else None
        maximum[q], speed[q] = (best.value, best.speed) if best and best.value >= v[q, i] \
            else (v[q, i], s[i])
    return Refinement(maximum, speed, peaks, evaluations, tolerance)


def labelled_peak(speed: float, value: float, grid_value: float, converged: bool, change: float,
                  evaluations: int, *, factors: Sequence[float], names: Sequence[str],
                  modes: ModalResult, bounded: bool) -> ResolvedPeak:
    """A `ResolvedPeak` with the source and mode that meet nearest at its speed.

    Parameters
    ----------
    speed : float
        Input speed of the peak (rad/s).
    value : float
        Peak value (the quantity's unit).
    grid_value : float
        Largest grid value next to it (the quantity's unit).
    converged : bool
        Whether its refinement converged.
    change : float
        Relative change in its last step (-).
    evaluations : int
        Speeds evaluated for it (-).
    factors : sequence of float
        Frequency per unit input speed of each source (-).
    names : sequence of str
        Name of each source.
    modes : ModalResult
        Eigenfrequencies (Hz) and labels to match.
    bounded : bool
        Whether the response is bounded (damped).

    Returns
    -------
    ResolvedPeak
        The peak with the source and mode whose frequencies are relatively closest.
    """
    freqs = np.asarray(factors, dtype=float) * abs(speed) / (2 * math.pi)
    gap = np.abs(freqs[:, None] - modes.frequencies[None, :]) / np.maximum(freqs[:, None], 1e-9)
    s, j = np.unravel_index(np.argmin(gap), gap.shape)
    return ResolvedPeak(float(speed), float(value), float(grid_value), names[s], float(freqs[s]),
                        int(j), float(modes.frequencies[j]), modes.labels[j], bool(converged),
                        float(change), int(evaluations), bounded)


def grid_line(speeds: Sequence[float]) -> str:
    """One line naming a speed grid: count and range (rpm), or the single speed.

    Parameters
    ----------
    speeds : sequence of float
        Input speeds (rad/s).

    Returns
    -------
    str
        E.g. ``"speed grid: 200 speeds, 100 to 10,000 rpm"``.
    """
    rpm = np.abs(np.asarray(speeds, dtype=float)) * 30 / math.pi
    if len(rpm) == 1:
        return f"speed: {rpm[0]:,.6g} rpm"
    return f"speed grid: {len(rpm)} speeds, {rpm.min():,.6g} to {rpm.max():,.6g} rpm"
