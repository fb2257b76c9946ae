"""Type hints on the public API: every parameter and return of every public function and
method of `drivetrain_mbs` and `housing_models` is annotated.

Public: defined in a module none of whose dotted parts starts with ``_`` under a name
without a leading ``_`` (for methods: of a public class, plus ``__init__`` and
``__call__``, whose parameters are public too), or listed in a public module's
``__all__``. ``self``/``cls`` are exempt. Annotations are only required to be present
(most modules use ``from __future__ import annotations``; they are not evaluated).
"""

import importlib
import inspect
import pkgutil
from collections import defaultdict

import drivetrain_mbs
import housing_models

PACKAGES = (drivetrain_mbs, housing_models)
METHOD_DUNDERS = ("__init__", "__call__")


def _modules():
    """The public modules (never ``__main__`` ones: importing those runs them)."""
    for package in PACKAGES:
        yield package
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + ".",
                                          onerror=lambda name: None):
            if _public_module(info.name):
                yield importlib.import_module(info.name)


def _public_module(name: str) -> bool:
    return not any(part.startswith("_") for part in name.split("."))


def _own(module):
    """(qualified name, object) of the public functions and classes a module defines or exports."""
    exported = set(getattr(module, "__all__", ())) if _public_module(module.__name__) else set()
    for name, obj in vars(module).items():
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        defined_here = getattr(obj, "__module__", None) == module.__name__
        if (defined_here and _public_module(module.__name__) and not name.startswith("_")) or (
                name in exported and getattr(obj, "__module__", "").startswith(
                    tuple(p.__name__ for p in PACKAGES))):
            yield f"{obj.__module__}.{obj.__qualname__}", obj


def _methods(cls):
    for name, member in vars(cls).items():
        if name.startswith("_") and name not in METHOD_DUNDERS:
            continue
        if isinstance(member, property):
            if member.fget is not None:
                yield f"{name} (property)", member.fget, True
        elif isinstance(member, (staticmethod, classmethod)):
            yield name, member.__func__, isinstance(member, classmethod)
        elif inspect.isfunction(member):
            yield name, member, True


def _missing(function, skip_first: bool) -> list[str]:
    """Parameters (and ``return``) of a function without an annotation."""
    function = inspect.unwrap(function)
    annotations = function.__annotations__
    parameters = list(inspect.signature(function).parameters.values())
    if skip_first and parameters and parameters[0].name in ("self", "cls"):
        parameters = parameters[1:]
    missing = [p.name for p in parameters if p.name not in annotations]
    if "return" not in annotations:
        missing.append("return")
    return missing


def _unannotated() -> dict[str, list[str]]:
    """Qualified function name -> its unannotated parameters, over both packages."""
    out, seen = {}, set()
    for module in _modules():
        for qualname, obj in _own(module):
            if qualname in seen:
                continue
            seen.add(qualname)
            if inspect.isfunction(obj):
                missing = _missing(obj, skip_first=False)
                if missing:
                    out[qualname] = missing
                continue
            for name, function, bound in _methods(obj):
                if getattr(function, "__module__", None) != obj.__module__:
                    continue   # a dataclass-generated or inherited method
                missing = _missing(function, skip_first=bound)
                if missing:
                    out[f"{qualname}.{name}"] = missing
    return out


def test_the_walk_finds_the_public_api():
    # the checker must see the entry points, methods of result classes and housing_models
    names = set()
    for module in _modules():
        names.update(q for q, _ in _own(module))
    for expected in ("drivetrain_mbs.analyses.forced_response.forced_response",
                     "drivetrain_mbs.analyses.time_response.TimeResponse",
                     "drivetrain_mbs.signal_names.SignalName",
                     "housing_models.reduction.housing_basis"):
        assert any(n == expected for n in names), expected
    assert len(names) > 300


def test_missing_annotations_are_found():
    def partly(a: int, b, *, c: float = 1.0):
        return a

    assert _missing(partly, skip_first=False) == ["b", "return"]

    class Example:
        def method(self, x: int) -> int:
            return x

    assert _missing(Example.method, skip_first=True) == []


def test_every_public_parameter_and_return_is_annotated():
    missing = _unannotated()
    by_area = defaultdict(list)
    for qualname, names in sorted(missing.items()):
        by_area[".".join(qualname.split(".")[:2])].append(f"{qualname}: {', '.join(names)}")
    report = "\n".join(f"{area} ({len(items)} functions):\n  " + "\n  ".join(items)
                       for area, items in sorted(by_area.items()))
    assert not missing, f"unannotated public parameters/returns:\n{report}"
