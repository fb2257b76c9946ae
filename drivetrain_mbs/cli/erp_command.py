"""``drivetrain-mbs run erp``: housing noise, damped against undamped, both domains."""

from __future__ import annotations

from typing import TYPE_CHECKING

from drivetrain_base.text_table import table
from ..analyses import (DampingSpec, Region, erp_db, erp_history, erp_spectrum, forced_response,
                        simulate)
from ..analyses.simulate import default_options
from ..components.excitation import OperatingPoint
from ..exudyn_model import BuildOptions
from ..plotting.erp_plots import plot_erp_fields
from .shared import RPM, prepare, save_figure, speed_range, write_csv

if TYPE_CHECKING:
    import argparse


def add_erp_arguments(p: argparse.ArgumentParser) -> None:
    """Options of ``run erp``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The sub-command parser.
    """
    p.add_argument("--at", type=float, default=None,
                   help="speed of the contour pictures (and --time) in rpm "
                        "(default: the damped resolved ERP peak)")
    p.add_argument("--harmonics", type=int, default=2, help="mesh harmonics")
    p.add_argument("--near", nargs="+", default=None, metavar="BEARING",
                   help="only the surface near these bearings (with --radius)")
    p.add_argument("--radius", type=float, default=0.08, help="radius of --near in m")
    p.add_argument("--modes", type=int, default=None, help="housing modes that radiate")
    p.add_argument("--time", action="store_true",
                   help="also a time-domain run at the contour speed: ERP(t), contour at T_max")
    p.add_argument("--duration", type=float, default=0.08, help="time-domain run in s")
    p.add_argument("--step", type=float, default=None,
                   help="time step in s (default chosen from the mesh harmonics)")


def run_erp(args: argparse.Namespace) -> int:
    """Run ``run erp``: ERP against speed (damped and undamped), its maxima, contours, files.

    The maxima are printed on the grid and resolved between the grid speeds
    (`ErpSpectrum.maximum`; undamped: unbounded). Without ``--at`` the contours
    (and ``--time``) are at the damped case's resolved peak: the undamped peaks are
    unbounded, so only the damped one is a speed that does not depend on the grid.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Returns
    -------
    int
        Exit status.
    """
    box, op = prepare(args)
    options = BuildOptions(housing="flexible")
    region = None if args.near is None else Region.near_bearings(box, args.near, args.radius)
    torque = op.input_torque if op else None
    responses, cases = {}, {}
    for label, damping in (("damped", DampingSpec()), ("undamped", DampingSpec.none())):
        print(f"{label}: forced response with the flexible housing", flush=True)
        responses[label] = forced_response(box, torque=torque, speeds=speed_range(args),
                                           harmonics=args.harmonics, damping=damping,
                                           options=options, resolve=False)
        cases[label] = erp_spectrum(responses[label], region=region, modes=args.modes,
                                    label=label)
    damped, undamped = cases["damped"], cases["undamped"]
    rows = [[f"{s / RPM:.0f}", f"{d:.2f}", f"{u:.2f}"]
            for s, d, u in zip(damped.speeds, damped.db(), undamped.db())]
    print(table(["speed rpm", "ERP damped dB", "ERP undamped dB"], rows[:: max(len(rows) // 20, 1)]))
    maxima = [_maximum_row(spectrum) for spectrum in (damped, undamped)]
    print(table(MAXIMA_HEADER, maxima))
    at = damped.peak_speed() if args.at is None else args.at * RPM
    there = {label: erp_spectrum(responses[label], region=region, modes=args.modes, label=label,
                                 resolve=False, speeds=[at]) for label in cases}
    print(f"at {at / RPM:.1f} rpm: damped {there['damped'].summed[0]:.4g} W "
          f"({there['damped'].db()[0]:.1f} dB), undamped {there['undamped'].summed[0]:.4g} W "
          f"({there['undamped'].db()[0]:.1f} dB)")
    if args.out is not None:
        write_csv(args.out / "erp_vs_speed.csv", ["speed_rpm", "erp_damped_W", "erp_undamped_W"],
                   [[f"{s / RPM:.3f}", f"{d:.6g}", f"{u:.6g}"] for s, d, u in
                    zip(damped.speeds, damped.summed, undamped.summed)])
        write_csv(args.out / "erp_maxima.csv", MAXIMA_HEADER, maxima)
        _write_maxima_md(args.out / "erp_maxima.md", cases, maxima)
        save_figure(damped.plot(others=[undamped]), args.out / "erp_vs_speed.png")
        _write_fields([there["undamped"].field_at(at), there["damped"].field_at(at)], args.out,
                      "erp_contour", save_figure)
    if args.time:
        _time_domain(box, op, at, args, region, save_figure)
    return 0


MAXIMA_HEADER = ["case", "grid_max_W", "grid_max_dB", "grid_speed_rpm", "resolved_max_W",
                 "resolved_max_dB", "resolved_speed_rpm", "nearest_mode", "status"]
"""Columns of the maxima table of ``run erp`` (printed, erp_maxima.csv and .md)."""


def _maximum_row(spectrum) -> list[str]:
    """Grid and resolved maximum of a spectrum's summed ERP, as text cells."""
    i = int(spectrum.summed.argmax())
    grid = [spectrum.label, f"{spectrum.maximum_grid:.6g}", f"{erp_db(spectrum.maximum_grid):.2f}",
            f"{spectrum.speeds[i] / RPM:.1f}"]
    peak = spectrum.resolved_peaks(count=1)[0]
    mode = f"{peak.mode} ({peak.mode_frequency:.1f} Hz, {peak.source})"
    if not spectrum.bounded:
        return grid + ["inf", "inf", f"{peak.speed / RPM:.1f}", mode,
                       "unbounded (no damping); speed: the critical speed next to the grid peak"]
    status = "converged" if peak.converged else "NOT converged"
    return grid + [f"{peak.value:.6g}", f"{erp_db(peak.value):.2f}", f"{peak.speed / RPM:.1f}",
                   mode, f"{status} (last change {peak.tolerance:.1e})"]


def _write_maxima_md(path, cases: dict, rows) -> None:
    """erp_maxima.md: the maxima table and how each spectrum was computed, written atomically."""
    lines = ["# ERP maxima: on the grid and resolved", "",
             "| " + " | ".join(MAXIMA_HEADER) + " |", "|" + "---|" * len(MAXIMA_HEADER)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    for label, spectrum in cases.items():
        lines += ["", f"## {label}", ""] + [f"- {x}" for x in spectrum.describe().splitlines()]
    temporary = path.with_suffix(".md.tmp")
    temporary.write_text("\n".join(lines) + "\n", encoding="utf-8")
    temporary.replace(path)
    print(f"wrote {path}")


def _write_fields(fields, out, stem: str, save) -> None:
    save(plot_erp_fields(fields), out / f"{stem}.png")
    for f in fields:
        name = f.title.split()[0] if f.title else "field"
        path = f.to_vtu(out / f"{stem}_{name}.vtu")
        print(f"wrote {path}")


def _time_domain(box, op, speed, args, region, save) -> None:
    import dataclasses
    point = OperatingPoint(speed, op.input_torque if op else 0.0, op.excitation if op else None)
    histories = []
    for label, damping in (("damped", DampingSpec()), ("undamped", DampingSpec.none())):
        print(f"{label}: {args.duration:g} s time-domain run at {speed / RPM:.0f} rpm", flush=True)
        options = dataclasses.replace(default_options(point), housing="flexible")
        run = simulate(box, point, duration=args.duration, step=args.step,
                       discard=args.duration / 2, options=options, damping=damping,
                       progress=False)
        histories.append(erp_history(run, region=region, modes=args.modes, label=label))
        t_max, p_max = histories[-1].max_instant()
        print(f"  mean ERP {histories[-1].mean:.4g} W, max {p_max:.4g} W at T_max = {t_max:.4f} s")
    if args.out is not None:
        save(histories[0].plot(others=histories[1:]), args.out / "erp_time.png")
        _write_fields([h.field_at() for h in histories[::-1]], args.out, "erp_contour_tmax", save)
