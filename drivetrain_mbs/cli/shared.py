"""What every ``drivetrain-mbs`` sub-command shares: the model argument, the operating
point from ``--speed``/``--torque``, the speed range and the writing of tables and figures."""

from __future__ import annotations

import csv
import math
import warnings
from argparse import Namespace
from pathlib import Path

import numpy as np

from .. import examples
from ..components.excitation import OperatingPoint
from ..gearbox import Gearbox

RPM = math.pi / 30.0
"""One revolution per minute (rad/s): the command line takes speeds in rpm."""


def load_model(spec: str | None) -> Gearbox:
    """Load a model from a file path or a bundled example name.

    Parameters
    ----------
    spec : str or None
        Path of a TOML model file, the name of a bundled example
        (``ev_two_stage``, ``vehicle_3axis``), or None for ``ev_two_stage``.

    Returns
    -------
    Gearbox
        The model.
    """
    if spec is None:
        return examples.ev_two_stage()
    if spec in examples.BUILDERS and not Path(spec).exists():
        return examples.BUILDERS[spec]()
    return Gearbox.load(spec)


def operating_point(box: Gearbox, args: Namespace) -> OperatingPoint | None:
    """The model's operating point with ``--speed`` (rpm) and ``--torque`` (N m) applied.

    Parameters
    ----------
    box : Gearbox
        The model (its nominal operating point, if any, is the default).
    args : argparse.Namespace
        Parsed arguments with ``speed`` and ``torque`` (None when not given).

    Returns
    -------
    OperatingPoint or None
        The operating point; None when the model has none and neither option is given.
    """
    op = box.operating
    if args.speed is None and args.torque is None:
        return op
    speed = args.speed * RPM if args.speed is not None else (op.input_speed if op else 0.0)
    torque = args.torque if args.torque is not None else (op.input_torque if op else 0.0)
    return OperatingPoint(speed, torque, op.excitation if op else None)


def prepare(args: Namespace) -> tuple[Gearbox, OperatingPoint | None]:
    """The model and operating point of a ``run`` command; creates the ``--out`` folder.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``model``, ``speed``, ``torque`` and ``out``.

    Returns
    -------
    tuple
        (Gearbox, OperatingPoint or None).
    """
    box = load_model(args.model)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
    return box, operating_point(box, args)


def write_csv(path: Path, header: list[str], rows) -> None:
    """Write a table as CSV and say so.

    Parameters
    ----------
    path : Path
        Target file.
    header : list of str
        Column titles.
    rows : iterable of sequences
        Table rows.
    """
    with path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)
    print(f"wrote {path}")


def save_figure(fig, path: Path) -> None:
    """Lay out and write a matplotlib figure (120 dpi) and say so.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : Path
        Target file (format by suffix).
    """
    with warnings.catch_warnings():  # 3-D axes (housing contours) do not take tight_layout
        warnings.simplefilter("ignore", UserWarning)
        fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def speed_range(args: Namespace) -> np.ndarray:
    """The input speeds of ``--range START STOP N`` (rpm) in rad/s.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``range``.

    Returns
    -------
    numpy.ndarray
        N speeds from START to STOP (rad/s).
    """
    start, stop, n = args.range
    return np.linspace(start, stop, int(n)) * RPM
