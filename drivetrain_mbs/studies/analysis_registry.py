"""The analyses a study can run: name -> function, argument decoders, converter.

Built in: ``static``, ``modal``, ``campbell``, ``forced_response``,
``damping_study`` and ``simulate`` (time domain). A new analysis plugs in with
one call, as ``simulate`` does (`time_converters.register_simulate`)::

    register_analysis("simulate", simulate, None,
                      {"options": decode_options}, excluded=("operating", "progress"))

(``None``: the result's own ``to_arrays()`` method, the result protocol of
`drivetrain_mbs.results`; pass a converter ``result -> Arrays`` for a result
without one). Worker processes find an analysis by name: they import
the module that defines its function, so that module must register it at
import (the built-ins are registered by importing `drivetrain_mbs.studies`, in
`builtin_analyses`).
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from ..errors import ModelError
from .arrays import Arrays


@dataclass(frozen=True)
class AnalysisEntry:
    """A registered analysis.

    Parameters
    ----------
    name : str
        Registry name, e.g. ``"forced_response"``.
    function : callable
        ``function(box, **arguments)`` -> result.
    to_arrays : callable or None
        ``to_arrays(result)`` -> `Arrays`; None calls ``result.to_arrays()``.
    decoders : mapping of str to callable
        Argument name -> ``decoder(plain_value, path)`` building the object
        the function takes (arguments without one are passed as given).
    sweeps : mapping of str to str
        Sequence arguments that a study may give one value per case
        (argument -> the result dimension it spans): the case then runs that
        single value and its result loses that dimension, which the study's
        own dimension replaces.
    excluded : tuple of str
        Arguments a study cannot set (the model, and objects that are not
        plain data); the operating point is the model path ``operating``.
    report : callable or None
        ``report(study, dataset, folder)`` -> list of written paths: tables
        and figures of this analysis beyond the generic ones.
    """

    name: str
    function: Callable
    to_arrays: Callable | None = None
    decoders: Mapping[str, Callable] = field(default_factory=dict)
    sweeps: Mapping[str, str] = field(default_factory=dict)
    excluded: tuple = ()
    report: Callable | None = None

    @property
    def module(self) -> str:
        """Module that defines the function (imported by workers to register it)."""
        return self.function.__module__

    @property
    def parameters(self) -> tuple[str, ...]:
        """Arguments a study may set (-)."""
        names = list(inspect.signature(self.function).parameters)[1:]
        return tuple(n for n in names if n not in self.excluded)

    def check_arguments(self, args: Mapping[str, Any], where: str = "analysis") -> None:
        """Raise `ModelError` for an argument the analysis does not take.

        Parameters
        ----------
        args : mapping of str to Any
            Argument names (values unchecked).
        where : str, optional
            Path prefix for the error.
        """
        allowed = self.parameters
        for name in args:
            if name not in allowed:
                raise ModelError(f"{self.name} takes no argument {name!r} in a study; it takes "
                                 f"{', '.join(allowed)}", f"{where}.{name}")

    def decode(self, args: Mapping[str, Any]) -> tuple[dict, tuple[str, ...]]:
        """Function arguments from plain values, and the dimensions to drop.

        Parameters
        ----------
        args : mapping of str to Any
            Plain argument values.

        Returns
        -------
        tuple of (dict, tuple of str)
            Keyword arguments for the function, and the result dimensions of
            sweep arguments given as a single value.
        """
        self.check_arguments(args)
        kwargs, squeeze = {}, []
        for name, value in args.items():
            if name in self.sweeps and isinstance(value, (int, float)) and not isinstance(
                    value, bool):
                value, squeeze = [value], squeeze + [self.sweeps[name]]
            decoder = self.decoders.get(name)
            kwargs[name] = decoder(value, f"analysis.{name}") if decoder else value
        return kwargs, tuple(squeeze)

    def arrays(self, result: object, squeeze: tuple[str, ...] = ()) -> Arrays:
        """The labelled arrays of a result.

        Parameters
        ----------
        result : object
            What the function returned.
        squeeze : tuple of str, optional
            Dimensions to drop (see `decode`).

        Returns
        -------
        Arrays
            The result's arrays.
        """
        out = self.to_arrays(result) if self.to_arrays is not None else result.to_arrays()
        if not isinstance(out, Arrays):
            raise TypeError(f"the converter of {self.name!r} returned {type(out).__name__}, "
                            "not Arrays")
        return out.squeeze(squeeze) if squeeze else out


_REGISTRY: dict[str, AnalysisEntry] = {}


def register_analysis(name: str, function: Callable, to_arrays: Callable | None = None,
                      decoders: Mapping[str, Callable] | None = None,
                      sweeps: Mapping[str, str] | None = None,
                      excluded: tuple = (), report: Callable | None = None) -> AnalysisEntry:
    """Make an analysis available to studies by name.

    Parameters
    ----------
    name : str
        Registry name.
    function : callable
        ``function(box, **arguments)``.
    to_arrays : callable, optional
        Result -> `Arrays`; default ``result.to_arrays()``.
    decoders : mapping of str to callable, optional
        Argument decoders (see `AnalysisEntry`).
    sweeps : mapping of str to str, optional
        Sequence arguments -> result dimension (see `AnalysisEntry`).
    excluded : tuple of str, optional
        Arguments a study cannot set.
    report : callable, optional
        Extra outputs of a study of this analysis (see `AnalysisEntry`).

    Returns
    -------
    AnalysisEntry
        The registered entry (replacing one of the same name).
    """
    entry = AnalysisEntry(name, function, to_arrays, dict(decoders or {}), dict(sweeps or {}),
                          tuple(excluded), report)
    _REGISTRY[name] = entry
    return entry


def analysis_entry(analysis: str | Callable, module: str | None = None) -> AnalysisEntry:
    """The registry entry of an analysis given by name or by its function.

    Parameters
    ----------
    analysis : str or callable
        Registered name, or the registered function itself.
    module : str, optional
        Module to import first when the name is not registered yet (workers).

    Returns
    -------
    AnalysisEntry
        The entry.
    """
    if isinstance(analysis, str):
        if analysis not in _REGISTRY and module:
            importlib.import_module(module)
        if analysis in _REGISTRY:
            return _REGISTRY[analysis]
    else:
        for entry in _REGISTRY.values():
            if entry.function is analysis:
                return entry
    raise ModelError(f"{getattr(analysis, '__name__', analysis)!r} is not a registered analysis; "
                     f"known: {', '.join(_REGISTRY)} (add one with register_analysis)", "analysis")


def registered() -> tuple[str, ...]:
    """Names of the registered analyses.

    Returns
    -------
    tuple of str
        In registration order.
    """
    return tuple(_REGISTRY)
