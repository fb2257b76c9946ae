"""Wall time of the four housing-coupling comparisons of docs/housing_coupling.md.

Run: python benchmarks/housing_coupling_study.py [--workers 2] [--no-baseline] [--out DIR]
Runs the four ``drivetrain-mbs run transient vehicle_3axis ... --step 5e-6`` commands of
the doc (flexible vs rigid, series vs rigid, flexible vs series, per-bore series vs
flexible; 0.3 s, statistics over the last 0.15 s) as separate processes, ``--workers``
at a time, twice:

- today's path (the baseline, measured in the same run): from the static state at
  t = 0, the whole 0.3 s simulated, Exudyn's default relative Newton tolerance 1e-8;
- the fast path: ``--start steady`` (from the linear steady state at 0.13 s, so 0.17 s
  simulated) with the library's Newton tolerance
  (`drivetrain_mbs.exudyn_model.time_integration.NEWTON_RELATIVE_TOLERANCE`).

Prints the wall time of each command and in all, their ratio, and per signal group the
largest difference of the fast path's tables from the baseline's and from the committed
tables (docs/housing_coupling/*/comparison.csv): RMS and maximum of each run in percent,
their changes in percentage points.
"""

import argparse
import csv
import os
import resource
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = {
    "flexible_vs_rigid": ["--housing", "flexible", "--compare", "rigid"],
    "series_vs_rigid": ["--housing", "series", "--compare", "rigid"],
    "flexible_vs_series": ["--housing", "flexible", "--compare", "series"],
    "per_bore_series_vs_flexible": ["--housing", "series", "--series", "per_bore",
                                    "--compare", "flexible"],
}
"""Folder -> the arguments of its ``run transient`` command besides the common ones."""
COMMON = ["run", "transient", "vehicle_3axis", "--duration", "0.3", "--discard", "0.15",
          "--step", "5e-6", "--quiet"]
BASELINE = ("import sys; import drivetrain_mbs.exudyn_model.time_integration as t; "
            "t.NEWTON_RELATIVE_TOLERANCE = 1e-8; from drivetrain_mbs.cli import main; "
            "sys.exit(main(sys.argv[1:]))")
FAST = "import sys; from drivetrain_mbs.cli import main; sys.exit(main(sys.argv[1:]))"
GROUPS = ("bending_acceleration", "speed_fluctuation", ".force", "radial", "housing:")


def run_one(code: str, name: str, out: Path, extra: list[str]) -> float:
    """One comparison command in its own process; its wall time (s)."""
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg",
               PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    args = COMMON + COMMANDS[name] + extra + ["--out", str(out / name)]
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code, *args], check=True, env=env,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def children_cpu() -> float:
    """CPU time (user + system) of the finished child processes so far (s)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_all(code: str, out: Path, extra: list[str], workers: int) -> tuple[float, float, dict]:
    """The four commands, ``workers`` at a time: total wall time, their CPU time in all and
    the wall time per command (s)."""
    start, cpu = time.perf_counter(), children_cpu()
    with ThreadPoolExecutor(workers) as pool:
        futures = {n: pool.submit(run_one, code, n, out, extra) for n in COMMANDS}
        each = {n: f.result() for n, f in futures.items()}
    return time.perf_counter() - start, children_cpu() - cpu, each


def report(label: str, total: float, cpu: float, each: dict, workers: int) -> None:
    """Wall time, CPU time and the wall time on idle cores it implies."""
    print(f"{label}: {total:.1f} s wall in all; CPU {cpu:.1f} s (on {workers} otherwise idle "
          f"cores about {cpu / workers:.1f} s); " + ", ".join(f"{n} {t:.1f} s"
                                                             for n, t in each.items()),
          flush=True)


def read_table(path: Path) -> dict:
    """comparison.csv -> {(signal, column): value}."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    return {(r[0], head[i]): float(r[i]) for r in rows[1:] for i in range(2, len(head))}


def group_of(signal: str) -> str:
    """Signal group of a table row."""
    return next((g for g in GROUPS if g in signal), "other")


def differences(fast: Path, reference: Path) -> dict:
    """Per (group, kind) the largest difference and where: values in %, changes in points."""
    worst = {}
    for name in COMMANDS:
        a, b = read_table(reference / name / "comparison.csv"), read_table(fast / name /
                                                                           "comparison.csv")
        for (signal, column), ref in a.items():
            value = b[signal, column]
            change = column.endswith("change %")
            d = value - ref if change else 100.0 * (value - ref) / ref
            key = (group_of(signal), "change (points)" if change else
                   ("RMS (%)" if column.startswith("RMS") else "max (%)"))
            if abs(d) > abs(worst.get(key, (0.0,))[0]):
                worst[key] = (d, f"{signal} {column}, {name}")
    return worst


def print_differences(title: str, worst: dict) -> None:
    """One line per signal group and kind."""
    print(title)
    for (group, kind), (d, where) in sorted(worst.items()):
        print(f"  {group:22s} {kind:16s} {d:+7.2f}  ({where})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2, help="commands run at a time")
    parser.add_argument("--no-baseline", action="store_true",
                        help="skip today's path (no ratio, tables against the committed ones)")
    parser.add_argument("--out", default=None, help="keep the outputs here")
    args = parser.parse_args()
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="housing_study_"))
    print(f"four comparisons, {args.workers} at a time, outputs under {out}", flush=True)
    print(f"machine load (1, 5, 15 min): {os.getloadavg()}", flush=True)
    total, cpu, each = run_all(FAST, out / "steady", ["--start", "steady"], args.workers)
    report("fast path (--start steady, Newton rtol 1e-6) [target <= 90 s on 2 cores]", total,
           cpu, each, args.workers)
    if not args.no_baseline:
        base, base_cpu, each_base = run_all(BASELINE, out / "static", [], args.workers)
        report("today's path (from static at t = 0, 0.3 s, Newton rtol 1e-8)", base, base_cpu,
               each_base, args.workers)
        print(f"ratio today / fast: wall {base / total:.2f}x, CPU {base_cpu / cpu:.2f}x")
        print(f"machine load (1, 5, 15 min): {os.getloadavg()}")
        print_differences("fast path against today's path, this run:",
                          differences(out / "steady", out / "static"))
    print_differences("fast path against the committed tables (docs/housing_coupling):",
                      differences(out / "steady", ROOT / "docs" / "housing_coupling"))


if __name__ == "__main__":
    main()
