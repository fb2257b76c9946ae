"""Exudyn solver settings of a built model's static solves and linearization."""

from __future__ import annotations

import exudyn as exu


def solver_settings(n_coordinates: int = 0) -> exu.SimulationSettings:
    """Exudyn simulation settings for static solves and linearization (no files, quiet).

    Parameters
    ----------
    n_coordinates : int, optional
        System size; above 600 coordinates the sparse linear solver is used.

    Returns
    -------
    exudyn.SimulationSettings
        The settings.
    """
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.staticSolver.verboseMode = 0
    ss.staticSolver.numberOfLoadSteps = 1
    # Residuals are forces (N). With supports near 1e12 N/m the numerical Jacobian of the
    # geometric terms limits Newton to ~1e-8 of the load: accept 1e-7 of the initial residual.
    ss.staticSolver.newton.absoluteTolerance = 1e-6
    ss.staticSolver.newton.relativeTolerance = 1e-7
    ss.linearSolver.solverType = (exu.LinearSolverType.EigenSparse if n_coordinates > 600
                                  else exu.LinearSolverType.EXUdense)
    return ss
