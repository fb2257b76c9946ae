"""``drivetrain-mbs run transient``: a time-domain run, optionally against another coupling."""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ..analyses import compare, simulate
from ..analyses.simulate import default_options
from ..choices import HousingCoupling, RunStart, SeriesCoupling, values
from ..signal_names import SignalName, of_kind, parse_signal
from .shared import RPM, prepare, save_figure

if TYPE_CHECKING:
    import argparse

COUPLING_CHOICES = values(HousingCoupling)
"""Housing couplings offered on the command line."""


def add_transient_arguments(p: argparse.ArgumentParser) -> None:
    """Options of ``run transient``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The sub-command parser.
    """
    p.add_argument("--housing", choices=COUPLING_CHOICES, default=None,
                   help="housing coupling (default the model's)")
    p.add_argument("--compare", choices=COUPLING_CHOICES, default=None, metavar="BASELINE",
                   help="also run this coupling first and tabulate the changes from it to "
                        "--housing (the housing-coupling paper's Tables 5-7 style)")
    p.add_argument("--duration", type=float, default=0.2, help="simulated time in s")
    p.add_argument("--step", type=float, default=None,
                   help="time step in s (default chosen from the mesh harmonics and --band)")
    p.add_argument("--band", type=float, default=None,
                   help="highest output frequency in Hz the step must resolve")
    p.add_argument("--check-step", action="store_true",
                   help="rerun the first 0.02 s at half the step and report the change of "
                        "the acceleration RMS")
    p.add_argument("--discard", default="0.1",
                   help="start-up time removed, in s, or 'auto' (detected steady state)")
    p.add_argument("--start", choices=values(RunStart), default="static",
                   help="initial state: the static equilibrium at t = 0, or the linear steady "
                        "state shortly before --discard (the start-up is not simulated)")
    p.add_argument("--ramp-to", type=float, default=None, help="run-up end speed in rpm")
    p.add_argument("--modes", type=int, default=None, help="housing modes kept (flexible)")
    p.add_argument("--series", choices=values(SeriesCoupling), default="coupled",
                   help="series coupling: static housing with bore coupling, or each bore alone")
    p.add_argument("--compare-series", choices=values(SeriesCoupling), default=None,
                   help="series coupling of the baseline (default --series): with --housing "
                        "series --compare series, compares the two series couplings")
    p.add_argument("--save-runs", action="store_true",
                   help="also write the runs (npz + JSON, TimeResponse.load) under --out")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run_transient(args: argparse.Namespace) -> int:
    """Run ``run transient``: summary table, files and figures under ``--out``.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Returns
    -------
    int
        Exit status.
    """
    import dataclasses

    box, op = prepare(args)
    discard = args.discard if args.discard == "auto" else float(args.discard)
    try:
        plan = _plan(args, box.housing)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    runs = {}
    for label, housing, series in plan:
        options = dataclasses.replace(default_options(op), housing=housing,
                                      housing_modes=args.modes if housing == "flexible" else None,
                                      housing_series=series)
        step = "auto" if args.step is None else f"{args.step:g} s"
        print(f"{label} housing: {args.duration:g} s, step {step}", flush=True)
        runs[label] = simulate(box, op, duration=args.duration, step=args.step,
                               discard=discard, options=options,
                               progress=False if args.quiet else None,
                               ramp_to=None if args.ramp_to is None else args.ramp_to * RPM,
                               band=args.band, check_step=args.check_step, start=args.start)
        print(f"  {runs[label].info['seconds_per_step'] * 1e6:.0f} us per step")
        print("  " + runs[label].describe().replace("\n", "\n  "))
    first = next(iter(runs.values()))
    names = [n for n in _headline_signals(runs[list(runs)[-1]]) if n in first.signals]
    if len(runs) == 1:
        print(first.summary())
    else:
        table = compare(*runs.values(), labels=tuple(runs), signals=names)
        print(table.table())
    if args.out is not None:
        _write_outputs(args.out, runs, names, save_figure, args.save_runs)
        if args.ramp_to is not None:
            _write_waterfalls(args.out, runs, names, save_figure)
    return 0


def _plan(args, model_housing: str) -> list[tuple[str, str, str]]:
    """(label, coupling, series variant) of the runs: the baseline first, then --housing."""
    target = (args.housing or model_housing, args.series)
    runs = [target]
    if args.compare:
        runs.insert(0, (args.compare, args.compare_series or args.series))
        if runs[0] == runs[1] or (runs[0][0] == runs[1][0] != "series"):
            raise ValueError(f"--compare {args.compare} is the same run as --housing "
                             f"{target[0]}: compare another coupling (or, for two series "
                             "couplings, set --compare-series)")
    both_series = len(runs) == 2 and runs[0][0] == runs[1][0] == "series"
    return [(f"{h} ({s})" if both_series else h, h, s) for h, s in runs]


def _tag(label: str) -> str:
    """A run label as a file-name part: ``"series (per_bore)"`` -> ``"series_per_bore"``."""
    return re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_")


def _write_waterfalls(out: Path, runs: dict, names, save) -> None:
    """Run-ups: order waterfalls of the mesh forces (mesh orders drawn) per run."""
    for label, run in runs.items():
        start = run.info["input_speed_start"]
        for name in of_kind(names, "mesh"):
            mesh = SignalName.parse(name).component
            orders = [(f"{mesh} x{h}", h * run.info["mesh_frequencies"][mesh] / start)
                      for h in (1, 2)]
            save(run.waterfall(name).plot(orders=orders, unit=run.units.get(name, "")),
                 out / f"waterfall_{_tag(label)}_{mesh}.png")


def _headline_signals(run) -> list[str]:
    """Signals of the comparison: bending, torsion, mesh and bearing forces, housing points."""
    return [name for name in run.signals if _headline(parse_signal(name))]


def _headline(name: SignalName | None) -> bool:
    """Whether a signal is one of the comparison's headline signals."""
    if name is None:
        return False
    return (name.kind == "gear" and name.axis is None) or name.kind == "mesh" or (
        name.kind == "bearing" and name.quantity == "force" and name.axis == "radial") or (
        name.kind == "housing" and name.axis is None)


def _write_computation(out: Path, runs: dict) -> None:
    """``computation.md``: how each run was computed (`TimeResponse.describe`), with its
    step-convergence table if estimated."""
    parts = []
    for label, run in runs.items():
        check = run.step_convergence()
        table = "" if check is None else "\n\n```\n" + check.summary() + "\n```"
        items = "\n".join(f"- {line}" for line in run.describe().splitlines())
        parts.append(f"## {label}\n\n{items}{table}\n")
    out.mkdir(parents=True, exist_ok=True)
    target = out / "computation.md"
    temporary = target.with_suffix(".md.tmp")
    temporary.write_text("# How the runs were computed\n\n" + "\n".join(parts), encoding="utf-8")
    temporary.replace(target)
    print(f"wrote {target}")


def _write_outputs(out: Path, runs: dict, names, save, save_runs: bool) -> None:
    _write_computation(out, runs)
    for label, run in runs.items() if save_runs else ():
        name = f"transient_{_tag(label)}"
        run.save(out / name)
        print(f"wrote {out / name}.npz/.json")
    first = next(iter(runs.values()))
    meshes = of_kind(names, "mesh")
    if len(runs) == 1:
        save(first.plot(meshes), out / "mesh_forces.png")
        save(first.plot(meshes, spectrum=True), out / "mesh_force_spectra.png")
        return
    table = compare(*runs.values(), labels=tuple(runs), signals=names)
    table.to_csv(out / "comparison.csv")
    (out / "comparison.md").write_text(table.to_markdown(), encoding="utf-8")
    print(f"wrote {out / 'comparison.md'}")
    groups = {"bending": of_kind(names, "gear", "bending_acceleration"),
              "torsion": of_kind(names, "gear", "speed_fluctuation"),
              "bearings": of_kind(names, "bearing", "force", "radial")[:4], "meshes": meshes}
    for group, signals in groups.items():
        if signals:
            save(table.plot_spectra(signals), out / f"spectra_{group}.png")
