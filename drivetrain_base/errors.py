"""Exceptions raised by drivetrain_mbs and housing_models.

`ModelError` is raised for every invalid model description, before any Exudyn
item is built; `SolverError` when a numerical analysis cannot deliver a
trustworthy result. Users import them from the public re-export
`drivetrain_mbs.errors` (the same classes).
"""

from __future__ import annotations


class ModelError(ValueError):
    """An invalid model description.

    Parameters
    ----------
    message : str
        What is wrong and, where possible, how to fix it.
    path : str, optional
        Dotted key path of the offending field, as in a model file, for example
        ``"gears.G1.normal_module"`` or ``"shafts.input.segments[2].length"``.

    Attributes
    ----------
    path : str
        The key path ('' when the error concerns the model as a whole).
    reason : str
        The message without the path.
    """

    def __init__(self, message: str, path: str = "") -> None:
        self.path = path
        self.reason = message
        super().__init__(f"{path}: {message}" if path else message)

    def under(self, prefix: str) -> "ModelError":
        """Return the same error with its path placed under ``prefix``.

        Parameters
        ----------
        prefix : str
            Key path of the table that contains the offending field.

        Returns
        -------
        ModelError
            A new error whose path is ``prefix.path`` (or ``prefix[i]...``).
        """
        if not prefix:
            return ModelError(self.reason, self.path)
        if not self.path:
            path = prefix
        elif self.path.startswith("["):
            path = prefix + self.path
        else:
            path = f"{prefix}.{self.path}"
        return ModelError(self.reason, path)


class SolverError(RuntimeError):
    """A numerical analysis failed.

    Parameters
    ----------
    message : str
        The cause, in words.
    time : float, optional
        Simulation time at which it happened (s); None for non-transient analyses.
    cause : str, optional
        Short machine-readable cause, e.g. ``"newton_divergence"`` or ``"nan"``.
    """

    def __init__(self, message: str, time: float | None = None, cause: str = "") -> None:
        self.time = time
        self.cause = cause
        where = f" at t = {time:.6g} s" if time is not None else ""
        super().__init__(f"{message}{where}")


class ResolutionWarning(UserWarning):
    """A discretization (e.g. a time step) too coarse for the content it must resolve.

    Parameters
    ----------
    message : str
        The value given, the frequency it under-resolves and the value that would
        resolve it.
    """

    def __init__(self, message: str) -> None:
        super().__init__(message)
