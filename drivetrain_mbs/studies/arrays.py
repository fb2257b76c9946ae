"""Labelled arrays of one analysis result: what a study stores per case.

`Arrays` is the plain form of a result: named variables over named
dimensions, each with its unit, and coordinate labels along the dimensions
(speeds, mesh and bearing names, mode numbers). It holds only numbers and
text, so it goes into an ``.npz`` file without pickle, and it becomes an
`xarray.Dataset` with `to_dataset`. The class lives in
`drivetrain_mbs.results` (results build it in ``to_arrays()``, below the
studies layer); this module re-exports it for the study code.
"""

from __future__ import annotations

from ..results import Arrays

__all__ = ["Arrays"]
