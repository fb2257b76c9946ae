"""Speed and accuracy of the EV damping study: 8 torques x 12 cases x 200 speeds x 2 harmonics.

Run: python benchmarks/damping_study.py            (about 8 min)
     python benchmarks/damping_study.py --full     (every torque and speed, 3-4 min)
     python benchmarks/damping_study.py --modes 0 100 120
                                         (the study with these mode counts, 0 the default rule)

Target (issue 7): the full study under 30 s, for the constant-bearing model
(``dm.examples.ev_two_stage()``) and the rolling-bearing one
(``dm.examples.ev_two_stage_rolling()``, load- and speed-dependent bearings).

Baseline and reference, measured in the same run: direct (unreduced) complex
solves per speed and source, on one BLAS thread like the study. Sample: the
lowest, a middle and the nominal (largest) torque x the undamped, a mesh and the
combined case x every 5th speed (``--full``: every torque and speed), both
harmonics and meshes. Their time per solve, extrapolated to the study, is the
baseline of the speed-up; against them the study's modal-superposition dynamic
factors are compared:

- the largest relative difference |DF_modal - DF_direct| / DF_direct and the
  largest absolute one, over every sampled speed;
- the relative difference of the maximum over the sampled speeds per torque,
  mesh and case: the quantity Table 6 and the damping measures are built from;
- Table 6 itself: at the nominal torque, every case over all speeds (the
  grid maxima, and the damping measures' absolute difference).

The maxima the study reports are resolved between the grid speeds (issue 15):

- cost of the refinement: the study against the same study without it (the
  grid solutions alone, as before issue 15), the best of two alternated runs of
  each in this run (wall and CPU time), and the extra speeds it evaluated;
- grid independence at the nominal torque: the resolved damped maxima and the
  Table 6 reductions on grids of 200, 201 and 400 speeds (target < 0.5 %),
  beside how much the grid maxima moved;
- the resolved maxima against direct solves on a fine sweep around each
  resolved peak (nominal torque, every damped case and mesh), and against the
  refinement seeded with every critical speed (no single-resonance pruning).
"""

from __future__ import annotations

import argparse
import importlib
import math
import time
import warnings

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs._threads import single_blas
from drivetrain_mbs.analyses.damping_spec import article_cases
from drivetrain_mbs.analyses.damping_study import ARTICLE_SPEEDS
from drivetrain_mbs.analyses.forced_response import response_of
from drivetrain_mbs.analyses.harmonic_solver import ENRICHMENT, ModalSolver, mesh_sources
from drivetrain_mbs.analyses.linearization import linearize
from drivetrain_mbs.analyses.peaks import refine_maxima
from drivetrain_mbs.components.excitation import OperatingPoint

warnings.simplefilter("ignore", DeprecationWarning)
# the module, not the function of the same name that drivetrain_mbs.analyses exports
harmonic = importlib.import_module("drivetrain_mbs.analyses.forced_response")

MODELS = ("ev_two_stage", "ev_two_stage_rolling")
CASES = ("undamped", "mesh 1000 N s/m", "combined")
SPEED_STEP = 5


def sample_torques(torques: np.ndarray) -> list[float]:
    """Lowest, middle and nominal (largest) torque of the study (N m)."""
    t = np.sort(torques)
    return [float(t[0]), float(t[len(t) // 2]), float(t[-1])]


@single_blas
def compare(box, studies: dict, torques, step: int) -> dict:
    """Direct solves on the sample, their time, and each study's differences to them.

    studies maps a mode count (None: the default rule) to a DampingStudy.
    """
    cases = article_cases()
    first = next(iter(studies.values()))
    speeds = first.speeds[::step]
    rpm = speeds * 30 / math.pi
    seconds, solves, default_modes = 0.0, 0, set()
    worst = {n: {"rel": (0.0,), "abs": (0.0,), "max": (0.0,), "max damped": (0.0,)}
             for n in studies}
    for torque in torques:
        i = int(np.argmin(np.abs(first.torques - torque)))
        lin = linearize(box, OperatingPoint(first.speeds[0], torque))
        sources = mesh_sources(lin, 2)
        max_f = max(s.factor for s in sources) * np.max(np.abs(first.speeds)) / (2 * math.pi)
        default_modes.add(len(ModalSolver(lin, None, max_f, enrichment=0).omega2))  # study rule
        for name in CASES:
            j = first.cases.index(name)
            start = time.perf_counter()
            direct = response_of(lin, speeds, sources, cases[name], method="direct", bearings=False)
            seconds += time.perf_counter() - start
            solves += len(speeds) * len(sources)
            for m, mesh in enumerate(first.meshes):
                ref = direct.dynamic_factor[mesh]
                where = f"{torque:g} N m, {name}, {mesh}"
                for n, study in studies.items():
                    w, mod = worst[n], study.dynamic_factor[i, j, m, ::step]
                    rel, ab = np.abs(mod - ref) / ref, np.abs(mod - ref)
                    k = int(np.argmax(rel))
                    if rel[k] > w["rel"][0]:
                        w["rel"] = (rel[k], f"{where}, {rpm[k]:.0f} rpm", mod[k], ref[k])
                    k = int(np.argmax(ab))
                    if ab[k] > w["abs"][0]:
                        w["abs"] = (ab[k], f"{where}, {rpm[k]:.0f} rpm", mod[k], ref[k])
                    top = abs(mod.max() - ref.max()) / ref.max()
                    for key in ("max", "max damped") if j else ("max",):
                        if top > w[key][0]:
                            w[key] = (top, where, mod.max(), ref.max())
    return dict(per_solve=seconds / solves, worst=worst, n_speeds=len(speeds),
                default_modes="/".join(str(n) for n in sorted(default_modes)))


@single_blas
def table6(box, studies: dict) -> tuple[float, dict]:
    """Table 6 (nominal torque, every case and speed): each study's grid maxima against direct
    solves on the same grid.

    Returns the torque and per study the largest relative difference of the maximum
    dynamic factor of a case and mesh (every case, the damped ones), and the largest
    absolute difference of the damping measure (undamped maximum - damped maximum).
    """
    cases = article_cases()
    first = next(iter(studies.values()))
    i = int(np.argmax(first.torques))
    lin = linearize(box, OperatingPoint(first.speeds[0], float(first.torques[i])))
    sources = mesh_sources(lin, 2)
    ref = []
    for name in first.cases:
        direct = response_of(lin, first.speeds, sources, cases[name], method="direct",
                             bearings=False)
        ref.append([direct.dynamic_factor[mesh].max() for mesh in first.meshes])
    ref = np.array(ref)
    out = {}
    for n, study in studies.items():
        mod = study.maximum_grid[i]
        rel = np.abs(mod - ref) / ref
        worst = []
        for part in (rel, rel[1:]):  # every case, the damped ones
            j, m = np.unravel_index(np.argmax(part), part.shape)
            j += len(rel) - len(part)
            worst.append((rel[j, m], f"{first.cases[j]}, {first.meshes[m]}", mod[j, m], ref[j, m]))
        measure = np.abs((mod[0] - mod) - (ref[0] - ref))
        out[n] = (*worst, measure.max())
    return first.torques[i], out


@single_blas
def grid_only(box, speeds=None) -> float:
    """Wall time of the study without the peak refinement (the grid solutions alone) (s)."""
    start = time.perf_counter()
    speeds = ARTICLE_SPEEDS if speeds is None else speeds
    for torque in np.arange(40.0, 321.0, 40.0):
        lin = linearize(box, OperatingPoint(speeds[0], torque))
        sources = mesh_sources(lin, 2)
        max_f = max(s.factor for s in sources) * np.max(speeds) / (2 * math.pi)
        solver = ModalSolver(lin, None, max_f, speed=float(np.max(speeds)))
        for spec in article_cases().values():
            response_of(lin, speeds, sources, spec, solver=solver, bearings=False)
    return time.perf_counter() - start


def grid_independence(box, torque: float) -> dict:
    """Resolved damped maxima and reductions on 200, 201 and 400 speeds: largest relative change
    against 200, and the grid maxima's largest ratio between the grids."""
    studies = [dm.damping_study(box, torques=[torque],
                                speeds=np.linspace(100, 10_000, n) * math.pi / 30)
               for n in (200, 201, 400)]
    ref = studies[0]
    out = dict(maximum=0.0, measure=0.0, grid_ratio=1.0, baseline=0.0)
    for other in studies[1:]:
        out["maximum"] = max(out["maximum"], float(np.max(np.abs(
            other.maximum[:, 1:] / ref.maximum[:, 1:] - 1))))
        for case in ref.cases[1:]:
            a, b = ref.measure(case), other.measure(case)
            out["measure"] = max(out["measure"], float(np.max(np.abs(b - a) / np.abs(a))))
        out["baseline"] = max(out["baseline"], float(np.max(np.abs(other.baseline - ref.baseline))))
    grids = np.array([s.maximum_grid[:, 1:] for s in studies])
    out["grid_ratio"] = float(np.max(grids.max(axis=0) / grids.min(axis=0)))
    out["grid_undamped"] = [float(s.maximum_grid[0, 0, 0]) for s in studies]
    return out


@single_blas
def resolved_against_direct(box, study, span: float = 1e-3, points: int = 21) -> tuple:
    """Nominal torque: each damped case's resolved maxima against direct solves around the
    resolved peak speed: ``points`` speeds within +-span (relative), then refined with direct
    solves to 1e-4 (largest relative difference of the dynamic part, and where)."""
    cases = article_cases()
    i = int(np.argmax(study.torques))
    lin = linearize(box, OperatingPoint(study.speeds[0], float(study.torques[i])))
    sources = mesh_sources(lin, 2)
    worst = (0.0, "")
    for j, name in enumerate(study.cases[1:], start=1):
        for m, mesh in enumerate(study.meshes):

            def direct(speeds, name=name, mesh=mesh):
                r = response_of(lin, np.asarray(speeds), sources, cases[name], method="direct",
                                bearings=False)
                return r.dynamic_factor[mesh][None]
            fine = np.linspace(1 - span, 1 + span, points) * study.peak_speed[i, j, m]
            ref = refine_maxima(direct, fine, direct(fine), np.ones(1), tolerance=1e-4).maximum[0]
            rel = abs(study.maximum[i, j, m] - ref) / (ref - 1)
            if rel >= worst[0]:
                worst = (rel, f"{name}, {mesh}: {study.maximum[i, j, m]:.4f} resolved vs "
                              f"{ref:.4f} direct")
    return worst


def unpruned(box, study) -> float:
    """Nominal torque: resolved maxima with every critical speed as a seed (no pruning),
    largest relative difference to the study's (dynamic part)."""
    share = harmonic.SEED_SHARE
    harmonic.SEED_SHARE = 0.0
    try:
        full = dm.damping_study(box, torques=[float(np.max(study.torques))])
    finally:
        harmonic.SEED_SHARE = share
    i = int(np.argmax(study.torques))
    a, b = study.maximum[i, 1:], full.maximum[0, 1:]
    return float(np.max(np.abs(a - b) / (b - 1)))


def _fmt(entry) -> str:
    value, where, mod, ref = entry
    return f"{value:.1e} ({where}: {mod:.4f} modal vs {ref:.4f} direct)"


def timed(work) -> tuple[float, float]:
    """Wall and CPU time of work() (s); the CPU time of this single-threaded process is what a
    machine shared with other jobs leaves least disturbed."""
    wall, cpu = time.perf_counter(), time.process_time()
    work()
    return time.perf_counter() - wall, time.process_time() - cpu


def refine_cost(box, repeats: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Wall and CPU time (s) of the study and of the grid solutions alone, measured alternately
    ``repeats`` times in this run (after the first study, which warmed the caches): the best
    of each, (study, grid) rows of (wall, cpu)."""
    study, grid = [], []
    for _ in range(repeats):
        grid.append(timed(lambda: grid_only(box)))
        study.append(timed(lambda: dm.damping_study(box)))
    return np.min(study, axis=0), np.min(grid, axis=0)


def refine_report(box, study) -> None:
    """Cost, grid independence and accuracy of the resolved maxima (issue 15)."""
    (wall, cpu), (plain_wall, plain_cpu) = refine_cost(box)
    print(f"  peak refinement: {int(study.evaluations.sum())} extra speeds on top of the "
          f"{len(study.torques) * len(study.cases) * len(study.speeds)} grid speeds; study "
          f"{wall:.1f} s wall / {cpu:.1f} s CPU against {plain_wall:.1f} s / {plain_cpu:.1f} s "
          f"without refinement (best of 2 each, alternated in this run): x{wall / plain_wall:.2f}"
          f" wall, x{cpu / plain_cpu:.2f} CPU  [target: full study < 15 s]", flush=True)
    g = grid_independence(box, float(np.max(study.torques)))
    print(f"  grids of 200 / 201 / 400 speeds at {np.max(study.torques):g} N m: resolved damped "
          f"maxima change by {g['maximum']:.1e} at most, Table 6 reductions by "
          f"{g['measure']:.1e} (target < 5e-3), undamped baseline by {g['baseline']:.1e}; the "
          f"grid maxima alone moved by up to x{g['grid_ratio']:.2f} (undamped G1-G2 on the "
          f"grids: {', '.join(f'{v:.3f}' for v in g['grid_undamped'])})", flush=True)
    worst = resolved_against_direct(box, study)
    print(f"  resolved maxima vs direct solves around each peak (21 speeds within +-0.1 %, "
          f"refined to 1e-4; nominal torque, damped cases): largest relative difference of "
          f"the dynamic part "
          f"{worst[0]:.1e} ({worst[1]})", flush=True)
    print(f"  resolved maxima with every critical speed as a seed (no pruning): largest "
          f"relative difference {unpruned(box, study):.1e}", flush=True)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true",
                        help="compare every torque and speed (not the sample)")
    parser.add_argument("--modes", type=int, nargs="+", default=[0],
                        help="mode counts of the modal solution (0: the default rule)")
    parser.add_argument("--models", nargs="+", choices=MODELS, default=list(MODELS),
                        help="gearboxes to run")
    args = parser.parse_args(argv)
    for example in args.models:
        box = getattr(dm.examples, example)()
        studies = {}
        for n in args.modes:
            n_modes = n or None
            study = studies[n_modes] = dm.damping_study(box, n_modes=n_modes)
            n_solves = (len(study.torques) * len(study.cases) * len(study.speeds) * 2
                        * len(study.meshes))
            label = f", {n} modes" if n else ""
            print(f"EV damping study, {example}(){label}: {len(study.torques)} torques x "
                  f"{len(study.cases)} cases x {len(study.speeds)} speeds x 2 harmonics x "
                  f"{len(study.meshes)} meshes ({n_solves} harmonic solutions): "
                  f"{study.seconds:.1f} s  [target < 30 s]", flush=True)
        refine_report(box, study)
        torques = list(study.torques) if args.full else sample_torques(study.torques)
        step = 1 if args.full else SPEED_STEP
        r = compare(box, studies, torques, step)
        naive = r["per_solve"] * n_solves
        speedup = ", ".join(f"{naive / s.seconds:.0f}x" + (f" ({n} modes)" if n else "")
                            for n, s in studies.items())
        print(f"  direct solves: {r['per_solve'] * 1e3:.2f} ms each -> {naive:.0f} s for the "
              f"study; speed-up {speedup} (linearization, transmission error and eigen-solve "
              f"per torque are in both)")
        print(f"  modal vs direct on {', '.join(f'{t:g}' for t in torques)} N m x "
              f"{', '.join(CASES)} x {r['n_speeds']} speeds "
              f"({f'every {step}th' if step > 1 else 'all'}) x 2 harmonics:")
        for n, w in r["worst"].items():
            print(f"   {n or r['default_modes']} modes{'' if n else ' (default rule)'} + "
                  f"{ENRICHMENT} Ritz vectors per speed coupling:")
            print(f"    dynamic factor, largest relative difference {_fmt(w['rel'])}")
            print(f"    dynamic factor, largest absolute difference {_fmt(w['abs'])}")
            print(f"    maximum over speed per torque, mesh and case (Table 6's quantity): "
                  f"largest relative difference {_fmt(w['max'])}; damped cases "
                  f"{_fmt(w['max damped'])}", flush=True)
        nominal, rows = table6(box, studies)
        for n, entry in rows.items():
            print(f"  Table 6 ({nominal:g} N m, all {len(study.cases)} cases, all "
                  f"{len(study.speeds)} speeds), {n or r['default_modes']} modes: maximum "
                  f"dynamic factor, largest relative difference {_fmt(entry[0])}; damped "
                  f"cases {_fmt(entry[1])}; damping measure, largest absolute difference "
                  f"{entry[2]:.1e}", flush=True)


if __name__ == "__main__":
    main()
