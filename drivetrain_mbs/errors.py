"""Exceptions raised by drivetrain_mbs (public re-export of `drivetrain_base.errors`).

`ModelError` is raised for every invalid model description, before any Exudyn
item is built; `SolverError` when a numerical analysis cannot deliver a
trustworthy result; `ResolutionWarning` when a discretization is too coarse.
The classes live in the shared base package so that `housing_models` raises
the very same ones; ``from drivetrain_mbs.errors import ModelError`` and
``except drivetrain_mbs.ModelError`` catch errors of either package.
"""

from __future__ import annotations

from drivetrain_base.errors import ModelError, ResolutionWarning, SolverError

__all__ = ["ModelError", "ResolutionWarning", "SolverError"]
