"""The ``drivetrain-mbs`` command.

``drivetrain-mbs describe [MODEL]`` prints a summary of a model file, or of a
bundled example by name (default: the EV two-stage gearbox);
``drivetrain-mbs run static|modal|campbell [MODEL] [--out DIR]`` runs an
analysis and writes its tables and figures; ``drivetrain-mbs study
STUDY.toml [--workers N | --scheduler ADDRESS] [--out DIR]`` runs a study
file (resumable) and writes its tables and figures.

The sub-commands live in `run_command` (with `erp_command` and
`transient_command` for ``run erp`` and ``run transient``) and `study_command`;
what they share (the model argument, the operating point, the speed range,
writing tables and figures) in `shared`.
"""

from __future__ import annotations

import argparse
import sys

from drivetrain_base.version import __version__
from ..errors import ModelError, SolverError
from .run_command import add_run_parser
from .shared import load_model, operating_point
from .study_command import add_study_parser


def _describe(args) -> int:
    box = load_model(args.model)
    print(box.describe(operating_point(box, args)), end="")
    if args.plot:
        fig = box.plot()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"layout plot written to {args.plot}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``drivetrain-mbs`` command.

    Returns
    -------
    argparse.ArgumentParser
        Parser with the sub-commands.
    """
    parser = argparse.ArgumentParser(
        prog="drivetrain-mbs", description="Gearbox NVH simulation on Exudyn.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    describe = sub.add_parser("describe", help="print a summary of a gearbox model")
    describe.add_argument("model", nargs="?", default=None,
                          help="model file (TOML) or example name; default ev_two_stage")
    describe.add_argument("--speed", type=float, default=None, help="input speed (rpm)")
    describe.add_argument("--torque", type=float, default=None, help="input torque (N m)")
    describe.add_argument("--plot", metavar="FILE", default=None,
                          help="also save a layout picture (PNG, PDF or SVG by suffix)")
    describe.set_defaults(func=_describe)
    add_run_parser(sub)
    add_study_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 success, 2 invalid model or arguments, 3 solver failure,
        4 a study finished with failed cases (recorded), 5 a study was interrupted.
    """
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ModelError as exc:
        print(f"drivetrain-mbs: invalid model: {exc}", file=sys.stderr)
        return 2
    except SolverError as exc:
        print(f"drivetrain-mbs: solver failed: {exc}", file=sys.stderr)
        return 3

