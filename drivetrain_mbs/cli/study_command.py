"""``drivetrain-mbs study STUDY.toml``: run a study file and write its outputs."""

from __future__ import annotations

import signal
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import ModelError
from ..plotting.interactive import plotly_module
from ..studies import StudyInterrupted, bundled_studies, load_study
from ..studies.html_report import write_html_report
from ..studies.study_file import study_name

if TYPE_CHECKING:
    import argparse


def add_study_parser(sub: argparse._SubParsersAction) -> None:
    """Register the ``study`` sub-command.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The top-level sub-parsers.
    """
    p = sub.add_parser(
        "study", help="run a study file (grid of cases) on local cores or a Dask cluster",
        description="Run every case of a study file that the result store does not hold yet, "
                    "then write tables (CSV) and figures (PNG). Bundled studies: "
                    + ", ".join(bundled_studies()) + ".")
    p.add_argument("study", help="study file (TOML) or the name of a bundled study")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="local worker processes (default: every core; 1 = serial)")
    where.add_argument("--scheduler", metavar="ADDRESS", default=None,
                       help="address of a Dask scheduler, e.g. tcp://10.0.0.5:8786")
    p.add_argument("--out", type=Path, default=None,
                   help="output folder: tables and figures, result store in OUT/store "
                        "(default: ./<study name>)")
    p.add_argument("--report", nargs="?", type=Path, const=True, default=None, metavar="PATH",
                   help="also write one self-contained HTML page (interactive figures, tables, "
                        "metadata; opens without Python) to PATH (default: OUT/report.html); "
                        "needs the report extra (plotly)")
    p.add_argument("--retry-failed", action="store_true", help="run failed cases again")
    p.add_argument("--list", action="store_true", help="list the cases and their state; run nothing")
    bar = p.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None,
                     help="show a progress bar (default: only on a terminal)")
    bar.add_argument("--no-progress", dest="progress", action="store_false")
    p.set_defaults(func=run_study_command)


EXIT_INTERRUPTED = 5
"""Exit status of an interrupted study (SIGTERM, Ctrl-C, lost workers): run again to resume."""


class _Terminated(BaseException):
    """SIGTERM arrived (a BaseException, so no case records it as its own failure)."""


def _terminate(signum, frame):  # noqa: ARG001  (signal handler signature)
    raise _Terminated(signal.Signals(signum).name)


def run_study_command(args: argparse.Namespace) -> int:
    """Run the ``study`` sub-command.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments.

    Returns
    -------
    int
        0 all cases done, 4 some cases failed (recorded), 5 interrupted.
    """
    out = args.out or Path(study_name(args.study))
    if args.report is not None:
        plotly_module()  # a missing extra stops before any case runs
    study = load_study(args.study, store=out / "store")
    print(f"study {study.name}: {study.entry.name}, {len(study.cases)} cases over "
          f"{', '.join(study.dims) or 'one case'}; store {study.store.root}")
    if args.list:
        table = study.table()
        print(table[["label", "status"]].to_string())
        for _, row in table[table["status"] == "damaged"].iterrows():
            print(f"  damaged: {row['label']}: {row['message']} (the next run moves the file "
                  "to store/damaged/ and computes the case again)")
        return 0
    previous = signal.signal(signal.SIGTERM, _terminate)  # stop cleanly: finished cases stay
    client = None
    try:
        executor = "processes"
        if args.scheduler:
            client = _client(args.scheduler)
            executor = client
        elif args.workers is not None:
            executor = args.workers
        try:
            report = study.run(executor, retry_failed=args.retry_failed, progress=args.progress)
        except StudyInterrupted as exc:
            print(f"drivetrain-mbs: {exc}")
            return EXIT_INTERRUPTED
        except (_Terminated, KeyboardInterrupt) as exc:
            print(f"drivetrain-mbs: interrupted ({str(exc) or 'Ctrl-C'}); finished cases are "
                  "stored, run again to compute the rest", file=sys.stderr)
            return EXIT_INTERRUPTED
    finally:
        signal.signal(signal.SIGTERM, previous)
        if client is not None:
            client.close()
    print(report)
    for record in study.failures():
        print(f"  failed: {record['case']['label']}: {record['error_type']}: {record['message']}")
    for path in study.write_outputs(out):
        print(f"wrote {path}")
    if args.report is not None:
        target = out / "report.html" if args.report is True else args.report
        print(f"wrote {write_html_report(study, target)}")
    return 4 if study.status()["failed"] else 0


def _client(address: str):
    try:
        from distributed import Client
    except ImportError:
        raise ModelError("needs Dask: pip install 'drivetrain_mbs[dask]'", "--scheduler") from None
    return Client(address)
