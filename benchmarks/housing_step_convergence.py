"""Step convergence of the housing-coupling study (docs/housing_coupling.md).

Run: python benchmarks/housing_step_convergence.py [--steps auto | 2e-5 1e-5 5e-6] [--csv out.csv]
Runs vehicle_3axis as the study's tables were made (``drivetrain-mbs run transient
vehicle_3axis --housing ... --duration 0.3 --discard 0.15``: the model's operating point,
the CLI's build options, all housing modes) at each step: rigid, coupled series, flexible,
per-bore series and the flexible housing on the doc's elastic mounts (2e6 N/m, 300 N s/m
per foot axis). Prints, for every signal of the study's comparison tables (bending
accelerations, speed fluctuations, dynamic mesh forces, radial bearing forces, housing
points), the change of RMS and maximum from each step to the next, the largest per signal
group, the study's effects (flexible against rigid, housing points against series;
per-bore series and mounted against flexible) at each step, and the lines at the engine
order and the two mesh frequencies (least-squares harmonics). ``--steps auto`` (the
default) runs the step `simulate` chooses (``step=None``) and half of it, and prints the
choice and the errors of the auto step against half of it.
"""

import argparse
import csv
import dataclasses
import os
import time
import warnings

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import drivetrain_mbs as dm  # noqa: E402
from drivetrain_mbs.analyses.time_step import choose_step  # noqa: E402
from drivetrain_mbs.analyses.simulate import default_options  # noqa: E402
from drivetrain_mbs.exudyn_model import build  # noqa: E402
from drivetrain_mbs.cli.transient_command import _headline_signals  # noqa: E402  (the CLI's table rows)

warnings.simplefilter("ignore", DeprecationWarning)
MOUNTS = dm.HousingMounts(dm.Mount(2e6, damping=300.0))
"""The doc's elastic mounts (as in benchmarks/housing_transient.py)."""
CASES = {"rigid": ("rigid", "coupled", False), "series": ("series", "coupled", False),
         "flexible": ("flexible", "coupled", False), "per_bore": ("series", "per_bore", False),
         "mounted": ("flexible", "coupled", True)}
"""Case -> (coupling, series coupling, on mounts)."""
EFFECTS = (("rigid", "flexible"), ("series", "flexible"), ("flexible", "per_bore"),
           ("flexible", "mounted"))
"""(baseline, case) pairs of the study; a pair is skipped for signals the baseline lacks."""
GROUPS = ("bending acceleration", "speed fluctuation", "dynamic mesh force",
          "radial bearing force", "housing point")


def group_of(name: str) -> str:
    """Signal group of a comparison-table row."""
    if name.startswith("housing:"):
        return "housing point"
    if name.endswith(".bending_acceleration"):
        return "bending acceleration"
    if name.endswith(".speed_fluctuation"):
        return "speed fluctuation"
    if name.endswith(".radial"):
        return "radial bearing force"
    return "dynamic mesh force"


def run(box, case: str, step: float, duration: float, discard: float):
    """One run of a case as ``run transient`` builds it, and its wall time (s)."""
    housing, series, mounted = CASES[case]
    if mounted:
        box = dataclasses.replace(box, housing_mounts=MOUNTS)
    options = dataclasses.replace(default_options(box.operating), housing=housing,
                                  housing_modes=None, housing_series=series)
    start = time.perf_counter()
    result = dm.simulate(box, duration=duration, step=step, discard=discard,
                         options=options, progress=False)
    return result, time.perf_counter() - start


def auto_step(box, duration: float):
    """The step `simulate` chooses for the study's runs (one content: the mesh harmonics)."""
    model = build(box, box.operating, default_options(box.operating))
    return choose_step(model, None, max_step=duration / 100)


def parse_steps(tokens, box, duration: float) -> list[float]:
    """Steps in s, coarsest first; ``auto`` is the automatic step and half of it."""
    if tokens == ["auto"]:
        choice = auto_step(box, duration)
        print("auto " + choice.describe(), flush=True)
        return [choice.step, choice.step / 2]
    return [float(t) for t in tokens]


def change(a: float, b: float) -> float:
    """Percent change from a to b."""
    return 100.0 * (b - a) / a


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", nargs="+", default=["auto"],
                        help="time steps in s, coarsest first, or 'auto' (the automatic step "
                             "and half of it)")
    parser.add_argument("--duration", type=float, default=0.3, help="simulated time in s")
    parser.add_argument("--discard", type=float, default=0.15, help="start-up removed in s")
    parser.add_argument("--cases", nargs="+", choices=tuple(CASES), default=list(CASES))
    parser.add_argument("--csv", default=None, help="write the per-signal values here")
    args = parser.parse_args()
    box, cases = dm.examples.vehicle_3axis(), args.cases
    steps = parse_steps(args.steps, box, args.duration)
    runs = {}
    for step in steps:
        for case in cases:
            auto = args.steps == ["auto"] and step == steps[0]
            runs[case, step], seconds = run(box, case, None if auto else step, args.duration,
                                            args.discard)
            print(f"{case:8s} step {step:.3g} s ({runs[case, step].info['step_source']}): "
                  f"{seconds:6.1f} s wall "
                  f"({runs[case, step].info['seconds_per_step'] * 1e6:.0f} us per step)",
                  flush=True)
    pairs = list(zip(steps[:-1], steps[1:]))
    effects = [(a, b) for a, b in EFFECTS if a in cases and b in cases]
    names = _headline_signals(runs[cases[-1], steps[0]])
    names += [n for c in cases for n in _headline_signals(runs[c, steps[0]]) if n not in names]
    value = {(c, s, n, stat): getattr(runs[c, s], stat)(n) for c in cases for s in steps
             for n in names if n in runs[c, s].signals for stat in ("rms", "max")}

    def step_change(c, n, stat, a, b):
        return change(value[c, a, n, stat], value[c, b, n, stat])

    def effect(base, c, n, stat, s):
        return change(value[base, s, n, stat], value[c, s, n, stat])

    print("\nChange from each step to the next (%):")
    heads = [f"{c[:8]} {b:.3g}" for c in cases for _, b in pairs]
    print(f"{'signal':36s} {'stat':4s} " + " ".join(f"{h:>14s}" for h in heads))
    for n in names:
        for stat in ("rms", "max"):
            cells = [f"{step_change(c, n, stat, a, b):+14.2f}" if (c, a, n, stat) in value
                     else " " * 14 for c in cases for a, b in pairs]
            print(f"{n:36s} {stat:4s} " + " ".join(cells))

    if args.steps == ["auto"]:
        chosen = {runs[c, steps[0]].info["step"] for c in cases}
        print(f"\nauto step of every case: {', '.join(f'{h:.4g} s' for h in chosen)}; the "
              "changes below are its errors against half of it (Richardson: the auto step's "
              "own error is about 4/3 of the change)")
    print("\nLargest |change| per signal group, all cases (%):")
    for group in GROUPS:
        for stat in ("rms", "max"):
            tops = []
            for a, b in pairs:
                found = [(abs(step_change(c, n, stat, a, b)), n, c) for c in cases for n in names
                         if group_of(n) == group and (c, a, n, stat) in value]
                if found:
                    top = max(found)
                    tops.append(f"{a:.3g}->{b:.3g}: {top[0]:5.2f} ({top[1]}, {top[2]})")
            if tops:
                print(f"  {group:22s} {stat}: " + "; ".join(tops))

    print("\nEffects at each step (% change from the baseline):")
    heads = [f"{c[:5]}/{base[:5]} {s:.3g}" for base, c in effects for s in steps]
    print(f"{'signal':36s} {'stat':4s} " + " ".join(f"{h:>18s}" for h in heads))
    for n in names:
        for stat in ("rms", "max"):
            cells = [f"{effect(base, c, n, stat, s):+18.1f}"
                     if (base, s, n, stat) in value and (c, s, n, stat) in value else " " * 18
                     for base, c in effects for s in steps]
            print(f"{n:36s} {stat:4s} " + " ".join(cells))

    print("\nLines (least-squares harmonic amplitude at each step; change per step, %):")
    freqs = {"200 Hz": 200.0}
    freqs.update({f"{m} mesh": f for m, f in runs[cases[0], steps[0]].info["mesh_frequencies"]
                  .items()})
    for n in [n for n in names if group_of(n) in ("bending acceleration", "dynamic mesh force")]:
        for label, f in freqs.items():
            cells = []
            for c in [c for c in ("rigid", "flexible") if c in cases]:
                amp = [abs(runs[c, s].harmonic(n, f)) for s in steps]
                cells.append(f"{c} " + " ".join(f"{v:.4g}" for v in amp) + " ("
                             + " ".join(f"{change(x, y):+.1f}" for x, y in zip(amp, amp[1:]))
                             + ")")
            print(f"  {n:26s} {label:12s} " + "; ".join(cells))

    if args.csv:
        with open(args.csv, "w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(["case", "step_s", "signal", "stat", "value"])
            writer.writerows([c, s, n, stat, v] for (c, s, n, stat), v in value.items())
        print(f"wrote {args.csv}")


if __name__ == "__main__":
    main()
