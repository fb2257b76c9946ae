"""Speed and accuracy of the EV damping study: 8 torques x 12 cases x 200 speeds x 2 harmonics.

Run: python benchmarks/damping_study.py            (about 2 min)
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
  maxima, and the damping measures' absolute difference).
"""

from __future__ import annotations

import argparse
import math
import time
import warnings

import numpy as np

import drivetrain_mbs as dm
from drivetrain_mbs._threads import single_blas
from drivetrain_mbs.analyses.damping_study import article_cases
from drivetrain_mbs.analyses.harmonic import response_of
from drivetrain_mbs.analyses.harmonic_solver import ENRICHMENT, ModalSolver, mesh_sources
from drivetrain_mbs.analyses.linearization import linearize
from drivetrain_mbs.components.excitation import OperatingPoint

warnings.simplefilter("ignore", DeprecationWarning)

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
    """Table 6 (nominal torque, every case and speed): each study's maxima against direct solves.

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
        mod = study.maximum[i]
        rel = np.abs(mod - ref) / ref
        worst = []
        for part in (rel, rel[1:]):  # every case, the damped ones
            j, m = np.unravel_index(np.argmax(part), part.shape)
            j += len(rel) - len(part)
            worst.append((rel[j, m], f"{first.cases[j]}, {first.meshes[m]}", mod[j, m], ref[j, m]))
        measure = np.abs((mod[0] - mod) - (ref[0] - ref))
        out[n] = (*worst, measure.max())
    return first.torques[i], out


def _fmt(entry) -> str:
    value, where, mod, ref = entry
    return f"{value:.1e} ({where}: {mod:.4f} modal vs {ref:.4f} direct)"


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true",
                        help="compare every torque and speed (not the sample)")
    parser.add_argument("--modes", type=int, nargs="+", default=[0],
                        help="mode counts of the modal solution (0: the default rule)")
    args = parser.parse_args(argv)
    for example in MODELS:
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
