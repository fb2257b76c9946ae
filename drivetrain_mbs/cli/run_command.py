"""``drivetrain-mbs run <analysis>``: analyses from the command line."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drivetrain_base.text_table import table
from ..analyses import DampingSpec, campbell, damping_study, forced_response, modal, static
from .erp_command import add_erp_arguments, run_erp
from .shared import RPM, prepare, save_figure, speed_range, write_csv
from .transient_command import add_transient_arguments, run_transient

if TYPE_CHECKING:
    import argparse


def add_run_parser(sub: argparse._SubParsersAction) -> None:
    """Register the ``run`` sub-command and its analyses.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The top-level sub-parsers.
    """
    run = sub.add_parser("run", help="run an analysis on a model")
    analyses = run.add_subparsers(dest="analysis", required=True)
    for name, helptext, func in (("static", "static load: bearing loads, mesh forces", _static),
                                 ("modal", "eigenfrequencies and critical speeds", _modal),
                                 ("campbell", "Campbell diagram over a speed range", _campbell),
                                 ("forced-response", "dynamic factor and bearing forces vs speed",
                                  _forced),
                                 ("damping-study", "every damping source over torques and speeds",
                                  _study),
                                 ("transient", "time-domain run; housing couplings compared",
                                  _transient),
                                 ("erp", "housing noise (ERP), damped and undamped", _erp)):
        p = analyses.add_parser(name, help=helptext)
        p.add_argument("model", nargs="?", default=None,
                       help="model file (TOML) or example name; default ev_two_stage")
        p.add_argument("--speed", type=float, default=None, help="input speed (rpm)")
        p.add_argument("--torque", type=float, default=None, help="input torque (N m)")
        p.add_argument("--out", type=Path, default=None,
                       help="folder for tables (CSV) and figures (PNG)")
        if name in ("campbell", "forced-response", "damping-study", "erp"):
            p.add_argument("--range", nargs=3, type=float, default=(100.0, 10_000.0, 200),
                           metavar=("START", "STOP", "N"), help="speed range in rpm")
        if name == "forced-response":
            p.add_argument("--undamped", action="store_true", help="no damping at all")
        if name == "damping-study":
            p.add_argument("--torques", nargs="+", type=float, default=None,
                           help="input torques in N m (default 40 to 320 in steps of 40)")
        if name == "erp":
            add_erp_arguments(p)
        if name == "transient":
            add_transient_arguments(p)
        if name == "modal":
            p.add_argument("--max-frequency", type=float, default=10_000.0, help="Hz")
        p.set_defaults(func=func)


def _static(args) -> int:
    box, op = prepare(args)
    result = static(box, op)
    rows = [[n, f"{b.radial:.1f}", f"{b.axial:.1f}", f"{b.tilting:.2f}"]
            for n, b in result.bearings.items()]
    print(table(["bearing", "radial N", "axial N", "tilting N m"], rows))
    mesh_rows = [[n, f"{m.force:.1f}", f"{m.nominal_force:.1f}", f"{m.deflection * 1e6:.2f}",
                  f"{m.misalignment * 1e6:.2f}"] for n, m in result.meshes.items()]
    print()
    print(table(["mesh", "force N", "nominal N", "deflection um", "misalignment um"], mesh_rows))
    if args.out is not None:
        write_csv(args.out / "bearing_loads.csv", ["bearing", "radial_N", "axial_N", "tilting_Nm"], rows)
        write_csv(args.out / "mesh_loads.csv",
                   ["mesh", "force_N", "nominal_N", "deflection_um", "misalignment_um"], mesh_rows)
        save_figure(result.plot(), args.out / "deflection.png")
    return 0


def _modal(args) -> int:
    box, op = prepare(args)
    result = modal(box, op, max_frequency=args.max_frequency)
    print(result.table())
    if args.out is not None:
        speeds = (result.critical_speeds() / RPM if box.meshes
                  else np.full(len(result.frequencies), np.nan))
        rows = [[i + 1, f"{f:.3f}", f"{n:.2f}", lab] for i, (f, n, lab) in
                enumerate(zip(result.frequencies, speeds, result.labels))]
        write_csv(args.out / "modes.csv", ["mode", "frequency_Hz", "critical_speed_rpm", "label"], rows)
        for i in range(min(6, len(result.frequencies))):
            save_figure(result.plot_mode(i), args.out / f"mode_{i + 1:02d}.png")
    return 0


def _campbell(args) -> int:
    box, op = prepare(args)
    result = campbell(box, speeds=speed_range(args), torque=op.input_torque if op else None)
    rows = [[c.order, c.mode + 1, f"{c.speed / RPM:.1f}", f"{c.frequency:.1f}"]
            for c in result.crossings]
    print(table(["order", "branch", "speed rpm", "frequency Hz"], rows))
    if args.out is not None:
        write_csv(args.out / "campbell_crossings.csv",
                   ["order", "branch", "speed_rpm", "frequency_Hz"], rows)
        save_figure(result.plot(), args.out / "campbell.png")
    return 0


def _forced(args) -> int:
    box, op = prepare(args)
    result = forced_response(box, torque=op.input_torque if op else None, speeds=speed_range(args),
                             damping=DampingSpec.none() if args.undamped else DampingSpec())
    print(result.describe())
    for mesh in result.mesh_force:
        rows = [[f"{p.speed / RPM:.1f}", f"{p.value:.4g}", f"{p.grid_value:.3f}", p.source,
                 f"{p.frequency:.1f}", f"{p.mode_frequency:.1f}", p.label]
                for p in result.resolved_peaks(mesh)]
        print(f"Dynamic factor peaks of {mesh} (resolved max {result.maximum[mesh]:.4g}, "
              f"grid max {result.maximum_grid[mesh]:.3f})")
        print(table(["speed rpm", "DF", "DF on grid", "source", "f Hz", "mode Hz", "mode"], rows))
        print()
    print(_source_table(result))
    print()
    if args.out is not None:
        header = ["speed_rpm"] + [f"DF_{m}" for m in result.mesh_force] + [
            f"p2p_{b}_N" for b in result.bearing_force_p2p]
        cols = [result.speeds / RPM] + list(result.dynamic_factor.values()) + list(
            result.bearing_force_p2p.values())
        write_csv(args.out / "forced_response.csv", header,
                   [[f"{v:.6g}" for v in row] for row in zip(*cols)])
        save_figure(result.plot(), args.out / "dynamic_factor.png")
        save_figure(result.plot_bearings(), args.out / "bearing_p2p.png")
    return 0


def _source_table(result) -> str:
    """Largest dynamic mesh force of every source over the sweep, and its order (-)."""
    rows = [[s.name, f"{s.factor:.4g}"] + [f"{np.abs(f[:, j]).max():.4g}"
                                          for f in result.mesh_force.values()]
            for j, s in enumerate(result.sources)]
    return "Largest dynamic mesh force per source (N)\n" + table(
        ["source", "order"] + list(result.mesh_force), rows)


def _erp(args) -> int:
    return run_erp(args)


def _transient(args) -> int:
    return run_transient(args)


def _study(args) -> int:
    box, op = prepare(args)
    done = (lambda i, n: print(f"  torque {i}/{n} done", flush=True))
    study = damping_study(box, torques=args.torques, speeds=speed_range(args), progress=done)
    nominal = op.input_torque if op else None
    print(study.to_markdown(nominal))
    print(f"{len(study.torques)} torques x {len(study.cases)} cases x {len(study.speeds)} speeds "
          f"in {study.seconds:.1f} s")
    if args.out is not None:
        study.to_csv(args.out / "damping_table.csv", nominal)
        (args.out / "damping_table.md").write_text(study.to_markdown(nominal), encoding="utf-8")
        print(f"wrote {args.out / 'damping_table.md'}")
        for group in ("shaft", "mesh", "bearing"):
            save_figure(study.plot_measure(group), args.out / f"damping_measure_{group}.png")
            save_figure(study.plot_cases(nominal or study.torques[-1], group),
                  args.out / f"dynamic_factor_{group}.png")
        save_figure(study.plot_cases(nominal or study.torques[-1], "combined"),
              args.out / "dynamic_factor_combined.png")
    return 0
